"""A typed instruction's goal, read twice: by the goal reader and by the planner's reading.

The goal a verdict is judged by comes from :mod:`.goal_words`, which reads the instruction's end
state on its own. The planner's reading (:func:`~.interpret.interpret`, the task the offline
planner plans from) is read too, as goal conditions, and the two are compared: when they differ,
the goal carries a doubt that names both readings, so that a misreading on either side is
reported as "not confirmed", never as a success or a failure.
"""

from __future__ import annotations

from workbench.core.types import Goal, GoalReading
from workbench.domain import ALFRED
from workbench.language.goal_words import read_goal_words
from workbench.language.interpret import interpret


def planner_goal(instruction: str, object_types: tuple[str, ...]) -> Goal | None:
    """The goal the planner's own reading (:func:`~.interpret.interpret`) asks for."""
    try:
        a = interpret(instruction, object_types)
    except Exception:  # noqa: BLE001 - an unreadable instruction simply has no goal
        return None
    if not a.object_target or a.declined:
        return None
    if a.task_type != "Examine" and not a.parent_target:
        return None
    change = ALFRED.state_changes.get(a.task_type)
    wanted = (
        [{"object": a.target, "parent": a.parent_target, "state": a.wanted_state}]
        if a.wanted_state and a.parent_target
        else []
    )
    return Goal(
        task_type=a.task_type,
        conditions=wanted
        + [
            {"object": o, "parent": a.parent_target, **({"state": change.state} if change else {})}
            for o in a.also
        ],
        object_target=a.object_target.removesuffix("Sliced"),
        parent_target=a.parent_target,
        mrecep_target=a.mrecep_target or "",
        toggle_target=a.toggle_target or "",
        object_sliced=bool(a.object_sliced) or a.object_target.endswith("Sliced"),
    )


def as_conditions(goal: Goal) -> list[dict[str, object]]:
    """A task-type goal as explicit conditions (the grammar's reading of its description)."""
    if goal.task_type == "conditions":
        return [dict(c) for c in goal.conditions]
    out: list[dict[str, object]] = []
    obj = ALFRED.piece_of(goal.object_target) if goal.object_sliced else goal.object_target
    state = {"Heat": "hot", "Cool": "cold", "Clean": "clean"}.get(goal.task_type)
    if goal.task_type == "Examine":
        return [{"object": obj, "state": "held"}, {"object": goal.toggle_target, "state": "on"}]
    if goal.task_type == "Stack":
        return [
            {"object": obj, "parent": goal.mrecep_target},
            {"object": goal.mrecep_target, "parent": goal.parent_target},
        ]
    first: dict[str, object] = {"object": obj, "parent": goal.parent_target}
    if state:
        first["state"] = state
    if goal.task_type == "Pick Two":
        first["count"] = 2
    out.append(first)
    out += [dict(c) for c in goal.conditions]
    return out


def _entails(have: dict[str, object], want: dict[str, object]) -> bool:
    return (
        have.get("object") == want.get("object")
        and (not want.get("parent") or have.get("parent") == want.get("parent"))
        and (not want.get("state") or have.get("state") == want.get("state"))
        and int(str(have.get("count", 1))) >= int(str(want.get("count", 1)))
    )


def _render(conditions: list[dict[str, object]]) -> str:
    out = []
    for c in conditions:
        words = [f"{c['count']}" if c.get("count", 1) != 1 else "", str(c["object"])]
        words += [str(c.get("state", "")), f"in {c['parent']}" if c.get("parent") else ""]
        out.append(" ".join(w for w in words if w))
    return "; ".join(out)


def compare(goal: list[dict[str, object]], planner: list[dict[str, object]]) -> str:
    """Why the planner's reading differs from the goal reader's ('' when it asks for the same):
    it must ask for every condition read here, and for no state or thing this reading lacks (a
    place it picks where the words name none is its own choice, not a disagreement)."""
    missing = [c for c in goal if not any(_entails(p, c) for p in planner)]
    extra = [
        p
        for p in planner
        if not any(
            c.get("object") == p.get("object")
            and (not p.get("state") or c.get("state") == p.get("state"))
            for c in goal
        )
    ]
    if not missing and not extra:
        return ""
    return f"the planner read '{_render(planner)}', the goal reader '{_render(goal)}'"


def read_goal(instruction: str, object_types: tuple[str, ...]) -> GoalReading | None:
    """The goal a typed instruction asks for, checked against the planner's reading.

    The goal is this module's reading; when it reads none, the planner's stands in, with a
    doubt. A doubt also comes with an unsure phrase or negation, and with any disagreement
    between the two readings, so that a verdict on it is not claimed.
    """
    words = read_goal_words(instruction, object_types)
    planned = planner_goal(instruction, object_types)
    doubts = list(words.doubts)
    if words.goal is None:
        if planned is None:
            return GoalReading(doubt="; ".join(doubts)) if doubts else None
        doubts.append("the goal reader reads no goal, only the planner does")
        return GoalReading(goal=planned, doubt="; ".join(doubts))
    if planned is not None:
        why = compare(words.all_conditions, as_conditions(planned))
        if why:
            doubts.append(why)
    else:
        doubts.append("the planner reads no goal")
    return GoalReading(goal=words.goal, doubt="; ".join(doubts))


__all__ = ["as_conditions", "compare", "planner_goal", "read_goal"]
