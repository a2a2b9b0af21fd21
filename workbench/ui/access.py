"""Who may command the workbench: the holder of its token, from the workbench's own page.

``workbench serve`` prints a URL that carries a random token (``http://127.0.0.1:8080/?token=…``),
as Jupyter does. Opening it sets an HttpOnly, SameSite=Strict cookie holding the token, which the
page's websocket then presents. The server checks every websocket handshake before viser sees it:

- the token, from that cookie or from the websocket URL's ``?token=`` (for programs);
- the ``Origin``, when the client sends one (browsers always do): it must be the page's own,
  ``http(s)://`` plus the ``Host`` the request was sent to, so a page of another site that the
  user has open cannot connect;
- the ``Host``, on a loopback bind: it must name this machine (``127.x``, ``localhost``,
  ``::1``), so a foreign site whose name resolves to 127.0.0.1 (DNS rebinding) is refused too.

A refused handshake gets ``403`` and nothing else: no GUI is ever sent to it. The page itself
(``/``) without the token is a one-line ``403`` saying to open the printed URL; viser's static
client files are public and served as they are.

The check sits in the websockets server's ``process_request`` hook, which viser fills with its
own file server and does not expose; :func:`guarded_server` wraps that hook for the one server it
builds (a lock keeps the wrapping to that construction).
"""

from __future__ import annotations

import contextlib
import hashlib
import hmac
import http
import io
import ipaddress
import logging
import secrets
import threading
from collections.abc import Callable
from dataclasses import dataclass
from http.cookies import CookieError, SimpleCookie
from typing import Any
from urllib.parse import parse_qs, urlsplit

import viser

logger = logging.getLogger(__name__)

TOKEN_PARAM = "token"
"""The query parameter that carries the token (page URL and websocket URL)."""

_BUILD_LOCK = threading.Lock()


def is_loopback(host: str) -> bool:
    """Whether ``host`` (a bind address or a ``Host`` header's name) is this machine only."""
    name = host.strip().strip("[]").lower()
    if name == "localhost" or name.endswith(".localhost"):
        return True
    try:
        return ipaddress.ip_address(name).is_loopback
    except ValueError:
        return False


def _host_name(host_header: str) -> str:
    """The name part of a ``Host`` header (``[::1]:8080`` → ``::1``, ``a:80`` → ``a``)."""
    h = host_header.strip()
    if h.startswith("["):
        return h[1 : h.find("]")] if "]" in h else h
    return h.rsplit(":", 1)[0] if h.count(":") == 1 else h


@dataclass(frozen=True)
class Access:
    """The rule a server applies to every websocket handshake and page request.

    Attributes:
        token: What a client must present; ``None`` (``serve --no-token``) lets any client on
            the workbench's own origin in.
        loopback: The server listens on loopback only, so the ``Host`` must name this machine.
    """

    token: str | None
    loopback: bool = True

    @classmethod
    def for_bind(cls, host: str, token: bool = True) -> Access:
        """A fresh random token (or none) for a server bound to ``host``."""
        return cls(secrets.token_urlsafe(24) if token else None, loopback=is_loopback(host))

    @property
    def cookie_name(self) -> str:
        """Per token, so two workbenches on one host (cookies ignore ports) keep theirs."""
        digest = hashlib.sha256((self.token or "").encode()).hexdigest()[:12]
        return f"workbench-{digest}"

    def url(self, host: str, port: int) -> str:
        """The URL to open: ``http://host:port/``, with ``?token=…`` when there is one."""
        shown = "127.0.0.1" if host in ("0.0.0.0", "::", "") else host
        if ":" in shown and not shown.startswith("["):
            shown = f"[{shown}]"
        base = f"http://{shown}:{port}/"
        return f"{base}?{TOKEN_PARAM}={self.token}" if self.token else base

    # -- the checks ------------------------------------------------------------------------
    def refusal(self, headers: Any, path: str) -> str | None:
        """Why a request with ``headers`` for ``path`` is refused, or ``None`` to let it in."""
        hosts, origins = headers.get_all("Host"), headers.get_all("Origin")
        if len(hosts) != 1 or len(origins) > 1:
            return "not one Host and at most one Origin"
        host = hosts[0]
        if self.loopback and not is_loopback(_host_name(host)):
            return f"Host {host!r} is not this machine"
        origin = origins[0] if origins else None
        if origin is not None and origin.rstrip("/") not in (f"http://{host}", f"https://{host}"):
            return f"Origin {origin!r} is not the workbench's own"
        if self.token is not None and not self._has_token(headers, path):
            return "no valid token"
        return None

    def _has_token(self, headers: Any, path: str) -> bool:
        offered = parse_qs(urlsplit(path).query).get(TOKEN_PARAM, [])
        for line in headers.get_all("Cookie"):
            try:
                jar = SimpleCookie(line)
            except CookieError:
                continue
            if self.cookie_name in jar:
                offered.append(jar[self.cookie_name].value)
        expected = (self.token or "").encode()
        return any(hmac.compare_digest(o.encode(), expected) for o in offered)

    def wrap(self, inner: Callable[..., Any] | None) -> Callable[..., Any]:
        """A ``process_request`` hook that applies this rule, then viser's own ``inner``."""

        def process_request(connection: Any, request: Any) -> Any:
            headers, path = request.headers, request.path
            page = urlsplit(path).path in ("", "/", "/index.html")
            socket = (headers.get("Upgrade") or "").lower() == "websocket"
            if socket or page:
                reason = self.refusal(headers, path)
                if reason is not None:
                    logger.warning("refused a %s: %s", "websocket" if socket else "page", reason)
                    text = (
                        "This workbench answers only its own page: open the URL that "
                        "`workbench serve` printed (it carries ?token=...).\n"
                    )
                    return connection.respond(http.HTTPStatus.FORBIDDEN, text)
            response = inner(connection, request) if inner is not None else None
            if page and response is not None and self.token is not None:
                response.headers["Set-Cookie"] = (
                    f"{self.cookie_name}={self.token}; Path=/; HttpOnly; SameSite=Strict"
                )
                response.headers["Cache-Control"] = "no-store"
                response.headers["Referrer-Policy"] = "no-referrer"
            return response

        return process_request


def guarded_server(access: Access, host: str, port: int, **kwargs: Any) -> viser.ViserServer:
    """A :class:`viser.ViserServer` on ``host:port`` whose handshakes ``access`` checks.

    viser starts its websockets server inside ``ViserServer.__init__`` (which returns once it
    listens) and passes its file server as ``process_request``; for the duration of that
    construction only, ``websockets.asyncio.server.serve`` is wrapped so that hook goes through
    :meth:`Access.wrap` first, and viser's banner (a URL without the token) is not printed.
    """
    import websockets.asyncio.server as ws_server

    original = ws_server.serve

    def serve(*args: Any, process_request: Any = None, **kw: Any) -> Any:
        return original(*args, process_request=access.wrap(process_request), **kw)

    # viser's start-up banner prints the URL without the token, which would only be refused.
    with _BUILD_LOCK, contextlib.redirect_stdout(io.StringIO()):
        ws_server.serve = serve  # type: ignore[assignment,misc]
        try:
            return viser.ViserServer(host=host, port=port, **kwargs)
        finally:
            ws_server.serve = original  # type: ignore[misc]
