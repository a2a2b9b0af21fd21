"""The offline reasoner's answers on the UR5e tabletop: self-QA, plans, validity, feedback.

The same prompt templates as in the household, answered from the same inputs a real model gets:
the instruction and the scene's vocabulary for the Socratic Task Decomposer and the Task Planner,
the failed subgoal, what the robot believes it holds and the frame's detections for the validity
and feedback calls, the feedback text for re-planning. The reasoner reads a request this way when
its domain is the tabletop (:attr:`~workbench.llm.protocol.ChatRequest.domain`).

The self-QA ends with the whole sequence in plain words ("open RedBox; move RedBlock into
RedBox; ..."); the Task Planner reads its plan from that answer, so the plan follows the
conversation (an edited answer changes the plan), and falls back on its own reading of the
instruction (:mod:`workbench.language.tabletop_language`) where the conversation is silent.
"""

from __future__ import annotations

import re
from typing import Any

from workbench.core.types import Detection, Subgoal
from workbench.language.tabletop_language import (
    COLOUR_ORDER,
    Op,
    Reading,
    is_container,
    plan_ops,
    read_instruction,
)
from workbench.language.tabletop_words import OTHER_COLOURS
from workbench.llm.offline.canonical import find_calls, render_plan
from workbench.llm.offline.replan import revise
from workbench.llm.offline.tabletop_vision import feedback_text, look
from workbench.llm.offline.vision import validity_text


def _types(inputs: dict[str, Any]) -> list[str]:
    raw = str(inputs.get("objects", "") or "")
    types = [
        t.strip() for t in re.split(r"[,\n]", raw) if t.strip() and not t.strip().startswith("(")
    ]
    return types


def _rules(inputs: dict[str, Any]) -> str:
    """The scene's rules as the prompt gives them (its colour order, for stacks)."""
    return str(inputs.get("rules", "") or "")


def _join(items: list[str]) -> str:
    if len(items) <= 1:
        return "".join(items)
    return ", ".join(items[:-1]) + " and " + items[-1]


def _prep(target: str) -> str:
    return "into" if is_container(target) or target.endswith("Cup") else "onto"


def _phrase(op: Op) -> str:
    if op.kind == "place":
        return f"move {op.obj} {_prep(op.target or '')} {op.target}"
    if op.kind == "push":
        return f"push {op.obj} against {op.target}" if op.target else f"push {op.obj} forward"
    if op.kind == "pickup":
        return f"pick up {op.obj}"
    return f"{op.kind} {op.obj}"


def _sequence(ops: list[Op]) -> list[str]:
    """The plan in words, with the opening a Put needs made explicit."""
    out: list[str] = []
    opened: set[str] = set()
    for op in ops:
        if op.kind == "place" and op.target and is_container(op.target) and op.target not in opened:
            out.append(f"open {op.target}")
            opened.add(op.target)
        if op.kind == "open":
            if op.obj in opened:
                continue
            opened.add(op.obj)
        if op.kind == "close":
            opened.discard(op.obj)
        out.append(_phrase(op))
    return out


def _final_places(ops: list[Op]) -> list[str]:
    where: dict[str, str] = {}
    for op in ops:
        if op.kind == "place" and op.target:
            where[op.obj] = op.target
    return [f"{o} {'in' if _prep(t) == 'into' else 'on'} {t}" for o, t in where.items()]


_KIND_NAMES = {"block": "Block", "cube": "Block", "cup": "Cup", "mug": "Cup", "box": "Box"}
_FIXED = ("Box", "Drawer", "Plate")


def _plural(kind: str) -> str:
    return kind.lower() + ("es" if kind.endswith("x") else "s")


def why_nothing(instruction: str, types: list[str]) -> str:
    """Why an instruction gives the robot nothing to do, in one sentence, from its words and the
    scene's vocabulary: a colour the table does not have, things that cannot be moved, or
    nothing of the table named at all."""
    text = instruction.lower()
    for colour, word in re.findall(r"\b([a-z]+)\s+(block|cube|cup|mug|box)(?:e?s)?\b", text):
        kind = _KIND_NAMES[word]
        have = [c.lower() for c in COLOUR_ORDER if f"{c}{kind}" in types]
        known = colour.capitalize() in COLOUR_ORDER
        if (
            (known or colour in OTHER_COLOURS)
            and f"{colour.capitalize()}{kind}" not in types
            and have
        ):
            listed = ", ".join(have[:-1]) + f" and {have[-1]}" if len(have) > 1 else have[0]
            return f"There is no {colour} {word} on this table; the {_plural(kind)} are {listed}."
    named = {k for w, k in _KIND_NAMES.items() if re.search(rf"\b{w}(?:e?s)?\b", text)}
    named |= {k for k in ("Drawer", "Plate") if re.search(rf"\b{k.lower()}s?\b", text)}
    if named and named <= set(_FIXED):
        return (
            "The boxes, the drawer and the plate stay where they are; only the blocks, the cups "
            "and the ball can be moved."
        )
    return (
        "It names nothing on this table that the robot can act on (the table has blocks, cups, "
        "boxes with lids, a drawer, a plate and a ball)."
    )


