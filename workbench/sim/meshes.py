"""Mesh primitives shared by every scene kind: boxes, cylinders, revolved profiles, prisms.

Also rods between two points or lying on the ground, flat rings and bars, rounded boxes
(superellipsoids), side profiles extruded across, and edits: turning a mesh about an axis,
flattening its bottom, keeping what lies above a height, laying a revolved solid level on its
side.

Scene kinds build their objects and furniture from these as trimesh meshes; the same meshes feed
pybullet (:func:`render_arrays` for ``createVisualShape``, :func:`hull_points` for collision) and
any browser mirror.
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Callable
from typing import Any

import numpy as np
import trimesh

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


def rotated(
    mesh: trimesh.Trimesh, angle: float, axis: Vec3, point: Vec3 = (0.0, 0.0, 0.0)
) -> trimesh.Trimesh:
    """``mesh`` turned in place by ``angle`` radians about ``axis`` through ``point``."""
    mesh.apply_transform(trimesh.transformations.rotation_matrix(angle, axis, point))
    return mesh


def rod(p0: Vec3, p1: Vec3, radius: float, sections: int = 8) -> trimesh.Trimesh:
    """A cylinder from ``p0`` to ``p1``."""
    return trimesh.creation.cylinder(radius=radius, segment=[p0, p1], sections=sections)


def ring(
    r_in: float, r_out: float, height: float, center: Vec3 = (0.0, 0.0, 0.0), sections: int = 16
) -> trimesh.Trimesh:
    """A flat annulus about z (a washer), ``height`` thick and centred on ``center``."""
    h = height / 2
    loop = [(r_in, -h), (r_out, -h), (r_out, h), (r_in, h), (r_in, -h)]
    m = trimesh.creation.revolve(np.asarray(loop, dtype=float), sections=sections)
    if m.volume < 0:
        m.invert()
    m.apply_translation(center)
    return m


def superellipsoid(
    half: Vec3, power_xy: float, power_z: float, count: tuple[int, int] = (8, 14)
) -> trimesh.Trimesh:
    """A rounded box: a sphere pushed out towards a box of half-sizes ``half``.

    Each coordinate of the unit sphere is raised to a power, keeping its sign: ``power < 1``
    squares the shape off (0.3 is nearly a box), 1 keeps it an ellipsoid.
    """
    m = trimesh.creation.uv_sphere(radius=1.0, count=list(count))
    v = np.asarray(m.vertices, dtype=float)
    p = np.array([power_xy, power_xy, power_z])
    v = np.sign(v) * np.abs(v) ** p * np.asarray(half)
    return trimesh.Trimesh(v, m.faces, process=False)


def flatten_below(mesh: trimesh.Trimesh, z: float) -> trimesh.Trimesh:
    """``mesh`` with every vertex below height ``z`` moved up to it: a flat bottom."""
    v = np.asarray(mesh.vertices, dtype=float).copy()
    v[:, 2] = np.maximum(v[:, 2], z)
    return trimesh.Trimesh(v, mesh.faces, process=False)


def extrude_xz(polygon_xz, y0: float, y1: float) -> trimesh.Trimesh:
    """Extrude a convex ``(x, z)`` polygon along y from ``y0`` to ``y1`` (a side profile)."""
    m = prism(np.asarray(polygon_xz, dtype=float), y0, y1)
    out = trimesh.Trimesh(np.asarray(m.vertices)[:, [1, 0, 2]], m.faces, process=False)
    if out.volume < 0:
        out.invert()
    return out


def flat_bar(
    p0: tuple[float, float], p1: tuple[float, float], width: float, height: float
) -> trimesh.Trimesh:
    """A bar standing on ``z = 0`` from ``p0`` to ``p1`` in plan."""
    dx, dy = p1[0] - p0[0], p1[1] - p0[1]
    mid = ((p0[0] + p1[0]) / 2, (p0[1] + p1[1]) / 2, height / 2)
    m = box((math.hypot(dx, dy), width, height), mid)
    return rotated(m, math.atan2(dy, dx), (0.0, 0.0, 1.0), mid)


def lying_rod(x0: float, x1: float, radius: float, sections: int = 8) -> trimesh.Trimesh:
    """A polygonal rod along x from ``x0`` to ``x1``, lying on one of its facets at ``z = 0``."""
    m = revolve([(0, 0), (radius, 0), (radius, x1 - x0), (0, x1 - x0)], sections)
    _lay_down(m, sections)
    m.apply_translation((x0, 0, radius * math.cos(math.pi / sections)))
    return m


def lay_level(parts: list[trimesh.Trimesh], sections: int) -> None:
    """Lay solids revolved about z (with ``sections``) down along +x, in place.

    A facet of each faces straight down, and the whole is tilted about y until it rests level
    on the facet under its middle, as a tapered thing (a bat, a brush) lies on its side.
    """
    for m in parts:
        _lay_down(m, sections)
    for _ in range(3):
        whole = concat(parts)
        xz = np.asarray(whole.vertices)[:, [0, 2]]
        slope = _lower_hull_slope(xz, float(whole.bounds.mean(axis=0)[0]))
        for m in parts:
            rotated(m, math.atan(slope), (0.0, 1.0, 0.0))


def _lay_down(m: trimesh.Trimesh, sections: int) -> None:
    rotated(m, math.pi / sections, (0.0, 0.0, 1.0))
    rotated(m, math.pi / 2, (0.0, 1.0, 0.0))


def _lower_hull_slope(points: np.ndarray, x: float) -> float:
    """Slope of the lower convex hull of ``(x, z)`` points where it passes under ``x``."""
    pts = sorted({(round(float(a), 7), round(float(b), 7)) for a, b in points})
    lower: list[tuple[float, float]] = []
    for pt in pts:
        while len(lower) >= 2:
            (ox, oz), (ax, az) = lower[-2], lower[-1]
            if (ax - ox) * (pt[1] - oz) - (az - oz) * (pt[0] - ox) > 0:
                break
            lower.pop()
        lower.append(pt)
    for (ax, az), (bx, bz) in zip(lower, lower[1:], strict=False):
        if ax <= x <= bx:
            return (bz - az) / (bx - ax)
    return 0.0


def faces_above(mesh: trimesh.Trimesh, z: float) -> trimesh.Trimesh:
    """The part of ``mesh`` whose faces lie wholly above height ``z``."""
    keep = (np.asarray(mesh.vertices)[mesh.faces][:, :, 2] > z).all(axis=1)
    out = trimesh.Trimesh(mesh.vertices, mesh.faces[keep], process=False)
    out.remove_unreferenced_vertices()
    return out


_PYBULLET_LISTS: dict[tuple[str, bytes, bool | int], Any] = {}
"""Every list handed to pybullet for a mesh shape, by the mesh's content.

