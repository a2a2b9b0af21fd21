"""ALFRED goal conditions evaluated on a world's logical state (``DOMAIN.md`` §2 and §6).

Per task type the conditions (and their count) follow ALFRED's Python checker
(``env/tasks.py``), which does not test the PDDL's "all receptacles closed" clause:

=========  =================================================================================
Pick       some O in some R (+1: an O has been sliced, when ``object_sliced``)
Examine    holding an O; a lamp of ``toggle_target`` type on within 1.5 m of the agent (+1)
Clean      some O in R; some O cleaned; the same O cleaned and in R (+1)
Heat       some O in R; some O heated; the same O heated and in R (+1)
Cool       some O in R; some O cooled; the same O cooled and in R (+1)
Pick Two   an O in an R; a second, distinct O in the same R (+2: one and two O pieces exist)
Stack      an O in an M; an M in an R; an O in an M that is in an R (+1)
=========  =================================================================================

With ``object_sliced`` the target type becomes ``<O>Sliced``. "In" means the direct parent
(an apple in a bowl on the table is in the bowl, not on the table), as THOR's
``receptacleObjectIds`` do. "Heated/cooled/cleaned" means the episode's microwave, fridge or
faucet did it (ALFRED's ``heated_objects`` sets), not the current temperature.

Explicit ``goal.conditions`` (used by tabletop-style suites, or on their own with any task type)
are dicts with an ``object`` type and any of:

- ``parent``: a receptacle type the object must be directly in/on;
- ``state``: one of ``hot``, ``cold``, ``clean``, ``dirty``, ``sliced``, ``held``, ``on``,
  ``off``, ``open``, ``closed`` (current state, not the episode sets);
- ``count``: how many distinct instances must satisfy the rest (default 1).

All keys in one dict must hold for the same instance(s).
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from workbench.core.errors import ConfigError
from workbench.core.types import Goal, GoalReport
from workbench.domain import ALFRED
from workbench.sim.state import WorldState

TASK_ALIASES = {
    "pick_and_place_simple": "Pick",
    "look_at_obj_in_light": "Examine",
    "pick_clean_then_place_in_recep": "Clean",
    "pick_heat_then_place_in_recep": "Heat",
    "pick_cool_then_place_in_recep": "Cool",
    "pick_two_obj_and_place": "Pick Two",
    "pick_and_place_with_movable_recep": "Stack",
}
TASK_TYPES = ("Pick", "Examine", "Clean", "Heat", "Cool", "Pick Two", "Stack")
STATES = ("hot", "cold", "clean", "dirty", "sliced", "held", "on", "off", "open", "closed")
EXAMINE_DISTANCE = 1.5


@dataclass(frozen=True)
class View:
    """What the evaluator reads: logical state plus instance types and furniture positions."""

    state: WorldState
    types: dict[str, str]
    """Instance id -> type, for furniture and objects."""
    furniture_xy: dict[str, tuple[float, float]]


def _objects(v: View, typ: str) -> list[str]:
    return sorted(oid for oid, o in v.state.objects.items() if o.active and o.type == typ)


def _parent_type(v: View, oid: str) -> str | None:
    par = v.state.objects[oid].parent
    return v.types.get(par) if par else None


def _in(v: View, oid: str, rtype: str) -> bool:
    return _parent_type(v, oid) == rtype


def _cond(desc: str, ok: bool) -> tuple[str, bool]:
    return (re.sub(r"\ba ([AEIOU])", r"an \1", desc), bool(ok))


def _sliced_conditions(v: View, base: str, n: int) -> list[tuple[str, bool]]:
    pieces = _objects(v, ALFRED.piece_of(base))
    out = [_cond(f"a {base} has been sliced", len(pieces) >= 1)]
    if n == 2:
        out.append(_cond(f"two {base} pieces exist", len(pieces) >= 2))
    return out


def _state_task(
    v: View, target: str, rtype: str, done: set[str], verb: str
) -> list[tuple[str, bool]]:
    cands = _objects(v, target)
    return [
        _cond(f"a {target} is in a {rtype}", any(_in(v, o, rtype) for o in cands)),
        _cond(f"a {target} has been {verb}", any(o in done for o in cands)),
        _cond(
            f"a {verb} {target} is in a {rtype}", any(o in done and _in(v, o, rtype) for o in cands)
        ),
    ]


def evaluate_goal(v: View, goal: Goal) -> GoalReport:
    task = TASK_ALIASES.get(goal.task_type, goal.task_type)
    conds: list[tuple[str, bool]] = []
    if task in TASK_TYPES:
        conds.extend(_task_conditions(v, goal, task))
    elif not goal.conditions:
        raise ConfigError(
            f"unknown task type {goal.task_type!r} (known: {', '.join(TASK_TYPES)}, or give explicit conditions)"
        )
    for c in goal.conditions:
        conds.append(_explicit(v, c))
    return GoalReport(conditions=conds)


def _task_conditions(v: View, goal: Goal, task: str) -> list[tuple[str, bool]]:
    base = goal.object_target
    sliced = goal.object_sliced
    if ALFRED.is_sliced_piece(base):
        src, target = ALFRED.source_of_sliced(base) or base, base
    else:
        src, target = base, (ALFRED.piece_of(base) if sliced else base)
    st = v.state
    r = goal.parent_target
    out: list[tuple[str, bool]] = []
    if task == "Pick":
        out.append(_cond(f"a {target} is in a {r}", any(_in(v, o, r) for o in _objects(v, target))))
    elif task == "Examine":
        held = st.held
        out.append(
            _cond(f"holding a {target}", held is not None and st.objects[held].type == target)
        )
        lamp_type = goal.toggle_target or "DeskLamp"
        ax, ay, _ = st.agent
        lit = [
            f
            for f, t in v.types.items()
            if t == lamp_type
            and f in st.furniture
            and st.furniture[f].on
            and math.hypot(v.furniture_xy[f][0] - ax, v.furniture_xy[f][1] - ay) <= EXAMINE_DISTANCE
        ]
        out.append(_cond(f"a {lamp_type} is on near the agent", bool(lit)))
    elif task == "Clean":
        out.extend(_state_task(v, target, r, st.cleaned, "cleaned"))
    elif task == "Heat":
        out.extend(_state_task(v, target, r, st.heated, "heated"))
    elif task == "Cool":
        out.extend(_state_task(v, target, r, st.cooled, "cooled"))
    elif task == "Pick Two":
        counts: dict[str, set[str]] = {}
        for o in _objects(v, target):
            par = st.objects[o].parent
            if par is not None and v.types.get(par) == r:
                counts.setdefault(par, set()).add(o)
        best = max((len(s) for s in counts.values()), default=0)
        out.append(_cond(f"a {target} is in a {r}", best >= 1))
        out.append(_cond(f"two {target} are in the same {r}", best >= 2))
    elif task == "Stack":
        m = goal.mrecep_target
        objs = _objects(v, target)
        movs = _objects(v, m)
        out.append(_cond(f"a {target} is in a {m}", any(_in(v, o, m) for o in objs)))
        out.append(_cond(f"a {m} is in a {r}", any(_in(v, x, r) for x in movs)))
        out.append(
            _cond(
                f"a {target} is in a {m} that is in a {r}",
                any(
                    _in(v, o, m) and _in(v, st.objects[o].parent or "", r)
                    for o in objs
                    if st.objects[o].parent in st.objects
                ),
            )
        )
    if sliced:
        out.extend(_sliced_conditions(v, src, 2 if task == "Pick Two" else 1))
    return out


def _state_test(v: View, name: str) -> Callable[[str], bool]:
    st = v.state

    def furn(attr: str, want: bool) -> Callable[[str], bool]:
        return lambda i: i in st.furniture and getattr(st.furniture[i], attr) == want

    tests: dict[str, Callable[[str], bool]] = {
        "hot": lambda i: i in st.objects and st.objects[i].hot,
        "cold": lambda i: i in st.objects and st.objects[i].cold,
        "clean": lambda i: i in st.objects and not st.objects[i].dirty,
        "dirty": lambda i: i in st.objects and st.objects[i].dirty,
        "sliced": lambda i: (
            i in st.objects and (ALFRED.is_sliced_piece(st.objects[i].type) or st.objects[i].sliced)
        ),
        "held": lambda i: i in st.objects and st.objects[i].held,
        "on": furn("on", True),
        "off": furn("on", False),
        "open": furn("open", True),
        "closed": furn("open", False),
    }
    return tests[name]


def _explicit(v: View, c: dict[str, Any]) -> tuple[str, bool]:
    unknown = set(c) - {"object", "parent", "state", "count"}
    if unknown or "object" not in c:
        raise ConfigError(
            f"bad goal condition {c!r}: needs 'object' and any of 'parent', 'state', 'count' "
            f"(unknown keys: {', '.join(sorted(unknown)) or 'none'})"
        )
    typ = str(c["object"])
    state = c.get("state")
    if state is not None and state not in STATES:
        raise ConfigError(f"bad goal condition state {state!r} (known: {', '.join(STATES)})")
    count = int(c.get("count", 1))
    parent = c.get("parent")
    ids = sorted(
        i
        for i, t in v.types.items()
        if t == typ and (i not in v.state.objects or v.state.objects[i].active)
    )
    test = _state_test(v, state) if state else (lambda i: True)
    ok = [
        i
        for i in ids
        if test(i) and (parent is None or (i in v.state.objects and _in(v, i, parent)))
    ]
    desc = typ if count == 1 else f"{count} x {typ}"
    if state:
        desc = f"{desc} {state}"
    if parent:
        desc = f"{desc} in {parent}"
    return _cond(desc, len(ok) >= count)
