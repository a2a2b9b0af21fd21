"""The ``openai`` provider: any OpenAI-compatible ``POST {base_url}/chat/completions``.

It speaks the wire format that OpenAI, vLLM, llama.cpp's server, Ollama and LM Studio share:
messages in (a plain string when a message is text only, text and ``image_url`` content parts
when it carries a frame), server-sent events out. The mental model:

- one :meth:`OpenAIProvider.generate` call is one logical request; transient failures
  (connection refused or reset, 429, 5xx) are retried with exponential backoff and jitter,
  but only until the first text chunk has been handed to ``on_chunk`` — after that a broken
  stream is an error ("stream interrupted"), because the caller has already shown the text;
- a request that cannot succeed as configured (bad key, unknown model, wrong URL) is an
  :class:`~workbench.core.errors.LLMConfigError` at once, never retried;
- every error message is one line, names the host (never the full URL with credentials) and
  never contains the API key: server text is scrubbed of it and the exception chain is cut;
- ``cancel`` is honoured between chunks, while waiting for a concurrency slot, during backoff,
  and while blocked on a silent socket (a watcher shuts the connection down).

It is called from worker threads; one instance may serve several threads at once, bounded by
``max_concurrency`` (a semaphore per instance, for evaluations that fan out).
"""

from __future__ import annotations

import email.utils
import functools
import json
import logging
import os
import random
import re
import socket
import ssl
import threading
import time
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager, suppress
from datetime import UTC, datetime
from typing import Any

import httpx

from workbench.core.errors import CancelledError, LLMConfigError, LLMError
from workbench.llm.pricing import PriceSpec, cost_usd, price_table
from workbench.llm.protocol import (
    ChatModel,
    ChatRequest,
    ChunkCallback,
    Completion,
    ImagePart,
    Message,
    TextPart,
    Usage,
    estimate_tokens,
)

logger = logging.getLogger(__name__)

API_KEY_ENV_VARS: tuple[str, ...] = ("WORKBENCH_API_KEY", "OPENAI_API_KEY")
"""Where the key is read from when none is passed, in order."""

IMAGE_TOKEN_ESTIMATE = 85
"""Prompt tokens assumed per image when the server reports no usage (OpenAI's low-detail cost)."""

_MAX_ERROR_BODY = 64 * 1024
_MAX_MESSAGE_CHARS = 200
_WATCH_POLL_S = 0.02
_WATCH_IDLE_EXIT_S = 5.0
_CONTEXT_WORDING = re.compile(
    r"context[_ ]length|context (window|size)|maximum context|exceeds? the (available )?context"
    r"|exceed_context|too many tokens|prompt is too long|input is too long|reduce the length",
    re.IGNORECASE,
)
_BEARER = re.compile(r"(Bearer\s+)\S+", re.IGNORECASE)
_SK_TOKEN = re.compile(r"\bsk-[A-Za-z0-9_\-]{12,}")


class _Retryable(Exception):
    """An attempt failed in a way that another attempt may fix."""

    def __init__(self, reason: str, retry_after: float | None = None) -> None:
        super().__init__(reason)
        self.reason = reason
        self.retry_after = retry_after


class _Secrets(tuple):
    """Strings to scrub from anything said; never shown by ``repr``."""

    __slots__ = ()

    def __repr__(self) -> str:
        return "<redacted>"


class _Progress:
    """What one attempt has done so far (decides whether a failure may be retried)."""

    __slots__ = ("forwarded",)

    def __init__(self) -> None:
        self.forwarded = False


