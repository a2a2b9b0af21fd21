"""Where things go on the tabletop: seeded placement at reset, and free spots for Put.

Fixed pieces are oriented rectangles (their footprint with a tab or handle and the space a lid
or drawer sweeps); objects are circles. A seed draws every piece's and object's place in the
workspace sector in front of the robot (pieces face the robot), rejecting overlaps; the same
seed always gives the same layout. :func:`free_spot` finds where a held object can go in or on
a receptacle: the interior grid point farthest from what is already there, with room for the
object and the fingers that hold it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from workbench.core.errors import SceneFileError
from workbench.sim.tabletop.scene import TabletopScene, quat_yaw, yaw_of


@dataclass(frozen=True)
class Footprint:
    """A placed footprint in world xy: a polygon (pieces) or a circle (objects)."""

    centre: np.ndarray
    radius: float = 0.0
    poly: np.ndarray | None = None


def rot(yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s], [s, c]])


def piece_polygon(extent, centre, yaw: float) -> np.ndarray:
    x0, x1, y0, y1 = extent
    pts = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])
    return np.asarray(centre)[:2] + pts @ rot(yaw).T


def _seg_dist(pt: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    ab = b - a
    t = float(np.clip(np.dot(pt - a, ab) / max(float(np.dot(ab, ab)), 1e-12), 0.0, 1.0))
    return float(np.linalg.norm(pt - (a + t * ab)))


def _inside(pt: np.ndarray, poly: np.ndarray) -> bool:
    sign = 0.0
    for i in range(len(poly)):
        a, b = poly[i], poly[(i + 1) % len(poly)]
        cross = (b[0] - a[0]) * (pt[1] - a[1]) - (b[1] - a[1]) * (pt[0] - a[0])
        if sign == 0.0:
            sign = cross
        elif cross * sign < 0:
            return False
    return True


def _poly_gap(a: np.ndarray, b: np.ndarray) -> float:
    """Distance between two convex polygons (0 when they overlap)."""
    for p_, q in ((a, b), (b, a)):
        for pt in p_:
            if _inside(pt, q):
                return 0.0
    return min(
        _seg_dist(pt, q[i], q[(i + 1) % len(q)])
        for p_, q in ((a, b), (b, a))
        for pt in p_
        for i in range(len(q))
    )


def gap(f: Footprint, g: Footprint) -> float:
    """Free distance between two footprints (0 or negative when they touch or overlap)."""
    if f.poly is None and g.poly is None:
        return float(np.linalg.norm(f.centre - g.centre)) - f.radius - g.radius
    if f.poly is not None and g.poly is not None:
        return _poly_gap(f.poly, g.poly)
    poly, circ = (f, g) if f.poly is not None else (g, f)
    assert poly.poly is not None
    if _inside(circ.centre, poly.poly):
        return -circ.radius
    d = min(
        _seg_dist(circ.centre, poly.poly[i], poly.poly[(i + 1) % 4]) for i in range(len(poly.poly))
    )
    return d - circ.radius


def object_radius(scene: TabletopScene, oid: str) -> float:
    om = scene.objects[oid].model
    return math.hypot(om.half[0], om.half[1]) if om.kind == "block" else om.half[0]


def packed_radius(scene: TabletopScene, oid: str) -> float:
    """Radius an object takes in a box or the drawer, where blocks sit square to the walls."""
    om = scene.objects[oid].model
    return om.half[0] + 0.002 if om.kind == "block" else object_radius(scene, oid)


def _on_table(scene: TabletopScene, poly: np.ndarray, margin: float = 0.03) -> bool:
    t = scene.spec.table
    lo = np.array(t.center) - np.array(t.size) / 2 + margin
    hi = np.array(t.center) + np.array(t.size) / 2 - margin
    return bool(np.all(poly >= lo) and np.all(poly <= hi))


def _area(extent) -> float:
    return (extent[1] - extent[0]) * (extent[3] - extent[2])


def place_all(scene: TabletopScene, rng: np.random.Generator) -> dict[str, float]:
    """Seeded layout of every piece and object on the table; returns each piece's yaw.

    Pieces go first, largest first, in the outer part of the workspace; then the objects. A
    layout that leaves something without room is drawn again (from the same generator, so the
    result still depends only on the seed).

    Raises:
        SceneFileError: no layout found after many tries.
    """
    for _ in range(60):
        poses = _try_layout(scene, rng)
        if poses is not None:
            yaws: dict[str, float] = {}
            for iid, (xyz, yaw) in poses.items():
                scene.set_pose(iid, xyz, quat_yaw(yaw))
                if iid in scene.pieces:
                    yaws[iid] = yaw
            return yaws
    raise SceneFileError(f"{scene.spec.path}: no room on the table for every piece and object")


def _try_layout(
    scene: TabletopScene, rng: np.random.Generator
) -> dict[str, tuple[tuple[float, float, float], float]] | None:
    spec = scene.spec
    rnd = spec.randomisation
    base = scene.arm.base_pos[:2]
    half_angle = spec.workspace_half_angle
    placed: list[Footprint] = [Footprint(base, radius=0.2)]
    out: dict[str, tuple[tuple[float, float, float], float]] = {}
    jitter = math.radians(rnd.yaw_jitter_deg)
    r_lo, r_hi = rnd.workspace_radius
    pieces = sorted(
        (ps.id or "" for ps in spec.furniture),
        key=lambda pid: -_area(scene.pieces[pid].model.extent),
    )
    for pid in pieces:
        piece = scene.pieces[pid]
        lo, hi = max(r_lo + 0.12, 0.46), r_hi - 0.01
        for _ in range(60):
            r = float(rng.uniform(lo, hi))
            a = float(rng.uniform(-half_angle, half_angle))
            xy = base + r * np.array([math.sin(a), math.cos(a)])
            yaw = math.atan2(*(base - xy)[::-1]) + float(rng.uniform(-jitter, jitter)) / 3
            poly = piece_polygon(piece.model.extent, xy, yaw)
            fp = Footprint(xy, poly=poly)
            if _on_table(scene, poly) and all(gap(fp, o) >= rnd.gap for o in placed):
                placed.append(fp)
                out[pid] = ((float(xy[0]), float(xy[1]), scene.table_z), yaw)
                break
        else:
            return None
    for os_ in spec.objects:
        oid = os_.id or ""
        rad = object_radius(scene, oid)
        for _ in range(120):
            r = float(rng.uniform(r_lo, r_hi - 0.04))
            a = float(rng.uniform(-half_angle, half_angle))
            xy = base + r * np.array([math.sin(a), math.cos(a)])
            fp = Footprint(xy, radius=rad)
            circle = np.array([xy - rad, xy + rad])
            if _on_table(scene, circle) and all(gap(fp, o) >= rnd.gap for o in placed):
                placed.append(fp)
                yaw = float(rng.uniform(-jitter, jitter)) + math.atan2(*(xy - base)[::-1])
                z = scene.table_z + scene.objects[oid].model.half[2] + 0.0005
                out[oid] = ((float(xy[0]), float(xy[1]), z), yaw)
                break
        else:
            return None
    return out


# ----------------------------------------------------------------------------- Put spots


@dataclass(frozen=True)
class Spot:
    """Where a held object's centre goes and how the gripper turns for it."""

    position: np.ndarray
    """World xy of the object's centre and z of the supporting surface."""
    yaw: float
    """Tool yaw for the release (fingers along this direction)."""