def write_std(reading: Reading, why: str = "") -> str:
    """Numbered self-questions and answers about the instruction (``why``: the reason there is
    nothing to do, when there is nothing)."""
    ops = reading.ops
    pairs: list[tuple[str, str]] = []
    if not ops:
        pairs.append(
            (
                "What does the instruction ask the robot to do?",
                why or "It names nothing on this table that the robot can act on.",
            )
        )
        pairs.extend(("Is anything left unclear?", n) for n in reading.notes)
        return _render(pairs)
    clauses = reading.clauses
    subtasks = [f"({k}) {c}" for k, c in enumerate(clauses, 1)] if len(clauses) > 1 else clauses
    pairs.append(("What are the sub-tasks of the instruction?", "; ".join(subtasks) + "."))
    pairs.append(
        (
            "In which order must the sub-tasks happen?",
            "In the order the instruction gives them"
            + (", one after the other." if len(clauses) > 1 else "."),
        )
    )
    finals = _final_places(ops)
    if finals:
        pairs.append(("Where must each object end up?", "; ".join(finals) + "."))
    needs_open = []
    for op in ops:
        if (
            op.kind == "place"
            and op.target
            and is_container(op.target)
            and op.target not in needs_open
        ):
            needs_open.append(op.target)
    closes = [op.obj for op in ops if op.kind == "close"]
    opens = [op.obj for op in ops if op.kind == "open" and op.explicit]
    if needs_open or closes or opens:
        parts = []
        if needs_open:
            parts.append(
                f"{_join(needs_open)} must be open before anything goes in, and opening needs an "
                "empty gripper, so each is opened before the object is picked up"
            )
        if opens:
            parts.append(f"the instruction asks to open {_join(opens)}")
        if closes:
            parts.append(f"{_join(closes)} must be closed afterwards")
        pairs.append(("Which boxes or drawers must be opened or closed?", "; ".join(parts) + "."))
    for stack in reading.stacks:
        pairs.append(
            (
                "What is the stacking order?",
                f"From the bottom up: {', '.join(stack)}. Each one goes on top of the one before; "
                "the colour order is red, blue, green, yellow.",
            )
        )
    pushes = [op for op in ops if op.kind == "push"]
    if pushes:
        pairs.append(
            (
                "What has to be pushed, and where to?",
                "; ".join(
                    f"the {op.obj} slides against the {op.target}"
                    if op.target
                    else f"the {op.obj} slides forward"
                    for op in pushes
                )
                + ".",
            )
        )
    for note in reading.notes:
        pairs.append(("Is anything asked for that cannot be done?", note))
    pairs.append(("What is the whole sequence, step by step?", "; ".join(_sequence(ops)) + "."))
    return _render(pairs)


def write_cot(reading: Reading) -> str:
    if not reading.ops:
        return "Let's think step by step. The instruction names nothing on this table I can act on."
    lines = ["Let's think step by step."]
    for k, c in enumerate(reading.clauses, 1):
        lines.append(f"Part {k} of the instruction: {c}.")
    for stack in reading.stacks:
        lines.append(f"The stack goes from the bottom up: {', '.join(stack)}.")
    lines.extend(reading.notes)
    lines.append(
        "Boxes and the drawer must be opened, with an empty gripper, before a Put into them."
    )
    lines.append("So the steps are: " + "; ".join(_sequence(reading.ops)) + ".")
    return "\n".join(lines)


def _render(pairs: list[tuple[str, str]]) -> str:
    return "\n".join(f"Q{k}: {q}\nA{k}: {a}" for k, (q, a) in enumerate(pairs, 1))


_STEP_PATTERNS = (
    (re.compile(r"\b(open|close)\s+(?:the\s+)?([A-Z][A-Za-z]+)"), "openclose"),
    (
        re.compile(
            r"\b(?:move|put|place)\s+(?:the\s+)?([A-Z][A-Za-z]+)\s+(?:into|onto|in|on|on top of)\s+(?:the\s+)?([A-Z][A-Za-z]+)"
        ),
        "place",
    ),
    (
        re.compile(
            r"\bpush\s+(?:the\s+)?([A-Z][A-Za-z]+)\s+(?:against|towards|toward|to)\s+(?:the\s+)?([A-Z][A-Za-z]+)"
        ),
        "push",
    ),
    (re.compile(r"\bpush\s+(?:the\s+)?([A-Z][A-Za-z]+)\s+forward"), "push1"),
    (re.compile(r"\bpick\s+up\s+(?:the\s+)?([A-Z][A-Za-z]+)"), "pickup"),
)


