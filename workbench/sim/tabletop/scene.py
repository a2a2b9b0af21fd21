"""Builds the tabletop in its own pybullet client: the table, the UR5e, fixed pieces and objects.

:class:`TabletopScene` owns one ``BulletClient`` (``DIRECT``) and never changes its body set
after the build, so ``saveState``/``restoreState`` are exact (the gripper's fixed-constraint
assist is not part of pybullet's state; the world re-creates it on restore). :class:`Arm` wraps
the robot body: joint indices, motor commands, forward kinematics and inverse kinematics solved on
a kinematic twin in a second client (pybullet's IK starts from a body's current joint state, and
the real body must not be teleported mid-motion).
"""

from __future__ import annotations

import contextlib
import math
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from workbench.sim import articulated, meshes
from workbench.sim._pybullet import BulletClient, native_stdout_silenced, p
from workbench.sim.bullet_scene import DT, instance_lut, new_client, quat_yaw, urdf_links, yaw_of
from workbench.sim.meshes import RGBA
from workbench.sim.tabletop.assets import (
    ObjectModel,
    PieceModel,
    cup_collision,
    object_model,
    piece_model,
    table_meshes,
)
from workbench.sim.tabletop.robot import (
    ARM_JOINTS,
    FINGER_JOINTS,
    FINGER_TRAVEL,
    HOME,
    ur5e_urdf,
)
from workbench.sim.tabletop.schema import COLOURS, MODEL_OF, TabletopSceneSpec, colour_of

ROBOT_ID = "ur5e"
"""The robot's instance id in motion frames and mesh lists."""
TABLE_ID = "Table_1"


def down_quat(yaw: float) -> tuple[float, float, float, float]:
    """Tool pointing straight down (tool z = world -z), turned by ``yaw`` about world z."""
    return tuple(p.getQuaternionFromEuler([math.pi, 0.0, yaw]))


@dataclass
class Piece:
    id: str
    type: str
    model: PieceModel
    body: int
    links: dict[str, int]
    joint: int | None
    rgba: RGBA

    @property
    def openable(self) -> bool:
        return self.joint is not None


@dataclass
class Obj:
    id: str
    type: str
    model: ObjectModel
    body: int
    rgba: RGBA


