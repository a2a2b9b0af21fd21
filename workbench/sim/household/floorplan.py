"""ALFRED's 120 floor plans as household scene specs, built from ALFRED's own layout files.

A floor plan's files (ALFRED's ``gen/layouts/``, shipped in ``workbench/data/floorplans/`` with
ALFRED's licence; :func:`layout_dirs` says where they are looked for) give every
receptacle with its position (in its AI2-THOR id ``Type|x|y|z``) and the pose the agent
interacts from (``-openable.json``), the fixed objects the demonstrations touched
(``-interacted.json``: burners, coffee machines, basins, bins, lamps, ...), the object types present
(``-objects.json``) and the reachable floor (``-layout.npy``, AI2-THOR's 0.25 m grid). An ALFRED
record adds where each movable object starts (``object_poses``), where the agent starts
(``init_action``), the lamps' switches (``object_toggles``) and whether dirtyable things start
dirty (``dirty_and_empty``).

:func:`floor_plan_spec` turns these into a :class:`~workbench.sim.household.schema.SceneSpec`:

- every receptacle and fixed object at its position (AI2-THOR ``(x, z)`` become world ``(x, y)``
  shifted by :attr:`FloorPlan.origin`; AI2-THOR's up ``y`` is world ``z``), facing the pose the
  agent interacts from (or the nearest reachable cell), with the shape, size and articulation the
  household's hand-made rooms give its type (:func:`prototypes`); pieces that would overlap at the
  same height are pushed apart, and a counter or table grows to hold the objects recorded on it;
- a sink brings its basin and faucet, a bathtub its basin, as the hand-made rooms lay them out;
- a lamp that ``-objects.json`` names but no file locates stands on a desk or table (a desk lamp)
  or beside a seat (a floor lamp), so that an Examine can be done;
- each movable object at its recorded position, on or in the receptacle that holds it there (the
  one whose footprint holds it at the nearest height below it), closed containers closed;
- the floor and walls around the reachable grid and the furniture; the agent at ``init_action``.

Types that only decorate (windows, paintings, light switches, house plants, curtains, ...) are
left out: nothing is asked of them and they could only be in the way. Without a record (a typed
instruction in ``FloorPlanN``) one object of each movable type of ``-objects.json`` starts on a
receptacle that accepts it, drawn by the seed.
"""

from __future__ import annotations

import json
import math
import os
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from workbench.core.errors import ConfigError
from workbench.sim.household import rules, schema
from workbench.sim.household.assets import OBJECT_BUILDERS
from workbench.sim.household.schema import DEFAULT_MODELS, SceneSpec

ROOM_TYPES = {
    "kitchen": range(1, 31),
    "living_room": range(201, 231),
    "bedroom": range(301, 331),
    "bathroom": range(401, 431),
}
"""ALFRED's room types and their floor plan numbers."""

TEMPLATES = ("kitchen-v1", "livingroom-v1", "bedroom-v1", "bathroom-v1")
"""The hand-made rooms whose furniture gives each type its shape and size."""

GRID = 0.25
"""AI2-THOR's navigation grid (metres)."""

MARGIN = 0.6
"""Floor beyond the outermost reachable cell or furniture, to the walls."""

SURFACES = ("CounterTop", "DiningTable", "CoffeeTable", "SideTable", "Desk", "Dresser", "TVStand")
"""Open tops (their regions follow their size)."""

GROWN = (*SURFACES, "Cabinet", "Drawer", "Shelf", "Fridge", "Sofa", "ArmChair", "Bed", "Ottoman")
"""What grows to hold the objects recorded on or in it."""

SEATS = ("Bed", "Sofa", "ArmChair", "Ottoman")

BASINS = ("Sink", "SinkBasin", "Faucet", "Bathtub", "BathtubBasin")
"""Sinks and bathtubs with what they bring, which keep their size."""

AGENT_HEIGHT = 1.4
"""The agent's body height: pieces whose base is above it (wall cabinets) hang over its head."""


SEGMENT_PAD = 0.2
"""How far a counter segment reaches around the objects it is built for (the widest object's
half footprint and the top's inset)."""

CLEAR = 0.27
"""How near a piece with doors or drawers may come to a reachable cell: the agent's radius (0.2)
and what handles and fronts stick out (0.07), since in AI2-THOR nothing stands where its agent
can stand."""

PLAIN_CLEAR = 0.21
"""How near a piece with nothing sticking out (a counter, a table, a bed) may come to one: the
agent's radius and the floor grid's margin (``floor_grid.MARGIN``)."""

_ID = re.compile(r"^([A-Za-z]+)\|([-+]?[0-9.]+)\|([-+]?[0-9.]+)\|([-+]?[0-9.]+)(?:\|(\w+))?$")


def floor_plans() -> list[str]:
    """All 120 floor plan names, kitchens first."""
    return [f"FloorPlan{n}" for r in ROOM_TYPES.values() for n in r]


def room_type(name: str) -> str | None:
    """ALFRED's room type of a floor plan name (``None`` if it names none)."""
    m = re.fullmatch(r"FloorPlan(\d+)", name)
    if m is None:
        return None
    n = int(m.group(1))
    return next((room for room, r in ROOM_TYPES.items() if n in r), None)


LAYOUT_SUFFIXES = ("-openable.json", "-objects.json", "-layout.npy", "-interacted.json")
"""A floor plan's layout files (``FloorPlanN`` then the suffix); the last is optional."""


