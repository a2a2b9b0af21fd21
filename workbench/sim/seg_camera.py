"""What the kitchen's and the tabletop's cameras share: detections from a segmentation buffer.

A camera renders one scene at a fixed resolution with pybullet's CPU renderer. Its detections
are the instances with at least ``min_pixels`` visible pixels in a frame (every body of an
instance counts as that instance, through the scene's ``body_lut`` and ``instance_ids``), with
their bounding box, pixel count, and the type and attributes the camera reads off them.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from workbench.core.types import Detection

Describe = Callable[[str, np.ndarray], tuple[str, dict[str, bool]]]
"""``(instance, its pixel mask) -> (type, visible attributes)``."""


class SegCamera:
    """A camera over one scene at a fixed resolution, with detections from its pixels."""

    def __init__(
        self, scene: Any, width: int, height: int, min_pixels: int | None, per_qvga: int
    ) -> None:
        """``min_pixels`` defaults to ``per_qvga`` pixels of a 320x240 frame, scaled by area."""
        self.scene = scene
        self.width = width
        self.height = height
        self.min_pixels = (
            min_pixels
            if min_pixels is not None
            else max(4, round(per_qvga * width * height / (320 * 240)))
        )

    def frame_arrays(self, rgba: Any, seg: Any) -> tuple[np.ndarray, np.ndarray]:
        """pybullet's full-frame buffers as ``(rgb (H, W, 3) uint8, segmentation (H, W) int32)``."""
        rgb = np.ascontiguousarray(
            np.asarray(rgba, dtype=np.uint8).reshape(self.height, self.width, 4)[:, :, :3]
        )
        segm = np.asarray(seg, dtype=np.int32).reshape(self.height, self.width)
        return rgb, segm

    def instance_map(self, seg: np.ndarray) -> np.ndarray:
        """Per pixel, the index into ``scene.instance_ids`` (``-1`` for none)."""
        raise NotImplementedError

    def pixels_of(self, seg: np.ndarray, instance: str) -> int:
        idx = self.scene.instance_ids.index(instance)
        return int(np.count_nonzero(self.instance_map(seg) == idx))

    def detect(self, seg: np.ndarray, describe: Describe) -> list[Detection]:
        """The detections of a frame, most pixels first."""
        ids = self.scene.instance_ids
        inst = self.instance_map(seg)
        counts = np.bincount(inst[inst >= 0].ravel(), minlength=len(ids))
        out = []
        for k in np.nonzero(counts >= self.min_pixels)[0]:
            iid = ids[int(k)]
            mask = inst == k
            ys, xs = np.nonzero(mask)
            bbox = (int(xs.min()), int(ys.min()), int(xs.max()) + 1, int(ys.max()) + 1)
            typ, attrs = describe(iid, mask)
            out.append(
                Detection(
                    type=typ, instance=iid, bbox=bbox, pixels=int(counts[k]), attributes=attrs
                )
            )
        out.sort(key=lambda d: (-d.pixels, d.instance))
        return out


__all__ = ["Describe", "SegCamera"]