class Arm:
    """The robot body: joints, motors, kinematics."""

    def __init__(self, client: BulletClient, urdf: Path, base: tuple, yaw: float) -> None:
        self.client = client
        self.base_pos = np.asarray(base, dtype=float)
        self.base_yaw = yaw
        flags = p.URDF_ENABLE_CACHED_GRAPHICS_SHAPES
        self.body = client.loadURDF(
            str(urdf), list(base), quat_yaw(yaw), useFixedBase=True, flags=flags
        )
        names = [client.getJointInfo(self.body, i)[1].decode() for i in range(self._n())]
        self.joint_names = names
        self.arm = [names.index(n) for n in ARM_JOINTS]
        self.fingers = [names.index(n) for n in FINGER_JOINTS]
        self.tcp = names.index("tcp_joint")
        self.camera_link = names.index("wrist_camera_joint")
        self.palm_link = names.index("palm_joint")
        self.link_names = [client.getJointInfo(self.body, i)[12].decode() for i in range(self._n())]
        for j in self.arm + self.fingers:
            client.changeDynamics(self.body, j, linearDamping=0.0, angularDamping=0.0)
        for j in self.fingers:
            client.changeDynamics(
                self.body, j, lateralFriction=1.6, spinningFriction=0.01, frictionAnchor=1
            )
        with native_stdout_silenced():
            self.twin_client = BulletClient(connection_mode=p.DIRECT)
        self.twin = self.twin_client.loadURDF(
            str(urdf), list(base), quat_yaw(yaw), useFixedBase=True
        )
        self.set_joints(HOME, FINGER_TRAVEL)

    def _n(self) -> int:
        return self.client.getNumJoints(self.body)

    # -- state -----------------------------------------------------------------------------
    def q(self) -> np.ndarray:
        return np.array([s[0] for s in self.client.getJointStates(self.body, self.arm)])

    def finger_q(self) -> tuple[float, float]:
        a, b = self.client.getJointStates(self.body, self.fingers)
        return float(a[0]), float(b[0])

    def set_joints(self, q, finger: float | None = None) -> None:
        """Teleport (reset only, never mid-motion) and hold there."""
        c = self.client
        for j, v in zip(self.arm, q, strict=True):
            c.resetJointState(self.body, j, float(v))
        if finger is not None:
            for j in self.fingers:
                c.resetJointState(self.body, j, float(finger))
        self.command(q, finger if finger is not None else self.finger_q()[0])

    def command(self, q, finger: float, finger_force: float = 40.0) -> None:
        c = self.client
        c.setJointMotorControlArray(
            self.body,
            self.arm,
            p.POSITION_CONTROL,
            targetPositions=[float(v) for v in q],
            forces=[330.0, 330.0, 150.0, 60.0, 60.0, 60.0],
            positionGains=[0.6] * 6,
            velocityGains=[1.0] * 6,
        )
        c.setJointMotorControlArray(
            self.body,
            self.fingers,
            p.POSITION_CONTROL,
            targetPositions=[float(finger)] * 2,
            forces=[finger_force] * 2,
            positionGains=[0.2] * 2,
            velocityGains=[1.0] * 2,
        )

    def link_pose(self, link: int) -> tuple[np.ndarray, tuple]:
        s = self.client.getLinkState(self.body, link, computeForwardKinematics=True)
        return np.asarray(s[4]), tuple(s[5])

    def tcp_pose(self) -> tuple[np.ndarray, tuple]:
        return self.link_pose(self.tcp)

    def tool_yaw(self) -> float:
        _, quat = self.tcp_pose()
        m = np.asarray(p.getMatrixFromQuaternion(quat)).reshape(3, 3)
        return math.atan2(m[1, 0], m[0, 0])

    def joint_dict(self) -> dict[str, float]:
        c = self.client
        js = c.getJointStates(self.body, self.arm + self.fingers)
        names = ARM_JOINTS + FINGER_JOINTS
        return {n: round(float(s[0]), 5) for n, s in zip(names, js, strict=True)}

    # -- kinematics ------------------------------------------------------------------------
    def fk(self, q) -> tuple[np.ndarray, tuple]:
        tc = self.twin_client
        for j, v in zip(self.arm, q, strict=True):
            tc.resetJointState(self.twin, j, float(v))
        s = tc.getLinkState(self.twin, self.tcp, computeForwardKinematics=True)
        return np.asarray(s[4]), tuple(s[5])

    def ik(self, pos, yaw: float, seed, tries: int = 6) -> tuple[np.ndarray, float]:
        """Joint angles putting the tcp at ``pos`` pointing down with ``yaw``; and the error (m)."""
        tc = self.twin_client
        target = np.asarray(pos, dtype=float)
        orn = down_quat(yaw)
        q = np.asarray(seed, dtype=float)
        best, err = q, math.inf
        for _ in range(tries):
            for j, v in zip(self.arm, q, strict=True):
                tc.resetJointState(self.twin, j, float(v))
            sol = tc.calculateInverseKinematics(
                self.twin,
                self.tcp,
                target.tolist(),
                orn,
                maxNumIterations=60,
                residualThreshold=1e-5,
            )
            q = np.asarray(sol[:6], dtype=float)
            pos_now, quat_now = self.fk(q)
            e = float(np.linalg.norm(pos_now - target))
            zdir = np.asarray(p.getMatrixFromQuaternion(quat_now)).reshape(3, 3)[:, 2]
            e += 0.05 * max(0.0, 1.0 + float(zdir[2]))
            if e < err:
                best, err = q, e
            if err < 2e-4:
                break
        return best, err


