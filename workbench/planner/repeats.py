"""Whether a revised plan repeats a step that just failed for a reason that still holds.

A step fails for a reason the validity check states (the target out of sight, a receptacle
closed or full, the hand full, no knife in hand, ...). Every such reason is about the step's own
arguments, the hand, or what is open and so in sight: the world's state around the step. A
revision can only change that state by its steps before the repeat; a step *bears on* the failed
one when it acts on one of its arguments (its object or receptacle), changes what the hand
holds (any Pickup or Put), or opens or closes something (what is in sight and what can be
reached). When no step before the repeat bears on it, the reason still holds and the repeat
would fail the same way: the loop refuses such a revision.

Which reasons still hold follows from the verdict's two answers, not from its wording:

- **the target in view, the action not feasible** (closed, full, does not fit, hand full, no
  knife, ...): the frame shows what blocks the step, and nothing but a step that bears on it
  changes that; a repeat with nothing bearing before it is refused at once;
- **the target not in view**: this is about where the robot stood, and the robot walks anew
  for every step, so one unchanged repeat is a fair look elsewhere; when that repeat fails out
  of sight again and the revision repeats it unchanged once more, the reason has shown that it
  holds, and the repeat is refused.

This needs no failure's wording, only the actions' arguments and the verdict, so it holds for
any planner and any reason. A valid verdict (nothing in view prevents the step) states no
reason; a repeat then is a redo, bounded by the retry budget.
"""

from __future__ import annotations

from workbench.core.types import Subgoal

_HAND = frozenset({"Pickup", "Put"})
_SIGHT = frozenset({"Open", "Close"})


def bears_on(step: Subgoal, failed: Subgoal) -> bool:
    """Whether ``step`` can change the state the ``failed`` step's reason is about."""
    args = {failed.object, failed.receptacle} - {None, ""}
    return (
        bool({step.object, step.receptacle} & args) or step.action in _HAND or step.action in _SIGHT
    )


def blocked_repeat(failed: Subgoal, revised: list[Subgoal]) -> int | None:
    """The index in ``revised`` where ``failed`` is repeated with nothing before it that bears
    on it (``None`` when the revision does not repeat it, or changes something first)."""
    for k, step in enumerate(revised):
        if step == failed:
            return k
        if bears_on(step, failed):
            return None
    return None


def refused_repeat(
    failed: Subgoal, revised: list[Subgoal], target_visible: bool, unchanged_before: int
) -> int | None:
    """Where ``revised`` repeats ``failed`` for a reason that still holds (``None``: it may).

    Args:
        target_visible: The verdict's answer: the target was in view (so what blocked the step
            was seen, and stays until a step bears on it).
        unchanged_before: How often this step was already repeated unchanged after an invalid
            verdict in this episode.
    """
    k = blocked_repeat(failed, revised)
    if k is None or (not target_visible and unchanged_before < 1):
        return None
    return k


__all__ = ["bears_on", "blocked_repeat", "refused_repeat"]
