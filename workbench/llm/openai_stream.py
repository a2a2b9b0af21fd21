"""Reading a 2xx answer of the ``openai`` provider: server-sent events or one JSON body.

The reader does not trust the ``Content-Type``: when it says neither, the first bytes decide.
Events are decoded as they arrive (lines split across reads, ``\\r\\n`` endings, comments and
multi-line ``data`` fields), and each piece of text is handed to ``on_chunk`` at once.
:class:`Progress` records that text has been handed over, because from then on a failure is
an interruption and no longer something to retry.

Nothing a server sends is buffered without a bound: a body past :attr:`CallBounds.max_bytes`
(counted as it arrives, streamed or not) or still arriving at :attr:`CallBounds.deadline` ends
the read with a one-line error, and leaving the response unread closes its connection. Bodies
are asked for uncompressed, and a compressed one is refused, so that the bytes counted are the
bytes held.
"""

from __future__ import annotations

import json
import threading
import time
from dataclasses import dataclass
from typing import Any

import httpx

from workbench.core.errors import LLMError
from workbench.llm.openai_cancel import check_cancel
from workbench.llm.openai_errors import EndpointErrors
from workbench.llm.openai_wire import content_text, usage
from workbench.llm.protocol import ChunkCallback, Usage

MAX_RESPONSE_BYTES = 4 * 1024 * 1024
"""Bytes of one answer's body (events or JSON) read before the call fails."""


@dataclass(frozen=True)
class CallBounds:
    """What one call may cost: bytes of answer, and time from its start to its end."""

    max_bytes: int
    """Bytes of a response body read before it is refused."""
    total_timeout: float
    """Seconds the whole call may take, retries and streaming included (named in errors)."""
    deadline: float
    """The :func:`time.monotonic` time at which the call has taken ``total_timeout``."""

    @classmethod
    def starting_now(cls, max_bytes: int, total_timeout: float) -> CallBounds:
        return cls(max_bytes, total_timeout, time.monotonic() + total_timeout)

    def remaining(self) -> float:
        """Seconds left before the deadline (negative once it has passed)."""
        return self.deadline - time.monotonic()


class Progress:
    """What one attempt has done so far (decides whether a failure may be retried)."""

    __slots__ = ("forwarded",)

    def __init__(self) -> None:
        self.forwarded = False