class OpenAIProvider(ChatModel):
    """A chat model behind an OpenAI-compatible HTTP endpoint.

    Args:
        base_url: The API root, e.g. ``http://127.0.0.1:8000/v1`` or ``https://api.openai.com/v1``.
        model: The model name sent to the server (and recorded as ``openai/<model>``).
        vision_model: The model for requests that carry a frame (``request.vision``); ``None``
            uses ``model`` for those too.
        temperature: Overrides every request's temperature when given.
        max_tokens: Overrides every request's ``max_tokens`` when given.
        stream: Ask for server-sent events (text reaches ``on_chunk`` as it is generated);
            ``False`` asks for one JSON answer.
        api_key: The bearer key; ``None`` reads ``WORKBENCH_API_KEY``, then ``OPENAI_API_KEY``.
            ``""`` sends none (local servers usually need none). The key is never written
            anywhere: not in errors, ``repr``, ``config()`` or logs.
        connect_timeout: Seconds to establish a connection.
        read_timeout: Seconds the server may stay silent (before the first byte or between
            chunks). A read timeout is not retried: the server is still busy with the request.
        max_retries: Retries after the first attempt for transient failures.
        backoff_base: First backoff delay in seconds; doubled per retry, with jitter.
        backoff_max: Cap on any backoff delay, including a server's ``Retry-After``.
        prices: Per-model USD per million input/output tokens on top of the defaults in
            :mod:`workbench.llm.pricing`; unknown models cost ``None``.
        max_concurrency: Requests this instance runs at once; more callers wait for a slot.
        transport: An httpx transport to use instead of the default (e.g. for a proxy setup).
    """

    provider = "openai"

    def __init__(
        self,
        base_url: str,
        model: str,
        vision_model: str | None = None,
        temperature: float | None = None,
        max_tokens: int | None = None,
        stream: bool = True,
        api_key: str | None = None,
        connect_timeout: float = 10.0,
        read_timeout: float = 120.0,
        max_retries: int = 4,
        backoff_base: float = 0.5,
        backoff_max: float = 20.0,
        prices: Mapping[str, PriceSpec] | None = None,
        max_concurrency: int = 4,
        transport: httpx.BaseTransport | None = None,
    ) -> None:
        if not isinstance(model, str) or not model.strip():
            raise LLMConfigError("the openai provider needs a model name")
        if vision_model is not None and (not isinstance(vision_model, str) or not vision_model):
            raise LLMConfigError("vision_model must be a non-empty model name")
        url = _parse_base_url(base_url)
        _check_positive("connect_timeout", connect_timeout)
        _check_positive("read_timeout", read_timeout)
        _check_non_negative("backoff_base", backoff_base)
        _check_non_negative("backoff_max", backoff_max)
        if not isinstance(max_retries, int) or max_retries < 0:
            raise LLMConfigError(f"max_retries must be an integer >= 0, not {max_retries!r}")
        if not isinstance(max_concurrency, int) or max_concurrency < 1:
            raise LLMConfigError(
                f"max_concurrency must be an integer >= 1, not {max_concurrency!r}"
            )
        if max_tokens is not None and (not isinstance(max_tokens, int) or max_tokens < 1):
            raise LLMConfigError(f"max_tokens must be a positive integer, not {max_tokens!r}")

        self.model = model
        self.vision_model = vision_model
        self.temperature = temperature
        self.max_tokens = max_tokens
        self.stream = bool(stream)
        self.base_url = _public_url(url)
        self.connect_timeout = float(connect_timeout)
        self.read_timeout = float(read_timeout)
        self.max_retries = max_retries
        self.backoff_base = float(backoff_base)
        self.backoff_max = float(backoff_max)
        self.max_concurrency = max_concurrency
        self._prices = price_table(prices)
        self._host = _host_of(url)
        self._endpoint = url.copy_with(
            username=None, password=None, path=url.path.rstrip("/") + "/chat/completions"
        )
        self._endpoint_path = self._endpoint.path

        key = api_key if api_key is not None else _key_from_env()
        key = key.strip() if key else ""
        self._has_key = bool(key)
        self._secrets = _Secrets(s for s in (key, url.password or "") if len(s) >= 4)
        headers = {"Authorization": f"Bearer {key}"} if key else {}
        # Credentials in the URL become basic auth, so that no logged URL carries them.
        auth = httpx.BasicAuth(url.username, url.password) if url.username and not key else None
        del key
        self._semaphore = threading.BoundedSemaphore(max_concurrency)
        self._watcher = _CancelWatcher()
        self._client = httpx.Client(
            headers=headers,
            timeout=httpx.Timeout(
                connect=self.connect_timeout,
                read=self.read_timeout,
                write=max(self.read_timeout, self.connect_timeout),
                pool=self.connect_timeout,
            ),
            limits=httpx.Limits(
                max_connections=max_concurrency, max_keepalive_connections=max_concurrency
            ),
            auth=auth,
            transport=transport,
            follow_redirects=False,
            verify=_default_ssl_context(),
        )

    # ------------------------------------------------------------------ public surface

    def __repr__(self) -> str:
        return f"OpenAIProvider(model={self.model!r}, base_url={self.base_url!r})"

    def config(self) -> dict[str, Any]:
        return {
            "provider": self.provider,
            "model": self.model,
            "vision_model": self.vision_model,
            "base_url": self.base_url,
            "temperature": self.temperature,
            "max_tokens": self.max_tokens,
            "stream": self.stream,
        }

    def close(self) -> None:
        self._watcher.close()
        self._client.close()

    def __enter__(self) -> OpenAIProvider:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def cache_identity(self, request: ChatRequest) -> dict[str, Any]:
        """The model and parameters that will really answer ``request`` (for response caches)."""
        return {
            "model": self._model_for(request),
            "temperature": self._temperature_for(request),
            "max_tokens": self._max_tokens_for(request),
        }

    def generate(
        self,
        request: ChatRequest,
        on_chunk: ChunkCallback | None = None,
        cancel: threading.Event | None = None,
    ) -> Completion:
        start = time.perf_counter()
        try:
            return self._generate(request, on_chunk, cancel, start)
        except (LLMError, CancelledError) as e:
            failure = e
        # Raised outside the handler, with the chain cut: nothing httpx said (URLs, reprs)
        # travels with the error, and the message is scrubbed of secrets once more.
        failure.args = (self._scrub(str(failure)),)
        failure.__cause__ = None
        failure.__context__ = None
        failure.__suppress_context__ = True
        raise failure

    # ------------------------------------------------------------------ request flow

    def _model_for(self, request: ChatRequest) -> str:
        return self.vision_model if request.vision and self.vision_model else self.model

    def _temperature_for(self, request: ChatRequest) -> float:
        return self.temperature if self.temperature is not None else request.temperature

    def _max_tokens_for(self, request: ChatRequest) -> int | None:
        return self.max_tokens if self.max_tokens is not None else request.max_tokens

    def _payload(self, request: ChatRequest, model: str, stream_options: bool) -> dict[str, Any]:
        payload: dict[str, Any] = {
            "model": model,
            "messages": [_wire_message(m) for m in request.messages],
            "temperature": self._temperature_for(request),
            "stream": self.stream,
        }
        max_tokens = self._max_tokens_for(request)
        if max_tokens is not None:
            payload["max_tokens"] = max_tokens
        if self.stream and stream_options:
            payload["stream_options"] = {"include_usage": True}
        return payload

    def _generate(
        self,
        request: ChatRequest,
        on_chunk: ChunkCallback | None,
        cancel: threading.Event | None,
        start: float,
    ) -> Completion:
        _check_cancel(cancel)
        model = self._model_for(request)
        stream_options = True
        attempts = self.max_retries + 1
        attempt = 0
        body = _dumps(self._payload(request, model, stream_options))
        while True:
            attempt += 1
            try:
                with self._slot(cancel):
                    text, usage = self._attempt(body, model, stream_options, on_chunk, cancel)
                break
            except _StreamOptionsRejected:
                # An older server that refuses ``stream_options``: ask again without it.
                stream_options = False
                body = _dumps(self._payload(request, model, stream_options))
                attempt -= 1
                continue
            except _Retryable as e:
                if attempt >= attempts:
                    suffix = f" after {attempts} attempts" if attempts > 1 else ""
                    raise LLMError(f"{e.reason}{suffix}") from None
                delay = self._backoff(attempt, e.retry_after)
                logger.info(
                    "%s; retrying in %.2fs (attempt %d of %d)",
                    self._scrub(e.reason),
                    delay,
                    attempt + 1,
                    attempts,
                )
                self._sleep(delay, cancel)

        if usage is None:
            usage = Usage(
                prompt_tokens=_estimate_prompt_tokens(request.messages),
                completion_tokens=estimate_tokens(text),
                estimated=True,
            )
        latency = time.perf_counter() - start
        logger.debug(
            "%s answered in %.3fs after %d attempt(s), %d+%d tokens%s",
            self._host,
            latency,
            attempt,
            usage.prompt_tokens,
            usage.completion_tokens,
            " (estimated)" if usage.estimated else "",
        )
        return Completion(
            text=text,
            usage=usage,
            latency_s=latency,
            model=f"{self.provider}/{model}",
            cost_usd=cost_usd(model, usage, self._prices),
        )

    def _attempt(
        self,
        body: bytes,
        model: str,
        stream_options: bool,
        on_chunk: ChunkCallback | None,
        cancel: threading.Event | None,
    ) -> tuple[str, Usage | None]:
        progress = _Progress()
        watcher = self._watcher
        watch = watcher.start(cancel) if cancel is not None else None
        headers = {
            "Content-Type": "application/json",
            "Accept": "text/event-stream" if self.stream else "application/json",
        }
        extensions = {"trace": watcher.trace_for(watch)} if watch is not None else None
        try:
            with self._client.stream(
                "POST", self._endpoint, content=body, headers=headers, extensions=extensions
            ) as response:
                try:
                    if watch is not None:
                        watcher.attach(watch, response.extensions.get("network_stream"))
                    if not 200 <= response.status_code < 300:
                        raise self._status_error(response, model, stream_options)
                    reader = _ResponseReader(self, on_chunk, cancel, progress)
                    return reader.read(response)
                finally:
                    if watch is not None:
                        watcher.stop(watch)
        except httpx.ConnectTimeout:
            raise _Retryable(f"endpoint unreachable: {self._host} (connect timeout)") from None
        except httpx.ConnectError:
            raise _Retryable(f"endpoint unreachable: {self._host}") from None
        except httpx.ReadTimeout:
            _check_cancel(cancel)
            if progress.forwarded:
                raise LLMError(
                    f"stream interrupted: no data from {self._host} "
                    f"for {self.read_timeout:g}s (read timeout)"
                ) from None
            raise LLMError(
                f"no response from {self._host} within {self.read_timeout:g}s (read timeout)"
            ) from None
        except httpx.WriteTimeout:
            raise LLMError(f"timed out sending the request to {self._host}") from None
        except httpx.PoolTimeout:
            raise _Retryable(f"no free connection to {self._host}") from None
        except (httpx.RemoteProtocolError, httpx.NetworkError):
            _check_cancel(cancel)
            if progress.forwarded:
                raise LLMError(f"stream interrupted: connection to {self._host} closed") from None
            raise _Retryable(f"connection to {self._host} lost") from None
        except httpx.HTTPError as e:
            _check_cancel(cancel)
            raise LLMError(f"request to {self._host} failed ({type(e).__name__})") from None
        finally:
            if watch is not None:
                watcher.stop(watch)

    def _status_error(
        self, response: httpx.Response, model: str, stream_options: bool
    ) -> Exception:
        status = response.status_code
        message, code = _server_message(_read_capped(response))
        message = self._scrub(message)
        wording = f"{message} {code}"
        detail = f": {message}" if message else ""
        if status in (401, 403):
            hint = (
                "" if self._has_key else "; no API key is set (WORKBENCH_API_KEY or OPENAI_API_KEY)"
            )
            return LLMConfigError(f"API key rejected by {self._host} ({status}){hint}")
        if status == 404:
            if "model" in wording.lower():
                return LLMConfigError(f"model '{model}' not found at {self._host}")
            return LLMConfigError(
                f"endpoint not found at {self._host}: {self._endpoint_path} (404); check base_url"
            )
        if status >= 400 and _CONTEXT_WORDING.search(wording):
            return LLMError("prompt too long for the model's context")
        if status == 400 and stream_options and self.stream and "stream_options" in wording:
            return _StreamOptionsRejected()
        if status == 429:
            if "quota" in wording.lower():
                return LLMError(f"quota exceeded at {self._host} (429){detail}")
            return _Retryable(
                f"rate limited by {self._host} (429){detail}", _retry_after(response.headers)
            )
        if status >= 500:
            if "not supported" in wording.lower() or status == 501:
                return LLMError(f"{self._host} cannot serve this request ({status}){detail}")
            return _Retryable(
                f"server error from {self._host} ({status}){detail}", _retry_after(response.headers)
            )
        if status == 408:
            return _Retryable(f"request timeout at {self._host} (408)")
        if 300 <= status < 400:
            return LLMConfigError(
                f"unexpected redirect from {self._host} ({status}); check base_url"
            )
        return LLMError(f"request rejected by {self._host} ({status}){detail}")

    # ------------------------------------------------------------------ helpers

    @contextmanager
    def _slot(self, cancel: threading.Event | None) -> Iterator[None]:
        while not self._semaphore.acquire(timeout=0.05):
            _check_cancel(cancel)
        try:
            yield
        finally:
            self._semaphore.release()

    def _backoff(self, attempt: int, retry_after: float | None) -> float:
        if retry_after is not None:
            return min(self.backoff_max, max(0.0, retry_after))
        delay = min(self.backoff_max, self.backoff_base * 2 ** (attempt - 1))
        return delay * random.uniform(0.5, 1.0)

    @staticmethod
    def _sleep(delay: float, cancel: threading.Event | None) -> None:
        if cancel is None:
            time.sleep(delay)
        elif cancel.wait(delay):
            raise CancelledError("cancelled")

    def _scrub(self, text: str) -> str:
        for secret in self._secrets:
            text = text.replace(secret, "***")
        text = _BEARER.sub(r"\1***", text)
        return _SK_TOKEN.sub("sk-***", text)

    def _malformed(self, what: str) -> LLMError:
        return LLMError(f"malformed response from {self._host}: {what}")


