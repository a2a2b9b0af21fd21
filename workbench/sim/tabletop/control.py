"""The tabletop controller: Pickup, Put, Open, Close and Push as motions of the real arm.

Each action checks what a robot could check before it moves (something in the gripper, a target
it can see, a type that can take the object), then moves through Cartesian waypoints solved by IK
at collision-aware heights: up to a transfer height above everything along the way, around the
robot's base at that height (radius, angle and height interpolated, so the arm never dips or
crosses its own base), down in straight lines, and back to the rest pose. Pushes are closed-loop:
the fingers re-aim behind the object every few centimetres. Grasps close the fingers for real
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

import numpy as np

from workbench.core.types import TABLETOP_ACTIONS, Outcome, Subgoal
from workbench.core.types import FailureReason as R
from workbench.core.world import MotionCallback
from workbench.sim.tabletop.assets import LID_OPEN, LID_T, TAB
from workbench.sim.tabletop.camera import TabletopCameras
from workbench.sim.tabletop.layout import Footprint, gap, object_radius
from workbench.sim.tabletop.motion import Motion, Unreachable
from workbench.sim.tabletop.queries import NEAR, TabletopQueries, TabletopState
from workbench.sim.tabletop.robot import (
    FINGERTIP_BELOW_TCP,
    GRIP_MARGIN,
)
from workbench.sim.tabletop.scene import TABLE_ID, TabletopScene

SLOW, FAST = 0.22, 0.5
ACCEPTS: dict[str, tuple[str, ...]] = {
    "Table": ("block", "cup", "ball"),
    "plate": ("block", "cup", "ball"),
    "box": ("block", "cup", "ball"),
    "drawer": ("block", "cup", "ball"),
    "cup": ("block", "cup", "ball"),
    "block": ("block",),
    "ball": (),
}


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


class TabletopController(TabletopQueries):
    """Executes subgoals on one tabletop scene; owns its logical state."""

    def __init__(self, scene: TabletopScene, cameras: TabletopCameras) -> None:
        self.scene = scene
        self.cams = cameras
        self.state = TabletopState()
        arm = scene.arm
        rest = arm.base_pos + np.asarray(scene.spec.robot.rest_tcp)
        from workbench.sim.tabletop.robot import HOME

        q, err = arm.ik(rest, arm.base_yaw + math.pi / 2, HOME)
        if err > 0.005:  # pragma: no cover - a scene file with an unreachable rest pose
            raise ValueError(f"the rest pose {rest.tolist()} is out of the arm's reach")
        self.q_rest = q
        self.rest_tcp = rest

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

    def _check_loose(self, sg: Subgoal, oid: str, hands_full: str) -> Outcome | None:
        """The failure when ``oid`` is fixed to the table, the gripper is not empty (reported as
        ``hands_full``) or ``oid`` is not in view; else None."""
        if oid not in self.scene.objects:
            return self._fail(sg, R.NOT_PICKUPABLE, f"the {sg.object} is fixed to the table", oid)
        if self.state.held is not None:
            return self._fail(sg, R.HANDS_FULL, hands_full, oid)
        if not self.cams.visible(oid):
            return self._fail(sg, R.NOT_VISIBLE, f"{oid} is not in view", oid)
        return None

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

    def _pickup(self, sg: Subgoal, oid: str, mo: Motion, hooks: Hooks) -> Outcome:
        sc, st = self.scene, self.state
        what = "it already holds it" if st.held == oid else f"it holds {st.held}"
        fail = self._check_loose(sg, oid, f"the gripper is not empty: {what}")
        if fail is not None:
            return fail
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

    def _reach_handle(
        self, mo: Motion, pid: str, start: np.ndarray, yaw: float, hooks: Hooks, sg: Subgoal
    ) -> R | None:
        """Hover above ``start`` (a lid's tab or the drawer's handle) and, unless the hooks fail
        the step there (the arm then goes back to rest), go down onto it."""
        z = self.safe_z(mo.tcp(), start, None)
        self.hover(mo, start, z, yaw)
        reason = hooks.on_arrival(self, sg, pid)
        if reason is not None:
            self.go_rest(mo)
            return reason
        mo.line(start + np.array([0, 0, 0.05]), yaw, speed=FAST)
        mo.line(start, yaw, speed=SLOW)
        return None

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
        reason = self._reach_handle(mo, pid, start, yaw, hooks, sg)
        if reason is not None:
            return reason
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
        reason = self._reach_handle(mo, pid, start, pyaw, hooks, sg)
        if reason is not None:
            return reason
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
        fail = self._check_loose(sg, oid, f"the gripper holds {st.held}")
        if fail is not None:
            return fail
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
