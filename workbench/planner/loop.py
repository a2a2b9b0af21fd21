"""Algorithm 1 of the Socratic Planner, as a loop that can be stepped.

``decompose_and_plan`` runs STD and the Task Planner; each ``step`` executes one subgoal and,
when it fails, runs Vision-based Socratic Re-planning: the validity check on the frame, then
either a redo (the target is visible, observed, and the action looks feasible) or feedback and
a re-plan that replaces the plan from the failed step on. Execution resumes at the revised step.

The loop reaches the world only through :class:`PlannerEnv`: it learns whether a step succeeded
and what the camera sees, never the simulator's reason for a failure.
"""

from __future__ import annotations

import base64
import difflib
import re
import threading
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol

import cv2

from workbench.core.errors import CancelledError, ConfigError, LLMError, PlanParseError
from workbench.core.events import (
    Feedback,
    LLMChunk,
    LLMFailed,
    LLMRequest,
    LLMResponse,
    Notice,
    PlanEvent,
    QAEvent,
    Redo,
    Revision,
    ValidityVerdict,
)
from workbench.core.types import Observation, Plan, QAPair, Subgoal, Vocabulary
from workbench.llm.protocol import ChatModel, ChatRequest, ImagePart, Message, TextPart
from workbench.planner.grounding import Grounder
from workbench.planner.parsing import ParsedPlan, parse_plan, parse_qa, parse_verdict
from workbench.planner.variants import Variant
from workbench.prompts import PromptLibrary

Emit = Callable[[Any], None]
ExamplesProvider = Callable[[str], str]
"""Instruction → the solved examples to show the Task Planner, as prompt text (few-shot variants)."""

_NOTHING_LEFT = re.compile(
    r"\b(no (more |further )?(steps?|subgoals?) (remain|left|are needed)|nothing (is )?left to do|"
    r"task is (already )?(complete|done|finished))\b",
    re.I,
)


@dataclass(frozen=True)
class Limits:
    """Bounds that turn a stuck episode into a clean failure."""

    max_retries: int = 2
    """Redos of one subgoal after a *valid* verdict before re-planning instead."""
    max_replans: int = 8
    max_steps: int = 80
    """Subgoal executions in all (successful or not)."""
    max_failures: int = 10
    """Failed executions in all (ALFRED ends an episode after 10 failed actions)."""


@dataclass
class StepView:
    """What the planner learns from executing a subgoal."""

    success: bool
    observation: Observation
    frame_path: str | None = None


class PlannerEnv(Protocol):
    """The world as the planner may see it (the runner adapts a :class:`World` to this)."""

    def vocabulary(self) -> Vocabulary: ...

    def execute(
        self, subgoal: Subgoal, index: int, attempt: int, plan_version: int
    ) -> StepView: ...


def encode_jpeg(rgb: Any, quality: int = 85) -> bytes:
    ok, buf = cv2.imencode(
        ".jpg", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_JPEG_QUALITY, quality]
    )
    if not ok:  # pragma: no cover - opencv always encodes a uint8 image
        raise ValueError("frame could not be encoded")
    return buf.tobytes()


@dataclass
class LoopState:
    instruction: str = ""
    plan: Plan | None = None
    index: int = 0
    qa: list[QAPair] = field(default_factory=list)
    observed: set[str] = field(default_factory=set)
    held: str | None = None
    attempt: int = 1
    replans: int = 0
    redos: int = 0
    steps: int = 0
    failures: int = 0
    llm_calls: int = 0
    tokens: int = 0
    finished: bool = False
    completed: bool = False
    stop_reason: str = ""
    completed_steps: list[Subgoal] = field(default_factory=list)


