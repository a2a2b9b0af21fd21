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
  and while blocked on a silent socket (a watcher shuts the connection down);
- a call is bounded whatever the server does: its answer to ``max_response_bytes`` bytes
  (:data:`~workbench.llm.openai_stream.MAX_RESPONSE_BYTES` by default), its whole duration,
  retries and streaming included, to ``total_timeout`` seconds (:data:`TOTAL_TIMEOUT_S`), and
  the tokens asked for to :data:`DEFAULT_MAX_TOKENS` when neither the provider nor the request
  says otherwise; going past a bound is a one-line :class:`~workbench.core.errors.LLMError`
  and the connection is closed.

It is called from worker threads; one instance may serve several threads at once, bounded by
``max_concurrency`` (a semaphore per instance, for evaluations that fan out).

This module holds the provider and its retry loop; the parts live beside it:
:mod:`~workbench.llm.openai_transport` (client, key, one POST),
:mod:`~workbench.llm.openai_wire` (request body, answer fields),
:mod:`~workbench.llm.openai_stream` (reading events or JSON),
:mod:`~workbench.llm.openai_errors` (statuses and httpx failures as typed errors),
:mod:`~workbench.llm.openai_retry` (backoff) and :mod:`~workbench.llm.openai_cancel`.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Mapping
from typing import Any

import httpx

from workbench.core.errors import CancelledError, LLMConfigError, LLMError
from workbench.llm.openai_cancel import check_cancel
from workbench.llm.openai_errors import StreamOptionsRejected
from workbench.llm.openai_retry import Retryable, backoff_delay, exhausted, sleep
from workbench.llm.openai_stream import MAX_RESPONSE_BYTES, CallBounds
from workbench.llm.openai_transport import (
    API_KEY_ENV_VARS,
    ChatTransport,
    parse_base_url,
    public_url,
)
from workbench.llm.openai_wire import IMAGE_TOKEN_ESTIMATE, dumps, estimate_prompt_tokens, payload
from workbench.llm.pricing import PriceSpec, cost_usd, price_table
from workbench.llm.protocol import (
    ChatModel,
    ChatRequest,
    ChunkCallback,
    Completion,
    Usage,
    estimate_tokens,
)

__all__ = [
    "API_KEY_ENV_VARS",
    "DEFAULT_MAX_TOKENS",
    "IMAGE_TOKEN_ESTIMATE",
    "MAX_RESPONSE_BYTES",
    "TOTAL_TIMEOUT_S",
    "OpenAIProvider",
]

logger = logging.getLogger(__name__)

TOTAL_TIMEOUT_S = 300.0
"""Seconds one :meth:`OpenAIProvider.generate` call may take in all (retries, streaming)."""

DEFAULT_MAX_TOKENS = 1024
"""``max_tokens`` sent when neither the provider nor the request sets one, so that a server
never generates without an end."""


