"""Motion frames at 30 Hz of the episode clock, as both scenes' movers report them.

A mover advances one scene in time for one execution; whenever the episode clock crosses the
next 1/30 s boundary (or when asked to), it hands a :class:`~workbench.core.world.MotionFrame`
of the scene to the execution's ``on_motion`` callback. What a frame holds is the scene's own
business (:meth:`FrameEmitter.frame`).
"""

from __future__ import annotations

import math
from typing import Any

from workbench.core.world import MotionCallback, MotionFrame

FRAME_DT = 1.0 / 30.0


class FrameEmitter:
    """Moves one scene forward in time for one execution and reports motion frames."""

    def __init__(
        self,
        scene: Any,
        state: Any,
        on_motion: MotionCallback | None,
        target: str | None,
    ) -> None:
        self.scene = scene
        self.state = state
        """The logical state; its ``clock`` (s) is the episode clock."""
        self.on_motion = on_motion
        self.target = target
        self._next = -math.inf

    def frame(self) -> MotionFrame:
        """The poses of everything that moves, now."""
        raise NotImplementedError

    def emit(self, force: bool = False) -> None:
        """Report a frame when the clock crosses the next 1/30 s boundary (or when forced)."""
        if self.on_motion is None:
            return
        clock = self.state.clock
        if not force and clock < self._next - 1e-9:
            return
        self._next = (math.floor(clock / FRAME_DT + 1e-9) + 1) * FRAME_DT
        self.on_motion(self.frame())


__all__ = ["FRAME_DT", "FrameEmitter"]
