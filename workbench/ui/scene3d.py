"""The 3D view: the world's meshes mirrored in viser, moved by ``motion`` events.

The world describes itself once per scene as mesh parts (instance, link, trimesh, colour, pose)
and its door/drawer joints; each ``(instance, link)`` becomes a scene frame with its meshes as
children, sent once. Motion events then only move frames: bodies (objects, the agent) by pose,
doors and drawers by joint position, all of a render pass's changes inside one
``server.atomic()`` block and only for what moved. After every step the world's parts arrive
again so visibility (sliced pieces appear, removed objects vanish) and colours catch up.
The current target is marked; a follow camera keeps the agent in view unless switched off.
Nothing here calls the simulator.
"""

from __future__ import annotations

import logging
import math
import time
from typing import Any

import numpy as np
import trimesh
import viser.transforms as tf

FOLLOW_HZ = 4.0
FOLLOW_MOVE_M = 0.35
FOLLOW_TURN_RAD = math.radians(15)
WALL_CUTAWAY_M = 0.35
"""Walls are drawn this high, so that no wall hides the room from the camera."""
_EPS = 1e-5
logger = logging.getLogger(__name__)


def _wxyz(q: Any) -> tuple[float, float, float, float]:
    """pybullet's ``xyzw`` to viser's ``wxyz``."""
    x, y, z, w = (float(v) for v in q)
    return (w, x, y, z)


def _se3(position: Any, quat_xyzw: Any) -> tf.SE3:
    return tf.SE3.from_rotation_and_translation(
        tf.SO3(np.asarray(_wxyz(quat_xyzw))), np.asarray(position, dtype=float)
    )


def _rgb(rgba: Any) -> tuple[int, int, int]:
    return (int(round(255 * rgba[0])), int(round(255 * rgba[1])), int(round(255 * rgba[2])))


def _flat_coloured(mesh: trimesh.Trimesh, rgba: Any) -> trimesh.Trimesh:
    """One vertex triple per face (flat shading) and a vertex colour (no scipy needed)."""
    tri = np.asarray(mesh.vertices, dtype=np.float64)[np.asarray(mesh.faces)].reshape(-1, 3)
    faces = np.arange(len(tri), dtype=np.int64).reshape(-1, 3)
    colours = np.tile(np.array([*_rgb(rgba), 255], dtype=np.uint8), (len(tri), 1))
    return trimesh.Trimesh(tri, faces, vertex_colors=colours, process=False)


def _node(name: str) -> str:
    return "".join(c if c.isalnum() or c in "_-" else "_" for c in name)


def _closed(client: Any) -> bool:
    """Whether the browser tab of ``client`` has gone.

    viser closes a client's message buffer as soon as its connection drops, a moment before the
    client leaves ``server.get_clients()``; anything queued on it then would never arrive.
    """
    connection = getattr(client, "_websock_connection", None)
    return connection is not None and connection.get_message_buffer().done


class _Link:
    """One ``(instance, link)`` frame and its meshes."""

    def __init__(self, frame: Any | None, pose: tf.SE3) -> None:
        self.frame = frame
        """``None`` for fixed geometry, which is drawn as part of one merged mesh."""
        self.pose = pose
        self.meshes: list[tuple[Any, tuple[int, int, int] | None, bool]] = []
        self.merged = False
        """One mesh for several parts (its colour cannot change)."""
        self.last: tuple[tuple[float, ...], tuple[float, ...]] | None = None


