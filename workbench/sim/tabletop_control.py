"""The tabletop controller: Pickup, Put, Open, Close and Push as motions of the real arm.

Each action checks what a robot could check before it moves (something in the gripper, a target
it can see, a type that can take the object), then moves through Cartesian waypoints solved by IK
at collision-aware heights: up to a transfer height above everything along the way, across in
joint space, down in straight lines, and back to the rest pose. Grasps close the fingers for real
and add the fixed-constraint assist once both touch; lids and the drawer are driven by their
joints along the arc or line the gripper follows. Failures are real and typed:
``GRASP_MISSED`` (the fingers closed on nothing), ``OBJECT_SLIPPED`` (the object is not where it
was meant to end up), ``TARGET_OCCUPIED``, ``LID_CLOSED``, ``UNREACHABLE`` (no IK solution),
``NOT_VISIBLE`` (not in the overview frame, or gone from where it was seen), and the usual
precondition reasons. After every action the objects' parents are read from the contacts.

Injection points (:class:`Hooks`) let a failure kind change the world at the moment it matters.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from workbench.core.types import TABLETOP_ACTIONS, Outcome, Subgoal
from workbench.core.types import FailureReason as R
from workbench.core.world import MotionCallback
from workbench.sim.state import WorldState
from workbench.sim.tabletop_assets import LID_OPEN, LID_T, TAB
from workbench.sim.tabletop_camera import TabletopCameras
from workbench.sim.tabletop_layout import Footprint, container_spot, gap, object_radius, table_spot
from workbench.sim.tabletop_motion import Motion, Unreachable
from workbench.sim.tabletop_robot import (
    FINGER,
    FINGERTIP_BELOW_TCP,
    GRIP_MARGIN,
    PALM,
    PALM_ABOVE_TCP,
)
from workbench.sim.tabletop_scene import TABLE_ID, TabletopScene, yaw_of

SLOW, FAST = 0.22, 0.5
NEAR = 0.03
"""Push goal: footprints at most this far apart count as "against" each other."""
CLEARANCE = 0.05
"""Free height kept above everything the arm passes over."""
ACCEPTS: dict[str, tuple[str, ...]] = {
    "Table": ("block", "cup", "ball"),
    "plate": ("block", "cup", "ball"),
    "box": ("block", "cup", "ball"),
    "drawer": ("block", "cup", "ball"),
    "cup": ("block", "cup", "ball"),
    "block": ("block",),
    "ball": (),
}


@dataclass
class TabletopState(WorldState):
    """The kitchen's logical state plus the grasp: parents are instance ids (``RedBox_1``)."""

    grasp: tuple | None = None
    """The held object's pose in the tcp frame ``(position, quaternion)``."""
    constraint: int | None = None
    """pybullet id of the assist constraint (re-created on restore)."""
    grasp_tries: dict[str, int] = field(default_factory=dict)
    """Missed grasps per object since it was last held (a redo turns the gripper)."""


class Hooks:
    """Injection points; ``detail`` is set when a failure was actually applied."""

    detail: str | None = None
    slip_fraction: float = 0.0
    """For a Put: when (share of the transfer) to call :meth:`mid_transfer`; 0 never."""

    def after_select(self, ctl: TabletopController, sg: Subgoal, instance: str) -> None:
        """The target is chosen and seen; the arm has not moved yet."""

    def mid_transfer(self, ctl: TabletopController, mo: Motion, fraction: float) -> None:
        """A Put's transfer is under way (``fraction`` of it done)."""

    def on_arrival(self, ctl: TabletopController, sg: Subgoal, instance: str) -> R | None:
        """The gripper is above the target; a reason fails the step here."""
        return None


