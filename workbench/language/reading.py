"""Roles in a sentence: clauses and their verbs, the target object, its destination and source.

A :class:`Reading` holds an instruction's tokens and grounded mentions, splits it into clauses
("take the mug", "put it on the table"), classifies each clause by its verb (take, put, state
change, examine, toggle) and answers role questions: which mention is the object to move, which
place is where it must end up, which places only say where it is now.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from workbench.language import affordances as af
from workbench.language import lexicon as lx
from workbench.language.mentions import ADJECTIVES, Grounder, Mention

DIRECTIONAL = frozenset(
    {"to", "into", "onto", "towards", "toward", "in to", "on to", "over to", "up to"}
)
"""Prepositions of motion: even after "take", they name a destination."""
DEST_ROLES = af.words("in on at to")
"""Relations that can name where something goes."""
APPLIANCE_OF = {"Heat": "Microwave", "Cool": "Fridge", "Clean": "SinkBasin"}
"""The appliance each state change uses (it is a tool, not the destination)."""

_CLAUSE_BREAK = lx.words(", then after before while so afterwards next finally once")
_TOGGLE = {
    ("turn", "on"),
    ("switch", "on"),
    ("power", "on"),
    ("flip", "on"),
    ("turning", "on"),
    ("switching", "on"),
    ("turn", "off"),
    ("switch", "off"),
    ("turning", "off"),
    ("switching", "off"),
}
_STATE_VERBS = lx.words(
    "slice cut chop dice heat warm cook chill cool refrigerate freeze wash rinse clean scrub microwave"
)
_OTHER_VERBS = lx.words("turn switch use go come walk")
_PUSH = lx.words("push pushing slide sliding shove nudge")
_KITCHENWARE = lx.words("Plate Bowl Mug Cup Pan Pot Kettle Glassbottle WineBottle")
_CUTLERY = lx.words("Fork Spoon Knife ButterKnife Ladle Spatula")
_WHERE_IT_IS = lx.words(
    """in on at inside of top that which who is was are sits sitting lies lying located kept stored
    found you i currently now standing resting"""
)
"""Words between an object and the place that says where it is now ("the apple that you found
in the fridge")."""
_WHERE_VERBS = lx.words("is was are were sits sat lies lay stands stood rests")
_WHERE_PARTICIPLES = lx.words("sitting lying located kept stored found standing resting")
"""How a clause set off by commas starts when it only says where a thing is."""
_ENCLOSING = ("Fridge", "Cabinet", "Microwave", "Safe")
"""Closed receptacles with shelves inside them: a shelf named with one is part of it."""
_LINKS = lx.words("of in inside within on onto the a an its their ,")
"""Words that may join a shelf to the container it is part of."""


@dataclass
class Clause:
    """A stretch of the instruction with one verb."""

    index: int
    start: int
    end: int
    verb: str = ""
    kind: str = "put"
    """``take``, ``put``, ``state``, ``examine`` or ``toggle`` (``put`` when there is no verb);
    ``where`` for a clause set off by commas that only says where a thing is."""


class Reading:
    """An instruction's tokens and mentions, with its clause structure and role helpers."""

    def __init__(self, instruction: str, tokens: list[str], mentions: list[Mention], g: Grounder):
        self.instruction = instruction
        self.tokens = tokens
        self.mentions = mentions
        self.g = g
        self.cues: list[str] = []
        self.in_mention = {j for m in mentions for j in range(m.start, m.end)}
        self.clauses = self._clauses()
        self._clause_of = {j: c for c in self.clauses for j in range(c.start, c.end)}

    # -- structure -------------------------------------------------------------------------
    def _clauses(self) -> list[Clause]:
        toks = self.tokens
        cuts = [0]
        for j, w in enumerate(toks):
            if (w in _CLAUSE_BREAK and j > 0) or (
                w in ("and", "to", "or") and j + 1 < len(toks) and self._is_verb_at(j + 1)
            ):
                cuts.append(j)
        cuts.append(len(toks))
        out: list[Clause] = []
        for a, b in zip(cuts, cuts[1:], strict=False):
            if b > a:
                c = Clause(index=len(out), start=a, end=b)
                out.append(replace(c, kind="where") if self._says_where(a) else self._classify(c))
        return out or [Clause(0, 0, len(toks))]

    def _says_where(self, a: int) -> bool:
        """ "the apple*, which is in the fridge,* ...", "the mug*, sitting in the sink,* ...": a
        clause set off by a comma that only says where a thing is now."""
        toks = self.tokens[a : a + 3]
        if toks[:1] != [","] or len(toks) < 2:
            return False
        if toks[1] in _WHERE_PARTICIPLES:
            return True
        return toks[1] in ("which", "that", "who") and len(toks) == 3 and toks[2] in _WHERE_VERBS

    def _is_verb_at(self, j: int) -> bool:
        w = self.tokens[j]
        if j in self.in_mention and w not in ("microwave", "slice"):
            return False
        return (
            w in lx.TAKE_VERBS
            or w in lx.PUT_VERBS
            or w in lx.EXAMINE_WORDS
            or w in _STATE_VERBS
            or w in _OTHER_VERBS
            or w in _PUSH
        )

    def _classify(self, c: Clause) -> Clause:
        toks = self.tokens[c.start : c.end]
        for k, w in enumerate(toks):
            pos = c.start + k
            nxt = toks[k + 1] if k + 1 < len(toks) else ""
            if (w, nxt) in _TOGGLE or (w in ("light", "illuminate") and pos not in self.in_mention):
                c.verb, c.kind = f"{w} {nxt}", "toggle"
                return c
            if w in lx.EXAMINE_WORDS:
                c.verb, c.kind = w, "examine"
                return c
            if pos in self.in_mention and w != "microwave":
                continue
            first = k == 0 or toks[k - 1] in ("and", "to", "then", "please")
            if (k == 0 and w in lx.HEAT_WORDS | lx.COOL_WORDS | lx.CLEAN_WORDS) or (
                w in _STATE_VERBS and first
            ):
                c.verb, c.kind = w, "state"
                return c
            if w in lx.TAKE_VERBS:
                # "carry the spoon to the table" moves it: a take with a direction is a put
                moving = any(
                    d in toks[k + 1 :] for d in ("to", "into", "onto", "towards", "toward")
                )
                c.verb, c.kind = w, "put" if moving else "take"
                return c
            if w in lx.PUT_VERBS or w in _PUSH:
                c.verb, c.kind = w, "put"
                return c
        return c

    def clause(self, m: Mention) -> Clause:
        return self._clause_of.get(m.start, self.clauses[-1])

    def has_word(self, words: frozenset[str] | set[str]) -> list[tuple[int, str]]:
        """Positions of cue words that are not part of a name ("cleaning spray" is a thing)."""
        return [
            (j, w) for j, w in enumerate(self.tokens) if w in words and j not in self.in_mention
        ]

    # -- kinds of mention ------------------------------------------------------------------
    def lamps(self) -> list[Mention]:
        return [m for m in self.mentions if set(m.candidates) & set(af.LAMPS)]

    def slicing(self) -> bool:
        """A slice is wanted: a slice word ("slice", "cut", "a piece of") says so."""
        return any(m.sliced for m in self.mentions) or bool(self.has_word(lx.SLICE_WORDS))

    def is_object(self, m: Mention) -> bool:
        return m.is_pickupable and not (set(m.candidates) & set(af.LAMPS))

    def is_place(self, m: Mention) -> bool:
        """A receptacle or fixture; a type the domain does not know (a tabletop's "blue
        block") is a place when a preposition says something goes there."""
        if m.type in af.RECEPTACLES or (m.type in af.PLACE_TYPES and m.type not in af.LAMPS):
            return True
        unknown = (
            m.type not in af.PICKUPABLE
            and m.type not in af.NOT_PICKUPABLE
            and m.type not in af.ALFRED_TYPES
        )
        return unknown and m.prep in DEST_ROLES

    # -- the object ------------------------------------------------------------------------
    def target(self, slicing: bool) -> Mention | None:
        """The object to act on: the first bare object ("put *the mug* ..."), a knife only when
        nothing else is to be sliced."""
        objs = [m for m in self.mentions if self.is_object(m)]
        if slicing and any(m.type in af.SLICEABLE for m in objs):
            objs = [m for m in objs if m.type not in af.KNIVES]
        for accept in (
            lambda m: m.prep is None,
            lambda m: m.prep == "with" or (m.prep in ("in", "on") and m.type not in af.RECEPTACLES),
            lambda m: m.prep not in ("from", "near", "under", "of"),
        ):
            hit = next((m for m in objs if accept(m)), None)
            if hit is not None:
                return hit
        return objs[0] if objs else None

    def ground_target(self, target: Mention | None, ttype: str, parent: str) -> str:
        """The target's type, preferring a reading the task can act on (a *cup* that is cooled
        may be a mug; only a mug goes in a coffee machine; a *bottle* to chill holds wine)."""
        if target is None:
            return ""
        allowed = af.CHANGEABLE.get(ttype)
        cands = target.candidates
        for constraint in (allowed, af.SINGLE_PURPOSE.get(parent)):
            if constraint is None:
                continue
            fit = tuple(c for c in cands if c.removesuffix("Sliced") in constraint)
            if fit:
                cands = fit
        t = self.g.ground(cands)
        if t != target.type:
            self.cues.append(f"'{target.phrase}' read as {t}, which can be used that way")
        return t.removesuffix("Sliced") if t.endswith("Sliced") and len(t) > 6 else t

    def knife_type(self) -> str:
        named = next((m.type for m in self.mentions if m.type in af.KNIVES), None)
        return named or self.g.best(*af.KNIVES)

    def knife_place(self) -> str:
        """Where the instruction says the knife goes ("put the knife in the bowl"), if it does."""
        for c in self.clauses:
            if c.kind not in ("put", "take"):
                continue
            inside = [m for m in self.mentions if c.start <= m.start < c.end]
            knives = [m for m in inside if m.type in af.KNIVES and m.prep is None]
            if not knives:
                continue
            places = [
                m
                for m in inside
                if m.start > knives[0].end and self.is_place(m) and m.prep in DEST_ROLES
            ]
            if places and (c.kind == "put" or places[0].prep_word in DIRECTIONAL):
                self.cues.append(
                    f"the knife is to be left {places[0].prep_word} the {places[0].phrase}"
                )
                return self.as_place(places[0]).type
        return ""

    # -- parts of places -------------------------------------------------------------------
    def whole(self, m: Mention) -> Mention:
        """The container a shelf is part of: "the bottom shelf *of the fridge*", "*in the
        fridge* on the top shelf", "a shelf inside the cabinet"; any other place is itself."""
        if m.candidates[:1] != ("Shelf",) or m not in self.mentions:
            return m
        k = self.mentions.index(m)
        after = self.mentions[k + 1] if k + 1 < len(self.mentions) else None
        before = self.mentions[k - 1] if k > 0 else None
        if after is not None and after.prep in ("of", "in") and after.type in _ENCLOSING:
            gap, whole = self.tokens[m.end : after.start - len(after.modifiers)], after
        elif (
            before is not None
            and before.type in _ENCLOSING
            and before.prep == "in"
            and m.prep in ("on", "in")
        ):
            gap, whole = self.tokens[before.end : m.start - len(m.modifiers)], before
        else:
            return m
        joined = all(w in _LINKS or w in lx.PREPOSITIONS or w in ADJECTIVES for w in gap)
        return whole if joined else m

    def _over_cupboards(self) -> tuple[str, ...]:
        """The places built over cupboards: what is under them is in a cabinet."""
        return (self.g.best("SinkBasin"), self.g.best("CounterTop"))

    def as_place(self, m: Mention) -> Mention:
        """The receptacle a place phrase puts things in: the container a shelf is part of, the
        cupboards of a counter when things go inside or under it ("inside the counter")."""
        w = self.whole(m)
        if w is not m:
            self.cues.append(f"the {m.phrase} is part of the {w.phrase} → in the {w.type}")
        if w.type != self.g.best("CounterTop"):
            return w
        if w.prep_word not in ("inside", "inside of", "within"):
            return w
        cabinet = self.g.best("Cabinet", "Drawer")
        self.cues.append(f"'{w.prep_word} the {w.phrase}' → its {cabinet}")
        return replace(w, type=cabinet, candidates=(cabinet,))

    # -- places ----------------------------------------------------------------------------
    def intermediates(self) -> list[tuple[str, Mention]]:
        """Appliances the object visits before going on elsewhere ("put it in the fridge, then
        on the table" cools it)."""
        dests = [
            m
            for m in self.mentions
            if self.is_place(m)
            and m.prep in DEST_ROLES
            and self.clause(m).kind not in ("take", "where")
            and m.type not in af.MOVABLE_RECEPTACLES
        ]
        out: list[tuple[str, Mention]] = []
        for k, m in enumerate(dests):
            if not any(
                self.clause(d).index > self.clause(m).index
                and d.type != m.type
                and self.whole(d) is not m
                for d in dests[k + 1 :]
            ):
                continue
            out += [(typ, m) for typ, appl in APPLIANCE_OF.items() if m.type == self.g.best(appl)]
        return out

    def destination(
        self, ttype: str, target: Mention | None, exclude: tuple[Mention, ...] = ()
    ) -> Mention | None:
        """Where the target must end up, or ``None`` when no place is named."""
        tool = self.g.best(APPLIANCE_OF[ttype]) if ttype in APPLIANCE_OF else None
        cands: list[Mention] = []
        appliance: list[Mention] = []
        for m in self.mentions:
            if m is target or m in exclude or not self.is_place(m) or m.prep not in DEST_ROLES:
                continue
            c = self.clause(m)
            if c.kind in ("examine", "where") or (
                c.kind == "take" and m.prep_word not in DIRECTIONAL
            ):
                continue  # "take the mug *in the sink*" says where it is
            if tool and m.type == tool:
                appliance.append(m)
                continue
            cands.append(m)
        if (
            target is not None
            and len(cands) > 1
            and self._names_where_it_is(target, cands[0], cands[1])
        ):
            cands = cands[1:]
        if (
            not cands
            and appliance
            and self.clause(appliance[-1]).kind == "put"
            and appliance[-1] is self.mentions[-1]
        ):
            return appliance[-1]  # "put the knife into the sink after rinsing it"
        if not cands:
            return None
        last = max(self.clause(m).index for m in cands)
        return self.as_place(next(m for m in cands if self.clause(m).index == last))

    def _names_where_it_is(self, target: Mention, first: Mention, second: Mention) -> bool:
        """ "the mug *in the sink* on the counter": a place right after the object, followed by
        another destination, says where the object is now."""
        if first.start < target.end or first.type in af.MOVABLE_RECEPTACLES:
            return False
        between = self.tokens[target.end : first.start]
        ok = (
            first.prep_word in ("in", "on", "at", "inside", "on top of")
            and self.clause(first).index == self.clause(target).index == self.clause(second).index
            and not any(target.end <= m.start < first.start for m in self.mentions)
            and all(w in lx.DETERMINERS or w in ADJECTIVES or w in _WHERE_IT_IS for w in between)
        )
        if ok:
            self.cues.append(
                f"'{target.phrase} {' '.join(between)} {first.phrase}' names where it is now"
            )
        return ok

    def source(self, target: Mention | None) -> str:
        """The closed container ``target`` is taken out of, if the instruction says so: "take the
        mug *out of the microwave*", "the cloth *from the cabinet*", "take the apple *in the
        fridge*". The expert opens it before the pickup and closes it after."""
        if target is None:
            return ""
        tc = self.clause(target)
        for k, m in enumerate(self.mentions):
            whole = self.whole(m)
            if whole.start > m.start:  # "from the top shelf of the fridge": out of the fridge
                m = replace(m, type=whole.type, phrase=whole.phrase)
            if m.prep_word.startswith("from ") and m.type in self._over_cupboards():
                # "from under the sink": out of the cabinet below it
                m = replace(m, type=self.g.best("Cabinet", "Drawer"))
            if m.start < target.end or m.type not in af.OPENABLE or not self.is_place(m):
                continue
            between = self.mentions[self.mentions.index(target) + 1 : k]
            if any(self.is_object(b) for b in between):
                return ""  # the place belongs to another object
            taken_from = m.prep == "from"
            mc = self.clause(m)
            where_it_is = m.prep == "in" and (
                (m.prep_word not in DIRECTIONAL and tc.kind == "take" and mc.index == tc.index)
                or (mc.kind == "where" and mc.index == tc.index + 1)
            )
            if taken_from or where_it_is:
                self.cues.append(
                    f"'{m.prep_word} the {m.phrase}' → the {target.phrase} is taken out of the"
                    f" {m.type}, opened first and closed after"
                )
                return m.type
            return ""
        return ""

    def fallback_destination(self, target_type: str) -> tuple[str, str]:
        """A place when none is named, with the reason: under the sink is the cabinet, thrown
        things go in the bin, "put it back" returns it, "put away" stows it, else the counter."""
        for m in self.mentions:
            if m.prep == "under" and self.is_place(m):
                if m.type in self._over_cupboards():
                    return self.g.best(
                        "Cabinet", "CounterTop"
                    ), f"'under the {m.phrase}' → the cabinet below it"
                return m.type, f"'under the {m.phrase}' → {m.type}"
        toks = self.tokens
        bin_ = self.g.best("GarbageCan")
        if any(
            w in toks for w in ("throw", "throwing", "toss", "discard", "dispose", "trash")
        ) or any(m.type == bin_ and m.prep is None for m in self.mentions):
            return bin_, "'throw out' → the garbage can"
        if "back" in toks:
            src = [m for m in self.mentions if m.prep == "from" and self.is_place(m)]
            if src:
                return src[0].type, f"'put it back' → where it came from, the {src[0].phrase}"
        if "away" in toks:
            if target_type in _CUTLERY:
                return self.g.best("Drawer", "CounterTop"), "'put away' cutlery → a drawer"
            if target_type in _KITCHENWARE:
                return self.g.best("Cabinet", "CounterTop"), "'put away' kitchenware → a cabinet"
            return self.g.best("Shelf", "Drawer", "CounterTop"), "'put away' → a shelf"
        return self.g.best(
            "CounterTop", "DiningTable", "Desk", "Shelf"
        ), "no place named → the counter"