pybullet's ``createVisualShape`` and ``createCollisionShape`` with ``GEOM_MESH`` keep two
references to the ``vertices``, ``indices`` and ``normals`` lists they are given and never release
them, so lists made afresh for every world would stay in memory for the life of the process (3 MB
for each floor plan room built). Handing pybullet the same lists for the same mesh bounds that to
one copy per distinct mesh: the object and agent models, which do not change between worlds."""


def _digest(mesh: trimesh.Trimesh) -> bytes:
    v = np.ascontiguousarray(mesh.vertices, dtype=float)
    f = np.ascontiguousarray(mesh.faces, dtype=np.int64)
    h = hashlib.blake2b(digest_size=16)
    h.update(str(v.shape).encode())
    h.update(v.tobytes())
    h.update(f.tobytes())
    return h.digest()


def _shared(kind: str, mesh: trimesh.Trimesh, option: bool | int, make: Callable[[], Any]) -> Any:
    key = (kind, _digest(mesh), option)
    hit = _PYBULLET_LISTS.get(key)
    if hit is None:
        hit = _PYBULLET_LISTS[key] = make()
    return hit


def render_arrays(mesh: trimesh.Trimesh, smooth: bool) -> tuple[list, list, list]:
    """Vertices, indices and normals for ``createVisualShape(GEOM_MESH)``.

    Flat shading duplicates vertices per face; smooth shading averages face normals per vertex
    (computed here with numpy: trimesh's own vertex normals need scipy). The same mesh gets the
    same lists, every time (see :data:`_PYBULLET_LISTS`): they are not to be changed.
    """
    return _shared("render", mesh, bool(smooth), lambda: _render_arrays(mesh, smooth))


def _render_arrays(mesh: trimesh.Trimesh, smooth: bool) -> tuple[list, list, list]:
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
    """Unique vertices; pybullet builds the convex hull of these for collision (the same list
    for the same mesh, as :func:`render_arrays`)."""
    return _shared(
        "hull",
        mesh,
        int(decimals),
        lambda: np.unique(np.round(np.asarray(mesh.vertices), decimals), axis=0).tolist(),
    )


__all__ = [
    "HANDLE_RGBA",
    "RGBA",
    "TRANSPARENT",
    "Vec3",
    "box",
    "concat",
    "cylinder",
    "ellipsoid",
    "extrude_xz",
    "faces_above",
    "flat_bar",
    "flatten_below",
    "hull_points",
    "lay_level",
    "lying_rod",
    "prism",
    "render_arrays",
    "revolve",
    "rgba",
    "ring",
    "rod",
    "rotated",
    "shade",
    "superellipsoid",
]
