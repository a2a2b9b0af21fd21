"""One protocol for every chat-model provider: messages in, text chunks out, then text and usage.

A :class:`ChatRequest` carries the rendered messages a real model is sent *and* the inputs they
were rendered from (``inputs``), so that the offline reasoner can answer from exactly what a real
model would be told. Images travel as :class:`ImagePart` with the detections visible in that
frame; remote providers send only the JPEG.
"""

from __future__ import annotations

import threading
from abc import ABC, abstractmethod
from collections.abc import Callable
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from workbench.core.types import Detection


class TextPart(BaseModel):
    model_config = ConfigDict(extra="forbid")
    type: Literal["text"] = "text"
    text: str


class ImagePart(BaseModel):
    model_config = ConfigDict(extra="forbid")
    type: Literal["image"] = "image"
    jpeg_b64: str
    """The frame as base64 JPEG (sent to remote models as a data URL)."""
    detections: list[Detection] = Field(default_factory=list)
    """What is visible in this frame (derived from its pixels); the offline reasoner reads these."""


class Message(BaseModel):
    model_config = ConfigDict(extra="forbid")
    role: Literal["system", "user", "assistant"]
    content: list[TextPart | ImagePart]

    @classmethod
    def text(cls, role: Literal["system", "user", "assistant"], text: str) -> Message:
        return cls(role=role, content=[TextPart(text=text)])

    def plain_text(self) -> str:
        return "\n".join(p.text for p in self.content if isinstance(p, TextPart))


class ChatRequest(BaseModel):
    """One call: which template produced it, the rendered messages, and their inputs."""

    model_config = ConfigDict(extra="forbid")
    purpose: str
    """The loop's role for this call: ``std``, ``tp``, ``validity``, ``feedback``, ``replan``."""
    template: str
    template_hash: str
    messages: list[Message]
    inputs: dict[str, Any] = Field(default_factory=dict)
    """The template's variables as rendered (JSON-serialisable)."""
    temperature: float = 0.0
    max_tokens: int | None = None
    vision: bool = False
    """True for calls that carry a frame (validity, feedback)."""
    domain: str = "household"
    """The kind of scene the prompt is about (``household``, ``tabletop``), as its rules describe
    it: the offline reasoner reads the prompt with that domain's reading; other providers, which
    read the rendered text, ignore it."""


class Usage(BaseModel):
    model_config = ConfigDict(extra="forbid")
    prompt_tokens: int = 0
    completion_tokens: int = 0
    estimated: bool = False
    """True when the provider reported no usage and these are estimates."""

    @property
    def total_tokens(self) -> int:
        return self.prompt_tokens + self.completion_tokens


class Completion(BaseModel):
    model_config = ConfigDict(extra="forbid")
    text: str
    usage: Usage = Field(default_factory=Usage)
    latency_s: float = 0.0
    model: str = ""
    """``provider/model`` that answered."""
    cached: bool = False
    cost_usd: float | None = None


ChunkCallback = Callable[[str], None]


class ChatModel(ABC):
    """A chat model provider. Implementations must be safe to call from one thread at a time."""

    provider: str = ""
    model: str = ""

    @property
    def name(self) -> str:
        return f"{self.provider}/{self.model}"

    @abstractmethod
    def generate(
        self,
        request: ChatRequest,
        on_chunk: ChunkCallback | None = None,
        cancel: threading.Event | None = None,
    ) -> Completion:
        """Answer ``request``, calling ``on_chunk`` with each piece of text as it arrives.

        Raises:
            LLMError: the call failed; ``str(e)`` is a one-line reason without secrets.
            CancelledError: ``cancel`` was set before the answer was complete.
        """

    def config(self) -> dict[str, Any]:
        """What a session records to rebuild this provider (never a secret)."""
        return {"provider": self.provider, "model": self.model}

    def begin_episode(self) -> None:  # noqa: B027 - optional hook
        """An episode starts: a provider that follows a script (``replay``) rewinds it."""

    def close(self) -> None:  # noqa: B027 - optional hook
        """Release connections."""


def estimate_tokens(text: str) -> int:
    """A rough token count (about four characters a token) for providers that report none."""
    return max(1, (len(text) + 3) // 4) if text else 0
