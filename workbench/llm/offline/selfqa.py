"""The Socratic Task Decomposer's answers (self-QA), the CoT ablation's, and reading them back.

:func:`write_std` turns a :class:`TaskAnalysis` into numbered question-answer pairs a person can
read to learn the decomposition; :func:`write_cot` tells the same reasoning as free text. The
Task Planner call gets that text back as ``qa``; :func:`read_qa` recovers what it says (target,
order, tools, place, container) and lets it override the planner's own reading of the
instruction — the plan follows the conversation, as in the paper, and an edited answer changes
the plan.
"""

from __future__ import annotations

import re
from dataclasses import replace

from workbench.language import affordances as af
from workbench.language.interpret import TASK_TYPES, TaskAnalysis, interpret
from workbench.language.mentions import Grounder
from workbench.llm.offline.planning import knife_rest

_INSIDE = af.OPENABLE | {
    "SinkBasin",
    "BathtubBasin",
    "GarbageCan",
    "Cup",
    "Mug",
    "Bowl",
    "Pot",
    "Pan",
    "Sink",
    "Bathtub",
    "LaundryHamper",
}
_STATE_VERB = {
    "Heat": ("heat", "heating", "Microwave"),
    "Cool": ("cool", "cooling", "Fridge"),
    "Clean": ("rinse", "rinsing", "SinkBasin"),
}


def prep(place: str) -> str:
    """``in`` for containers and appliances, ``on`` for surfaces."""
    return "in" if place in _INSIDE else "on"


def _cap(text: str) -> str:
    return text[:1].upper() + text[1:]


def _join(items: list[str]) -> str:
    if len(items) <= 1:
        return "".join(items)
    return ", ".join(items[:-1]) + " and " + items[-1]


def _steps(a: TaskAnalysis, g: Grounder, habit: str) -> list[str]:
    """The sub-tasks in order, as imperative phrases with the scene's type names."""
    t = a.target
    out: list[str] = []
    if a.task_type == "Stack" and a.cut_in_container:
        m, r, whole = a.mrecep_target, a.parent_target, a.object_target
        return [
            f"put the {m} {prep(r)} the {r}",
            f"put the whole {whole} in the {m}",
            f"pick up the {a.knife or g.best(*af.KNIVES)} and slice the {whole} in the {m}, "
            f"so the pieces stay in it",
        ]
    if a.object_sliced:
        rest = knife_rest(a, g, habit)
        out.append(
            f"pick up the {a.knife} and slice the {a.object_target}, put the {a.knife} down {prep(rest)} the {rest} and pick up a slice, the {t}"
        )
    if a.task_type == "Examine":
        action = "switch off" if a.lamp_off else "switch on"
        out.append(f"pick up the {t}")
        out.append(
            f"{action} the {a.toggle_target} while holding the {t}, to look at it by its light"
        )
        return out
    if a.task_type in _STATE_VERB:
        verb, _, appliance = _STATE_VERB[a.task_type]
        appliance = g.best(appliance)
        if not a.object_sliced:
            out.append(_pick_up(a))
        if a.task_type == "Clean":
            out.append(
                f"rinse the {t} in the {appliance}: put it in, turn the {g.best('Faucet')} on and off, and pick it up again"
            )
        elif a.task_type == "Heat":
            out.append(
                f"heat the {t} in the {appliance}: open it, put the {t} in, close it, switch it on and off, open it, take the {t} out and close it"
            )
        else:
            out.append(
                f"cool the {t} in the {appliance}: open it, put the {t} in, close it, open it again, take the {t} out and close it"
            )
    elif not a.object_sliced:
        out.append(_pick_up(a))
    r = a.parent_target
    if a.task_type == "Stack" and a.container_first and not a.object_sliced:
        m = a.mrecep_target
        out.insert(len(out) - 1, f"pick up the {m} and put it {prep(r)} the {r} first")
        out.append(f"put the {t} {prep(m)} the {m}, which then carries the {t}")
    elif a.task_type == "Stack":
        m = a.mrecep_target
        out.append(f"put the {t} {prep(m)} the {m}")
        out.append(f"pick up the {m}, which carries the {t}, and put it {prep(r)} the {r}")
    elif a.task_type == "Pick Two":
        out.append(f"put the first {t} {prep(r)} the {r}")
        second = f"take a second {t} out of the {a.source}" if a.source else f"pick up a second {t}"
        out.append(f"{second} and put it {prep(r)} the {r} as well")
    else:
        out.append(f"put the {t} {prep(r)} the {r}")
    for other in a.also:
        how = (
            f"{_STATE_VERB[a.task_type][0]} it the same way and "
            if a.task_type in _STATE_VERB
            else ""
        )
        out.append(f"pick up the {other}, {how}put it {prep(r)} the {r} as well")
    return out


