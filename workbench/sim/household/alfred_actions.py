"""A walk counted in ALFRED's low-level actions: 0.25 m moves, 90° turns, 15° looks.

ALFRED's agent moves on a 0.25 m grid and turns in quarter turns; its camera tilts in 15° steps
(horizon 30° below level is where it starts). The household's agent walks a continuous path, so
its path is counted as ALFRED's agent would take it: the metres walked in 0.25 m moves, each change
of heading in quarter turns (to the nearest), and each change of the camera's tilt towards the
target in 15° steps. Every interaction is one more action. The total is an episode's
``path_length``, comparable with a record's ``expert_path_length`` (PLWSR, PLWGC).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

MOVE = 0.25
"""ALFRED's MoveAhead (metres)."""
TURN = math.pi / 2
"""ALFRED's RotateLeft / RotateRight."""
LOOK = 15.0
"""ALFRED's LookUp / LookDown (degrees)."""
START_HORIZON = 30
"""The camera's tilt below level at the start of an ALFRED episode (degrees)."""


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def turns(a: float, b: float) -> int:
    """Quarter turns from heading ``a`` to ``b`` (radians), to the nearest."""
    return int(round(abs(_wrap(b - a)) / TURN))


def horizon_to(eye: Sequence[float], target: Sequence[float]) -> int:
    """The camera tilt below level (degrees, a multiple of 15 in ALFRED's range) that looks
    from ``eye`` at ``target``."""
    dist = math.hypot(target[0] - eye[0], target[1] - eye[1])
    down = math.degrees(math.atan2(eye[2] - target[2], max(dist, 1e-6)))
    return int(min(60, max(-30, LOOK * round(down / LOOK))))


def walk_actions(
    start: Sequence[float],
    waypoints: Sequence[np.ndarray],
    target: Sequence[float],
    horizon: int,
    camera_height: float,
) -> tuple[int, int]:
    """ALFRED actions of walking from ``start`` ``(x, y, yaw)`` through ``waypoints`` and
    looking at ``target`` ``(x, y, z)``: ``(actions, the camera's tilt afterwards)``."""
    x, y, yaw = start
    metres, quarter = 0.0, 0
    heading = yaw
    prev = np.array([x, y], dtype=float)
    for wp in waypoints:
        seg = np.asarray(wp, dtype=float) - prev
        length = float(np.linalg.norm(seg))
        if length < 1e-6:
            continue
        h = math.atan2(seg[1], seg[0])
        quarter += turns(heading, h)
        heading = h
        metres += length
        prev = np.asarray(wp, dtype=float)
    face = math.atan2(target[1] - prev[1], target[0] - prev[0])
    quarter += turns(heading, face)
    tilt = horizon_to((prev[0], prev[1], camera_height), target)
    looks = abs(tilt - horizon) // int(LOOK)
    return int(math.ceil(metres / MOVE - 1e-6)) + quarter + int(looks), tilt


__all__ = ["LOOK", "MOVE", "START_HORIZON", "TURN", "horizon_to", "turns", "walk_actions"]
