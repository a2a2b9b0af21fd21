"""A response cache on disk, so that a rerun with the same prompts is free and reproducible.

An entry is keyed by what determines the answer: provider, the endpoint that serves it (two
servers may serve different weights under one model name), model, the messages (images and
their detections included), temperature and ``max_tokens``. Each entry is one small JSON file,
written to a temporary file and moved into place with :func:`os.replace`, so concurrent
writers (threads or processes) never leave a half-written entry; an entry that cannot be read
or validated is treated as a miss and rewritten. Entries hold the completion only — never the
request's images, and never anything secret.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import logging
import os
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from workbench.core.errors import CancelledError
from workbench.core.paths import working_dir
from workbench.llm.protocol import ChatModel, ChatRequest, ChunkCallback, Completion, Message

logger = logging.getLogger(__name__)

CACHE_FORMAT = 1
"""Version of the entry layout; entries of another version are misses."""

CACHE_DIR_ENV = "WORKBENCH_CACHE_DIR"
"""Overrides :func:`default_cache_dir`."""


def default_cache_dir() -> Path:
    """``$WORKBENCH_CACHE_DIR``, else ``.cache/llm/`` in the current directory (evaluations
    cache there)."""
    return working_dir(CACHE_DIR_ENV, ".cache/llm")


def cache_key(
    provider: str,
    model: str,
    messages: list[Message],
    temperature: float | None,
    max_tokens: int | None,
    endpoint: str | None = None,
) -> str:
    """The sha256 (hex) of the canonical JSON of everything that determines an answer.

    ``endpoint`` names the server for providers that have one (its base URL as shown, without
    credentials); keys of providers without one are as they were before it was added, while an
    entry stored before endpoints were keyed matches no key with one, and is a miss."""
    identity: dict[str, Any] = {
        "format": CACHE_FORMAT,
        "provider": provider,
        "model": model,
        "messages": [m.model_dump(mode="json") for m in messages],
        "temperature": temperature,
        "max_tokens": max_tokens,
    }
    if endpoint is not None:
        identity["endpoint"] = endpoint
    canonical = json.dumps(
        identity,
        sort_keys=True,
        separators=(",", ":"),
        ensure_ascii=False,
        allow_nan=False,
    )
    return hashlib.sha256(canonical.encode("utf-8")).hexdigest()


NOT_CACHED_BY_DEFAULT = frozenset({"offline", "replay"})
"""Providers that evaluations do not cache unless asked: the offline reasoner answers in about a
millisecond, and its answers change with its code, which no cache key sees; ``replay`` answers
from a recording already."""


def cached_by_default(provider: str) -> bool:
    """Whether an evaluation wraps ``provider`` in a response cache when not told otherwise."""
    return provider not in NOT_CACHED_BY_DEFAULT


class ResponseCache:
    """Completions stored as ``<directory>/<key[:2]>/<key>.json``.

    Args:
        directory: Where entries live; created on first write.
    """

    def __init__(self, directory: str | os.PathLike[str]) -> None:
        self.directory = Path(directory)

    def __repr__(self) -> str:
        return f"ResponseCache({str(self.directory)!r})"

    key = staticmethod(cache_key)

    def path(self, key: str) -> Path:
        return self.directory / key[:2] / f"{key}.json"

    def get(self, key: str) -> Completion | None:
        """The stored completion, or ``None`` for a miss (absent, unreadable or corrupt)."""
        path = self.path(key)
        try:
            raw = path.read_bytes()
        except FileNotFoundError:
            return None
        except OSError as e:
            logger.warning("cache entry %s unreadable (%s); treating it as a miss", path.name, e)
            return None
        try:
            entry = json.loads(raw)
            if not isinstance(entry, dict) or entry.get("format") != CACHE_FORMAT:
                raise ValueError("unknown entry format")
            if entry.get("key") != key:
                raise ValueError("entry is for another key")
            return Completion.model_validate(entry["completion"])
        except (ValueError, KeyError, TypeError, ValidationError):
            logger.warning("cache entry %s is corrupt; treating it as a miss", path.name)
            return None

    def put(self, key: str, completion: Completion) -> None:
        """Store ``completion`` under ``key`` atomically (last writer wins)."""
        path = self.path(key)
        entry: dict[str, Any] = {
            "format": CACHE_FORMAT,
            "key": key,
            "stored_at": time.time(),
            "completion": completion.model_dump(mode="json", exclude={"cached"}),
        }
        data = json.dumps(entry, ensure_ascii=False, indent=1).encode("utf-8")
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{key[:16]}.", suffix=".tmp", dir=path.parent)
        try:
            with os.fdopen(fd, "wb") as f:
                f.write(data)
            os.replace(tmp, path)
        except BaseException:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
            raise

    def count(self) -> int:
        """How many entries are stored."""
        return sum(1 for _ in self.directory.glob("*/*.json"))


class CachedModel(ChatModel):
    """Any chat model, answering from a :class:`ResponseCache` when it can.

    On a hit the stored completion comes back with ``cached=True``, the measured (tiny)
    latency and ``cost_usd`` 0 when a cost was known — the call cost nothing — and its text is
    replayed through ``on_chunk`` in one chunk. On a miss the inner model answers and the
    completion is stored; failures are never stored.

    The key uses the inner model's ``provider`` and ``model`` and the request's temperature and
    ``max_tokens``, unless the inner model says better through an optional
    ``cache_identity(request) -> {"model", "temperature", "max_tokens", "endpoint"}`` (a
    provider that overrides the request's parameters, answers vision requests with another
    model, or is one server among several that share model names).

    Args:
        inner: The model that answers misses.
        cache: A :class:`ResponseCache`, or a directory for one.
    """

    def __init__(self, inner: ChatModel, cache: ResponseCache | str | os.PathLike[str]) -> None:
        self.inner = inner
        self.cache = cache if isinstance(cache, ResponseCache) else ResponseCache(cache)
        self.provider = inner.provider
        self.model = inner.model

    def __repr__(self) -> str:
        return f"CachedModel({self.inner!r}, {self.cache!r})"

    def key_for(self, request: ChatRequest) -> str:
        identity: dict[str, Any] = {
            "model": self.inner.model,
            "temperature": request.temperature,
            "max_tokens": request.max_tokens,
            "endpoint": None,
        }
        hook = getattr(self.inner, "cache_identity", None)
        if callable(hook):
            identity.update(hook(request))
        return cache_key(
            self.inner.provider,
            identity["model"],
            request.messages,
            identity["temperature"],
            identity["max_tokens"],
            identity["endpoint"],
        )

    def generate(
        self,
        request: ChatRequest,
        on_chunk: ChunkCallback | None = None,
        cancel: threading.Event | None = None,
    ) -> Completion:
        start = time.perf_counter()
        if cancel is not None and cancel.is_set():
            raise CancelledError("cancelled")
        key = self.key_for(request)
        hit = self.cache.get(key)
        if hit is not None:
            if on_chunk is not None and hit.text:
                on_chunk(hit.text)
            return hit.model_copy(
                update={
                    "cached": True,
                    "latency_s": time.perf_counter() - start,
                    "cost_usd": None if hit.cost_usd is None else 0.0,
                }
            )
        completion = self.inner.generate(request, on_chunk, cancel)
        try:
            self.cache.put(key, completion)
        except OSError as e:
            logger.warning("could not write cache entry %s (%s)", key[:12], e)
        return completion

    def config(self) -> dict[str, Any]:
        return {**self.inner.config(), "cache_dir": str(self.cache.directory)}

    def begin_episode(self) -> None:
        self.inner.begin_episode()

    def close(self) -> None:
        self.inner.close()