class SceneView:
    """Owns the viser scene tree of the workbench."""

    def __init__(self, server: Any) -> None:
        self.server = server
        self.scene = server.scene
        self.scene.set_up_direction("+z")
        # A software renderer (headless Chromium, many laptops without a GPU in a VM) spends
        # most of its time on shadows and the environment map; plain lights keep the page
        # responsive while things move.
        self.scene.configure_default_lights(enabled=True, cast_shadow=False)
        self.scene.configure_environment_map(hdri=None)
        self.scene.add_light_ambient("/lights/ambient", intensity=0.9)
        self.scene.add_light_directional("/lights/sun", intensity=1.2, position=(2.0, -3.0, 6.0))
        self._links: dict[tuple[str, str], _Link] = {}
        self._robots: dict[str, tuple[Any, Any, tuple[str, ...], dict[str, float]]] = {}
        """Instance -> (base frame, ViserUrdf, actuated joint names, last joint values)."""
        self._joints: dict[tuple[str, str], Any] = {}
        self._joint_values: dict[tuple[str, str], float] = {}
        self._tops: dict[str, float] = {}
        self._movable: set[str] = set()
        self._bounds: tuple[np.ndarray, np.ndarray] | None = None
        self._static: Any = None
        self._agent_pose: tuple[np.ndarray, float] | None = None
        self.follow = True
        self._last_follow = 0.0
        self._follow_at: tuple[np.ndarray, float] | None = None
        self.target: str | None = None
        self.pose_updates = 0
        """Render passes that moved something (for tests and benchmarks)."""
        self.poses_sent = 0
        """Frame poses sent to the browser."""
        self.trail: list[tuple[float, float, float]] = []
        """Where the agent has walked since the scene loaded (floor points)."""
        self._trail_handle: Any = None
        self._marker = self.scene.add_icosphere(
            "/target", radius=0.06, color=(255, 196, 0), visible=False
        )
        self._marker_label = self.scene.add_label(
            "/target/label", "", position=(0.0, 0.0, 0.12), visible=False
        )

    # -- geometry --------------------------------------------------------------------------
    def load(self, geometry: Any) -> None:
        """Replace the scene with ``geometry`` (a :class:`~workbench.session.live.SceneGeometry`).

        Furniture bodies and the room never move: they are merged into one mesh (one draw
        call, which matters with a software renderer). Doors, drawers, indicators, objects and
        the agent keep a frame each, so motion events can move them.
        """
        self.clear_trail()
        for link in self._links.values():
            if link.frame is not None:
                link.frame.remove()
        if self._static is not None:
            self._static.remove()
            self._static = None
        for frame, _, _, _ in self._robots.values():
            frame.remove()
        self._robots.clear()
        self._links.clear()
        self._joints.clear()
        self._joint_values.clear()
        self._tops.clear()
        self._movable.clear()
        self._bounds = None
        if geometry is None:
            return
        movable = set(geometry.movable_types)
        groups: dict[tuple[str, str], list[Any]] = {}
        for part in geometry.parts:
            groups.setdefault((part.instance, part.link), []).append(part)
        static: list[trimesh.Trimesh] = []
        with self.server.atomic():
            for key, parts in groups.items():
                first = parts[0]
                pose = _se3(first.position, first.orientation)
                fixed = first.instance == "room" or (
                    key[1] == "base" and first.instance != "agent" and first.type not in movable
                )
                if fixed:
                    self._links[key] = _Link(None, pose)
                    static.extend(self._world_mesh(p) for p in parts if p.visible and p.rgba[3] > 0)
                else:
                    self._links[key] = self._add_link(key, parts, pose)
                for p in parts:
                    if p.instance != "room":
                        top = float(np.asarray(p.mesh.bounds)[1][2] + p.position[2])
                        self._tops[p.instance] = max(self._tops.get(p.instance, -1e9), top)
            if self._bounds is None:
                # No room (a tabletop): frame everything that is drawn.
                for p in geometry.parts:
                    lo_hi = np.asarray(p.mesh.bounds, dtype=float) + np.asarray(p.position)
                    self._room_bounds(lo_hi.astype(np.float32), tf.SE3.identity())
            if static:
                merged = trimesh.util.concatenate(static)
                self._static = self.scene.add_mesh_trimesh(
                    "/world/static", merged, cast_shadow=False
                )
            for j in geometry.joints:
                self._joints[(j.instance, j.name)] = j
            for robot in geometry.robots:
                self._add_robot(robot)
            agent = self._links.get(("agent", "base"))
            if agent is not None and agent.frame is not None:
                self._add_camera(agent)

    def _add_robot(self, robot: Any) -> None:
        """A robot drawn from its URDF (viser's ``ViserUrdf``) under a frame at its base pose."""
        from pathlib import Path

        try:
            from viser.extras import ViserUrdf
        except ImportError:  # pragma: no cover - viser always ships its extras
            return
        frame = self.scene.add_frame(
            f"/world/{_node(robot.instance)}",
            show_axes=False,
            position=tuple(float(v) for v in robot.position),
            wxyz=_wxyz(robot.orientation),
        )
        try:
            urdf = ViserUrdf(self.server, Path(robot.urdf), root_node_name=frame.name)
        except Exception:  # noqa: BLE001 - yourdfpy missing or a mesh it cannot read
            logger.exception("the robot's URDF could not be shown")
            frame.remove()
            return
        names = tuple(urdf.get_actuated_joint_names())
        self._robots[robot.instance] = (frame, urdf, names, {})
        self._set_robot(robot.instance, dict(robot.joints))

    def _set_robot(self, instance: str, values: dict[str, Any]) -> bool:
        entry = self._robots.get(instance)
        if entry is None:
            return False
        _, urdf, names, last = entry
        changed = {
            n: float(v) for n, v in values.items() if abs(last.get(n, math.inf) - float(v)) > _EPS
        }
        if not changed and last:
            return True
        last.update(changed)
        urdf.update_cfg(np.array([last.get(n, 0.0) for n in names], dtype=float))
        return True

    def _world_mesh(self, part: Any) -> trimesh.Trimesh:
        """A part's mesh in world coordinates, flat-shaded, coloured per face."""
        m = part.mesh.copy()
        if part.instance == "room":
            verts = np.asarray(m.vertices, dtype=float).copy()
            self._room_bounds(verts.astype(np.float32), _se3(part.position, part.orientation))
            if part.type == "Wall":
                # Cut-away walls: low enough to look over from any side.
                verts[:, 2] = np.minimum(verts[:, 2], verts[:, 2].min() + WALL_CUTAWAY_M)
                m = trimesh.Trimesh(verts, m.faces, process=False)
        m.apply_transform(_se3(part.position, part.orientation).as_matrix())
        return _flat_coloured(m, part.rgba)

    def _add_link(self, key: tuple[str, str], parts: list[Any], pose: tf.SE3) -> _Link:
        frame = self.scene.add_frame(
            f"/world/{_node(key[0])}/{_node(key[1])}",
            show_axes=False,
            position=tuple(pose.translation()),
            wxyz=tuple(pose.rotation().wxyz),
        )
        link = _Link(frame, pose)
        visible = any(bool(p.visible) and p.rgba[3] > 0 for p in parts)
        if len(parts) == 1:
            part = parts[0]
            alpha = float(part.rgba[3])
            h = self.scene.add_mesh_simple(
                f"{frame.name}/mesh",
                np.asarray(part.mesh.vertices, dtype=np.float32),
                np.asarray(part.mesh.faces, dtype=np.uint32),
                color=_rgb(part.rgba),
                opacity=alpha if 0 < alpha < 1 else None,
                flat_shading=True,
                visible=visible,
                cast_shadow=False,
            )
            link.meshes.append((h, _rgb(part.rgba), visible))
            return link
        meshes = []
        for p in parts:
            local = pose.inverse() @ _se3(p.position, p.orientation)
            m = trimesh.Trimesh(
                np.asarray(p.mesh.vertices), np.asarray(p.mesh.faces), process=False
            )
            m.apply_transform(local.as_matrix())
            meshes.append(_flat_coloured(m, p.rgba))
        h = self.scene.add_mesh_trimesh(
            f"{frame.name}/mesh",
            trimesh.util.concatenate(meshes),
            visible=visible,
            cast_shadow=False,
        )
        link.meshes.append((h, None, visible))
        link.merged = True
        return link

    def _room_bounds(self, verts: np.ndarray, pose: tf.SE3) -> None:
        pts = np.asarray(pose.apply(verts.astype(float)))
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        if self._bounds is None:
            self._bounds = (lo, hi)
        else:
            self._bounds = (np.minimum(self._bounds[0], lo), np.maximum(self._bounds[1], hi))

    def _add_camera(self, agent: _Link) -> None:
        top = self._tops.get("agent", 1.5) - float(agent.pose.translation()[2])
        self.scene.add_camera_frustum(
            f"{agent.frame.name}/camera",
            fov=math.radians(60),
            aspect=4 / 3,
            scale=0.18,
            color=(235, 110, 30),
            position=(0.22, 0.0, top - 0.08),
            # OpenCV camera axes (z forward, y down) turned to look along the body's +x.
            wxyz=(0.5, -0.5, 0.5, -0.5),
        )

    # -- state -----------------------------------------------------------------------------
    def show_parts(self, parts: Any) -> None:
        """Poses, visibility and colours of every part, as the world reports them now."""
        if not parts:
            return
        groups: dict[tuple[str, str], list[Any]] = {}
        for part in parts:
            groups.setdefault((part.instance, part.link), []).append(part)
        with self.server.atomic():
            for key, group in groups.items():
                link = self._links.get(key)
                if link is None or link.frame is None:
                    continue
                first = group[0]
                self._set_pose(link, tuple(first.position), tuple(first.orientation))
                if key == ("agent", "base"):
                    self._track_agent(first.position, first.orientation)
                h, rgb, vis = link.meshes[0]
                new_vis = any(bool(p.visible) and p.rgba[3] > 0 for p in group)
                if new_vis != vis:
                    h.visible = new_vis
                new_rgb = rgb if link.merged else _rgb(first.rgba)
                if new_rgb != rgb:
                    h.color = new_rgb
                link.meshes[0] = (h, new_rgb, new_vis)
        self._follow_camera(settle=True)

    def _set_pose(self, link: _Link, position: tuple[float, ...], quat: tuple[float, ...]) -> None:
        last = link.last
        if (
            last is not None
            and np.allclose(last[0], position, atol=_EPS)
            and np.allclose(last[1], quat, atol=_EPS)
        ):
            return
        link.last = (position, quat)
        link.pose = _se3(position, quat)
        if link.frame is None:
            return
        link.frame.position = position
        link.frame.wxyz = _wxyz(quat)
        self.poses_sent += 1

    def apply(
        self,
        bodies: dict[str, Any],
        joints: dict[str, Any] | None = None,
        target: str | None = None,
    ) -> None:
        """Move bodies and joints in one batch; mark the target."""
        with self.server.atomic():
            for name, (p, q) in bodies.items():
                link = self._links.get((name, "base"))
                if link is None:
                    continue
                self._set_pose(link, tuple(float(v) for v in p), tuple(float(v) for v in q))
                self._movable.add(name)
                if name == "agent":
                    self._track_agent(p, q)
            for inst, values in (joints or {}).items():
                if self._set_robot(inst, values):
                    continue
                for jname, q in values.items():
                    self._set_joint(inst, jname, float(q))
            self._mark(target)
        self.pose_updates += 1
        self._follow_camera()

    def _track_agent(self, p: Any, q: Any) -> None:
        w, x, y, z = _wxyz(q)
        yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
        self._agent_pose = (np.asarray(p, dtype=float), yaw)
        self._extend_trail(np.asarray(p, dtype=float))

    TRAIL_STEP = 0.1
    """The walked path is drawn as it grows by this much (metres)."""

    def clear_trail(self) -> None:
        """Forget the walked path (a new scene, or a reset that starts another episode)."""
        self.trail = []
        if self._trail_handle is not None:
            self._trail_handle.remove()
            self._trail_handle = None

    def _extend_trail(self, p: np.ndarray) -> None:
        """The agent's path since the scene loaded or was reset, as a line on the floor."""
        point = (float(p[0]), float(p[1]), 0.02)
        if self.trail and math.dist(self.trail[-1][:2], point[:2]) < self.TRAIL_STEP:
            return
        self.trail.append(point)
        if len(self.trail) < 2:
            return
        pts = np.asarray(self.trail, dtype=np.float32)
        segments = np.stack([pts[:-1], pts[1:]], axis=1)
        self._trail_handle = self.scene.add_line_segments(
            "/path", segments, colors=(40, 120, 255), thickness=0.03
        )

    def _set_joint(self, inst: str, jname: str, q: float) -> None:
        key = (inst, jname)
        j = self._joints.get(key)
        if j is None or abs(self._joint_values.get(key, math.inf) - q) < _EPS:
            return
        self._joint_values[key] = q
        parent = self._links.get((inst, j.parent_link))
        child = self._links.get((inst, j.child_link))
        if parent is None or child is None:
            return
        axis = np.asarray(j.axis, dtype=float)
        if j.kind == "prismatic":
            motion = tf.SE3.from_translation(axis * q)
        else:
            motion = tf.SE3.from_rotation(tf.SO3.exp(axis * q))
        pose = parent.pose @ tf.SE3.from_translation(np.asarray(j.origin, dtype=float)) @ motion
        w, x, y, z = pose.rotation().wxyz
        self._set_pose(
            child,
            tuple(float(v) for v in pose.translation()),
            (float(x), float(y), float(z), float(w)),
        )

    def _mark(self, target: str | None) -> None:
        if target == self.target and target is None:
            return
        self.target = target
        link = self._links.get((target, "base")) if target else None
        if link is None:
            self._marker.visible = False
            self._marker_label.visible = False
            return
        pos = link.pose.translation()
        if target in self._movable:
            z = float(pos[2]) + 0.2
        else:
            z = self._tops.get(target, float(pos[2])) + 0.15
        self._marker.position = (float(pos[0]), float(pos[1]), z)
        if not self._marker.visible:
            self._marker.visible = True
            self._marker_label.visible = True
        if self._marker_label.text != target:
            self._marker_label.text = target

    # -- camera ----------------------------------------------------------------------------
    def _follow_camera(self, settle: bool = False) -> None:
        """Keep the browsers' cameras over the agent's shoulder.

        The camera moves only once the agent has gone some way or turned (and at most
        :data:`FOLLOW_HZ` times a second): a calm view, and every camera move makes the browser
        re-render, which a software renderer pays for dearly.
        """
        if not self.follow or self._agent_pose is None:
            return
        now = time.perf_counter()
        if now - self._last_follow < 1 / FOLLOW_HZ and not settle:
            return
        pos, yaw = self._agent_pose
        if self._follow_at is not None:
            moved = float(np.linalg.norm(pos[:2] - self._follow_at[0][:2]))
            turned = abs((yaw - self._follow_at[1] + math.pi) % (2 * math.pi) - math.pi)
            if moved < FOLLOW_MOVE_M and turned < FOLLOW_TURN_RAD:
                return
        self._last_follow = now
        self._follow_at = (pos.copy(), yaw)
        fwd = np.array([math.cos(yaw), math.sin(yaw), 0.0])
        left = np.array([-fwd[1], fwd[0], 0.0])
        eye = pos - 2.1 * fwd + 0.7 * left + np.array([0.0, 0.0, 2.6])
        look = pos + 1.0 * fwd + np.array([0.0, 0.0, 0.6])
        for client in self.server.get_clients().values():
            if _closed(client):
                continue
            with client.atomic():
                client.camera.position = tuple(eye)
                client.camera.look_at = tuple(look)

    def set_follow(self, on: bool) -> None:
        self.follow = on
        self._last_follow = 0.0
        self._follow_at = None
        if on:
            self._follow_camera()

    def home_view(self) -> tuple[tuple[float, ...], tuple[float, ...]]:
        """Camera position and look-at point of the overview of everything drawn."""
        if self._bounds is None:
            return (4.5, -5.5, 6.0), (0.0, 0.0, 0.6)
        lo, hi = self._bounds
        centre = (lo + hi) / 2
        size = float(max(hi[0] - lo[0], hi[1] - lo[1]))
        eye = centre + np.array([0.25 * size, -0.95 * size, 0.95 * size])
        return tuple(float(v) for v in eye), (float(centre[0]), float(centre[1]), 0.5)

    def add_caption(self, name: str = "/caption") -> Any:
        """A text label that travels with the agent (over the middle of the scene if none).

        Returns the label handle; assign ``.text`` to change what it says.
        """
        agent = self._links.get(("agent", "base"))
        if agent is not None and agent.frame is not None:
            top = self._tops.get("agent", 1.5) - float(agent.pose.translation()[2])
            return self.scene.add_label(
                f"{agent.frame.name}/caption", "", position=(0.0, 0.0, top + 0.45)
            )
        if self._bounds is not None:
            lo, hi = self._bounds
            at = ((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, hi[2] + 0.25)
        else:
            at = (0.0, 0.0, 1.2)
        return self.scene.add_label(name, "", position=tuple(float(v) for v in at))

    def home_camera(self, client: Any) -> None:
        """The overview a new browser tab starts with (then the follow camera, if it is on)."""
        position, look_at = self.home_view()
        client.camera.position = position
        client.camera.look_at = look_at
        if self.follow and self._agent_pose is not None:
            self._last_follow = 0.0
            self._follow_at = None
            self._follow_camera()
