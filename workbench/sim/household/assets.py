"""Geometry for pickupable objects and the agent, built in code as trimesh meshes.

Kitchen objects (food, tools, dishes) are trimesh primitives — revolved profiles, boxes, extruded convex
sections — in a body frame centred on their bounding box. Sliceable objects also carry their
three pre-cut pieces. Movable receptacles (Bowl, Mug, Pan ...) describe the region their
contents rest on. The same meshes feed pybullet (``createVisualShape``/``createCollisionShape``
with ``GEOM_MESH``) and any browser mirror (``KitchenWorld.meshes()``). Furniture geometry is in
:mod:`workbench.sim.household.furniture`; the things of living rooms, bedrooms and bathrooms
are built in :mod:`workbench.sim.household.assets_home` and
:mod:`workbench.sim.household.assets_bath`; :data:`OBJECT_BUILDERS` holds them all.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import trimesh

from workbench.sim.household import assets_bath, assets_home, rules
from workbench.sim.household.asset_types import ContainerRegion, ObjectAsset, finish
from workbench.sim.meshes import (
    Vec3,
    box,
    concat,
    cylinder,
    ellipsoid,
    prism,
    revolve,
)

# ----------------------------------------------------------------------------- objects


def _sphere_profile(r: float, cut: float, n: int = 8) -> list[tuple[float, float]]:
    """A sphere's profile from a flat bottom at ``z = -cut*r`` to the top pole."""
    z0 = -cut * r
    a0 = math.asin(max(-1.0, min(1.0, z0 / r)))
    pts = [(0.0, z0)]
    for a in np.linspace(a0, math.pi / 2, n):
        pts.append((max(0.0, r * math.cos(a)), r * math.sin(a)))
    pts[-1] = (0.0, r)
    return pts


def _section_of_revolved(profile: list[tuple[float, float]], scale: Vec3, x: float) -> np.ndarray:
    """The convex ``(y, z)`` cross-section at ``x`` of a revolved profile scaled by ``scale``."""
    sx, sy, sz = scale
    right = []
    for r, z in profile:
        hw = sy * math.sqrt(max(r * r - (x / sx) ** 2, 0.0))
        if hw > 1e-4:
            right.append((hw, z * sz))
    if len(right) < 2:
        right = [(1e-3, profile[0][1] * sz), (1e-3, profile[-1][1] * sz)]
    ring = right + [(-y, z) for y, z in reversed(right)]
    cleaned = [ring[0]]
    for p in ring[1:]:
        if math.dist(p, cleaned[-1]) > 1e-5:
            cleaned.append(p)
    if math.dist(cleaned[0], cleaned[-1]) <= 1e-5:
        cleaned.pop()
    return _ccw(np.asarray(cleaned))


def _ccw(poly: np.ndarray) -> np.ndarray:
    y, z = poly[:, 0], poly[:, 1]
    area = 0.5 * float(np.sum(y * np.roll(z, -1) - np.roll(y, -1) * z))
    return poly if area > 0 else poly[::-1]


def _slice_revolved(
    profile: list[tuple[float, float]], scale: Vec3, gap: float = 0.004
) -> list[trimesh.Trimesh]:
    """Three slabs across x of a scaled revolved solid, each extruded from its widest section."""
    rmax = max(r for r, _ in profile) * scale[0]
    edges = np.linspace(-rmax, rmax, 4)
    pieces = []
    for k in range(3):
        a, b = edges[k] + gap / 2, edges[k + 1] - gap / 2
        x_in = 0.0 if a <= 0 <= b else (a if a > 0 else b)
        poly = _section_of_revolved(profile, scale, x_in)
        pieces.append(prism(poly, a, b))
    return pieces


def _loaf_section(width: float, height: float, dome: float, n: int = 7) -> np.ndarray:
    pts = [(-width / 2, 0.0), (width / 2, 0.0), (width / 2, height)]
    for a in np.linspace(0, math.pi, n)[1:-1]:
        pts.append((width / 2 * math.cos(a), height + dome * math.sin(a)))
    pts.append((-width / 2, height))
    return _ccw(np.asarray(pts))


def _fruit(type_: str, r: float, scale: Vec3, cut: float, rgb, mass: float) -> ObjectAsset:
    prof = _sphere_profile(r, cut)
    m = revolve(prof, sections=14)
    m.apply_scale(scale)
    return finish(type_, m, rgb, smooth=True, mass=mass, pieces=_slice_revolved(prof, scale))


def _hollow(profile, rgb, type_, container: ContainerRegion, extras=(), mass=0.3) -> ObjectAsset:
    m = concat([revolve(profile, sections=18), *extras])
    return finish(type_, m, rgb, mass=mass, container=container)


def _utensil(
    head: list[trimesh.Trimesh], handle_len: float, handle_w: float, handle_t: float, rgb, type_
) -> ObjectAsset:
    handle = box((handle_len, handle_w, handle_t), (-handle_len / 2, 0, handle_t / 2))
    return finish(type_, concat([handle, *head]), rgb, mass=0.05)


