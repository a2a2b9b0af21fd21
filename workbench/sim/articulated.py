"""Articulated box models: links of boxes, revolute or prismatic joints, placement regions.

A :class:`FurnitureModel` lists links made of boxes (and a few z-axis cylinders), joints (a door,
drawer or lid, plus fixed links for things that light up), placement regions, the floor area a
door or drawer sweeps, and an indicator whose colour shows on/off. :func:`urdf_text` turns it
into URDF for ``loadURDF``; :func:`link_meshes` gives the same boxes as trimesh meshes for a
browser mirror. Every scene kind builds its fixed pieces this way.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import trimesh

from workbench.sim.meshes import RGBA, Vec3, box, cylinder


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
    """A placement region in a link frame (see :class:`~workbench.sim.household.schema.RegionSpec`)."""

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
