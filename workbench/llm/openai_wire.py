"""The OpenAI chat-completions wire format: the request body, and the pieces of an answer.

Requests carry messages as a plain string when a message is text only and as ``text`` and
``image_url`` content parts when it carries a frame; the detections that travel with a frame
stay behind. Answers are read leniently (content as a string or as text parts, usage only when
it is well formed) because the servers that speak this format differ in the details.
"""

from __future__ import annotations

import json
from typing import Any

from workbench.llm.protocol import ImagePart, Message, TextPart, Usage, estimate_tokens

IMAGE_TOKEN_ESTIMATE = 85
"""Prompt tokens assumed per image when the server reports no usage (OpenAI's low-detail cost)."""


def payload(
    messages: list[Message],
    model: str,
    temperature: float,
    max_tokens: int | None,
    stream: bool,
    stream_options: bool,
) -> dict[str, Any]:
    """The request body; ``stream_options`` asks a streaming server to report usage."""
    body: dict[str, Any] = {
        "model": model,
        "messages": [wire_message(m) for m in messages],
        "temperature": temperature,
        "stream": stream,
    }
    if max_tokens is not None:
        body["max_tokens"] = max_tokens
    if stream and stream_options:
        body["stream_options"] = {"include_usage": True}
    return body


def dumps(body: dict[str, Any]) -> bytes:
    """``body`` as compact UTF-8 JSON."""
    return json.dumps(body, ensure_ascii=False, separators=(",", ":")).encode("utf-8")


def wire_message(message: Message) -> dict[str, Any]:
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


def estimate_prompt_tokens(messages: list[Message]) -> int:
    """Prompt tokens for a server that reports no usage."""
    total = 0
    for message in messages:
        for part in message.content:
            if isinstance(part, TextPart):
                total += estimate_tokens(part.text)
            else:
                total += IMAGE_TOKEN_ESTIMATE
    return total


def content_text(content: Any) -> str | None:
    """The text of a message's ``content``; ``None`` when it is not text."""
    if content is None:
        return ""
    if isinstance(content, str):
        return content
    if isinstance(content, list):
        texts = [p.get("text") for p in content if isinstance(p, dict) and p.get("type") == "text"]
        if all(isinstance(t, str) for t in texts):
            return "".join(texts)
    return None


def usage(raw: Any) -> Usage | None:
    """The reported token counts; ``None`` when absent or not well formed."""
    if not isinstance(raw, dict):
        return None
    prompt, completion = raw.get("prompt_tokens"), raw.get("completion_tokens")
    if not isinstance(prompt, int) or not isinstance(completion, int):
        return None
    if prompt < 0 or completion < 0:
        return None
    return Usage(prompt_tokens=prompt, completion_tokens=completion)