class _StreamOptionsRejected(Exception):
    """The server refused ``stream_options``."""


class _ResponseReader:
    """Reads one 2xx response: server-sent events or a single JSON body, whichever came."""

    def __init__(
        self,
        provider: OpenAIProvider,
        on_chunk: ChunkCallback | None,
        cancel: threading.Event | None,
        progress: _Progress,
    ) -> None:
        self._p = provider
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
        mode = "sse" if "event-stream" in ctype else "json" if "json" in ctype else ""
        body = bytearray()
        for raw in response.iter_bytes():
            if not self._done:
                _check_cancel(self._cancel)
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
            raise self._p._malformed("body is not JSON") from None
        if not isinstance(data, dict):
            raise self._p._malformed("expected a JSON object")
        if "error" in data and not data.get("choices"):
            raise self._server_error(data)
        choices = data.get("choices")
        if not isinstance(choices, list) or not choices or not isinstance(choices[0], dict):
            raise self._p._malformed("no choices")
        message = choices[0].get("message")
        if not isinstance(message, dict):
            raise self._p._malformed("choice without a message")
        text = _content_text(message.get("content"))
        if text is None:
            raise self._p._malformed("message content is not text")
        if text:
            self._forward(text)
        return text, _usage(data.get("usage"))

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
            raise self._p._malformed("an event is not JSON") from None
        self._handle(obj)

    def _handle(self, obj: Any) -> None:
        if obj is None:
            self._done = True
            return
        if not isinstance(obj, dict):
            raise self._p._malformed("an event is not a JSON object")
        if "error" in obj or self._event == b"error":
            raise self._server_error(obj)
        choices = obj.get("choices") or []
        if not isinstance(choices, list):
            raise self._p._malformed("choices is not a list")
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
        usage = _usage(obj.get("usage"))
        if usage is not None:
            self._usage = usage

    def _finish(self) -> tuple[str, Usage | None]:
        if self._buffer and not self._done:
            self._line(bytes(self._buffer).rstrip(b"\r"))
        if self._data and not self._done:
            self._dispatch(b"\n".join(self._data))
        if not (self._done or self._finished):
            if self._progress.forwarded:
                raise LLMError("stream interrupted: the stream ended before [DONE]")
            raise self._p._malformed("the stream ended without any answer")
        return "".join(self._parts), self._usage

    # --- both

    def _forward(self, text: str) -> None:
        _check_cancel(self._cancel)
        self._parts.append(text)
        self._progress.forwarded = True
        if self._on_chunk is not None:
            self._on_chunk(text)

    def _server_error(self, obj: Any) -> LLMError:
        message, code = _server_message_obj(obj)
        message = self._p._scrub(message)
        if _CONTEXT_WORDING.search(f"{message} {code}"):
            return LLMError("prompt too long for the model's context")
        prefix = "stream interrupted: " if self._progress.forwarded else ""
        return LLMError(f"{prefix}{self._p._host} reported an error: {message or 'unknown'}")


