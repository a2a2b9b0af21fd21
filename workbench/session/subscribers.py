"""A thread-safe list of subscribers, shared by the session log and the live session's fan-out."""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any

Subscriber = Callable[[Any], None]


class Subscribers:
    """Who to hand items to; ``lock`` guards the list (the owner's lock, so its own updates and
    a subscription cannot interleave)."""

    def __init__(self, lock: threading.Lock | threading.RLock) -> None:
        self._lock = lock
        self._fns: list[Subscriber] = []

    def add(self, fn: Subscriber) -> Callable[[], None]:
        """Subscribe ``fn``; returns the function that unsubscribes it."""
        with self._lock:
            self._fns.append(fn)

        def remove() -> None:
            with self._lock:
                if fn in self._fns:
                    self._fns.remove(fn)

        return remove

    def snapshot(self) -> list[Subscriber]:
        """The subscribers now, to call outside the lock (the caller may hold it already)."""
        with self._lock:
            return list(self._fns)

    def __bool__(self) -> bool:
        return bool(self._fns)


__all__ = ["Subscriber", "Subscribers"]