def shipped_floorplans_dir() -> Path:
    """The layout files of the 120 floor plans that ship inside the package."""
    return Path(str(resources.files("workbench").joinpath("data", "floorplans")))


def layout_dirs(directory: str | Path | None = None) -> list[Path]:
    """Where a floor plan's layout files are looked for, in order, each file in the first that
    has it: ``directory`` (an ALFRED clone's ``gen/layouts/``, which lacks the
    ``-interacted.json`` files), ``$WORKBENCH_ALFRED_DIR``'s ``floorplans/`` or ``gen/layouts/``,
    then the package's own copy. Folders that do not exist are left out."""
    out: list[Path] = []
    if directory:
        out.append(Path(directory).expanduser())
    env = os.environ.get("WORKBENCH_ALFRED_DIR", "").strip()
    if env:
        out += [Path(env).expanduser() / "floorplans", Path(env).expanduser() / "gen" / "layouts"]
    out.append(shipped_floorplans_dir())
    return [d for d in dict.fromkeys(out) if d.is_dir()]


def default_floorplans_dir() -> Path:
    """The first folder of :func:`layout_dirs` (the package's copy unless
    ``$WORKBENCH_ALFRED_DIR`` names others)."""
    dirs = layout_dirs()
    return dirs[0] if dirs else shipped_floorplans_dir()


def _layout_file(name: str, suffix: str, dirs: Sequence[Path]) -> Path | None:
    return next((d / f"{name}{suffix}" for d in dirs if (d / f"{name}{suffix}").is_file()), None)


@dataclass(frozen=True)
class Piece:
    """One receptacle or fixed object of a floor plan, as its AI2-THOR id gives it."""

    thor_id: str
    type: str
    position: tuple[float, float, float]
    """AI2-THOR ``(x, y, z)``, metres, y up."""
    pose: tuple[float, float, float, float] | None = None
    """Where the agent interacts from: ``(x, z, rotation, horizon)``."""
    part: str | None = None
    """The id's fifth field (``SinkBasin`` of ``Sink|...|SinkBasin``)."""


@dataclass(frozen=True)
class FloorPlan:
    """What ALFRED's layout files say about one floor plan."""

    name: str
    room: str
    pieces: tuple[Piece, ...]
    types: tuple[str, ...]
    cells: np.ndarray = field(repr=False)
    """Reachable ``(x, z)`` on the 0.25 m grid."""

    @property
    def origin(self) -> tuple[float, float]:
        """AI2-THOR ``(x, z)`` of the world's ``(0, 0)`` corner."""
        xs = [*self.cells[:, 0], *(p.position[0] for p in self.pieces)]
        zs = [*self.cells[:, 1], *(p.position[2] for p in self.pieces)]
        return (round(min(xs) - MARGIN, 3), round(min(zs) - MARGIN, 3))

    def to_world(self, x: float, z: float) -> tuple[float, float]:
        ox, oz = self.origin
        return (round(x - ox, 4), round(z - oz, 4))

    def to_thor(self, wx: float, wy: float) -> tuple[float, float]:
        ox, oz = self.origin
        return (round(wx + ox, 4), round(wy + oz, 4))

    def size(self) -> tuple[float, float]:
        xs = [*self.cells[:, 0], *(p.position[0] for p in self.pieces)]
        zs = [*self.cells[:, 1], *(p.position[2] for p in self.pieces)]
        ox, oz = self.origin
        return (round(max(xs) + MARGIN - ox, 3), round(max(zs) + MARGIN - oz, 3))


def _parse_id(key: str) -> tuple[str, tuple[float, float, float], str | None] | None:
    m = _ID.match(key)
    if m is None:
        return None
    return m.group(1), (float(m.group(2)), float(m.group(3)), float(m.group(4))), m.group(5)


@lru_cache(maxsize=256)
def load_floor_plan(name: str, directory: str | None = None) -> FloorPlan:
    """Read a floor plan's layout files.

    Raises:
        ConfigError: the name is not one of the 120, or its files are missing or unreadable.
    """
    room = room_type(name)
    if room is None:
        raise ConfigError(
            f"unknown floor plan {name!r} (ALFRED's are FloorPlan1-30, 201-230, 301-330, 401-430)"
        )
    dirs = layout_dirs(directory)
    where = ", ".join(str(d) for d in dirs) or "none of its folders"
    openable_f, objects_f, cells_f, inter_f = (
        _layout_file(name, suffix, dirs) for suffix in LAYOUT_SUFFIXES
    )
    if openable_f is None or objects_f is None or cells_f is None:
        missing = [
            name + suffix
            for suffix, f in zip(LAYOUT_SUFFIXES, (openable_f, objects_f, cells_f), strict=False)
            if f is None
        ]
        raise ConfigError(f"floor plan {name}: {', '.join(missing)} not found (looked in {where})")
    try:
        openable = json.loads(openable_f.read_text(encoding="utf-8"))
        types = json.loads(objects_f.read_text(encoding="utf-8"))
        cells = np.load(cells_f)
        interacted = json.loads(inter_f.read_text(encoding="utf-8")) if inter_f else {}
    except (OSError, ValueError) as e:
        raise ConfigError(f"floor plan {name}: its layout files cannot be read ({e})") from None
    pieces: dict[str, Piece] = {}
    for key, pose in openable.items():
        parsed = _parse_id(key)
        if parsed is None:
            continue
        typ, pos, part = parsed
        pieces[key] = Piece(key, typ, pos, tuple(float(v) for v in pose), part)  # type: ignore[arg-type]
    for key in interacted:
        parsed = _parse_id(key)
        if parsed is None or key in pieces:
            continue
        typ, pos, part = parsed
        if rules.is_pickupable(typ) or typ not in rules.SCENE_TYPES:
            continue  # a movable object's id says where it was taken: a hint only
        pieces[key] = Piece(key, typ, pos, None, part)
    order = sorted(pieces.values(), key=lambda p: (p.type, p.position))
    return FloorPlan(name, room, tuple(order), tuple(types), np.asarray(cells, dtype=float))


