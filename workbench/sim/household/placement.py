"""Where an object can go: a deterministic free-spot search on a receptacle's placement regions.

A region is a rectangle on a supporting surface in its owner's frame (a counter top, a fridge
shelf, a drawer's bottom, a bowl's inside). A spot is free when the object's footprint (its
bounding box at the placement yaw) stays inside the region (or only its centre, for ``overhang``
regions such as a burner), clears the region's height limit, and overlaps neither the objects
already there (found geometrically from their bounding boxes) nor the furniture standing on the
region. The search walks a 2 cm grid: ordered by distance to a preferred point for a Put, drawn
uniformly by a seeded generator at reset.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from workbench.sim.household.scene import KitchenScene, Region, quat_yaw, rot2
from workbench.sim.state import WorldState

GRID = 0.02
MARGIN = 0.008


@dataclass(frozen=True)
class Spot:
    region: Region
    position: tuple[float, float, float]
    orientation: tuple[float, float, float, float]


def base_yaw(scene: KitchenScene, oid: str) -> float:
    """Elongated objects lie along the region's right axis (the long side of a counter)."""
    h = scene.objects[oid].half
    return math.pi / 2 if h[0] > 1.3 * h[1] else 0.0


def footprint(scene: KitchenScene, oid: str, yaw_rel: float) -> tuple[float, float, float]:
    h = scene.objects[oid].half
    c, s = abs(math.cos(yaw_rel)), abs(math.sin(yaw_rel))
    return (c * h[0] + s * h[1], s * h[0] + c * h[1], 2 * h[2])


def fits(reg: Region, hx: float, hy: float, height: float) -> bool:
    """Whether the object could go in the empty region at all."""
    if reg.clearance is not None and height > reg.clearance + 1e-6:
        return False
    if reg.overhang:
        return True
    return hx <= reg.size[0] / 2 + 1e-6 and hy <= reg.size[1] / 2 + 1e-6


def occupants(
    scene: KitchenScene, state: WorldState, reg: Region, exclude: set[str]
) -> list[tuple[str, tuple]]:
    """Objects in the region's volume, with their rectangles in the region frame."""
    origin, yaw = scene.region_frame(reg)
    inv = rot2(yaw).T
    top = origin[2] + (reg.clearance if reg.clearance is not None else 0.6)
    sx, sy = reg.size[0] / 2 + 0.05, reg.size[1] / 2 + 0.05
    out = []
    for oid, o in state.objects.items():
        if not o.active or o.held or oid in exclude or oid == reg.owner:
            continue
        lo, hi = scene.aabb(scene.objects[oid].body)
        if hi[2] < origin[2] - 0.005 or lo[2] > top:
            continue
        corners = np.array([[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]])
        local = (corners - origin[:2]) @ inv.T
        x0, y0 = local.min(axis=0)
        x1, y1 = local.max(axis=0)
        if x1 < -sx or x0 > sx or y1 < -sy or y0 > sy:
            continue
        out.append((oid, (float(x0), float(y0), float(x1), float(y1))))
    return out


def count_items(state: WorldState, reg: Region) -> int:
    return sum(
        1
        for o in state.objects.values()
        if o.active and not o.held and o.parent == reg.owner and o.region == reg.name
    )


def find_spot(
    scene: KitchenScene,
    state: WorldState,
    reg: Region,
    oid: str,
    yaw_rel: float,
    *,
    prefer_xy: np.ndarray | None = None,
    rng: np.random.Generator | None = None,
    exclude: set[str] | None = None,
) -> Spot | None:
    """A free spot for ``oid`` in ``reg`` (``None`` if there is none)."""
    hx, hy, height = footprint(scene, oid, yaw_rel)
    if not fits(reg, hx, hy, height):
        return None
    if reg.max_items is not None and count_items(state, reg) >= reg.max_items:
        return None
    if reg.overhang:
        lx, ly = reg.size[0] / 2, reg.size[1] / 2
    else:
        lx, ly = reg.size[0] / 2 - hx, reg.size[1] / 2 - hy
    nx, ny = int(math.floor(lx / GRID + 1e-9)), int(math.floor(ly / GRID + 1e-9))
    gx, gy = np.meshgrid(
        np.arange(-nx, nx + 1) * GRID, np.arange(-ny, ny + 1) * GRID, indexing="ij"
    )
    cand = np.column_stack([gx.ravel(), gy.ravel()])
    rects = [r for _, r in occupants(scene, state, reg, (exclude or set()) | {oid})] + list(
        reg.blockers
    )
    if rects:
        rr = np.asarray(rects)
        ok = ~(
            (cand[:, None, 0] - hx < rr[None, :, 2] + MARGIN)
            & (cand[:, None, 0] + hx > rr[None, :, 0] - MARGIN)
            & (cand[:, None, 1] - hy < rr[None, :, 3] + MARGIN)
            & (cand[:, None, 1] + hy > rr[None, :, 1] - MARGIN)
        ).any(axis=1)
        cand = cand[ok]
    if len(cand) == 0:
        return None
    origin, yaw = scene.region_frame(reg)
    if rng is not None:
        pick = cand[int(rng.integers(len(cand)))]
    elif prefer_xy is not None:
        local = rot2(yaw).T @ (np.asarray(prefer_xy[:2]) - origin[:2])
        d = np.round(np.linalg.norm(cand - local, axis=1), 6)
        order = np.lexsort((cand[:, 1], cand[:, 0], d))
        pick = cand[order[0]]
    else:
        d = np.round(np.linalg.norm(cand, axis=1), 6)
        pick = cand[np.lexsort((cand[:, 1], cand[:, 0], d))[0]]
    xy = origin[:2] + rot2(yaw) @ pick
    z = origin[2] + scene.objects[oid].rest + 0.0005
    return Spot(reg, (float(xy[0]), float(xy[1]), float(z)), quat_yaw(yaw + yaw_rel))


def regions_of(scene: KitchenScene, owner: str) -> list[Region]:
    if owner in scene.furniture:
        return scene.furniture[owner].regions
    c = scene.objects[owner].container
    return [c] if c is not None else []


def ordered_regions(scene: KitchenScene, owner: str, eye_z: float) -> list[Region]:
    """Regions to try for a Put: the one nearest eye level minus half a metre first."""
    regs = list(regions_of(scene, owner))
    if owner not in scene.furniture:
        return regs

    def key(r: Region) -> tuple[float, str]:
        z = scene.furniture[owner].origin[2] + r.center[2]
        return (round(abs(z - (eye_z - 0.5)), 4), r.name)

    return sorted(regs, key=key)
