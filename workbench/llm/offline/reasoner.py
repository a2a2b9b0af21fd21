"""The offline reasoner: a deterministic, rule-based chat model for the Socratic Planner's prompts.

It answers each prompt template from the variables the prompt was rendered from
(``request.inputs``) and, for the vision calls, from the detections attached to the images —
exactly what a real model would be shown, and nothing of the simulator's hidden state. Answers
stream in small pieces like a real provider's; the same request always gets the same text.
"""

from __future__ import annotations

import re
import threading
import time
from collections.abc import Callable
from typing import Any

from workbench.core.errors import CancelledError
from workbench.core.types import Detection
from workbench.language import affordances as af
from workbench.language.interpret import TaskAnalysis, interpret
from workbench.llm.offline import tabletop
from workbench.llm.offline.canonical import render_plan
from workbench.llm.offline.fewshot import imitate, read_examples
from workbench.llm.offline.planning import KNIFE_HABITS, build_plan
from workbench.llm.offline.replan import revise
from workbench.llm.offline.selfqa import read_qa, write_cot, write_std
from workbench.llm.offline.vision import feedback_text, look, validity_text
from workbench.llm.protocol import (
    ChatModel,
    ChatRequest,
    ChunkCallback,
    Completion,
    ImagePart,
    Usage,
    estimate_tokens,
)

TEMPLATES: tuple[str, ...] = (
    "std",
    "cot",
    "tp",
    "tp_nostd",
    "tp_fewshot",
    "validity",
    "feedback",
    "replan",
)
"""The prompt templates the reasoner can answer."""

_PURPOSE_DEFAULT = {
    "std": "std",
    "tp": "tp",
    "validity": "validity",
    "feedback": "feedback",
    "replan": "replan",
}
_CHUNK = re.compile(r"\S+\s*|\s+")


def object_types(inputs: dict[str, Any]) -> list[str]:
    """The scene's vocabulary from the rendered ``objects`` variable (ALFRED's when absent)."""
    raw = str(inputs.get("objects", "") or "")
    types = [
        t.strip() for t in re.split(r"[,\n]", raw) if t.strip() and not t.strip().startswith("(")
    ]
    return types or list(af.ALFRED_TYPES)


def detections(request: ChatRequest) -> list[Detection]:
    """Every detection attached to the request's images."""
    return [
        d
        for msg in request.messages
        for part in msg.content
        if isinstance(part, ImagePart)
        for d in part.detections
    ]