# --------------------------------------------------------------------------- prototypes


@lru_cache(maxsize=1)
def prototypes() -> dict[str, dict[str, Any]]:
    """Per furniture type, the first piece of that type in the hand-made rooms (its model, size,
    articulation, shelves, colour and base height), and the pieces a sink or bathtub brings."""
    from workbench.sim.scene_file import read_scene_data, scene_path

    out: dict[str, dict[str, Any]] = {}
    for sid in TEMPLATES:
        path = scene_path(sid)
        spec = schema.validate(read_scene_data(path), path)
        by_id = spec.furniture_by_id()
        for f in spec.furniture:
            if f.type in out:
                continue
            d = f.model_dump(mode="json", exclude={"id", "position", "facing_deg"})
            d["z"] = f.position[2]
            d["companions"] = []
            out[f.type] = d
        for host, guests in (("Sink", ("SinkBasin", "Faucet")), ("Bathtub", ("BathtubBasin",))):
            hf = next((f for f in by_id.values() if f.type == host), None)
            if hf is None or out[host]["companions"]:
                continue
            yaw = math.radians(hf.facing_deg)
            fwd, right = (
                np.array([math.cos(yaw), math.sin(yaw)]),
                np.array([math.sin(yaw), -math.cos(yaw)]),
            )
            for g in by_id.values():
                if g.type not in guests:
                    continue
                off = np.asarray(g.position[:2]) - np.asarray(hf.position[:2])
                gd = g.model_dump(mode="json", exclude={"id", "position", "facing_deg"})
                gd["offset"] = (float(off @ fwd), float(off @ right), g.position[2])
                out[host]["companions"].append(gd)
    return out


# --------------------------------------------------------------------------- the builder


def _snap(deg: float) -> float:
    return float((round(deg / 90.0) * 90) % 360)


def _overlap(a: Sequence[float], b: Sequence[float], margin: float) -> bool:
    """Whether two footprints ``(x0, y0, x1, y1)`` overlap by more than ``margin`` on both
    axes."""
    return min(a[2], b[2]) - max(a[0], b[0]) > margin and min(a[3], b[3]) - max(a[1], b[1]) > margin


@dataclass
class _Item:
    """A furniture piece being laid out (world frame, before validation)."""

    type: str
    thor_id: str | None
    xy: np.ndarray
    z: float
    facing: float
    width: float
    depth: float
    height: float
    proto: dict[str, Any]
    pose_xy: np.ndarray | None = None
    anchored: bool = False
    id: str = ""
    home: np.ndarray | None = None
    """Where ALFRED has it (world ``(x, y)``), for pieces of the layout files."""

    def axes(self) -> tuple[np.ndarray, np.ndarray]:
        yaw = math.radians(self.facing)
        return (
            np.array([math.cos(yaw), math.sin(yaw)]),
            np.array([math.sin(yaw), -math.cos(yaw)]),
        )

    def band(self) -> tuple[float, float]:
        if self.proto.get("model") in ("slab", "table"):
            return (self.z + self.height - 0.05, self.z + self.height)
        return (self.z, self.z + self.height)

    def rect(self) -> tuple[float, float, float, float]:
        """World axis-aligned footprint ``(x0, y0, x1, y1)`` (facings are multiples of 90°)."""
        f, r = self.axes()
        hx = abs(f[0]) * self.depth / 2 + abs(r[0]) * self.width / 2
        hy = abs(f[1]) * self.depth / 2 + abs(r[1]) * self.width / 2
        return (self.xy[0] - hx, self.xy[1] - hy, self.xy[0] + hx, self.xy[1] + hy)

    def contains(self, xy: np.ndarray, pad: float = 0.0) -> float:
        """Horizontal distance from ``xy`` to the footprint (0 inside)."""
        x0, y0, x1, y1 = self.rect()
        dx = max(x0 - pad - xy[0], 0.0, xy[0] - x1 - pad)
        dy = max(y0 - pad - xy[1], 0.0, xy[1] - y1 - pad)
        return math.hypot(dx, dy)

    def top(self) -> float:
        return self.z + self.height

    def set_rect(self, box: Sequence[float]) -> None:
        """Take the world axis-aligned footprint ``box`` (``x0, y0, x1, y1``)."""
        f, _ = self.axes()
        ex, ey = box[2] - box[0], box[3] - box[1]
        self.xy = np.array([(box[0] + box[2]) / 2, (box[1] + box[3]) / 2])
        self.depth, self.width = (ex, ey) if abs(f[0]) > 0.5 else (ey, ex)


