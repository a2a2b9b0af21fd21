"""Geometry of the tabletop: the table, lidded boxes, the drawer unit, the plate, blocks, cups, ball.

Fixed pieces are :class:`~workbench.sim.household.furniture.FurnitureModel` box assemblies (the kitchen's
URDF generator builds them): a box is an open-top shell with a lid hinged along its back edge and
a tab on the lid's front edge; the drawer unit is a carcass with a prismatic drawer and a bar
handle. Their local frame: origin at the footprint centre on the table, ``+x`` out of the front
(towards the robot), ``z`` up. Graspable objects are single bodies: a block is a box, the ball a
sphere, a cup a base disc with a ring of wall boxes (so cups stack rim on base) and a revolved
mesh for display. The same trimesh meshes feed pybullet and any browser mirror.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import trimesh

from workbench.sim import meshes
from workbench.sim.articulated import FurnitureModel, JointModel, LinkModel, Part
from workbench.sim.meshes import RGBA

BLOCK = 0.04
CUP_R, CUP_H, CUP_WALL, CUP_BASE = 0.036, 0.07, 0.005, 0.006
BALL_R = 0.024
PLATE_R, PLATE_H = 0.095, 0.014

BOX_OUT, BOX_H, BOX_WALL, BOX_FLOOR = 0.18, 0.082, 0.008, 0.006
LID_T, TAB = 0.008, (0.026, 0.05)
"""Lid thickness; the tab's ``(reach out of the front, width)``."""
LID_OPEN = math.radians(102.0)

DRAWER_OUT = (0.26, 0.24, 0.13)
"""Drawer unit ``(depth along x, width, height)``."""
DRAWER_TRAVEL = 0.13
DRAWER_BOX = (0.235, 0.206, 0.082)
"""The sliding box ``(depth, width, height)``."""
DRAWER_Z0 = 0.014
"""Height of the sliding box's floor above the table."""
HANDLE = (0.014, 0.1, 0.014)
HANDLE_OFF = 0.04
"""How far the handle bar stands off the drawer front."""
WOOD: RGBA = (0.55, 0.38, 0.24, 1.0)
WHITE: RGBA = (0.93, 0.93, 0.9, 1.0)


@dataclass(frozen=True)
class PieceModel:
    """A fixed piece: its links and joints, its footprint and where things go in or on it."""

    model: FurnitureModel
    extent: tuple[float, float, float, float]
    """Local ``(x_lo, x_hi, y_lo, y_hi)`` it occupies, with its tab or handle and the space the
    lid or drawer sweeps when it opens (placement keeps that free)."""
    height: float
    spots: tuple[tuple[float, float, float], ...]
    """Local ``(x, y, z)`` of the places contents rest on (z = supporting surface)."""
    spot_link: str = "base"
    """The link that carries the spots (``drawer`` for the drawer's)."""
    inner: tuple[float, float] = (0.0, 0.0)
    """Half extents of the interior (boxes, drawer), in the spot link's frame around the spots."""


def _shade(c: RGBA, k: float) -> RGBA:
    return meshes.shade(c, k)


def box_model(rgba: RGBA) -> PieceModel:
    o, h, t, f = BOX_OUT, BOX_H, BOX_WALL, BOX_FLOOR
    wall = _shade(rgba, 0.92)
    base = [
        Part((0, 0, f / 2), (o, o, f), wall),
        Part((o / 2 - t / 2, 0, h / 2), (t, o, h), rgba),
        Part((-o / 2 + t / 2, 0, h / 2), (t, o, h), rgba),
        Part((0, o / 2 - t / 2, h / 2), (o - 2 * t, t, h), rgba),
        Part((0, -o / 2 + t / 2, h / 2), (o - 2 * t, t, h), rgba),
        Part((0, 0, f + 0.0005), (o - 2 * t - 0.004, o - 2 * t - 0.004, 0.001), _shade(rgba, 0.55)),
    ]
    lid_len = o + 0.004
    lid = [
        Part((lid_len / 2, 0, LID_T / 2), (lid_len, o + 0.004, LID_T), _shade(rgba, 1.12)),
        Part(
            (lid_len + TAB[0] / 2, 0, LID_T / 2),
            (TAB[0], TAB[1], LID_T),
            _shade(rgba, 0.7),
        ),
    ]
    model = FurnitureModel(
        links=[LinkModel("base", base), LinkModel("lid", lid, mass=0.2)],
        joints=[
            JointModel(
                "lid_hinge",
                "revolute",
                "base",
                "lid",
                (-o / 2 - 0.002, 0.0, h),
                (0.0, -1.0, 0.0),
                0.0,
                LID_OPEN,
            )
        ],
        regions=[],
        articulation="lid_hinge",
        open_position=LID_OPEN,
        interact_point=(o / 2, 0.0, h),
    )
    q = (o - 2 * t) / 4
    spots = tuple((sx * q, sy * q, f) for sx in (1, -1) for sy in (-1, 1))
    back = o * math.sin(LID_OPEN - math.pi / 2) + 0.01
    return PieceModel(
        model,
        (-o / 2 - back, o / 2 + TAB[0], -o / 2, o / 2),
        h + LID_T,
        spots,
        inner=(o / 2 - t, o / 2 - t),
    )


