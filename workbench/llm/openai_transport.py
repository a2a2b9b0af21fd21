"""The ``openai`` provider's HTTP side: the endpoint, the key, the client and one POST.

:class:`ChatTransport` owns what must not leak: the API key lives only in the client's
headers, credentials in the URL become basic auth (so no logged URL carries them), and the
errors it raises are worded by an :class:`~workbench.llm.openai_errors.EndpointErrors` that
knows both secrets. It bounds the requests in flight (:meth:`ChatTransport.slot`) and makes a
request that waits on a silent socket notice ``cancel`` and its call's deadline through a
:class:`~workbench.llm.openai_cancel.CancelWatcher`. One call of :meth:`ChatTransport.post`
is one attempt, read within its :class:`~workbench.llm.openai_stream.CallBounds`; retrying is
the caller's choice.
"""

from __future__ import annotations

import functools
import os
import ssl
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import httpx

from workbench.core.errors import LLMConfigError
from workbench.core.redact import redact_url, secret_query_key
from workbench.llm.openai_cancel import CancelWatcher, check_cancel
from workbench.llm.openai_errors import EndpointErrors, Secrets
from workbench.llm.openai_stream import CallBounds, Progress, ResponseReader
from workbench.llm.protocol import ChunkCallback, Usage

API_KEY_ENV_VARS: tuple[str, ...] = ("WORKBENCH_API_KEY", "OPENAI_API_KEY")
"""Where the key is read from when none is passed, in order."""


class ChatTransport:
    """POSTs request bodies to ``{base_url}/chat/completions`` and reads the answers.

    Args:
        url: The parsed ``base_url`` (see :func:`parse_base_url`).
        api_key: The bearer key; ``None`` reads :data:`API_KEY_ENV_VARS`, ``""`` sends none.
        connect_timeout: Seconds to establish a connection (and to wait for a pooled one).
        read_timeout: Seconds the server may stay silent.
        max_concurrency: Requests in flight at once, and the size of the connection pool.
        transport: An httpx transport to use instead of the default.
    """

    def __init__(
        self,
        url: httpx.URL,
        api_key: str | None,
        connect_timeout: float,
        read_timeout: float,
        max_concurrency: int,
        transport: httpx.BaseTransport | None,
    ) -> None:
        self.host = host_of(url)
        self.endpoint = url.copy_with(
            username=None, password=None, path=url.path.rstrip("/") + "/chat/completions"
        )
        key = api_key if api_key is not None else key_from_env()
        key = key.strip() if key else ""
        query_secrets = [v for k, v in url.params.multi_items() if secret_query_key(k)]
        self.errors = EndpointErrors(
            self.host,
            self.endpoint.path,
            has_key=bool(key),
            secrets=Secrets(s for s in (key, url.password or "", *query_secrets) if len(s) >= 4),
        )
        headers = {"Authorization": f"Bearer {key}"} if key else {}
        # Credentials in the URL become basic auth, so that no logged URL carries them.
        auth = httpx.BasicAuth(url.username, url.password) if url.username and not key else None
        del key
        self._semaphore = threading.BoundedSemaphore(max_concurrency)
        self._watcher = CancelWatcher()
        self._client = httpx.Client(
            headers=headers,
            timeout=httpx.Timeout(
                connect=connect_timeout,
                read=read_timeout,
                write=max(read_timeout, connect_timeout),
                pool=connect_timeout,
            ),
            limits=httpx.Limits(
                max_connections=max_concurrency, max_keepalive_connections=max_concurrency
            ),
            auth=auth,
            transport=transport,
            follow_redirects=False,
            verify=default_ssl_context(),
        )

    def close(self) -> None:
        self._watcher.close()
        self._client.close()

    @contextmanager
    def slot(self, cancel: threading.Event | None, bounds: CallBounds) -> Iterator[None]:
        """Hold one of the ``max_concurrency`` places, waiting for one while not cancelled and
        before the deadline."""
        while not self._semaphore.acquire(timeout=0.05):
            check_cancel(cancel)
            if bounds.remaining() <= 0:
                raise self.errors.too_slow(bounds.total_timeout)
        try:
            yield
        finally:
            self._semaphore.release()

    def post(
        self,
        body: bytes,
        *,
        model: str,
        stream: bool,
        stream_options: bool,
        read_timeout: float,
        on_chunk: ChunkCallback | None,
        cancel: threading.Event | None,
        bounds: CallBounds,
    ) -> tuple[str, Usage | None]:
        """One attempt: the answer's text and the usage it reported, if any.

        Raises:
            Retryable: a transient failure before any text reached ``on_chunk``.
            StreamOptionsRejected: the server refused ``stream_options``.
            LLMError: any other failure (``LLMConfigError`` when no retry can help), a body
                over ``bounds.max_bytes`` or an answer not complete by ``bounds.deadline``.
            CancelledError: ``cancel`` was set.
        """
        progress = Progress()
        watcher = self._watcher
        errors = self.errors
        if bounds.remaining() <= 0:
            raise errors.too_slow(bounds.total_timeout)
        watch = watcher.start(cancel, bounds.deadline)
        headers = {
            "Content-Type": "application/json",
            "Accept": "text/event-stream" if stream else "application/json",
            "Accept-Encoding": "identity",
        }
        extensions = {"trace": watcher.trace_for(watch)}
        try:
            with self._client.stream(
                "POST", self.endpoint, content=body, headers=headers, extensions=extensions
            ) as response:
                try:
                    watcher.attach(watch, response.extensions.get("network_stream"))
                    if not 200 <= response.status_code < 300:
                        raise errors.status_error(response, model, stream, stream_options)
                    reader = ResponseReader(errors, on_chunk, cancel, progress, bounds)
                    return reader.read(response)
                finally:
                    watcher.stop(watch)
        except httpx.HTTPError as e:
            if watch.expired or bounds.remaining() <= 0:
                check_cancel(cancel)
                raise errors.too_slow(bounds.total_timeout) from None
            raise errors.transport_error(e, read_timeout, progress.forwarded, cancel) from None
        finally:
            watcher.stop(watch)


@functools.cache
def default_ssl_context() -> ssl.SSLContext:
    """The certificate store, loaded once per process rather than once per provider (~30 ms)."""
    return httpx.create_ssl_context()


def key_from_env() -> str | None:
    """The first non-empty key among :data:`API_KEY_ENV_VARS`."""
    for name in API_KEY_ENV_VARS:
        value = os.environ.get(name, "").strip()
        if value:
            return value
    return None


def parse_base_url(base_url: Any) -> httpx.URL:
    """``base_url`` as an http(s) URL with a host, or an :class:`LLMConfigError`."""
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


def public_url(url: httpx.URL) -> str:
    """The URL as it may be shown (:func:`~workbench.core.redact.redact_url`), without a
    trailing slash."""
    return redact_url(str(url.copy_with(username=None, password=None))).rstrip("/")


def host_of(url: httpx.URL) -> str:
    """``host[:port]``: how errors and logs name the endpoint."""
    return f"{url.host}:{url.port}" if url.port else url.host