def _pick_up(a: TaskAnalysis) -> str:
    if a.target == "Laptop":
        return "close the Laptop, which is carried shut, and pick it up"
    if a.source:
        return f"take the {a.target} out of the {a.source}: open it, pick up the {a.target} and close it"
    return f"pick up the {a.target}"


def _gerunds(a: TaskAnalysis) -> list[str]:
    t = a.target
    out = []
    if a.object_sliced:
        out.append(f"slicing the {a.object_target}")
    if a.task_type == "Examine":
        return [
            *out,
            f"picking up the {t}",
            f"switching {'off' if a.lamp_off else 'on'} the {a.toggle_target} to look at it",
        ]
    if a.task_type in _STATE_VERB:
        out.append(f"{_STATE_VERB[a.task_type][1]} the {t}")
    if a.task_type == "Stack":
        out += [
            f"putting the {t} {prep(a.mrecep_target)} the {a.mrecep_target}",
            f"moving the {a.mrecep_target} {prep(a.parent_target)}to the {a.parent_target}",
        ]
    elif a.task_type == "Pick Two":
        out += [
            f"placing a first {t} {prep(a.parent_target)} the {a.parent_target}",
            f"placing a second {t} there as well",
        ]
    else:
        out.append(f"placing the {t} {prep(a.parent_target)} the {a.parent_target}")
    out += [f"placing the {o} there as well" for o in a.also]
    return out


