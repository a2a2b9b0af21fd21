"""VSR re-planning: apply the feedback's edits to the plan from the failed step on.

The feedback's corrective answer is written as sentences with canonical calls —
``Insert Open(Fridge) before Put(AppleSliced, Fridge).``, ``Replace Pickup(DeskLamp) with
ToggleOn(DeskLamp).``, ``Skip Open(Fridge).``, ``Retry Pickup(Apple).`` — which this module
reads and applies. With no readable edit the remaining steps are returned unchanged.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from workbench.core.types import Subgoal
from workbench.language import affordances as af
from workbench.llm.offline.canonical import find_calls, parse_plan
from workbench.llm.offline.vision import container_order

_SENTENCE = re.compile(r"[^.\n]+(?:\.(?![A-Za-z])|\n|$)")


@dataclass(frozen=True)
class Edit:
    """One change the feedback asks for."""

    kind: str
    """``insert_before``, ``insert_after``, ``replace``, ``skip`` or ``retry``."""
    anchor: Subgoal
    new: tuple[Subgoal, ...] = ()


def read_edits(feedback: str) -> list[Edit]:
    """Edits from feedback text, in the order written."""
    text = feedback or ""
    m = re.search(r"(?:^|\n)\s*A2\s*[:.)-]\s*(.*)", text, re.S)
    body = m.group(1) if m else text
    edits: list[Edit] = []
    for sentence in _SENTENCE.findall(body):
        sent = sentence.strip()
        low = sent.lower()
        calls = find_calls(sent)
        if not calls:
            continue
        if low.startswith("insert") and (" before " in low or " after " in low):
            where = "before" if " before " in low else "after"
            cut = low.index(f" {where} ")
            new = tuple(find_calls(sent[:cut]))
            anchor = find_calls(sent[cut:])
            if new and anchor:
                edits.append(Edit(f"insert_{where}", anchor[0], new))
        elif low.startswith("replace") and " with " in low:
            cut = low.index(" with ")
            old, new = find_calls(sent[:cut]), find_calls(sent[cut:])
            if old and new:
                edits.append(Edit("replace", old[0], tuple(new)))
        elif low.startswith(("skip", "remove", "drop")):
            edits.append(Edit("skip", calls[0]))
        elif low.startswith(("retry", "redo", "repeat")):
            edits.append(Edit("retry", calls[0]))
    return edits


def _index(steps: list[Subgoal], sg: Subgoal) -> int | None:
    for i, s in enumerate(steps):
        if s == sg:
            return i
    return None


def apply_edits(remaining: list[Subgoal], edits: list[Edit], observed: set[str]) -> list[Subgoal]:
    """The remaining steps with ``edits`` applied (anchors not found are ignored)."""
    steps = list(remaining)
    for e in edits:
        new = [_prefer_observed(s, observed) for s in e.new]
        i = _index(steps, e.anchor)
        if i is None:
            if e.kind == "insert_before" and steps:
                steps[0:0] = new
            continue
        if e.kind == "insert_before":
            if new and steps[max(0, i - len(new)) : i] == new:
                continue
            steps[i:i] = new
        elif e.kind == "insert_after":
            if new and steps[i + 1 : i + 1 + len(new)] == new:
                continue
            steps[i + 1 : i + 1] = new
        elif e.kind == "replace":
            steps[i : i + 1] = new
        elif e.kind == "skip":
            del steps[i]
    return steps


def _prefer_observed(sg: Subgoal, observed: set[str]) -> Subgoal:
    """A set-down place the robot has not seen is swapped for a surface it has seen that takes
    the object."""
    r = sg.receptacle
    if sg.action != "Put" or not r or r in observed or not observed or r not in af.SURFACES:
        return sg
    alt = next((s for s in af.SURFACES if s in observed and af.accepts(s, sg.object)), None)
    return Subgoal(action="Put", object=sg.object, receptacle=alt) if alt else sg


def _search_unseen(
    remaining: list[Subgoal], observed: set[str], completed: str, out_of_sight: bool = False
) -> list[Edit]:
    """When the feedback can only say "retry" and the thing the step needs has never been
    seen (or is out of sight now, so that a bare retry would fail the same way), look inside
    an observed container that has not been opened yet."""
    if not remaining:
        return []
    sg = remaining[0]
    wanted = sg.receptacle if sg.action == "Put" and sg.receptacle else sg.object
    if not observed or (wanted in observed and not out_of_sight) or wanted not in af.PICKUPABLE:
        return []
    opened = {c.object for c in find_calls(completed or "") if c.action == "Open"}
    for c in container_order(wanted):
        if c in observed and c not in opened:
            close_after = Subgoal(action="Pickup", object=wanted) if sg.action == "Put" else sg
            return [
                Edit("insert_before", sg, (Subgoal(action="Open", object=c),)),
                Edit("insert_after", close_after, (Subgoal(action="Close", object=c),)),
            ]
    return []


def revise(
    plan_text: str,
    failed_index: str,
    feedback: str,
    observed_text: str,
    subgoal_text: str = "",
    completed: str = "",
    validity: str = "",
) -> list[Subgoal]:
    """The revised plan from the failed step on (``validity``: the check's answer on the
    failed step's frame, which says whether its target was in sight)."""
    plan = parse_plan(plan_text or "")
    try:
        k = max(1, int(str(failed_index).strip()))
    except ValueError:
        k = 1
    remaining = plan[k - 1 :]
    failed = find_calls(subgoal_text or "")
    if failed and (not remaining or remaining[0] != failed[0]):
        j = _index(plan, failed[0])
        remaining = plan[j:] if j is not None else [failed[0], *remaining]
    observed = {
        w.strip()
        for w in (observed_text or "").split(",")
        if w.strip() and not w.strip().startswith("(")
    }
    edits = read_edits(feedback)
    if edits and all(e.kind == "retry" for e in edits):
        out_of_sight = bool(re.search(r"target visible\s*:\s*no\b", validity or "", re.I))
        edits = _search_unseen(remaining, observed, completed, out_of_sight) or edits
    revised = apply_edits(remaining, edits, observed)
    return [s for s in revised if s.object] if revised else revised


__all__ = ["Edit", "apply_edits", "read_edits", "revise"]
