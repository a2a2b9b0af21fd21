"""Mesh primitives shared by every scene kind: boxes, cylinders, revolved profiles, prisms.

Scene kinds build their objects and furniture from these as trimesh meshes; the same meshes feed
pybullet (:func:`render_arrays` for ``createVisualShape``, :func:`hull_points` for collision) and
any browser mirror.
"""

from __future__ import annotations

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


__all__ = [
    "HANDLE_RGBA",
    "RGBA",
    "TRANSPARENT",
    "Vec3",
    "box",
    "concat",
    "cylinder",
    "ellipsoid",
    "hull_points",
    "prism",
    "render_arrays",
    "revolve",
    "rgba",
    "shade",
]