class TabletopController:
    """Executes subgoals on one tabletop scene; owns its logical state."""

    def __init__(self, scene: TabletopScene, cameras: TabletopCameras) -> None:
        self.scene = scene
        self.cams = cameras
        self.state = TabletopState()
        arm = scene.arm
        rest = arm.base_pos + np.asarray(scene.spec.robot.rest_tcp)
        from workbench.sim.tabletop_robot import HOME

        q, err = arm.ik(rest, arm.base_yaw + math.pi / 2, HOME)
        if err > 0.005:  # pragma: no cover - a scene file with an unreachable rest pose
            raise ValueError(f"the rest pose {rest.tolist()} is out of the arm's reach")
        self.q_rest = q
        self.rest_tcp = rest

    # ------------------------------------------------------------------ lookups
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
        from workbench.sim.tabletop_layout import piece_polygon

        pos, quat = self.scene.pose(iid)
        if iid in self.scene.pieces:
            return Footprint(
                pos[:2], poly=piece_polygon(self.scene.pieces[iid].model.extent, pos, yaw_of(quat))
            )
        return Footprint(pos[:2], radius=object_radius(self.scene, iid))

    # ------------------------------------------------------------------ physics queries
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
        """Tcp height that clears everything near the segment ``a``-``b`` (xy)."""
        sc = self.scene
        a, b = np.asarray(a[:2], dtype=float), np.asarray(b[:2], dtype=float)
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
            ab = b - a
            t = float(np.clip(np.dot(centre - a, ab) / max(float(np.dot(ab, ab)), 1e-9), 0, 1))
            if float(np.linalg.norm(centre - (a + t * ab))) <= half + reach:
                top = max(top, float(hi[2]))
        below = FINGERTIP_BELOW_TCP
        if held:
            tcp_z = self.scene.arm.tcp_pose()[0][2]
            lo, _ = sc.aabb(held)
            below = max(below, tcp_z - float(lo[2]))
        return max(top + CLEARANCE + below + extra, sc.table_z + 0.16)

    # ------------------------------------------------------------------ motion pieces
    def hover(self, mo: Motion, xy, z: float, yaw: float, hook=None) -> None:
        """Rise to ``z`` where the tool is, then swing around the base to above ``xy``."""
        cur = mo.tcp()
        if cur[2] < z - 0.005:
            mo.line((cur[0], cur[1], z), speed=FAST)
        mo.arc(np.array([xy[0], xy[1], max(z, mo.tcp()[2])]), yaw, hook=hook)

    def go_rest(self, mo: Motion) -> None:
        cur = mo.tcp()
        z = max(cur[2], self.safe_z(cur, self.rest_tcp, self.state.held))
        if cur[2] < z - 0.005:
            mo.line((cur[0], cur[1], z), speed=FAST)
        rest = self.rest_tcp
        mo.arc(np.array([rest[0], rest[1], max(z, rest[2])]), self.scene.arm.base_yaw + math.pi / 2)
        mo.joints(self.q_rest)

    def _fail(self, sg: Subgoal, reason: R, message: str, iid: str | None = None) -> Outcome:
        return Outcome(subgoal=sg, success=False, reason=reason, message=message, instance=iid)

    def _ok(self, sg: Subgoal, message: str, iid: str | None) -> Outcome:
        return Outcome(subgoal=sg, success=True, message=message, instance=iid)

    # ------------------------------------------------------------------ execute
    def execute(
        self, sg: Subgoal, on_motion: MotionCallback | None = None, hooks: Hooks | None = None
    ) -> Outcome:
        hooks = hooks or Hooks()
        if sg.action not in TABLETOP_ACTIONS:
            return self._fail(
                sg, R.UNKNOWN_ACTION, f"{sg.action} is not one of {', '.join(TABLETOP_ACTIONS)}"
            )
        ids = self.instances(sg.object)
        if not ids:
            return self._fail(sg, R.UNKNOWN_OBJECT, f"there is no {sg.object} on this table")
        iid = ids[0]
        self.state.target = iid
        mo = Motion(self.scene, self.state, on_motion, iid)
        mo.emit(force=True)
        try:
            handler = {
                "Pickup": self._pickup,
                "Put": self._put,
                "Open": self._open_close,
                "Close": self._open_close,
                "Push": self._push,
            }[sg.action]
            out = handler(sg, iid, mo, hooks)
        except Unreachable as e:
            try:
                self.go_rest(mo)
            except Unreachable:
                mo.joints(self.q_rest)
            out = self._fail(sg, R.UNREACHABLE, f"the arm cannot reach: {e}", iid)
        mo.wait(0.2)
        self.resolve_parents()
        mo.emit(force=True)
        self.state.touched.add(iid)
        return out

    # ------------------------------------------------------------------ Pickup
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
        from workbench.sim.tabletop_assets import DRAWER_BOX, DRAWER_Z0

        if self.scene.pieces[pid].type == "Drawer":
            return DRAWER_Z0 + DRAWER_BOX[2]
        return self.scene.pieces[pid].model.height

    def gripper_room(self, tcp, yaw: float, opening: float, ignore: set[str]) -> float:
        """Free distance around the fingers (open to ``opening`` either side of the tcp) and the
        palm, against objects and fixed pieces tall enough to touch them (negative: collision).
        Inside a box or the drawer, its walls count instead of its footprint."""
        from workbench.sim.tabletop_layout import piece_polygon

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

    def _pickup(self, sg: Subgoal, oid: str, mo: Motion, hooks: Hooks) -> Outcome:
        sc, st = self.scene, self.state
        if oid not in sc.objects:
            return self._fail(sg, R.NOT_PICKUPABLE, f"the {sg.object} is fixed to the table", oid)
        if st.held is not None:
            what = "it already holds it" if st.held == oid else f"it holds {st.held}"
            return self._fail(sg, R.HANDS_FULL, f"the gripper is not empty: {what}", oid)
        if not self.cams.visible(oid):
            return self._fail(sg, R.NOT_VISIBLE, f"{oid} is not in view", oid)
        riders = self.children(oid)
        if sc.objects[oid].model.kind == "cup":
            riders = [r for r in riders if sc.objects[r].model.kind == "cup"]
        if riders:
            on = ", ".join(riders)
            return self._fail(sg, R.TARGET_OCCUPIED, f"{on} rests on {oid}", oid)
        seen, _ = sc.pose(oid)
        hooks.after_select(self, sg, oid)
        grasp, yaw = self.grasp_pose(oid)
        om = sc.objects[oid].model
        mo.open_gripper(om.grip_width + 2 * GRIP_MARGIN)
        z = self.safe_z(mo.tcp(), grasp, None)
        self.hover(mo, grasp, z, yaw)
        reason = hooks.on_arrival(self, sg, oid)
        if reason is not None:
            self.go_rest(mo)
            return self._fail(sg, reason, f"the {sg.action} of {oid} did not happen", oid)
        now, _ = sc.pose(oid)
        if float(np.linalg.norm(now[:2] - seen[:2])) > 0.02 or self.enclosed(oid):
            self.go_rest(mo)
            return self._fail(sg, R.NOT_VISIBLE, f"{oid} is no longer where it was seen", oid)
        mo.line(grasp + np.array([0, 0, 0.05]), speed=FAST)
        mo.line(grasp, speed=SLOW)
        if not mo.close_on(sc.objects[oid].body):
            st.grasp_tries[oid] = st.grasp_tries.get(oid, 0) + 1
            mo.open_gripper()
            mo.line(grasp + np.array([0, 0, 0.08]), speed=FAST)
            self.go_rest(mo)
            return self._fail(sg, R.GRASP_MISSED, f"the fingers closed without holding {oid}", oid)
        st.grasp = mo.attach(sc.objects[oid].body)
        st.grasp_tries.pop(oid, None)
        st.held = oid
        o = st.objects[oid]
        o.held, o.parent, o.region = True, None, None
        mo.line(grasp + np.array([0, 0, 0.06]), speed=SLOW)
        self.go_rest(mo)
        if not self.holding(oid):
            self.drop_grasp(mo)
            return self._fail(sg, R.OBJECT_SLIPPED, f"{oid} slipped out of the gripper", oid)
        return self._ok(sg, f"picked up {oid}", oid)

    def holding(self, oid: str) -> bool:
        """The object is still between the fingers (where the grasp put it)."""
        st, sc = self.state, self.scene
        if st.held != oid or st.grasp is None or st.constraint is None:
            return False
        tpos, tquat = sc.arm.tcp_pose()
        want, _ = sc.client.multiplyTransforms(tpos.tolist(), tquat, st.grasp[0], st.grasp[1])
        now, _ = sc.pose(oid)
        return float(np.linalg.norm(np.asarray(want) - now)) < 0.02

    def drop_grasp(self, mo: Motion) -> None:
        """Forget the grasp (the object is no longer held) and open the gripper."""
        st = self.state
        mo.release()
        if st.held is not None:
            st.objects[st.held].held = False
            st.touched.add(st.held)
        st.held, st.grasp = None, None
        mo.open_gripper()

    # ------------------------------------------------------------------ Put
    def _put(self, sg: Subgoal, rid: str, mo: Motion, hooks: Hooks) -> Outcome:
        sc, st = self.scene, self.state
        held = st.held
        if held is None:
            return self._fail(sg, R.NOTHING_HELD, "the gripper is empty", rid)
        if self.type_of(held) != sg.object:
            return self._fail(sg, R.WRONG_OBJECT_HELD, f"the gripper holds {held}", rid)
        if not sg.receptacle:
            return self._fail(sg, R.NOT_A_RECEPTACLE, "Put needs a place to put it", rid)
        rids = self.instances(sg.receptacle)
        if not rids:
            return self._fail(sg, R.UNKNOWN_OBJECT, f"there is no {sg.receptacle}", None)
        rid = next((r for r in rids if r != held), rids[0])
        oid = held
        kind = sc.objects[oid].model.kind
        if rid == held or kind not in ACCEPTS.get(self.kind(rid), ()):
            return self._fail(sg, R.NOT_A_RECEPTACLE, f"a {sg.object} cannot go on {rid}", rid)
        if rid in sc.objects and (self.enclosed(rid) or not self.cams.visible(rid)):
            return self._fail(sg, R.NOT_VISIBLE, f"{rid} is not in view", rid)
        if rid in sc.objects and self.children(rid):
            on = ", ".join(self.children(rid))
            return self._fail(sg, R.TARGET_OCCUPIED, f"{on} is already on {rid}", rid)
        st.target = rid
        mo.target = rid
        spot_xyz, yaw = self._put_spot(oid, rid)
        if spot_xyz is None:
            return self._fail(sg, R.TARGET_OCCUPIED, f"there is no room left on {rid}", rid)
        slip_at = [0.0]

        base = sc.arm.base_pos[:2]
        r_min = sc.spec.randomisation.workspace_radius[0] - 0.02

        def transfer(frac: float) -> None:
            if frac >= slip_at[0] > 0.0:
                tcp_xy = sc.arm.tcp_pose()[0][:2]
                if float(np.linalg.norm(tcp_xy - base)) >= r_min and self._clear_below(oid, tcp_xy):
                    hooks.mid_transfer(self, mo, frac)
                    slip_at[0] = -1.0

        slip_at[0] = hooks.slip_fraction
        tcp = mo.tcp()
        z = self.safe_z(tcp, spot_xyz, oid, extra=0.02)
        self.hover(mo, spot_xyz, z, yaw, hook=transfer)
        if not self.holding(oid):
            self.drop_grasp(mo)
            self.go_rest(mo)
            return self._fail(sg, R.OBJECT_SLIPPED, f"{oid} is no longer in the gripper", rid)
        reason = hooks.on_arrival(self, sg, rid)
        if reason is not None:
            self.go_rest(mo)
            return self._fail(sg, reason, f"the Put of {oid} did not happen", rid)
        if rid in sc.pieces and sc.pieces[rid].openable and not self.is_open(rid):
            self.go_rest(mo)
            what = "lid" if self.kind(rid) == "box" else "drawer"
            return self._fail(sg, R.LID_CLOSED, f"the {what} of {rid} is closed", rid)
        if rid in sc.pieces and sc.pieces[rid].openable:
            spot_xyz, yaw2 = self._put_spot(oid, rid)
            if spot_xyz is None:
                self.go_rest(mo)
                return self._fail(sg, R.TARGET_OCCUPIED, f"there is no room left in {rid}", rid)
        release = self._release_tcp(oid, rid, spot_xyz)
        mo.line(release + np.array([0, 0, 0.05]), speed=FAST)
        mo.line(release, speed=SLOW)
        mo.release()
        st.objects[oid].held = False
        st.held, st.grasp = None, None
        mo.open_gripper(sc.objects[oid].model.grip_width + 2 * GRIP_MARGIN, seconds=0.15)
        mo.line(release + np.array([0, 0, 0.07]), speed=SLOW)
        self.go_rest(mo)
        mo.wait(0.25)
        self.resolve_parents()
        par = st.objects[oid].parent
        if par != rid:
            return self._fail(
                sg, R.OBJECT_SLIPPED, f"{oid} did not stay on {rid} (it is on {par})", rid
            )
        return self._ok(sg, f"put {oid} on {rid}", rid)

    def _clear_below(self, oid: str, xy) -> bool:
        """Open table under ``xy`` (room for ``oid`` to land without touching anything)."""
        from workbench.sim.tabletop_layout import footprints_on_table

        here = Footprint(np.asarray(xy, dtype=float), radius=object_radius(self.scene, oid))
        return all(gap(here, f) >= 0.07 for f in footprints_on_table(self.scene, {oid}, 0.25))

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

    # ------------------------------------------------------------------ Open / Close
    def _open_close(self, sg: Subgoal, pid: str, mo: Motion, hooks: Hooks) -> Outcome:
        sc, st = self.scene, self.state
        want = sg.action == "Open"
        if pid not in sc.pieces or not sc.pieces[pid].openable:
            return self._fail(sg, R.NOT_OPENABLE, f"the {sg.object} has no lid or drawer", pid)
        if st.held is not None:
            return self._fail(sg, R.HANDS_FULL, f"the gripper holds {st.held}", pid)
        if self.is_open(pid) == want:
            reason = R.ALREADY_OPEN if want else R.ALREADY_CLOSED
            return self._fail(sg, reason, f"{pid} is already {'open' if want else 'closed'}", pid)
        if not self.cams.visible(pid):
            return self._fail(sg, R.NOT_VISIBLE, f"{pid} is not in view", pid)
        hooks.after_select(self, sg, pid)
        piece = sc.pieces[pid]
        c = sc.client
        moving = piece.joint
        assert moving is not None
        pairs = [(f, moving) for f in sc.arm.fingers] + [(sc.arm.palm_link, moving)]
        try:
            if self.kind(pid) == "box":
                done = self._lid(mo, pid, want, hooks, sg, pairs)
            else:
                done = self._drawer(mo, pid, want, hooks, sg, pairs)
        finally:
            for a, b in pairs:
                c.setCollisionFilterPair(sc.arm.body, piece.body, a, b, 1)
        if isinstance(done, R):
            return self._fail(sg, done, f"the {sg.action} of {pid} did not happen", pid)
        target = piece.model.model.open_position if want else 0.0
        sc.hold_joint(pid, target)
        mo.wait(0.35)
        if abs(sc.joint_position(pid) - target) > 0.12 * max(
            target, piece.model.model.open_position
        ):
            sc.hold_joint(pid, sc.joint_position(pid))
            st.furniture[pid].open = sc.joint_position(pid) > 0.3 * piece.model.model.open_position
            return self._fail(sg, R.TARGET_OCCUPIED, f"something keeps {pid} from moving", pid)
        st.furniture[pid].open = want
        return self._ok(sg, f"{'opened' if want else 'closed'} {pid}", pid)

    def _couple(self, pairs, pid: str, off: bool) -> None:
        sc = self.scene
        for a, b in pairs:
            sc.client.setCollisionFilterPair(
                sc.arm.body, sc.pieces[pid].body, a, b, 0 if off else 1
            )

    def _lid(self, mo: Motion, pid: str, want: bool, hooks: Hooks, sg: Subgoal, pairs) -> R | None:
        sc = self.scene
        pm = sc.pieces[pid].model.model
        hinge_local = np.asarray(pm.joints[0].origin)
        _, pyaw = sc.piece_frame(pid)
        lid_len = pm.links[1].parts[0].size[0]
        yaw = pyaw + math.pi / 2

        def point(theta: float, rho: float, off: float) -> np.ndarray:
            u = np.array([math.cos(theta), math.sin(theta)])
            n_in = np.array([math.sin(theta), -math.cos(theta)])
            x, zz = (
                hinge_local[0] + rho * u[0] + off * n_in[0],
                hinge_local[2] + rho * u[1] + off * n_in[1],
            )
            return sc.to_world(pid, (x, 0.0, zz))

        if want:
            rho, off, t0, t1 = lid_len + TAB[0] / 2, -LID_T / 2, 0.0, math.radians(72)
            mo.open_gripper(TAB[1] + 0.03)
        else:
            rho, off, t0, t1 = 0.11, 0.018, LID_OPEN, math.radians(22)
            mo.finger_cmd = 0.0
        lift = np.array([0, 0, 0.006 if want else FINGERTIP_BELOW_TCP])
        start = point(t0, rho, off) + lift
        z = self.safe_z(mo.tcp(), start, None)
        self.hover(mo, start, z, yaw)
        reason = hooks.on_arrival(self, sg, pid)
        if reason is not None:
            self.go_rest(mo)
            return reason
        mo.line(start + np.array([0, 0, 0.05]), yaw, speed=FAST)
        mo.line(start, yaw, speed=SLOW)
        if want:
            mo.finger_cmd = (TAB[1] + 0.006) / 2
            mo.wait(0.12)
        self._couple(pairs, pid, True)
        n = 14
        for k in range(1, n + 1):
            th = t0 + (t1 - t0) * k / n
            th_prev = t0 + (t1 - t0) * (k - 1) / n
            goal = point(th, rho, off) + lift

            def hook(frac: float, a=th_prev, b=th) -> None:
                sc.hold_joint(pid, a + (b - a) * frac, force=60.0)

            mo.line(goal, yaw, speed=0.25, hook=hook)
        sc.hold_joint(pid, t1, force=60.0)
        mo.open_gripper(TAB[1] + 0.03, seconds=0.1)
        away = mo.tcp() + np.array([0, 0, 0.06])
        mo.line(away, speed=FAST)
        self._couple(pairs, pid, False)
        self.go_rest(mo)
        return None

    def _drawer(
        self, mo: Motion, pid: str, want: bool, hooks: Hooks, sg: Subgoal, pairs
    ) -> R | None:
        sc = self.scene
        pm = sc.pieces[pid].model.model
        handle_local = np.asarray(pm.interact_point)
        _, pyaw = sc.piece_frame(pid)
        travel = pm.open_position
        start = sc.to_world(pid, handle_local, "drawer") + np.array([0, 0, 0.004])
        direction = np.array([math.cos(pyaw), math.sin(pyaw), 0.0]) * (1 if want else -1)
        mo.open_gripper(0.034)
        z = self.safe_z(mo.tcp(), start, None)
        self.hover(mo, start, z, pyaw)
        reason = hooks.on_arrival(self, sg, pid)
        if reason is not None:
            self.go_rest(mo)
            return reason
        mo.line(start + np.array([0, 0, 0.05]), pyaw, speed=FAST)
        mo.line(start, pyaw, speed=SLOW)
        mo.finger_cmd = 0.009
        mo.wait(0.12)
        self._couple(pairs, pid, True)
        q0 = sc.joint_position(pid)
        q1 = travel if want else 0.0
        goal = start + direction * abs(q1 - q0)

        def hook(frac: float) -> None:
            sc.hold_joint(pid, q0 + (q1 - q0) * frac, force=80.0)

        mo.line(goal, pyaw, speed=0.2, hook=hook)
        sc.hold_joint(pid, q1, force=80.0)
        mo.open_gripper(0.034, seconds=0.1)
        mo.line(goal + np.array([0, 0, 0.07]), speed=FAST)
        self._couple(pairs, pid, False)
        self.go_rest(mo)
        return None

    # ------------------------------------------------------------------ Push
    def _push(self, sg: Subgoal, oid: str, mo: Motion, hooks: Hooks) -> Outcome:
        sc, st = self.scene, self.state
        if oid not in sc.objects:
            return self._fail(sg, R.NOT_PICKUPABLE, f"the {sg.object} is fixed to the table", oid)
        if st.held is not None:
            return self._fail(sg, R.HANDS_FULL, f"the gripper holds {st.held}", oid)
        if not self.cams.visible(oid):
            return self._fail(sg, R.NOT_VISIBLE, f"{oid} is not in view", oid)
        if st.objects[oid].parent != TABLE_ID:
            return self._fail(sg, R.UNREACHABLE, f"{oid} is not standing on the table", oid)
        tid = None
        if sg.receptacle:
            tids = [t for t in self.instances(sg.receptacle) if t != oid]
            if not tids:
                return self._fail(sg, R.UNKNOWN_OBJECT, f"there is no {sg.receptacle}", oid)
            tid = tids[0]
            if tid in sc.objects and st.objects[tid].held:
                return self._fail(sg, R.NOT_VISIBLE, f"{tid} is in the gripper", oid)
        hooks.after_select(self, sg, oid)
        pos, _ = sc.pose(oid)
        base = sc.arm.base_pos[:2]
        rad = object_radius(sc, oid)
        if tid is not None:
            tpos, _ = sc.pose(tid)
            d = np.asarray(tpos[:2]) - pos[:2]
            if float(np.linalg.norm(d)) < 1e-6:
                d = pos[:2] - base
            d /= float(np.linalg.norm(d))
            fp_t = self.footprint(tid)
            dist = 0.0
            while dist < 0.45:
                moved = Footprint(pos[:2] + d * (dist + 0.005), radius=rad)
                if gap(moved, fp_t) <= 0.004:
                    break
                dist += 0.005
        else:
            d = (pos[:2] - base) / float(np.linalg.norm(pos[:2] - base))
            dist = 0.1
        goal = pos[:2] + d * dist
        c = sc.client
        obody = sc.objects[oid].body
        push_z = sc.table_z + FINGERTIP_BELOW_TCP + 0.008
        lift_z = float(sc.aabb(oid)[1][2]) + FINGERTIP_BELOW_TCP + 0.03
        mo.finger_cmd = 0.0

        def arrived() -> bool:
            if tid is None:
                return False
            if c.getContactPoints(bodyA=obody, bodyB=sc.body_of(tid)):
                return True
            return gap(self.footprint(oid), self.footprint(tid)) <= 0.003

        def behind(obj_xy: np.ndarray, direction: np.ndarray) -> np.ndarray:
            return obj_xy - direction * (rad + 0.013)

        first = True
        for _ in range(40):
            obj_xy = sc.pose(oid)[0][:2]
            err = goal - obj_xy
            if float(np.linalg.norm(err)) < 0.008 or arrived():
                break
            if float(np.dot(err, d)) < 0.0:
                break
            dk = err / float(np.linalg.norm(err))
            yaw = math.atan2(dk[1], dk[0]) + math.pi / 2
            spot = behind(obj_xy, dk)
            tcp = mo.tcp()
            if first or float(np.linalg.norm(tcp[:2] - spot)) > 0.012 or tcp[2] > push_z + 0.01:
                if first:
                    z = self.safe_z(tcp, spot, None)
                    self.hover(mo, spot - dk * 0.012, z, yaw)
                    reason = hooks.on_arrival(self, sg, oid)
                    if reason is not None:
                        self.go_rest(mo)
                        return self._fail(sg, reason, f"the Push of {oid} did not happen", oid)
                else:
                    mo.line(np.array([tcp[0], tcp[1], max(lift_z, tcp[2])]), speed=FAST)
                    mo.line(np.array([*(spot - dk * 0.012), max(lift_z, tcp[2])]), yaw, speed=FAST)
                first = False
                mo.line(np.array([*(spot - dk * 0.012), push_z]), yaw, speed=SLOW)
            stride = min(0.03, float(np.linalg.norm(err)) + 0.004)
            here = mo.tcp()
            mo.line(
                np.array([*(here[:2] + dk * (stride + 0.01)), push_z]),
                speed=0.12,
                hook=lambda f: arrived(),
            )
        tcp = mo.tcp()
        mo.line(np.array([*(tcp[:2] - d * 0.02), tcp[2]]), speed=SLOW)
        mo.line(mo.tcp() + np.array([0, 0, 0.08]), speed=FAST)
        self.go_rest(mo)
        mo.wait(0.3)
        now, _ = sc.pose(oid)
        if tid is not None:
            g = gap(self.footprint(oid), self.footprint(tid))
            if g > NEAR:
                return self._fail(
                    sg, R.OBJECT_SLIPPED, f"{oid} ended {g:.2f} m short of {tid}", oid
                )
            return self._ok(sg, f"pushed {oid} against {tid}", oid)
        if float(np.linalg.norm(now[:2] - pos[:2])) < 0.05:
            return self._fail(sg, R.OBJECT_SLIPPED, f"{oid} hardly moved", oid)
        return self._ok(sg, f"pushed {oid} forward", oid)


__all__ = ["ACCEPTS", "NEAR", "Hooks", "TabletopController", "TabletopState"]
