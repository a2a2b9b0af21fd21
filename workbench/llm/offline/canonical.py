"""The canonical subgoal notation, ``Action(Object[, Receptacle])``, and numbered plans.

The planner layer has its own tolerant parser for what real models write; the offline reasoner
only ever reads its own kind of text (and the loop's renderings), so this one is strict and tiny.
"""

from __future__ import annotations

import re

from workbench.core.types import Subgoal

CALL = re.compile(
    r"\b([A-Z][A-Za-z]*)\(\s*([A-Za-z][A-Za-z0-9]*)\s*(?:,\s*([A-Za-z][A-Za-z0-9]*)\s*)?\)"
)
"""One call such as ``Put(AppleSliced, DiningTable)``."""

_LINE = re.compile(r"^\s*(?:(?:step\s*)?\d+\s*[.):-]\s*)?(.*)$", re.I)


def parse_call(text: str) -> Subgoal | None:
    """The first canonical call in ``text``, or ``None``."""
    m = CALL.search(text)
    if not m:
        return None
    return Subgoal(action=m.group(1), object=m.group(2), receptacle=m.group(3) or None)


def find_calls(text: str) -> list[Subgoal]:
    """Every canonical call in ``text``, in order."""
    return [Subgoal(action=a, object=o, receptacle=r or None) for a, o, r in CALL.findall(text)]


def parse_plan(text: str) -> list[Subgoal]:
    """Subgoals from a numbered plan, one call per line; other lines are ignored."""
    out: list[Subgoal] = []
    for line in text.splitlines():
        m = _LINE.match(line)
        body = m.group(1) if m else line
        sg = parse_call(body)
        if sg is not None:
            out.append(sg)
    return out


def render_plan(subgoals: list[Subgoal]) -> str:
    """``1. Pickup(Knife)`` lines."""
    return "\n".join(f"{i}. {sg}" for i, sg in enumerate(subgoals, start=1))
