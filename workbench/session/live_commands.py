"""A live session's command side: the queue, what the two sides share, what is refused at once.

A command method of :class:`~workbench.session.live.LiveSession` runs on the caller's thread
(a browser callback, a test). It checks what can be checked at once with the functions here,
raising :class:`CommandRefused` with a one-line reason, and otherwise puts a :class:`Command`
on the queue of :class:`Controls` and returns. :class:`Controls` also holds the few flags
that the caller's thread sets and the runner thread reads (cancel, the reset generation, a
pending Plan or Pause, the speed), so neither side reaches into the other's objects.
"""

from __future__ import annotations

import math
import queue
import threading
from dataclasses import dataclass
from typing import Any

from workbench.session.live_items import (
    BASE_CHUNK_DELAY_S,
    BASE_MOTION_INTERVAL_S,
    BASE_STEP_DELAY_S,
    BUSY,
    ENDED,
    MAX_SPEED,
    MIN_SPEED,
    CommandRefused,
    Status,
)
from workbench.session.runner import ModelConfig

AFTER_PLAN = "after plan"
"""A Run queued behind a Plan (pressed while planning, or with a new instruction typed)."""


@dataclass(frozen=True)
class Command:
    """One command on its way to the runner thread."""

    name: str
    """Which ``_on_<name>`` handler of the runner thread carries it out."""
    arg: Any = None
    generation: int = 0
    """The reset generation it was queued in; a later Reset drops it."""

    @property
    def key(self) -> tuple[str, str, int]:
        """What makes two queued commands the same one."""
        return (self.name, repr(self.arg), self.generation)


class Controls:
    """The command queue and the flags the caller's thread and the runner thread share.

    Args:
        speed: The initial pace (1 = normal, :data:`MAX_SPEED` or more = no pauses).
    """

    def __init__(self, speed: float) -> None:
        self.queue: queue.Queue[Command] = queue.Queue()
        self.cancel = threading.Event()
        """Set by Pause, Reset and close, so an LLM call in flight stops at its next chunk."""
        self.generation = 0
        """Bumped by Reset: commands queued before it are dropped (except the reset itself)."""
        self.plan_pending = False
        """A Plan is queued and the runner thread has not taken it yet."""
        self.pause_requested = False
        """Pause was pressed; the runner thread clears it when it has paused."""
        self.closed = False
        self.speed = clamp_speed(speed)
        self._waiting: set[tuple[str, str, int]] = set()
        self._waiting_lock = threading.Lock()

    def put(self, name: str, arg: Any = None) -> bool:
        """Queue a command for the runner thread (refused once the session is shut down).

        A command equal to one still waiting in the queue (same name, argument and reset
        generation: a button pressed twice before the runner got to it) is dropped.

        Returns:
            Whether it was queued.
        """
        if self.closed:
            raise CommandRefused("the session is shut down")
        cmd = Command(name, arg, self.generation)
        with self._waiting_lock:
            if cmd.key in self._waiting:
                return False
            self._waiting.add(cmd.key)
        self.queue.put(cmd)
        return True

    def taken(self, cmd: Command) -> None:
        """The runner thread took ``cmd`` off the queue: an equal command may be queued again."""
        with self._waiting_lock:
            self._waiting.discard(cmd.key)

    def close(self) -> bool:
        """Refuse further commands and queue the last one; ``False`` when already closed."""
        if self.closed:
            return False
        self.closed = True
        self.cancel.set()
        self.queue.put(Command("close", generation=self.generation))
        return True

    def is_stale(self, cmd: Command) -> bool:
        """Queued before the latest Reset (a Reset itself is never stale)."""
        return cmd.generation < self.generation and cmd.name != "reset"

    # -- pace ------------------------------------------------------------------------------
    def chunk_delay(self) -> float:
        return 0.0 if self.speed >= MAX_SPEED else BASE_CHUNK_DELAY_S / self.speed

    def step_delay(self) -> float:
        return 0.0 if self.speed >= MAX_SPEED else BASE_STEP_DELAY_S / self.speed

    def motion_interval(self) -> float:
        return 0.0 if self.speed >= MAX_SPEED else BASE_MOTION_INTERVAL_S / self.speed


def clamp_speed(speed: Any) -> float:
    """``speed`` within the slider's range, [:data:`MIN_SPEED`, :data:`MAX_SPEED`].

    Raises:
        CommandRefused: it is not a finite number.
    """
    try:
        value = float(speed)
    except (TypeError, ValueError):
        raise CommandRefused(f"speed must be a number, not {speed!r}") from None
    if not math.isfinite(value):
        raise CommandRefused(f"speed must be a finite number, not {speed!r}")
    return min(MAX_SPEED, max(MIN_SPEED, value))


# -- checks made on the caller's thread ---------------------------------------------------------
def check_can_plan(status: Status, plan_pending: bool) -> None:
    if status in BUSY or plan_pending:
        raise CommandRefused(
            f"already {status.value}: wait for it to finish, or press Pause or Reset first"
        )


def check_can_execute(status: Status, plan_pending: bool, what: str) -> None:
    """Step or Run: there must be a planned, unfinished episode and nothing running."""
    if status in BUSY or plan_pending:
        raise CommandRefused(f"already {status.value}: press Pause first")
    if status in ENDED:
        raise CommandRefused(f"the episode has {status.value}: type an instruction and press Plan")
    if status == Status.IDLE:
        raise CommandRefused(f"nothing to {what.lower()} yet: type an instruction and press Plan")


def check_can_pause(status: Status, plan_pending: bool) -> None:
    if status not in BUSY and not plan_pending:
        raise CommandRefused(f"nothing is running (status: {status.value})")


def check_can_change(status: Status, plan_pending: bool, what: str) -> None:
    """The scene or the backend changes only while nothing is running."""
    if status in BUSY or plan_pending:
        raise CommandRefused(
            f"cannot change the {what} while {status.value}: press Pause or Reset first"
        )


def check_backend(model: ModelConfig) -> None:
    """What a backend needs before it is worth building on the runner thread."""
    if model.provider == "openai":
        missing = [
            n for n, v in (("base URL", model.base_url), ("model name", model.model)) if not v
        ]
        if missing:
            raise CommandRefused(f"the openai backend needs a {' and a '.join(missing)}")
