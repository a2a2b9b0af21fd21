"""The tabletop's reading of a typed instruction's goal: explicit conditions from its words.

Where each object ends up, what is pushed against what, which lids must end open or closed
(:func:`workbench.language.tabletop_language.goal_conditions`), against the scene's vocabulary.
``None`` when nothing can be read: success then means the plan completed.
"""

from __future__ import annotations

from workbench.core.types import Goal, Vocabulary
from workbench.language.tabletop_language import goal_conditions, read_instruction


def read_goal(instruction: str, vocab: Vocabulary) -> Goal | None:
    """The tabletop goal the instruction asks for, or ``None``."""
    try:
        conditions = goal_conditions(
            read_instruction(instruction, vocab.object_types, vocab.rules).ops
        )
    except Exception:  # noqa: BLE001 - an unreadable instruction simply has no goal
        return None
    if not conditions:
        return None
    return Goal(
        task_type="Tabletop",
        object_target=str(conditions[0]["object"]),
        conditions=conditions,
    )
