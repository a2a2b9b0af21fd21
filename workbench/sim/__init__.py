"""Simulation layer: pybullet household worlds behind the core ``World`` protocol.

Public surface::

    from workbench.sim import SCENES, FAILURES, load_world
    world = load_world("kitchen-v1", width=320, height=240, seed=0)

Only :mod:`workbench.core` is imported from here; nothing in this package prints.
"""

from workbench.sim.failures import FAILURES, FailureKind
from workbench.sim.scene_schema import SceneSpec, load_scene_file, scene_path, scenes_dir
from workbench.sim.world import (
    SCENES,
    JointInfo,
    KitchenWorld,
    MeshPart,
    SceneEntry,
    Snapshot,
    load_world,
)

__all__ = [
    "FAILURES",
    "SCENES",
    "FailureKind",
    "JointInfo",
    "KitchenWorld",
    "MeshPart",
    "SceneEntry",
    "SceneSpec",
    "Snapshot",
    "load_scene_file",
    "load_world",
    "scene_path",
    "scenes_dir",
]
