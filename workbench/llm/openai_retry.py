"""The ``openai`` provider's retry policy: which failures are retried, and how long to wait.

A transient failure (connection refused or reset, 429, most 5xx) is raised as
:class:`Retryable`; the provider tries again after :func:`backoff_delay` (exponential with
jitter, or the server's ``Retry-After``, both capped) and gives up with :func:`exhausted` once
its attempts are spent. The wait itself (:func:`sleep`) ends early when ``cancel`` is set.
"""

from __future__ import annotations

import email.utils
import random
import threading
import time
from datetime import UTC, datetime

import httpx

from workbench.core.errors import CancelledError, LLMError


class Retryable(Exception):
    """An attempt failed in a way that another attempt may fix."""

    def __init__(self, reason: str, retry_after: float | None = None) -> None:
        super().__init__(reason)
        self.reason = reason
        self.retry_after = retry_after


def backoff_delay(
    attempt: int, retry_after: float | None, backoff_base: float, backoff_max: float
) -> float:
    """Seconds to wait after failed attempt number ``attempt`` (1 for the first)."""
    if retry_after is not None:
        return min(backoff_max, max(0.0, retry_after))
    delay = min(backoff_max, backoff_base * 2 ** (attempt - 1))
    return delay * random.uniform(0.5, 1.0)


def sleep(delay: float, cancel: threading.Event | None) -> None:
    """Wait ``delay`` seconds, or raise :class:`CancelledError` as soon as ``cancel`` is set."""
    if cancel is None:
        time.sleep(delay)
    elif cancel.wait(delay):
        raise CancelledError("cancelled")


def exhausted(failure: Retryable, attempts: int) -> LLMError:
    """The error once ``attempts`` attempts have all failed, the last with ``failure``."""
    suffix = f" after {attempts} attempts" if attempts > 1 else ""
    return LLMError(f"{failure.reason}{suffix}")


def retry_after(headers: httpx.Headers) -> float | None:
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