class OfflineReasoner(ChatModel):
    """Answers the Socratic Planner's prompts by rule, offline and deterministically.

    Args:
        chunk_delay_s: Seconds to sleep between streamed chunks (0 for tests and batch runs;
            a few hundredths make streaming visible in the browser).
        words_per_chunk: How many words each streamed chunk carries.
        knife_habit: Where plans lay the knife down after slicing: ``feasible`` (only where a
            knife is accepted, so plans run in the simulator) or ``expert`` (the ALFRED expert's
            habit, e.g. into the fridge before cooling; for plan-accuracy studies).
    """

    provider = "offline"
    model = "socratic-rules-v1"

    def __init__(
        self, chunk_delay_s: float = 0.0, words_per_chunk: int = 3, knife_habit: str = "feasible"
    ) -> None:
        if knife_habit not in KNIFE_HABITS:
            raise ValueError(
                f"knife_habit must be one of {', '.join(KNIFE_HABITS)}, not {knife_habit!r}"
            )
        self.knife_habit = knife_habit
        if chunk_delay_s < 0:
            raise ValueError("chunk_delay_s must be >= 0")
        if words_per_chunk < 1:
            raise ValueError("words_per_chunk must be >= 1")
        self.chunk_delay_s = float(chunk_delay_s)
        self.words_per_chunk = int(words_per_chunk)
        self._answers: dict[str, Callable[[ChatRequest], str]] = {
            "std": self._std,
            "cot": self._cot,
            "tp": self._tp,
            "tp_nostd": self._tp_nostd,
            "tp_fewshot": self._tp_fewshot,
            "validity": self._validity,
            "feedback": self._feedback,
            "replan": self._replan,
        }

    def config(self) -> dict[str, Any]:
        return {
            **super().config(),
            "chunk_delay_s": self.chunk_delay_s,
            "words_per_chunk": self.words_per_chunk,
            "knife_habit": self.knife_habit,
        }

    # -- the protocol ----------------------------------------------------------------------
    def generate(
        self,
        request: ChatRequest,
        on_chunk: ChunkCallback | None = None,
        cancel: threading.Event | None = None,
    ) -> Completion:
        start = time.perf_counter()
        _check(cancel)
        text = self.answer(request)
        for piece in self.chunks(text):
            _check(cancel)
            if on_chunk is not None:
                on_chunk(piece)
            if self.chunk_delay_s:
                time.sleep(self.chunk_delay_s)
        _check(cancel)
        prompt = "\n".join(m.plain_text() for m in request.messages)
        usage = Usage(
            prompt_tokens=estimate_tokens(prompt),
            completion_tokens=estimate_tokens(text),
            estimated=True,
        )
        return Completion(
            text=text, usage=usage, latency_s=time.perf_counter() - start, model=self.name
        )

    def chunks(self, text: str) -> list[str]:
        """``text`` in streaming pieces of a few words; they concatenate back to ``text``."""
        tokens = _CHUNK.findall(text)
        n = self.words_per_chunk
        return ["".join(tokens[i : i + n]) for i in range(0, len(tokens), n)]

    def answer(self, request: ChatRequest) -> str:
        """The full answer text for ``request`` (no streaming), read as its domain reads."""
        readings: dict[str, Callable[[ChatRequest], str]] = {
            "household": self._household_answer,
            "tabletop": _tabletop_answer,
        }
        reading = readings.get(request.domain)
        if reading is None:
            return (
                f"I cannot answer this prompt: the offline reasoner reads "
                f"{' and '.join(readings)} scenes, not {request.domain!r} ones."
            )
        return reading(request)

    def _household_answer(self, request: ChatRequest) -> str:
        handler = self._answers.get(request.template)
        if handler is None:
            fallback = _PURPOSE_DEFAULT.get(request.purpose)
            if fallback == "tp":
                fallback = (
                    "tp_fewshot"
                    if "examples" in request.inputs
                    else "tp"
                    if "qa" in request.inputs
                    else "tp_nostd"
                )
            handler = self._answers.get(fallback or "")
        if handler is None:
            return (
                f"I cannot answer this prompt: the offline reasoner knows the templates "
                f"{', '.join(TEMPLATES)}, not {request.template!r} (purpose {request.purpose!r})."
            )
        return handler(request)

    # -- one method per template -----------------------------------------------------------
    @staticmethod
    def _instruction(request: ChatRequest) -> str:
        return str(request.inputs.get("instruction", "") or "").strip()

    def _std(self, request: ChatRequest) -> str:
        types = object_types(request.inputs)
        return write_std(interpret(self._instruction(request), types), types, self.knife_habit)

    def _cot(self, request: ChatRequest) -> str:
        types = object_types(request.inputs)
        return write_cot(interpret(self._instruction(request), types), types, self.knife_habit)

    def _tp(self, request: ChatRequest) -> str:
        types = object_types(request.inputs)
        analysis = read_qa(
            str(request.inputs.get("qa", "") or ""), self._instruction(request), types
        )
        steps = build_plan(analysis, types, _actions(request.inputs), self.knife_habit)
        return _plan_answer(steps, analysis, types)

    def _tp_nostd(self, request: ChatRequest) -> str:
        types = object_types(request.inputs)
        analysis = interpret(self._instruction(request), types)
        steps = build_plan(analysis, types, _actions(request.inputs), self.knife_habit)
        return _plan_answer(steps, analysis, types)

    def _tp_fewshot(self, request: ChatRequest) -> str:
        """Imitate the first solved example of the same kind (objects substituted); with none,
        plan zero-shot from the instruction."""
        types = object_types(request.inputs)
        analysis = interpret(self._instruction(request), types)
        examples = read_examples(str(request.inputs.get("examples", "") or ""))
        steps = imitate(analysis, examples, types)
        if steps is None:
            steps = build_plan(analysis, types, _actions(request.inputs), self.knife_habit)
        return _plan_answer(steps, analysis, types)

    def _validity(self, request: ChatRequest) -> str:
        seen = look(
            str(request.inputs.get("subgoal", "")),
            str(request.inputs.get("held", "")),
            detections(request),
        )
        return validity_text(seen)

    def _feedback(self, request: ChatRequest) -> str:
        dets = detections(request)
        seen = look(
            str(request.inputs.get("subgoal", "")), str(request.inputs.get("held", "")), dets
        )
        knives = [d.type for d in dets if d.type in af.KNIVES and not d.attributes.get("held")]
        return feedback_text(seen, knives, _meant_for(request, seen.target, dets))

    def _replan(self, request: ChatRequest) -> str:
        inp = request.inputs
        steps = revise(
            str(inp.get("plan", "")),
            str(inp.get("failed_index", "1")),
            str(inp.get("feedback", "")),
            str(inp.get("observed", "")),
            str(inp.get("subgoal", "")),
            str(inp.get("completed", "")),
            str(inp.get("validity", "")),
        )
        return render_plan(steps) if steps else "No steps remain: the task is complete."


