"""The household's reading of a typed instruction's goal.

A suite task carries its goal. For an instruction typed by a person the goal is read from its
words by :func:`workbench.language.goal_check.read_goal`: its own reading of the end state
(goal conditions), independent of the planner's task reading except for the vocabulary, and
checked against the planner's reading. The session records it as a ``goal`` event with source
``planner``, so the person can check it; an unsure phrase or negation, or a disagreement
between the two readings, is its doubt, and a verdict on it does not claim success.
"""

from __future__ import annotations

from workbench.core.types import GoalReading, Vocabulary
from workbench.language.goal_check import read_goal as _read


def read_goal(instruction: str, vocab: Vocabulary) -> GoalReading | None:
    """The goal the instruction asks for in this scene (``None`` when none is read)."""
    return _read(instruction, tuple(vocab.object_types))