class _Watch:
    """One request under watch: its cancel event and the connections it uses."""

    __slots__ = ("cancel", "streams", "stopped", "fired")

    def __init__(self, cancel: threading.Event) -> None:
        self.cancel = cancel
        self.streams: list[Any] = []
        self.stopped = False
        self.fired = False


class _CancelWatcher:
    """Shuts a request's connection down when its ``cancel`` is set, so a blocked read returns.

    httpx reads from the socket in the caller's thread; a read on a silent server would only
    notice ``cancel`` when the next byte came. One long-lived thread per provider polls the
    cancel events of the requests in flight (and sleeps when there are none) and shuts their
    sockets down, which makes the blocked read fail; the caller then raises CancelledError.
    A thread per request would cost milliseconds of GIL hand-over on every call.
    """

    def __init__(self) -> None:
        self._cond = threading.Condition()
        self._watches: set[_Watch] = set()
        self._thread: threading.Thread | None = None
        self._closed = False

    def start(self, cancel: threading.Event) -> _Watch:
        watch = _Watch(cancel)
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

    def trace_for(self, watch: _Watch) -> Callable[[str, Mapping[str, Any]], None]:
        """An httpcore ``trace`` hook that attaches each new connection to ``watch``."""

        def trace(event: str, info: Mapping[str, Any]) -> None:
            if event in ("connection.connect_tcp.complete", "connection.start_tls.complete"):
                self.attach(watch, info.get("return_value"))

        return trace

    def attach(self, watch: _Watch, stream: Any) -> None:
        if stream is None:
            return
        with self._cond:
            if watch.stopped:
                return
            watch.streams.append(stream)
            if watch.fired:
                _shutdown(stream)

    def stop(self, watch: _Watch) -> None:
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
                    if not self._cond.wait(_WATCH_IDLE_EXIT_S) and not self._watches:
                        break
                    continue
                for watch in self._watches:
                    if not watch.fired and watch.cancel.is_set():
                        watch.fired = True
                        for stream in watch.streams:
                            _shutdown(stream)
                self._cond.wait(_WATCH_POLL_S)
            self._thread = None


