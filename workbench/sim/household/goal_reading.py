"""The household's reading of a typed instruction's goal (ALFRED task type and parameters).

A suite task carries its goal. For an instruction typed by a person the goal is read from its
words with the rule-based reading of :func:`workbench.language.interpret.interpret`, against
the scene's vocabulary; the session records it as a ``goal`` event with source ``interpreted``,
so the person can check it. When nothing can be read there is no goal, and success means the
plan completed.
"""

from __future__ import annotations

from workbench.core.types import Goal, Vocabulary
from workbench.domain import ALFRED
from workbench.language.interpret import interpret


def read_goal(instruction: str, vocab: Vocabulary) -> Goal | None:
    """The ALFRED goal the instruction asks for in this scene, or ``None``."""
    try:
        analysis = interpret(instruction, vocab.object_types)
    except Exception:  # noqa: BLE001 - an unreadable instruction simply has no goal
        return None
    if analysis is None or not analysis.object_target:
        return None
    task_type = analysis.task_type or ""
    parent = analysis.parent_target or ""
    if task_type != "Examine" and not parent:
        return None
    present = set(vocab.object_types)
    obj = analysis.object_target
    if obj not in present and obj.removesuffix("Sliced") not in present:
        return None
    change = ALFRED.state_changes.get(task_type)
    also = [
        {"object": o, "parent": parent, **({"state": change.state} if change else {})}
        for o in analysis.also
        if o in present
    ]
    return Goal(
        task_type=task_type,
        conditions=also,
        object_target=obj.removesuffix("Sliced"),
        parent_target=parent,
        mrecep_target=analysis.mrecep_target or "",
        toggle_target=analysis.toggle_target or "",
        object_sliced=bool(analysis.object_sliced) or obj.endswith("Sliced"),
    )
