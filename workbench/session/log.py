"""The session's event log: append-only ``events.jsonl`` (flushed per event), frames as JPEG,
and live subscribers (the browser) fed from the same stream."""

from __future__ import annotations

import contextlib
import secrets
import threading
import time
from collections.abc import Callable
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from workbench.core.errors import ConfigError
from workbench.core.events import LIVE_ONLY, Event
from workbench.core.paths import working_dir
from workbench.core.types import Observation
from workbench.session.subscribers import Subscriber, Subscribers


def new_session_id() -> str:
    return datetime.now(UTC).strftime("%Y%m%d-%H%M%S-") + secrets.token_hex(3)


SESSIONS_DIR_ENV = "WORKBENCH_SESSIONS_DIR"
"""Overrides :func:`default_sessions_root`."""


def default_sessions_root() -> Path:
    """``$WORKBENCH_SESSIONS_DIR``, else ``sessions/`` in the current directory."""
    return working_dir(SESSIONS_DIR_ENV, "sessions")


def check_new_session_dir(directory: str | Path) -> Path:
    """``directory``, where a new session may be written: a folder that is missing or empty.

    Raises:
        ConfigError: ``directory`` is a file, or a folder that holds anything (a session there
            would get a second episode appended to its events).
    """
    target = Path(directory).expanduser()
    if target.exists() and not target.is_dir():
        raise ConfigError(f"{target} is a file; give a new or empty folder for the session")
    if target.is_dir():
        held = sorted(p.name for p in target.iterdir())
        if held:
            what = "a session" if "events.jsonl" in held else ", ".join(held[:3])
            raise ConfigError(
                f"{target} is not empty (it holds {what}); give a new or empty folder for the session"
            )
    return target


class _PersistedOnly:
    """A subscriber that is not handed the live-only events."""

    def __init__(self, fn: Subscriber) -> None:
        self.fn = fn

    def __call__(self, event: Event) -> None:
        if event.kind not in LIVE_ONLY:
            self.fn(event)


class SessionLog:
    """Writes one session's events and frames; thread-safe; never loses a written event.

    Each persisted event is one JSON line, written and flushed before :meth:`emit` returns, so a
    crash or a closed browser loses nothing that was already logged.
    """

    def __init__(self, directory: Path, session_id: str | None = None) -> None:
        self.directory = Path(directory)
        self.session_id = session_id or self.directory.name
        (self.directory / "frames").mkdir(parents=True, exist_ok=True)
        self._lock = threading.Lock()
        self._file = open(self.directory / "events.jsonl", "a", encoding="utf-8")  # noqa: SIM115
        self._seq = 0
        self._t0 = time.time()
        self._subscribers = Subscribers(self._lock)
        self._frame_no = 0
        self.events: list[Any] = []
        """The persisted events of this session, in order (kept in memory for exports)."""

    @property
    def has_subscribers(self) -> bool:
        return bool(self._subscribers)

    @property
    def wants_live(self) -> bool:
        """Whether a subscriber takes the live-only events (motion frames, streamed LLM text):
        the world reports motion frames only while one does."""
        return any(not isinstance(fn, _PersistedOnly) for fn in self._subscribers.snapshot())

    def subscribe(self, fn: Subscriber, live: bool = True) -> Callable[[], None]:
        """Hand ``fn`` every event from now on; with ``live=False`` only the persisted ones (a
        console printing progress has no use for motion frames, which then go uncomputed)."""
        return self._subscribers.add(fn if live else _PersistedOnly(fn))

    def emit(self, event: Event) -> Event:
        with self._lock:
            self._seq += 1
            event.seq = self._seq
            event.t = round(time.time(), 4)
            if event.kind not in LIVE_ONLY:
                if not self._file.closed:
                    self._file.write(event.model_dump_json() + "\n")
                    self._file.flush()
                self.events.append(event)
        for fn in self._subscribers.snapshot():
            with contextlib.suppress(Exception):  # a broken subscriber must not stop the run
                fn(event)
        return event

    def save_frame(self, obs: Observation, encode: Callable[[Any], bytes]) -> str:
        """Write the frame as JPEG; returns its path relative to the session directory."""
        with self._lock:
            self._frame_no += 1
            rel = f"frames/{self._frame_no:04d}.jpg"
        (self.directory / rel).write_bytes(encode(obs.rgb))
        return rel

    def close(self) -> None:
        with self._lock:
            if not self._file.closed:
                self._file.close()
