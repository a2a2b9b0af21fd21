"""URLs as they may be shown: without credentials, and with secret query values masked.

A base URL may carry a password (``http://user:pw@host/v1``) or a key in its query
(``?api_key=...``). The HTTP request needs them; nothing that is written down or shown does.
:func:`redact_url` is the one place that decides what a shown URL looks like, and
:func:`redact_urls` applies it to every URL inside a report, a config or a message.
"""

from __future__ import annotations

import re
from typing import Any
from urllib.parse import parse_qsl, quote, urlsplit, urlunsplit

SECRET_QUERY_KEYS = frozenset(
    {
        "access_token",
        "api-key",
        "api_key",
        "apikey",
        "auth",
        "code",
        "key",
        "password",
        "secret",
        "sig",
        "signature",
        "token",
    }
)
"""Query parameters (compared in lower case) whose values are masked."""

REDACTED = "***"
"""What a masked value is shown as."""

_USERINFO = re.compile(r"\A([a-z][a-z0-9+.\-]*://)[^/?#]*@", re.IGNORECASE)
_URL_IN_TEXT = re.compile(r"\bhttps?://[^\s'\"<>`]+", re.IGNORECASE)


def secret_query_key(name: str) -> bool:
    """Whether a query parameter called ``name`` carries a secret."""
    name = name.lower()
    return name in SECRET_QUERY_KEYS or name.endswith(("_key", "_token", "_secret", "-key"))


def redact_url(url: str) -> str:
    """``url`` without ``user:password@`` and with secret query values shown as ``***``.

    Text without a scheme is returned as it is; a URL that cannot be taken apart safely loses
    its user info and its whole query rather than risk showing a secret.
    """
    try:
        parts = urlsplit(url)
        parts.port  # noqa: B018 - raises for a malformed port
    except ValueError:
        return _USERINFO.sub(r"\1", url).partition("?")[0]
    if not parts.scheme or not parts.netloc:
        return url
    netloc = parts.netloc.rpartition("@")[2]
    query = parts.query
    if query:
        try:
            pairs = parse_qsl(query, keep_blank_values=True, strict_parsing=True)
        except ValueError:
            query = ""
        else:
            if any(secret_query_key(k) for k, _ in pairs):
                query = "&".join(
                    f"{quote(k, safe='')}={REDACTED if secret_query_key(k) else quote(v, safe='')}"
                    for k, v in pairs
                )
    return urlunsplit((parts.scheme, netloc, parts.path, query, parts.fragment))


def redact_urls(value: Any) -> Any:
    """``value`` (JSON-like: dicts, lists, strings) with every URL in it passed through
    :func:`redact_url`; other values are returned unchanged, containers as copies."""
    if isinstance(value, str):
        if "://" not in value:
            return value
        return _URL_IN_TEXT.sub(lambda m: redact_url(m.group(0)), value)
    if isinstance(value, dict):
        return {k: redact_urls(v) for k, v in value.items()}
    if isinstance(value, list):
        return [redact_urls(v) for v in value]
    if isinstance(value, tuple):
        return tuple(redact_urls(v) for v in value)
    return value
