"""What a planner is, to the rest of the workbench: the :class:`Planner` protocol and its world.

A planner is built once per episode from a :class:`~workbench.planner.context.PlannerContext`
(the chat model, the prompts, the world as :class:`PlannerEnv`, the event sink, the limits), is
asked for a plan of the instruction, and is then stepped until it says it is finished. It keeps
its bookkeeping in a :class:`LoopState`, which the runner reads at the end of the episode (the
outcome, the plan, the counts) and the evaluations score. The Socratic loop is one planner;
:mod:`workbench.planner.api` says how to write and register another.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol, runtime_checkable

from workbench.core.types import Observation, Plan, QAPair, Subgoal, Vocabulary

Emit = Callable[[Any], None]
"""Where a planner sends its events (the session log; the evaluations keep what they score)."""
ExamplesProvider = Callable[[str], str]
"""Instruction → the solved examples to show the Task Planner, as prompt text (few-shot variants)."""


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


@dataclass
class LoopState:
    """A planner's bookkeeping for one episode; the runner reports it when the episode ends."""

    instruction: str = ""
    plan: Plan | None = None
    """The current plan (its last version); the report's ``plan``."""
    index: int = 0
    """The step of ``plan`` to execute next."""
    qa: list[QAPair] = field(default_factory=list)
    observed: set[str] = field(default_factory=set)
    """Every object type seen in a frame so far."""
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
    """Finished because the plan was carried out (the goal is then checked by the runner)."""
    stop_reason: str = ""
    completed_steps: list[Subgoal] = field(default_factory=list)
    unchanged_repeats: dict[str, int] = field(default_factory=dict)
    """Per step (its canonical text): how often a re-plan resumed with it unchanged after an
    invalid verdict (:mod:`workbench.planner.repeats`)."""


@runtime_checkable
class Planner(Protocol):
    """One episode of a planner over a :class:`PlannerEnv`.

    The runner calls :meth:`plan` once, then :meth:`step` until it returns ``False``; the
    plan-accuracy evaluation calls :meth:`plan` only. A planner executes subgoals only through
    ``context.env.execute`` and reports what it does as events through ``context.emit``
    (``PlanEvent`` for each plan version, the model calls by way of ``context.calls``), so the
    browser, the transcript, replay and the metrics see it like any other.
    """

    state: LoopState
    """Read by the runner at the end: ``completed``, ``stop_reason``, ``plan``, ``qa`` and the
    counts (``replans``, ``redos``, ``llm_calls``, ``tokens``)."""

    def plan(self, instruction: str) -> Plan:
        """The initial plan for ``instruction`` (emitted as a ``PlanEvent``, version 1)."""
        ...

    def step(self) -> bool:
        """Execute (at most) one subgoal; ``False`` once ``state.finished`` is set."""
        ...
