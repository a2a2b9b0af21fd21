"""What the tabletop controller reads off the world: lookups, supports, heights, room to grip.

:class:`TabletopQueries` is the controller's read-only half (it never moves the arm): instance
lookups by type, what each object rests on (from contacts) and so its parent, the transfer height
that clears everything along a path, grasp poses with the yaw that leaves the fingers and palm
most room, where a held object goes on a receptacle, and where the tcp must be to release it
there. :class:`TabletopState` is the logical state it reads and the controller writes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from workbench.sim.state import WorldState
from workbench.sim.tabletop.camera import TabletopCameras
from workbench.sim.tabletop.layout import (
    Footprint,
    container_spot,
    footprints_on_table,
    gap,
    object_radius,
    piece_polygon,
    table_spot,
)
from workbench.sim.tabletop.robot import (
    FINGER,
    FINGERTIP_BELOW_TCP,
    GRIP_MARGIN,
    PALM,
    PALM_ABOVE_TCP,
)
from workbench.sim.tabletop.scene import TABLE_ID, TabletopScene, yaw_of

NEAR = 0.03
"""Push goal: footprints at most this far apart count as "against" each other."""
CLEARANCE = 0.05
"""Free height kept above everything the arm passes over."""


@dataclass
class TabletopState(WorldState):
    """The kitchen's logical state plus the grasp: parents are instance ids (``RedBox_1``)."""

    grasp: tuple | None = None
    """The held object's pose in the tcp frame ``(position, quaternion)``."""
    constraint: int | None = None
    """pybullet id of the assist constraint (re-created on restore)."""
    grasp_tries: dict[str, int] = field(default_factory=dict)
    """Missed grasps per object since it was last held (a redo turns the gripper)."""


def arc_points(base, a, b, n: int = 24) -> list[np.ndarray]:
    """Points (xy) of the path around ``base`` from ``a`` to ``b``: radius and angle change
    linearly, as in :meth:`~workbench.sim.tabletop.motion.Motion.arc`."""
    base = np.asarray(base, dtype=float)
    r0, r1 = (float(np.linalg.norm(np.asarray(v) - base)) for v in (a, b))
    a0 = math.atan2(a[1] - base[1], a[0] - base[0])
    a1 = a0 + (math.atan2(b[1] - base[1], b[0] - base[0]) - a0 + math.pi) % (2 * math.pi) - math.pi
    out = []
    for s in np.linspace(0.0, 1.0, n):
        r, ang = r0 + (r1 - r0) * s, a0 + (a1 - a0) * s
        out.append(base + r * np.array([math.cos(ang), math.sin(ang)]))
    return out


