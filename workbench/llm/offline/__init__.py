"""The embedded offline reasoner: a deterministic, zero-shot, rule-based stand-in for an LLM.

It answers the Socratic Planner's prompts (self-QA, chain of thought, task planning, validity,
feedback, re-planning) from the variables the prompts were rendered from and, for the vision
calls, from the detections visible in the frame — never from the simulator's hidden state.

- :class:`OfflineReasoner` — the :class:`~workbench.llm.protocol.ChatModel` (``offline/socratic-rules-v1``).
- :func:`interpret` — instruction → :class:`TaskAnalysis` (ALFRED task type and parameters).
- :func:`build_plan` — :class:`TaskAnalysis` → expert-style subgoals.
"""

from workbench.language.interpret import TASK_TYPES, TaskAnalysis, interpret
from workbench.language.mentions import Mention
from workbench.llm.offline.canonical import parse_plan, render_plan
from workbench.llm.offline.planning import build_plan
from workbench.llm.offline.reasoner import TEMPLATES, OfflineReasoner
from workbench.llm.offline.selfqa import read_qa, write_cot, write_std

__all__ = [
    "TASK_TYPES",
    "TEMPLATES",
    "Mention",
    "OfflineReasoner",
    "TaskAnalysis",
    "build_plan",
    "interpret",
    "parse_plan",
    "read_qa",
    "render_plan",
    "write_cot",
    "write_std",
]
