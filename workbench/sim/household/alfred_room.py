"""A household room built for one ALFRED record, as AI2-THOR's floor plan would hold it.

An ALFRED record names its room type and what its AI2-THOR scene holds: ``scene_objects`` (the
movable objects lying around, with counts), ``receptacles`` (what the expert's plan visits) and
``sources`` (where each picked object starts). :func:`room_spec` turns these into a scene spec
over the room type's scene file (``kitchen-v1``, ``livingroom-v1``, ``bedroom-v1``,
``bathroom-v1``, as :data:`workbench.sim.registry.ROOMS` maps them): its furniture, and as objects

1. each source object in or on its receptacle (a sliced piece's source is its whole; closed
   containers stay closed, as the room's furniture starts);
2. the task's targets where no source names them (at least two of the target type for Pick Two,
   the movable receptacle for Stack), where that type belongs;
3. the rest of ``scene_objects``, one of each type in turn, up to what the room type holds,
   each where its type belongs in this room and left out of play if a seed finds no room.

No target type starts where the goal wants it (a Pick would be done before it began), and the
extras leave the goal's receptacle free where they can go elsewhere. The spec
depends only on the record's trial, so the annotations of one trial share one world, as they
share one AI2-THOR scene; the seed (:func:`record_seed`) places things. The planner never sees
any of this: it is the environment.
"""

from __future__ import annotations

import zlib
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from workbench.core.errors import ConfigError
from workbench.domain import ALFRED
from workbench.sim.household import rules, schema
from workbench.sim.household.assets import OBJECT_BUILDERS
from workbench.sim.household.schema import SceneSpec
from workbench.sim.scene_file import read_scene_data, scene_path

HOLDERS = (*ALFRED.surfaces, "Cabinet", "Drawer")
"""Where a type goes when the room's scene file does not say: the first that accepts it (open
surfaces first, in the domain's order of preference)."""

SOURCE_ODDS = 1e6
"""A source's odds against each other candidate (tried only when the source has no room)."""


class RoomLayout(BaseModel):
    """What an AI2-THOR scene gives for one record (the record's environment fields)."""

    model_config = ConfigDict(extra="ignore", frozen=True)
    id: str
    scene: str
    """The room type's scene (``livingroom-v1`` for a ``living_room`` record)."""
    room: str
    task_type: str
    scene_objects: dict[str, int] = Field(default_factory=dict)
    receptacles: list[str] = Field(default_factory=list)
    sources: list[tuple[str, str | None]] = Field(default_factory=list)
    pddl_params: dict[str, Any] = Field(default_factory=dict)

    @property
    def trial(self) -> str:
        """The record's trial (annotations ``#0``, ``#1``, … of one trial share a scene)."""
        return self.id.rpartition("#")[0] or self.id


def record_seed(layout: RoomLayout, seed: int = 0) -> int:
    """The reset seed for a record: from its trial and the evaluation's seed."""
    return (zlib.crc32(layout.trial.encode()) + int(seed)) % (2**31)


def _whole(t: str) -> str:
    return rules.source_of_sliced(t) or t


