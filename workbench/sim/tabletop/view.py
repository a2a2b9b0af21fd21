"""How the tabletop describes itself to a viewer that never touches pybullet.

Three lists, all with current poses: mesh parts (the table, every link of the fixed pieces, the
objects, as :class:`~workbench.sim.viewer.MeshPart` like the kitchen's), the lid and drawer
joints (:class:`~workbench.sim.viewer.JointInfo`), and the robot as a URDF with its base pose
and joint angles (:class:`~workbench.sim.viewer.RobotView`): a browser draws the arm from its
URDF and moves it with the ``joints["ur5e"]`` of each motion frame.
"""

from __future__ import annotations

from typing import Any

from workbench.sim import articulated
from workbench.sim.tabletop.robot import ARM_JOINTS, FINGER_JOINTS, ur5e_urdf
from workbench.sim.tabletop.scene import ROBOT_ID, TABLE_ID, quat_yaw
from workbench.sim.viewer import JointInfo, MeshPart, RobotView


def meshes(world: Any) -> list[MeshPart]:
    sc, st = world.scene, world.state
    c = sc.client
    out: list[MeshPart] = []
    t = sc.spec.table
    for mesh, rgba, centre in sc.table_parts:
        pos = (t.center[0] + centre[0], t.center[1] + centre[1], t.height + centre[2])
        out.append(MeshPart(TABLE_ID, "Table", "base", mesh, rgba, pos, quat_yaw(0.0)))
    for pid in sorted(sc.pieces):
        piece = sc.pieces[pid]
        for link in piece.model.model.links:
            li = piece.links[link.name]
            if li == -1:
                pos, quat = c.getBasePositionAndOrientation(piece.body)
            else:
                s = c.getLinkState(piece.body, li, computeForwardKinematics=True)
                pos, quat = s[4], s[5]
            key = (pid, link.name)
            if key not in world._link_meshes:
                world._link_meshes[key] = articulated.link_meshes(link)
            for mesh, rgba in world._link_meshes[key]:
                out.append(
                    MeshPart(pid, piece.type, link.name, mesh, rgba, tuple(pos), tuple(quat))
                )
    for oid in sorted(sc.objects):
        o = sc.objects[oid]
        pos, quat = c.getBasePositionAndOrientation(o.body)
        visible = st.objects[oid].active if oid in st.objects else True
        out.append(
            MeshPart(oid, o.type, "base", o.model.mesh, o.rgba, tuple(pos), tuple(quat), visible)
        )
    return out


def articulations(world: Any) -> list[JointInfo]:
    out = []
    for pid in sorted(world.scene.pieces):
        for j in world.scene.pieces[pid].model.model.joints:
            out.append(
                JointInfo(
                    pid, j.name, j.kind, j.parent, j.child, j.origin, j.axis, j.lower, j.upper
                )
            )
    return out


def robots(world: Any) -> list[RobotView]:
    arm = world.scene.arm
    pos, quat = arm.client.getBasePositionAndOrientation(arm.body)
    return [
        RobotView(
            ROBOT_ID,
            ur5e_urdf().urdf,
            tuple(float(v) for v in pos),
            tuple(float(v) for v in quat),
            arm.joint_dict(),
            ARM_JOINTS + FINGER_JOINTS,
        )
    ]


__all__ = ["articulations", "meshes", "robots"]