class SocraticLoop:
    """One episode of the Socratic Planner over a :class:`PlannerEnv`."""

    def __init__(
        self,
        model: ChatModel,
        prompts: PromptLibrary,
        variant: Variant,
        env: PlannerEnv,
        emit: Emit,
        limits: Limits | None = None,
        vision_model: ChatModel | None = None,
        cancel: threading.Event | None = None,
        examples: ExamplesProvider | None = None,
    ) -> None:
        if variant.examples and examples is None:
            raise ConfigError(
                f"variant {variant.id!r} shows the Task Planner retrieved examples: "
                "give the loop an examples provider"
            )
        self.examples = examples
        self.model = model
        self.vision_model = vision_model or model
        self.prompts = prompts
        self.variant = variant
        self.env = env
        self.emit = emit
        self.limits = limits or Limits()
        self.cancel = cancel
        self.vocab = env.vocabulary()
        self.grounder = Grounder(self.vocab.object_types)
        self.state = LoopState()
        self._call_id = 0

    # -- LLM calls -------------------------------------------------------------------------
    def _base_vars(self) -> dict[str, str]:
        return {
            "actions": ", ".join(self.vocab.actions),
            "objects": ", ".join(self.vocab.object_types),
            "rules": self.vocab.rules.strip() or "(none)",
        }

    def _call(
        self,
        purpose: str,
        template: str,
        variables: dict[str, str],
        view: StepView | None = None,
    ) -> str:
        tpl = self.prompts.get(template)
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
            domain=self.vocab.kind,
        )
        model = self.vision_model if view is not None else self.model
        self._call_id += 1
        call_id = self._call_id
        self.emit(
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
            self.emit(LLMChunk(call_id=call_id, purpose=purpose, text=piece))

        try:
            completion = model.generate(request, on_chunk=on_chunk, cancel=self.cancel)
        except (LLMError, CancelledError) as e:
            self.emit(LLMFailed(call_id=call_id, purpose=purpose, error=str(e)))
            raise
        self.state.llm_calls += 1
        self.state.tokens += completion.usage.total_tokens
        self.emit(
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

    # -- planning --------------------------------------------------------------------------
    def decompose_and_plan(self, instruction: str) -> Plan:
        """STD (unless the variant skips it) and the Task Planner: the initial plan."""
        st = self.state
        st.instruction = instruction
        variables = {"instruction": instruction, **self._base_vars()}
        qa_text = ""
        if self.variant.decompose_template:
            qa_text = self._call("std", self.variant.decompose_template, variables)
            st.qa = parse_qa(qa_text)
            self.emit(QAEvent(source="std", pairs=st.qa, raw=qa_text))
            if self.variant.decompose_template == "std" and not st.qa:
                self.emit(
                    Notice(
                        level="warning",
                        message="no question-answer pairs could be read from the decomposer's reply",
                    )
                )
        variables["qa"] = qa_text.strip() or "(none)"
        if self.examples is not None:
            variables["examples"] = self.examples(instruction).strip() or "(no examples)"
        reply = self._call("tp", self.variant.plan_template, variables)
        parsed = parse_plan(reply, self.vocab.actions, self.grounder)
        plan = Plan(version=1, subgoals=parsed.subgoals, reason="initial plan")
        st.plan = plan
        self.emit(
            PlanEvent(
                plan=plan, changes=[f"+ {sg}" for sg in plan.subgoals], warnings=parsed.warnings
            )
        )
        return plan

    # -- execution -------------------------------------------------------------------------
    def _finish(self, completed: bool, reason: str) -> None:
        self.state.finished = True
        self.state.completed = completed
        self.state.stop_reason = reason

    def step(self) -> bool:
        """Execute the current subgoal (with VSR on failure). Returns False once finished."""
        st = self.state
        if st.finished:
            return False
        if st.plan is None:
            raise RuntimeError("step() before decompose_and_plan()")
        if st.index >= len(st.plan.subgoals):
            self._finish(True, "plan completed")
            return False
        if st.steps >= self.limits.max_steps:
            self._finish(False, f"step limit reached ({self.limits.max_steps})")
            return False
        if self.cancel is not None and self.cancel.is_set():
            raise CancelledError("stopped by the person")
        sg = st.plan.subgoals[st.index]
        view = self.env.execute(sg, st.index, st.attempt, st.plan.version)
        st.steps += 1
        st.observed |= view.observation.visible_types
        if view.success:
            self._advance(sg)
            if st.index >= len(st.plan.subgoals):
                self._finish(True, "plan completed")
            return not st.finished
        st.failures += 1
        if st.failures >= self.limits.max_failures:
            self._finish(False, f"too many failed steps ({st.failures})")
            return False
        if not self.variant.vsr:
            # Static planning: nothing looks at the failure; the next subgoal follows.
            st.index += 1
            st.attempt = 1
            if st.index >= len(st.plan.subgoals):
                self._finish(False, "plan ended with failed steps")
            return not st.finished
        self._replan_or_redo(sg, view)
        return not st.finished

    def _advance(self, sg: Subgoal) -> None:
        st = self.state
        if sg.action == "Pickup":
            st.held = sg.object
        elif sg.action == "Put":
            st.held = None
        st.completed_steps.append(sg)
        st.index += 1
        st.attempt = 1

    def _held_text(self) -> str:
        return self.state.held or "nothing"

    def _replan_or_redo(self, sg: Subgoal, view: StepView) -> None:
        st = self.state
        assert st.plan is not None
        common = {"instruction": st.instruction, "subgoal": str(sg), "held": self._held_text()}
        v_text = self._call("validity", "validity", common, view)
        verdict = parse_verdict(v_text)
        in_observed = sg.object in st.observed
        self.emit(
            ValidityVerdict(
                index=st.index,
                subgoal=sg,
                target_visible=verdict.target_visible,
                feasible=verdict.feasible,
                valid=verdict.valid,
                reason=verdict.reason,
                object_observed=in_observed,
                frame_path=view.frame_path,
                raw=v_text,
            )
        )
        if in_observed and verdict.valid and st.attempt <= self.limits.max_retries:
            st.attempt += 1
            st.redos += 1
            self.emit(Redo(index=st.index, subgoal=sg, attempt=st.attempt))
            return
        if st.replans >= self.limits.max_replans:
            self._finish(False, f"re-plan limit reached ({self.limits.max_replans})")
            return
        f_text = self._call(
            "feedback",
            "feedback",
            {**common, "validity": v_text.strip(), "actions": ", ".join(self.vocab.actions)},
            view,
        )
        pairs = parse_qa(f_text)
        self.emit(
            Feedback(
                index=st.index, subgoal=sg, pairs=pairs, raw=f_text, frame_path=view.frame_path
            )
        )
        remaining_old = st.plan.subgoals[st.index :]
        variables = {
            **self._base_vars(),
            "instruction": st.instruction,
            "plan": st.plan.render(),
            "completed": "\n".join(
                f"{i}. {s}" for i, s in enumerate(st.plan.subgoals[: st.index], 1)
            )
            or "(none)",
            "failed_index": str(st.index + 1),
            "subgoal": str(sg),
            "validity": v_text.strip(),
            "feedback": f_text.strip(),
            "observed": ", ".join(sorted(st.observed)) or "(nothing yet)",
        }
        reply = self._call("replan", "replan", variables)
        try:
            parsed = parse_plan(reply, self.vocab.actions, self.grounder)
        except PlanParseError as e:
            if not _NOTHING_LEFT.search(reply):
                self.emit(Notice(level="error", message=f"re-plan unusable: {e}"))
                self._finish(False, "re-plan output unusable")
                return
            parsed = ParsedPlan([], ["the re-planner says no steps remain"])
        st.replans += 1
        new_plan = Plan(
            version=st.plan.version + 1,
            subgoals=st.plan.subgoals[: st.index] + parsed.subgoals,
            reason=f"re-plan after step {st.index + 1} ({sg}) failed",
        )
        changes = describe_changes(remaining_old, parsed.subgoals, offset=st.index)
        self.emit(
            Revision(
                index=st.index,
                from_version=st.plan.version,
                to_version=new_plan.version,
                changes=changes,
            )
        )
        st.plan = new_plan
        st.attempt = 1
        self.emit(
            PlanEvent(
                plan=new_plan, changes=changes, start_index=st.index, warnings=parsed.warnings
            )
        )
        if st.index >= len(new_plan.subgoals):
            self._finish(True, "plan completed")

    def run(self, should_stop: Callable[[], bool] | None = None) -> LoopState:
        """Step until finished (or until ``should_stop`` says so between steps)."""
        while self.step():
            if should_stop is not None and should_stop():
                break
        return self.state


def describe_changes(old: list[Subgoal], new: list[Subgoal], offset: int = 0) -> list[str]:
    """Human-readable edits from ``old`` to ``new`` (1-based step numbers)."""
    a = [str(s) for s in old]
    b = [str(s) for s in new]
    out: list[str] = []
    for op, i1, i2, j1, j2 in difflib.SequenceMatcher(a=a, b=b, autojunk=False).get_opcodes():
        if op == "equal":
            continue
        if op == "insert":
            out.extend(f"inserted {b[j]} as step {offset + j + 1}" for j in range(j1, j2))
        elif op == "delete":
            out.extend(f"removed {a[i]} (was step {offset + i + 1})" for i in range(i1, i2))
        else:
            out.append(
                f"replaced {', '.join(a[i1:i2])} with {', '.join(b[j1:j2])} at step {offset + j1 + 1}"
            )
    return out or ["no change"]
