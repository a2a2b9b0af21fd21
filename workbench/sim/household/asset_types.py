"""What every object builder returns: a pickupable type's geometry, colours and contents region.

The builders of :mod:`workbench.sim.household.assets` (kitchen things),
:mod:`workbench.sim.household.assets_home` (living-room and bedroom things) and
:mod:`workbench.sim.household.assets_bath` (bathroom things) all produce an :class:`ObjectAsset`
through :func:`finish`, which puts the body frame at the centre of the object's bounding box.
Keeping these types (and the few colours the builders share) here lets the builder modules share
them without importing each other.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np
import trimesh

from workbench.sim.meshes import RGBA, Vec3, concat, rgba

RGB = tuple[float, float, float]
Accents = list[tuple[trimesh.Trimesh, RGB]]
"""Parts in colours of their own, as a builder hands them to :func:`finish`."""

BLACK: RGB = (0.06, 0.06, 0.07)
WHITE: RGB = (0.96, 0.96, 0.95)
SILVER: RGB = (0.78, 0.79, 0.82)
BRASS: RGB = (0.8, 0.64, 0.3)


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
    """The part drawn in ``rgba`` (the type's colour: a scene's colour override and dirt tint it)."""
    rgba: RGBA
    smooth: bool = False
    mass: float = 0.2
    container: ContainerRegion | None = None
    pieces: list[tuple[trimesh.Trimesh, Vec3]] = field(default_factory=list)
    """Sliced pieces: (mesh centred on itself, centre in this body's frame)."""
    accents: list[tuple[trimesh.Trimesh, RGBA]] = field(default_factory=list)
    """Parts in colours of their own (buttons, a label, a lid), one mesh per colour, in this
    body's frame. They keep their colour when the type's colour is overridden or tinted."""

    @functools.cached_property
    def shape(self) -> trimesh.Trimesh:
        """The whole object (``mesh`` and its accents): what collides, and what its bounds are."""
        if not self.accents:
            return self.mesh
        return concat([self.mesh, *(m for m, _ in self.accents)])

    @property
    def half_extents(self) -> np.ndarray:
        b = self.shape.bounds
        return (b[1] - b[0]) / 2.0

    @property
    def rest_height(self) -> float:
        """Distance from the body origin down to the lowest point."""
        return float(-self.shape.bounds[0][2])


def finish(
    type_: str,
    mesh: trimesh.Trimesh,
    rgb: RGB,
    *,
    smooth: bool = False,
    mass: float = 0.2,
    container: ContainerRegion | None = None,
    pieces: list[trimesh.Trimesh] | None = None,
    accents: Accents | None = None,
) -> ObjectAsset:
    """An asset from meshes built in any frame: moved so the origin is the bounding-box centre
    of the whole object, accents of one colour merged into one mesh."""
    parts = [m for m, _ in accents or []]
    whole = concat([mesh, *parts]) if parts else mesh
    shift = -whole.bounds.mean(axis=0)
    mesh.apply_translation(shift)
    by_colour: dict[RGBA, list[trimesh.Trimesh]] = {}
    for m, colour in accents or []:
        m.apply_translation(shift)
        by_colour.setdefault(rgba(colour), []).append(m)
    out_accents = [(ms[0] if len(ms) == 1 else concat(ms), c) for c, ms in by_colour.items()]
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
    return ObjectAsset(
        type_, mesh, rgba(rgb), smooth, mass, container, out_pieces, accents=out_accents
    )


__all__ = [
    "BLACK",
    "BRASS",
    "RGB",
    "SILVER",
    "WHITE",
    "Accents",
    "ContainerRegion",
    "ObjectAsset",
    "finish",
]
