"""Reading LLM text: plans, self-QA pairs and validity verdicts, in the variety real models write.

Plans come as ``1. Pickup(Knife)``, ``1) (Pickup, Knife)``, ``Step 2: Put AppleSliced in
DiningTable``, ``- PickupObject: Knife``, ``[["Pickup", "Knife", null], ...]``, with bold, code
ticks, trailing commentary and prose around them. Every line that is not a usable subgoal becomes
a warning, never an exception; only a reply with no subgoal at all is a :class:`PlanParseError`.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field

from workbench.core.errors import PlanParseError
from workbench.core.types import QAPair, Subgoal
from workbench.planner.grounding import Grounder

ACTION_SYNONYMS: dict[str, str] = {
    "pickup": "Pickup",
    "pickupobject": "Pickup",
    "pick": "Pickup",
    "pickup up": "Pickup",
    "take": "Pickup",
    "grab": "Pickup",
    "grasp": "Pickup",
    "get": "Pickup",
    "lift": "Pickup",
    "put": "Put",
    "putobject": "Put",
    "place": "Put",
    "putdown": "Put",
    "drop": "Put",
    "set": "Put",
    "open": "Open",
    "openobject": "Open",
    "close": "Close",
    "closeobject": "Close",
    "shut": "Close",
    "toggleon": "ToggleOn",
    "toggleobjecton": "ToggleOn",
    "turnon": "ToggleOn",
    "switchon": "ToggleOn",
    "toggleoff": "ToggleOff",
    "toggleobjectoff": "ToggleOff",
    "turnoff": "ToggleOff",
    "switchoff": "ToggleOff",
    "slice": "Slice",
    "sliceobject": "Slice",
    "cut": "Slice",
    "chop": "Slice",
    "push": "Push",
    "slide": "Push",
}

NAVIGATION_WORDS = {
    "navigate",
    "goto",
    "gotolocation",
    "go",
    "walk",
    "move",
    "moveahead",
    "find",
    "look",
    "lookat",
    "rotate",
    "turn",
}

_LIST_MARK = re.compile(
    r"^\s*(?:[-*•]\s*)?(?:\(?(?:step|subgoal)?\s*\d+\s*[.):\]-]+\s*|\(?[a-z]\)\s+|[-*•]\s+)",
    re.I,
)
_CALL = re.compile(r"^([A-Za-z][A-Za-z ]*?)\s*[\(\[]\s*([^()\[\]]*?)\s*[\)\]]")
_TUPLE = re.compile(r"^[\(\[]\s*([^()\[\]]+?)\s*[\)\]]")
_PREPOSITIONS = re.compile(
    r"\s+(?:in|into|inside|on|onto|on top of|in the|at|to|under|beside|next to|within)\s+", re.I
)


@dataclass
class ParsedPlan:
    subgoals: list[Subgoal]
    warnings: list[str] = field(default_factory=list)


def _clean(line: str) -> str:
    line = line.replace("**", "").replace("`", "").replace("__", "")
    return line.strip()


def _action(word: str, actions: set[str]) -> str | None:
    key = re.sub(r"[^a-z]", "", word.lower())
    if not key:
        return None
    for a in actions:
        if key == a.lower():
            return a
    canon = ACTION_SYNONYMS.get(key)
    if canon in actions:
        return canon
    return None


def _split_head(text: str, actions: set[str]) -> tuple[str | None, str]:
    """Split ``"pick up the knife"`` into (``Pickup``, ``"the knife"``)."""
    words = text.split()
    for n in (3, 2, 1):
        if len(words) >= n:
            act = _action("".join(words[:n]), actions)
            if act:
                return act, " ".join(words[n:])
    return None, text


def _parse_line(
    line: str, actions: set[str], grounder: Grounder
) -> tuple[Subgoal | None, str | None, bool]:
    """Returns (subgoal, warning, looked_like_a_step)."""
    body = _LIST_MARK.sub("", line, count=1).strip()
    # Trailing commentary: "Pickup(Knife) - to slice the apple", "Put(...) # note".
    m = _CALL.match(body)
    args: list[str]
    if m:
        act = _action(m.group(1), actions)
        args = [a.strip().strip("\"'") for a in m.group(2).split(",")]
        head = m.group(1)
    else:
        t = _TUPLE.match(body)
        if t:
            parts = [a.strip().strip("\"'") for a in t.group(1).split(",")]
            head, args = parts[0], parts[1:]
            act = _action(head, actions)
        else:
            body = re.split(r"\s+(?:-|–|—|#|//)\s+|\s*\((?:to|so|for|because)\b", body)[0]
            body = body.rstrip(".;")
            if ":" in body:
                left, right = body.split(":", 1)
                if _action(left, actions):
                    body = f"{left} {right}"
            act, rest = _split_head(body, actions)
            head = body.split()[0] if body.split() else ""
            if act is None:
                looked = (
                    bool(_LIST_MARK.match(line)) and head.lower().strip(":") in NAVIGATION_WORDS
                )
                if looked:
                    return None, f"skipped navigation step: {line.strip()}", True
                return None, None, False
            parts = rest.split(",", 1) if "," in rest else _PREPOSITIONS.split(rest, maxsplit=1)
            args = [p.strip() for p in parts if p.strip()]
    if act is None:
        key = re.sub(r"[^a-z]", "", head.lower())
        if key in NAVIGATION_WORDS:
            return None, f"skipped navigation step: {line.strip()}", True
        return None, f"unknown action {head.strip()!r} in: {line.strip()}", True
    args = [a for a in args if a and a.lower() not in ("none", "null", "nil", "-", "")]
    if not args:
        return None, f"no object in: {line.strip()}", True
    obj = grounder.ground(args[0])
    rec = grounder.ground(args[1]) if len(args) > 1 else None
    warn = None
    obj_type = obj.type
    if obj_type is None:
        obj_type = re.sub(r"[^A-Za-z0-9]", "", args[0].title()) or args[0]
        warn = f"object {args[0]!r} is not in the scene"
    rec_type = None
    if rec is not None:
        rec_type = rec.type
        if rec_type is None:
            rec_type = re.sub(r"[^A-Za-z0-9]", "", args[1].title()) or args[1]
            warn = f"receptacle {args[1]!r} is not in the scene"
    if act == "Put" and rec_type is None:
        return None, f"Put without a receptacle: {line.strip()}", True
    return Subgoal(action=act, object=obj_type, receptacle=rec_type), warn, True


def _parse_json(text: str, actions: set[str], grounder: Grounder) -> ParsedPlan | None:
    start = text.find("[")
    if start < 0:
        return None
    try:
        data = json.loads(text[start : text.rfind("]") + 1])
    except (json.JSONDecodeError, ValueError):
        return None
    if not isinstance(data, list) or not data or not all(isinstance(x, list | dict) for x in data):
        return None
    lines = []
    for x in data:
        if isinstance(x, dict):
            vals = [x.get("action"), x.get("object"), x.get("receptacle")]
        else:
            vals = list(x) + [None] * 3
        vals = [str(v) for v in vals[:3] if v not in (None, "", "null")]
        lines.append(f"{vals[0]}({', '.join(vals[1:])})" if vals else "")
    return parse_plan("\n".join(lines), actions, grounder, _json=False)


def parse_plan(
    text: str, actions: list[str] | set[str], grounder: Grounder, _json: bool = True
) -> ParsedPlan:
    """Read the subgoals out of a Task Planner reply.

    Raises:
        PlanParseError: the reply holds no usable subgoal at all.
    """
    acts = set(actions)
    if _json and text.lstrip().startswith("["):
        parsed = _parse_json(text, acts, grounder)
        if parsed and parsed.subgoals:
            return parsed
    subgoals: list[Subgoal] = []
    warnings: list[str] = []
    started = False
    for raw in text.splitlines():
        line = _clean(raw)
        if not line:
            continue
        sg, warn, looked = _parse_line(line, acts, grounder)
        if warn:
            warnings.append(warn)
        if sg is not None:
            subgoals.append(sg)
            started = True
        elif started and not looked and not _LIST_MARK.match(line):
            # Prose after the list ("This plan ensures ...") ends the plan.
            break
    if not subgoals:
        first = next((ln.strip() for ln in text.splitlines() if ln.strip()), "")
        if _DECLINED.match(first):
            # The planner says why it will not plan: that reason is the message.
            joined = " ".join(text.split())
            reason = _PLAN_REFUSAL.sub("", joined, count=1)
            if reason != joined:
                reason = reason[:1].upper() + reason[1:]
            raise PlanParseError(
                "the planner made no plan: "
                + (reason if len(reason) <= 240 else reason[:237] + "...")
            )
        raise PlanParseError(
            "no subgoal could be read from the planner's reply"
            + (f" (it began: {first[:80]!r})" if first else " (it was empty)")
        )
    return ParsedPlan(subgoals, warnings)


_DECLINED = re.compile(r"^\W*(i\s+)?(cannot|can't|can not|am unable|won't|will not)\b", re.I)
"""A reply that declines to plan ("I cannot make a plan. There is no purple block ...")."""
_PLAN_REFUSAL = re.compile(
    r"^\W*I\s+(?:cannot|can't|can not)\s+(?:make|write|give|produce)\s+(?:a\s+)?plan\s*[:.]\s*(?=\S)",
    re.I,
)
"""The refusal itself, dropped from the message when a reason follows it."""
_Q = re.compile(r"^\s*(?:[-*]\s*)?(?:Q(?:uestion)?\s*\d*|\d+\s*[.)]\s*Q)\s*[:.)]\s*(.*)$", re.I)
_A = re.compile(r"^\s*(?:[-*]\s*)?A(?:nswer)?\s*\d*\s*[:.)]\s*(.*)$", re.I)


def parse_qa(text: str) -> list[QAPair]:
    """Read ``Q1: ... / A1: ...`` pairs (tolerating bold, numbering and wrapped lines)."""
    pairs: list[QAPair] = []
    q: str | None = None
    a: str | None = None
    for raw in text.splitlines():
        line = _clean(raw)
        if not line:
            continue
        mq, ma = _Q.match(line), _A.match(line)
        if mq:
            if q is not None and a is not None:
                pairs.append(QAPair(question=q, answer=a))
            q, a = mq.group(1).strip(), None
        elif ma and q is not None:
            a = ma.group(1).strip()
        elif a is not None:
            a = f"{a} {line}"
        elif q is not None:
            q = f"{q} {line}"
    if q is not None and a is not None:
        pairs.append(QAPair(question=q, answer=a))
    return pairs


@dataclass
class Verdict:
    valid: bool
    target_visible: bool | None
    feasible: bool | None
    reason: str
    understood: bool
    """False when no verdict could be read (the loop then treats it as invalid)."""


def _yes_no(text: str, label: str) -> bool | None:
    m = re.search(label + r"\s*[:=-]\s*\**\s*(yes|no|true|false)", text, re.I)
    if not m:
        return None
    return m.group(1).lower() in ("yes", "true")


def parse_verdict(text: str) -> Verdict:
    """Read a validity answer; an unreadable one is ``invalid`` (re-planning is the safe side)."""
    clean = _clean(text)
    visible = _yes_no(clean, r"target\s+visible")
    feasible = _yes_no(clean, r"action\s+feasible")
    m = re.search(r"verdict\s*[:=-]\s*\**\s*(in)?valid", clean, re.I)
    reason_m = re.search(r"reason\s*[:=-]\s*(.+)", clean, re.I)
    reason = (
        reason_m.group(1).strip()
        if reason_m
        else clean.strip().splitlines()[0]
        if clean.strip()
        else ""
    )
    if m:
        return Verdict(m.group(1) is None, visible, feasible, reason, True)
    if visible is not None and feasible is not None:
        return Verdict(visible and feasible, visible, feasible, reason, True)
    low = clean.lower()
    if re.search(r"\b(invalid|not valid|infeasible|not feasible)\b", low):
        return Verdict(False, visible, feasible, reason, True)
    if re.search(r"\bvalid\b", low):
        return Verdict(True, visible, feasible, reason, True)
    return Verdict(False, visible, feasible, reason or "no verdict could be read", False)