def _shutdown(stream: Any) -> None:
    get = getattr(stream, "get_extra_info", None)
    sock = get("socket") if callable(get) else None
    if isinstance(sock, socket.socket):
        with suppress(OSError):
            sock.shutdown(socket.SHUT_RDWR)


# ---------------------------------------------------------------------- module helpers


@functools.cache
def _default_ssl_context() -> ssl.SSLContext:
    """The certificate store, loaded once per process rather than once per provider (~30 ms)."""
    return httpx.create_ssl_context()


def _key_from_env() -> str | None:
    for name in API_KEY_ENV_VARS:
        value = os.environ.get(name, "").strip()
        if value:
            return value
    return None


def _parse_base_url(base_url: Any) -> httpx.URL:
    if not isinstance(base_url, str) or not base_url.strip():
        raise LLMConfigError(
            "the openai provider needs a base_url such as http://127.0.0.1:8000/v1"
        )
    try:
        url = httpx.URL(base_url.strip())
    except httpx.InvalidURL:
        raise LLMConfigError("base_url is not a valid URL") from None
    if url.scheme not in ("http", "https") or not url.host:
        raise LLMConfigError("base_url must be an http:// or https:// URL with a host")
    return url


def _public_url(url: httpx.URL) -> str:
    """The URL without credentials, without a trailing slash."""
    return str(url.copy_with(username=None, password=None)).rstrip("/")


