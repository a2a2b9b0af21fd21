"""Turning model and simulator text into Markdown that shows exactly what was written.

viser renders Markdown with raw HTML enabled and unsanitised, so every piece of text that came
from a model, a prompt file or a session on disk goes through :func:`escape` before display.
"""

from __future__ import annotations

import re

_MD_SPECIAL = re.compile(r"([\\`*_{}\[\]()#+\-.!|~>])")
_LINE_HEAD = re.compile(
    r"^(\s*(?:[-*]\s*)?(?:Q(?:uestion)?\s*\d*|A(?:nswer)?\s*\d*|\d+)\s*[:.)])\s*(.*)$", re.I
)

STATUS_ICONS = {
    "pending": "○",
    "running": "▶",
    "done": "✅",
    "failed": "❌",
    "revised": "↺",
}


def escape(text: str) -> str:
    """Escape ``text`` so that Markdown and HTML show it literally (newlines are kept)."""
    text = text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    return _MD_SPECIAL.sub(r"\\\1", text)


def line_markdown(line: str) -> str:
    """One line of model output: ``Q1:``/``A1:``/``3.`` prefixes in bold, the rest escaped."""
    m = _LINE_HEAD.match(line)
    if m:
        return f"**{escape(m.group(1).strip())}** {escape(m.group(2))}"
    return escape(line)


def lines_markdown(text: str) -> str:
    """Several lines, each kept on its own line (Markdown hard breaks)."""
    return "  \n".join(line_markdown(x) for x in text.splitlines() if x.strip())


def code(text: str) -> str:
    """Inline code for subgoals and ids (backticks inside are dropped)."""
    return "`" + text.replace("`", "'") + "`"


def yes_no(value: bool | None) -> str:
    return "unknown" if value is None else "yes" if value else "no"


def shorten(text: str, n: int = 80) -> str:
    text = " ".join(text.split())
    return text if len(text) <= n else text[: n - 1] + "…"
