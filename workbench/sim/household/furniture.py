"""Household furniture as box models: cabinets, drawers, tables, shelves, sinks, appliances.

Each builder turns a scene file's furniture entry into a
:class:`~workbench.sim.articulated.FurnitureModel` (links of boxes, a revolute door or a
prismatic drawer, placement regions, an on/off indicator). Frames are the furniture's local
frame (see :mod:`workbench.sim.household.schema`). :data:`MODEL_BUILDERS` also holds the living
room, bedroom and bathroom pieces of :mod:`workbench.sim.household.furniture_home`.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from workbench.sim.articulated import FurnitureModel, JointModel, LinkModel, Part, RegionModel
from workbench.sim.household import furniture_home, rules
from workbench.sim.household.furniture_common import regions_from_spec, top_region
from workbench.sim.household.schema import FurnitureSpec
from workbench.sim.meshes import HANDLE_RGBA, RGBA, TRANSPARENT, Vec3, rgba, shade


def _door(
    spec: FurnitureSpec,
    d: float,
    w: float,
    h: float,
    z0: float,
    color: RGBA,
    span: tuple[float, float],
) -> tuple[LinkModel, JointModel, list, Vec3, float]:
    """A revolute door over the lateral ``span`` of the front face, from height ``z0`` to ``h``."""
    art = spec.articulation
    assert art is not None
    tt = 0.025
    left = art.hinge == "left"
    y_h = span[0] if left else span[1]
    s = 1.0 if left else -1.0
    wd = span[1] - span[0]
    hd = h - z0
    parts = [
        Part((-tt / 2, s * wd / 2, hd / 2), (tt, wd - 0.004, hd - 0.006), shade(color, 1.08)),
        Part((0.018, s * (wd - 0.05), hd * 0.55), (0.03, 0.025, min(0.32, hd * 0.4)), HANDLE_RGBA),
    ]
    link = LinkModel("door", parts, mass=2.0)
    upper = math.radians(art.max_deg)
    joint = JointModel(
        "door_hinge",
        "revolute",
        "base",
        "door",
        (d / 2 + tt, y_h, z0),
        (0.0, 0.0, -1.0) if left else (0.0, 0.0, 1.0),
        0.0,
        upper,
    )
    radius = wd + 0.04
    sweep = [(d / 2 + tt, y_h)]
    for phi in np.linspace(0.0, upper, 10):
        sweep.append((d / 2 + tt + radius * math.sin(phi), y_h + s * radius * math.cos(phi)))
    interact = (d / 2 + tt, y_h + s * wd / 2, z0 + hd / 2)
    return link, joint, sweep, interact, upper


def _cabinet(spec: FurnitureSpec) -> FurnitureModel:
    w, d, h = spec.size
    c = rgba(spec.color)
    t = 0.04 if spec.type == "Fridge" else 0.02
    art = spec.articulation
    frac = art.door_fraction if art else 1.0
    hinge_left = art is None or art.hinge == "left"
    span = (-w / 2, -w / 2 + frac * w) if hinge_left else (w / 2 - frac * w, w / 2)
    parts = [
        Part((0, 0, t / 2), (d, w, t), c),
        Part((0, 0, h - t / 2), (d, w, t), c),
        Part((-d / 2 + t / 2, 0, h / 2), (t, w, h), c),
        Part((0, -w / 2 + t / 2, h / 2), (d, t, h), c),
        Part((0, w / 2 - t / 2, h / 2), (d, t, h), c),
    ]
    inner = (span[0] + (t if hinge_left else 0.0), span[1] - (0.0 if hinge_left else t))
    if frac < 1.0:
        inner = (max(inner[0], -w / 2 + t), min(inner[1], w / 2 - t))
        panel = (span[1], w / 2) if hinge_left else (-w / 2, span[0])
        parts.append(
            Part((0, (panel[0] + panel[1]) / 2, h / 2), (d, panel[1] - panel[0], h), shade(c, 0.8))
        )
    else:
        inner = (-w / 2 + t, w / 2 - t)
    levels = [t, *sorted(spec.shelves)]
    for s in spec.shelves:
        parts.append(
            Part(
                (-0.01, (inner[0] + inner[1]) / 2, s - t / 2),
                (d - t - 0.02, inner[1] - inner[0], t),
                c,
            )
        )
    links = [LinkModel("base", parts)]
    joints: list[JointModel] = []
    sweep: list = []
    interact: Vec3 = (d / 2, 0.0, h / 2)
    upper = 0.0
    if art is not None:
        door, joint, sw, interact, upper = _door(spec, d, w, h, 0.0, c, span)
        links.append(door)
        joints.append(joint)
        sweep.append(sw)
    indicator = None
    if rules.is_toggleable(spec.type):
        px = d / 2 + 0.005
        py = (span[1] + w / 2) / 2 if hinge_left else (-w / 2 + span[0]) / 2
        if frac >= 1.0:
            py = 0.0
        links.append(
            LinkModel(
                "indicator", [Part((0, 0, 0), (0.01, 0.05, 0.03), (0.1, 0.1, 0.1, 1.0), False)]
            )
        )
        joints.append(
            JointModel("indicator_mount", "fixed", "base", "indicator", (px, py, h * 0.7))
        )
        indicator = ("indicator", (0.2, 1.0, 0.3, 1.0), (0.12, 0.12, 0.12, 1.0))
    if spec.regions is not None:
        regions = regions_from_spec(spec.regions)
    else:
        regions = []
        tops = [s - t for s in sorted(spec.shelves)] + [h - t]
        depth = d - t - 0.08 if spec.deep else min(d - t - 0.08, 0.3)
        for k, (z, top) in enumerate(zip(levels, tops, strict=True)):
            regions.append(
                RegionModel(
                    "floor" if k == 0 else f"shelf_{k}",
                    "base",
                    (d / 2 - 0.04 - depth / 2, (inner[0] + inner[1]) / 2, z),
                    (depth, inner[1] - inner[0] - 0.04),
                    top - z - 0.01,
                    True,
                    None,
                    False,
                )
            )
    return FurnitureModel(
        links, joints, regions, sweep, indicator, "door_hinge" if art else None, upper, interact
    )


def _drawer(spec: FurnitureSpec) -> FurnitureModel:
    w, d, h = spec.size
    c = rgba(spec.color)
    art = spec.articulation
    assert art is not None
    t, tt = 0.02, 0.025
    dh = art.drawer_height
    zd = h - t - dh - 0.02
    parts = [
        Part((0, 0, t / 2), (d, w, t), c),
        Part((0, 0, h - t / 2), (d, w, t), c),
        Part((-d / 2 + t / 2, 0, h / 2), (t, w, h), c),
        Part((0, -w / 2 + t / 2, h / 2), (d, t, h), c),
        Part((0, w / 2 - t / 2, h / 2), (d, t, h), c),
        Part((0, 0, zd - t / 2), (d, w - 2 * t, t), c),
        Part((d / 2 - t / 2, 0, zd / 2), (t, w - 2 * t, zd), shade(c, 1.08)),
    ]
    dd = d - t - 0.03
    wl = w - 2 * t - 0.01
    xb = d / 2 - dd / 2
    wall_h = dh
    dparts = [
        Part((xb, 0, 0.005), (dd, wl, 0.01), shade(c, 0.9)),
        Part((xb, -wl / 2 + 0.005, wall_h / 2), (dd, 0.01, wall_h), shade(c, 0.9)),
        Part((xb, wl / 2 - 0.005, wall_h / 2), (dd, 0.01, wall_h), shade(c, 0.9)),
        Part((d / 2 - dd + 0.005, 0, wall_h / 2), (0.01, wl, wall_h), shade(c, 0.9)),
        Part((d / 2 + tt / 2, 0, dh / 2 + 0.005), (tt, w - 0.006, dh + 0.03), shade(c, 1.08)),
        Part((d / 2 + tt + 0.015, 0, dh / 2 + 0.01), (0.03, 0.16, 0.02), HANDLE_RGBA),
    ]
    travel = min(art.travel, dd - 0.05)
    links = [LinkModel("base", parts), LinkModel("drawer", dparts, mass=1.5)]
    joints = [
        JointModel(
            "drawer_slide", "prismatic", "base", "drawer", (0, 0, zd), (1.0, 0.0, 0.0), 0.0, travel
        )
    ]
    if spec.regions is not None:
        regions = regions_from_spec(spec.regions)
    else:
        front = 0.04  # behind the drawer's front wall; as deep as it comes out
        span = min(travel, dd) - 0.02 - front
        regions = [
            RegionModel(
                "drawer",
                "drawer",
                (d / 2 - front - span / 2, 0.0, 0.01),
                (span, wl - 0.04),
                dh - 0.02,
                True,
                None,
                False,
            )
        ]
    sweep = [
        [
            (d / 2, -w / 2),
            (d / 2 + travel + tt + 0.05, -w / 2),
            (d / 2 + travel + tt + 0.05, w / 2),
            (d / 2, w / 2),
        ]
    ]
    interact = (d / 2 + tt, 0.0, zd + dh / 2)
    return FurnitureModel(links, joints, regions, sweep, None, "drawer_slide", travel, interact)


def _slab(spec: FurnitureSpec) -> FurnitureModel:
    w, d, h = spec.size
    parts = [Part((0, 0, h - 0.02), (d, w, 0.04), rgba(spec.color))]
    return FurnitureModel(
        [LinkModel("base", parts)], [], top_region(spec, h, 0.04), interact_point=(d / 2, 0, h)
    )


def _table(spec: FurnitureSpec) -> FurnitureModel:
    w, d, h = spec.size
    c = rgba(spec.color)
    parts = [Part((0, 0, h - 0.02), (d, w, 0.04), c)]
    for sx in (-1, 1):
        for sy in (-1, 1):
            parts.append(
                Part(
                    (sx * (d / 2 - 0.06), sy * (w / 2 - 0.06), (h - 0.04) / 2),
                    (0.05, 0.05, h - 0.04),
                    shade(c, 0.8),
                )
            )
    return FurnitureModel(
        [LinkModel("base", parts)], [], top_region(spec, h, 0.05), interact_point=(d / 2, 0, h)
    )


def _shelf(spec: FurnitureSpec) -> FurnitureModel:
    w, d, h = spec.size
    c = rgba(spec.color)
    t = 0.02
    boards = [0.06, *sorted(spec.shelves), h]
    parts = [
        Part((-d / 2 + t / 2, 0, h / 2), (t, w, h), c),
        Part((0, -w / 2 + t / 2, h / 2), (d, t, h), c),
        Part((0, w / 2 - t / 2, h / 2), (d, t, h), c),
    ]
    for z in boards:
        parts.append(Part((0, 0, z - t / 2), (d, w, t), shade(c, 1.05)))
    if spec.regions is not None:
        regions = regions_from_spec(spec.regions)
    else:
        regions = []
        for k, z in enumerate(boards):
            top = boards[k + 1] - t if k + 1 < len(boards) else None
            regions.append(
                RegionModel(
                    f"board_{k}",
                    "base",
                    (t / 2, 0.0, z),
                    (d - t - 0.04, w - 2 * t - 0.04),
                    None if top is None else top - z - 0.01,
                    False,
                    None,
                    False,
                )
            )
    return FurnitureModel([LinkModel("base", parts)], [], regions, interact_point=(d / 2, 0, h / 2))


def _sink(spec: FurnitureSpec) -> FurnitureModel:
    w, d, h = spec.size
    c = rgba(spec.color)
    t = 0.02
    rim_front, rim_back, rim_side = 0.06, 0.16, 0.08
    top = (0.55, 0.56, 0.6, 1.0)
    parts = [
        Part((0, 0, t / 2), (d, w, t), c),
        Part((-d / 2 + t / 2, 0, (h - 0.04) / 2), (t, w, h - 0.04), c),
        Part((d / 2 - t / 2, 0, (h - 0.04) / 2), (t, w, h - 0.04), shade(c, 1.08)),
        Part((0, -w / 2 + t / 2, (h - 0.04) / 2), (d, t, h - 0.04), c),
        Part((0, w / 2 - t / 2, (h - 0.04) / 2), (d, t, h - 0.04), c),
        Part((d / 2 - rim_front / 2, 0, h - 0.02), (rim_front, w, 0.04), top),
        Part((-d / 2 + rim_back / 2, 0, h - 0.02), (rim_back, w, 0.04), top),
        Part((0, -w / 2 + rim_side / 2, h - 0.02), (d, rim_side, 0.04), top),
        Part((0, w / 2 - rim_side / 2, h - 0.02), (d, rim_side, 0.04), top),
    ]
    return FurnitureModel([LinkModel("base", parts)], [], [], interact_point=(d / 2, 0, h))


def _open_box(spec: FurnitureSpec, lift: float = 0.0) -> FurnitureModel:
    w, d, h = spec.size
    c = rgba(spec.color)
    t = 0.012
    parts = [
        Part((0, 0, t / 2), (d, w, t), shade(c, 0.85)),
        Part((d / 2 - t / 2, 0, h / 2), (t, w, h), c),
        Part((-d / 2 + t / 2, 0, h / 2), (t, w, h), c),
        Part((0, -w / 2 + t / 2, h / 2), (d, t, h), c),
        Part((0, w / 2 - t / 2, h / 2), (d, t, h), c),
    ]
    if spec.regions is not None:
        regions = regions_from_spec(spec.regions)
    else:
        regions = [
            RegionModel(
                "bottom",
                "base",
                (0.0, 0.0, t),
                (d - 2 * t - 0.03, w - 2 * t - 0.03),
                None,
                False,
                None,
                False,
                True,
            )
        ]
    del lift
    return FurnitureModel([LinkModel("base", parts)], [], regions, interact_point=(0, 0, h))


def _faucet(spec: FurnitureSpec) -> FurnitureModel:
    w, d, h = spec.size
    c = rgba(spec.color)
    reach = d
    parts = [
        Part((0, 0, h / 2), (0.04, 0.04, h), c),
        Part((reach / 2, 0, h - 0.015), (reach, 0.03, 0.03), c),
        Part((0, 0.05, h * 0.35), (0.03, 0.06, 0.02), HANDLE_RGBA),
    ]
    stream = h - 0.03 + 0.2
    water = LinkModel(
        "water", [Part((0, 0, -stream / 2), (0.018, 0.018, stream), TRANSPARENT, False)]
    )
    joints = [JointModel("water_mount", "fixed", "base", "water", (reach - 0.01, 0, h - 0.03))]
    return FurnitureModel(
        [LinkModel("base", parts), water],
        joints,
        [],
        [],
        ("water", (0.35, 0.65, 1.0, 1.0), TRANSPARENT),
        interact_point=(reach / 2, 0, h - 0.03),
    )


def _burner(spec: FurnitureSpec) -> FurnitureModel:
    w, d, h = spec.size
    r = min(w, d) / 2
    parts = [
        Part((0, 0, h / 2), (2 * r, 2 * r, h), (0.12, 0.12, 0.13, 1.0), True, True),
        Part((0, 0, h + 0.002), (1.3 * r, 1.3 * r, 0.004), (0.35, 0.18, 0.12, 1.0), False, True),
    ]
    if spec.regions is not None:
        regions = regions_from_spec(spec.regions)
    else:
        regions = [RegionModel("top", "base", (0, 0, h), (r, r), None, False, 1, True)]
    return FurnitureModel([LinkModel("base", parts)], [], regions, interact_point=(0, 0, h))


def _coffee_machine(spec: FurnitureSpec) -> FurnitureModel:
    w, d, h = spec.size
    c = rgba(spec.color)
    tower_d = 0.45 * d
    parts = [
        Part((0, 0, 0.015), (d, w, 0.03), shade(c, 0.7)),
        Part((-d / 2 + tower_d / 2, 0, h / 2), (tower_d, w, h), c),
        Part((tower_d / 2 - 0.0, 0, h - 0.04), (d - tower_d, w, 0.08), c),
    ]
    links = [
        LinkModel("base", parts),
        LinkModel("indicator", [Part((0, 0, 0), (0.01, 0.03, 0.03), (0.1, 0.1, 0.1, 1.0), False)]),
    ]
    joints = [
        JointModel(
            "indicator_mount",
            "fixed",
            "base",
            "indicator",
            (-d / 2 + tower_d + 0.005, w * 0.3, h * 0.6),
        )
    ]
    if spec.regions is not None:
        regions = regions_from_spec(spec.regions)
    else:
        cx = (-d / 2 + tower_d + d / 2) / 2
        regions = [
            RegionModel(
                "spout", "base", (cx, 0, 0.03), (0.1, 0.1), h - 0.08 - 0.03 - 0.01, False, 1, True
            )
        ]
    return FurnitureModel(
        links,
        joints,
        regions,
        [],
        ("indicator", (0.2, 1.0, 0.3, 1.0), (0.5, 0.08, 0.08, 1.0)),
        interact_point=(cx if spec.regions is None else 0.0, 0, h / 2),
    )


def _lamp(spec: FurnitureSpec) -> FurnitureModel:
    w, d, h = spec.size
    c = rgba(spec.color)
    parts = [
        Part((0, 0, 0.01), (min(d, 0.16), min(w, 0.16), 0.02), c),
        Part((0, 0, (h - 0.1) / 2), (0.02, 0.02, h - 0.1), c),
    ]
    shade_link = LinkModel(
        "shade", [Part((0, 0, 0), (d, w, 0.12), (0.5, 0.5, 0.46, 1.0), True, True)]
    )
    joints = [JointModel("shade_mount", "fixed", "base", "shade", (0, 0, h - 0.06))]
    return FurnitureModel(
        [LinkModel("base", parts), shade_link],
        joints,
        [],
        [],
        ("shade", (1.0, 0.93, 0.45, 1.0), (0.5, 0.5, 0.46, 1.0)),
        interact_point=(0, 0, h - 0.06),
    )


MODEL_BUILDERS: dict[str, Callable[[FurnitureSpec], FurnitureModel]] = {
    "slab": _slab,
    "cabinet": _cabinet,
    "drawer": _drawer,
    "table": _table,
    "shelf": _shelf,
    "sink": _sink,
    "basin": _open_box,
    "bin": _open_box,
    "faucet": _faucet,
    "burner": _burner,
    "coffee_machine": _coffee_machine,
    "lamp": _lamp,
    **furniture_home.HOME_BUILDERS,
}


def build_furniture_model(spec: FurnitureSpec) -> FurnitureModel:
    assert spec.model is not None
    return MODEL_BUILDERS[spec.model](spec)
