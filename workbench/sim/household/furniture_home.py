"""Living room, bedroom and bathroom furniture as box models, for ALFRED's non-kitchen rooms.

Sofas, armchairs, ottomans, beds, dressers, TV stands and televisions; toilets, bathtubs, bathroom
carts, towel holders and toilet paper hangers. They sit apart from
:mod:`workbench.sim.household.furniture` (the kitchen's cabinets, counters and appliances) so that
module stays one concern; its ``MODEL_BUILDERS`` includes :data:`HOME_BUILDERS`.

Each builder draws the piece at the size its scene file gives, with real-world proportions for the
parts sizes do not fix (seat height, cushion and mattress thickness, rim widths), and puts its
placement regions where ALFRED puts things: on seats, on the bed, on a toilet's tank and lid, in a
bathtub's basin, on a cart's shelves, on a towel bar, on a paper hanger, on a stand's top. None of
these pieces opens or switches. Frames are the furniture's local frame (see
:mod:`workbench.sim.household.schema`): ``x`` forward out of the front, ``y`` right, ``z`` up.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from workbench.sim.articulated import FurnitureModel, LinkModel, Part, RegionModel
from workbench.sim.household.furniture_common import regions_from_spec, top_region
from workbench.sim.household.schema import FurnitureSpec
from workbench.sim.meshes import HANDLE_RGBA, RGBA, Vec3, rgba, shade

WOOD: RGBA = (0.4, 0.27, 0.17, 1.0)
LINEN: RGBA = (0.93, 0.92, 0.88, 1.0)
PILLOW: RGBA = (0.99, 0.99, 0.97, 1.0)
CHROME: RGBA = (0.72, 0.74, 0.78, 1.0)
RUBBER: RGBA = (0.12, 0.12, 0.13, 1.0)
SCREEN: RGBA = (0.1, 0.13, 0.2, 1.0)

BATHTUB_RIM = (0.1, 0.07, 0.1)
"""Rim widths of the ``bathtub`` model: at each end, along the front, along the back."""


def _zbox(x: float, y: float, z0: float, z1: float, sx: float, sy: float, c: RGBA) -> Part:
    """A box centred at ``(x, y)`` spanning heights ``z0..z1``."""
    return Part((x, y, (z0 + z1) / 2), (sx, sy, z1 - z0), c)


def _xbox(x0: float, x1: float, y: float, z0: float, z1: float, sy: float, c: RGBA) -> Part:
    """A box spanning ``x0..x1`` forward and ``z0..z1`` up, centred at ``y``."""
    return Part(((x0 + x1) / 2, y, (z0 + z1) / 2), (x1 - x0, sy, z1 - z0), c)


def _legs(d: float, w: float, inset: float, side: float, z1: float, c: RGBA) -> list[Part]:
    return [
        _zbox(sx * (d / 2 - inset), sy * (w / 2 - inset), 0.0, z1, side, side, c)
        for sx in (-1, 1)
        for sy in (-1, 1)
    ]


def _region(
    name: str,
    center: Vec3,
    size: tuple[float, float],
    *,
    clearance: float | None = None,
    max_items: int | None = None,
    overhang: bool = False,
) -> RegionModel:
    return RegionModel(name, "base", center, size, clearance, False, max_items, overhang)


def _fixed(parts: list[Part], regions: list[RegionModel], interact: Vec3) -> FurnitureModel:
    return FurnitureModel([LinkModel("base", parts)], [], regions, interact_point=interact)


def _seating(spec: FurnitureSpec, arm: float, seat_width: float) -> FurnitureModel:
    """Legs, a base, two arms, a back, seat cushions about ``seat_width`` wide each and back
    cushions; the region is the seat."""
    w, d, h = spec.size
    c = rgba(spec.color)
    leg, cushion, back_cushion = 0.08, 0.1, 0.13
    seat_z = min(0.46, 0.52 * h)
    arm_z = min(h, seat_z + 0.17)
    arm = min(arm, 0.18 * w)
    back = min(0.2, 0.25 * d)
    inner = w - 2 * arm
    n = max(1, round(inner / seat_width))
    gap = 0.012
    cw = (inner - (n - 1) * gap) / n
    x_back = -d / 2 + back
    parts = [
        *_legs(d, w, 0.06, 0.05, leg, WOOD),
        _zbox(0, 0, leg, seat_z - cushion, d, w, shade(c, 0.8)),
        _zbox(-d / 2 + back / 2, 0, leg, h, back, w, c),
    ]
    for s in (-1, 1):
        parts.append(_zbox(0, s * (w / 2 - arm / 2), leg, arm_z, d, arm, c))
    for k in range(n):
        y = -inner / 2 + cw / 2 + k * (cw + gap)
        parts.append(_xbox(x_back, d / 2 - 0.01, y, seat_z - cushion, seat_z, cw, shade(c, 1.12)))
        parts.append(_xbox(x_back, x_back + back_cushion, y, seat_z, h - 0.04, cw, shade(c, 1.06)))
    if spec.regions is not None:
        regions = regions_from_spec(spec.regions)
    else:
        x0, x1 = x_back + back_cushion + 0.02, d / 2 - 0.03
        regions = [_region("seat", ((x0 + x1) / 2, 0.0, seat_z), (x1 - x0, inner - 0.04))]
    return _fixed(parts, regions, (d / 2, 0.0, seat_z))


def _sofa(spec: FurnitureSpec) -> FurnitureModel:
    return _seating(spec, arm=0.2, seat_width=0.62)


def _armchair(spec: FurnitureSpec) -> FurnitureModel:
    return _seating(spec, arm=0.16, seat_width=math.inf)


def _ottoman(spec: FurnitureSpec) -> FurnitureModel:
    """A padded box on short legs with a cushion top that overhangs its body a little."""
    w, d, h = spec.size
    c = rgba(spec.color)
    leg, top = 0.06, 0.07
    parts = [
        *_legs(d, w, 0.06, 0.04, leg, WOOD),
        _zbox(0, 0, leg, h - top, d - 0.03, w - 0.03, shade(c, 0.82)),
        _zbox(0, 0, h - top, h, d, w, c),
    ]
    return _fixed(parts, top_region(spec, h, 0.04), (0.0, 0.0, h))


def _bed(spec: FurnitureSpec) -> FurnitureModel:
    """Headboard at the back, the foot forward: legs, a wooden frame, a mattress, pillows near
    the headboard and a duvet (the spec's colour) with a white turn-down over the rest. The
    region is the duvet's top."""
    w, d, h = spec.size
    c = rgba(spec.color)
    rail_z0, rail_z1, mattress_z = 0.1, 0.3, 0.52
    duvet_z = mattress_z + 0.04
    head_t = 0.07
    x_head = -d / 2 + head_t
    parts = [
        *_legs(d, w, 0.05, 0.07, rail_z0, shade(WOOD, 0.8)),
        _xbox(x_head, d / 2, 0, rail_z0, rail_z1, w, WOOD),
        _xbox(-d / 2, x_head, 0, 0.0, h, w, shade(WOOD, 0.9)),
        _xbox(x_head + 0.01, d / 2 - 0.02, 0, rail_z1, mattress_z, w - 0.04, LINEN),
    ]
    n = 2 if w >= 1.2 else 1
    pw = (w - 0.12 - (n - 1) * 0.06) / n
    pillow_x1 = x_head + 0.04 + 0.36
    for k in range(n):
        y = -w / 2 + 0.06 + pw / 2 + k * (pw + 0.06)
        parts.append(_xbox(x_head + 0.04, pillow_x1, y, mattress_z, mattress_z + 0.13, pw, PILLOW))
    x_duvet = pillow_x1 + 0.1
    fold = 0.22
    parts += [
        _xbox(x_duvet, x_duvet + fold, 0, rail_z1 - 0.03, duvet_z, w, LINEN),
        _xbox(x_duvet + fold, d / 2, 0, rail_z1 - 0.03, duvet_z, w, c),
    ]
    if spec.regions is not None:
        regions = regions_from_spec(spec.regions)
    else:
        x0, x1 = x_duvet + 0.03, d / 2 - 0.05
        regions = [_region("top", ((x0 + x1) / 2, 0.0, duvet_z), (x1 - x0, w - 0.16))]
    return _fixed(parts, regions, (0.0, 0.0, duvet_z))


def _dresser(spec: FurnitureSpec) -> FurnitureModel:
    """A chest of drawers: plinth, carcass, a top that overhangs it, rows of drawer fronts with
    handles (two small drawers side by side in the top row of a wide dresser). The fronts do not
    open (ALFRED's Dresser is not openable; an openable drawer is its own ``Drawer`` entry)."""
    w, d, h = spec.size
    c = rgba(spec.color)
    plinth, top_t, front_t, gap = 0.07, 0.03, 0.02, 0.012
    z0, z1 = plinth, h - top_t
    parts = [
        _zbox(0, 0, 0, plinth, d - 0.05, w - 0.05, shade(c, 0.6)),
        _zbox(-front_t / 2, 0, plinth, z1, d - front_t, w - 0.02, c),
        _zbox(0, 0, z1, h, d, w, shade(c, 0.85)),
    ]
    rows = max(2, min(5, round((z1 - z0) / 0.22)))
    rh = (z1 - z0 - (rows + 1) * gap) / rows
    for r in range(rows):
        zr = z1 - gap - r * (rh + gap)
        cols = 2 if r == 0 and w >= 0.8 else 1
        fw = (w - 0.02 - (cols + 1) * gap) / cols
        for k in range(cols):
            y = -w / 2 + 0.01 + gap + fw / 2 + k * (fw + gap)
            parts.append(_zbox(d / 2 - front_t / 2, y, zr - rh, zr, front_t, fw, shade(c, 1.1)))
            handle = (0.02, min(0.16, 0.3 * fw), 0.02)
            parts.append(Part((d / 2 + 0.01, y, zr - rh / 2), handle, HANDLE_RGBA))
    return _fixed(parts, top_region(spec, h, 0.04), (d / 2, 0.0, h))


def _tv_stand(spec: FurnitureSpec) -> FurnitureModel:
    """A low media cabinet: an open middle bay with a shelf between two closed side doors."""
    w, d, h = spec.size
    c = rgba(spec.color)
    t, plinth, top_t = 0.025, 0.06, 0.03
    door = 0.3 * w
    z0, z1 = plinth + t, h - top_t
    parts = [
        _zbox(0, 0, 0, plinth, d - 0.05, w - 0.05, shade(c, 0.6)),
        _zbox(0, 0, plinth, z0, d, w, c),
        _zbox(0, 0, z1, h, d, w, shade(c, 0.9)),
        _zbox(-d / 2 + t / 2, 0, z0, z1, t, w, shade(c, 0.55)),
        _zbox(t / 2, 0, (z0 + z1 - t) / 2, (z0 + z1 + t) / 2, d - t, w - 2 * door, c),
    ]
    for s in (-1, 1):
        parts.append(_zbox(0, s * (w / 2 - t / 2), z0, z1, d, t, c))
        parts.append(_zbox(0, s * (w / 2 - door), z0, z1, d, t, c))
        parts.append(
            _zbox(
                d / 2 - 0.01,
                s * (w / 2 - door / 2),
                z0 + 0.003,
                z1 - 0.003,
                0.02,
                door - t - 0.006,
                shade(c, 1.08),
            )
        )
        parts.append(
            Part(
                (d / 2 + 0.01, s * (w / 2 - door + 0.05), (z0 + z1) / 2),
                (0.02, 0.015, 0.12),
                HANDLE_RGBA,
            )
        )
    return _fixed(parts, top_region(spec, h, 0.03), (d / 2, 0.0, h))


def _television(spec: FurnitureSpec) -> FurnitureModel:
    """A flat screen on a foot and a short neck; the bezel takes the spec's colour. A fixture
    (nothing goes on it), meant to stand on a TV stand, dresser or table."""
    w, d, h = spec.size
    c = rgba(spec.color)
    foot, neck, panel = 0.02, 0.06, 0.05
    z_panel = foot + neck
    parts = [
        _zbox(0, 0, 0, foot, d, min(w, 0.4), c),
        _zbox(0, 0, foot, z_panel, 0.04, 0.08, c),
        _zbox(0, 0, z_panel, h, panel, w, c),
        Part(
            (panel / 2 + 0.002, 0, (z_panel + h) / 2),
            (0.004, w - 0.03, h - z_panel - 0.03),
            SCREEN,
            False,
        ),
    ]
    return _fixed(parts, regions_from_spec(spec.regions or []), (panel / 2, 0.0, (z_panel + h) / 2))


def _rounded(
    x0: float, cx: float, r: float, z0: float, z1: float, width: float, c: RGBA
) -> list[Part]:
    """A slab with a straight back half (``x0..cx``, ``width`` wide) and a front half stepped
    like a half disc of radius ``r`` about ``cx`` (boxes keep its top evenly lit)."""
    parts = [_xbox(x0, cx, 0, z0, z1, width, c)]
    for k in range(5):
        a, b = k / 5, (k + 1) / 5
        half = math.sqrt(1.0 - ((a + b) / 2) ** 2)
        parts.append(_xbox(cx + a * r, cx + b * r, 0, z0, z1, 2 * half * r, c))
    return parts


def _toilet(spec: FurnitureSpec) -> FurnitureModel:
    """Tank at the back, a round bowl forward of it on a narrower foot, a seat and its closed lid
    on the bowl. Regions: ``tank`` (the tank lid) and ``seat`` (the closed lid); what lies there
    may overhang them (a folded newspaper on the tank lid)."""
    w, d, h = spec.size
    c = rgba(spec.color)
    bw = min(0.38, w - 0.02)
    r = bw / 2
    tank_d = min(0.22, 0.32 * d)
    seat_z = min(0.42, 0.55 * h)
    bowl_z = seat_z - 0.03
    x_tank = -d / 2 + tank_d
    cx = d / 2 - r
    parts = [
        _xbox(-d / 2 + 0.06, cx + 0.06, 0, 0.0, 0.24, min(0.24, 0.65 * bw), c),
        Part((cx, 0, (0.2 + bowl_z) / 2), (bw, bw, bowl_z - 0.2), c, True, True),
        _xbox(-d / 2 + 0.04, cx, 0, 0.2, bowl_z, 0.86 * bw, c),
        *_rounded(x_tank, cx, r, bowl_z, bowl_z + 0.012, 0.86 * bw, shade(c, 0.85)),
        *_rounded(x_tank + 0.01, cx, r - 0.008, bowl_z + 0.012, seat_z, 0.86 * bw - 0.016, c),
        _xbox(-d / 2, x_tank - 0.01, 0, bowl_z, h - 0.025, w - 0.02, c),
        _xbox(-d / 2, x_tank, 0, h - 0.025, h, w, shade(c, 0.95)),
        Part((x_tank, -w / 2 + 0.08, h - 0.07), (0.02, 0.06, 0.015), CHROME),
    ]
    if spec.regions is not None:
        regions = regions_from_spec(spec.regions)
    else:
        s = 0.75 * bw
        regions = [
            _region(
                "tank", ((-d / 2 + x_tank) / 2, 0.0, h), (tank_d - 0.04, w - 0.06), overhang=True
            ),
            _region("seat", (cx - 0.13 * bw, 0.0, seat_z), (s, s), overhang=True),
        ]
    return _fixed(parts, regions, (cx, 0.0, seat_z))


def bathtub_opening(size: Vec3) -> tuple[float, float, float]:
    """The opening inside a ``bathtub`` model's rim, where its ``BathtubBasin`` goes:
    ``(forward offset of its centre, width, depth)`` for a tub of ``size``."""
    w, d, _ = size
    end, front, back = BATHTUB_RIM
    return ((back - front) / 2, w - 2 * end, d - front - back)


def _bathtub(spec: FurnitureSpec) -> FurnitureModel:
    """A bathtub's shell: apron walls, a rim round an opening, a spout with two taps at the right
    end. Like a ``Sink`` and its ``SinkBasin``, the receptacle is a separate ``BathtubBasin``
    (``basin`` model) set into the opening (:func:`bathtub_opening`) with its top at the rim."""
    w, d, h = spec.size
    c = rgba(spec.color)
    end, front, back = BATHTUB_RIM
    t = 0.03
    zr = h - 0.04
    parts = [
        _zbox(d / 2 - t / 2, 0, 0, zr, t, w, shade(c, 0.97)),
        _zbox(-d / 2 + t / 2, 0, 0, zr, t, w, c),
        _zbox(0, 0, 0, 0.03, d, w, c),
        _zbox(d / 2 - front / 2, 0, zr, h, front, w, c),
        _zbox(-d / 2 + back / 2, 0, zr, h, back, w, c),
    ]
    for s in (-1, 1):
        parts.append(_zbox(0, s * (w / 2 - t / 2), 0, zr, d, t, c))
        parts.append(_zbox(0, s * (w / 2 - end / 2), zr, h, d, end, c))
    y = w / 2 - end / 2
    parts += [
        _zbox(-0.02, y, h, h + 0.1, 0.035, 0.035, CHROME),
        _zbox(-0.02, y - 0.07, h + 0.075, h + 0.1, 0.03, 0.14, CHROME),
        _zbox(-0.14, y, h, h + 0.05, 0.04, 0.04, CHROME),
        _zbox(0.1, y, h, h + 0.05, 0.04, 0.04, CHROME),
    ]
    return _fixed(parts, regions_from_spec(spec.regions or []), (d / 2, 0.0, h))


def _cart(spec: FurnitureSpec) -> FurnitureModel:
    """A bathroom cart: casters, four posts, wire shelves with a low rail round each. The shelves
    are at 0.14 m, at each of ``shelves`` (one midway when none is given) and at the top; each is
    a region. Wire lets the head camera see what stands on a lower shelf under the one above."""
    w, d, h = spec.size
    c = rgba(spec.color)
    t, post, caster, lip, wire = 0.012, 0.025, 0.06, 0.035, 0.008
    mids = sorted(spec.shelves) or [(0.14 + h - lip) / 2]
    boards = [0.14, *mids, h - lip]
    parts = [*_legs(d, w, post / 2, 0.045, caster, RUBBER)]
    for sx in (-1, 1):
        for sy in (-1, 1):
            parts.append(
                _zbox(
                    sx * (d / 2 - post / 2), sy * (w / 2 - post / 2), caster, h, post, post, CHROME
                )
            )
    n = max(2, round((d - 2 * t) / 0.035))
    xs = np.linspace(-d / 2 + t, d / 2 - t, n + 1)[1:-1]
    for z in boards:
        for level, th in ((z, t), (z + lip, 0.01)):
            for s in (-1, 1):
                parts.append(_zbox(s * (d / 2 - th / 2), 0, level - th, level, th, w, c))
                parts.append(_zbox(0, s * (w / 2 - th / 2), level - th, level, d, th, c))
        parts += [_zbox(float(x), 0, z - wire, z, wire, w - 2 * t, c) for x in xs]
    if spec.regions is not None:
        regions = regions_from_spec(spec.regions)
    else:
        regions = []
        for k, z in enumerate(boards):
            above = boards[k + 1] - t - z - 0.01 if k + 1 < len(boards) else None
            regions.append(
                _region(f"board_{k}", (0.0, 0.0, z), (d - 0.05, w - 0.05), clearance=above)
            )
    return _fixed(parts, regions, (d / 2, 0.0, h / 2))


def _towel_holder(spec: FurnitureSpec) -> FurnitureModel:
    """A wall-mounted bar on two posts; the spec's position is the bottom of its wall plates.
    The region is the bar, where one towel hangs (only its centre must be over the bar)."""
    w, d, h = spec.size
    c = rgba(spec.color)
    plate, bar = 0.012, 0.022
    zb = h / 2
    parts = [_zbox(d / 2 - bar / 2, 0, zb - bar / 2, zb + bar / 2, bar, w, c)]
    for s in (-1, 1):
        y = s * (w / 2 - 0.025)
        parts.append(_zbox(-d / 2 + plate / 2, y, 0, h, plate, 0.05, shade(c, 0.9)))
        parts.append(_xbox(-d / 2 + plate, d / 2 - bar, y, zb - 0.008, zb + 0.008, 0.016, c))
    if spec.regions is not None:
        regions = regions_from_spec(spec.regions)
    else:
        regions = [
            _region(
                "bar",
                (d / 2 - bar / 2, 0.0, zb + bar / 2),
                (bar, w - 0.1),
                max_items=1,
                overhang=True,
            )
        ]
    return _fixed(parts, regions, (d / 2, 0.0, zb))


def _paper_hanger(spec: FurnitureSpec) -> FurnitureModel:
    """A hooded wall roll holder: a back plate, two side arms holding a spindle, a flat cover
    over them that bends down at the front; a roll rests on the cover. The spec's position is
    the bottom of its back plate."""
    w, d, h = spec.size
    c = rgba(spec.color)
    plate, cover = 0.012, 0.008
    parts = [
        _zbox(-d / 2 + plate / 2, 0, 0, h, plate, w, shade(c, 0.9)),
        _xbox(-d / 2 + plate, d / 2, 0, h - cover, h, w, c),
        _zbox(d / 2 - cover / 2, 0, 0.55 * h, h, cover, w, c),
        _zbox(d / 2 - 0.05, 0, 0.3 * h, 0.3 * h + 0.018, 0.018, w - 0.02, shade(c, 0.75)),
    ]
    for s in (-1, 1):
        parts.append(
            _xbox(-d / 2 + plate, d / 2, s * (w / 2 - 0.006), 0.2 * h, h - cover, 0.012, c)
        )
    if spec.regions is not None:
        regions = regions_from_spec(spec.regions)
    else:
        regions = [
            _region(
                "top", (plate / 2, 0.0, h), (d - plate - 0.01, w - 0.02), max_items=1, overhang=True
            )
        ]
    return _fixed(parts, regions, (d / 2, 0.0, h / 2))


HOME_BUILDERS: dict[str, Callable[[FurnitureSpec], FurnitureModel]] = {
    "sofa": _sofa,
    "armchair": _armchair,
    "ottoman": _ottoman,
    "bed": _bed,
    "dresser": _dresser,
    "tv_stand": _tv_stand,
    "television": _television,
    "toilet": _toilet,
    "bathtub": _bathtub,
    "cart": _cart,
    "towel_holder": _towel_holder,
    "paper_hanger": _paper_hanger,
}
"""Model name -> builder, for the pieces of living rooms, bedrooms and bathrooms."""
