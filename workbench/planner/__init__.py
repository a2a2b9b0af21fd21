"""The Socratic Planner: STD, Task Planner, VSR; parsing and grounding of LLM text; variants.

A planner of one's own is written against :mod:`workbench.planner.api` and registered in
:data:`PLANNERS` (:mod:`workbench.planner.registry`).
"""

from workbench.planner.context import PlannerFactory
from workbench.planner.grounding import Grounder, Grounding
from workbench.planner.loop import (
    ExamplesProvider,
    Limits,
    LoopState,
    PlannerEnv,
    SocraticLoop,
    StepView,
    describe_changes,
)
from workbench.planner.parsing import ParsedPlan, Verdict, parse_plan, parse_qa, parse_verdict
from workbench.planner.protocol import Planner
from workbench.planner.registry import PLANNERS
from workbench.planner.variants import VARIANTS, Variant

__all__ = [
    "PLANNERS",
    "VARIANTS",
    "Grounder",
    "Grounding",
    "Limits",
    "ExamplesProvider",
    "LoopState",
    "ParsedPlan",
    "Planner",
    "PlannerEnv",
    "PlannerFactory",
    "SocraticLoop",
    "StepView",
    "Variant",
    "Verdict",
    "describe_changes",
    "parse_plan",
    "parse_qa",
    "parse_verdict",
]
