"""How the ``openai`` provider's failures become the workbench's typed errors.

An HTTP status, an error event in a stream, a malformed body or an httpx exception each become
an :class:`~workbench.core.errors.LLMError` (or :class:`~workbench.core.errors.LLMConfigError`
when no retry can help, or :class:`~workbench.llm.openai_retry.Retryable` when one may). Every
message is one line, names the host rather than the URL, and is scrubbed of the API key and of
anything that looks like a key, since servers do echo them back.
"""

from __future__ import annotations

import json
import re
import threading
from typing import Any

import httpx

from workbench.core.errors import LLMConfigError, LLMError
from workbench.llm.openai_cancel import check_cancel
from workbench.llm.openai_retry import Retryable, retry_after

MAX_ERROR_BODY = 64 * 1024
"""Bytes of an error response read for its message."""

MAX_MESSAGE_CHARS = 200
"""Characters of a server's message kept in an error."""

CONTEXT_WORDING = re.compile(
    r"context[_ ]length|context (window|size)|maximum context|exceeds? the (available )?context"
    r"|exceed_context|too many tokens|prompt is too long|input is too long|reduce the length",
    re.IGNORECASE,
)
"""How servers say that the prompt does not fit the model's context."""

_BEARER = re.compile(r"(Bearer\s+)\S+", re.IGNORECASE)
_SK_TOKEN = re.compile(r"\bsk-[A-Za-z0-9_\-]{12,}")


class Secrets(tuple):
    """Strings to scrub from anything said; never shown by ``repr``."""

    __slots__ = ()

    def __repr__(self) -> str:
        return "<redacted>"


class StreamOptionsRejected(Exception):
    """The server refused ``stream_options``."""


