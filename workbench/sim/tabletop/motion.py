"""Arm motion stepped in physics: Cartesian lines through IK, the gripper, coupled lids and drawers.

Everything that moves the tabletop in time goes through :class:`Motion`. A Cartesian line is
cut into centimetre waypoints, each solved by IK (seeded by the previous solution) *before* the
arm moves, so an unreachable line fails cleanly as :class:`Unreachable`; the joint targets are then
interpolated per 240 Hz physics step and tracked by the joint motors. Frames go to ``on_motion``
at 30 Hz of simulated time with every object's pose, every lid and drawer joint and the arm's
joint angles (keyed ``"ur5e"``).

The gripper closes for real (finger motors against contacts); once both fingers touch the
object a ``JOINT_FIXED`` constraint from the tcp to the object holds it (the assist), removed
when the gripper opens.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Callable

import numpy as np

from workbench.core.world import MotionCallback, MotionFrame
from workbench.sim._pybullet import p
from workbench.sim.frames import FrameEmitter
from workbench.sim.tabletop.robot import FINGER_TRAVEL
from workbench.sim.tabletop.scene import DT, ROBOT_ID, TabletopScene

WAYPOINT_M = 0.01
IK_TOLERANCE = 0.004
MAX_JOINT_STEP = 0.35
"""A waypoint-to-waypoint jump (rad) above this is a wrist flip, not a straight line."""


class Unreachable(Exception):
    """No IK solution along a Cartesian line."""


StepHook = Callable[[float], bool | None]
"""Called after every physics step with the fraction of the move done; True stops the move."""


class Motion(FrameEmitter):
    """Moves one tabletop scene forward in time for one execution and reports motion frames."""

    scene: TabletopScene

    def __init__(
        self,
        scene: TabletopScene,
        state,
        on_motion: MotionCallback | None,
        target: str | None,
    ) -> None:
        super().__init__(scene, state, on_motion, target)
        self.arm = scene.arm
        self.q_cmd = self.arm.q()
        self.finger_cmd = self.arm.finger_q()[0]
        self.finger_force = 40.0
        self.steps = 0

    # ------------------------------------------------------------------ frames
    def frame(self) -> MotionFrame:
        sc = self.scene
        c = sc.client
        bodies = {}
        for oid, o in sc.objects.items():
            pos, quat = c.getBasePositionAndOrientation(o.body)
            bodies[oid] = (tuple(round(v, 5) for v in pos), tuple(round(v, 6) for v in quat))
        joints: dict[str, dict[str, float]] = {ROBOT_ID: self.arm.joint_dict()}
        for pid, piece in sc.pieces.items():
            if piece.joint is not None:
                name = piece.model.model.articulation or "joint"
                joints[pid] = {name: round(sc.joint_position(pid), 5)}
        return MotionFrame(
            t=round(self.state.clock, 4), bodies=bodies, joints=joints, target=self.target
        )

    def step(self, n: int = 1) -> None:
        c = self.scene.client
        for _ in range(n):
            c.stepSimulation()
            self.steps += 1
            self.state.clock += DT
            self.emit()

    def hold(self) -> None:
        self.arm.command(self.q_cmd, self.finger_cmd, self.finger_force)

    def wait(self, seconds: float) -> None:
        self.hold()
        self.step(max(1, round(seconds / DT)))

    # ------------------------------------------------------------------ arm
    def plan_line(self, start, goal, yaw0: float, yaw1: float, seed) -> list[np.ndarray]:
        start, goal = np.asarray(start, dtype=float), np.asarray(goal, dtype=float)
        n = max(1, math.ceil(float(np.linalg.norm(goal - start)) / WAYPOINT_M))
        n = max(n, math.ceil(abs(_wrap(yaw1 - yaw0)) / 0.08))
        points = [start + (goal - start) * (k / n) for k in range(1, n + 1)]
        yaws = [yaw0 + _wrap(yaw1 - yaw0) * (k / n) for k in range(1, n + 1)]
        return self.plan_points(points, yaws, seed)

    def plan_points(self, points, yaws, seed) -> list[np.ndarray]:
        """IK for each Cartesian waypoint (tool down), seeded by the previous solution."""
        qs = []
        q = np.asarray(seed, dtype=float)
        for k, (pos, yaw) in enumerate(zip(points, yaws, strict=True), start=1):
            q_new, err = self.arm.ik(pos, yaw, q)
            if err > IK_TOLERANCE:
                raise Unreachable(f"no IK solution at {np.round(pos, 3).tolist()}")
            if float(np.max(np.abs(q_new - q))) > MAX_JOINT_STEP and k > 1:
                raise Unreachable(f"the arm would flip its wrist near {np.round(pos, 3).tolist()}")
            qs.append(q_new)
            q = q_new
        return qs

    def follow(self, qs: list[np.ndarray], seconds: float, hook: StepHook | None = None) -> bool:
        """Track joint waypoints over ``seconds``; returns False if ``hook`` stopped it."""
        steps = max(1, round(seconds / DT))
        q0 = self.q_cmd
        path = [q0, *qs]
        for i in range(1, steps + 1):
            s = i / steps * (len(path) - 1)
            k = min(int(s), len(path) - 2)
            f = s - k
            self.q_cmd = path[k] + (path[k + 1] - path[k]) * f
            self.hold()
            self.step()
            if hook is not None and hook(i / steps):
                return False
        return True

    def settle_arm(self, tol: float = 0.002, max_s: float = 0.3) -> None:
        for _ in range(max(1, round(max_s / DT))):
            if float(np.max(np.abs(self.arm.q() - self.q_cmd))) < tol:
                return
            self.hold()
            self.step()

    def line(
        self,
        goal,
        yaw: float | None = None,
        speed: float = 0.5,
        hook: StepHook | None = None,
    ) -> bool:
        """Move the tcp along a straight line to ``goal`` (pointing down, turning to ``yaw``)."""
        start, _ = self.arm.fk(self.q_cmd)
        yaw0 = self._yaw_of(self.q_cmd)
        yaw1 = yaw0 if yaw is None else nearest_yaw(yaw, yaw0)
        qs = self.plan_line(start, goal, yaw0, yaw1, self.q_cmd)
        dist = float(np.linalg.norm(np.asarray(goal) - start))
        seconds = max(dist / speed, abs(_wrap(yaw1 - yaw0)) / 2.5, 0.05)
        ok = self.follow(qs, seconds, hook)
        if ok:
            self.settle_arm()
        return ok

    def arc(self, goal, yaw: float, speed: float = 0.7, hook: StepHook | None = None) -> None:
        """Move the tcp around the robot's base (radius, angle and height interpolated) to
        ``goal``: the arm swings across without dipping, and never passes over its own base."""
        base = self.arm.base_pos
        start = self.tcp()
        yaw0 = self._yaw_of(self.q_cmd)
        yaw1 = nearest_yaw(yaw, yaw0)
        r0, r1 = (float(np.linalg.norm(np.asarray(v[:2]) - base[:2])) for v in (start, goal))
        a0 = math.atan2(start[1] - base[1], start[0] - base[0])
        a1 = a0 + _wrap(math.atan2(goal[1] - base[1], goal[0] - base[0]) - a0)
        length = abs(a1 - a0) * max(r0, r1) + abs(r1 - r0) + abs(float(goal[2] - start[2]))
        n = max(1, math.ceil(length / 0.015), math.ceil(abs(yaw1 - yaw0) / 0.08))
        points, yaws = [], []
        for k in range(1, n + 1):
            s = k / n
            r, a = r0 + (r1 - r0) * s, a0 + (a1 - a0) * s
            z = start[2] + (goal[2] - start[2]) * s
            points.append(np.array([base[0] + r * math.cos(a), base[1] + r * math.sin(a), z]))
            yaws.append(yaw0 + (yaw1 - yaw0) * s)
        qs = self.plan_points(points, yaws, self.q_cmd)
        self.follow(qs, max(length / speed, abs(yaw1 - yaw0) / 2.5, 0.1), hook)
        self.settle_arm()

    def joints(self, q, speed: float = 1.8, hook: StepHook | None = None) -> None:
        """Joint-space move (transfers at a safe height, the rest pose)."""
        q = np.asarray(q, dtype=float)
        dist = float(np.max(np.abs(q - self.q_cmd)))
        n = max(1, math.ceil(dist / 0.05))
        qs = [self.q_cmd + (q - self.q_cmd) * (k / n) for k in range(1, n + 1)]
        self.follow(qs, max(dist / speed, 0.1), hook)
        self.settle_arm()

    def _yaw_of(self, q) -> float:
        _, quat = self.arm.fk(q)
        m = np.asarray(p.getMatrixFromQuaternion(quat)).reshape(3, 3)
        return math.atan2(m[1, 0], m[0, 0])

    def tcp(self) -> np.ndarray:
        return self.arm.fk(self.q_cmd)[0]

    # ------------------------------------------------------------------ gripper
    def open_gripper(self, width: float = 2 * FINGER_TRAVEL, seconds: float = 0.25) -> None:
        self.finger_cmd = min(FINGER_TRAVEL, max(0.0, width / 2))
        self.finger_force = 40.0
        self.hold()
        self.step(max(1, round(seconds / DT)))

    def close_on(self, body: int, seconds: float = 0.6, force: float = 30.0) -> bool:
        """Close the fingers; True once both touch ``body`` and have stopped moving."""
        self.finger_cmd = 0.0
        self.finger_force = force
        arm, c = self.arm, self.scene.client
        touching = 0
        for _ in range(max(1, round(seconds / DT))):
            self.hold()
            self.step()
            both = all(
                c.getContactPoints(bodyA=arm.body, bodyB=body, linkIndexA=f) for f in arm.fingers
            )
            vel = max(abs(s[1]) for s in c.getJointStates(arm.body, arm.fingers))
            touching = touching + 1 if both else 0
            if touching >= 6 and vel < 0.01:
                break
            if max(arm.finger_q()) < 0.001:
                break
        self.finger_cmd = max(0.0, min(arm.finger_q()) - 0.003)
        return touching >= 3

    def attach(self, body: int) -> tuple[tuple, tuple]:
        """The assist: fix ``body`` to the tcp where it is now; returns the relative pose."""
        c, arm = self.scene.client, self.arm
        tpos, tquat = arm.tcp_pose()
        opos, oquat = c.getBasePositionAndOrientation(body)
        inv_pos, inv_quat = c.invertTransform(tpos.tolist(), tquat)
        rel_pos, rel_quat = c.multiplyTransforms(inv_pos, inv_quat, opos, oquat)
        self.constrain(body, rel_pos, rel_quat)
        return tuple(rel_pos), tuple(rel_quat)

    def constrain(self, body: int, rel_pos, rel_quat) -> None:
        c, arm = self.scene.client, self.arm
        self.release()
        cid = c.createConstraint(
            arm.body,
            arm.tcp,
            body,
            -1,
            p.JOINT_FIXED,
            [0, 0, 0],
            parentFramePosition=list(rel_pos),
            childFramePosition=[0, 0, 0],
            parentFrameOrientation=list(rel_quat),
            childFrameOrientation=[0, 0, 0, 1],
        )
        c.changeConstraint(cid, maxForce=300.0)
        self.state.constraint = cid

    def release(self) -> None:
        cid = getattr(self.state, "constraint", None)
        if cid is not None:
            with contextlib.suppress(Exception):  # already removed with a restored state
                self.scene.client.removeConstraint(cid)
            self.state.constraint = None


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def nearest_yaw(yaw: float, ref: float) -> float:
    """The gripper is symmetric under a half turn: the equivalent yaw nearest ``ref``."""
    best = yaw
    for k in (-2, -1, 0, 1, 2):
        cand = yaw + k * math.pi
        if abs(cand - ref) < abs(best - ref):
            best = cand
    return best


__all__ = ["Motion", "Unreachable", "nearest_yaw"]
