"""Plan-accuracy metrics: exact Subgoal ACC, a relaxed variant, and error categories.

**Exact** (the paper's Subgoal ACC): the predicted subgoal sequence equals the expert's,
triple by triple (action, object, receptacle).

**Relaxed**: the same comparison after :func:`relax` removes, from prediction and expert alike,
the steps that the instruction cannot determine because they depend on where things happen to be
in the scene:

1. *Source-container Open/Close*: an ``Open X`` and its matching ``Close X`` (the next one) when
   nothing was put into ``X`` before or between them and ``X`` is not switched on between them —
   the container only hid an object (or the counter it was sliced on). Opening the fridge to take
   out what the plan cooled there is kept.
2. *Laptop closing*: ``Close Laptop`` directly before ``Pickup Laptop``.
3. *The slicing tool*: ``ButterKnife`` and ``Knife`` count as one type ``Knife`` where they are
   picked up to slice or put down after slicing, since "a knife" names either.
4. *Where the tool goes*: the receptacle of the ``Put`` that sets the slicing tool down is
   ignored (any place will do).

**Error categories** (after Embodied Agent Interface's planning errors), for a wrong plan:
``unparseable`` (no plan could be read), ``hallucinated_object`` (a type outside the vocabulary),
``wrong_order`` (the same steps in another order), ``wrong_object`` (same actions, some object
differs), ``wrong_receptacle`` (same actions and objects, some receptacle differs),
``missing_step`` (expert steps absent from the prediction), ``extra_step`` (predicted steps
absent from the expert's). An episode can have several.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable, Sequence

Triple = tuple[str, str, str | None]

OPENABLE = {"Fridge", "Microwave", "Cabinet", "Drawer", "Safe", "Box", "Laptop"}
TOOLS = {"Knife", "ButterKnife"}
ERROR_CATEGORIES = (
    "unparseable",
    "hallucinated_object",
    "wrong_order",
    "wrong_object",
    "wrong_receptacle",
    "missing_step",
    "extra_step",
)


def as_triples(seq: Iterable[Sequence[str | None]]) -> list[Triple]:
    out: list[Triple] = []
    for s in seq:
        a, o = s[0], s[1]
        r = s[2] if len(s) > 2 else None
        out.append((str(a), str(o), str(r) if r not in (None, "", "None") else None))
    return out


def relax(seq: Sequence[Triple]) -> list[Triple]:
    """Remove and normalise the steps the instruction cannot determine (module docstring)."""
    steps = list(seq)
    drop: set[int] = set()
    # Setting the slicing tool down inside a container: that container's Open/Close go too.
    holding_tool = sliced = False
    for i, (a, o, r) in enumerate(steps):
        if a == "Pickup":
            holding_tool, sliced = o in TOOLS, False
        elif a == "Slice":
            sliced = True
        elif a == "Put" and o in TOOLS and holding_tool and sliced and r in OPENABLE:
            if i > 0 and steps[i - 1][:2] == ("Open", r):
                drop.add(i - 1)
            j = next((k for k in range(i + 1, len(steps)) if steps[k][:2] == ("Close", r)), None)
            if j is not None and all(s[0] != "Put" for s in steps[i + 1 : j]):
                drop.add(j)
    for i, (a, o, _) in enumerate(steps):
        if i in drop:
            continue
        if a != "Open" or o not in OPENABLE:
            continue
        j = next((k for k in range(i + 1, len(steps)) if steps[k][:2] == ("Close", o)), None)
        window = steps[i + 1 : j if j is not None else len(steps)]
        put_before = any(s[0] == "Put" and s[2] == o and s[1] not in TOOLS for s in steps[:i])
        used = any(
            (s[0] == "Put" and s[2] == o and s[1] not in TOOLS)
            or (s[0] in ("ToggleOn", "ToggleOff") and s[1] == o)
            for s in window
        )
        if not put_before and not used:
            drop.add(i)
            if j is not None:
                drop.add(j)
    for i in range(len(steps) - 1):
        if steps[i][:2] == ("Close", "Laptop") and steps[i + 1][:2] == ("Pickup", "Laptop"):
            drop.add(i)
    kept = [s for i, s in enumerate(steps) if i not in drop]
    out: list[Triple] = []
    tool_in_hand = False
    sliced = False
    for a, o, r in kept:
        if a == "Pickup" and o in TOOLS:
            tool_in_hand, sliced = True, False
            out.append((a, "Knife", r))
            continue
        if a == "Slice":
            sliced = True
        if a == "Put" and o in TOOLS and tool_in_hand:
            out.append((a, "Knife", "*" if sliced else r))
            tool_in_hand = False
            continue
        out.append((a, o, r))
    return out


def exact_match(pred: Sequence[Triple], expert: Sequence[Triple]) -> bool:
    return list(pred) == list(expert)


def relaxed_match(pred: Sequence[Triple], expert: Sequence[Triple]) -> bool:
    return relax(pred) == relax(expert)


def error_categories(
    pred: Sequence[Triple] | None, expert: Sequence[Triple], vocabulary: set[str] | None = None
) -> list[str]:
    """The categories of error in ``pred`` (empty for an exact match)."""
    if pred is None or len(pred) == 0:
        return ["unparseable"]
    pred, expert = list(pred), list(expert)
    if pred == expert:
        return []
    errs: list[str] = []
    if vocabulary is not None and any(
        o not in vocabulary or (r is not None and r not in vocabulary) for _, o, r in pred
    ):
        errs.append("hallucinated_object")
    cp, ce = Counter(pred), Counter(expert)
    if cp == ce:
        return errs + ["wrong_order"]
    if len(pred) == len(expert) and [s[0] for s in pred] == [s[0] for s in expert]:
        if any(p[1] != e[1] for p, e in zip(pred, expert, strict=True)):
            errs.append("wrong_object")
        if any(p[2] != e[2] for p, e in zip(pred, expert, strict=True)):
            errs.append("wrong_receptacle")
        return errs
    if ce - cp:
        errs.append("missing_step")
    if cp - ce:
        errs.append("extra_step")
    if not (ce - cp) and not (cp - ce):
        errs.append("wrong_order")
    return errs
