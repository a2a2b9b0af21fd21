"""The tabletop's two cameras and the detections derived from their pixels.

The *overview* camera is fixed above the far side of the table looking down at the workspace
(the frame the planner's validity and feedback calls get); the *wrist* camera rides on the
gripper's palm looking along the approach axis. Both render with pybullet's CPU renderer and a
segmentation buffer. A detection is an instance with at least ``min_pixels`` visible pixels in
that frame; its attributes are what those pixels show: the colour name of their median hue
(``red``, ``blue``, ``green``, ``yellow``, ``purple``, ``white``, ``brown`` ...), ``open`` for a
box or the drawer, ``held`` for an object in the gripper. The robot itself is never detected.
"""

from __future__ import annotations

import numpy as np

from workbench.core.types import Detection
from workbench.sim._pybullet import p
from workbench.sim.seg_camera import SegCamera
from workbench.sim.tabletop.scene import TabletopScene

NEAR, FAR = 0.02, 5.0
CAMERAS = ("overview", "wrist")


def colour_name(rgb: np.ndarray) -> str:
    """A colour word for an RGB triple (0–255) by hue, saturation and value."""
    r, g, b = (float(v) / 255.0 for v in rgb)
    mx, mn = max(r, g, b), min(r, g, b)
    v, d = mx, mx - mn
    s = 0.0 if mx <= 1e-6 else d / mx
    if v < 0.16:
        return "black"
    if s < 0.2:
        return "white" if v > 0.7 else "grey"
    if mx == r:
        h = 60.0 * (((g - b) / d) % 6.0)
    elif mx == g:
        h = 60.0 * ((b - r) / d + 2.0)
    else:
        h = 60.0 * ((r - g) / d + 4.0)
    if h < 14 or h >= 335:
        return "red"
    if h < 42:
        return "brown" if v < 0.72 or s < 0.5 else "orange"
    if h < 70:
        return "yellow"
    if h < 165:
        return "green"
    if h < 255:
        return "blue"
    return "purple"


class TabletopCameras(SegCamera):
    """Renders the overview and wrist cameras of one tabletop scene at a fixed resolution."""

    scene: TabletopScene

    def __init__(
        self, scene: TabletopScene, width: int, height: int, min_pixels: int | None = None
    ) -> None:
        super().__init__(scene, width, height, min_pixels, per_qvga=10)
        c = scene.client
        cams = scene.spec.cameras
        ov = cams.overview
        self.overview_view = c.computeViewMatrix(list(ov.eye), list(ov.target), [0, 0, 1])
        self.overview_proj = c.computeProjectionMatrixFOV(ov.fov_deg, width / height, NEAR, FAR)
        self.wrist_proj = c.computeProjectionMatrixFOV(
            cams.wrist.fov_deg, width / height, 0.01, 2.5
        )
        self._cache: dict[str, tuple[tuple, tuple[np.ndarray, np.ndarray]]] = {}

    def _key(self) -> tuple:
        sc = self.scene
        c = sc.client
        poses = tuple(
            tuple(round(v, 5) for v in c.getBasePositionAndOrientation(o.body)[0])
            + tuple(round(v, 5) for v in c.getBasePositionAndOrientation(o.body)[1])
            for o in sc.objects.values()
        )
        joints = tuple(round(sc.joint_position(pid), 4) for pid in sorted(sc.pieces))
        arm = tuple(round(float(v), 4) for v in sc.arm.q()) + tuple(
            round(v, 4) for v in sc.arm.finger_q()
        )
        return (poses, joints, arm)

    def wrist_view(self) -> list[float]:
        arm = self.scene.arm
        pos, quat = arm.link_pose(arm.camera_link)
        m = np.asarray(p.getMatrixFromQuaternion(quat)).reshape(3, 3)
        fwd, up = m[:, 2], -m[:, 1]
        eye = pos
        return list(
            self.scene.client.computeViewMatrix(eye.tolist(), (eye + fwd).tolist(), up.tolist())
        )

    def render(self, camera: str = "overview") -> tuple[np.ndarray, np.ndarray]:
        """``(rgb (H, W, 3) uint8, segmentation (H, W) int32 body ids, -1 background)``."""
        if camera not in CAMERAS:
            raise ValueError(f"unknown camera {camera!r} (known: {', '.join(CAMERAS)})")
        key = self._key()
        hit = self._cache.get(camera)
        if hit is not None and hit[0] == key:
            return hit[1]
        c = self.scene.client
        if camera == "overview":
            view, proj = self.overview_view, self.overview_proj
        else:
            view, proj = self.wrist_view(), self.wrist_proj
        _, _, rgba, _, seg = c.getCameraImage(
            self.width,
            self.height,
            view,
            proj,
            renderer=p.ER_TINY_RENDERER,
            lightDirection=[0.4, -0.3, 1.0],
            lightAmbientCoeff=0.6,
            lightDiffuseCoeff=0.5,
            lightSpecularCoeff=0.05,
            shadow=0,
        )
        rgb, segm = self.frame_arrays(rgba, seg)
        self._cache[camera] = (key, (rgb, segm))
        return rgb, segm

    def instance_map(self, seg: np.ndarray) -> np.ndarray:
        lut = self.scene.body_lut
        safe = np.where((seg >= 0) & (seg < len(lut)), seg, len(lut) - 1)
        return lut[safe]

    def visible(self, instance: str, camera: str = "overview") -> bool:
        _, seg = self.render(camera)
        return self.pixels_of(seg, instance) >= self.min_pixels

    def detections(
        self,
        rgb: np.ndarray,
        seg: np.ndarray,
        is_open: dict[str, bool],
        held: str | None,
    ) -> list[Detection]:
        sc = self.scene

        def describe(iid: str, mask: np.ndarray) -> tuple[str, dict[str, bool]]:
            attrs: dict[str, bool] = {colour_name(np.median(rgb[mask], axis=0)): True}
            if iid in sc.pieces and sc.pieces[iid].openable:
                attrs["open"] = bool(is_open.get(iid, False))
            if iid in sc.objects:
                attrs["held"] = held == iid
            return sc.types[iid], attrs

        return self.detect(seg, describe)


__all__ = ["CAMERAS", "TabletopCameras", "colour_name"]
