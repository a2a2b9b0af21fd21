"""Bring your own planner: everything a planner of your own needs, in one import.

The mental model. A planner is built once per episode from a :class:`PlannerContext`, asked
once for a plan (:meth:`Planner.plan`), then stepped (:meth:`Planner.step`) until it returns
``False``. It reaches the world only through ``context.env``: the scene's
:class:`~workbench.core.types.Vocabulary` and ``execute(subgoal, ...)``, which says whether the
step succeeded and shows the camera's frame, never why it failed. It asks the model through
``context.calls(state)``, which emits every request, streamed chunk and answer as events; it
emits a :class:`PlanEvent` for each plan version; it keeps its bookkeeping in ``state``
(a :class:`LoopState`), which the runner reports and the evaluations score. Do those four
things and the browser, the transcript, ``workbench replay`` and every ``workbench eval`` treat
it as they treat the Socratic Planner (:class:`SocraticLoop`, the reference implementation).

A minimal planner::

    from workbench.planner.api import (
        Grounder, LoopState, Plan, PlanEvent, PlannerContext, parse_plan, vocabulary_variables,
    )

    class OneShot:
        description = "Plans once from the instruction; executes the plan as written."

        def __init__(self, context: PlannerContext) -> None:
            self.context, self.state = context, LoopState()
            self.vocab = context.env.vocabulary()
            self.ask = context.calls(self.state)

        def plan(self, instruction: str) -> Plan:
            reply = self.ask("tp", "tp_nostd", {"instruction": instruction,
                                                **vocabulary_variables(self.vocab)})
            parsed = parse_plan(reply, self.vocab.actions, Grounder(self.vocab.object_types))
            self.state.plan = Plan(subgoals=parsed.subgoals, reason="initial plan")
            self.context.emit(PlanEvent(plan=self.state.plan))
            return self.state.plan

        def step(self) -> bool:
            st = self.state
            if st.index >= len(st.plan.subgoals):
                st.finished, st.completed = True, st.failures == 0
                st.stop_reason = "plan completed" if st.completed else "some steps failed"
                return False
            view = self.context.env.execute(st.plan.subgoals[st.index], st.index, 1, 1)
            st.steps, st.index = st.steps + 1, st.index + 1
            st.failures += not view.success
            return True

Register it by name with an entry point (``[project.entry-points."workbench.planners"]``,
``one-shot = "mypackage.planners:OneShot"``), or name it where it lives:
``workbench run --planner mypackage.planners:OneShot`` or
``--planner path/to/planners.py:OneShot`` (``run``, ``serve`` and every ``eval``).
``examples/04_custom_planner.py`` is a complete one.
"""

from __future__ import annotations

from workbench.core.events import Notice, PlanEvent, QAEvent, Revision
from workbench.core.types import Observation, Plan, QAPair, Subgoal, Vocabulary
from workbench.planner.context import (
    ModelCalls,
    PlannerContext,
    PlannerFactory,
    vocabulary_variables,
)
from workbench.planner.grounding import Grounder
from workbench.planner.loop import SocraticLoop, describe_changes
from workbench.planner.parsing import ParsedPlan, parse_plan, parse_qa
from workbench.planner.protocol import (
    Emit,
    Limits,
    LoopState,
    Planner,
    PlannerEnv,
    StepView,
)
from workbench.planner.registry import ENTRY_POINT_GROUP, PLANNERS, PlannerRegistry
from workbench.prompts import PromptTemplate, parse_template

__all__ = [
    "ENTRY_POINT_GROUP",
    "PLANNERS",
    "Emit",
    "Grounder",
    "Limits",
    "LoopState",
    "ModelCalls",
    "Notice",
    "Observation",
    "ParsedPlan",
    "Plan",
    "PlanEvent",
    "Planner",
    "PlannerContext",
    "PlannerEnv",
    "PlannerFactory",
    "PlannerRegistry",
    "PromptTemplate",
    "QAEvent",
    "QAPair",
    "Revision",
    "SocraticLoop",
    "StepView",
    "Subgoal",
    "Vocabulary",
    "describe_changes",
    "parse_plan",
    "parse_qa",
    "parse_template",
    "vocabulary_variables",
]
