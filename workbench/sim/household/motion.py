"""Physical motion for the controller: walking, turning, carrying, door swings, settling.

Everything that moves the world in time goes through :class:`Mover`, which advances the episode
clock and calls the ``on_motion`` callback at about 30 Hz of that clock with the pose of every
movable body (objects and the agent) and every door/drawer joint. The agent body is kinematic:
it is teleported along the path in small increments with one physics step each and a collision
check against furniture. Doors and drawers are kinematic too: set along their way at their
motor's speed, a physics tick at a time; objects resting in a drawer, and the contents of a
movable receptacle, ride along.
"""

from __future__ import annotations

import math

import numpy as np

from workbench.core.world import MotionFrame
from workbench.sim.bullet_scene import DT
from workbench.sim.frames import FrameEmitter
from workbench.sim.household.camera import camera_basis
from workbench.sim.household.navigation import HEAD_OFFSET
from workbench.sim.household.scene import JOINT_SPEED, KitchenScene, quat_yaw
from workbench.sim.state import WorldState

TURN_SPEED = math.pi
"""Nominal turning speed (rad/s) for the episode clock."""
TURN_STEP = math.radians(20.0)
SETTLE_STEPS = 24


class Collision(Exception):
    """The agent body touched furniture while walking."""

    def __init__(self, what: str) -> None:
        super().__init__(what)
        self.what = what