class EndpointErrors:
    """The errors of one endpoint, worded with its host and path and scrubbed of its secrets.

    Args:
        host: ``host[:port]`` as errors name it.
        endpoint_path: The path requests are posted to (named when it is not found).
        has_key: Whether an API key is sent (a rejection without one says so).
        secrets: The key and the URL's password, to replace with ``***`` wherever they appear.
    """

    def __init__(self, host: str, endpoint_path: str, has_key: bool, secrets: Secrets) -> None:
        self.host = host
        self.endpoint_path = endpoint_path
        self.has_key = has_key
        self._secrets = secrets

    def scrub(self, text: str) -> str:
        for secret in self._secrets:
            text = text.replace(secret, "***")
        text = _BEARER.sub(r"\1***", text)
        return _SK_TOKEN.sub("sk-***", text)

    def malformed(self, what: str) -> LLMError:
        return LLMError(f"malformed response from {self.host}: {what}")

    def too_large(self, max_bytes: int) -> LLMError:
        """The error for an answer longer than ``max_bytes`` (its connection is dropped)."""
        return LLMError(
            f"response from {self.host} exceeds {max_bytes} bytes (max_response_bytes); "
            "connection closed"
        )

    def too_slow(self, total_timeout: float) -> LLMError:
        """The error for a call that did not finish within ``total_timeout`` seconds."""
        return LLMError(
            f"no complete answer from {self.host} within {total_timeout:g}s (total_timeout); "
            "connection closed"
        )

    def status_error(
        self, response: httpx.Response, model: str, stream: bool, stream_options: bool
    ) -> Exception:
        """The error for a response whose status is not 2xx (its body is read for the reason)."""
        host = self.host
        status = response.status_code
        message, code = server_message(read_capped(response))
        message = self.scrub(message)
        wording = f"{message} {code}"
        detail = f": {message}" if message else ""
        if status in (401, 403):
            hint = (
                "" if self.has_key else "; no API key is set (WORKBENCH_API_KEY or OPENAI_API_KEY)"
            )
            return LLMConfigError(f"API key rejected by {host} ({status}){hint}")
        if status == 404:
            if "model" in wording.lower():
                return LLMConfigError(f"model '{model}' not found at {host}")
            return LLMConfigError(
                f"endpoint not found at {host}: {self.endpoint_path} (404); check base_url"
            )
        if status >= 400 and CONTEXT_WORDING.search(wording):
            return LLMError("prompt too long for the model's context")
        if status == 400 and stream_options and stream and "stream_options" in wording:
            return StreamOptionsRejected()
        if status == 429:
            if "quota" in wording.lower():
                return LLMError(f"quota exceeded at {host} (429){detail}")
            return Retryable(f"rate limited by {host} (429){detail}", retry_after(response.headers))
        if status >= 500:
            if "not supported" in wording.lower() or status == 501:
                return LLMError(f"{host} cannot serve this request ({status}){detail}")
            return Retryable(
                f"server error from {host} ({status}){detail}", retry_after(response.headers)
            )
        if status == 408:
            return Retryable(f"request timeout at {host} (408)")
        if 300 <= status < 400:
            return LLMConfigError(f"unexpected redirect from {host} ({status}); check base_url")
        return LLMError(f"request rejected by {host} ({status}){detail}")

    def event_error(self, obj: Any, forwarded: bool) -> LLMError:
        """The error for an error object in a 2xx answer (``forwarded``: text was handed over)."""
        message, code = server_message_obj(obj)
        message = self.scrub(message)
        if CONTEXT_WORDING.search(f"{message} {code}"):
            return LLMError("prompt too long for the model's context")
        prefix = "stream interrupted: " if forwarded else ""
        return LLMError(f"{prefix}{self.host} reported an error: {message or 'unknown'}")

    def transport_error(
        self,
        error: httpx.HTTPError,
        read_timeout: float,
        forwarded: bool,
        cancel: threading.Event | None,
    ) -> Exception:
        """The error for an httpx failure; a failure caused by ``cancel`` raises CancelledError."""
        host = self.host
        if isinstance(error, httpx.ConnectTimeout):
            return Retryable(f"endpoint unreachable: {host} (connect timeout)")
        if isinstance(error, httpx.ConnectError):
            return Retryable(f"endpoint unreachable: {host}")
        if isinstance(error, httpx.ReadTimeout):
            check_cancel(cancel)
            if forwarded:
                return LLMError(
                    f"stream interrupted: no data from {host} for {read_timeout:g}s (read timeout)"
                )
            return LLMError(f"no response from {host} within {read_timeout:g}s (read timeout)")
        if isinstance(error, httpx.WriteTimeout):
            return LLMError(f"timed out sending the request to {host}")
        if isinstance(error, httpx.PoolTimeout):
            return Retryable(f"no free connection to {host}")
        if isinstance(error, httpx.RemoteProtocolError | httpx.NetworkError):
            check_cancel(cancel)
            if forwarded:
                return LLMError(f"stream interrupted: connection to {host} closed")
            return Retryable(f"connection to {host} lost")
        check_cancel(cancel)
        return LLMError(f"request to {host} failed ({type(error).__name__})")


def read_capped(response: httpx.Response) -> bytes:
    """At most :data:`MAX_ERROR_BODY` bytes of ``response``'s body."""
    body = bytearray()
    for raw in response.iter_bytes():
        body += raw
        if len(body) >= MAX_ERROR_BODY:
            break
    return bytes(body[:MAX_ERROR_BODY])


def server_message(body: bytes) -> tuple[str, str]:
    """The server's short error message and code from an error body (JSON or text)."""
    try:
        obj = json.loads(body)
    except ValueError:
        return one_line(body.decode("utf-8", errors="replace")), ""
    return server_message_obj(obj)


def server_message_obj(obj: Any) -> tuple[str, str]:
    """The server's short error message and code from a decoded error body or event."""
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
    return one_line(message), one_line(str(code))


def one_line(text: str) -> str:
    """``text`` on one line, cut to :data:`MAX_MESSAGE_CHARS` characters."""
    text = " ".join(text.split())
    if len(text) > MAX_MESSAGE_CHARS:
        text = text[: MAX_MESSAGE_CHARS - 1].rstrip() + "…"
    return text
