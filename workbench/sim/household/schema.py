"""The scene file format: pydantic models, loading, and checks that name the bad field.

A scene file (``scenes/<id>.yaml``) describes a room, its furniture (boxes generated into URDF,
with doors, drawers and placement regions), the pickupable objects with the receptacles each may
start in, and the randomisation ranges a seed draws from. ``scenes/_template.yaml`` documents
every field. Loading validates the structure (unknown keys are errors) and the references
(candidate receptacles exist and accept the object type, openable furniture has a door).

Local furniture frame used throughout: origin at the footprint centre on the furniture's base
plane, ``+x`` (called *forward*) out of the front face, ``+y`` (called *right*) to the right of a
person standing in front of it and facing it, ``+z`` up.
"""

from __future__ import annotations

import re
import types
import typing
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, PrivateAttr, ValidationError, field_validator

from workbench.core.errors import SceneFileError
from workbench.sim.household import rules

FurnitureModel = Literal[
    "slab",
    "cabinet",
    "drawer",
    "table",
    "shelf",
    "sink",
    "basin",
    "bin",
    "faucet",
    "burner",
    "coffee_machine",
    "lamp",
    "sofa",
    "armchair",
    "ottoman",
    "bed",
    "dresser",
    "tv_stand",
    "television",
    "toilet",
    "bathtub",
    "cart",
    "towel_holder",
    "paper_hanger",
]
"""How a furniture piece is built from boxes (see :mod:`workbench.sim.household.furniture` and
:mod:`workbench.sim.household.furniture_home`)."""

DEFAULT_MODELS: dict[str, str] = {
    "CounterTop": "slab",
    "Cabinet": "cabinet",
    "Fridge": "cabinet",
    "Microwave": "cabinet",
    "Safe": "cabinet",
    "Drawer": "drawer",
    "DiningTable": "table",
    "SideTable": "table",
    "CoffeeTable": "table",
    "Desk": "table",
    "Dresser": "dresser",
    "Shelf": "shelf",
    "Sink": "sink",
    "SinkBasin": "basin",
    "GarbageCan": "bin",
    "Faucet": "faucet",
    "StoveBurner": "burner",
    "CoffeeMachine": "coffee_machine",
    "DeskLamp": "lamp",
    "FloorLamp": "lamp",
    "Sofa": "sofa",
    "ArmChair": "armchair",
    "Ottoman": "ottoman",
    "Bed": "bed",
    "TVStand": "tv_stand",
    "Television": "television",
    "Toilet": "toilet",
    "Bathtub": "bathtub",
    "BathtubBasin": "basin",
    "Cart": "cart",
    "HandTowelHolder": "towel_holder",
    "TowelHolder": "towel_holder",
    "ToiletPaperHanger": "paper_hanger",
}
"""The model used when a furniture entry names none."""

Positive = Annotated[float, Field(gt=0)]
Unit = Annotated[float, Field(ge=0, le=1)]
Range = tuple[float, float]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


def _check_range(v: Range) -> Range:
    if v[0] > v[1]:
        raise ValueError(f"range [{v[0]}, {v[1]}] has its low end above its high end")
    return v


class RoomSpec(_Strict):
    """The floor and the four walls."""

    width: Positive
    """Extent along world x, metres (the floor spans ``0..width``)."""
    depth: Positive
    """Extent along world y, metres (``0..depth``)."""
    wall_height: Positive = 2.4
    floor_color: tuple[Unit, Unit, Unit] = (0.78, 0.7, 0.58)
    wall_color: tuple[Unit, Unit, Unit] = (0.9, 0.9, 0.86)


class AgentSpec(_Strict):
    """The agent body, its head camera and how it walks."""

    radius: Positive = 0.2
    """Body radius; the occupancy grid inflates furniture by this plus ``clearance``."""
    height: Positive = 1.4
    camera_height: Positive = 1.5
    """Height of the egocentric head camera."""
    reach: Positive = 1.5
    """Interaction distance: horizontal metres from the agent's centre to the target."""
    clearance: float = Field(0.04, ge=0)
    step: Positive = 0.05
    """Length of one navigation increment (one teleport of the kinematic body)."""
    speed: Positive = 1.5
    """Nominal walking speed (m/s) that maps increments to the episode clock."""
    grid: Positive = 0.05
    """Cell size of the 2-D occupancy grid."""


