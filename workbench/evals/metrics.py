"""Plan-accuracy metrics: exact Subgoal ACC, a relaxed variant, and error categories.

**Exact** (the paper's Subgoal ACC): the predicted subgoal sequence equals the expert's,
triple by triple (action, object, receptacle).

**Relaxed**: the same comparison after :func:`relax` rewrites prediction and expert alike,
removing or merging what the instruction cannot determine because it depends on where things
happen to be in the scene, or on which of two equally fitting things the scene contains. The
rules, applied in this order:

1. *Source-container Open/Close*: an ``Open X`` (X openable: Fridge, Microwave, Cabinet,
   Drawer, Safe, Box, Laptop) and its matching ``Close X`` (the next one) are dropped when
   nothing but a knife was put into ``X`` before the ``Open`` or between the two, and ``X`` is
   not switched on or off between them: the container only hid an object (or the place where
   it was sliced). Opening the fridge to take out what the plan cooled there is kept. When the
   slicing tool is set down inside an openable ``X`` right after slicing, the ``Open X`` before
   that ``Put`` and the next ``Close X`` (if nothing else is put in between) go too.
2. *Laptop closing*: ``Close Laptop`` directly before ``Pickup Laptop`` is dropped (ALFRED
   closes an open laptop before it can be carried).
3. *Relocating what is to be cut*: a ``Pickup X``, ``Put X R`` pair directly followed by a
   knife pickup and ``Slice X`` is dropped when ``X`` is sliceable, ``R`` is not a movable
   container (Bowl, Box, Cup, Mug, Pan, Plate, Pot: there the pieces stay, as the task asks)
   and a piece ``XSliced`` is picked up later: it only brought ``X`` to where it was cut.
4. *Container first*: four consecutive steps ``Pickup M, Put M R, Pickup O, Put O M`` (``M`` a
   movable container, ``O`` another object) become ``Pickup O, Put O M, Pickup M, Put M R``:
   both orders leave ``O`` in ``M`` and ``M`` on ``R``.
5. *Knives*: ``ButterKnife`` counts as ``Knife`` in every ``Pickup`` of a knife and in the
   ``Put`` that sets a held knife down (slicing tool or task object alike), since "a knife"
   names either; not when the instruction says "butter" (then it named the kind).
6. *Where the tool goes*: the receptacle of the ``Put`` that sets the knife down after it
   sliced is ``*`` (any place will do).
7. *Lamps* (needs the instruction): ``DeskLamp`` and ``FloorLamp`` count as one type ``Lamp``
   when the instruction contains none of the words desk, floor, table, standing, stand, tall,
   bedside, nightstand (so it cannot tell which kind of lamp the room has).
8. *Tables* (needs the instruction): the receptacles ``DiningTable``, ``CoffeeTable`` and
   ``SideTable`` count as one ``Table`` when the instruction says "table" and none of the
   words dining, kitchen, coffee, side, end, night, nightstand, bedside, breakfast, tv,
   television, round, small, little, low, glass, center, centre, corner, square, wooden
   (words that pick one kind of table). ``Desk``, ``Dresser`` and counters stay themselves.

9. *Words that name two kinds* (needs the instruction): "cup" names a ``Cup`` or a ``Mug`` (a
   coffee cup), "pan" a ``Pan`` or a ``Pot`` (a saucepan), "spoon" a ``Spoon`` or a ``Ladle``
   (a large spoon). Each pair counts as one type, as object or receptacle, when the instruction
   uses the word (singular or plural) and not the other kind's own name (mug, pot, ladle).

Rules 7-9 need positive evidence that the instruction is silent, so they apply only when
the instruction is given (:func:`relax` with ``instruction=None`` skips them; rule 5 then
merges knives). Rules 1-4 drop or reorder steps without changing where the task's objects end
or in which state; rule 6 ignores only where the tool is left; rules 5, 7, 8 and 9 merge only
kinds the instruction does not tell apart.

**Error categories** (after Embodied Agent Interface's planning errors), for a wrong plan:
``unparseable`` (no plan could be read), ``hallucinated_object`` (a type outside the vocabulary),
``wrong_order`` (the same steps in another order), ``wrong_object`` (same actions, some object
differs), ``wrong_receptacle`` (same actions and objects, some receptacle differs),
``missing_step`` (expert steps absent from the prediction), ``extra_step`` (predicted steps
absent from the expert's). An episode can have several.

**What a miss comes down to** (:func:`difference`), to tell planner mistakes from facts an
instruction does not state: the smallest set of these normalisations under which an exact miss
agrees with the expert, narrowest first — ``knife_rest`` (each Put of a knife after a Slice
dropped, with an Open/Close wrapped around it: where the tool was laid down), ``open_close``
(every Open and Close dropped: which containers hid things or had to be opened), ``names``
(only the actions compared, not their objects and receptacles: which type of thing was used,
such as a ``ButterKnife`` for "knife"). ``other`` when none of them makes the plans agree (a
step the prediction lacks or adds, such as an unasked slice or a different task). The names
that differ in ``names``-only misses are counted as *substitutions* (predicted → expert).
"""

