"""Goals for free-text instructions, so that ``success`` means the instruction's goal holds.

A suite task carries its goal. For an instruction typed by a person the goal is read by the
scene's kind (:attr:`workbench.sim.SceneKind.read_goal`), recorded as a ``goal`` event with
source ``interpreted`` so the person can check it. When nothing can be read, there is no goal
and success means the plan completed.
"""

from __future__ import annotations

from workbench.core.types import Goal, Vocabulary
from workbench.sim import kind_of


def goal_for_instruction(instruction: str, vocab: Vocabulary) -> Goal | None:
    """The goal the scene's kind reads from ``instruction`` (``None`` when it reads none)."""
    reader = kind_of(vocab.scene).read_goal
    return reader(instruction, vocab) if reader is not None else None