class _Layout:
    def __init__(self, fp: FloorPlan) -> None:
        self.fp = fp
        self.protos = prototypes()
        self.cells = np.array([fp.to_world(x, z) for x, z in fp.cells])
        self.items: list[_Item] = []
        self.left_out: set[str] = set()

    def _facing(self, xy: np.ndarray, pose_xy: np.ndarray | None) -> float:
        target = pose_xy
        if target is None and len(self.cells):
            target = self.cells[int(np.argmin(np.linalg.norm(self.cells - xy, axis=1)))]
        if target is None or np.allclose(target, xy):
            return 0.0
        d = target - xy
        return _snap(math.degrees(math.atan2(d[1], d[0])))

    def _stacked(self, p: Piece) -> list[Piece]:
        """Pieces of its type above or below it (the boards of one shelf, a drawer column)."""
        return [
            q
            for q in self.fp.pieces
            if q.type == p.type
            and q is not p
            and math.hypot(q.position[0] - p.position[0], q.position[2] - p.position[2]) < 0.3
            and abs(q.position[1] - p.position[1]) > 0.1
        ]

    def _vertical(self, p: Piece, proto: dict[str, Any]) -> tuple[float, float]:
        """Base height and height of a piece from its AI2-THOR height and its type's shape."""
        y = p.position[1]
        h = float(proto["size"][2])
        z = float(proto["z"])
        stacked = self._stacked(p)
        if p.type == "Shelf":  # AI2-THOR's shelf is one board (of a unit, or on a wall)
            return (0.0, max(0.05, y + 0.02))
        if p.type in ("Cabinet", "Drawer") and stacked:
            gap = min(abs(q.position[1] - y) for q in stacked)
            h = max(0.12, min(h, 0.9 * gap))
            return (max(0.0, y - h / 2), h)
        if p.type == "Drawer":
            return (0.0, max(0.3, y + 0.14))
        if p.type == "Cabinet" and y > 1.2:
            h = min(h, 0.7)
            return (y - h / 2, h)
        if z > 0.0 and y > z + 0.4:  # an appliance on a wall or high shelf
            return (max(0.0, y - h / 2), h)
        return (z, h)

    def add_piece(self, p: Piece) -> None:
        proto = self.protos.get(p.type)
        if proto is None or p.type not in DEFAULT_MODELS and proto.get("model") is None:
            self.left_out.add(p.type)
            return
        xy = np.array(self.fp.to_world(p.position[0], p.position[2]))
        pose_xy = np.array(self.fp.to_world(p.pose[0], p.pose[1])) if p.pose else None
        z, h = self._vertical(p, proto)
        if p.type == "Shelf":
            proto = proto | {"model": "slab", "shelves": [], "regions": None}
        w, d = float(proto["size"][0]), float(proto["size"][1])
        item = _Item(p.type, p.thor_id, xy, z, self._facing(xy, pose_xy), w, d, h, proto, pose_xy)
        item.anchored = p.type in ("CounterTop", "Fridge", "Bed", "Bathtub", "Sink")
        item.home = xy.copy()
        self.items.append(item)
        for g in proto.get("companions", []):
            if g["type"] == "Faucet" and any(
                q.type == "Faucet" and self._near(q, p, 1.2) for q in self.fp.pieces
            ):
                continue
            f, r = item.axes()
            gxy = xy + g["offset"][0] * f + g["offset"][1] * r
            gz = z + g["offset"][2] - float(proto["z"])
            self.items.append(
                _Item(
                    g["type"],
                    None,
                    gxy,
                    gz,
                    item.facing,
                    float(g["size"][0]),
                    float(g["size"][1]),
                    float(g["size"][2]),
                    g | {"z": gz, "companions": []},
                    pose_xy,
                    anchored=True,
                )
            )

    @staticmethod
    def _near(q: Piece, p: Piece, dist: float) -> bool:
        return math.hypot(q.position[0] - p.position[0], q.position[2] - p.position[2]) < dist

    def add_lamps(self) -> None:
        """Lamps that ``-objects.json`` names and no file locates."""
        have = {i.type for i in self.items}
        for lamp, hosts in (("DeskLamp", ("Desk", "SideTable", "Dresser", "DiningTable")),):
            if lamp not in self.fp.types or lamp in have:
                continue
            host = next((i for t in hosts for i in self.items if i.type == t), None)
            if host is None:
                continue
            f, r = host.axes()
            xy = host.xy - 0.25 * host.depth * f + 0.3 * host.width * r
            proto = self.protos[lamp]
            self.items.append(
                _Item(lamp, None, xy, host.top(), host.facing, *proto["size"], proto | {"z": 0})
            )
        if "FloorLamp" in self.fp.types and "FloorLamp" not in have:
            host = next((i for t in SEATS for i in self.items if i.type == t), None)
            proto = self.protos["FloorLamp"]
            if host is not None:
                f, r = host.axes()
                xy = host.xy + (host.width / 2 + 0.3) * r - 0.3 * host.depth * f
            else:
                xy = np.array([MARGIN / 2, MARGIN / 2])
            self.items.append(
                _Item(
                    "FloorLamp", None, xy, 0.0, host.facing if host else 45.0, *proto["size"], proto
                )
            )

    def grow(self, objects: Sequence[tuple[str, np.ndarray, float, int]]) -> None:
        """Counters and tables grow (in their own frame) to hold the objects recorded on them."""
        for item in self.items:
            if item.type not in GROWN:
                continue
            mine = [xy for _, xy, _, k in objects if k >= 0 and self.items[k] is item]
            if not mine:
                continue
            f, r = item.axes()
            offs = np.array([[(p - item.xy) @ f, (p - item.xy) @ r] for p in mine])
            lo = np.minimum(offs.min(axis=0) - 0.12, [-item.depth / 2, -item.width / 2])
            hi = np.maximum(offs.max(axis=0) + 0.12, [item.depth / 2, item.width / 2])
            if item.pose_xy is not None:  # the front stays clear of where the agent stands
                hi[0] = max(item.depth / 2, min(hi[0], (item.pose_xy - item.xy) @ f - 0.35))
            lo = np.maximum(lo, [-1.2, -1.8])
            hi = np.minimum(hi, [1.2, 1.8])
            centre = (lo + hi) / 2
            item.xy = item.xy + centre[0] * f + centre[1] * r
            item.depth, item.width = float(hi[0] - lo[0]), float(hi[1] - lo[1])

    def cut_around_sinks(self) -> None:
        """A counter that reaches over a sink (or a bathtub) ends at its edge, on the side of
        the counter's own point: in AI2-THOR the basin is cut into the counter."""
        for sink in [i for i in self.items if i.type in ("Sink", "Bathtub")]:
            sr = sink.rect()
            for it in self.items:
                if it.type not in SURFACES or it.home is None:
                    continue
                if not _overlap(it.rect(), sr, 0.01):
                    continue
                f, right = it.axes()
                corners = [np.array([x, y]) for x in (sr[0], sr[2]) for y in (sr[1], sr[3])]
                along = [(c - it.xy) @ right for c in corners]
                s0, s1 = min(along), max(along)
                lo, hi = -it.width / 2, it.width / 2
                home = (it.home - it.xy) @ right
                if home <= (s0 + s1) / 2:
                    hi = min(hi, s0)
                else:
                    lo = max(lo, s1)
                if hi - lo < 0.3:
                    continue
                it.xy = it.xy + ((lo + hi) / 2) * right
                it.width = float(hi - lo)

    def lower_under_basins(self) -> None:
        """A cabinet or drawer under a sink's or a bathtub's basin ends below the basin's bottom:
        in AI2-THOR it stands under the basin, and a top that reached into it would hide what
        lies in the basin (and leave no room there)."""
        for basin in [i for i in self.items if i.type in ("SinkBasin", "BathtubBasin")]:
            br = basin.rect()
            for it in self.items:
                if it.type in BASINS or it.type in SURFACES or it.z >= basin.z:
                    continue
                if not _overlap(it.rect(), br, 0.01):
                    continue
                below = basin.z - 0.005 - it.z
                if it.top() > basin.z + 0.005 and below >= min(0.25, 0.5 * it.height):
                    it.height = float(below)

    def add_counter_segments(self, objects: Sequence[tuple[str, np.ndarray, float, int]]) -> None:
        """Objects recorded on a counter that its built rectangle does not hold (AI2-THOR's
        counters run long, round corners and on past a sink) get a counter segment of their own,
        at the counter's height: one around each group of them that no sink, basin or other
        piece at that height cuts through."""
        counters = [i for i in self.items if i.type == "CounterTop"]
        groups: dict[int, list[list[float]]] = {}
        for _typ, xy, _y, k in objects:
            if k < 0 or self.items[k].type != "CounterTop":
                continue
            if any(c.contains(xy) < 0.02 for c in counters):
                continue
            box = [
                xy[0] - SEGMENT_PAD,
                xy[1] - SEGMENT_PAD,
                xy[0] + SEGMENT_PAD,
                xy[1] + SEGMENT_PAD,
            ]
            boxes = groups.setdefault(k, [])
            for other in boxes:
                merged = [
                    min(box[0], other[0]),
                    min(box[1], other[1]),
                    max(box[2], other[2]),
                    max(box[3], other[3]),
                ]
                gap = max(merged[2] - merged[0] - (box[2] - box[0]) - (other[2] - other[0]), 0.0)
                gap = max(gap, merged[3] - merged[1] - (box[3] - box[1]) - (other[3] - other[1]))
                if gap < 0.6 and not self._cuts(merged, self.items[k]):
                    other[:] = merged
                    break
            else:
                if not self._cuts(box, self.items[k]):
                    boxes.append(box)
        for k, boxes in groups.items():
            host = self.items[k]
            f, _ = host.axes()
            for x0, y0, x1, y1 in boxes:
                ex, ey = x1 - x0, y1 - y0
                depth, width = (ex, ey) if abs(f[0]) > 0.5 else (ey, ex)
                self.items.append(
                    _Item(
                        "CounterTop",
                        None,
                        np.array([(x0 + x1) / 2, (y0 + y1) / 2]),
                        host.z,
                        host.facing,
                        width,
                        depth,
                        host.height,
                        host.proto,
                        anchored=True,
                    )
                )

    def _cuts(self, box: Sequence[float], host: _Item) -> bool:
        """Whether a piece other than a counter stands in ``box`` at ``host``'s top."""
        top = host.top()
        for it in self.items:
            if it.type == "CounterTop":
                continue
            z0, z1 = it.band()
            if z1 <= top - 0.04 or z0 >= top - 0.01:
                continue
            if _overlap(it.rect(), box, 0.02):
                return True
        return False

    def separate(self) -> None:
        """Pieces at the same height that overlap are pushed apart (up to 0.4 m each), then
        narrowed; counters, fridges, beds, bathtubs, sinks and the pieces a sink brings stay put."""
        moved = [0.0] * len(self.items)
        for _ in range(12):
            changed = False
            for a in range(len(self.items)):
                for b in range(a + 1, len(self.items)):
                    ia, ib = self.items[a], self.items[b]
                    if ia.anchored and ib.anchored:
                        continue
                    (za0, za1), (zb0, zb1) = ia.band(), ib.band()
                    if za1 <= zb0 + 0.01 or zb1 <= za0 + 0.01:
                        continue
                    ra, rb = ia.rect(), ib.rect()
                    ox = min(ra[2], rb[2]) - max(ra[0], rb[0])
                    oy = min(ra[3], rb[3]) - max(ra[1], rb[1])
                    if ox <= 0.01 or oy <= 0.01:
                        continue
                    axis = 0 if ox < oy else 1
                    over = ox if axis == 0 else oy
                    sign = 1.0 if ib.xy[axis] >= ia.xy[axis] else -1.0
                    for k, it, s in ((a, ia, -sign), (b, ib, sign)):
                        r = it.rect()
                        cap = (r[2 + axis] - r[axis]) / 2 + 0.08  # its own point stays near it
                        if it.anchored or moved[k] >= cap:
                            continue
                        share = over / (1 if ia.anchored or ib.anchored else 2)
                        step = min(share, cap - moved[k])
                        it.xy[axis] += s * step
                        moved[k] += step
                        changed = True
            if not changed:
                break
        for a, ia in enumerate(self.items):  # what is still in the way is narrowed
            for ib in self.items[a + 1 :]:
                (za0, za1), (zb0, zb1) = ia.band(), ib.band()
                if za1 <= zb0 + 0.01 or zb1 <= za0 + 0.01:
                    continue
                if _overlap(ia.rect(), ib.rect(), 0.01):
                    for it in (ia, ib):
                        if not it.anchored:
                            it.width = max(0.3, it.width * 0.6)
                            it.depth = max(0.3, it.depth * 0.8)
        for it in self.items:  # and every piece within 0.1 m of where ALFRED has it
            if it.home is None:
                continue
            d = it.contains(it.home)
            if d > 0.09:
                c = np.clip(it.home, it.rect()[:2], it.rect()[2:])
                it.xy = it.xy + (it.home - c) * (1 - 0.085 / d)

    def fit_under_tops(self) -> None:
        """A cabinet or drawer that stands under a counter, table, desk or dresser top (as
        AI2-THOR's do) ends just below that top instead of reaching into it."""
        for it in self.items:
            if it.type not in ("Cabinet", "Drawer") or it.z >= AGENT_HEIGHT:
                continue
            for host in self.items:
                if host.type not in SURFACES or host.proto.get("model") not in ("slab", "table"):
                    continue
                low = host.band()[0]
                if not (it.z < low - 0.1 and it.top() > low + 0.01):
                    continue
                if _overlap(it.rect(), host.rect(), 0.01):
                    it.height = low - 0.005 - it.z

    def clear_floor(self) -> None:
        """No piece reaches onto the floor ALFRED's agent stands on: a piece below the agent's
        head that comes closer than :data:`CLEAR` (:data:`PLAIN_CLEAR` with no doors or drawers)
        to a reachable cell is cut back on the side that loses least, keeping it within 0.1 m of
        the point ALFRED gives for it and at least 0.25 m deep and wide (a cell it cannot clear that way stays blocked)."""
        cells = self.cells
        if not len(cells):
            return
        for it in self.items:
            if it.z >= AGENT_HEIGHT or it.type in BASINS:
                continue  # over the head; a basin keeps the size its things need
            keep = it.home if it.home is not None else it.xy
            box = list(it.rect())
            clear = CLEAR if it.proto.get("articulation") else PLAIN_CLEAR
            for _ in range(len(cells)):
                dx = np.maximum(np.maximum(box[0] - cells[:, 0], cells[:, 0] - box[2]), 0.0)
                dy = np.maximum(np.maximum(box[1] - cells[:, 1], cells[:, 1] - box[3]), 0.0)
                near = np.nonzero(np.hypot(dx, dy) < clear - 1e-6)[0]
                best = None
                for k in near:
                    c = cells[k]
                    for side, edge in (
                        (2, c[0] - clear),
                        (0, c[0] + clear),
                        (3, c[1] - clear),
                        (1, c[1] + clear),
                    ):
                        trial = list(box)
                        trial[side] = edge
                        axis = side % 2
                        off = np.maximum(
                            np.maximum(np.asarray(trial[:2]) - keep, keep - np.asarray(trial[2:])),
                            0.0,
                        )
                        if trial[2 + axis] - trial[axis] < 0.25 or math.hypot(*off) > 0.09:
                            continue
                        if trial[side] * (1 if side < 2 else -1) < box[side] * (
                            1 if side < 2 else -1
                        ):
                            continue  # a cut only shrinks
                        loss = (box[2] - box[0]) * (box[3] - box[1]) - (trial[2] - trial[0]) * (
                            trial[3] - trial[1]
                        )
                        if best is None or loss < best[0] - 1e-9:
                            best = (loss, trial)
                    if best is not None:
                        break  # the nearest cell that can be cleared, cleared first
                if best is None:
                    break
                box = best[1]
            it.set_rect(box)

    def inside_walls(self) -> None:
        """No piece reaches past the room's near walls (x = 0, y = 0)."""
        for it in self.items:
            x0, y0, _, _ = it.rect()
            it.xy = it.xy + np.maximum(0.02 - np.array([x0, y0]), 0.0)

    def parent_of(self, typ: str, xy: np.ndarray, y: float) -> int:
        """The index of the receptacle holding an object at ``xy``, AI2-THOR height ``y``
        (-1 if none accepts it)."""
        best, best_k = math.inf, -1
        for k, it in enumerate(self.items):
            if not rules.accepts(it.type, typ) or not it.proto.get("model") or it.type == "Faucet":
                continue
            d = it.contains(xy)
            if it.type == "CounterTop" and it.home is not None:
                # AI2-THOR's counters run far beyond the one point their id gives
                f, r = it.axes()
                off = xy - it.xy
                far = math.hypot(
                    max(abs(off @ f) - it.depth / 2, 0.0), max(abs(off @ r) - 1.5, 0.0)
                )
                d = min(d, far + 0.05)  # a piece that holds it, first
            below = max(it.z - 0.05 - y, 0.0)  # the receptacle starts above the object
            over = y - it.top()  # below a top by more than an object's size: under it, not on it
            far = 0.3 * abs(over) if over > -0.15 else 3.0 * abs(over)
            if rules.is_openable(it.type):
                if d < 0.15 and it.z - 0.05 <= y <= it.top() + 0.05:
                    # in it; barely, when the object lies at its top (on the piece over it, as
                    # on a dresser over its drawers)
                    below, far = 0.0, max(0.0, over + 0.02)
                else:
                    far += 1.0  # what lies on a closed drawer or cabinet lies on what is there
            score = 2.0 * d + 3.0 * below + far
            if score < best - 1e-9:
                best, best_k = score, k
        return best_k

    def assign_ids(self) -> None:
        counts: dict[str, int] = {}
        for it in self.items:
            counts[it.type] = counts.get(it.type, 0) + 1
            it.id = f"{it.type}_{counts[it.type]}"


