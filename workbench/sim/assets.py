"""Geometry, built in code: trimesh meshes for objects and box models (URDF) for furniture.

Objects (food, tools, dishes) are trimesh primitives — revolved profiles, boxes, extruded convex
sections — in a body frame centred on their bounding box. Sliceable objects also carry their
three pre-cut pieces. Movable receptacles (Bowl, Mug, Pan ...) describe the region their
contents rest on.

Furniture is a :class:`FurnitureModel`: links made of boxes (and a few cylinders), joints (a
revolute door or a prismatic drawer, fixed indicator links for things that light up), placement
regions, the floor area a door or drawer sweeps, and an indicator whose colour shows on/off.
:func:`urdf_text` turns it into URDF for ``loadURDF``; the same boxes become trimesh meshes for a
browser mirror (:func:`link_meshes`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import trimesh

from workbench.sim import rules
from workbench.sim.scene_schema import FurnitureSpec, RegionSpec

RGBA = tuple[float, float, float, float]
Vec3 = tuple[float, float, float]

HANDLE_RGBA: RGBA = (0.22, 0.22, 0.24, 1.0)
TRANSPARENT: RGBA = (1.0, 1.0, 1.0, 0.0)


def rgba(rgb: tuple[float, float, float], alpha: float = 1.0) -> RGBA:
    return (float(rgb[0]), float(rgb[1]), float(rgb[2]), alpha)


def shade(c: RGBA, k: float) -> RGBA:
    """Darken (k<1) or lighten (k>1, towards white) a colour."""
    if k <= 1:
        return (c[0] * k, c[1] * k, c[2] * k, c[3])
    t = min(1.0, k - 1.0)
    return (c[0] + (1 - c[0]) * t, c[1] + (1 - c[1]) * t, c[2] + (1 - c[2]) * t, c[3])


# ----------------------------------------------------------------------------- mesh helpers


def box(size: Vec3, center: Vec3 = (0.0, 0.0, 0.0)) -> trimesh.Trimesh:
    m = trimesh.creation.box(extents=size)
    m.apply_translation(center)
    return m


def cylinder(
    radius: float, height: float, center: Vec3 = (0.0, 0.0, 0.0), sections: int = 16
) -> trimesh.Trimesh:
    m = trimesh.creation.cylinder(radius=radius, height=height, sections=sections)
    m.apply_translation(center)
    return m


def revolve(profile: list[tuple[float, float]], sections: int = 16) -> trimesh.Trimesh:
    """Revolve a ``(radius, z)`` polyline about z; start and end on the axis for a closed solid."""
    return trimesh.creation.revolve(np.asarray(profile, dtype=float), sections=sections)


def prism(polygon_yz: np.ndarray, x0: float, x1: float) -> trimesh.Trimesh:
    """Extrude a convex, counter-clockwise ``(y, z)`` polygon along x from ``x0`` to ``x1``."""
    poly = np.asarray(polygon_yz, dtype=float)
    n = len(poly)
    verts = np.vstack(
        [np.column_stack([np.full(n, x0), poly]), np.column_stack([np.full(n, x1), poly])]
    )
    faces = []
    for i in range(1, n - 1):
        faces.append([0, i + 1, i])
        faces.append([n, n + i, n + i + 1])
    for i in range(n):
        j = (i + 1) % n
        faces.append([i, j, n + j])
        faces.append([i, n + j, n + i])
    m = trimesh.Trimesh(vertices=verts, faces=np.asarray(faces), process=False)
    if m.volume < 0:
        m.invert()
    return m


def concat(meshes: list[trimesh.Trimesh]) -> trimesh.Trimesh:
    return trimesh.util.concatenate(meshes)


def ellipsoid(
    radius: float, scale: Vec3, center: Vec3 = (0.0, 0.0, 0.0), subdivisions: int = 1
) -> trimesh.Trimesh:
    m = trimesh.creation.icosphere(subdivisions=subdivisions, radius=radius)
    m.apply_scale(scale)
    m.apply_translation(center)
    return m


def render_arrays(mesh: trimesh.Trimesh, smooth: bool) -> tuple[list, list, list]:
    """Vertices, indices and normals for ``createVisualShape(GEOM_MESH)``.

    Flat shading duplicates vertices per face; smooth shading averages face normals per vertex
    (computed here with numpy: trimesh's own vertex normals need scipy).
    """
    fn = np.asarray(mesh.face_normals)
    if smooth:
        v = np.asarray(mesh.vertices)
        n = np.zeros_like(v)
        for k in range(3):
            np.add.at(n, mesh.faces[:, k], fn)
        n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)
        return v.tolist(), mesh.faces.reshape(-1).tolist(), n.tolist()
    v = np.asarray(mesh.vertices)[mesh.faces].reshape(-1, 3)
    n = np.repeat(fn, 3, axis=0)
    return v.tolist(), list(range(len(v))), n.tolist()


def hull_points(mesh: trimesh.Trimesh, decimals: int = 5) -> list:
    """Unique vertices; pybullet builds the convex hull of these for collision."""
    return np.unique(np.round(np.asarray(mesh.vertices), decimals), axis=0).tolist()


# ----------------------------------------------------------------------------- objects


@dataclass(frozen=True)
class ContainerRegion:
    """Where contents rest inside a movable receptacle, in its body frame."""

    center: Vec3
    size: tuple[float, float]
    clearance: float | None = None
    max_items: int | None = None
    overhang: bool = True


@dataclass
class ObjectAsset:
    """A pickupable type's geometry in its body frame (origin at the bounding-box centre)."""

    type: str
    mesh: trimesh.Trimesh
    rgba: RGBA
    smooth: bool = False
    mass: float = 0.2
    container: ContainerRegion | None = None
    pieces: list[tuple[trimesh.Trimesh, Vec3]] = field(default_factory=list)
    """Sliced pieces: (mesh centred on itself, centre in this body's frame)."""

    @property
    def half_extents(self) -> np.ndarray:
        b = self.mesh.bounds
        return (b[1] - b[0]) / 2.0

    @property
    def rest_height(self) -> float:
        """Distance from the body origin down to the lowest point."""
        return float(-self.mesh.bounds[0][2])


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


def _recentre(asset_mesh: trimesh.Trimesh) -> np.ndarray:
    shift = -asset_mesh.bounds.mean(axis=0)
    asset_mesh.apply_translation(shift)
    return shift


def _finish(
    type_: str,
    mesh: trimesh.Trimesh,
    rgb: tuple[float, float, float],
    *,
    smooth: bool = False,
    mass: float = 0.2,
    container: ContainerRegion | None = None,
    pieces: list[trimesh.Trimesh] | None = None,
) -> ObjectAsset:
    shift = _recentre(mesh)
    if container is not None:
        c = np.asarray(container.center) + shift
        container = ContainerRegion(
            tuple(c.tolist()),
            container.size,
            container.clearance,
            container.max_items,
            container.overhang,
        )
    out_pieces = []
    for p in pieces or []:
        p.apply_translation(shift)
        centre = p.bounds.mean(axis=0)
        p.apply_translation(-centre)
        out_pieces.append((p, tuple(centre.tolist())))
    return ObjectAsset(type_, mesh, rgba(rgb), smooth, mass, container, out_pieces)


def _fruit(type_: str, r: float, scale: Vec3, cut: float, rgb, mass: float) -> ObjectAsset:
    prof = _sphere_profile(r, cut)
    m = revolve(prof, sections=14)
    m.apply_scale(scale)
    return _finish(type_, m, rgb, smooth=True, mass=mass, pieces=_slice_revolved(prof, scale))


def _hollow(profile, rgb, type_, container: ContainerRegion, extras=(), mass=0.3) -> ObjectAsset:
    m = concat([revolve(profile, sections=18), *extras])
    return _finish(type_, m, rgb, mass=mass, container=container)


def _utensil(
    head: list[trimesh.Trimesh], handle_len: float, handle_w: float, handle_t: float, rgb, type_
) -> ObjectAsset:
    handle = box((handle_len, handle_w, handle_t), (-handle_len / 2, 0, handle_t / 2))
    return _finish(type_, concat([handle, *head]), rgb, mass=0.05)


def _bread() -> ObjectAsset:
    sec = _loaf_section(0.11, 0.065, 0.035)
    length = 0.24
    m = prism(sec, -length / 2, length / 2)
    gap = 0.004
    edges = np.linspace(-length / 2, length / 2, 4)
    pieces = [prism(sec, edges[k] + gap / 2, edges[k + 1] - gap / 2) for k in range(3)]
    return _finish("Bread", m, (0.8, 0.56, 0.27), mass=0.3, pieces=pieces)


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
    return _finish("Kettle", concat([body, spout, *handle]), (0.78, 0.12, 0.3), mass=0.6)


def _ladle() -> ObjectAsset:
    cup = revolve(
        [(0, 0), (0.035, 0.005), (0.045, 0.035), (0.04, 0.035), (0.03, 0.01), (0, 0.006)], 12
    )
    cup.apply_translation((0.04, 0, 0))
    handle = box((0.22, 0.014, 0.008), (-0.11 - 0.005, 0, 0.035))
    return _finish("Ladle", concat([cup, handle]), (0.48, 0.55, 0.72), mass=0.1)


def _shaker(type_: str, rgb) -> ObjectAsset:
    m = revolve([(0, 0), (0.021, 0), (0.021, 0.07), (0.017, 0.085), (0, 0.088)], 14)
    return _finish(type_, m, rgb, mass=0.1)


OBJECT_BUILDERS: dict[str, Callable[[], ObjectAsset]] = {
    "Apple": lambda: _fruit("Apple", 0.04, (1, 1, 1), 0.8, (0.8, 0.08, 0.1), 0.2),
    "Tomato": lambda: _fruit("Tomato", 0.036, (1, 1, 0.85), 0.75, (0.96, 0.3, 0.12), 0.15),
    "Potato": lambda: _fruit("Potato", 0.035, (1.45, 1.0, 0.8), 0.7, (0.62, 0.46, 0.26), 0.2),
    "Lettuce": lambda: _fruit("Lettuce", 0.072, (1, 1, 0.85), 0.7, (0.45, 0.8, 0.3), 0.3),
    "Egg": lambda: _finish(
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
    "DishSponge": lambda: _finish(
        "DishSponge", box((0.1, 0.065, 0.03)), (0.98, 0.85, 0.15), mass=0.02
    ),
    "Book": lambda: _finish("Book", box((0.2, 0.14, 0.035)), (0.45, 0.22, 0.62), mass=0.4),
    "CellPhone": lambda: _finish(
        "CellPhone", box((0.14, 0.07, 0.01)), (0.08, 0.08, 0.1), mass=0.15
    ),
    "WineBottle": lambda: _finish(
        "WineBottle",
        revolve([(0, 0), (0.035, 0), (0.035, 0.2), (0.013, 0.25), (0.013, 0.3), (0, 0.3)], 16),
        (0.1, 0.36, 0.16),
        mass=0.8,
    ),
}
"""Pickupable types this module can build."""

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


def build_object_asset(type_: str) -> ObjectAsset:
    """A fresh asset for a type (raises ``KeyError`` for a type without a builder)."""
    asset = OBJECT_BUILDERS[type_]()
    if rules.is_sliceable(type_) and len(asset.pieces) != 3:
        raise AssertionError(f"{type_} must come with 3 pieces")
    return asset


def agent_mesh(radius: float, height: float, camera_height: float) -> trimesh.Trimesh:
    """The agent body in its frame (origin at the floor below its centre)."""
    body = cylinder(radius * 0.9, height, (0, 0, height / 2), sections=20)
    head = box((0.16, 0.2, 0.12), (0.0, 0, camera_height - 0.02))
    eye = box((0.04, 0.12, 0.04), (0.09, 0, camera_height))
    return concat([body, head, eye])


# ----------------------------------------------------------------------------- furniture


@dataclass(frozen=True)
class Part:
    """One box (or z-axis cylinder) of a link, in the link frame."""

    center: Vec3
    size: Vec3
    rgba: RGBA
    collide: bool = True
    cylinder: bool = False


@dataclass
class LinkModel:
    name: str
    parts: list[Part]
    mass: float = 0.0


@dataclass(frozen=True)
class JointModel:
    name: str
    kind: str
    """``revolute``, ``prismatic`` or ``fixed``."""
    parent: str
    child: str
    origin: Vec3
    axis: Vec3 = (0.0, 0.0, 1.0)
    lower: float = 0.0
    upper: float = 0.0


@dataclass(frozen=True)
class RegionModel:
    """A placement region in a link frame (see :class:`~workbench.sim.scene_schema.RegionSpec`)."""

    name: str
    link: str
    center: Vec3
    size: tuple[float, float]
    clearance: float | None
    inside: bool
    max_items: int | None
    overhang: bool
    walled: bool = False


@dataclass
class FurnitureModel:
    links: list[LinkModel]
    joints: list[JointModel]
    regions: list[RegionModel]
    sweep: list[list[tuple[float, float]]] = field(default_factory=list)
    """Floor polygons (base frame) a door or drawer passes through when it moves."""
    indicator: tuple[str, RGBA, RGBA] | None = None
    """``(link, rgba when on, rgba when off)`` for toggleable appliances."""
    articulation: str | None = None
    """The door or drawer joint's name."""
    open_position: float = 0.0
    interact_point: Vec3 = (0.0, 0.0, 0.0)
    """Where the camera looks for Open/Close/Toggle (base frame)."""


def _regions_from_spec(specs: list[RegionSpec]) -> list[RegionModel]:
    return [
        RegionModel(
            r.name,
            r.link,
            r.center,
            r.size,
            r.clearance,
            r.inside,
            r.max_items,
            r.overhang,
            r.walled,
        )
        for r in specs
    ]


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
        regions = _regions_from_spec(spec.regions)
    else:
        regions = []
        tops = [s - t for s in sorted(spec.shelves)] + [h - t]
        depth = min(d - t - 0.08, 0.3)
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
        regions = _regions_from_spec(spec.regions)
    else:
        span = min(travel, dd) - 0.12
        regions = [
            RegionModel(
                "drawer",
                "drawer",
                (d / 2 - 0.1 - span / 2, 0.0, 0.01),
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


def _top_region(spec: FurnitureSpec, z: float, margin: float) -> list[RegionModel]:
    if spec.regions is not None:
        return _regions_from_spec(spec.regions)
    w, d, _ = spec.size
    return [
        RegionModel(
            "top", "base", (0.0, 0.0, z), (d - 2 * margin, w - 2 * margin), None, False, None, False
        )
    ]


def _slab(spec: FurnitureSpec) -> FurnitureModel:
    w, d, h = spec.size
    parts = [Part((0, 0, h - 0.02), (d, w, 0.04), rgba(spec.color))]
    return FurnitureModel(
        [LinkModel("base", parts)], [], _top_region(spec, h, 0.04), interact_point=(d / 2, 0, h)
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
        [LinkModel("base", parts)], [], _top_region(spec, h, 0.05), interact_point=(d / 2, 0, h)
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
        regions = _regions_from_spec(spec.regions)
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
        regions = _regions_from_spec(spec.regions)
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
        regions = _regions_from_spec(spec.regions)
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
        regions = _regions_from_spec(spec.regions)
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
}


def build_furniture_model(spec: FurnitureSpec) -> FurnitureModel:
    assert spec.model is not None
    return MODEL_BUILDERS[spec.model](spec)


def _fmt(v) -> str:
    return " ".join(f"{float(x):.6g}" for x in v)


def _box_inertia(mass: float, size: Vec3) -> tuple[float, float, float]:
    x, y, z = size
    return (mass * (y * y + z * z) / 12, mass * (x * x + z * z) / 12, mass * (x * x + y * y) / 12)


def urdf_text(model: FurnitureModel, name: str) -> str:
    """URDF for a furniture model (inertial frames at the link origins, so link frame = COM frame)."""
    out = [f'<robot name="{name}">']
    for link in model.links:
        out.append(f'<link name="{link.name}">')
        if link.mass > 0:
            ext = (
                np.max(
                    [np.abs(np.asarray(p.center)) + np.asarray(p.size) / 2 for p in link.parts],
                    axis=0,
                )
                * 2
            )
            ixx, iyy, izz = _box_inertia(link.mass, tuple(ext))
        else:
            ixx = iyy = izz = 0.0
        out.append(
            f'<inertial><origin xyz="0 0 0"/><mass value="{link.mass}"/>'
            f'<inertia ixx="{ixx:.6g}" iyy="{iyy:.6g}" izz="{izz:.6g}" ixy="0" ixz="0" iyz="0"/></inertial>'
        )
        for k, p in enumerate(link.parts):
            if p.cylinder:
                geom = f'<cylinder radius="{p.size[0] / 2:.6g}" length="{p.size[2]:.6g}"/>'
            else:
                geom = f'<box size="{_fmt(p.size)}"/>'
            out.append(
                f'<visual><origin xyz="{_fmt(p.center)}"/><geometry>{geom}</geometry>'
                f'<material name="{link.name}_{k}"><color rgba="{_fmt(p.rgba)}"/></material></visual>'
            )
            if p.collide:
                out.append(
                    f'<collision><origin xyz="{_fmt(p.center)}"/><geometry>{geom}</geometry></collision>'
                )
        out.append("</link>")
    for j in model.joints:
        out.append(
            f'<joint name="{j.name}" type="{j.kind}"><parent link="{j.parent}"/><child link="{j.child}"/>'
            f'<origin xyz="{_fmt(j.origin)}"/><axis xyz="{_fmt(j.axis)}"/>'
            f'<limit lower="{j.lower:.6g}" upper="{j.upper:.6g}" effort="200" velocity="3"/></joint>'
        )
    out.append("</robot>")
    return "\n".join(out)


def link_meshes(link: LinkModel) -> list[tuple[trimesh.Trimesh, RGBA]]:
    """The link's parts as trimesh meshes in the link frame, one per part."""
    out = []
    for p in link.parts:
        if p.cylinder:
            m = cylinder(p.size[0] / 2, p.size[2], p.center, sections=20)
        else:
            m = box(p.size, p.center)
        out.append((m, p.rgba))
    return out