def write_std(
    a: TaskAnalysis, object_types: list[str] | tuple[str, ...], knife_habit: str = "feasible"
) -> str:
    """Numbered self-QA about ``a``: sub-tasks, order, target and state, tools, place, extras."""
    g = Grounder.of(tuple(object_types))
    if a.declined:
        return (
            "Q1: What are the sub-tasks of the instruction?\n"
            f"A1: None: {a.declined}.\n"
            "Q2: Which object is the target?\nA2: None; the robot should leave things as they are."
        )
    described = [(f"What is '{p.span.text}'?", _cap(p.answer()) + ".") for p in a.described]
    if not a.object_target:
        unsure = [p for p in a.described if not p.sure]
        which = (
            f"I am unsure what '{unsure[0].span.text}' is"
            if unsure
            else "I cannot tell which object the instruction is about; no object of this scene is named"
        )
        place = (
            "Nowhere in particular"
            if not a.parent_target
            else _cap(prep(a.parent_target)) + " the " + a.parent_target
        )
        return _numbered(
            [
                *described,
                ("What are the sub-tasks of the instruction?", which + "."),
                (
                    "Which object is the target?",
                    "Unknown. The robot should ask which object is meant.",
                ),
                ("Where must the target end up?", place + "."),
            ]
        )
    t = a.target
    steps = _steps(a, g, knife_habit)
    gerunds = _gerunds(a)
    pairs: list[tuple[str, str]] = list(described)
    pairs.append(
        (
            "What are the sub-tasks of the instruction?",
            f"This is {'an' if a.task_type[0] in 'AEIOU' else 'a'} {a.task_type} task with {len(gerunds)} sub-task{'s' if len(gerunds) > 1 else ''}: {_join(gerunds)}.",
        )
    )
    order = (
        [f"first {steps[0]}"]
        + [f"then {s}" for s in steps[1:-1]]
        + ([f"finally {steps[-1]}"] if len(steps) > 1 else [])
    )
    pairs.append(("In which order must the sub-tasks happen?", _cap("; ".join(order)) + "."))
    state = af.STATE_AFTER.get(a.task_type)
    what = f"The target is the {t}"
    if a.object_sliced:
        what += f", a slice of the {a.object_target}"
    ends = []
    if a.object_sliced:
        ends.append("sliced")
    if state:
        ends.append(state)
    if a.task_type == "Examine":
        where_end = f"held in the robot's hand under the {a.toggle_target}"
    elif a.task_type == "Stack":
        where_end = f"inside the {a.mrecep_target}, {prep(a.parent_target)} the {a.parent_target}"
    else:
        where_end = f"{prep(a.parent_target)} the {a.parent_target}"
    pairs.append(
        (
            "Which object is the target, and in which state must it end?",
            f"{what}; it must end {_join(ends) + ' and ' if ends else ''}{where_end}.",
        )
    )
    tools = []
    if a.object_sliced:
        rest = knife_rest(a, g, knife_habit)
        tools.append(
            f"a {a.knife} to slice the {a.object_target} (the robot holds one thing at a time, so it puts the {a.knife} down {prep(rest)} the {rest} before taking the slice)"
        )
    if a.task_type == "Heat":
        tools.append(
            f"the {g.best('Microwave')} to heat the {t}, switched on only with its door closed"
        )
    elif a.task_type == "Cool":
        tools.append(
            f"the {g.best('Fridge')} to cool the {t}, which gets cold while the door is shut"
        )
    elif a.task_type == "Clean":
        tools.append(
            f"the {g.best('SinkBasin', 'Sink')} and the {g.best('Faucet')} to rinse the {t}"
        )
    elif a.task_type == "Examine":
        tools.append(
            f"the {a.toggle_target} to look at the {t} by its light; the lamp itself is not picked up"
        )
    if a.source:
        tools.append(
            f"the {a.source} holds the {t}, so it is opened before the pickup and closed after it"
        )
    if a.parent_target in af.OPENABLE and a.task_type != "Examine":
        tools.append(
            f"the {a.parent_target} has a door, so it is opened before the put and closed after it"
        )
    pairs.append(
        (
            "Which tools or appliances are needed?",
            _cap("; ".join(tools) if tools else "none: the robot only needs its hand") + ".",
        )
    )
    if a.task_type == "Examine":
        place = f"It stays in the robot's hand while the {a.toggle_target} is switched {'off' if a.lamp_off else 'on'}; it is not put anywhere"
    else:
        place = f"{_cap(prep(a.parent_target))} the {a.parent_target}"
    pairs.append(("Where must the target end up?", place + "."))
    if a.task_type == "Stack":
        extra = f"Yes: a container; the {a.mrecep_target} carries the {t}, so the {t} goes {prep(a.mrecep_target)} the {a.mrecep_target} first and then the {a.mrecep_target} goes {prep(a.parent_target)} the {a.parent_target}"
    elif a.task_type == "Pick Two":
        extra = f"Yes: two {t} objects; the robot can hold only one, so it places them one after the other"
    else:
        extra = f"No: a single {t}, carried by hand"
    pairs.append(("Are two objects involved, or a container that carries the target?", extra + "."))
    lacking = a.lacking(
        (a.object_target, a.parent_target, a.mrecep_target, a.toggle_target, *a.also),
        object_types,
    )
    if lacking:
        pairs.append(
            (
                "Does the scene have everything the task needs?",
                f"No: there is no {' and no '.join(lacking)} in this scene's object list.",
            )
        )
    if a.cues:
        pairs.append(
            ("Which words of the instruction point to this reading?", "; ".join(a.cues) + ".")
        )
    return _numbered(pairs)


def _numbered(pairs: list[tuple[str, str]]) -> str:
    return "\n".join(f"Q{i}: {q}\nA{i}: {ans}" for i, (q, ans) in enumerate(pairs, start=1))