class ArticulationSpec(_Strict):
    """A door (revolute) or a drawer (prismatic) on the front face."""

    joint: Literal["revolute", "prismatic"]
    hinge: Literal["left", "right"] = "left"
    """Revolute: the side the hinge is on, as seen by a person facing the front."""
    max_deg: float = Field(90.0, gt=0, le=180)
    """Revolute: opening angle."""
    door_fraction: float = Field(1.0, gt=0, le=1)
    """Revolute: share of the front width the door covers (the rest is a fixed panel)."""
    travel: Positive = 0.4
    """Prismatic: how far the drawer slides out."""
    drawer_height: Positive = 0.18
    """Prismatic: inner height of the drawer box (it sits at the top of the carcass)."""


class RegionSpec(_Strict):
    """A flat area objects can be placed on, in the furniture's local frame."""

    name: str
    center: tuple[float, float, float]
    """``(forward, right, height)`` of the region's centre; height is the supporting surface."""
    size: tuple[Positive, Positive]
    """Extent ``(forward, right)`` in metres."""
    clearance: Positive | None = None
    """Free height above the surface (e.g. to the shelf above); ``null`` is unbounded."""
    inside: bool = False
    """Enclosed by the furniture: hidden when its door or drawer is closed."""
    max_items: int | None = Field(None, ge=1)
    overhang: bool = False
    """Only the object's centre must lie in the region (burners, coffee machine spout)."""
    link: Literal["base", "drawer"] = "base"
    """Which link carries the region (``drawer`` for drawer contents)."""
    walled: bool = False
    """Open-top box (sink basin, bin): contents are seen from above, over its front wall."""


class InitialFurnitureState(_Strict):
    open: bool = False
    on: bool = False


class FurnitureSpec(_Strict):
    """One piece of furniture or an appliance; fixed to the world, possibly articulated."""

    type: str
    """An ALFRED type name (``Fridge``, ``CounterTop``, ``Faucet`` ...)."""
    id: str | None = None
    """Instance id; defaults to ``<type>_<n>`` numbered in file order."""
    model: FurnitureModel | None = None
    """How it is built; defaults by type (see ``DEFAULT_MODELS``)."""
    position: tuple[float, float, float]
    """World ``(x, y, z)`` of the footprint centre; ``z`` is the base height (0 on the floor)."""
    facing_deg: float = 0.0
    """Direction the front faces, degrees from world +x (90 = +y)."""
    size: tuple[Positive, Positive, Positive]
    """``(width, depth, height)``: width along *right*, depth along *forward*."""
    color: tuple[Unit, Unit, Unit] = (0.7, 0.7, 0.7)
    articulation: ArticulationSpec | None = None
    shelves: list[Positive] = Field(default_factory=list)
    """Heights of interior boards (``cabinet``, ``shelf`` and ``cart`` models); each gives a region."""
    regions: list[RegionSpec] | None = None
    """Placement regions; ``null`` derives them from the model."""
    deep: bool = False
    """Derived regions inside a ``cabinet`` reach its whole interior depth (a floor plan's wall
    cabinets hold things where ALFRED recorded them, at the back too); otherwise only the front
    0.3 m, which the agent sees into when the door is open."""
    initial: InitialFurnitureState = Field(default_factory=InitialFurnitureState)
    stand: tuple[float, float] | None = None
    """World ``(x, y)`` the agent interacts with it from (a floor plan's ALFRED interaction
    pose, a cell of ``floor``); ``null`` lets navigation choose."""


class FloorSpec(_Strict):
    """The floor the agent walks, as cells of a square grid (a floor plan's reachable
    positions): the agent stands only on these, moves between neighbours and turns in quarter
    turns, as ALFRED's agent does."""

    step: Positive = 0.25
    """Distance between neighbouring cells (ALFRED's MoveAhead)."""
    cells: list[tuple[float, float]] = Field(min_length=1)
    """World ``(x, y)`` of every cell."""


class ObjectSpec(_Strict):
    """One pickupable object instance and where a seed may put it."""

    type: str
    id: str | None = None
    candidates: list[str] = Field(min_length=1)
    """Receptacles it may start in: furniture ids or furniture types (any instance)."""
    weights: list[Annotated[float, Field(gt=0)]] | None = None
    """Relative odds for ``candidates`` (same length); default uniform."""
    dirty: bool = False
    """Starts dirty (only meaningful for cleanable types)."""
    color: tuple[Unit, Unit, Unit] | None = None
    """Override of the type's colour."""
    optional: bool = False
    """Left out of play (not an error) when a seed finds no room for it in any candidate."""
    at: tuple[float, float, float] | None = None
    """Where it starts, as a recorded scene has it: world ``(x, y)`` and the recorded height.
    It goes to the free spot nearest that point on the first candidate (its region nearest that
    height), before any draw by the seed."""