def footprints_on_table(
    scene: TabletopScene, exclude: set[str], robot_radius: float = 0.2
) -> list[Footprint]:
    out = [Footprint(scene.arm.base_pos[:2], radius=robot_radius)]
    for pid, piece in scene.pieces.items():
        pos, quat = scene.pose(pid)
        out.append(Footprint(pos[:2], poly=piece_polygon(piece.model.extent, pos, yaw_of(quat))))
    for oid in scene.objects:
        if oid in exclude:
            continue
        pos, _ = scene.pose(oid)
        if pos[2] < scene.table_z - 0.2:
            continue
        out.append(Footprint(pos[:2], radius=object_radius(scene, oid)))
    return out


def table_spot(
    scene: TabletopScene,
    oid: str,
    prefer: np.ndarray,
    exclude: set[str],
    min_gap: float = 0.025,
) -> Spot | None:
    """The free table spot nearest ``prefer`` (in the workspace) with room for ``oid``."""
    rad = object_radius(scene, oid) + 0.016
    others = footprints_on_table(scene, exclude | {oid})
    base = scene.arm.base_pos[:2]
    r_lo, r_hi = scene.spec.randomisation.workspace_radius
    best: tuple[float, np.ndarray] | None = None
    for dx in np.arange(-0.6, 0.601, 0.02):
        for dy in np.arange(-0.6, 0.601, 0.02):
            xy = np.asarray(prefer[:2], dtype=float) + np.array([dx, dy])
            r = float(np.linalg.norm(xy - base))
            if not (r_lo <= r <= r_hi - 0.02):
                continue
            d = float(np.hypot(dx, dy))
            if best is not None and d >= best[0]:
                continue
            fp = Footprint(xy, radius=rad)
            if not _on_table(scene, np.array([xy - rad, xy + rad])):
                continue
            if all(gap(fp, o) >= min_gap for o in others):
                best = (d, xy)
    if best is None:
        return None
    xy = best[1]
    yaw = math.atan2(*(xy - base)[::-1]) + math.pi / 2
    return Spot(np.array([xy[0], xy[1], scene.table_z]), yaw)


