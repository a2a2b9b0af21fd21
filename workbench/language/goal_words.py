"""The goal of a typed household instruction, read on its own: what must hold when it is done.

The planner reads an instruction into a *task* (:func:`~.interpret.interpret`: a task type,
its target and places, then a plan). A verdict on that plan must not be judged by the same
reading, or a misreading confirms itself. This module reads the same words a second time into
*goal conditions* (``Knife in SinkBasin``, ``Cup hot in CounterTop``, ``Pen in Mug; Mug in
Desk``), by its own, simpler rules about end states. It shares only the vocabulary with the
planner: the tokens, typo repair and grounding of words to the scene's types
(:mod:`.mentions`), the cue-word lists (:mod:`.lexicon`), the domain's facts
(:mod:`.affordances`), the descriptions matched by meaning (:mod:`.meaning`) and the negation
finder (:mod:`.negation`); none of the planner's clause, role or task-type decisions.

The rules, from how people say where things must end up:

- **the thing**: the first carryable thing named with no preposition before it (the object of
  the first verb); a knife only when nothing else is to be cut; a slice of it when a slice word
  is said;
- **where**: the last place named after a destination preposition ("in", "on", "into", "to",
  ...); a place after "from", or right after the thing while only taking verbs are said
  ("pick up the apple on the table"), says where it is now. The appliance of a state change is
  its tool, not where the thing ends ("chill the apple in the fridge" asks for a cold apple);
- **states**: a heat, cool or clean word anywhere, a microwave used as a verb, or the thing
  passing through the microwave, the fridge or the sink on its way elsewhere; a state asked for
  by denying its opposite ("the mug that isn't dirty");
- **how many**: two when a count, a plural or "both"/"another" says so;
- **looked at**: a lamp or a looking verb asks for the thing held under a lamp that is on;
- **carried in something**: a movable container the thing goes into before another place
  ("put the pen in a mug and the mug on the desk", "a mug with a pen in it on the desk").

:func:`workbench.language.goal_check.read_goal` compares the two readings: when the planner's
reading does not ask for what this one reads (or asks for something this one does not), the goal
carries a doubt saying so, and a verdict on it does not claim success.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from workbench.core.types import Goal
from workbench.domain import ALFRED
from workbench.language import affordances as af
from workbench.language import lexicon as lx
from workbench.language.meaning import read_meaning
from workbench.language.mentions import Grounder, Mention, find_mentions, repair, tokenize
from workbench.language.negation import (
    forbids_the_task,
    read_negation,
    ruled_out_types,
    without,
)

_DEST = af.words("in on at to into onto inside")
"""Prepositions (as :mod:`.mentions` normalises them) that can say where a thing goes."""
_MOTION = frozenset({"to", "into", "onto", "towards", "toward", "in to", "on to", "over to"})
_STATE_WORDS = ((lx.HEAT_WORDS, "hot"), (lx.COOL_WORDS, "cold"), (lx.CLEAN_WORDS, "clean"))
_TOOL_OF = {"hot": ("Microwave",), "cold": ("Fridge",), "clean": ("SinkBasin", "BathtubBasin")}
_STATE_OF_TOOL = {t: s for s, tools in _TOOL_OF.items() for t in tools}
_COUNT_WORDS = lx.words("two both pair couple another second")
_LOOK_WORDS = lx.EXAMINE_WORDS | lx.words("lit light illuminate illuminating")


@dataclass(frozen=True)
class GoalWords:
    """The goal conditions read from an instruction, with what the reading is unsure of."""

    conditions: tuple[dict[str, object], ...] = ()
    """What the instruction asks to bring about, in the grammar of ``run --goal``
    (:func:`workbench.session.goals.parse_goal`)."""
    wanted: tuple[dict[str, object], ...] = ()
    """A current state asked for by denying its opposite ("the mug that isn't dirty": ``Mug
    clean in Cabinet``), checked beside the rest."""
    doubts: tuple[str, ...] = ()
    notes: tuple[str, ...] = field(default_factory=tuple)
    """How the words were read, one line each."""

    @property
    def all_conditions(self) -> list[dict[str, object]]:
        return [dict(c) for c in (*self.conditions, *self.wanted)]

    @property
    def goal(self) -> Goal | None:
        """The goal to judge by: one of ALFRED's task types when the conditions have that
        shape (so its conditions are ALFRED's own, partial credit included), else the
        conditions themselves."""
        if not self.conditions:
            return None
        task = task_goal(list(self.conditions), [dict(c) for c in self.wanted])
        if task is not None:
            return task
        return Goal(
            task_type="conditions",
            object_target=str(self.conditions[0]["object"]),
            conditions=self.all_conditions,
        )


_TASK_OF_STATE = {None: "Pick", "hot": "Heat", "cold": "Cool", "clean": "Clean"}


def task_goal(conds: list[dict[str, object]], extra: list[dict[str, object]]) -> Goal | None:
    """The ALFRED task whose goal ``conds`` are, if they have one's shape (``None`` if not):
    a thing held under a lamp that is on (Examine); a thing in a movable container that is in a
    place (Stack); things in one place, all with the same state change or none (Pick, Heat,
    Cool, Clean; two of one thing: Pick Two). ``extra`` conditions are checked beside it."""
    first = conds[0]
    obj = str(first["object"])
    whole = ALFRED.source_of_sliced(obj)
    base = {"object_target": whole or obj, "object_sliced": whole is not None}
    if (
        len(conds) == 2
        and first.get("state") == "held"
        and conds[1].get("state") == "on"
        and not any(c.get("parent") for c in conds)
    ):
        return Goal(
            task_type="Examine", toggle_target=str(conds[1]["object"]), conditions=extra, **base
        )
    parent = first.get("parent")
    if (
        len(conds) == 2
        and parent in af.MOVABLE_RECEPTACLES
        and conds[1].get("object") == parent
        and conds[1].get("parent")
        and not any(c.get("state") for c in conds)
    ):
        return Goal(
            task_type="Stack",
            parent_target=str(conds[1]["parent"]),
            mrecep_target=str(parent),
            conditions=extra,
            **base,
        )
    state = first.get("state")
    if not parent or state not in _TASK_OF_STATE:
        return None
    if any(c.get("parent") != parent or c.get("state") != state for c in conds[1:]):
        return None
    count = int(str(first.get("count", 1)))
    if count > 2 or (count == 2 and (state is not None or len(conds) > 1)):
        return None
    also = [dict(c) for c in conds[1:]]
    return Goal(
        task_type="Pick Two" if count == 2 else _TASK_OF_STATE[state],  # type: ignore[index]
        parent_target=str(parent),
        conditions=also + extra,
        **base,
    )


def read_goal_words(instruction: str, object_types: tuple[str, ...]) -> GoalWords:
    """The goal conditions ``instruction`` asks for in a scene of ``object_types``."""
    g = Grounder.of(tuple(object_types))
    raw = tokenize(instruction)
    if forbids_the_task(raw):
        return GoalWords(notes=("the instruction forbids rather than asks",))
    negation = read_negation(instruction)
    ruled_out = ruled_out_types(negation, g)
    # a described thing is read among the types the instruction does not rule out
    meaning = read_meaning(negation.text, tuple(t for t in object_types if t not in ruled_out))
    tokens, fixed = repair(tokenize(meaning.text), g)
    mentions = [without(m, ruled_out, g) for m in find_mentions(tokens, g, fixed)]
    doubts = [*meaning.doubts(), *negation.unsure()]
    reader = _Reader(tokens, mentions, g)
    conditions = reader.conditions()
    state = negation.state()
    wanted = []
    if state and conditions:
        wanted = [{k: v for k, v in conditions[0].items() if k != "state"} | {"state": state}]
    present = set(object_types)
    for c in conditions + wanted:
        for key in ("object", "parent"):
            t = str(c.get(key, ""))
            if t and t not in present and ALFRED.source_of_sliced(t) not in present:
                return GoalWords(doubts=(f"the scene has no {t}",), notes=tuple(reader.notes))
    if any(t in ruled_out for c in conditions for t in (c.get("object"), c.get("parent"))):
        doubts.append("the goal needs a thing the instruction rules out")
    return GoalWords(tuple(conditions), tuple(wanted), tuple(doubts), tuple(reader.notes))


class _Reader:
    """One pass over an instruction's mentions, end states only."""

    def __init__(self, tokens: list[str], mentions: list[Mention], g: Grounder):
        self.tokens = tokens
        self.mentions = mentions
        self.g = g
        self.notes: list[str] = []
        named = {j for m in mentions for j in range(m.start, m.end)}
        self.free_words = [(j, w) for j, w in enumerate(tokens) if j not in named]

    def said(self, words: frozenset[str]) -> list[int]:
        return [j for j, w in self.free_words if w in words]

    @staticmethod
    def carryable(m: Mention) -> bool:
        return m.is_pickupable and m.type not in af.LAMPS

    @staticmethod
    def place(m: Mention) -> bool:
        return m.type in af.RECEPTACLES or m.type in af.PLACE_TYPES

    def thing(self, cutting: bool) -> Mention | None:
        things = [m for m in self.mentions if self.carryable(m)]
        if cutting and any(m.type in af.SLICEABLE for m in things):
            things = [m for m in things if m.type not in af.KNIVES]
        bare = [m for m in things if m.prep is None]
        return (
            bare or [m for m in things if m.prep not in ("from", "near", "under", "of")] or [None]
        )[0]

    def conditions(self) -> list[dict[str, object]]:
        cutting = bool(self.said(lx.SLICE_WORDS)) or any(m.sliced for m in self.mentions)
        thing = self.thing(cutting)
        if thing is None:
            return []
        lamps = [m for m in self.mentions if m.type in af.LAMPS]
        looked = bool(lamps or self.said(_LOOK_WORDS))
        states = self._states(thing)
        dest = None if looked else self._destination(thing, states)
        moved = self._moved_to(dest, cutting)
        carrier = self._carrier(thing, dest)
        if moved is not None and moved is not thing and moved.type != getattr(carrier, "type", ""):
            # "leave the spoon in the drawer and bring *the fork* to the table"
            self.notes.append(f"the {moved.phrase} is what goes {dest.prep_word} the {dest.phrase}")
            thing = moved
            states = self._states(thing)
        name = thing.type
        if cutting and name in af.SLICEABLE:
            name = ALFRED.piece_of(name)
            self.notes.append(f"a slice word → a piece of the {thing.phrase}")
        if looked:
            lamp = lamps[0].type if lamps else self.g.best(*af.LAMPS)
            self.notes.append(f"looked at → the {thing.phrase} held, the {lamp} on")
            return [{"object": name, "state": "held"}, {"object": lamp, "state": "on"}]
        inner = self._inside(thing)
        if inner is not None:
            self.notes.append(f"the {thing.phrase} carries the {inner.phrase}")
            out = [{"object": inner.type, "parent": thing.type}]
            return out + ([{"object": thing.type, "parent": dest.type}] if dest else [])
        carrier = self._carrier(thing, dest)
        count = 2 if self._two(thing) else 1
        first: dict[str, object] = {"object": name}
        if states:
            first["state"] = states[0]
        if carrier is not None:
            first["parent"] = carrier.type
            out = [first]
            if dest is not None and dest is not carrier:
                out.append({"object": carrier.type, "parent": dest.type})
            self.notes.append(f"the {thing.phrase} goes in the {carrier.phrase}")
            return out
        if dest is not None:
            first["parent"] = dest.type
        elif not states:
            first["state"] = "held"
        if count == 2:
            first["count"] = 2
        out = [first]
        for other in self._also(thing):
            c = {k: v for k, v in first.items() if k != "count"} | {"object": other.type}
            out.append(c)
        return out

    def _moved_to(self, dest: Mention | None, cutting: bool) -> Mention | None:
        """The thing named with no preposition after the last verb before ``dest``: the object
        of the verb that takes it there (``None`` when that verb names none, as in "put *it*")."""
        if dest is None:
            return None
        verbs = [
            j
            for j, w in self.free_words
            if j < dest.start and (w in lx.PUT_VERBS or w in lx.TAKE_VERBS)
        ]
        if not verbs:
            return None
        things = [
            m
            for m in self.mentions
            if verbs[-1] < m.start < dest.start and self.carryable(m) and m.prep is None
        ]
        if cutting and any(m.type in af.SLICEABLE for m in things):
            things = [m for m in things if m.type not in af.KNIVES]
        return things[0] if things else None

    def _states(self, thing: Mention) -> list[str]:
        found: list[tuple[int, str]] = []
        for words, state in _STATE_WORDS:
            found += [(j, state) for j in self.said(words)]
        for m in self.mentions:
            before = self.tokens[m.start - 1] if m.start else ""
            if m.type == "Microwave" and m.prep is None and before in ("", "and", "then", ","):
                found.append((m.start, "hot"))  # "microwave the potato"
        places = [m for m in self.mentions if self.place(m) and m.prep in _DEST and m is not thing]
        for m in places[:-1]:
            if m.type in _STATE_OF_TOOL:
                found.append((m.start, _STATE_OF_TOOL[m.type]))  # through the fridge, then on
        out = []
        for _, s in sorted(found):
            if s not in out:
                out.append(s)
                self.notes.append(f"'{s}' is asked for")
        return out[:1]

    def _destination(self, thing: Mention, states: list[str]) -> Mention | None:
        puts = self.said(lx.PUT_VERBS) or [j for j, w in self.free_words if w in _MOTION]
        cands = []
        for m in self.mentions:
            if m is thing or not self.place(m) or m.prep not in _DEST:
                continue
            if not puts and m.prep_word not in _MOTION:
                continue  # "pick up the apple on the table": where it is now
            cands.append(m)
        if not cands:
            return None
        last = cands[-1]
        tools = {t for s in states for t in _TOOL_OF.get(s, ())}
        if last.type in tools:
            self.notes.append(f"the {last.phrase} is the tool of the change, not where it ends")
            return None
        self.notes.append(f"it ends {last.prep_word} the {last.phrase}")
        return last

    def _carrier(self, thing: Mention, dest: Mention | None) -> Mention | None:
        """A movable container the thing goes into on its way to ``dest`` ("put the pen in a
        mug and the mug on the desk")."""
        for m in self.mentions:
            if m is thing or m is dest or m.type not in af.MOVABLE_RECEPTACLES:
                continue
            if (
                m.prep in ("in", "on")
                and m.start > thing.end
                and af.accepts(m.type, thing.type)
                and dest is not None
                and dest.start > m.start
            ):
                return m
        return None

    def _inside(self, thing: Mention) -> Mention | None:
        """What a movable container is "with" ("a mug with a pen in it"): it carries that."""
        if thing.type not in af.MOVABLE_RECEPTACLES:
            return None
        return next(
            (
                m
                for m in self.mentions
                if m.prep == "with"
                and m.start > thing.end
                and self.carryable(m)
                and af.accepts(thing.type, m.type)
            ),
            None,
        )

    def _two(self, thing: Mention) -> bool:
        same = [m for m in self.mentions if m.type == thing.type]
        verbs = lx.PUT_VERBS | lx.TAKE_VERBS | {"and"}
        again = any(
            set(self.tokens[a.end : b.start]) & verbs
            and self.tokens[b.start - 1 : b.start] != ["the"]
            for a, b in zip(same, same[1:], strict=False)
        )  # "a pen and another pen", not "the bottle of soap" nor "a cup ... the cup"
        return (thing.count or 0) >= 2 or thing.plural or again or bool(self.said(_COUNT_WORDS))

    def _also(self, thing: Mention) -> list[Mention]:
        """Other things joined to it by "and" before any verb ("the salt and the pepper")."""
        out = []
        k = self.mentions.index(thing)
        for m in self.mentions[k + 1 :]:
            between = self.tokens[thing.end : m.start]
            if not self.carryable(m) or m.prep is not None or m.type == thing.type:
                break
            if "and" not in between or any(
                w in lx.PUT_VERBS or w in lx.TAKE_VERBS for w in between
            ):
                break
            out.append(m)
        return out


__all__ = ["GoalWords", "read_goal_words", "task_goal"]