def read_sequence(text: str, types: list[str]) -> list[Op] | None:
    """Ops from the self-QA's (or chain of thought's) step-by-step answer, if it has one."""
    m = re.search(
        r"(?:whole sequence, step by step\?\s*\nA\d+:|steps are:)\s*(.+)", text or "", re.I
    )
    if not m:
        return None
    vocab = set(types)
    found: list[tuple[int, Op]] = []
    for rx, kind in _STEP_PATTERNS:
        for hit in rx.finditer(m.group(1)):
            g = hit.groups()
            if any(x not in vocab for x in g if x and x[:1].isupper()):
                continue
            if kind == "openclose":
                op = Op(g[0].lower(), g[1])
            elif kind == "place":
                op = Op("place", g[0], g[1])
            elif kind == "push":
                op = Op("push", g[0], g[1])
            elif kind == "push1":
                op = Op("push", g[0], None)
            else:
                op = Op("pickup", g[0])
            found.append((hit.start(), op))
    found.sort(key=lambda x: x[0])
    return [op for _, op in found] or None


# ----------------------------------------------------------------------------- answers


def answer_std(inputs: dict[str, Any]) -> str:
    instruction, types = str(inputs.get("instruction", "")), _types(inputs)
    reading = read_instruction(instruction, types, _rules(inputs))
    return write_std(reading, why_nothing(instruction, types))


def answer_cot(inputs: dict[str, Any]) -> str:
    instruction = str(inputs.get("instruction", ""))
    return write_cot(read_instruction(instruction, _types(inputs), _rules(inputs)))


def answer_tp(inputs: dict[str, Any], use_qa: bool) -> str:
    types = _types(inputs)
    ops = read_sequence(str(inputs.get("qa", "") or ""), types) if use_qa else None
    if ops is None:
        ops = read_instruction(str(inputs.get("instruction", "")), types, _rules(inputs)).ops
    steps = plan_ops(ops)
    if not steps:
        why = why_nothing(str(inputs.get("instruction", "")), types)
        return f"I cannot make a plan. {why}"
    return render_plan(steps)


def answer_replan(inputs: dict[str, Any]) -> str:
    completed = str(inputs.get("completed", ""))
    steps = revise(
        str(inputs.get("plan", "")),
        str(inputs.get("failed_index", "1")),
        str(inputs.get("feedback", "")),
        str(inputs.get("observed", "")),
        str(inputs.get("subgoal", "")),
        completed,
    )
    asked = {c.object for c in find_calls(str(inputs.get("feedback", ""))) if c.action == "Open"}
    steps = _drop_reopens(_reclose(steps, completed), completed, asked)
    return render_plan(steps) if steps else "No steps remain: the task is complete."


def _drop_reopens(steps: list[Subgoal], completed: str, asked: set[str]) -> list[Subgoal]:
    """After a search opened boxes or the drawer (the feedback's Opens, ``asked``), drop the
    plan's own later Open of any of them (it would fail as already open) unless it is closed
    again in between."""
    del completed
    out: list[Subgoal] = []
    searched: set[str] = set()
    for sg in steps:
        if sg.action == "Open" and sg.object in asked:
            if sg.object in searched:
                continue
            searched.add(sg.object)
        elif sg.action == "Close":
            searched.discard(sg.object)
            asked.discard(sg.object)
        out.append(sg)
    return out


def _reclose(steps: list[Subgoal], completed: str) -> list[Subgoal]:
    """A box or drawer the plan closed on purpose and a search now opens again is closed again
    once the found object has been put down (closing needs an empty gripper), unless something
    still goes into it later."""
    closed_on_purpose: set[str] = set()
    for sg in find_calls(completed or ""):
        if sg.action == "Close":
            closed_on_purpose.add(sg.object)
        elif sg.action == "Open":
            closed_on_purpose.discard(sg.object)
    out = list(steps)
    k = 0
    while k < len(out) and out[k].action == "Open":
        k += 1
    reopened = [s.object for s in out[:k] if s.object in closed_on_purpose]
    if not reopened or k >= len(out) or out[k].action not in ("Pickup", "Push"):
        return out
    put = next((j for j in range(k + 1, len(out)) if out[j].action == "Put"), len(out) - 1)
    later = {s.receptacle for s in out[put:] if s.action == "Put"}
    closes = [Subgoal(action="Close", object=c) for c in reopened if c not in later]
    return out[: put + 1] + closes + out[put + 1 :]


def answer_validity(inputs: dict[str, Any], dets: list[Detection]) -> str:
    return validity_text(look(str(inputs.get("subgoal", "")), str(inputs.get("held", "")), dets))


def answer_feedback(inputs: dict[str, Any], dets: list[Detection]) -> str:
    seen = look(str(inputs.get("subgoal", "")), str(inputs.get("held", "")), dets)
    return feedback_text(seen, dets)


def answer(template: str, inputs: dict[str, Any], dets: list[Detection]) -> str | None:
    """The answer for one of the known templates (``None`` for another template)."""
    if template == "std":
        return answer_std(inputs)
    if template == "cot":
        return answer_cot(inputs)
    if template == "tp":
        return answer_tp(inputs, use_qa=True)
    if template == "tp_nostd":
        return answer_tp(inputs, use_qa=False)
    if template == "validity":
        return answer_validity(inputs, dets)
    if template == "feedback":
        return answer_feedback(inputs, dets)
    if template == "replan":
        return answer_replan(inputs)
    return None


__all__ = ["answer", "look", "read_sequence", "write_std"]