class Mover(FrameEmitter):
    """Moves one household scene forward in time for one execution and reports motion frames."""

    scene: KitchenScene
    state: WorldState

    # ------------------------------------------------------------------ frames

    def frame(self) -> MotionFrame:
        return motion_frame(self.scene, self.state, self.target)

    def advance(self, seconds: float) -> None:
        self.state.clock += seconds
        self.emit()

    # ------------------------------------------------------------------ relative poses

    def _rel(
        self, parent_body: int, parent_link: int, oids: list[str]
    ) -> list[tuple[str, tuple, tuple]]:
        c = self.scene.client
        ppos, pquat = self.scene.link_pose(parent_body, parent_link)
        ipos, iquat = c.invertTransform(ppos, pquat)
        out = []
        for oid in oids:
            pos, quat = c.getBasePositionAndOrientation(self.scene.objects[oid].body)
            out.append((oid, *c.multiplyTransforms(ipos, iquat, pos, quat)))
        return out

    def _apply_rel(
        self, parent_body: int, parent_link: int, rels: list[tuple[str, tuple, tuple]]
    ) -> None:
        c = self.scene.client
        ppos, pquat = self.scene.link_pose(parent_body, parent_link)
        for oid, rpos, rquat in rels:
            pos, quat = c.multiplyTransforms(ppos, pquat, rpos, rquat)
            self.scene.set_pose(oid, pos, quat)

    def riders(self, oid: str) -> list[tuple[str, tuple, tuple]]:
        """Descendants of an object with their poses relative to it."""
        return self._rel(self.scene.objects[oid].body, -1, self.state.descendants(oid))

    def follow(self, oid: str, rels: list[tuple[str, tuple, tuple]]) -> None:
        self._apply_rel(self.scene.objects[oid].body, -1, rels)

    # ------------------------------------------------------------------ carrying

    def carry_pose(self) -> tuple[np.ndarray, tuple[float, float, float, float]]:
        """Where the held object sits: low and to the right in front of the head camera, a wide
        one further aside so that it hides less of what the camera looks at."""
        held = self.state.held
        assert held is not None
        eye, fwd, right, up = camera_basis(self.scene, self.state)
        h = self.scene.objects[held].half
        dist = 0.34 + 1.2 * float(max(h[0], h[1]))
        side = 0.11 + 0.8 * float(max(h[0], h[1]))  # a wide object is carried further aside
        pos = eye + fwd * dist + right * side - up * (0.1 + 0.5 * float(h[2]))
        return pos, quat_yaw(self.state.agent[2] + math.pi / 2)

    def carry(self, rels: list | None = None) -> None:
        held = self.state.held
        if held is None:
            return
        if rels is None:
            rels = self.riders(held)
        pos, quat = self.carry_pose()
        self.scene.set_pose(held, pos, quat)
        self.follow(held, rels)

    # ------------------------------------------------------------------ walking

    def set_agent(self, x: float, y: float, yaw: float, rels: list | None) -> None:
        self.state.agent = (float(x), float(y), float(yaw))
        self.scene.set_agent(x, y, yaw)
        eye = np.array(
            [
                x + HEAD_OFFSET * math.cos(yaw),
                y + HEAD_OFFSET * math.sin(yaw),
                self.scene.spec.agent.camera_height,
            ]
        )
        self.state.gaze = tuple(
            (eye + np.array([math.cos(yaw), math.sin(yaw), -0.45]) * 2.0).tolist()
        )
        if self.state.held is not None:
            self.carry(rels)

    def turn_to(self, yaw_goal: float, rels: list | None) -> None:
        x, y, yaw = self.state.agent
        delta = (yaw_goal - yaw + math.pi) % (2 * math.pi) - math.pi
        n = max(1, int(math.ceil(abs(delta) / TURN_STEP)))
        for k in range(1, n + 1):
            a = yaw + delta * k / n
            self.set_agent(x, y, math.atan2(math.sin(a), math.cos(a)), rels)
            self.scene.step(1)
            self.advance(abs(delta) / n / TURN_SPEED)

    def walk(self, waypoints: list[np.ndarray], midway=None) -> None:
        """Walk through ``waypoints``; ``midway()`` is called once about half way along."""
        a = self.scene.spec.agent
        rels = self.riders(self.state.held) if self.state.held else None
        total = 0.0
        prev = np.array(self.state.agent[:2])
        for wp in waypoints:
            total += float(np.linalg.norm(wp - prev))
            prev = wp
        done = 0.0
        fired = midway is None
        for wp in waypoints:
            x, y, _ = self.state.agent
            seg = np.asarray(wp) - np.array([x, y])
            length = float(np.linalg.norm(seg))
            if length < 1e-6:
                continue
            heading = math.atan2(seg[1], seg[0])
            self.turn_to(heading, rels)
            n = max(1, int(math.ceil(length / a.step)))
            for k in range(1, n + 1):
                px, py = x + seg[0] * k / n, y + seg[1] * k / n
                old = self.state.agent
                self.set_agent(px, py, heading, rels)
                hit = self.scene.agent_collides()
                if hit is not None:
                    self.set_agent(*old, rels)
                    raise Collision(hit)
                self.scene.step(1)
                done += length / n
                self.advance(length / n / a.speed)
                if not fired and done >= total / 2:
                    fired = True
                    midway()
                    rels = self.riders(self.state.held) if self.state.held else None

    def look_at(self, point: np.ndarray) -> None:
        x, y, _ = self.state.agent
        rels = self.riders(self.state.held) if self.state.held else None
        self.turn_to(math.atan2(point[1] - y, point[0] - x), rels)
        self.state.gaze = tuple(float(v) for v in point)
        self.carry(rels)
        self.emit(force=True)

    # ------------------------------------------------------------------ doors and drawers

    def drive_joint(self, fid: str, target: float) -> None:
        """Swing a door or slide a drawer to ``target`` at its motor's speed, a physics tick at
        a time (set, not stepped: nothing a door meets stops it, and what rides in a drawer
        moves with it)."""
        scene = self.scene
        fur = scene.furniture[fid]
        if fur.joint is None:
            return
        link_riders = {}
        for reg in fur.regions:
            if reg.link == -1:
                continue
            oids = [o for o in self.state.children(fid) if self.state.objects[o].region == reg.name]
            oids += [d for o in oids for d in self.state.descendants(o)]
            link_riders[reg.link] = self._rel(fur.body, reg.link, oids)
        start = scene.joint_position(fid)
        ticks = max(1, math.ceil(abs(target - start) / (JOINT_SPEED * DT)))
        for k in range(1, ticks + 1):
            scene.set_joint(fid, start + (target - start) * k / ticks, hold=False)
            for link, rels in link_riders.items():
                self._apply_rel(fur.body, link, rels)
            self.advance(DT)
        scene.set_joint(fid, target)
        for link, rels in link_riders.items():
            self._apply_rel(fur.body, link, rels)
        self.emit(force=True)

    # ------------------------------------------------------------------ settling

    def settle(self, oid: str, steps: int = SETTLE_STEPS) -> None:
        """Let a just-released object come to rest under gravity, then freeze it."""
        rels = self.riders(oid)
        self.scene.set_dynamic(oid, True)
        for _ in range(steps):
            self.scene.step(1)
            self.follow(oid, rels)
            self.advance(DT)
        self.scene.set_dynamic(oid, False)
        body = self.scene.objects[oid].body
        self.scene.client.resetBaseVelocity(body, [0, 0, 0], [0, 0, 0])
        self.follow(oid, rels)
        self.emit(force=True)


def motion_frame(scene: KitchenScene, state: WorldState, target: str | None) -> MotionFrame:
    c = scene.client
    bodies = {}
    for oid, o in scene.objects.items():
        pos, quat = c.getBasePositionAndOrientation(o.body)
        bodies[oid] = (tuple(pos), tuple(quat))
    pos, quat = c.getBasePositionAndOrientation(scene.agent_body)
    bodies["agent"] = (tuple(pos), tuple(quat))
    joints = {}
    for fid, f in scene.furniture.items():
        if f.joint is not None:
            name = f.model.articulation or "joint"
            joints[fid] = {name: scene.joint_position(fid)}
    return MotionFrame(t=state.clock, bodies=bodies, joints=joints, target=target)
