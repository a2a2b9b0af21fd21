"""Planner variants for the paper's comparisons, registered under stable ids."""

from __future__ import annotations

from dataclasses import dataclass

from workbench.core.registry import Registry


@dataclass(frozen=True)
class Variant:
    """Which prompts the loop uses and whether it re-plans from vision."""

    id: str
    description: str
    decompose_template: str | None
    """The template of the call before planning (``std``, ``cot``), or ``None`` to skip it."""
    plan_template: str
    """The Task Planner template."""
    vsr: bool
    """Vision-based Socratic Re-planning on failure; without it a failed step is passed over."""
    examples: bool = False
    """The Task Planner is shown solved examples (``{examples}``), retrieved per instruction by
    an examples provider the caller hands to the loop (the planner layer retrieves nothing)."""


VARIANTS: Registry[Variant] = Registry("planner variant")

for _v in (
    Variant(
        "socratic",
        "Socratic Planner: self-QA (STD), Task Planner, and vision-based re-planning (VSR).",
        "std",
        "tp",
        True,
    ),
    Variant(
        "static",
        "Socratic Planner without VSR: the initial plan is executed as written.",
        "std",
        "tp",
        False,
    ),
    Variant(
        "no-std",
        "Without the Socratic Task Decomposer: the Task Planner sees the instruction alone.",
        None,
        "tp_nostd",
        True,
    ),
    Variant(
        "cot",
        "Zero-shot chain of thought ('Let's think step by step') in place of the self-QA.",
        "cot",
        "tp",
        True,
    ),
    Variant(
        "llm-planner",
        "LLM-Planner-style few-shot baseline: no self-QA; the Task Planner imitates the k most "
        "similar solved training examples; re-plans on failure like the others.",
        None,
        "tp_fewshot",
        True,
        examples=True,
    ),
):
    VARIANTS.register(_v.id, _v)