def drawer_model(rgba: RGBA) -> PieceModel:
    d, w, h = DRAWER_OUT
    bd, bw, bh = DRAWER_BOX
    t = 0.008
    z0 = DRAWER_Z0
    carcass = [
        Part((0, 0, h - t / 2), (d, w, t), rgba),
        Part((0, 0, t / 2 - 0.002), (d, w, t - 0.004), _shade(rgba, 0.85)),
        Part((0, w / 2 - t / 2, h / 2), (d, t, h), _shade(rgba, 0.9)),
        Part((0, -w / 2 + t / 2, h / 2), (d, t, h), _shade(rgba, 0.9)),
        Part((-d / 2 + t / 2, 0, h / 2), (t, w - 2 * t, h), _shade(rgba, 0.9)),
    ]
    x_front = d / 2 - t / 2
    front_h = h - 2 * t - 0.006
    drawer = [
        Part((x_front - bd / 2, 0, z0 + t / 2), (bd, bw, t), _shade(rgba, 0.75)),
        Part((x_front - bd + t / 2, 0, z0 + bh / 2), (t, bw, bh), _shade(rgba, 0.85)),
        Part((x_front - bd / 2, bw / 2 - t / 2, z0 + bh / 2), (bd, t, bh), _shade(rgba, 0.85)),
        Part((x_front - bd / 2, -bw / 2 + t / 2, z0 + bh / 2), (bd, t, bh), _shade(rgba, 0.85)),
        Part((x_front, 0, t + front_h / 2 + 0.002), (t, w - 2 * t - 0.004, front_h), rgba),
        Part(
            (x_front + HANDLE_OFF, 0, t + front_h * 0.55),
            HANDLE,
            (0.2, 0.2, 0.22, 1.0),
        ),
        Part(
            (x_front + HANDLE_OFF / 2 + t / 4, HANDLE[1] / 2 - 0.006, t + front_h * 0.55),
            (HANDLE_OFF - t / 2, 0.01, 0.01),
            (0.2, 0.2, 0.22, 1.0),
        ),
        Part(
            (x_front + HANDLE_OFF / 2 + t / 4, -HANDLE[1] / 2 + 0.006, t + front_h * 0.55),
            (HANDLE_OFF - t / 2, 0.01, 0.01),
            (0.2, 0.2, 0.22, 1.0),
        ),
    ]
    model = FurnitureModel(
        links=[LinkModel("base", carcass), LinkModel("drawer", drawer, mass=0.3)],
        joints=[
            JointModel(
                "drawer_slide",
                "prismatic",
                "base",
                "drawer",
                (0.0, 0.0, 0.0),
                (1.0, 0.0, 0.0),
                0.0,
                DRAWER_TRAVEL,
            )
        ],
        regions=[],
        articulation="drawer_slide",
        open_position=DRAWER_TRAVEL,
        interact_point=(x_front + HANDLE_OFF, 0.0, t + front_h * 0.55),
    )
    exposed_x = x_front - DRAWER_TRAVEL / 2 - t / 2
    spots = tuple((exposed_x, sy * bw / 4.3, z0 + t) for sy in (-1, 1))
    return PieceModel(
        model,
        (-d / 2, d / 2 + HANDLE_OFF + DRAWER_TRAVEL + 0.01, -w / 2, w / 2),
        h,
        spots,
        spot_link="drawer",
        inner=(DRAWER_TRAVEL / 2, bw / 2 - t),
    )