def _furniture_entry(it: _Item) -> dict[str, Any]:
    d = {
        k: v
        for k, v in it.proto.items()
        if k not in ("z", "companions", "offset", "type", "size", "regions")
    }
    if it.proto.get("regions") is not None and it.type not in SURFACES:
        d["regions"] = it.proto["regions"]
    shelves = [s for s in d.get("shelves") or [] if s < it.height - 0.05]
    d["shelves"] = shelves
    if d.get("model") == "cabinet":
        d["deep"] = True  # ALFRED's objects lie at the back of its cabinets and fridges too
    if d.get("model") == "drawer":  # and its drawers open to show all they hold
        d["articulation"] = dict(d["articulation"]) | {"travel": round(it.depth - 0.05, 3)}
    return d | {
        "type": it.type,
        "id": it.id,
        "position": [round(float(it.xy[0]), 4), round(float(it.xy[1]), 4), round(it.z, 4)],
        "facing_deg": it.facing,
        "size": [round(it.width, 3), round(it.depth, 3), round(it.height, 3)],
        "stand": None
        if it.pose_xy is None
        else [round(float(it.pose_xy[0]), 4), round(float(it.pose_xy[1]), 4)],
    }


@dataclass(frozen=True)
class BuiltRoom:
    """A floor plan's scene spec and what it was built from (for ``room`` reports and tests)."""

    spec: SceneSpec
    plan: FloorPlan
    furniture_thor: dict[str, str]
    """Furniture id -> the AI2-THOR id it stands for (the pieces a sink brings have none)."""
    objects_thor: dict[str, str]
    """Object id -> the record's AI2-THOR object name."""
    left_out: tuple[str, ...]
    """Types of the floor plan's files the workbench cannot build (and left out)."""


