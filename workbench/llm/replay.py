"""The ``replay`` provider: every call answered from a recorded session's responses.

The mental model: a session's ``llm_request``/``llm_response`` events are a script. The n-th
call of an episode is answered by the recording's n-th call, but only if it is the *same*
request — the same purpose, the same template (by hash) and the same inputs. When anything
differs (a prompt was edited, a plan came out differently, the world answered otherwise), no
recorded answer fits, and the call fails with :class:`ReplayDivergence`, which names the call
and what differs. A call that failed in the recording fails again with the recorded reason.

The recorded text is streamed through ``on_chunk`` a few words at a time, like a live model;
usage is the recorded usage (so a replayed session counts the tokens the original spent), and
the cost of a replay is zero. Images are not compared: the recording keeps frame paths, not
frames, and a different frame that leads to different steps shows up in the steps themselves.

The provider keeps its place in the script; :meth:`ReplayModel.begin_episode` (called by the
episode runner) rewinds it, so one instance can replay the same session again and again.
"""

from __future__ import annotations

import json
import re
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from workbench.core.errors import CancelledError, ConfigError, LLMError
from workbench.core.events import LLMFailed, LLMRequest, LLMResponse, SessionStarted, parse_event
from workbench.llm.protocol import ChatModel, ChatRequest, ChunkCallback, Completion, Usage

_CHUNK = re.compile(r"\S+\s*|\s+")
_WORDS_PER_CHUNK = 3
_EXCERPT = 40


@dataclass(frozen=True)
class RecordedCall:
    """One call as a session recorded it: the request's identity and how it ended."""

    number: int
    """The call's 1-based number in its episode (the event's ``call_id``)."""
    purpose: str
    template: str
    template_hash: str
    inputs: dict[str, Any]
    model: str
    """``provider/model`` that was asked."""
    response: LLMResponse | None = None
    """The answer; ``None`` when the call failed (``error``) or the recording stops before it."""
    error: str | None = None
    """The recorded failure, when the call failed."""


@dataclass(frozen=True)
class Recording:
    """What :func:`load_recording` read from a session."""

    source: Path
    session_id: str
    model: str
    """The model the session was recorded with (``provider/model``), ``""`` when unknown."""
    calls: list[RecordedCall]


class ReplayDivergence(LLMError):
    """A call the recording has no answer for: the run no longer follows the recording.

    ``str(e)`` is one line naming the call's number, purpose and template and what differs.
    """

    def __init__(self, number: int, purpose: str, template: str, what: str) -> None:
        super().__init__(
            f"replay diverged at call {number} ({purpose}, template '{template}'): {what}"
        )
        self.number = number
        self.purpose = purpose
        self.template = template
        self.what = what


def _session_file(path: Path) -> Path:
    if path.is_dir():
        for name in ("session.json", "events.jsonl"):
            if (path / name).is_file():
                return path / name
        raise ConfigError(f"{path} is not a session: it has neither session.json nor events.jsonl")
    if path.is_file():
        return path
    raise ConfigError(f"no session at {path}")


def _read_events(file: Path) -> list[Any]:
    try:
        text = file.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise ConfigError(f"cannot read session {file}: {e.__class__.__name__}") from None
    if file.suffix == ".jsonl":
        lines = text.splitlines()
        events = []
        for i, line in enumerate(lines):
            if not line.strip():
                continue
            try:
                events.append(parse_event(line))
            except (ValidationError, ValueError):
                if i == len(lines) - 1:  # a torn last line: the session crashed mid-write
                    break
                raise ConfigError(f"{file}: line {i + 1} is not a valid event") from None
        return events
    try:
        data = json.loads(text)
    except ValueError:
        raise ConfigError(f"{file} is not JSON") from None
    if not isinstance(data, dict) or not isinstance(data.get("events"), list):
        raise ConfigError(f"{file} is not a session export (no 'events' list)")
    try:
        return [parse_event(e) for e in data["events"]]
    except (ValidationError, ValueError, TypeError):
        raise ConfigError(f"{file}: an event does not validate") from None