class OpenAIProvider(ChatModel):
    """A chat model behind an OpenAI-compatible HTTP endpoint.

    Args:
        base_url: The API root, e.g. ``http://127.0.0.1:8000/v1`` or ``https://api.openai.com/v1``.
        model: The model name sent to the server (and recorded as ``openai/<model>``).
        vision_model: The model for requests that carry a frame (``request.vision``); ``None``
            uses ``model`` for those too.
        temperature: Overrides every request's temperature when given.
        max_tokens: Overrides every request's ``max_tokens`` when given; a request without one
            asks for :data:`DEFAULT_MAX_TOKENS`.
        stream: Ask for server-sent events (text reaches ``on_chunk`` as it is generated);
            ``False`` asks for one JSON answer.
        api_key: The bearer key; ``None`` reads ``WORKBENCH_API_KEY``, then ``OPENAI_API_KEY``.
            ``""`` sends none (local servers usually need none). The key is never written
            anywhere: not in errors, ``repr``, ``config()`` or logs.
        connect_timeout: Seconds to establish a connection.
        read_timeout: Seconds the server may stay silent (before the first byte or between
            chunks). A read timeout is not retried: the server is still busy with the request.
        total_timeout: Seconds one call may take from start to end, retries, backoff and
            streaming included; a call still running then fails and its connection is closed.
        max_response_bytes: Bytes of one response body (streamed or not) read before the call
            fails and its connection is closed.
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
        total_timeout: float = TOTAL_TIMEOUT_S,
        max_response_bytes: int = MAX_RESPONSE_BYTES,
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
        url = parse_base_url(base_url)
        _check_positive("connect_timeout", connect_timeout)
        _check_positive("read_timeout", read_timeout)
        _check_positive("total_timeout", total_timeout)
        if not isinstance(max_response_bytes, int) or max_response_bytes < 1:
            raise LLMConfigError(
                f"max_response_bytes must be a positive integer, not {max_response_bytes!r}"
            )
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
        self.base_url = public_url(url)
        self.connect_timeout = float(connect_timeout)
        self.read_timeout = float(read_timeout)
        self.total_timeout = float(total_timeout)
        self.max_response_bytes = max_response_bytes
        self.max_retries = max_retries
        self.backoff_base = float(backoff_base)
        self.backoff_max = float(backoff_max)
        self.max_concurrency = max_concurrency
        self._prices = price_table(prices)
        self._http = ChatTransport(
            url,
            api_key,
            connect_timeout=self.connect_timeout,
            read_timeout=self.read_timeout,
            max_concurrency=max_concurrency,
            transport=transport,
        )
        self._host = self._http.host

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
        self._http.close()

    def __enter__(self) -> OpenAIProvider:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def cache_identity(self, request: ChatRequest) -> dict[str, Any]:
        """The endpoint, model and parameters that will really answer ``request`` (for
        response caches)."""
        return {
            "endpoint": self.base_url,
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
        bounds = CallBounds.starting_now(self.max_response_bytes, self.total_timeout)
        try:
            return self._generate(request, on_chunk, cancel, start, bounds)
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

    def _max_tokens_for(self, request: ChatRequest) -> int:
        if self.max_tokens is not None:
            return self.max_tokens
        return request.max_tokens if request.max_tokens is not None else DEFAULT_MAX_TOKENS

    def _payload(self, request: ChatRequest, model: str, stream_options: bool) -> dict[str, Any]:
        return payload(
            request.messages,
            model,
            self._temperature_for(request),
            self._max_tokens_for(request),
            self.stream,
            stream_options,
        )

    def _generate(
        self,
        request: ChatRequest,
        on_chunk: ChunkCallback | None,
        cancel: threading.Event | None,
        start: float,
        bounds: CallBounds,
    ) -> Completion:
        check_cancel(cancel)
        model = self._model_for(request)
        stream_options = True
        attempts = self.max_retries + 1
        attempt = 0
        body = dumps(self._payload(request, model, stream_options))
        while True:
            attempt += 1
            try:
                with self._http.slot(cancel, bounds):
                    text, usage = self._http.post(
                        body,
                        model=model,
                        stream=self.stream,
                        stream_options=stream_options,
                        read_timeout=self.read_timeout,
                        on_chunk=on_chunk,
                        cancel=cancel,
                        bounds=bounds,
                    )
                break
            except StreamOptionsRejected:
                # An older server that refuses ``stream_options``: ask again without it.
                stream_options = False
                body = dumps(self._payload(request, model, stream_options))
                attempt -= 1
                continue
            except Retryable as e:
                if attempt >= attempts:
                    raise exhausted(e, attempts) from None
                delay = backoff_delay(attempt, e.retry_after, self.backoff_base, self.backoff_max)
                if delay >= bounds.remaining():
                    raise LLMError(
                        f"{e.reason}; no time left to retry within the "
                        f"{self.total_timeout:g}s total_timeout"
                    ) from None
                logger.info(
                    "%s; retrying in %.2fs (attempt %d of %d)",
                    self._scrub(e.reason),
                    delay,
                    attempt + 1,
                    attempts,
                )
                sleep(delay, cancel)

        if usage is None:
            usage = Usage(
                prompt_tokens=estimate_prompt_tokens(request.messages),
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

    def _scrub(self, text: str) -> str:
        return self._http.errors.scrub(text)


def _check_positive(name: str, value: Any) -> None:
    if not isinstance(value, int | float) or value <= 0:
        raise LLMConfigError(f"{name} must be a positive number of seconds, not {value!r}")


def _check_non_negative(name: str, value: Any) -> None:
    if not isinstance(value, int | float) or value < 0:
        raise LLMConfigError(f"{name} must be a number of seconds >= 0, not {value!r}")
