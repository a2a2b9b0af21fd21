"""A household room for one ALFRED record: the floor plan it was recorded in, as it starts.

An ALFRED record names its AI2-THOR floor plan (``scene``, e.g. ``FloorPlan219``) and how the
plan starts in its trajectory: ``object_poses``, ``init_action``, ``object_toggles`` and
``dirty_and_empty``. :func:`room_spec` builds that room from ALFRED's layout files
(:mod:`workbench.sim.household.floorplan`): receptacles where ALFRED has them, the record's
objects at their recorded positions, the agent at its recorded start. The annotations of one
trial share one world, as they share one AI2-THOR scene. The planner never sees any of this: it
is the environment.
"""

from __future__ import annotations

import zlib
from collections.abc import Mapping, Sequence
from dataclasses import replace
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from workbench.core.errors import ConfigError
from workbench.sim.bullet_scene import release_freed_memory
from workbench.sim.household.floorplan import BuiltRoom, floor_plan_room, thor_position
from workbench.sim.household.schema import SceneSpec


class RoomLayout(BaseModel):
    """What an AI2-THOR scene gives for one record (the record's environment fields)."""

    model_config = ConfigDict(extra="ignore", frozen=True)
    id: str
    scene: str
    """The scene the record runs in: its floor plan (``FloorPlan219``)."""
    floor_plan: str
    """The AI2-THOR floor plan the record was recorded in (``FloorPlan219``)."""
    room: str
    task_type: str
    pddl_params: dict[str, Any] = Field(default_factory=dict)
    object_poses: list[dict[str, Any]] = Field(default_factory=list)
    init_action: dict[str, Any] = Field(default_factory=dict)
    object_toggles: list[dict[str, Any]] = Field(default_factory=list)
    dirty_and_empty: bool = False
    expert_path_length: int | None = None
    layouts: str | None = None
    """The folder of layout files to build the floor plan from first (an ALFRED clone's
    ``gen/layouts/``, when the record was read from it); the shipped ones otherwise."""

    @property
    def trial(self) -> str:
        """The record's trial (annotations ``#0``, ``#1``, … of one trial share a scene)."""
        return self.id.rpartition("#")[0] or self.id


def record_seed(layout: RoomLayout, seed: int = 0) -> int:
    """The reset seed for a record: from its trial and the evaluation's seed."""
    return (zlib.crc32(layout.trial.encode()) + int(seed)) % (2**31)


def built_room(layout: RoomLayout) -> BuiltRoom:
    """The record's floor plan, set up as the record starts.

    Raises:
        ConfigError: the floor plan is unknown or an object cannot be built (naming the record).
    """
    if not layout.object_poses:
        raise ConfigError(f"record {layout.id}: no object_poses to set its room up from")
    key = layout.model_dump_json(exclude={"id", "expert_path_length"})
    hit = _BUILT.get(key)
    if hit is None:
        try:
            room = floor_plan_room(layout.floor_plan, layout.model_dump(), directory=layout.layouts)
        except ConfigError as e:
            msg = str(e)
            raise ConfigError(msg if layout.id in msg else f"record {layout.id}: {msg}") from None
        if len(_BUILT) >= _BUILT_KEPT:
            _BUILT.pop(next(iter(_BUILT)))
        _BUILT[key] = hit = (layout.id, room)
    built_for, room = hit
    if built_for == layout.id:
        return room
    # another annotation of the same trial: the same room, said to be set up for this record
    said = room.spec.description.replace(f"record {built_for}", f"record {layout.id}")
    return replace(room, spec=room.spec.model_copy(update={"description": said}))


_BUILT: dict[str, tuple[str, BuiltRoom]] = {}
"""The rooms built last, by what they were built from (the annotations of one trial, run one
after another, share one)."""

_BUILT_KEPT = 4


def room_spec(layout: RoomLayout) -> SceneSpec:
    """The scene spec of ``layout``'s room (see :func:`built_room`)."""
    return built_room(layout).spec


def room_block(world: Any) -> dict[str, Any] | None:
    """What a floor plan world holds as it stands (call it right after a reset): its floor
    plan, every furniture piece and every object in play with AI2-THOR positions (metres, y up)
    and, for an object, the id of what holds it; ``None`` for a world of no floor plan."""
    room: BuiltRoom | None = getattr(world, "floor_plan", None)
    if room is None:
        return None
    fp, sc, st = room.plan, world.scene, world.state
    furniture = [
        {
            "id": f.id,
            "type": f.type,
            "position": thor_position(fp, sc.furniture_aabb_centre(f.id)),
            **({"thor_id": room.furniture_thor[f.id]} if f.id in room.furniture_thor else {}),
        }
        for f in world.spec.furniture
    ]
    objects = [
        {
            "id": oid,
            "type": o.type,
            "position": thor_position(fp, sc.pose(oid)[0]),
            "parent": o.parent,
            **({"thor_name": room.objects_thor[oid]} if oid in room.objects_thor else {}),
        }
        for oid, o in st.objects.items()
        if o.active
    ]
    return {"floor_plan": fp.name, "furniture": furniture, "objects": objects}


def spec_key(spec: SceneSpec) -> str:
    """Equal for specs that build the same world (one world per key can be reused)."""
    return spec.model_dump_json(exclude={"description"})


def layouts_of(records: Sequence[Mapping[str, Any]]) -> list[RoomLayout]:
    return [RoomLayout.model_validate(dict(r)) for r in records]


def _layout(layout: dict[str, Any] | RoomLayout) -> RoomLayout:
    return layout if isinstance(layout, RoomLayout) else RoomLayout.model_validate(layout)


class RoomWorlds:
    """Worlds for records, one kept per room type and reused while the room is the same.

    (One per room type, not per floor plan: a worker of ``eval alfred`` holds at most four.)

    ``get`` returns a world of the layout's room, not yet reset (reset it with
    :func:`record_seed`); a different room of the same type closes the one kept before.
    """

    def __init__(self, *, width: int = 320, height: int = 240) -> None:
        self.width, self.height = width, height
        self._kept: dict[str, tuple[str, Any]] = {}
        self.built = 0

    @staticmethod
    def seed(layout: dict[str, Any] | RoomLayout, seed: int = 0) -> int:
        return record_seed(_layout(layout), seed)

    def get(self, layout: dict[str, Any] | RoomLayout) -> Any:
        from workbench.sim.household.world import KitchenWorld

        layout = _layout(layout)
        room = built_room(layout)
        spec = room.spec
        key = spec_key(spec)
        kept = self._kept.get(layout.room)
        if kept is not None and kept[0] == key:
            return kept[1]
        if kept is not None:
            kept[1].close()
            release_freed_memory()
        world = KitchenWorld(spec, width=self.width, height=self.height)
        world.floor_plan = room
        self.built += 1
        self._kept[layout.room] = (key, world)
        return world

    def close(self) -> None:
        for _, world in self._kept.values():
            world.close()
        self._kept.clear()


__all__ = [
    "RoomLayout",
    "RoomWorlds",
    "built_room",
    "layouts_of",
    "record_seed",
    "room_block",
    "room_spec",
    "spec_key",
]
