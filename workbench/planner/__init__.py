"""The Socratic Planner: STD, Task Planner, VSR; parsing and grounding of LLM text; variants."""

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
from workbench.planner.variants import VARIANTS, Variant

__all__ = [
    "VARIANTS",
    "Grounder",
    "Grounding",
    "Limits",
    "ExamplesProvider",
    "LoopState",
    "ParsedPlan",
    "PlannerEnv",
    "SocraticLoop",
    "StepView",
    "Variant",
    "Verdict",
    "describe_changes",
    "parse_plan",
    "parse_qa",
    "parse_verdict",
]