def write_cot(
    a: TaskAnalysis, object_types: list[str] | tuple[str, ...], knife_habit: str = "feasible"
) -> str:
    """The same reasoning as a zero-shot chain of thought (no question-answer form)."""
    g = Grounder.of(tuple(object_types))
    if a.declined:
        return f"Let's think step by step. {a.declined[:1].upper() + a.declined[1:]}."
    if not a.object_target:
        return "Let's think step by step. The instruction names no object I can find in this scene, so I cannot decompose it."
    steps = _steps(a, g, knife_habit)
    lines = [
        "Let's think step by step.",
        f"The instruction asks for a {a.task_type} task, and the object to handle is the {a.target}.",
    ]
    for k, s in enumerate(steps):
        lead = "First" if k == 0 else "Finally" if k == len(steps) - 1 else "Then"
        lines.append(f"{lead}, the robot should {s}.")
    if a.task_type != "Examine":
        lines.append(f"So the {a.target} ends up {prep(a.parent_target)} the {a.parent_target}.")
    return " ".join(lines)


# ---------------------------------------------------------------------------------------------
# Reading a conversation back
# ---------------------------------------------------------------------------------------------
_WORDS = r"([A-Za-z]+(?: [A-Za-z]+){0,2})"


def _name(g: Grounder, phrase: str) -> str | None:
    words = phrase.split()
    for k in range(len(words), 0, -1):
        n = g.name(" ".join(words[:k]))
        if n:
            return n
    return None


def _first(text: str, patterns: list[str], g: Grounder) -> str | None:
    for p in patterns:
        for m in re.finditer(p, text, re.I):
            n = _name(g, m.group(1))
            if n:
                return n
    return None


_TYPE_CUES: tuple[tuple[str, str], ...] = (
    (
        "Examine",
        r"\b(?:switch|turn)(?:ing|es|s)? (?:on|off)\b[^.]*\b(?:lamp|light)|\bby (?:its|the) light\b",
    ),
    ("Stack", r"\bcarries the\b|\bcarr(?:y|ied) (?:the|it) \w+ (?:with|in)\b|\bcontainer\b"),
    ("Heat", r"\bheat(?:ed|ing)?\b|\bhot\b|\bwarm(?:ed|ing)?\b|\bmicrowave it\b"),
    ("Cool", r"\bcool(?:ed|ing)?\b|\bchill(?:ed|ing)?\b|\bcold\b"),
    ("Clean", r"\brins(?:e|ed|ing)\b|\bclean(?:ed|ing)?\b|\bwash(?:ed|ing)?\b"),
    ("Pick Two", r"\btwo \w+\b|\bsecond\b|\bboth\b"),
)
_NEGATED = re.compile(r"\b(?:no|not|without|never|nor|neither|none)\b(?:\W+\w+){0,3}\W*$", re.I)


def _task_type(text: str) -> str | None:
    """The task type a conversation states, or the first kind of sub-task its answers name
    (questions are skipped: they list every kind; negated mentions are skipped too)."""
    m = re.search(r"\bthis is an? (Pick Two|Pick|Examine|Clean|Heat|Cool|Stack) task", text, re.I)
    if m:
        return next(t for t in TASK_TYPES if t.lower() == m.group(1).lower())
    answers = [ln for ln in text.splitlines() if not re.match(r"\s*\**\s*Q\d+\s*[:.)]", ln, re.I)]
    low = "\n".join(answers).lower()
    for ttype, pattern in _TYPE_CUES:
        for hit in re.finditer(pattern, low):
            if not _NEGATED.search(low[max(0, hit.start() - 40) : hit.start()]):
                return ttype
    return None