class AgentStartSpec(_Strict):
    x: Range
    y: Range
    yaw_deg: Range = (-180.0, 180.0)

    @field_validator("x", "y", "yaw_deg")
    @classmethod
    def _ordered(cls, v: Range) -> Range:
        return _check_range(v)


class RandomisationSpec(_Strict):
    """What a seed changes at ``reset``."""

    agent_start: AgentStartSpec
    """Box the agent's start position is drawn from (re-drawn until the cell is free)."""
    object_yaw_deg: Range = (-10.0, 10.0)
    """Yaw jitter of objects relative to their receptacle."""
    dirty_probability: Unit = 0.0
    """Chance that a cleanable object not marked ``dirty`` starts dirty anyway."""

    @field_validator("object_yaw_deg")
    @classmethod
    def _ordered(cls, v: Range) -> Range:
        return _check_range(v)


class SceneSpec(_Strict):
    """A whole scene file."""

    kind: Literal["household"] = "household"
    """The scene kind (a household scene file may leave it out)."""
    id: str
    description: str
    rules: list[str]
    """Plain-language rules, rendered into the planner's prompts as a bullet list."""
    room: RoomSpec
    agent: AgentSpec = Field(default_factory=AgentSpec)
    furniture: list[FurnitureSpec] = Field(min_length=1)
    objects: list[ObjectSpec] = Field(min_length=1)
    randomisation: RandomisationSpec
    floor: FloorSpec | None = None
    """The walkable floor as a grid of cells (floor plans); ``null`` walks free floor."""

    _path: Path | None = PrivateAttr(default=None)

    @property
    def path(self) -> Path | None:
        """The file the spec was loaded from."""
        return self._path

    def furniture_by_id(self) -> dict[str, FurnitureSpec]:
        return {f.id: f for f in self.furniture if f.id}

    def rules_text(self) -> str:
        return "\n".join(f"- {r}" for r in self.rules)


# --------------------------------------------------------------------------- loading


def validate(data: dict[str, Any], path: Path) -> SceneSpec:
    """Validate a household scene file's fields; any problem is a :class:`SceneFileError`
    naming the file and the field."""
    try:
        spec = SceneSpec.model_validate(data)
    except ValidationError as e:
        raise SceneFileError(f"{path}: {_describe(e)}") from None
    spec._path = path
    _assign_ids(spec)
    _check_references(spec, path)
    return spec


def _fmt_loc(loc: tuple[Any, ...]) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out or "(top level)"


def _unwrap(annotation: Any) -> Any:
    """The model class inside ``X | None``, ``list[X]`` or ``Annotated[X, ...]``, if any."""
    origin = typing.get_origin(annotation)
    if origin is Annotated:
        return _unwrap(typing.get_args(annotation)[0])
    if origin in (typing.Union, types.UnionType):
        for arg in typing.get_args(annotation):
            found = _unwrap(arg)
            if found is not None:
                return found
        return None
    if origin in (list, tuple):
        args = typing.get_args(annotation)
        return _unwrap(args[0]) if args else None
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    return None


def _allowed_fields(loc: tuple[Any, ...]) -> list[str]:
    model: Any = SceneSpec
    for part in loc:
        if isinstance(part, int):
            continue
        field = model.model_fields.get(part)
        if field is None:
            return []
        model = _unwrap(field.annotation)
        if model is None:
            return []
    return list(model.model_fields)


def _describe(err: ValidationError) -> str:
    parts = []
    for e in err.errors()[:4]:
        loc = tuple(e["loc"])
        if e["type"] == "extra_forbidden":
            allowed = ", ".join(_allowed_fields(loc[:-1]))
            parts.append(f"field '{_fmt_loc(loc)}': unknown field (allowed: {allowed})")
        elif e["type"] == "missing":
            parts.append(f"field '{_fmt_loc(loc)}': required field is missing")
        else:
            msg = re.sub(r"^Value error, ", "", e["msg"])
            parts.append(f"field '{_fmt_loc(loc)}': {msg} (got {e.get('input')!r})")
    more = len(err.errors()) - 4
    if more > 0:
        parts.append(f"... and {more} more")
    return "; ".join(parts)


def _assign_ids(spec: SceneSpec) -> None:
    counters: dict[str, int] = {}
    taken = {x.id for x in [*spec.furniture, *spec.objects] if x.id}
    for item in [*spec.furniture, *spec.objects]:
        if item.id:
            continue
        n = counters.get(item.type, 0)
        while True:
            n += 1
            cand = f"{item.type}_{n}"
            if cand not in taken:
                break
        counters[item.type] = n
        item.id = cand
        taken.add(cand)


