"""Algorithm 1 of the Socratic Planner, as a loop that can be stepped.

``decompose_and_plan`` runs STD and the Task Planner; each ``step`` executes one subgoal and,
when it fails, runs Vision-based Socratic Re-planning: the validity check on the frame, then
either a redo (the target is visible, observed, and the action looks feasible) or feedback and
a re-plan that replaces the plan from the failed step on. Execution resumes at the revised step.
A revision that repeats the failed step while the verdict's reason still holds (nothing before
the repeat bears on it, :mod:`workbench.planner.repeats`) is refused, and the episode ends
saying so.

The loop reaches the world only through :class:`PlannerEnv`: it learns whether a step succeeded
and what the camera sees, never the simulator's reason for a failure.
"""

from __future__ import annotations

import difflib
import re
import threading
from collections.abc import Callable

from workbench.core.errors import CancelledError, ConfigError, PlanParseError
from workbench.core.events import (
    Feedback,
    Notice,
    PlanEvent,
    QAEvent,
    Redo,
    Revision,
    ValidityVerdict,
)
from workbench.core.types import Plan, Subgoal
from workbench.llm.protocol import ChatModel
from workbench.planner.context import PlannerContext, encode_jpeg, vocabulary_variables
from workbench.planner.grounding import Grounder
from workbench.planner.parsing import ParsedPlan, parse_plan, parse_qa, parse_verdict
from workbench.planner.protocol import (
    Emit,
    ExamplesProvider,
    Limits,
    LoopState,
    PlannerEnv,
    StepView,
)
from workbench.planner.repeats import blocked_repeat, refused_repeat
from workbench.planner.variants import Variant
from workbench.prompts import PromptLibrary

__all__ = [
    "Emit",
    "ExamplesProvider",
    "Limits",
    "LoopState",
    "PlannerEnv",
    "SocraticLoop",
    "StepView",
    "describe_changes",
    "encode_jpeg",
]

_NOTHING_LEFT = re.compile(
    r"\b(no (more |further )?(steps?|subgoals?) (remain|left|are needed)|nothing (is )?left to do|"
    r"task is (already )?(complete|done|finished))\b",
    re.I,
)


class SocraticLoop:
    """One episode of the Socratic Planner over a :class:`PlannerEnv` (a :class:`Planner`)."""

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
        self.context = PlannerContext(
            model, prompts, env, emit, limits or Limits(), vision_model, cancel, examples
        )
        self.examples = examples
        self.model = model
        self.vision_model = vision_model or model
        self.prompts = prompts
        self.variant = variant
        self.env = env
        self.emit = emit
        self.limits = self.context.limits
        self.cancel = cancel
        self.vocab = env.vocabulary()
        self.grounder = Grounder(self.vocab.object_types)
        self.state = LoopState()
        self._call = self.context.calls(self.state)

    @classmethod
    def from_context(cls, context: PlannerContext, variant: Variant) -> SocraticLoop:
        """The loop with ``variant``'s prompts, built from a planner context."""
        c = context
        return cls(
            c.model,
            c.prompts,
            variant,
            c.env,
            c.emit,
            c.limits,
            c.vision_model,
            c.cancel,
            c.examples,
        )

    def _base_vars(self) -> dict[str, str]:
        return vocabulary_variables(self.vocab)

    # -- planning --------------------------------------------------------------------------
    def plan(self, instruction: str) -> Plan:
        """The :class:`Planner` protocol's name for :meth:`decompose_and_plan`."""
        return self.decompose_and_plan(instruction)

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
        repeat = None
        if not verdict.valid:
            tried = st.unchanged_repeats.get(str(sg), 0)
            repeat = refused_repeat(sg, parsed.subgoals, bool(verdict.target_visible), tried)
            if repeat is None and blocked_repeat(sg, parsed.subgoals) is not None:
                st.unchanged_repeats[str(sg)] = tried + 1
        if repeat is not None:
            # the step failed for a stated reason, and nothing the revision does first changes it
            self.emit(
                Notice(
                    level="warning",
                    message=(
                        f"the revised plan repeats {sg} as its step {repeat + 1} with nothing"
                        f" before it that changes why it failed ({verdict.reason or 'invalid'});"
                        " the revision is refused"
                    ),
                )
            )
            self._finish(False, f"re-plan repeats {sg}, which failed for a reason that still holds")
            return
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