def read_qa(qa: str, instruction: str, object_types: list[str] | tuple[str, ...]) -> TaskAnalysis:
    """The task as the self-QA (or chain of thought) describes it, filled in from the
    instruction where the text is silent."""
    base = interpret(instruction, object_types)
    text = qa or ""
    if not text.strip() or text.strip() == "(none)":
        return base
    g = Grounder.of(tuple(object_types))
    changes: dict[str, object] = {}
    ttype = _task_type(text)
    if ttype:
        changes["task_type"] = ttype
    target = _first(
        text,
        [
            rf"\btarget(?: object)? is (?:the |an? )?(?:(?:slice|piece) of (?:the |an? )?)?{_WORDS}",
            rf"\bobject to (?:handle|move|carry) is (?:the |an? )?{_WORDS}",
        ],
        g,
    )
    if target:
        sliced = (target.endswith("Sliced") and len(target) > 6) or bool(
            re.search(r"\btarget(?: object)? is (?:the |an? )?(?:slice|piece) of", text, re.I)
        )
        changes["object_target"] = target.removesuffix("Sliced") if sliced else target
        changes["object_sliced"] = (
            sliced
            or bool(re.search(r"\bslic(e|ing)\b", text, re.I))
            and (target.removesuffix("Sliced") in af.SLICEABLE)
        )
    kind = changes.get("task_type", base.task_type)
    if kind != "Examine":
        dest = _first(
            text,
            [
                r"(?:^|\n)A\d+: (?:In|On|At) (?:the )?([A-Za-z]+(?: [A-Za-z]+)?)\.",
                rf"\bends? up (?:in|on|at|inside) (?:the )?{_WORDS}",
                rf"\b(?:final (?:location|place|destination) is|must be (?:placed|put) (?:in|on|at|inside)) (?:the |an? )?{_WORDS}",
                rf"\bfinally,? (?:the robot should )?(?:put|place|pick up) [^.;]*? (?:in|on|at|to) the {_WORDS}",
            ],
            g,
        )
        if dest:
            changes["parent_target"] = dest
    if kind == "Stack":
        mrecep = _first(
            text,
            [
                rf"\bthe {_WORDS} carries the\b",
                rf"\bpick up the {_WORDS}, which carries\b",
                rf"\bthe {_WORDS}, which then carries\b",
            ],
            g,
        )
        changes["container_first"] = bool(
            re.search(r"\bput it (?:in|on|at) the [A-Za-z ]+ first\b", text)
        )
        if mrecep:
            changes["mrecep_target"] = mrecep
    else:
        changes["mrecep_target"] = ""
    also = []
    for m in re.finditer(
        rf"\bpick up the {_WORDS}, (?:[a-z]+ it the same way and )?put it (?:in|on|at|inside) the [A-Za-z]+ as well\b",
        text,
    ):
        name = _name(g, m.group(1))
        if name and name not in also:
            also.append(name)
    changes["also"] = tuple(also)
    source = _first(
        text,
        [rf"\bthe {_WORDS} holds the\b", rf"\btake the [A-Za-z]+ out of the {_WORDS}: open it\b"],
        g,
    )
    changes["source"] = source if source in af.OPENABLE else ""
    knife = re.search(r"\b(ButterKnife|Knife)\b", text)
    if knife and changes.get("object_sliced", base.object_sliced):
        changes["knife"] = knife.group(1)
        rest = _first(text, [rf"\bputs? the {knife.group(1)} down (?:in|on|at) the {_WORDS}"], g)
        if rest:
            changes["knife_place"] = rest
    if kind == "Examine":
        lamp = re.search(r"\b(DeskLamp|FloorLamp)\b", text)
        if lamp:
            changes["toggle_target"] = lamp.group(1)
        switch = re.search(r"\bswitch(?:ing)? (on|off) the (?:DeskLamp|FloorLamp)\b", text)
        if switch:
            changes["lamp_off"] = switch.group(1) == "off"
        if not base.toggle_target and "toggle_target" not in changes:
            changes["toggle_target"] = g.best(*af.LAMPS)
    if changes.get("object_sliced") is False:
        changes["knife"] = ""
        changes["knife_place"] = ""
    elif changes.get("object_sliced") and not (changes.get("knife") or base.knife):
        changes["knife"] = g.best(*af.KNIVES)
    return replace(base, **changes)  # type: ignore[arg-type]