from __future__ import annotations

import re
from collections import Counter
from collections.abc import Iterable, Sequence
from itertools import combinations

Triple = tuple[str, str, str | None]

OPENABLE = {"Fridge", "Microwave", "Cabinet", "Drawer", "Safe", "Box", "Laptop"}
TOOLS = {"Knife", "ButterKnife"}
MOVABLE = {"Bowl", "Box", "Cup", "Mug", "Pan", "Plate", "Pot"}
SLICEABLE = {"Apple", "Bread", "Lettuce", "Potato", "Tomato"}
LAMPS = {"DeskLamp", "FloorLamp"}
TABLES = {"DiningTable", "CoffeeTable", "SideTable"}
_LAMP_KIND = re.compile(r"\b(desk|floor|table|standing|stand|tall|bedside|nightstand)\b", re.I)
_TABLE_WORD = re.compile(r"\btables?\b", re.I)
_TABLE_KIND = re.compile(
    r"\b(dining|kitchen|coffee|side|end|night|nightstand|bedside|breakfast|tv|television|round|"
    r"small|little|low|glass|center|centre|corner|square|wooden)\b",
    re.I,
)
_TWO_KINDS = (
    (re.compile(r"\bcups?\b", re.I), re.compile(r"\bmugs?\b", re.I), ("Cup", "Mug")),
    (re.compile(r"\bpans?\b", re.I), re.compile(r"\bpots?\b", re.I), ("Pan", "Pot")),
    (re.compile(r"\bspoons?\b", re.I), re.compile(r"\bladles?\b", re.I), ("Spoon", "Ladle")),
)
"""Rule 9: (the word, the other kind's own name, the two types; the first is the merged name)."""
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


def relax(seq: Sequence[Triple], instruction: str | None = None) -> list[Triple]:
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
    kept = _drop_relocation([s for i, s in enumerate(steps) if i not in drop])
    kept = _container_first(kept)
    merge_knives = instruction is None or "butter" not in instruction.lower()
    out: list[Triple] = []
    tool_in_hand = False
    sliced = False
    for a, o, r in kept:
        if a == "Pickup" and o in TOOLS:
            tool_in_hand, sliced = True, False
            out.append((a, "Knife" if merge_knives else o, r))
            continue
        if a == "Slice":
            sliced = True
        if a == "Put" and o in TOOLS and tool_in_hand:
            out.append((a, "Knife" if merge_knives else o, "*" if sliced else r))
            tool_in_hand = False
            continue
        out.append((a, o, r))
    if instruction is not None:
        out = _merge_kinds(out, instruction)
    return out


def _drop_relocation(steps: list[Triple]) -> list[Triple]:
    """Rule 3: ``Pickup X, Put X R`` that only carries ``X`` to where it is then sliced."""
    drop: set[int] = set()
    for i in range(len(steps) - 3):
        (a1, x, _), (a2, x2, r), (a3, k, _), (a4, x4, _) = steps[i : i + 4]
        if (
            (a1, a2, a3, a4) == ("Pickup", "Put", "Pickup", "Slice")
            and x == x2 == x4
            and x in SLICEABLE
            and k in TOOLS
            and r not in MOVABLE
            and any(s[:2] == ("Pickup", f"{x}Sliced") for s in steps[i + 4 :])
        ):
            drop |= {i, i + 1}
    return [s for i, s in enumerate(steps) if i not in drop]


