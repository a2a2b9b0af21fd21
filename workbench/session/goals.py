"""Goals for free-text instructions, so that ``success`` means the instruction's goal holds.

A suite task carries its goal. For an instruction typed by a person the goal is read from the
instruction by the rule-based interpreter (the same language understanding the offline reasoner
uses), recorded as a ``goal`` event with source ``interpreted`` so the person can check it.
When nothing can be read, there is no goal and success means the plan completed.
"""

from __future__ import annotations

from workbench.core.types import Goal, Vocabulary


def goal_for_instruction(instruction: str, vocab: Vocabulary) -> Goal | None:
    if "Push" in vocab.actions:
        return _tabletop_goal(instruction, vocab)
    from workbench.llm.offline import interpret
    from workbench.llm.offline.affordances import STATE_AFTER

    try:
        analysis = interpret(instruction, vocab.object_types)
    except Exception:  # noqa: BLE001 - an unreadable instruction simply has no goal
        return None
    if analysis is None or not getattr(analysis, "object_target", ""):
        return None
    task_type = getattr(analysis, "task_type", "") or ""
    parent = getattr(analysis, "parent_target", "") or ""
    if task_type != "Examine" and not parent:
        return None
    present = set(vocab.object_types)
    obj = analysis.object_target
    if obj not in present and obj.removesuffix("Sliced") not in present:
        return None
    state = STATE_AFTER.get(task_type)
    also = [
        {"object": o, "parent": parent, **({"state": state} if state else {})}
        for o in getattr(analysis, "also", ())
        if o in present
    ]
    return Goal(
        task_type=task_type,
        conditions=also,
        object_target=obj.removesuffix("Sliced"),
        parent_target=parent,
        mrecep_target=getattr(analysis, "mrecep_target", "") or "",
        toggle_target=getattr(analysis, "toggle_target", "") or "",
        object_sliced=bool(getattr(analysis, "object_sliced", False)) or obj.endswith("Sliced"),
    )


def _tabletop_goal(instruction: str, vocab: Vocabulary) -> Goal | None:
    """The tabletop's goal: explicit conditions read from the instruction (where each object
    ends up, what is pushed against what, which lids must end open or closed)."""
    from workbench.llm.offline.tabletop_language import goal_conditions, read_instruction

    try:
        conditions = goal_conditions(read_instruction(instruction, vocab.object_types).ops)
    except Exception:  # noqa: BLE001 - an unreadable instruction simply has no goal
        return None
    if not conditions:
        return None
    return Goal(
        task_type="Tabletop",
        object_target=str(conditions[0]["object"]),
        conditions=conditions,
    )