def _host_of(url: httpx.URL) -> str:
    return f"{url.host}:{url.port}" if url.port else url.host


def _check_positive(name: str, value: Any) -> None:
    if not isinstance(value, int | float) or value <= 0:
        raise LLMConfigError(f"{name} must be a positive number of seconds, not {value!r}")


def _check_non_negative(name: str, value: Any) -> None:
    if not isinstance(value, int | float) or value < 0:
        raise LLMConfigError(f"{name} must be a number of seconds >= 0, not {value!r}")


def _check_cancel(cancel: threading.Event | None) -> None:
    if cancel is not None and cancel.is_set():
        raise CancelledError("cancelled")


def _dumps(payload: dict[str, Any]) -> bytes:
    return json.dumps(payload, ensure_ascii=False, separators=(",", ":")).encode("utf-8")


def _wire_message(message: Message) -> dict[str, Any]:
    """A message in the wire format; text-only messages travel as a plain string.

    A string is accepted by every OpenAI-compatible server, while some (and some roles, e.g.
    ``system`` on several hosted APIs) reject a list of parts; images need the list form.
    """
    if all(isinstance(p, TextPart) for p in message.content):
        return {"role": message.role, "content": message.plain_text()}
    parts: list[dict[str, Any]] = []
    for part in message.content:
        if isinstance(part, TextPart):
            parts.append({"type": "text", "text": part.text})
        elif isinstance(part, ImagePart):
            url = f"data:image/jpeg;base64,{part.jpeg_b64}"
            parts.append({"type": "image_url", "image_url": {"url": url}})
    return {"role": message.role, "content": parts}


