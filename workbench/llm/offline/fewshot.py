"""Few-shot imitation for the ``tp_fewshot`` prompt (the llm-planner baseline).

The reasoner reads the solved examples in the prompt (``Task: ...`` / ``Plan: 1. ...`` blocks,
most similar first), takes the first one whose plan does the same kind of task as the new
instruction, and adapts that plan by substituting objects: each example plan is read
structurally (what is moved, where it ends up, the container that carries it, the lamp, the
knife and whether something is sliced), the new instruction is read by the same language
understanding the other templates use, and every role in the example's plan is replaced by the
new instruction's filler. Everything else in the example's plan is imitated as it stands
(where the knife was laid down, a cabinet that was opened on the way), which is what few-shot
imitation does. With no example of the same kind it plans on its own (zero-shot).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from workbench.core.types import Subgoal
from workbench.language import affordances as af
from workbench.language.interpret import TaskAnalysis
from workbench.llm.offline.canonical import parse_plan

_TASK = re.compile(r"^\s*Task:\s*(.*)$", re.I | re.M)


@dataclass(frozen=True)
class Example:
    instruction: str
    plan: tuple[Subgoal, ...]


@dataclass(frozen=True)
class Roles:
    """What a plan does, read from its steps alone."""

    task_type: str
    obj: str = ""
    """The whole object acted on (``Apple`` even when slices move)."""
    sliced: bool = False
    parent: str = ""
    mrecep: str = ""
    lamp: str = ""
    knife: str = ""


def read_examples(text: str) -> list[Example]:
    """The ``Task:``/``Plan:`` blocks of an examples text, in order."""
    out: list[Example] = []
    starts = list(_TASK.finditer(text))
    for k, m in enumerate(starts):
        end = starts[k + 1].start() if k + 1 < len(starts) else len(text)
        plan = parse_plan(text[m.end() : end])
        if plan:
            out.append(Example(m.group(1).strip(), tuple(plan)))
    return out


def _base(t: str) -> str:
    return t[: -len("Sliced")] if t.endswith("Sliced") else t


def plan_roles(plan: tuple[Subgoal, ...] | list[Subgoal]) -> Roles:
    """The task a plan carries out, by its steps (ALFRED's seven kinds)."""
    steps = list(plan)
    slices = [s for s in steps if s.action == "Slice"]
    knife = ""
    if slices:
        k = steps.index(slices[0])
        knife = next(
            (
                s.object
                for s in reversed(steps[:k])
                if s.action == "Pickup" and s.object in af.KNIVES
            ),
            "",
        )
    lamps = [
        s.object for s in steps if s.action in ("ToggleOn", "ToggleOff") and s.object in af.LAMPS
    ]
    puts = [s for s in steps if s.action == "Put" and s.object not in af.KNIVES]
    picks = [s.object for s in steps if s.action == "Pickup" and s.object not in af.KNIVES]
    toggled = {s.object for s in steps if s.action == "ToggleOn"}
    if lamps:
        obj = picks[0] if picks else ""
        return Roles("Examine", _base(obj), obj.endswith("Sliced"), lamp=lamps[0], knife=knife)
    if not puts:
        obj = picks[0] if picks else ""
        return Roles("Pick", _base(obj), bool(slices), knife=knife)
    last = puts[-1]
    moved, parent = last.object, last.receptacle or ""
    inner = [p for p in puts if p.receptacle == moved]
    if moved in af.MOVABLE_RECEPTACLES and inner:
        obj = inner[-1].object
        return Roles("Stack", _base(obj), bool(slices), parent, moved, knife=knife)
    visits = {p.receptacle for p in puts[:-1] if p.object == moved}
    if "Microwave" in toggled and "Microwave" in visits:
        ttype = "Heat"
    elif "Faucet" in toggled:
        ttype = "Clean"
    elif "Fridge" in visits and parent != "Fridge":
        ttype = "Cool"
    elif sum(1 for p in puts if p.object == moved and p.receptacle == parent) >= 2:
        ttype = "Pick Two"
    else:
        ttype = "Pick"
    return Roles(ttype, _base(moved), bool(slices), parent, knife=knife)


def _substitution(ex: Roles, q: TaskAnalysis, knife_named: bool) -> dict[str, str]:
    sub: dict[str, str] = {}

    def add(old: str, new: str) -> None:
        if old and new and old not in sub:
            sub[old] = new

    add(ex.mrecep, q.mrecep_target)
    if ex.obj:
        add(f"{ex.obj}Sliced", f"{q.object_target}Sliced" if q.object_target else "")
        add(ex.obj, q.object_target)
    add(ex.parent, q.parent_target)
    add(ex.lamp, q.toggle_target)
    if knife_named:
        add(ex.knife, q.knife)
    return sub


def _rewrap(steps: list[Subgoal]) -> list[Subgoal]:
    """After substitution: drop Open/Close of what cannot open; open what must be opened."""
    out: list[Subgoal] = []
    for i, s in enumerate(steps):
        if s.action in ("Open", "Close") and s.object not in af.OPENABLE and s.object != "Laptop":
            continue
        if (
            s.action == "Put"
            and s.receptacle in af.OPENABLE
            and not (out and out[-1].action == "Open" and out[-1].object == s.receptacle)
        ):
            out.append(Subgoal(action="Open", object=s.receptacle))
            out.append(s)
            if not (
                i + 1 < len(steps)
                and steps[i + 1].action == "Close"
                and steps[i + 1].object == s.receptacle
            ):
                out.append(Subgoal(action="Close", object=s.receptacle))
            continue
        out.append(s)
    return out


def imitate(
    q: TaskAnalysis, examples: list[Example], object_types: list[str] | tuple[str, ...]
) -> list[Subgoal] | None:
    """The first same-kind example's plan adapted to ``q``; ``None`` when no example fits."""
    if not q.object_target and q.task_type != "Examine":
        return None
    knife_named = any(m.type in af.KNIVES for m in q.mentions)
    read = [(ex, plan_roles(ex.plan)) for ex in examples]
    same = [(ex, r) for ex, r in read if r.task_type == q.task_type]
    pick = next(((ex, r) for ex, r in same if r.sliced == q.object_sliced), None)
    if pick is None:
        return None
    ex, roles = pick
    if roles.task_type != "Examine" and not roles.obj:
        return None
    sub = _substitution(roles, q, knife_named)
    types = set(object_types)
    steps: list[Subgoal] = []
    for s in ex.plan:
        o = sub.get(s.object, s.object)
        r = sub.get(s.receptacle, s.receptacle) if s.receptacle else None
        if s.action in ("Open", "Close") and o not in types:
            continue  # the example's scene had it; this one does not
        if o in af.KNIVES and o not in types:
            o = next((k for k in af.KNIVES if k in types), o)
        steps.append(Subgoal(action=s.action, object=o, receptacle=r))
    return _rewrap(steps)


__all__ = ["Example", "Roles", "imitate", "plan_roles", "read_examples"]
