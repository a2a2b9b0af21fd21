"""Goals for free-text instructions, and whether a verdict on them can be trusted.

A suite task or an ALFRED record carries its goal, and a person may give one (``run --goal``,
the browser's goal field; grammar in :func:`parse_goal`). For an instruction typed without one,
the goal is read by the scene's kind (:attr:`workbench.sim.SceneKind.read_goal`) and recorded as
a ``goal`` event with source ``planner``. Such a reading may be doubtful (a phrase read by
meaning with low confidence, a type the instruction never names, no goal at all); then the
episode does not claim success even when the plan completed: ``success`` is ``None`` and the
reason is given.
"""

from __future__ import annotations

import re

from workbench.core.errors import ConfigError
from workbench.core.types import Goal, GoalReading, Vocabulary
from workbench.domain import ALFRED
from workbench.sim import kind_of

NO_GOAL = "no goal could be read from the instruction, so only the plan's completion is known"


def goal_for_instruction(instruction: str, vocab: Vocabulary) -> GoalReading:
    """The goal the scene's kind reads from ``instruction``, with its doubt."""
    reader = kind_of(vocab.scene).read_goal
    read = reader(instruction, vocab) if reader is not None else None
    if read is None:
        return GoalReading(goal=None, doubt=NO_GOAL)
    if isinstance(read, Goal):
        return GoalReading(goal=read)
    if read.goal is None:
        return GoalReading(goal=None, doubt=read.doubt or NO_GOAL)
    return read


_STATE_WORDS = {
    "heated": "hot",
    "hot": "hot",
    "cooled": "cold",
    "cold": "cold",
    "chilled": "cold",
    "cleaned": "clean",
    "clean": "clean",
    "rinsed": "clean",
    "dirty": "dirty",
    "sliced": "sliced",
    "held": "held",
    "on": "on",
    "off": "off",
    "open": "open",
    "closed": "closed",
}
GOAL_GRAMMAR = (
    "conditions separated by ';', each 'Type', 'Type in Receptacle', 'Type STATE', "
    "'Type STATE in Receptacle' or 'N Type in Receptacle' (STATE: "
    + ", ".join(sorted(set(_STATE_WORDS)))
    + ")"
)
_CONDITION = re.compile(
    r"^(?:(?P<count>\d+)\s*x?\s+)?(?P<object>[A-Za-z]+)"
    r"(?:\s+(?:is\s+)?(?P<state>[a-z]+))??"
    r"(?:\s+(?:in|on|into|onto)\s+(?P<parent>[A-Za-z]+))?$"
)


def parse_goal(text: str, types: list[str] | tuple[str, ...] | None = None) -> Goal:
    """A goal given by a person: ``"Knife in SinkBasin; Mug heated"``.

    Each condition names an object type, optionally a state (heated/hot, cooled/cold/chilled,
    cleaned/clean, sliced, held, on, off, open, closed) and a receptacle after in/on
    ("Apple cold in Fridge"), optionally preceded by a count ("2 Pencil in Drawer").

    Args:
        types: The scene's types; when given, a type the scene does not have is an error.

    Raises:
        ConfigError: one line saying which condition is malformed and the grammar.
    """
    parts = [p.strip() for p in text.split(";") if p.strip()]
    if not parts:
        raise ConfigError(f"empty goal: give {GOAL_GRAMMAR}")
    known = {t.lower(): t for t in types} if types is not None else None
    conditions: list[dict[str, object]] = []
    for part in parts:
        m = _CONDITION.match(" ".join(part.split()))
        state = m.group("state").lower() if m and m.group("state") else None
        if m is None or (state is not None and state not in _STATE_WORDS):
            raise ConfigError(f"bad goal condition {part!r}: give {GOAL_GRAMMAR}")
        cond: dict[str, object] = {}
        for key in ("object", "parent"):
            name = m.group(key)
            if name is None:
                continue
            if known is not None:
                if name.lower() not in known:
                    raise ConfigError(f"goal condition {part!r}: this scene has no {name}")
                name = known[name.lower()]
            cond[key] = name
        if state is not None:
            cond["state"] = _STATE_WORDS[state]
        if m.group("count") and int(m.group("count")) != 1:
            cond["count"] = int(m.group("count"))
        conditions.append(cond)
    return Goal(
        task_type="conditions", object_target=str(conditions[0]["object"]), conditions=conditions
    )


def check_goal(goal: Goal, types: list[str] | tuple[str, ...]) -> Goal:
    """A person's explicit-conditions goal with its type names spelled as the scene's.

    Raises:
        ConfigError: a condition names a type the scene does not have (one line).
    """
    if goal.task_type != "conditions":
        return goal
    known = {t.lower(): t for t in types}
    conditions = []
    for c in goal.conditions:
        fixed = dict(c)
        for key in ("object", "parent"):
            if key in c:
                name = str(c[key])
                if name.lower() not in known:
                    have = ", ".join(sorted(known.values()))
                    raise ConfigError(f"goal: this scene has no {name} (it has: {have})")
                fixed[key] = known[name.lower()]
        conditions.append(fixed)
    return goal.model_copy(
        update={"conditions": conditions, "object_target": str(conditions[0]["object"])}
    )


def describe_goal(goal: Goal) -> str:
    """A goal's conditions in the grammar :func:`parse_goal` reads (for the browser's field)."""
    if goal.task_type == "conditions":
        out = []
        for c in goal.conditions:
            words = [f"{c['count']}" if c.get("count", 1) != 1 else "", str(c["object"])]
            state = {"hot": "heated", "cold": "cooled", "clean": "cleaned"}.get(
                str(c.get("state", "")), str(c.get("state", ""))
            )
            words += [state, f"in {c['parent']}" if c.get("parent") else ""]
            out.append(" ".join(w for w in words if w))
        return "; ".join(out)
    state = {"Heat": "heated", "Cool": "cooled", "Clean": "cleaned"}.get(goal.task_type, "")
    obj = ALFRED.piece_of(goal.object_target) if goal.object_sliced else goal.object_target
    if goal.task_type == "Examine":
        return f"{obj} held; {goal.toggle_target or 'DeskLamp'} on"
    if goal.task_type == "Stack":
        return f"{obj} in {goal.mrecep_target}; {goal.mrecep_target} in {goal.parent_target}"
    count = "2 " if goal.task_type == "Pick Two" else ""
    words = [count + obj, state]
    first = " ".join(w for w in words if w) + (
        f" in {goal.parent_target}" if goal.parent_target else ""
    )
    extra = [
        " ".join(
            w
            for w in (str(c["object"]), state, f"in {c['parent']}" if c.get("parent") else "")
            if w
        )
        for c in goal.conditions
    ]
    return "; ".join([first, *extra])