def _tabletop_answer(request: ChatRequest) -> str:
    """The UR5e tabletop's answer (:mod:`workbench.llm.offline.tabletop`)."""
    dets = detections(request)
    name = request.template
    if name not in TEMPLATES:
        name = _PURPOSE_DEFAULT.get(request.purpose, "")
        if name == "tp":
            name = "tp" if "qa" in request.inputs else "tp_nostd"
    return tabletop.answer(name, request.inputs, dets)


def _actions(inputs: dict[str, Any]) -> list[str] | None:
    raw = str(inputs.get("actions", "") or "")
    acts = [a.strip() for a in raw.split(",") if a.strip()]
    return acts or None


def _plan_answer(steps: list, analysis: TaskAnalysis, types: list[str]) -> str:
    if not steps:
        if analysis.declined:
            return f"I cannot make a plan: {analysis.declined}."
        return (
            "I cannot make a plan: the instruction names no object of this scene that I can act on."
        )
    missing = analysis.lacking([n for sg in steps for n in (sg.object, sg.receptacle)], types)
    if missing:
        return f"I cannot make a plan: there is no {' and no '.join(missing)} in this scene."
    used = next((sg for sg in steps if {sg.object, sg.receptacle} & set(analysis.forbidden)), None)
    if used is not None:
        what = next(t for t in analysis.forbidden if t in (used.object, used.receptacle))
        return (
            f"I cannot make a plan: the instruction rules out the {what}, and the task needs it"
            f" ({used})."
        )
    return render_plan(steps)


def _check(cancel: threading.Event | None) -> None:
    if cancel is not None and cancel.is_set():
        raise CancelledError("the offline reasoner was cancelled")


def _meant_for(request: ChatRequest, receptacle: str, dets: list[Detection]) -> frozenset[str]:
    """The object types the instruction wants in ``receptacle`` (read from the instruction)."""
    instruction = str(request.inputs.get("instruction", ""))
    if not instruction or not receptacle:
        return frozenset()
    types = sorted(set(af.ALFRED_TYPES) | {d.type for d in dets})
    a = interpret(instruction, types)
    if a.parent_target != receptacle:
        return frozenset()
    return frozenset({a.target, *a.also})
