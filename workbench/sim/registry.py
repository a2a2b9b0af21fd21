"""The one place scene kinds and scenes are registered, and where a scene is looked up by id.

Two registries: :data:`KINDS` (``household``, ``tabletop``: each a
:class:`~workbench.sim.kind.SceneKind`) and :data:`SCENES` (scene id -> its file and kind). A new
room of an existing kind is one scene file, its assets and one ``SCENES.register`` line here
(a room of one's own needs only its file: ``--scene path/to/room.yaml`` registers it at run
time, :func:`use_scene`); a new kind is a package with a ``kind`` module and one
``KINDS.register`` line. Everything else (loading a file, building a world, its failures, goal
reader and suites) follows from the kind.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

from workbench.core.errors import SceneFileError
from workbench.core.registry import Registry
from workbench.core.tasks import Task
from workbench.core.world import World
from workbench.sim.failures import FAILURES
from workbench.sim.household.floorplan import floor_plan_room, load_floor_plan, room_type
from workbench.sim.household.kind import KIND as HOUSEHOLD
from workbench.sim.kind import SceneEntry, SceneKind
from workbench.sim.scene_file import DEFAULT_KIND, read_scene_data, scene_path
from workbench.sim.tabletop.kind import KIND as TABLETOP

KINDS: Registry[SceneKind] = Registry("scene kind")
SCENES: Registry[SceneEntry] = Registry("scene")
SUITES: Registry[Callable[[str], list[Task]]] = Registry("task suite")
"""Every kind's task suites by id."""


def register_kind(kind: SceneKind) -> None:
    """Register a scene kind with its failure kinds and task suites."""
    KINDS.register(kind.name, kind)
    for failure in kind.failures:
        FAILURES.register(kind.name, failure)
    for suite_id, factory in kind.suites.items():
        SUITES.register(suite_id, factory)


register_kind(HOUSEHOLD)
register_kind(TABLETOP)

SCENES.register("kitchen-v1", SceneEntry("kitchen-v1", HOUSEHOLD.name))
SCENES.register("livingroom-v1", SceneEntry("livingroom-v1", HOUSEHOLD.name))
SCENES.register("bedroom-v1", SceneEntry("bedroom-v1", HOUSEHOLD.name))
SCENES.register("bathroom-v1", SceneEntry("bathroom-v1", HOUSEHOLD.name))
SCENES.register("tabletop-ur5e-v1", SceneEntry("tabletop-ur5e-v1", TABLETOP.name))

ROOMS: dict[str, str] = {
    "kitchen": "kitchen-v1",
    "living_room": "livingroom-v1",
    "bedroom": "bedroom-v1",
    "bathroom": "bathroom-v1",
}
"""ALFRED's room types and the scene a record's room of that type is built on."""


def is_floor_plan(scene_id: str) -> bool:
    """Whether ``scene_id`` names one of ALFRED's 120 floor plans (``FloorPlan12``)."""
    return room_type(scene_id) is not None


def kind_of(scene_id: str) -> SceneKind:
    """The kind of the registered scene ``scene_id`` (unknown ids raise ``ConfigError``)."""
    if scene_id not in SCENES and is_floor_plan(scene_id):
        return HOUSEHOLD
    return KINDS.get(SCENES.get(scene_id).kind)


def load_scene_file(path: str | Path) -> Any:
    """Load and validate a scene file by the schema of its ``kind`` (``household`` if absent).

    Raises:
        SceneFileError: unreadable, not YAML, an unknown kind, or a field the schema rejects.
    """
    path = Path(path)
    data = read_scene_data(path)
    name = data.get("kind", DEFAULT_KIND)
    if not isinstance(name, str) or name not in KINDS:
        raise SceneFileError(
            f"{path}: field 'kind': unknown scene kind {name!r} "
            f"(allowed: {', '.join(KINDS.keys())})"
        )
    return KINDS.get(name).validate(data, path)


def is_scene_file(scene: str) -> bool:
    """Whether ``--scene`` names a file (``.yaml``/``.yml``, or a path) rather than an id."""
    return scene.endswith((".yaml", ".yml")) or "/" in scene or os.sep in scene


def register_scene_file(path: str | Path) -> str:
    """Register a scene file of one's own under its ``id`` and return that id.

    The file is validated by its kind's schema first. Registering the same file again (or a
    shipped scene's own file) is a no-op, so a recorded session that names it can be rebuilt in
    the process that ran it.

    Raises:
        SceneFileError: the file does not load or validate, or its id is already another scene's.
    """
    path = Path(path).expanduser().resolve()
    spec = load_scene_file(path)
    if spec.id in SCENES:
        entry = SCENES.get(spec.id)
        if path in (entry.path, scene_file(spec.id).resolve()):
            return spec.id
        where = entry.path or "the shipped scenes"
        raise SceneFileError(
            f"{path}: field 'id': {spec.id!r} is already a scene (from {where}); "
            "give this one an id of its own"
        )
    SCENES.register(spec.id, SceneEntry(spec.id, spec.kind, path))
    return spec.id


def use_scene(scene: str) -> str:
    """The scene id ``--scene`` means: a registered id as it is, or the id of a scene file of
    one's own, which is registered (:func:`register_scene_file`).

    Raises:
        ConfigError: an unknown id. SceneFileError: a file that does not load or validate.
    """
    if is_scene_file(scene):
        return register_scene_file(scene)
    if scene not in SCENES and is_floor_plan(scene):
        load_floor_plan(scene)  # its layout files are there
        return scene
    SCENES.get(scene)
    return scene


def scene_file(scene_id: str) -> Path:
    """The file the registered scene ``scene_id`` is built from."""
    entry = SCENES.get(scene_id)
    return entry.path or scene_path(entry.file)


def load_world(scene_id: str, *, width: int = 320, height: int = 240, seed: int = 0) -> World:
    """Build the registered scene ``scene_id`` and reset it with ``seed``.

    Raises:
        ConfigError: unknown scene id. SceneFileError: the scene file does not validate, or it
        is of another kind than the scene is registered as.
    """
    if scene_id not in SCENES and is_floor_plan(scene_id):
        room = floor_plan_room(scene_id)
        world = HOUSEHOLD.build(room.spec, width=width, height=height)
        world.floor_plan = room
        world.reset(seed)
        return world
    entry = SCENES.get(scene_id)
    spec = load_scene_file(scene_file(scene_id))
    if spec.id != scene_id:
        raise SceneFileError(
            f"{spec.path}: field 'id': {spec.id!r} does not match the scene id {scene_id!r}"
        )
    if spec.kind != entry.kind:
        raise SceneFileError(
            f"{spec.path}: field 'kind': {spec.kind!r}, but {scene_id!r} is registered as "
            f"a {entry.kind} scene"
        )
    world = KINDS.get(entry.kind).build(spec, width=width, height=height)
    world.reset(seed)
    return world


__all__ = [
    "is_floor_plan",
    "KINDS",
    "ROOMS",
    "SCENES",
    "SUITES",
    "is_scene_file",
    "kind_of",
    "load_scene_file",
    "load_world",
    "register_kind",
    "register_scene_file",
    "scene_file",
    "use_scene",
]