class TabletopQueries:
    """Read-only questions about one tabletop scene and its logical state."""

    scene: TabletopScene
    cams: TabletopCameras
    state: TabletopState

    def type_of(self, iid: str) -> str:
        return self.scene.types[iid]

    def instances(self, typ: str) -> list[str]:
        return sorted(i for i, t in self.scene.types.items() if t == typ)

    def kind(self, iid: str) -> str:
        sc = self.scene
        if iid == TABLE_ID:
            return "Table"
        if iid in sc.pieces:
            return (
                sc.pieces[iid].model.model.articulation
                and ("box" if sc.pieces[iid].type.endswith("Box") else "drawer")
                or "plate"
            )
        return sc.objects[iid].model.kind

    def is_open(self, iid: str) -> bool:
        return iid in self.state.furniture and self.state.furniture[iid].open

    def children(self, iid: str) -> list[str]:
        return self.state.children(iid)

    def enclosed(self, oid: str) -> bool:
        """Inside a closed box or drawer (at any depth)."""
        for par in self.state.chain(oid):
            if (
                par in self.scene.pieces
                and self.scene.pieces[par].openable
                and not self.is_open(par)
            ):
                return True
        return False

    def footprint(self, iid: str) -> Footprint:
        pos, quat = self.scene.pose(iid)
        if iid in self.scene.pieces:
            return Footprint(
                pos[:2], poly=piece_polygon(self.scene.pieces[iid].model.extent, pos, yaw_of(quat))
            )
        return Footprint(pos[:2], radius=object_radius(self.scene, iid))

    def support_of(self, oid: str) -> tuple[str | None, str | None]:
        """What an object rests on, from its contacts: ``(instance, link name)``."""
        sc = self.scene
        c = sc.client
        body = sc.objects[oid].body
        best: tuple[float, str, str] | None = None
        for cp in c.getContactPoints(bodyA=body):
            other = cp[2]
            if other == body or other == sc.arm.body or cp[7][2] < 0.5:
                continue
            iid = sc.body_instance.get(other)
            if iid is None:
                continue
            z = float(cp[5][2])
            link = "base"
            if iid in sc.pieces and cp[4] >= 0:
                link = next((n for n, li in sc.pieces[iid].links.items() if li == cp[4]), "base")
            if best is None or z > best[0] + 1e-4:
                best = (z, iid, link)
        return (best[1], best[2]) if best else (None, None)

    def resolve_parents(self) -> None:
        """Each object's parent from what it rests on. On a box's closed lid or on the drawer
        unit's top, the region is ``top``: on the piece, not in it."""
        st, sc = self.state, self.scene
        for oid, o in st.objects.items():
            if o.held:
                o.parent, o.region = None, None
                continue
            par, link = self.support_of(oid)
            if par in sc.pieces and sc.pieces[par].openable:
                lo, _ = sc.aabb(oid)
                top = sc.table_z + sc.pieces[par].model.height - 0.015
                if link == "lid" or (link == "base" and float(lo[2]) > top):
                    link = "top"
            if par is not None and par != o.parent:
                st.touched.add(oid)
            o.parent, o.region = par, link

    def safe_z(self, a, b, held: str | None, extra: float = 0.0) -> float:
        """Tcp height that clears everything near the path from ``a`` to ``b``: the arc around
        the robot's base that :meth:`Motion.arc` follows (and the straight segment)."""
        sc = self.scene
        a, b = np.asarray(a[:2], dtype=float), np.asarray(b[:2], dtype=float)
        path = [a + (b - a) * s for s in np.linspace(0.0, 1.0, 9)] + arc_points(
            sc.arm.base_pos[:2], a, b
        )
        reach = 0.1 + (object_radius(sc, held) if held else 0.0)
        top = sc.table_z
        for iid in list(sc.objects) + list(sc.pieces):
            if iid == held:
                continue
            lo, hi = sc.aabb(iid)
            if hi[2] < sc.table_z - 0.1:
                continue
            centre = (lo[:2] + hi[:2]) / 2
            half = float(np.linalg.norm(hi[:2] - lo[:2])) / 2
            near = min(float(np.linalg.norm(centre - pt)) for pt in path)
            if near <= half + reach:
                top = max(top, float(hi[2]))
        below = FINGERTIP_BELOW_TCP
        if held:
            tcp_z = self.scene.arm.tcp_pose()[0][2]
            lo, _ = sc.aabb(held)
            below = max(below, tcp_z - float(lo[2]))
        return max(top + CLEARANCE + below + extra, sc.table_z + 0.16)

    def grasp_pose(self, oid: str) -> tuple[np.ndarray, float]:
        """Tcp position and yaw for a top-down grasp of ``oid`` where it lies now: the yaw that
        leaves the fingers and the palm most room, high enough for the palm to clear the walls of
        a box the object is in."""
        sc = self.scene
        om = sc.objects[oid].model
        pos, quat = sc.pose(oid)
        m = np.asarray(sc.client.getMatrixFromQuaternion(quat)).reshape(3, 3)
        upright = abs(float(m[2, 2])) > 0.85
        lo, hi = sc.aabb(oid)
        base = sc.arm.base_pos[:2]
        radial = math.atan2(pos[1] - base[1], pos[0] - base[0])
        if om.kind == "block":
            centre_z = float((lo[2] + hi[2]) / 2)
            up = int(np.argmax(np.abs(m[2, :])))
            cands = [math.atan2(m[1, k], m[0, k]) for k in range(3) if k != up]
        elif upright:
            centre_z = float(pos[2]) + om.grasp_dz
            cands = [radial + k * math.pi / 8 for k in range(8)]
        else:
            centre_z = float((lo[2] + hi[2]) / 2)
            axis = m[:2, 2]
            cands = [math.atan2(axis[1], axis[0]) + math.pi / 2]
        z = max(centre_z, float(lo[2]) + FINGERTIP_BELOW_TCP + 0.005)
        container = self.state.objects[oid].parent
        if container in sc.pieces and sc.pieces[container].type != "Plate":
            wall_top = sc.table_z + self._wall_height(container)
            z = max(z, wall_top + 0.006 - PALM_ABOVE_TCP)
            z = min(z, float(hi[2]) - 0.012 + FINGERTIP_BELOW_TCP)
        half = om.grip_width / 2 + GRIP_MARGIN
        tcp = np.array([pos[0], pos[1], z])
        ranked = sorted(cands, key=lambda y: -self.gripper_room(tcp, y, half, {oid}))
        # A redo after a missed grasp tries the next best way round.
        tries = self.state.grasp_tries.get(oid, 0)
        return tcp, ranked[tries % len(ranked)]

    def _wall_height(self, pid: str) -> float:
        """Height of the walls around a box's or the drawer's contents."""
        from workbench.sim.tabletop.assets import DRAWER_BOX, DRAWER_Z0

        if self.scene.pieces[pid].type == "Drawer":
            return DRAWER_Z0 + DRAWER_BOX[2]
        return self.scene.pieces[pid].model.height

    def gripper_room(self, tcp, yaw: float, opening: float, ignore: set[str]) -> float:
        """Free distance around the fingers (open to ``opening`` either side of the tcp) and the
        palm, against objects and fixed pieces tall enough to touch them (negative: collision).
        Inside a box or the drawer, its walls count instead of its footprint."""
        sc, st = self.scene, self.state
        d = np.array([math.cos(yaw), math.sin(yaw)])
        n = np.array([-d[1], d[0]])
        xy = np.asarray(tcp[:2], dtype=float)

        def rect(cx: float, hx: float, hy: float) -> np.ndarray:
            c = xy + cx * d
            return np.array(
                [c + sx * hx * d + sy * hy * n for sx, sy in ((1, 1), (-1, 1), (-1, -1), (1, -1))]
            )

        fx, fy = FINGER[0] / 2, FINGER[1] / 2
        fingers = [Footprint(xy, poly=rect(s * (opening + fx), fx, fy)) for s in (1, -1)]
        palm = Footprint(xy, poly=rect(0.0, PALM[0] / 2, PALM[1] / 2))
        tip_z = float(tcp[2]) - FINGERTIP_BELOW_TCP
        palm_z = float(tcp[2]) + PALM_ABOVE_TCP
        inside = {p for iid in ignore if iid in st.objects for p in st.chain(iid) if p in sc.pieces}
        room = 1.0
        for iid in list(sc.objects) + list(sc.pieces):
            if iid in ignore or iid in inside or (iid in st.objects and st.objects[iid].held):
                continue
            top = float(sc.aabb(iid)[1][2])
            if top < tip_z:
                continue
            if iid in sc.pieces:
                pos, quat = sc.pose(iid)
                fp = Footprint(
                    pos[:2], poly=piece_polygon(sc.pieces[iid].model.extent, pos, yaw_of(quat))
                )
            else:
                fp = self.footprint(iid)
            parts = fingers + ([palm] if top > palm_z else [])
            room = min(room, *(gap(part, fp) for part in parts))
        for pid in inside:
            pm = sc.pieces[pid].model
            if pm.inner == (0.0, 0.0) or sc.pieces[pid].type == "Plate":
                continue
            _, pyaw = sc.piece_frame(pid)
            centre = sc.to_world(
                pid, (float(np.mean([s[0] for s in pm.spots])), 0.0, 0.0), pm.spot_link
            )
            rot = np.array([[math.cos(pyaw), math.sin(pyaw)], [-math.sin(pyaw), math.cos(pyaw)]])
            wall_top = sc.table_z + self._wall_height(pid)
            parts = [f.poly for f in fingers] + ([palm.poly] if wall_top > palm_z else [])
            for poly in parts:
                assert poly is not None
                local = (poly - centre[:2]) @ rot.T
                room = min(
                    room,
                    float(pm.inner[0] - np.max(np.abs(local[:, 0]))),
                    float(pm.inner[1] - np.max(np.abs(local[:, 1]))),
                )
        return room

    def holding(self, oid: str) -> bool:
        """The object is still between the fingers (where the grasp put it)."""
        st, sc = self.state, self.scene
        if st.held != oid or st.grasp is None or st.constraint is None:
            return False
        tpos, tquat = sc.arm.tcp_pose()
        want, _ = sc.client.multiplyTransforms(tpos.tolist(), tquat, st.grasp[0], st.grasp[1])
        now, _ = sc.pose(oid)
        return float(np.linalg.norm(np.asarray(want) - now)) < 0.02

    def _clear_below(self, oid: str, xy) -> bool:
        """Open table under ``xy`` (room for ``oid`` to land without touching anything)."""
        here = Footprint(np.asarray(xy, dtype=float), radius=object_radius(self.scene, oid))
        return all(gap(here, f) >= 0.03 for f in footprints_on_table(self.scene, {oid}, 0.22))

    def _put_spot(self, oid: str, rid: str) -> tuple[np.ndarray | None, float]:
        sc, st = self.scene, self.state
        base = sc.arm.base_pos[:2]
        if rid == TABLE_ID:
            tcp = sc.arm.tcp_pose()[0]
            ang = math.atan2(tcp[1] - base[1], tcp[0] - base[0])
            prefer = base + 0.45 * np.array([math.cos(ang), math.sin(ang)])
            spot = table_spot(sc, oid, prefer, exclude={oid})
            return (spot.position, spot.yaw) if spot else (None, 0.0)
        if rid in sc.pieces:
            contents = [c for c in st.children(rid)]
            half = sc.objects[oid].model.grip_width / 2
            spot = container_spot(sc, rid, oid, contents, half)
            return (spot.position, spot.yaw) if spot else (None, 0.0)
        pos, quat = sc.pose(rid)
        top = float(pos[2]) + sc.objects[rid].model.top
        radial = math.atan2(pos[1] - base[1], pos[0] - base[0])
        return np.array([pos[0], pos[1], top]), radial + math.pi / 2

    def _release_tcp(self, oid: str, rid: str, spot: np.ndarray) -> np.ndarray:
        """Where the tcp goes so that the held object's centre is above ``spot`` and its bottom
        just above the supporting surface."""
        sc = self.scene
        lo, _ = sc.aabb(oid)
        tcp = sc.arm.tcp_pose()[0]
        opos, _ = sc.pose(oid)
        offset = np.asarray(opos[:2]) - tcp[:2]
        bottom_below_tcp = float(tcp[2] - lo[2])
        drop = 0.004
        if rid in sc.objects and sc.objects[rid].model.kind == "cup":
            drop = 0.004 if sc.objects[oid].model.kind == "cup" else 0.012
        xy = np.asarray(spot[:2]) - offset
        return np.array([xy[0], xy[1], float(spot[2]) + drop + bottom_below_tcp])


__all__ = ["CLEARANCE", "NEAR", "TabletopQueries", "TabletopState"]
