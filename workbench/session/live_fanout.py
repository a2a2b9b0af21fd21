"""A live session's fan-out: every item goes to every subscriber, and the status they all see.

The runner thread publishes each episode event and each session item (:mod:`.live_items`)
here; the browser app and tests subscribe. The status and its one-line detail live here too,
because a change of status is itself an item (:class:`StatusChanged`), published once per
change whichever thread made it: a command sets it when it is queued, the runner thread as
the episode moves on.
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable
from typing import Any

from workbench.session.live_items import Status, StatusChanged
from workbench.session.subscribers import Subscriber, Subscribers

logger = logging.getLogger(__name__)


class Fanout:
    """The subscribers of one live session and its current status.

    Args:
        lock: The session's lock; the command methods hold it while they check the status and
            queue a command, so a status change cannot slip in between.
    """

    def __init__(self, lock: threading.RLock) -> None:
        self._lock = lock
        self._subscribers = Subscribers(lock)
        self._status = Status.IDLE
        self._detail = "starting"

    def subscribe(self, fn: Subscriber) -> Callable[[], None]:
        """Call ``fn(item)`` for every published item; returns the function that stops it."""
        return self._subscribers.add(fn)

    def publish(self, item: Any) -> None:
        """Hand ``item`` to every subscriber in turn; one that raises is logged and skipped."""
        for fn in self._subscribers.snapshot():
            try:
                fn(item)
            except Exception:  # noqa: BLE001 - a broken subscriber must not stop the runner
                logger.exception("live session subscriber failed")

    @property
    def status(self) -> Status:
        return self._status

    @property
    def detail(self) -> str:
        return self._detail

    def set_status(self, status: Status, detail: str = "") -> None:
        """Change the status and publish :class:`StatusChanged`, unless nothing changed."""
        with self._lock:
            if status == self._status and detail == self._detail:
                return
            self._status = status
            self._detail = detail
        self.publish(StatusChanged(status, detail))
