"""Cancellation for the ``openai`` provider, including while a read blocks on a silent socket.

``cancel`` is checked between chunks and before each attempt with :func:`check_cancel`. That
alone would not stop a read from a server that has gone quiet, so :class:`CancelWatcher` shuts
such a request's connection down when its ``cancel`` is set, or when the call's deadline (its
``total_timeout``) passes; the blocked read then fails and the caller raises
:class:`~workbench.core.errors.CancelledError`, or the deadline's error.
"""

from __future__ import annotations

import socket
import threading
import time
from collections.abc import Callable, Mapping
from contextlib import suppress
from typing import Any

from workbench.core.errors import CancelledError

WATCH_POLL_S = 0.02
"""How often the watcher looks at the cancel events of the requests in flight."""

WATCH_IDLE_EXIT_S = 5.0
"""How long the watcher's thread waits without a request before it exits."""


def check_cancel(cancel: threading.Event | None) -> None:
    """Raise :class:`~workbench.core.errors.CancelledError` if ``cancel`` is set."""
    if cancel is not None and cancel.is_set():
        raise CancelledError("cancelled")


class Watch:
    """One request under watch: its cancel event, its deadline and the connections it uses."""

    __slots__ = ("cancel", "deadline", "streams", "stopped", "fired", "expired")

    def __init__(self, cancel: threading.Event | None, deadline: float | None) -> None:
        self.cancel = cancel
        self.deadline = deadline
        """A :func:`time.monotonic` time after which the connection is shut down."""
        self.streams: list[Any] = []
        self.stopped = False
        self.fired = False
        self.expired = False
        """The connection was shut down because the deadline passed."""

    def due(self, now: float) -> bool:
        if self.cancel is not None and self.cancel.is_set():
            return True
        if self.deadline is not None and now >= self.deadline:
            self.expired = True
            return True
        return False


class CancelWatcher:
    """Shuts a request's connection down when its ``cancel`` is set or its deadline passes, so
    a blocked read returns.

    httpx reads from the socket in the caller's thread; a read on a silent server would only
    notice ``cancel`` when the next byte came. One long-lived thread per provider polls the
    cancel events and deadlines of the requests in flight (and sleeps when there are none) and
    shuts their sockets down, which makes the blocked read fail; the caller then raises
    CancelledError, or its deadline's error when :attr:`Watch.expired`. A thread per request
    would cost milliseconds of GIL hand-over on every call.
    """

    def __init__(self) -> None:
        self._cond = threading.Condition()
        self._watches: set[Watch] = set()
        self._thread: threading.Thread | None = None
        self._closed = False

    def start(self, cancel: threading.Event | None, deadline: float | None = None) -> Watch:
        watch = Watch(cancel, deadline)
        with self._cond:
            idle = not self._watches
            self._watches.add(watch)
            if self._thread is None and not self._closed:
                self._thread = threading.Thread(
                    target=self._run, name="llm-cancel-watcher", daemon=True
                )
                self._thread.start()
            elif idle:
                self._cond.notify()
        return watch

    def trace_for(self, watch: Watch) -> Callable[[str, Mapping[str, Any]], None]:
        """An httpcore ``trace`` hook that attaches each new connection to ``watch``."""

        def trace(event: str, info: Mapping[str, Any]) -> None:
            if event in ("connection.connect_tcp.complete", "connection.start_tls.complete"):
                self.attach(watch, info.get("return_value"))

        return trace

    def attach(self, watch: Watch, stream: Any) -> None:
        if stream is None:
            return
        with self._cond:
            if watch.stopped:
                return
            watch.streams.append(stream)
            if watch.fired:
                _shutdown(stream)

    def stop(self, watch: Watch) -> None:
        with self._cond:
            watch.stopped = True
            self._watches.discard(watch)

    def close(self) -> None:
        with self._cond:
            self._closed = True
            self._cond.notify()

    def _run(self) -> None:
        with self._cond:
            while not self._closed:
                if not self._watches:
                    # Idle: sleep until a request comes; after a while without one, exit.
                    if not self._cond.wait(WATCH_IDLE_EXIT_S) and not self._watches:
                        break
                    continue
                now = time.monotonic()
                for watch in self._watches:
                    if not watch.fired and watch.due(now):
                        watch.fired = True
                        for stream in watch.streams:
                            _shutdown(stream)
                self._cond.wait(WATCH_POLL_S)
            self._thread = None


def _shutdown(stream: Any) -> None:
    get = getattr(stream, "get_extra_info", None)
    sock = get("socket") if callable(get) else None
    if isinstance(sock, socket.socket):
        with suppress(OSError):
            sock.shutdown(socket.SHUT_RDWR)