def floor_plan_room(
    name: str,
    record: Mapping[str, Any] | None = None,
    *,
    directory: str | None = None,
) -> BuiltRoom:
    """The room of floor plan ``name``, set up as ``record`` (its ``object_poses``,
    ``init_action``, ``object_toggles``, ``dirty_and_empty``) starts, or with one object of each
    movable type drawn by the seed when no record is given.

    Raises:
        ConfigError: an unknown floor plan, unreadable files, or an object the workbench
            cannot build or put anywhere in this room (naming the record).
    """
    fp = load_floor_plan(name, directory)
    lay = _Layout(fp)
    for p in fp.pieces:
        lay.add_piece(p)
    lay.add_lamps()
    rid = str((record or {}).get("id") or name)
    poses = list((record or {}).get("object_poses") or [])
    placed: list[tuple[str, np.ndarray, float, int]] = []
    names: list[str] = []
    for pose in poses:
        try:
            typ = str(pose["type"])
            pos = pose["position"]
            xy = np.array(fp.to_world(float(pos["x"]), float(pos["z"])))
            y = float(pos["y"])
        except (KeyError, TypeError, ValueError):
            raise ConfigError(f"record {rid}: an object pose without a type and position") from None
        if typ not in OBJECT_BUILDERS or not rules.is_pickupable(typ):
            raise ConfigError(f"record {rid}: the workbench has no {typ}")
        placed.append((typ, xy, y, lay.parent_of(typ, xy, y)))
        names.append(str(pose.get("name") or typ))
    lay.grow(placed)
    lay.cut_around_sinks()
    lay.add_counter_segments(placed)
    lay.fit_under_tops()
    lay.separate()
    lay.inside_walls()
    lay.clear_floor()
    lay.lower_under_basins()
    # parents again, now that counters and tables have their final footprints
    placed = [(t, xy, y, lay.parent_of(t, xy, y)) for t, xy, y, _ in placed]
    lay.assign_ids()
    dirty = bool((record or {}).get("dirty_and_empty"))
    params = (record or {}).get("pddl_params") or {}
    needed = {
        rules.source_of_sliced(str(v)) or str(v)
        for k, v in params.items()
        if k in ("object_target", "mrecep_target", "parent_target") and v
    }
    objects: list[dict[str, Any]] = []
    objects_thor: dict[str, str] = {}
    counts: dict[str, int] = {}
    for (typ, xy, y, k), nm in zip(placed, names, strict=True):
        if k < 0:  # no receptacle of ALFRED's accepts it (a paper towel roll): left out
            lay.left_out.add(typ)
            continue
        counts[typ] = counts.get(typ, 0) + 1
        oid = f"{typ}_{counts[typ]}"
        objects_thor[oid] = nm
        others = [
            i.id
            for i in lay.items
            if i is not lay.items[k] and rules.accepts(i.type, typ) and i.type != "Faucet"
        ]
        others.sort(key=lambda fid: next(i.contains(xy) for i in lay.items if i.id == fid))
        objects.append(
            {
                "type": typ,
                "id": oid,
                "candidates": [lay.items[k].id, *others],
                "weights": [1e6, *([1.0] * len(others))],
                "at": [round(float(xy[0]), 4), round(float(xy[1]), 4), round(y, 4)],
                "dirty": dirty and typ in rules.CLEANABLE,
                # what the goal does not name may be left out where nothing has room for it
                "optional": typ not in needed,
            }
        )
    if record is None:
        for typ in sorted(set(fp.types)):
            if typ not in OBJECT_BUILDERS or not rules.is_pickupable(typ):
                continue
            cands = [i.id for i in lay.items if rules.accepts(i.type, typ) and i.type != "Faucet"]
            if cands:
                objects.append({"type": typ, "candidates": cands, "optional": True})
    if not objects:
        raise ConfigError(f"floor plan {name}: no movable object to set up")
    toggles = {
        str(t.get("objectType")): bool(t.get("isOn"))
        for t in (record or {}).get("object_toggles") or []
        if isinstance(t, Mapping)
    }
    furniture = []
    for it in lay.items:
        entry = _furniture_entry(it)
        if it.type in toggles and rules.is_toggleable(it.type):
            entry["initial"] = {"open": False, "on": toggles[it.type]}
        furniture.append(entry)
    width, depth = fp.size()
    for it in lay.items:  # walls stand beyond every piece
        x0, y0, x1, y1 = it.rect()
        width, depth = max(width, round(x1 + 0.3, 3)), max(depth, round(y1 + 0.3, 3))
    start = _agent_start(fp, record)
    data = {
        "id": name,
        "description": (
            f"ALFRED's {name}, a {fp.room.replace('_', ' ')}, built from its layout files"
            + (f"; set up for ALFRED record {rid}." if record is not None else ".")
        ),
        "rules": list(_RULES),
        "room": {"width": width, "depth": depth, "wall_height": 2.6},
        "agent": {"radius": 0.2, "camera_height": 1.5, "reach": 1.5},
        "furniture": furniture,
        "objects": objects,
        "floor": {
            "step": GRID,
            "cells": [[round(float(x), 4), round(float(y), 4)] for x, y in lay.cells],
        },
        "randomisation": {
            "agent_start": start,
            "object_yaw_deg": [0.0, 0.0],
            "dirty_probability": 0.0,
        },
    }
    spec = schema.validate(data, Path(f"{name}.floorplan"))
    thor = {it.id: it.thor_id for it in lay.items if it.thor_id}
    return BuiltRoom(spec, fp, thor, objects_thor, tuple(sorted(lay.left_out)))