def _bread() -> ObjectAsset:
    sec = _loaf_section(0.11, 0.065, 0.035)
    length = 0.24
    m = prism(sec, -length / 2, length / 2)
    gap = 0.004
    edges = np.linspace(-length / 2, length / 2, 4)
    pieces = [prism(sec, edges[k] + gap / 2, edges[k + 1] - gap / 2) for k in range(3)]
    return finish("Bread", m, (0.8, 0.56, 0.27), mass=0.3, pieces=pieces)


def _spoon() -> ObjectAsset:
    bowl = ellipsoid(0.022, (1.3, 0.9, 0.3), (0.025, 0, 0.006))
    return _utensil([bowl], 0.13, 0.012, 0.005, (0.72, 0.7, 0.45), "Spoon")


def _fork() -> ObjectAsset:
    parts = [box((0.03, 0.024, 0.004), (0.015, 0, 0.002))]
    for k in range(4):
        parts.append(box((0.045, 0.003, 0.003), (0.052, -0.009 + k * 0.006, 0.0015)))
    return _utensil(parts, 0.12, 0.013, 0.005, (0.55, 0.57, 0.65), "Fork")


def _knife(
    type_: str, blade: tuple[float, float], handle: tuple[float, float, float], rgb
) -> ObjectAsset:
    b = box((blade[0], blade[1], 0.003), (blade[0] / 2, 0, 0.0015))
    return _utensil([b], handle[0], handle[1], handle[2], rgb, type_)


def _kettle() -> ObjectAsset:
    body = revolve([(0, 0), (0.08, 0), (0.085, 0.09), (0.06, 0.16), (0.02, 0.175), (0, 0.175)], 16)
    spout = box((0.09, 0.025, 0.025), (0.11, 0, 0.11))
    handle = [
        box((0.025, 0.02, 0.09), (-0.105, 0, 0.12)),
        box((0.07, 0.02, 0.02), (-0.07, 0, 0.17)),
    ]
    return finish("Kettle", concat([body, spout, *handle]), (0.78, 0.12, 0.3), mass=0.6)


def _ladle() -> ObjectAsset:
    cup = revolve(
        [(0, 0), (0.035, 0.005), (0.045, 0.035), (0.04, 0.035), (0.03, 0.01), (0, 0.006)], 12
    )
    cup.apply_translation((0.04, 0, 0))
    handle = box((0.22, 0.014, 0.008), (-0.11 - 0.005, 0, 0.035))
    return finish("Ladle", concat([cup, handle]), (0.48, 0.55, 0.72), mass=0.1)


def _shaker(type_: str, rgb) -> ObjectAsset:
    m = revolve([(0, 0), (0.021, 0), (0.021, 0.07), (0.017, 0.085), (0, 0.088)], 14)
    return finish(type_, m, rgb, mass=0.1)