def load_recording(session: str | Path) -> Recording:
    """Read the calls of a recorded session (its directory, ``session.json`` or ``events.jsonl``).

    Raises:
        ConfigError: no such session, or a file that is not one.
    """
    source = Path(session).expanduser()
    file = _session_file(source)
    events = _read_events(file)
    requests: dict[int, LLMRequest] = {}
    answers: dict[int, LLMResponse] = {}
    failures: dict[int, str] = {}
    session_id = source.name if source.is_dir() else file.parent.name
    model = ""
    for e in events:
        if isinstance(e, SessionStarted):
            session_id = e.session_id
            cfg = e.config.get("model")
            if isinstance(cfg, dict) and cfg.get("provider"):
                model = f"{cfg['provider']}/{cfg.get('model') or ''}".rstrip("/")
                if cfg["provider"] == "replay" and cfg.get("model"):
                    model = str(cfg["model"])
        elif isinstance(e, LLMRequest):
            requests.setdefault(e.call_id, e)
        elif isinstance(e, LLMResponse):
            answers.setdefault(e.call_id, e)
        elif isinstance(e, LLMFailed):
            failures.setdefault(e.call_id, e.error)
    calls = [
        RecordedCall(
            number=n,
            purpose=r.purpose,
            template=r.template,
            template_hash=r.template_hash,
            inputs=r.inputs,
            model=r.model,
            response=answers.get(n),
            error=failures.get(n) if n not in answers else None,
        )
        for n, r in sorted(requests.items())
    ]
    if not model and calls:
        model = calls[0].model
    return Recording(source=source.resolve(), session_id=session_id, model=model, calls=calls)


def _normalised(value: Any) -> Any:
    """``value`` as it reads back from a session file (tuples become lists, and so on)."""
    return json.loads(json.dumps(value, ensure_ascii=False, default=str))