_RULES = (
    "You can hold only one object at a time; put it down before picking up another.",
    "Openable receptacles (fridge, microwave, cabinets, drawers, safes, boxes) must be open to put "
    "things in or take things out.",
    "The microwave heats what is inside it when it is switched on with its door closed.",
    "The fridge cools what is inside it when its door is closed.",
    "An object in the sink basin becomes clean when the faucet is switched on.",
    "To slice something, hold a knife or a butter knife.",
    "To look at an object under a lamp, hold the object and switch the lamp on.",
)


def _agent_start(fp: FloorPlan, record: Mapping[str, Any] | None) -> dict[str, Any]:
    init = (record or {}).get("init_action")
    if isinstance(init, Mapping) and "x" in init and "z" in init:
        x, y = fp.to_world(float(init["x"]), float(init["z"]))
        yaw = 90.0 - float(init.get("rotation", 0.0))
        yaw = (yaw + 180.0) % 360.0 - 180.0
        return {"x": [x, x], "y": [y, y], "yaw_deg": [yaw, yaw]}
    c = fp.cells[len(fp.cells) // 2]
    x, y = fp.to_world(float(c[0]), float(c[1]))
    return {"x": [x, x], "y": [y, y], "yaw_deg": [-180.0, 180.0]}


def thor_position(fp: FloorPlan, world: Sequence[float]) -> list[float]:
    """World ``(x, y, z)`` back in AI2-THOR's ``(x, y, z)`` (y up)."""
    x, z = fp.to_thor(float(world[0]), float(world[1]))
    return [x, round(float(world[2]), 4), z]


__all__ = [
    "BuiltRoom",
    "FloorPlan",
    "GRID",
    "Piece",
    "ROOM_TYPES",
    "LAYOUT_SUFFIXES",
    "default_floorplans_dir",
    "floor_plan_room",
    "floor_plans",
    "layout_dirs",
    "load_floor_plan",
    "prototypes",
    "room_type",
    "shipped_floorplans_dir",
    "thor_position",
]