def container_spot(
    scene: TabletopScene, pid: str, oid: str, contents: list[str], grip_half: float
) -> Spot | None:
    """The interior point of a box, the drawer or the plate with most room for ``oid`` and for
    the fingers around it (open by :data:`GRIP_MARGIN` each side, as for the Pickup that may
    come later), and the tool yaw that gives them the most room."""
    from workbench.sim.tabletop.robot import FINGER, GRIP_MARGIN

    piece = scene.pieces[pid]
    pm = piece.model
    link = pm.spot_link
    cx = float(np.mean([s[0] for s in pm.spots]))
    z = pm.spots[0][2]
    hx, hy = pm.inner
    rad = packed_radius(scene, oid)
    walled = piece.type != "Plate"
    reach = grip_half + GRIP_MARGIN + FINGER[0]
    finger_centre = grip_half + GRIP_MARGIN + FINGER[0] / 2
    taken = []
    for other in contents:
        pos, _ = scene.pose(other)
        taken.append((pos[:2], packed_radius(scene, other)))
    best: tuple[tuple[float, float, float], np.ndarray, float] | None = None
    _, piece_yaw = scene.piece_frame(pid)
    for lx in np.arange(-hx, hx + 1e-9, 0.01):
        for ly in np.arange(-hy, hy + 1e-9, 0.01):
            if walled and (abs(lx) > hx - rad - 0.004 or abs(ly) > hy - rad - 0.004):
                continue
            if not walled and math.hypot(lx, ly) > hx * 0.75:
                continue
            w = scene.to_world(pid, (cx + lx, ly, z), link)
            clear = min((float(np.linalg.norm(w[:2] - t)) - rad - r for t, r in taken), default=1.0)
            if clear < 0.006:
                continue
            for axis in (0, 1):
                a, b = (lx, ly) if axis == 0 else (ly, lx)
                ha, hb = (hx, hy) if axis == 0 else (hy, hx)
                slack = 1.0
                if walled:
                    slack = min(ha - abs(a) - reach, hb - abs(b) - FINGER[1] / 2)
                    if slack < 0.002:
                        continue
                yaw = piece_yaw + (0.0 if axis == 0 else math.pi / 2)
                d = np.array([math.cos(yaw), math.sin(yaw)])
                fingers = [w[:2] + sgn * finger_centre * d for sgn in (1, -1)]
                f_clear = min(
                    (float(np.linalg.norm(f - t)) - r - 0.012 for f in fingers for t, r in taken),
                    default=1.0,
                )
                if f_clear < 0.004:
                    continue
                score = (min(clear, f_clear, 1.0), min(slack, 0.03), -math.hypot(lx, ly))
                if best is None or score > best[0]:
                    best = (score, w, yaw)
    if best is None:
        return None
    return Spot(best[1], best[2])


__all__ = ["Footprint", "Spot", "container_spot", "gap", "packed_radius", "place_all", "table_spot"]