def _estimate_prompt_tokens(messages: list[Message]) -> int:
    total = 0
    for message in messages:
        for part in message.content:
            if isinstance(part, TextPart):
                total += estimate_tokens(part.text)
            else:
                total += IMAGE_TOKEN_ESTIMATE
    return total


def _content_text(content: Any) -> str | None:
    if content is None:
        return ""
    if isinstance(content, str):
        return content
    if isinstance(content, list):
        texts = [p.get("text") for p in content if isinstance(p, dict) and p.get("type") == "text"]
        if all(isinstance(t, str) for t in texts):
            return "".join(texts)
    return None


def _usage(raw: Any) -> Usage | None:
    if not isinstance(raw, dict):
        return None
    prompt, completion = raw.get("prompt_tokens"), raw.get("completion_tokens")
    if not isinstance(prompt, int) or not isinstance(completion, int):
        return None
    if prompt < 0 or completion < 0:
        return None
    return Usage(prompt_tokens=prompt, completion_tokens=completion)


def _read_capped(response: httpx.Response) -> bytes:
    body = bytearray()
    for raw in response.iter_bytes():
        body += raw
        if len(body) >= _MAX_ERROR_BODY:
            break
    return bytes(body[:_MAX_ERROR_BODY])


def _server_message(body: bytes) -> tuple[str, str]:
    """The server's short error message and code from an error body (JSON or text)."""
    try:
        obj = json.loads(body)
    except ValueError:
        return _one_line(body.decode("utf-8", errors="replace")), ""
    return _server_message_obj(obj)


def _server_message_obj(obj: Any) -> tuple[str, str]:
    message: Any = ""
    code: Any = ""
    if isinstance(obj, dict):
        err = obj.get("error", obj)
        if isinstance(err, dict):
            message = err.get("message") or err.get("detail") or ""
            code = err.get("code") or err.get("type") or ""
        elif isinstance(err, str):
            message = err
        if not message:
            message = obj.get("message") or obj.get("detail") or ""
    elif isinstance(obj, str):
        message = obj
    if not isinstance(message, str):
        message = json.dumps(message, ensure_ascii=False)
    return _one_line(message), _one_line(str(code))


def _one_line(text: str) -> str:
    text = " ".join(text.split())
    if len(text) > _MAX_MESSAGE_CHARS:
        text = text[: _MAX_MESSAGE_CHARS - 1].rstrip() + "…"
    return text


def _retry_after(headers: httpx.Headers) -> float | None:
    """Seconds from ``retry-after-ms`` or ``Retry-After`` (seconds or an HTTP date)."""
    raw_ms = headers.get("retry-after-ms")
    if raw_ms:
        try:
            return max(0.0, float(raw_ms) / 1000)
        except ValueError:
            pass
    raw = headers.get("retry-after")
    if not raw:
        return None
    try:
        return max(0.0, float(raw))
    except ValueError:
        pass
    try:
        when = email.utils.parsedate_to_datetime(raw)
    except (TypeError, ValueError):
        return None
    if when.tzinfo is None:
        when = when.replace(tzinfo=UTC)
    return max(0.0, (when - datetime.now(UTC)).total_seconds())