class _Builder:
    def __init__(self, base: SceneSpec, layout: RoomLayout) -> None:
        self.base, self.layout = base, layout
        self.furn_types = {f.type for f in base.furniture}
        self.belongs: dict[str, list[str]] = {}
        for o in base.objects:
            row = self.belongs.setdefault(o.type, [])
            row.extend(c for c in o.candidates if c not in row)
        p = layout.pddl_params
        self.target = _whole(str(p.get("object_target") or ""))
        self.parent = str(p.get("parent_target") or "")
        self.mrecep = str(p.get("mrecep_target") or "")
        self.objects: list[dict[str, Any]] = []

    def _type_of(self, c: str) -> str:
        for f in self.base.furniture:
            if f.id == c:
                return f.type
        return c

    def candidates(self, typ: str, extra: bool = False) -> list[str]:
        """Where ``typ`` belongs here; never where the goal wants a target type, nor an extra
        where it would crowd the goal's receptacle."""
        cands = [c for c in self.belongs.get(typ, []) if rules.accepts(self._type_of(c), typ)] or [
            h for h in HOLDERS if h in self.furn_types and rules.accepts(h, typ)
        ]
        if (extra or typ in (self.target, self.mrecep)) and self.parent:
            cands = [c for c in cands if self._type_of(c) != self.parent] or cands
        return cands

    def add(self, typ: str, where: str | None, optional: bool) -> None:
        if typ not in OBJECT_BUILDERS or not rules.is_pickupable(typ):
            raise ConfigError(f"record {self.layout.id}: the workbench has no {typ}")
        cands = self.candidates(typ, extra=optional)
        row: dict[str, Any] = {"type": typ, "candidates": cands}
        if where is not None and where in self.furn_types and rules.accepts(where, typ):
            # where it starts, almost surely; where it belongs if that has no room for it
            rest = [c for c in cands if self._type_of(c) != where]
            row["candidates"] = [where, *rest]
            if rest:
                row["weights"] = [SOURCE_ODDS] + [1.0] * len(rest)
        if not row["candidates"]:
            raise ConfigError(
                f"record {self.layout.id}: nothing in a {self.layout.room} here holds a {typ}"
            )
        if optional:
            row["optional"] = True
        self.objects.append(row)

    def count(self, typ: str) -> int:
        return sum(1 for o in self.objects if o["type"] == typ)

    def build(self) -> list[dict[str, Any]]:
        lay = self.layout
        for r in lay.receptacles:
            if not rules.is_pickupable(r) and r not in self.furn_types:
                raise ConfigError(f"record {lay.id}: the {lay.scene} room has no {r}")
        for typ, where in lay.sources:
            self.add(_whole(typ), where, optional=False)
        if self.target:
            need = 2 if lay.task_type == "Pick Two" else 1
            while self.count(self.target) < need:
                self.add(self.target, None, optional=False)
        for t in [self.mrecep, *lay.receptacles]:
            if t and rules.is_pickupable(t) and self.count(t) == 0:
                self.add(t, None, optional=False)
        cap = max(len(self.base.objects), len(self.objects))
        left = {
            t: n - self.count(t)
            for t, n in sorted(lay.scene_objects.items())
            if t in OBJECT_BUILDERS and rules.is_pickupable(t) and self.candidates(t)
        }
        while len(self.objects) < cap and any(n > 0 for n in left.values()):
            for t in left:
                if left[t] > 0 and len(self.objects) < cap:
                    self.add(t, None, optional=True)
                    left[t] -= 1
        return self.objects


def room_spec(base: SceneSpec, layout: RoomLayout) -> SceneSpec:
    """The scene spec of ``layout``'s room over its room type's ``base`` spec.

    Raises:
        ConfigError: the record names a type or receptacle the workbench cannot build.
    """
    objects = _Builder(base, layout).build()
    data = base.model_dump(mode="json", exclude={"objects"})
    data["objects"] = objects
    data["description"] = f"{base.description.rstrip('.')}; set up for ALFRED record {layout.id}."
    return schema.validate(data, Path(base.path or f"{base.id}.yaml"))


def spec_key(spec: SceneSpec) -> str:
    """Equal for specs that build the same world (one world per key can be reused)."""
    return spec.model_dump_json(exclude={"description"})


def layouts_of(records: Sequence[Mapping[str, Any]]) -> list[RoomLayout]:
    return [RoomLayout.model_validate(dict(r)) for r in records]


def _layout(layout: dict[str, Any] | RoomLayout) -> RoomLayout:
    return layout if isinstance(layout, RoomLayout) else RoomLayout.model_validate(layout)


class RoomWorlds:
    """Worlds for records, one kept per room type and reused while the room is the same.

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
        spec = room_spec(base_spec(layout.scene), layout)
        key = spec_key(spec)
        kept = self._kept.get(layout.scene)
        if kept is not None and kept[0] == key:
            return kept[1]
        if kept is not None:
            kept[1].close()
        world = KitchenWorld(spec, width=self.width, height=self.height)
        self.built += 1
        self._kept[layout.scene] = (key, world)
        return world

    def close(self) -> None:
        for _, world in self._kept.values():
            world.close()
        self._kept.clear()


_BASES: dict[str, SceneSpec] = {}


def base_spec(scene_id: str) -> SceneSpec:
    """A room type's scene file, validated (read once per process)."""
    if scene_id not in _BASES:
        path = scene_path(scene_id)
        _BASES[scene_id] = schema.validate(read_scene_data(path), path)
    return _BASES[scene_id]


__all__ = [
    "HOLDERS",
    "RoomLayout",
    "RoomWorlds",
    "base_spec",
    "layouts_of",
    "record_seed",
    "room_spec",
    "spec_key",
]