def plate_model(rgba: RGBA) -> PieceModel:
    parts = [
        Part((0, 0, PLATE_H / 2), (2 * PLATE_R, 2 * PLATE_R, PLATE_H), rgba, cylinder=True),
        Part(
            (0, 0, PLATE_H + 0.0005),
            (2 * PLATE_R * 0.72, 2 * PLATE_R * 0.72, 0.001),
            _shade(rgba, 0.9),
            collide=False,
            cylinder=True,
        ),
    ]
    model = FurnitureModel(links=[LinkModel("base", parts)], joints=[], regions=[])
    r = PLATE_R * 0.45
    spots = ((0.0, 0.0, PLATE_H), (r, r, PLATE_H), (-r, -r, PLATE_H))
    return PieceModel(
        model, (-PLATE_R, PLATE_R, -PLATE_R, PLATE_R), PLATE_H, spots, inner=(PLATE_R, PLATE_R)
    )


def piece_model(model: str, rgba: RGBA) -> PieceModel:
    return {"box": box_model, "drawer": drawer_model, "plate": plate_model}[model](rgba)


# ----------------------------------------------------------------------------- objects


@dataclass(frozen=True)
class ObjectModel:
    """A graspable object, body frame at its bounding-box centre."""

    kind: str
    """``block``, ``cup`` or ``ball``."""
    mesh: trimesh.Trimesh
    half: tuple[float, float, float]
    mass: float
    grip_width: float
    """Width between the fingers when grasped."""
    grasp_dz: float
    """Height of the grasp point above the body centre."""
    top: float
    """Height of what rests on it (block top, cup rim) above the body centre."""


def cup_mesh() -> trimesh.Trimesh:
    r, h, w, b = CUP_R, CUP_H, CUP_WALL, CUP_BASE
    profile = [(0.0, 0.0), (r, 0.0), (r, h), (r - w, h), (r - w, b), (0.0, b)]
    m = meshes.revolve(profile, sections=24)
    m.apply_translation((0, 0, -h / 2))
    return m


def object_model(kind: str) -> ObjectModel:
    if kind == "block":
        s = BLOCK
        return ObjectModel(kind, meshes.box((s, s, s)), (s / 2,) * 3, 0.08, s, 0.0, s / 2)
    if kind == "cup":
        return ObjectModel(
            kind,
            cup_mesh(),
            (CUP_R, CUP_R, CUP_H / 2),
            0.07,
            2 * CUP_R,
            CUP_H * 0.08,
            CUP_H / 2,
        )
    if kind == "ball":
        m = trimesh.creation.icosphere(subdivisions=2, radius=BALL_R)
        return ObjectModel(kind, m, (BALL_R,) * 3, 0.05, 2 * BALL_R, 0.0, BALL_R)
    raise ValueError(f"unknown object model {kind!r}")


def cup_collision(n: int = 10) -> tuple[list, list, list, list]:
    """``(shape types, sizes, positions, orientations)`` of a cup's compound: a base disc
    (``[radius, height, 0]``) and a ring of wall boxes (half extents) standing on it."""
    from workbench.sim._pybullet import p

    types, halves, pos, orn = [], [], [], []
    types.append(p.GEOM_CYLINDER)
    halves.append([CUP_R, CUP_BASE, 0.0])
    pos.append([0, 0, -CUP_H / 2 + CUP_BASE / 2])
    orn.append([0, 0, 0, 1])
    seg = 2 * math.pi * (CUP_R - CUP_WALL / 2) / n
    for k in range(n):
        a = 2 * math.pi * k / n
        rr = CUP_R - CUP_WALL / 2
        types.append(p.GEOM_BOX)
        halves.append([CUP_WALL / 2, seg / 2 + 0.001, (CUP_H - CUP_BASE) / 2 - 0.0005])
        pos.append([rr * math.cos(a), rr * math.sin(a), CUP_BASE / 2 + 0.0005])
        orn.append([0, 0, math.sin(a / 2), math.cos(a / 2)])
    return types, halves, pos, orn


def table_meshes(
    size: tuple[float, float], height: float, rgba: RGBA
) -> list[tuple[trimesh.Trimesh, RGBA, tuple[float, float, float]]]:
    """The table top and legs as ``(mesh, colour, centre)`` in the table's frame (top centre)."""
    sx, sy = size
    t = 0.04
    out = [(meshes.box((sx, sy, t)), rgba, (0.0, 0.0, -t / 2))]
    leg = (0.05, 0.05, height - t)
    for ix in (-1, 1):
        for iy in (-1, 1):
            out.append(
                (
                    meshes.box(leg),
                    _shade(rgba, 0.7),
                    (ix * (sx / 2 - 0.06), iy * (sy / 2 - 0.06), -t - leg[2] / 2),
                )
            )
    return out


__all__ = [
    "BLOCK",
    "CUP_H",
    "CUP_R",
    "DRAWER_TRAVEL",
    "LID_OPEN",
    "ObjectModel",
    "PieceModel",
    "object_model",
    "piece_model",
]
