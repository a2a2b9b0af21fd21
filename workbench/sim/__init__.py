"""Simulation layer: pybullet worlds of each scene kind behind the core ``World`` protocol.

Public surface::

    from workbench.sim import SCENES, FAILURES, load_world
    world = load_world("kitchen-v1", width=320, height=240, seed=0)

The package is a shared base (:mod:`~workbench.sim.bullet_world`, scene and camera helpers,
motion frames, state, viewer types, the failure base), one package per scene kind
(:mod:`~workbench.sim.household`, :mod:`~workbench.sim.tabletop`) and one registry
(:mod:`~workbench.sim.registry`) that registers the kinds and their scenes. Only
:mod:`workbench.core` and :mod:`workbench.domain` are imported from here; nothing in this
package prints.
"""

from workbench.sim.bullet_world import Snapshot
from workbench.sim.failures import FAILURES, FailureKind
from workbench.sim.kind import SceneEntry, SceneKind
from workbench.sim.registry import (
    KINDS,
    ROOMS,
    SCENES,
    SUITES,
    is_floor_plan,
    is_scene_file,
    kind_of,
    load_scene_file,
    load_world,
    register_scene_file,
    scene_file,
    use_scene,
)
from workbench.sim.scene_file import scene_path, scenes_dir
from workbench.sim.viewer import JointInfo, MeshPart, RobotView, Viewable

__all__ = [
    "is_floor_plan",
    "ROOMS",
    "FAILURES",
    "KINDS",
    "SCENES",
    "SUITES",
    "FailureKind",
    "JointInfo",
    "MeshPart",
    "RobotView",
    "SceneEntry",
    "SceneKind",
    "Snapshot",
    "Viewable",
    "is_scene_file",
    "kind_of",
    "load_scene_file",
    "load_world",
    "register_scene_file",
    "scene_file",
    "scene_path",
    "scenes_dir",
    "use_scene",
]