def _container_first(steps: list[Triple]) -> list[Triple]:
    """Rule 4: ``Pickup M, Put M R, Pickup O, Put O M`` → object first, then the container."""
    out = list(steps)
    i = 0
    while i + 3 < len(out):
        (a1, m, _), (a2, m2, r), (a3, o, _), (a4, o2, m3) = out[i : i + 4]
        if (
            (a1, a2, a3, a4) == ("Pickup", "Put", "Pickup", "Put")
            and m in MOVABLE
            and m == m2 == m3
            and o == o2
            and o != m
        ):
            out[i : i + 4] = [out[i + 2], out[i + 3], out[i], out[i + 1]]
            i += 4
            continue
        i += 1
    return out


def _merge_kinds(steps: list[Triple], instruction: str) -> list[Triple]:
    """Rules 7-9: one ``Lamp``, one ``Table`` and one type per two-kind word ("cup") when the
    instruction names no kind."""
    lamps = not _LAMP_KIND.search(instruction)
    tables = bool(_TABLE_WORD.search(instruction)) and not _TABLE_KIND.search(instruction)
    same = {
        t: kinds[0]
        for word, other, kinds in _TWO_KINDS
        if word.search(instruction) and not other.search(instruction)
        for t in kinds
    }
    out: list[Triple] = []
    for a, o, r in steps:
        if lamps and o in LAMPS:
            o = "Lamp"
        if tables and r in TABLES:
            r = "Table"
        out.append((a, same.get(o, o), same.get(r, r) if r else r))
    return out


def exact_match(pred: Sequence[Triple], expert: Sequence[Triple]) -> bool:
    return list(pred) == list(expert)


def relaxed_match(
    pred: Sequence[Triple], expert: Sequence[Triple], instruction: str | None = None
) -> bool:
    """Equal after :func:`relax` (give the instruction so rules 5 and 7-9 can use it)."""
    return relax(pred, instruction) == relax(expert, instruction)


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


DIFFERENCES = ("knife_rest", "open_close", "names")
"""The normalisations :func:`difference` tries, alone and in combination, narrowest first."""


def _without_knife_rests(steps: list[Triple]) -> list[Triple]:
    drop: set[int] = set()
    sliced = False
    for k, (a, o, r) in enumerate(steps):
        if a == "Slice":
            sliced = True
        elif sliced and a == "Put" and o in TOOLS:
            drop.add(k)
            if k > 0 and steps[k - 1][:2] == ("Open", r):
                drop.add(k - 1)
            if k + 1 < len(steps) and steps[k + 1][:2] == ("Close", r):
                drop.add(k + 1)
    return [s for k, s in enumerate(steps) if k not in drop]


def _normalised(steps: Sequence[Triple], how: tuple[str, ...]) -> list[tuple[str | None, ...]]:
    out = list(steps)
    if "knife_rest" in how:
        out = _without_knife_rests(out)
    if "open_close" in how:
        out = [s for s in out if s[0] not in ("Open", "Close")]
    if "names" in how:
        return [(s[0],) for s in out]
    return [tuple(s) for s in out]


def difference(pred: Sequence[Triple] | None, expert: Sequence[Triple]) -> tuple[str, ...]:
    """What an exact miss comes down to (see the module notes): ``()`` for an exact match, the
    smallest combination of :data:`DIFFERENCES` under which the plans agree, else
    ``("other",)``."""
    pred, expert = list(pred or []), list(expert)
    if pred == expert:
        return ()
    if pred:
        for k in range(1, len(DIFFERENCES) + 1):
            for how in combinations(DIFFERENCES, k):
                if _normalised(pred, how) == _normalised(expert, how):
                    return how
    return ("other",)


def substitutions(pred: Sequence[Triple], expert: Sequence[Triple]) -> list[tuple[str, str]]:
    """For a ``names``-only miss, the (predicted, expert) name pairs that differ, in order."""
    out: list[tuple[str, str]] = []
    for p, e in zip(pred, expert, strict=False):
        for a, b in ((p[1], e[1]), (p[2], e[2])):
            if a != b and (str(a), str(b)) not in out:
                out.append((str(a), str(b)))
    return out
