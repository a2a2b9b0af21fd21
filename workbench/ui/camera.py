"""The Camera panel: the latest egocentric frame with its detections drawn on it."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import cv2
import numpy as np

from workbench.core.types import Detection
from workbench.ui.text import escape

DISPLAY_WIDTH = 640
"""Frames are scaled to this width before boxes and labels are drawn, so labels stay legible."""


def _colour(name: str) -> tuple[int, int, int]:
    h = sum((i + 1) * ord(c) for i, c in enumerate(name)) % 180
    hsv = np.uint8([[[h, 200, 255]]])
    r, g, b = cv2.cvtColor(hsv, cv2.COLOR_HSV2RGB)[0, 0]
    return int(r), int(g), int(b)


def draw_detections(
    rgb: np.ndarray,
    detections: list[Detection],
    width: int = DISPLAY_WIDTH,
    highlight: str | None = None,
) -> np.ndarray:
    """A copy of ``rgb`` scaled to ``width`` with a labelled box per detection."""
    h, w = rgb.shape[:2]
    scale = width / w if w else 1.0
    img = cv2.resize(rgb, (width, max(1, round(h * scale))), interpolation=cv2.INTER_LINEAR)
    img = np.ascontiguousarray(img)
    font = cv2.FONT_HERSHEY_SIMPLEX
    for d in sorted(detections, key=lambda d: -d.pixels):
        x0, y0, x1, y1 = (round(v * scale) for v in d.bbox)
        colour = (255, 220, 0) if highlight and d.instance == highlight else _colour(d.type)
        thick = 3 if highlight and d.instance == highlight else 2
        cv2.rectangle(img, (x0, y0), (max(x0, x1 - 1), max(y0, y1 - 1)), colour, thick)
        flags = [k for k, v in d.attributes.items() if v]
        label = d.type + (f" ({', '.join(flags)})" if flags else "")
        (tw, th), base = cv2.getTextSize(label, font, 0.45, 1)
        ty = y0 - 4 if y0 - th - 6 > 0 else y0 + th + 4
        cv2.rectangle(img, (x0, ty - th - 3), (x0 + tw + 4, ty + base - 1), colour, -1)
        cv2.putText(img, label, (x0 + 2, ty - 1), font, 0.45, (0, 0, 0), 1, cv2.LINE_AA)
    return img


def thumbnail(
    rgb: np.ndarray, detections: list[Detection], width: int = 400, canvas: int = 640
) -> np.ndarray:
    """The frame with its boxes at ``width``, centred on a white strip ``canvas`` wide, so that it
    shows at thumbnail size in a panel that stretches images to its full width."""
    img = draw_detections(rgb, detections, width=width)
    h, w = img.shape[:2]
    out = np.full((h, max(canvas, w), 3), 255, np.uint8)
    x0 = (out.shape[1] - w) // 2
    out[:, x0 : x0 + w] = img
    return out


def load_frame(session_dir: Path | None, frame_path: str | None) -> np.ndarray | None:
    """Read a session's JPEG frame as RGB (``None`` when it is missing)."""
    if session_dir is None or not frame_path:
        return None
    path = Path(session_dir) / frame_path
    if not path.is_file():
        return None
    bgr = cv2.imread(str(path), cv2.IMREAD_COLOR)
    return None if bgr is None else cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)


def caption(detections: list[Detection], step: str) -> str:
    seen = ", ".join(sorted({d.type for d in detections})) or "nothing recognisable"
    return f"{escape(step)} · sees: {escape(seen)}"


class CameraPanel:
    """Shows the newest frame; everything arrives from the app's render thread."""

    def __init__(self, gui: Any) -> None:
        blank = np.full((240, 320, 3), 235, np.uint8)
        self.image = gui.add_image(blank, label=None, format="jpeg", jpeg_quality=85)
        self.caption = gui.add_markdown("_no frame yet_")
        self.frames_shown = 0
        self.wrist = gui.add_image(blank, label="Wrist camera", format="jpeg", jpeg_quality=80)
        self.wrist.visible = False
        self.wrist_shown = 0

    def show(
        self,
        rgb: np.ndarray | None,
        detections: list[Detection],
        step: str,
        highlight: str | None = None,
    ) -> None:
        if rgb is None:
            return
        self.image.image = draw_detections(rgb, detections, highlight=highlight)
        self.caption.content = caption(detections, step)
        self.frames_shown += 1

    def show_wrist(self, rgb: np.ndarray | None) -> None:
        """The wrist camera's frame beside the overview (worlds with a wrist camera only)."""
        if rgb is None:
            return
        self.wrist.image = cv2.resize(rgb, (DISPLAY_WIDTH // 2, DISPLAY_WIDTH * 3 // 8))
        if not self.wrist.visible:
            self.wrist.visible = True
        self.wrist_shown += 1
