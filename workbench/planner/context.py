"""What a planner is built with, and how it asks the model.

:class:`PlannerContext` is what every planner is built from (a :class:`PlannerFactory` takes
it and returns a planner). Every model call a planner makes goes through :class:`ModelCalls`:
it renders a prompt template (by name from the prompt library, or a template the planner
brings), attaches the frame for vision calls, and emits ``llm_request``, the streamed
``llm_chunk`` pieces and ``llm_response`` (or ``llm_failed``), naming the template and its
hash. That is what makes a planner's calls show in the browser and the transcript, and what
lets ``workbench replay`` answer them.
"""

from __future__ import annotations

import base64
import threading
from dataclasses import dataclass
from typing import Any, Protocol

import cv2

from workbench.core.errors import CancelledError, LLMError
from workbench.core.events import LLMChunk, LLMFailed, LLMRequest, LLMResponse
from workbench.core.types import Vocabulary
from workbench.llm.protocol import ChatModel, ChatRequest, ImagePart, Message, TextPart
from workbench.planner.protocol import (
    Emit,
    ExamplesProvider,
    Limits,
    LoopState,
    Planner,
    PlannerEnv,
    StepView,
)
from workbench.prompts import PromptLibrary, PromptTemplate


def encode_jpeg(rgb: Any, quality: int = 85) -> bytes:
    ok, buf = cv2.imencode(
        ".jpg", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_JPEG_QUALITY, quality]
    )
    if not ok:  # pragma: no cover - opencv always encodes a uint8 image
        raise ValueError("frame could not be encoded")
    return buf.tobytes()


def vocabulary_variables(vocab: Vocabulary) -> dict[str, str]:
    """The prompt variables every template may use: ``actions``, ``objects`` and ``rules``."""
    return {
        "actions": ", ".join(vocab.actions),
        "objects": ", ".join(vocab.object_types),
        "rules": vocab.rules.strip() or "(none)",
    }


@dataclass(frozen=True)
class PlannerContext:
    """Everything a planner is built with for one episode (the runner and the evaluations make it)."""

    model: ChatModel
    prompts: PromptLibrary
    env: PlannerEnv
    """The world: its vocabulary, and ``execute`` (success and the camera's frame, never the
    simulator's reason for a failure)."""
    emit: Emit
    limits: Limits = Limits()
    vision_model: ChatModel | None = None
    """For the calls that carry a frame; ``model`` when ``None``."""
    cancel: threading.Event | None = None
    """Set when the person stops the episode; model calls then raise ``CancelledError``."""
    examples: ExamplesProvider | None = None
    """Retrieved solved examples, for planners that declare ``needs_examples``."""

    def calls(self, state: LoopState) -> ModelCalls:
        """A :class:`ModelCalls` that counts its calls and tokens into ``state``."""
        return ModelCalls(self, state)


class PlannerFactory(Protocol):
    """What the planner registry holds: a callable that builds a planner for one episode.

    A planner class whose ``__init__`` takes the context is one; so is any callable with the
    same signature. Two optional attributes tell the workbench more: ``description`` (one line,
    shown in the browser's Planner menu) and ``needs_examples`` (the planner reads
    ``context.examples``, the few-shot retriever's examples, so callers must provide them).
    """

    def __call__(self, context: PlannerContext) -> Planner: ...


class ModelCalls:
    """A planner's model calls: render, ask, and emit the request, the stream and the answer.

    Args:
        context: the planner's context (model, prompts, event sink, cancel).
        state: where the answered calls and their tokens are counted.
    """

    def __init__(self, context: PlannerContext, state: LoopState) -> None:
        self.context = context
        self.state = state
        self.domain = context.env.vocabulary().kind
        self._call_id = 0

    def __call__(
        self,
        purpose: str,
        template: str | PromptTemplate,
        variables: dict[str, str],
        view: StepView | None = None,
    ) -> str:
        """The model's answer to ``template`` rendered with ``variables`` (and ``view``'s frame).

        Args:
            purpose: what the call is for (``std``, ``tp``, ``validity``, ``feedback``,
                ``replan``, or a planner's own); the browser groups calls by it.
            template: a template name in the prompt library, or a template the planner brings
                (:func:`workbench.prompts.parse_template`).
            variables: values for the placeholders; those the template does not use are dropped.
            view: a step's outcome whose frame goes with the prompt (a vision call).
        """
        ctx = self.context
        tpl = ctx.prompts.get(template) if isinstance(template, str) else template
        wanted = {k: v for k, v in variables.items() if k in tpl.placeholders}
        text = tpl.render(wanted)
        content: list[TextPart | ImagePart] = [TextPart(text=text)]
        logged: list[dict[str, Any]] = [{"role": "user", "text": text}]
        if view is not None:
            jpeg = base64.b64encode(encode_jpeg(view.observation.rgb)).decode("ascii")
            content.append(ImagePart(jpeg_b64=jpeg, detections=view.observation.detections))
            logged.append({"role": "user", "image": view.frame_path or "(frame)"})
        request = ChatRequest(
            purpose=purpose,
            template=tpl.name,
            template_hash=tpl.hash,
            messages=[Message(role="user", content=content)],
            inputs=wanted,
            vision=view is not None,
            domain=self.domain,
        )
        model = (ctx.vision_model or ctx.model) if view is not None else ctx.model
        self._call_id += 1
        call_id = self._call_id
        ctx.emit(
            LLMRequest(
                call_id=call_id,
                purpose=purpose,
                template=tpl.name,
                template_hash=tpl.hash,
                model=model.name,
                inputs=wanted,
                messages=logged,
            )
        )

        def on_chunk(piece: str) -> None:
            ctx.emit(LLMChunk(call_id=call_id, purpose=purpose, text=piece))

        try:
            completion = model.generate(request, on_chunk=on_chunk, cancel=ctx.cancel)
        except (LLMError, CancelledError) as e:
            ctx.emit(LLMFailed(call_id=call_id, purpose=purpose, error=str(e)))
            raise
        self.state.llm_calls += 1
        self.state.tokens += completion.usage.total_tokens
        ctx.emit(
            LLMResponse(
                call_id=call_id,
                purpose=purpose,
                text=completion.text,
                model=completion.model or model.name,
                prompt_tokens=completion.usage.prompt_tokens,
                completion_tokens=completion.usage.completion_tokens,
                tokens_estimated=completion.usage.estimated,
                latency_s=completion.latency_s,
                cached=completion.cached,
                cost_usd=completion.cost_usd,
            )
        )
        return completion.text