def _fail(path: Path, field: str, msg: str) -> SceneFileError:
    return SceneFileError(f"{path}: field '{field}': {msg}")


def _check_references(spec: SceneSpec, path: Path) -> None:
    seen: dict[str, str] = {}
    id_re = re.compile(r"^[A-Za-z][A-Za-z0-9]*_[0-9]+$")
    groups = [("furniture", spec.furniture), ("objects", spec.objects)]
    for group, items in groups:
        for i, item in enumerate(items):
            where = f"{group}[{i}]"
            if item.id in seen:
                raise _fail(path, f"{where}.id", f"duplicate id {item.id!r} (also {seen[item.id]})")
            if not id_re.match(item.id or ""):
                raise _fail(path, f"{where}.id", f"{item.id!r} is not of the form <Type>_<n>")
            seen[item.id] = where
            if item.type not in rules.SCENE_TYPES:
                raise _fail(
                    path,
                    f"{where}.type",
                    f"{item.type!r} is not an ALFRED object type (see DOMAIN.md §4, e.g. "
                    "Fridge, CounterTop, Apple)",
                )
    for i, f in enumerate(spec.furniture):
        where = f"furniture[{i}]"
        if rules.is_pickupable(f.type):
            raise _fail(path, f"{where}.type", f"{f.type!r} is pickupable: list it under 'objects'")
        if f.model is None:
            if f.type not in DEFAULT_MODELS:
                allowed = ", ".join(typing.get_args(FurnitureModel))
                raise _fail(
                    path,
                    f"{where}.model",
                    f"no default model for {f.type!r}; set one of: {allowed}",
                )
            f.model = DEFAULT_MODELS[f.type]  # type: ignore[assignment]
        if rules.is_openable(f.type) and f.articulation is None:
            raise _fail(
                path, f"{where}.articulation", f"{f.type} is openable and needs a door or drawer"
            )
        if not rules.is_openable(f.type) and f.articulation is not None:
            raise _fail(path, f"{where}.articulation", f"{f.type} is not openable in ALFRED")
        if f.model == "drawer" and f.articulation and f.articulation.joint != "prismatic":
            raise _fail(
                path, f"{where}.articulation.joint", "a drawer model needs joint: prismatic"
            )
        if f.model == "cabinet" and f.articulation and f.articulation.joint != "revolute":
            raise _fail(
                path, f"{where}.articulation.joint", "a cabinet model needs joint: revolute"
            )
        if f.initial.on and not rules.is_toggleable(f.type):
            raise _fail(path, f"{where}.initial.on", f"{f.type} is not toggleable")
        if f.initial.open and not rules.is_openable(f.type):
            raise _fail(path, f"{where}.initial.open", f"{f.type} is not openable")
        if f.shelves and f.model not in ("cabinet", "shelf", "cart"):
            raise _fail(
                path, f"{where}.shelves", "only the cabinet, shelf and cart models have shelves"
            )
        for s, h in enumerate(f.shelves):
            if h >= f.size[2]:
                raise _fail(
                    path, f"{where}.shelves[{s}]", f"{h} is not below the height {f.size[2]}"
                )
    furniture = spec.furniture_by_id()
    types_present = {f.type for f in spec.furniture}
    for i, o in enumerate(spec.objects):
        where = f"objects[{i}]"
        if not rules.is_pickupable(o.type) or rules.is_sliced_piece(o.type):
            raise _fail(
                path,
                f"{where}.type",
                f"{o.type!r} is not a pickupable whole object (sliced pieces are generated)",
            )
        if o.weights is not None and len(o.weights) != len(o.candidates):
            raise _fail(
                path,
                f"{where}.weights",
                f"has {len(o.weights)} entries for {len(o.candidates)} candidates",
            )
        for j, c in enumerate(o.candidates):
            if c in furniture:
                rtype = furniture[c].type
            elif c in types_present:
                rtype = c
            else:
                known = ", ".join(sorted(furniture))
                raise _fail(
                    path,
                    f"{where}.candidates[{j}]",
                    f"{c!r} is neither a furniture id nor a furniture type in this scene (ids: {known})",
                )
            if not rules.accepts(rtype, o.type):
                raise _fail(
                    path,
                    f"{where}.candidates[{j}]",
                    f"{c!r} ({rtype}) does not accept {o.type} in ALFRED",
                )
