"""Why an episode failed: one category per unsuccessful episode, from its row alone.

A row is what :func:`workbench.evals.suite.run_task` returns: the stop reason, the plan, the
goal (for tasks that have one) and its conditions, each met or not. The first category of
:data:`CATEGORIES` whose test holds is the episode's; a successful episode has none. In the spirit
of the Embodied Agent Interface's error taxonomy (hallucinated object, affordance, missing step,
wrong order), but read from what an evaluation here records.

| category | when |
|---|---|
| ``declined`` | no episode ran: the record could not be built, or the planner made no plan |
| ``execution error`` | the episode stopped on an error (the model failed, its output was unusable, the workbench raised) |
| ``wrong object`` | no step of the final plan handles the goal's object (nor its slices) |
| ``wrong receptacle`` | the plan handles the object but never puts anything in the goal's receptacle |
| ``re-plan limit`` | the loop used every re-plan it was allowed |
| ``step failed, not recovered`` | a step failed and the loop gave up (too many failures, a step limit, a plan ending on failed steps) |
| ``state change missing`` | the plan ran, but the object was not heated, cooled, cleaned or sliced as asked |
| ``second object missing`` | the plan ran, one object is in place and the second is not |
| ``goal not met`` | anything else: the plan ran to its end and the goal does not hold |
"""

from __future__ import annotations

import re
from collections import Counter
from collections.abc import Callable, Iterable
from typing import Any

Row = dict[str, Any]

_ERROR_STOPS = ("stopped:", "re-plan output unusable")
_GAVE_UP = ("too many failed steps", "step limit reached", "plan ended with failed steps")
_STATE = re.compile(r"has been (heated|cooled|cleaned|sliced)")


def _unmet(row: Row) -> list[str]:
    return [str(d) for d, ok in row.get("goal_conditions") or [] if not ok]


def _stop(row: Row) -> str:
    return str(row.get("stop_reason") or "")


def _goal(row: Row) -> dict[str, Any]:
    return row.get("goal") or {}


def _plan_objects(row: Row) -> tuple[set[str], set[str]]:
    """The object types the final plan handles, and the receptacles it puts things in."""
    objects, receptacles = set(), set()
    for step in row.get("plan") or []:
        action, obj, recep = (list(step) + [None, None, None])[:3]
        if obj:
            objects.add(str(obj))
        if action == "Put" and recep:
            receptacles.add(str(recep))
    return objects, receptacles


def _declined(row: Row) -> bool:
    stop = _stop(row)
    if stop.startswith("declined") or "made no plan" in stop:
        return True
    return not row.get("plan") and not row.get("steps") and not _error(row)


def _error(row: Row) -> bool:
    return _stop(row).startswith(_ERROR_STOPS) or bool(row.get("error"))


def _wrong_object(row: Row) -> bool:
    target = str(_goal(row).get("object_target") or "")
    if not target:
        return False
    objects, _ = _plan_objects(row)
    base = target.removesuffix("Sliced")
    return not any(o == target or o.removesuffix("Sliced") == base for o in objects)


def _wrong_receptacle(row: Row) -> bool:
    goal = _goal(row)
    recep = str(goal.get("parent_target") or "")
    if not recep or goal.get("task_type") == "Examine":
        return False
    _, receptacles = _plan_objects(row)
    return recep not in receptacles


def _replan_limit(row: Row) -> bool:
    return _stop(row).startswith("re-plan limit")


def _gave_up(row: Row) -> bool:
    return _stop(row).startswith(_GAVE_UP)


def _state_missing(row: Row) -> bool:
    return any(_STATE.search(c) for c in _unmet(row))


def _second_missing(row: Row) -> bool:
    unmet = _unmet(row)
    met = [str(d) for d, ok in row.get("goal_conditions") or [] if ok]
    return any(c.startswith("two ") for c in unmet) and bool(met)


CATEGORIES: tuple[tuple[str, Callable[[Row], bool]], ...] = (
    ("declined", _declined),
    ("execution error", _error),
    ("wrong object", _wrong_object),
    ("wrong receptacle", _wrong_receptacle),
    ("re-plan limit", _replan_limit),
    ("step failed, not recovered", _gave_up),
    ("state change missing", _state_missing),
    ("second object missing", _second_missing),
    ("goal not met", lambda row: True),
)
"""The categories in the order they are tried (the module docstring says when each holds)."""


def category(row: Row) -> str | None:
    """The row's failure category (``None`` for a successful episode)."""
    if row.get("success"):
        return None
    return next(name for name, test in CATEGORIES if test(row))


def category_counts(rows: Iterable[Row]) -> dict[str, int]:
    """Unsuccessful episodes per category, in :data:`CATEGORIES` order (zeros left out)."""
    counts = Counter(r.get("category") or category(r) for r in rows if not r.get("success"))
    return {name: counts[name] for name, _ in CATEGORIES if counts[name]}