def _excerpt(text: str, at: int) -> str:
    start = max(0, at - _EXCERPT // 2)
    piece = text[start : start + _EXCERPT]
    return ("…" if start else "") + piece + ("…" if start + _EXCERPT < len(text) else "")


def describe_input_difference(name: str, recorded: Any, now: Any) -> str:
    """One line saying how input ``name`` differs, with the text around the first difference."""
    old = recorded if isinstance(recorded, str) else json.dumps(recorded, ensure_ascii=False)
    new = now if isinstance(now, str) else json.dumps(now, ensure_ascii=False)
    at = next(
        (i for i, (a, b) in enumerate(zip(old, new, strict=False)) if a != b),
        min(len(old), len(new)),
    )
    return (
        f"input '{name}' differs at character {at + 1} "
        f"(recorded {_excerpt(old, at)!r}, now {_excerpt(new, at)!r})"
    )


def compare_call(recorded: RecordedCall, request: ChatRequest) -> str | None:
    """What makes ``request`` a different call from ``recorded``, or ``None`` when it is the same."""
    if request.purpose != recorded.purpose:
        return (
            f"the recording has a '{recorded.purpose}' call (template '{recorded.template}') here"
        )
    if request.template != recorded.template:
        return f"the recording used template '{recorded.template}' here"
    if request.template_hash != recorded.template_hash:
        return (
            f"the template changed (recorded hash {recorded.template_hash}, "
            f"now {request.template_hash})"
        )
    now = _normalised(request.inputs)
    old = recorded.inputs
    missing = sorted(set(old) - set(now))
    extra = sorted(set(now) - set(old))
    if missing or extra:
        parts = []
        if missing:
            parts.append(f"input(s) {', '.join(map(repr, missing))} no longer given")
        if extra:
            parts.append(f"new input(s) {', '.join(map(repr, extra))}")
        return "; ".join(parts)
    changed = [k for k in old if old[k] != now[k]]
    if changed:
        first = describe_input_difference(changed[0], old[changed[0]], now[changed[0]])
        others = f" (and {', '.join(map(repr, changed[1:]))})" if changed[1:] else ""
        return first + others
    return None


class ReplayModel(ChatModel):
    """Answers each call of an episode from a recorded session.

    Args:
        session: The recorded session: its directory, ``session.json`` or ``events.jsonl``.
        model: The model the session was recorded with, as ``provider/model``; only checked
            against the recording (it is read from the session when omitted).
        chunk_delay_s: Seconds to pause between streamed chunks (the browser uses it so that a
            replay can be watched).

    Raises:
        ConfigError: the session cannot be read, or ``model`` is not the one it recorded.
    """

    provider = "replay"

    def __init__(
        self, session: str | Path, model: str | None = None, chunk_delay_s: float = 0.0
    ) -> None:
        if not isinstance(session, str | Path) or not str(session).strip():
            raise ConfigError("replay needs a session (a session directory or its session.json)")
        if not isinstance(chunk_delay_s, int | float) or chunk_delay_s < 0:
            raise ConfigError(f"chunk_delay_s must be a number >= 0, not {chunk_delay_s!r}")
        self.recording = load_recording(session)
        recorded = self.recording.model or "unknown"
        if model and model != recorded:
            raise ConfigError(
                f"session {self.recording.session_id} was recorded with {recorded}, not {model}"
            )
        self.model = recorded
        self.chunk_delay_s = float(chunk_delay_s)
        self._lock = threading.Lock()
        self._next = 0
        self.divergence: ReplayDivergence | None = None
        """The first divergence of the current episode, if any."""

    def __repr__(self) -> str:
        return f"ReplayModel({str(self.recording.source)!r})"

    @property
    def calls_made(self) -> int:
        """How many calls of the current episode have been asked for so far."""
        return self._next

    def config(self) -> dict[str, Any]:
        return {
            "provider": self.provider,
            "model": self.model,
            "session": str(self.recording.source),
            "chunk_delay_s": self.chunk_delay_s,
        }

    def begin_episode(self) -> None:
        """Rewind to the recording's first call."""
        with self._lock:
            self._next = 0
            self.divergence = None

    def generate(
        self,
        request: ChatRequest,
        on_chunk: ChunkCallback | None = None,
        cancel: threading.Event | None = None,
    ) -> Completion:
        start = time.perf_counter()
        if cancel is not None and cancel.is_set():
            raise CancelledError("cancelled")
        with self._lock:
            index = self._next
            self._next += 1
            calls = self.recording.calls
            if index >= len(calls):
                what = f"the recording has only {len(calls)} call{'s' if len(calls) != 1 else ''}"
                raise self._diverged(index + 1, request, what)
            recorded = calls[index]
            what = compare_call(recorded, request)
            if what is not None:
                raise self._diverged(index + 1, request, what)
        answer = recorded.response
        if answer is None:
            if recorded.error is None:
                raise self._diverged(index + 1, request, "the recording ends before its answer")
            if recorded.error == "cancelled":
                raise CancelledError("cancelled")
            raise LLMError(recorded.error)
        self._stream(answer.text, on_chunk, cancel)
        model = answer.model or recorded.model
        return Completion(
            text=answer.text,
            usage=Usage(
                prompt_tokens=answer.prompt_tokens,
                completion_tokens=answer.completion_tokens,
                estimated=answer.tokens_estimated,
            ),
            latency_s=time.perf_counter() - start,
            model=model if model.startswith("replay/") else f"replay/{model}",
            cost_usd=None if answer.cost_usd is None else 0.0,
        )

    def _diverged(self, number: int, request: ChatRequest, what: str) -> ReplayDivergence:
        error = ReplayDivergence(number, request.purpose, request.template, what)
        if self.divergence is None:
            self.divergence = error
        return error

    def _stream(
        self, text: str, on_chunk: ChunkCallback | None, cancel: threading.Event | None
    ) -> None:
        if on_chunk is None or not text:
            return
        pieces = _CHUNK.findall(text)
        for i in range(0, len(pieces), _WORDS_PER_CHUNK):
            if cancel is not None and cancel.is_set():
                raise CancelledError("cancelled")
            if i and self.chunk_delay_s:
                if cancel is not None:
                    if cancel.wait(self.chunk_delay_s):
                        raise CancelledError("cancelled")
                else:
                    time.sleep(self.chunk_delay_s)
            on_chunk("".join(pieces[i : i + _WORDS_PER_CHUNK]))