class TabletopScene:
    """The built bodies of a tabletop scene and the small physical operations on them."""

    def __init__(self, spec: TabletopSceneSpec) -> None:
        self.spec = spec
        self.client = new_client()
        c = self.client
        self.table_z = spec.table.height
        self.body_instance: dict[int, str] = {}
        self.types: dict[str, str] = {TABLE_ID: "Table"}
        self._build_table()
        rb = spec.robot
        self.arm = Arm(
            c,
            ur5e_urdf().urdf,
            (rb.position[0], rb.position[1], self.table_z),
            math.radians(rb.yaw_deg),
        )
        self.pieces: dict[str, Piece] = {}
        with tempfile.TemporaryDirectory(prefix="workbench-tabletop-") as tmp:
            for ps in spec.furniture:
                self._build_piece(ps.id or "", ps.type, ps.color, Path(tmp))
        self.objects: dict[str, Obj] = {}
        for k, os_ in enumerate(spec.objects):
            self._build_object(k, os_.id or "", os_.type, os_.color)
        self.instance_ids, self.body_lut = instance_lut(
            self.body_instance, max(self.body_instance) + 2
        )
        self.pristine = c.saveState()

    # ------------------------------------------------------------------ build

    def _build_table(self) -> None:
        c, t = self.client, self.spec.table
        top = 0.04
        half = [t.size[0] / 2, t.size[1] / 2, top / 2]
        rgba = meshes.rgba(t.color)
        self.table_parts = table_meshes(t.size, t.height, rgba)
        vis = c.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=rgba)
        col = c.createCollisionShape(p.GEOM_BOX, halfExtents=half)
        self.table_body = c.createMultiBody(
            0.0, col, vis, basePosition=[t.center[0], t.center[1], t.height - top / 2]
        )
        c.changeDynamics(self.table_body, -1, lateralFriction=0.6)
        self.body_instance[self.table_body] = TABLE_ID

    def _build_piece(self, pid: str, typ: str, color, tmp: Path) -> None:
        c = self.client
        model = MODEL_OF[typ]
        rgb = color or COLOURS.get(colour_of(typ) or "", None)
        if rgb is None:
            rgb = (0.93, 0.93, 0.9) if model == "plate" else (0.55, 0.38, 0.24)
        rgba = meshes.rgba(rgb)
        pm = piece_model(model, rgba)
        path = tmp / f"{pid}.urdf"
        path.write_text(articulated.urdf_text(pm.model, pid), encoding="utf-8")
        body = c.loadURDF(str(path), [0, 0, -5.0], useFixedBase=True)
        links, joint = urdf_links(c, body, pm.model.articulation)
        for j in range(-1, c.getNumJoints(body)):
            c.changeDynamics(body, j, lateralFriction=0.7)
        self.pieces[pid] = Piece(pid, typ, pm, body, links, joint, rgba)
        self.body_instance[body] = pid
        self.types[pid] = typ

    def _build_object(self, k: int, oid: str, typ: str, color) -> None:
        c = self.client
        om = object_model(MODEL_OF[typ])
        rgb = color or COLOURS[colour_of(typ) or "Red"]
        rgba = meshes.rgba(rgb)
        v, idx, nrm = meshes.render_arrays(om.mesh, smooth=om.kind != "block")
        vis = c.createVisualShape(p.GEOM_MESH, vertices=v, indices=idx, normals=nrm, rgbaColor=rgba)
        if om.kind == "block":
            col = c.createCollisionShape(p.GEOM_BOX, halfExtents=list(om.half))
        elif om.kind == "ball":
            col = c.createCollisionShape(p.GEOM_SPHERE, radius=om.half[0])
        else:
            types, sizes, pos, orn = cup_collision()
            col = c.createCollisionShapeArray(
                shapeTypes=types,
                radii=[s[0] for s in sizes],
                lengths=[s[1] for s in sizes],
                halfExtents=sizes,
                collisionFramePositions=pos,
                collisionFrameOrientations=orn,
            )
        body = c.createMultiBody(
            om.mass,
            col,
            vis,
            basePosition=[2.0 + 0.2 * k, 2.0, 0.1],
        )
        c.changeDynamics(
            body,
            -1,
            lateralFriction=0.9,
            spinningFriction=0.002,
            rollingFriction={"ball": 0.008, "cup": 0.004}.get(om.kind, 0.0005),
            restitution=0.0,
            linearDamping=0.05,
            angularDamping=0.8 if om.kind == "ball" else 0.1,
        )
        self.objects[oid] = Obj(oid, typ, om, body, rgba)
        self.body_instance[body] = oid
        self.types[oid] = typ

    # ------------------------------------------------------------------ poses

    def pose(self, iid: str) -> tuple[np.ndarray, tuple]:
        pos, quat = self.client.getBasePositionAndOrientation(self.body_of(iid))
        return np.asarray(pos), tuple(quat)

    def body_of(self, iid: str) -> int:
        if iid in self.objects:
            return self.objects[iid].body
        if iid in self.pieces:
            return self.pieces[iid].body
        if iid == TABLE_ID:
            return self.table_body
        raise KeyError(iid)

    def set_pose(self, iid: str, pos, quat) -> None:
        c = self.client
        body = self.body_of(iid)
        c.resetBasePositionAndOrientation(body, [float(v) for v in pos], quat)
        c.resetBaseVelocity(body, [0, 0, 0], [0, 0, 0])

    def piece_frame(self, pid: str) -> tuple[np.ndarray, float]:
        pos, quat = self.pose(pid)
        return pos, yaw_of(quat)

    def to_world(self, pid: str, local, link: str = "base") -> np.ndarray:
        """A point of a piece's link frame in world coordinates."""
        piece = self.pieces[pid]
        li = piece.links[link]
        if li == -1:
            pos, quat = self.client.getBasePositionAndOrientation(piece.body)
        else:
            s = self.client.getLinkState(piece.body, li, computeForwardKinematics=True)
            pos, quat = s[4], s[5]
        w, _ = self.client.multiplyTransforms(pos, quat, [float(v) for v in local], [0, 0, 0, 1])
        return np.asarray(w)

    def joint_position(self, pid: str) -> float:
        piece = self.pieces[pid]
        if piece.joint is None:
            return 0.0
        return float(self.client.getJointState(piece.body, piece.joint)[0])

    def hold_joint(self, pid: str, target: float, force: float = 30.0) -> None:
        piece = self.pieces[pid]
        if piece.joint is None:
            return
        self.client.setJointMotorControl2(
            piece.body,
            piece.joint,
            p.POSITION_CONTROL,
            targetPosition=float(target),
            force=force,
            positionGain=0.3,
            velocityGain=1.0,
        )

    def set_joint(self, pid: str, value: float) -> None:
        piece = self.pieces[pid]
        if piece.joint is None:
            return
        self.client.resetJointState(piece.body, piece.joint, float(value))
        self.hold_joint(pid, value)

    def aabb(self, iid: str) -> tuple[np.ndarray, np.ndarray]:
        """World bounding box of an instance (every link of a piece)."""
        c = self.client
        body = self.body_of(iid)
        lo, hi = (np.asarray(v) for v in c.getAABB(body, -1))
        if iid in self.pieces:
            for li in self.pieces[iid].links.values():
                if li >= 0:
                    a, b = c.getAABB(body, li)
                    lo, hi = np.minimum(lo, a), np.maximum(hi, b)
        return lo, hi

    def close(self) -> None:
        for client in (self.client, self.arm.twin_client):
            with contextlib.suppress(Exception):  # already gone
                client.disconnect()


__all__ = ["DT", "ROBOT_ID", "TABLE_ID", "Arm", "Obj", "Piece", "TabletopScene", "down_quat"]
