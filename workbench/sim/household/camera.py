"""The agent's egocentric head camera and the detections derived from its pixels.

Frames come from pybullet's CPU renderer (``ER_TINY_RENDERER``) with a segmentation buffer. A
detection is an instance with at least ``min_pixels`` visible pixels in *that* frame: its type,
id, bounding box, pixel count and the attributes one can see (``open`` for openables, ``on`` for
toggleables, ``sliced`` for sliceable food and pieces, ``held`` for pickupables). Every link of a
furniture body counts as that instance (a fridge door is the fridge). The agent's own body is
moved out of the way while rendering, so it never occludes the view.
"""

from __future__ import annotations

import math

import numpy as np

from workbench.core.types import Detection
from workbench.sim._pybullet import p
from workbench.sim.household import rules
from workbench.sim.household.navigation import HEAD_OFFSET
from workbench.sim.household.scene import KitchenScene
from workbench.sim.seg_camera import SegCamera
from workbench.sim.state import WorldState

FOV_DEG = 60.0
NEAR, FAR = 0.02, 9.0


def camera_eye(scene: KitchenScene, state: WorldState) -> np.ndarray:
    x, y, yaw = state.agent
    h = scene.spec.agent.camera_height
    return np.array([x + HEAD_OFFSET * math.cos(yaw), y + HEAD_OFFSET * math.sin(yaw), h])


def camera_basis(
    scene: KitchenScene, state: WorldState
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Eye position and the (forward, right, up) unit vectors of the head camera."""
    eye = camera_eye(scene, state)
    yaw = state.agent[2]
    fwd = np.asarray(state.gaze, dtype=float) - eye
    n = np.linalg.norm(fwd)
    fwd = np.array([math.cos(yaw), math.sin(yaw), -0.35]) if n < 1e-6 else fwd / n
    right = np.array([math.sin(yaw), -math.cos(yaw), 0.0])
    up = np.cross(right, fwd)
    up /= max(np.linalg.norm(up), 1e-9)
    right = np.cross(fwd, up)
    return eye, fwd, right, up


class EgoCamera(SegCamera):
    """Renders the head camera of one scene at a fixed resolution."""

    scene: KitchenScene

    def __init__(
        self, scene: KitchenScene, width: int, height: int, min_pixels: int | None = None
    ) -> None:
        super().__init__(scene, width, height, min_pixels, per_qvga=12)
        self.proj = scene.client.computeProjectionMatrixFOV(FOV_DEG, width / height, NEAR, FAR)
        self._cache_key: tuple | None = None
        self._cache: tuple[np.ndarray, np.ndarray] | None = None
        self._centre_key: tuple | None = None
        self._centre: np.ndarray | None = None

    def _key(self, state: WorldState) -> tuple:
        c = self.scene.client
        poses = tuple(c.getBasePositionAndOrientation(o.body) for o in self.scene.objects.values())
        joints = tuple(self.scene.joint_position(fid) for fid in sorted(self.scene.furniture))
        looks = tuple((f.open, f.on) for _, f in sorted(state.furniture.items()))
        dirt = tuple(o.dirty for _, o in sorted(state.objects.items()))
        return (poses, joints, looks, dirt, state.agent, state.gaze)

    def render(self, state: WorldState) -> tuple[np.ndarray, np.ndarray]:
        """``(rgb (H, W, 3) uint8, segmentation (H, W) int32 body ids, -1 background)``."""
        key = self._key(state)
        if self._cache is not None and key == self._cache_key:
            return self._cache
        c = self.scene.client
        eye, fwd, _, up = camera_basis(self.scene, state)
        view = c.computeViewMatrix(eye.tolist(), (eye + fwd).tolist(), up.tolist())
        apos, aquat = c.getBasePositionAndOrientation(self.scene.agent_body)
        c.resetBasePositionAndOrientation(self.scene.agent_body, [0.0, 0.0, -20.0], aquat)
        try:
            _, _, rgba, _, seg = c.getCameraImage(
                self.width,
                self.height,
                view,
                self.proj,
                renderer=p.ER_TINY_RENDERER,
                lightDirection=[0.35, -0.45, 1.0],
                lightAmbientCoeff=0.55,
                lightDiffuseCoeff=0.55,
                lightSpecularCoeff=0.05,
                shadow=0,
            )
        finally:
            c.resetBasePositionAndOrientation(self.scene.agent_body, apos, aquat)
        rgb, segm = self.frame_arrays(rgba, seg)
        self._cache_key, self._cache = key, (rgb, segm)
        return rgb, segm

    def target_pixels(self, state: WorldState, instance: str) -> int:
        """Visible pixels of ``instance`` in the central third of the frame.

        The camera looks at the current target, so its pixels are around the image centre.
        This renders only that window (same focal length, so the same pixel density and the
        same ``min_pixels`` threshold as a full frame) at a ninth of the cost.
        """
        key = (self._key(state), "centre")
        if self._centre_key == key and self._centre is not None:
            seg = self._centre
        else:
            c = self.scene.client
            eye, fwd, _, up = camera_basis(self.scene, state)
            view = c.computeViewMatrix(eye.tolist(), (eye + fwd).tolist(), up.tolist())
            w, h = max(8, self.width // 3), max(6, self.height // 3)
            fov = math.degrees(2 * math.atan(math.tan(math.radians(FOV_DEG / 2)) * h / self.height))
            proj = c.computeProjectionMatrixFOV(fov, w / h, NEAR, FAR)
            apos, aquat = c.getBasePositionAndOrientation(self.scene.agent_body)
            c.resetBasePositionAndOrientation(self.scene.agent_body, [0.0, 0.0, -20.0], aquat)
            try:
                _, _, _, _, raw = c.getCameraImage(
                    w, h, view, proj, renderer=p.ER_TINY_RENDERER, shadow=0
                )
            finally:
                c.resetBasePositionAndOrientation(self.scene.agent_body, apos, aquat)
            seg = np.asarray(raw, dtype=np.int32).reshape(h, w)
            self._centre_key, self._centre = key, seg
        return self.pixels_of(seg, instance)

    def instance_map(self, seg: np.ndarray) -> np.ndarray:
        lut = self.scene.body_lut
        safe = np.clip(seg, -1, len(lut) - 2)
        return lut[safe]

    def detections(self, seg: np.ndarray, state: WorldState) -> list[Detection]:
        return self.detect(seg, lambda iid, _mask: self.attributes(iid, state))

    def attributes(self, iid: str, state: WorldState) -> tuple[str, dict[str, bool]]:
        if iid in self.scene.furniture:
            typ = self.scene.furniture[iid].type
            fs = state.furniture[iid]
            attrs: dict[str, bool] = {}
            if rules.is_openable(typ):
                attrs["open"] = fs.open
            if rules.is_toggleable(typ):
                attrs["on"] = fs.on
            return typ, attrs
        o = state.objects[iid]
        attrs = {}
        if rules.is_sliced_piece(o.type):
            attrs["sliced"] = True
        elif rules.is_sliceable(o.type):
            attrs["sliced"] = o.sliced
        if rules.is_openable(o.type):  # a laptop's lid, a box's flaps: plain to see
            attrs["open"] = o.open
        attrs["held"] = o.held
        return o.type, attrs