class ResponseReader:
    """Reads one 2xx response: server-sent events or a single JSON body, whichever came."""

    def __init__(
        self,
        errors: EndpointErrors,
        on_chunk: ChunkCallback | None,
        cancel: threading.Event | None,
        progress: Progress,
        bounds: CallBounds,
    ) -> None:
        self._errors = errors
        self._bounds = bounds
        self._on_chunk = on_chunk
        self._cancel = cancel
        self._progress = progress
        self._parts: list[str] = []
        self._usage: Usage | None = None
        self._buffer = bytearray()
        self._data: list[bytes] = []
        self._event = b""
        self._done = False
        self._finished = False

    def read(self, response: httpx.Response) -> tuple[str, Usage | None]:
        ctype = response.headers.get("content-type", "").lower()
        encoding = response.headers.get("content-encoding", "identity").strip().lower()
        if encoding not in ("", "identity"):
            raise self._errors.malformed(f"compressed body ({encoding}) although none was asked")
        mode = "sse" if "event-stream" in ctype else "json" if "json" in ctype else ""
        body = bytearray()
        bounds = self._bounds
        received = 0
        for raw in response.iter_raw():
            received += len(raw)
            if received > bounds.max_bytes:
                raise self._errors.too_large(bounds.max_bytes)
            if bounds.remaining() <= 0:
                raise self._errors.too_slow(bounds.total_timeout)
            if not self._done:
                check_cancel(self._cancel)
            if not mode:
                head = raw.lstrip()
                if not head:
                    continue
                mode = "json" if head[:1] in (b"{", b"[") else "sse"
            if mode == "json":
                body += raw
            else:
                self._feed(raw)
        if mode == "json":
            return self._read_json(bytes(body))
        return self._finish()

    # --- a plain JSON answer

    def _read_json(self, body: bytes) -> tuple[str, Usage | None]:
        try:
            data = json.loads(body)
        except ValueError:
            raise self._errors.malformed("body is not JSON") from None
        if not isinstance(data, dict):
            raise self._errors.malformed("expected a JSON object")
        if "error" in data and not data.get("choices"):
            raise self._server_error(data)
        choices = data.get("choices")
        if not isinstance(choices, list) or not choices or not isinstance(choices[0], dict):
            raise self._errors.malformed("no choices")
        message = choices[0].get("message")
        if not isinstance(message, dict):
            raise self._errors.malformed("choice without a message")
        text = content_text(message.get("content"))
        if text is None:
            raise self._errors.malformed("message content is not text")
        if text:
            self._forward(text)
        return text, usage(data.get("usage"))

    # --- server-sent events

    def _feed(self, raw: bytes) -> None:
        buf = self._buffer
        buf += raw
        start = 0
        while True:
            end = buf.find(b"\n", start)
            if end < 0:
                break
            line = bytes(buf[start:end])
            start = end + 1
            self._line(line[:-1] if line.endswith(b"\r") else line)
        if start:
            del buf[:start]

    def _line(self, line: bytes) -> None:
        if self._done:
            return
        if not line:
            if self._data:
                self._dispatch(b"\n".join(self._data))
            self._event = b""
            return
        if line.startswith(b":"):
            return
        field, _, value = line.partition(b":")
        if value.startswith(b" "):
            value = value[1:]
        if field == b"event":
            self._event = value
        elif field == b"data":
            self._data.append(value)
            if len(self._data) == 1 and (value == b"[DONE]" or value.endswith(b"}")):
                # The usual one-line event: hand it over now rather than at the blank line.
                try:
                    obj = None if value == b"[DONE]" else json.loads(value)
                except ValueError:
                    return
                self._data.clear()
                self._handle(obj)

    def _dispatch(self, data: bytes) -> None:
        self._data.clear()
        if data.strip() == b"[DONE]":
            self._handle(None)
            return
        try:
            obj = json.loads(data)
        except ValueError:
            raise self._errors.malformed("an event is not JSON") from None
        self._handle(obj)

    def _handle(self, obj: Any) -> None:
        if obj is None:
            self._done = True
            return
        if not isinstance(obj, dict):
            raise self._errors.malformed("an event is not a JSON object")
        if "error" in obj or self._event == b"error":
            raise self._server_error(obj)
        choices = obj.get("choices") or []
        if not isinstance(choices, list):
            raise self._errors.malformed("choices is not a list")
        for choice in choices:
            if not isinstance(choice, dict) or choice.get("index", 0) != 0:
                continue
            delta = choice.get("delta")
            if isinstance(delta, dict):
                content = delta.get("content")
                if isinstance(content, str) and content:
                    self._forward(content)
            if choice.get("finish_reason"):
                self._finished = True
        reported = usage(obj.get("usage"))
        if reported is not None:
            self._usage = reported

    def _finish(self) -> tuple[str, Usage | None]:
        if self._buffer and not self._done:
            self._line(bytes(self._buffer).rstrip(b"\r"))
        if self._data and not self._done:
            self._dispatch(b"\n".join(self._data))
        if not (self._done or self._finished):
            if self._progress.forwarded:
                raise LLMError("stream interrupted: the stream ended before [DONE]")
            raise self._errors.malformed("the stream ended without any answer")
        return "".join(self._parts), self._usage

    # --- both

    def _forward(self, text: str) -> None:
        check_cancel(self._cancel)
        self._parts.append(text)
        self._progress.forwarded = True
        if self._on_chunk is not None:
            self._on_chunk(text)

    def _server_error(self, obj: Any) -> LLMError:
        return self._errors.event_error(obj, self._progress.forwarded)