OBJECT_BUILDERS: dict[str, Callable[[], ObjectAsset]] = {
    "Apple": lambda: _fruit("Apple", 0.04, (1, 1, 1), 0.8, (0.8, 0.08, 0.1), 0.2),
    "Tomato": lambda: _fruit("Tomato", 0.036, (1, 1, 0.85), 0.75, (0.96, 0.3, 0.12), 0.15),
    "Potato": lambda: _fruit("Potato", 0.035, (1.45, 1.0, 0.8), 0.7, (0.62, 0.46, 0.26), 0.2),
    "Lettuce": lambda: _fruit("Lettuce", 0.072, (1, 1, 0.85), 0.7, (0.45, 0.8, 0.3), 0.3),
    "Egg": lambda: finish(
        "Egg",
        _scaled(revolve(_sphere_profile(0.022, 0.6), 12), (1, 1, 1.35)),
        (0.97, 0.93, 0.8),
        smooth=True,
        mass=0.06,
    ),
    "Bread": _bread,
    "Mug": lambda: _hollow(
        [(0, 0), (0.04, 0), (0.04, 0.095), (0.034, 0.095), (0.034, 0.008), (0, 0.008)],
        (0.25, 0.45, 0.85),
        "Mug",
        ContainerRegion((0, 0, 0.06), (0.04, 0.04), None, 1),
        extras=[
            box((0.012, 0.014, 0.06), (0.058, 0, 0.05)),
            box((0.02, 0.014, 0.012), (0.047, 0, 0.074)),
            box((0.02, 0.014, 0.012), (0.047, 0, 0.026)),
        ],
    ),
    "Cup": lambda: _hollow(
        [(0, 0), (0.03, 0), (0.037, 0.1), (0.032, 0.1), (0.026, 0.007), (0, 0.007)],
        (0.55, 0.85, 0.9),
        "Cup",
        ContainerRegion((0, 0, 0.06), (0.03, 0.03), None, 1),
    ),
    "Bowl": lambda: _hollow(
        [(0, 0), (0.05, 0), (0.085, 0.065), (0.079, 0.065), (0.045, 0.008), (0, 0.008)],
        (0.93, 0.55, 0.2),
        "Bowl",
        ContainerRegion((0, 0, 0.008), (0.09, 0.09), None, 3),
    ),
    "Plate": lambda: _hollow(
        [(0, 0), (0.07, 0), (0.11, 0.02), (0.105, 0.022), (0.065, 0.006), (0, 0.006)],
        (0.96, 0.96, 0.93),
        "Plate",
        ContainerRegion((0, 0, 0.006), (0.14, 0.14), None, 4),
    ),
    "Pan": lambda: _hollow(
        [(0, 0), (0.11, 0), (0.125, 0.05), (0.119, 0.05), (0.105, 0.006), (0, 0.006)],
        (0.2, 0.2, 0.22),
        "Pan",
        ContainerRegion((0, 0, 0.006), (0.16, 0.16), None, 4),
        extras=[box((0.18, 0.03, 0.02), (0.21, 0, 0.04))],
        mass=0.6,
    ),
    "Pot": lambda: _hollow(
        [(0, 0), (0.1, 0), (0.1, 0.13), (0.094, 0.13), (0.094, 0.008), (0, 0.008)],
        (0.6, 0.62, 0.66),
        "Pot",
        ContainerRegion((0, 0, 0.008), (0.14, 0.14), None, 4),
        extras=[
            box((0.04, 0.06, 0.015), (0.12, 0, 0.11)),
            box((0.04, 0.06, 0.015), (-0.12, 0, 0.11)),
        ],
        mass=0.8,
    ),
    "Kettle": _kettle,
    "Knife": lambda: _knife("Knife", (0.17, 0.026), (0.1, 0.022, 0.018), (0.78, 0.8, 0.86)),
    "ButterKnife": lambda: _knife(
        "ButterKnife", (0.11, 0.02), (0.09, 0.016, 0.012), (0.86, 0.76, 0.45)
    ),
    "Fork": _fork,
    "Spoon": _spoon,
    "Spatula": lambda: _utensil(
        [box((0.08, 0.06, 0.004), (0.04, 0, 0.002))],
        0.16,
        0.018,
        0.012,
        (0.9, 0.4, 0.55),
        "Spatula",
    ),
    "Ladle": _ladle,
    "SaltShaker": lambda: _shaker("SaltShaker", (0.95, 0.95, 0.97)),
    "PepperShaker": lambda: _shaker("PepperShaker", (0.16, 0.13, 0.12)),
    "DishSponge": lambda: finish(
        "DishSponge", box((0.1, 0.065, 0.03)), (0.98, 0.85, 0.15), mass=0.02
    ),
    "Book": lambda: finish("Book", box((0.2, 0.14, 0.035)), (0.45, 0.22, 0.62), mass=0.4),
    "CellPhone": lambda: finish("CellPhone", box((0.14, 0.07, 0.01)), (0.08, 0.08, 0.1), mass=0.15),
    "WineBottle": lambda: finish(
        "WineBottle",
        revolve([(0, 0), (0.035, 0), (0.035, 0.2), (0.013, 0.25), (0.013, 0.3), (0, 0.3)], 16),
        (0.1, 0.36, 0.16),
        mass=0.8,
    ),
    **assets_home.HOME_BUILDERS,
    **assets_bath.BATH_BUILDERS,
}
"""Pickupable types that have a model: the kitchen's, then the other rooms'."""

NO_MODEL: frozenset[str] = frozenset({"PaperTowel", "ToiletPaperRoll"})
"""Pickupable types of the domain table that no room holds and nothing builds: names from older
AI2-THOR releases, for what the rooms hold as PaperTowelRoll and ToiletPaper."""

SLICED_RGB: dict[str, tuple[float, float, float]] = {
    "AppleSliced": (0.96, 0.9, 0.62),
    "BreadSliced": (0.93, 0.8, 0.55),
    "LettuceSliced": (0.6, 0.9, 0.42),
    "PotatoSliced": (0.9, 0.76, 0.42),
    "TomatoSliced": (0.98, 0.42, 0.3),
}


def _scaled(m: trimesh.Trimesh, s: Vec3) -> trimesh.Trimesh:
    m.apply_scale(s)
    return m


_BUILT: dict[str, ObjectAsset] = {}


def build_object_asset(type_: str) -> ObjectAsset:
    """The asset of a type (raises ``KeyError`` for a type without a builder).

    Each type is built once per process and shared, so that the worlds of an evaluation, one
    per record's room, do not rebuild (or copy) their meshes: an asset is read, never changed
    (a colour of one object's own goes on its body, not into the asset)."""
    if type_ not in _BUILT:
        asset = OBJECT_BUILDERS[type_]()
        if rules.is_sliceable(type_) and len(asset.pieces) != 3:
            raise AssertionError(f"{type_} must come with 3 pieces")
        _BUILT[type_] = asset
    return _BUILT[type_]


def agent_mesh(radius: float, height: float, camera_height: float) -> trimesh.Trimesh:
    """The agent body in its frame (origin at the floor below its centre)."""
    body = cylinder(radius * 0.9, height, (0, 0, height / 2), sections=20)
    head = box((0.16, 0.2, 0.12), (0.0, 0, camera_height - 0.02))
    eye = box((0.04, 0.12, 0.04), (0.09, 0, camera_height))
    return concat([body, head, eye])
