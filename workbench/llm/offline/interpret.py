"""Language understanding: what an ALFRED-style instruction asks for, as a :class:`TaskAnalysis`.

The reading is compositional and zero-shot. Mentions of things (:mod:`.language`) get roles from
the words around them (:mod:`.reading`): the verb of their clause, their preposition
(destination, source, landmark, accompaniment) and cue words — state words ("chilled",
"rinsed", "microwaved"), counts ("two", "both", a plural), slices ("a piece of"), containers
("a mug with a pen in it"), lamps ("by the light of"). The task type follows from the cues, in
this order: a lamp or an examining verb (Examine); a container that carries the object (Stack);
a state change (Heat, Cool, Clean); two of the object (Pick Two); else Pick. Nothing here knows
any particular instruction.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from workbench.llm.offline import affordances as af
from workbench.llm.offline import lexicon as lx
from workbench.llm.offline.language import (
    ADJECTIVES,
    NUMBER_WORDS,
    Grounder,
    Mention,
    find_mentions,
    repair,
    tokenize,
)
from workbench.llm.offline.reading import DEST_ROLES, Reading

TASK_TYPES: tuple[str, ...] = ("Pick", "Examine", "Clean", "Heat", "Cool", "Pick Two", "Stack")
"""ALFRED's seven task types (``DOMAIN.md`` §2)."""

_LIVING_ROOM = lx.words("Sofa ArmChair Ottoman Television CoffeeTable RemoteControl TVStand")
"""Things that place a scene in a living room, where ALFRED's lamps stand on the floor."""
_WITH_WORDS = ("with", "containing", "holding", "carrying")
_PUSH_VERBS = lx.words("push pushing slide sliding shove nudge")
_TWO_WORDS = lx.words("both two 2 pair another each all")
_CUT_VERBS = lx.words("slice cut chop dice")


@dataclass(frozen=True)
class TaskAnalysis:
    """What an instruction asks for, in ALFRED's task parameters, and the evidence for it."""

    instruction: str
    task_type: str
    """One of :data:`TASK_TYPES`."""
    object_target: str
    """The type to act on (the whole object; see ``object_sliced``)."""
    object_sliced: bool = False
    """True when a slice of ``object_target`` is wanted (the plan then handles ``<T>Sliced``)."""
    parent_target: str = ""
    """Where the target (or, for Stack, its container) must end up."""
    mrecep_target: str = ""
    """Stack only: the movable container that carries the target."""
    toggle_target: str = ""
    """Examine only: the lamp to switch on."""
    knife: str = ""
    """The slicing tool, when ``object_sliced``."""
    knife_place: str = ""
    """Where the instruction says to leave the knife after slicing, if it says so."""
    lamp_off: bool = False
    """Examine: the instruction literally asks to switch the lamp *off*."""
    push: bool = False
    """The object is to be pushed, not carried (the tabletop's Push action)."""
    cut_in_container: bool = False
    """Stack: the whole object is cut inside its container ("slice the apple in the pot"), so it
    goes in whole and is sliced there; the pieces stay in the container."""
    mentions: tuple[Mention, ...] = ()
    """Every thing named in the instruction, grounded to the scene's types."""
    cues: tuple[str, ...] = field(default_factory=tuple)
    """Human-readable evidence for the reading (``'chilled' → cool it in the fridge``)."""

    @property
    def target(self) -> str:
        """The type that is moved in the end (``AppleSliced`` for a slice of apple)."""
        return (
            f"{self.object_target}Sliced"
            if self.object_sliced and self.object_target
            else self.object_target
        )


def interpret(instruction: str, object_types: list[str] | tuple[str, ...]) -> TaskAnalysis:
    """Read an instruction into ALFRED task parameters grounded in ``object_types``.

    Args:
        instruction: What a person asked, in their words (typos and paraphrases welcome).
        object_types: The scene's vocabulary; names are grounded only to these types (the best
            guess is kept when the scene lacks a type, so the planner can flag it).
    """
    g = Grounder.of(tuple(object_types))
    tokens, fixed = repair(tokenize(instruction), g)
    reading = _Interpreter(instruction, tokens, find_mentions(tokens, g, fixed), g)
    reading.cues += [f"read '{orig}' as '{tokens[i]}'" for i, orig in sorted(fixed.items())]
    return reading.analyse()


class _Interpreter(Reading):
    """The task-level decisions on top of the role helpers."""

    def analyse(self) -> TaskAnalysis:
        slicing = self.slicing()
        lamps = self.lamps()
        examine_words = [w for _, w in self.has_word(lx.EXAMINE_WORDS)]
        if lamps or examine_words or "lit" in self.tokens:
            return self._examine(lamps, examine_words)
        if any(c.verb in _PUSH_VERBS for c in self.clauses):
            return self._pushed()
        cut_in = self._cut_in_container(slicing)
        if cut_in is not None:
            return self._stacked(cut_in[0], cut_in[1], slicing, cut_in=True)
        stack = self._stack(slicing)
        state = self._state()
        if stack and (stack[2] == "strong" or not state):
            return self._stacked(stack[0], stack[1], slicing)
        if state:
            return self._placed(state, self.target(slicing), slicing)
        two = self._two()
        target = self.target(slicing)
        counted = [
            m for m in self.mentions if self.is_object(m) and ((m.count or 0) >= 2 or m.plural)
        ]
        if two and counted:
            target = counted[0]
        if two and target is not None:
            self.cues.append(two)
            return self._placed("Pick Two", target, slicing)
        return self._placed("Pick", target, slicing)

    def _analysis(self, **fields: object) -> TaskAnalysis:
        return TaskAnalysis(
            instruction=self.instruction,
            mentions=tuple(self.mentions),
            cues=tuple(self.cues),
            **fields,
        )  # type: ignore[arg-type]

    # -- Examine ---------------------------------------------------------------------------
    def _examine(self, lamps: list[Mention], words: list[str]) -> TaskAnalysis:
        lamp = self._lamp_type(lamps)
        if lamps:
            self.cues.append(f"'{lamps[0].phrase}' → {lamp}: look at the object by its light")
        if words:
            self.cues.append(f"'{words[0]}' → examine the object")
        target = next(
            (
                m
                for m in self.mentions
                if self.is_object(m)
                and (
                    m.prep in (None, "with")
                    or (
                        m.prep in ("in", "on", "at")
                        and (m.type not in af.RECEPTACLES or m.type in af.MOVABLE_RECEPTACLES)
                    )
                )
                and not self._lamp_site(m, lamps)
            ),
            None,
        )
        if target is None:
            target = next(
                (m for m in self.mentions if self.is_object(m) and m.type not in af.RECEPTACLES),
                None,
            )
        toggles = [c.verb for c in self.clauses if c.kind == "toggle"]
        off = any(v.endswith("off") for v in toggles) and not any(v.endswith("on") for v in toggles)
        return self._analysis(
            task_type="Examine",
            object_target=target.type if target else "",
            toggle_target=lamp,
            lamp_off=off,
        )

    def _lamp_site(self, m: Mention, lamps: list[Mention]) -> bool:
        """ "the lamp *on the desk*": furniture that only says where the lamp is."""
        return (
            any(0 < m.start - lp.end <= 3 for lp in lamps)
            and m.prep in ("on", "at", "in", "near")
            and m.type not in af.PICKUPABLE
        )

    def _lamp_type(self, lamps: list[Mention]) -> str:
        """A named kind ("floor lamp", "desk lamp"), else where it stands (a lamp on furniture
        is a desk lamp, one in a corner or a living room a floor lamp), else the usual kind."""
        for lp in lamps:
            if (
                len(lp.phrase.split()) > 1
                and lp.candidates[0] in af.LAMPS
                and lp.phrase != "lamp light"
            ):
                return self.g.best(lp.candidates[0], *af.LAMPS)
        for lp in lamps:
            if "corner" in self.tokens[lp.end : lp.end + 4]:
                return self.g.best("FloorLamp", "DeskLamp")
            if any(
                0 < m.start - lp.end <= 3 and m.prep in ("on", "at") and m.type in af.RECEPTACLES
                for m in self.mentions
            ):
                return self.g.best("DeskLamp", "FloorLamp")
        living = [m for m in self.mentions if m.type in _LIVING_ROOM]
        if living or "living" in self.tokens:
            self.cues.append(
                f"'{living[0].phrase if living else 'living room'}' → a living room, where lamps stand on the floor"
            )
            return self.g.best("FloorLamp", "DeskLamp")
        return self.g.best(*af.LAMPS)

    # -- Heat / Cool / Clean ---------------------------------------------------------------
    def _state(self) -> str | None:
        """The state change asked for, by its earliest cue."""
        found: list[tuple[int, str, str]] = []
        for words, typ, how in (
            (lx.HEAT_WORDS, "Heat", "heat it in the microwave"),
            (lx.COOL_WORDS, "Cool", "cool it in the fridge"),
            (lx.CLEAN_WORDS, "Clean", "rinse it in the sink"),
        ):
            found += [(j, typ, f"'{w}' → {how}") for j, w in self.has_word(words)]
        for m in self.mentions:
            c = self.clause(m)
            verb_like = m.start == c.start or self.tokens[m.start - 1] in ("and", "to", "then")
            if m.type == "Microwave" and verb_like and m.prep is None:
                found.append((m.start, "Heat", "'microwave' used as a verb → heat"))
            if c.kind == "toggle" and m.type == "Microwave":
                found.append((m.start, "Heat", "the microwave is switched on → heat"))
            if c.kind == "toggle" and m.type == "Faucet":
                found.append((m.start, "Clean", "the water is turned on → clean"))
        found += [
            (m.start, typ, f"it goes into the {m.phrase} and then on elsewhere → {typ.lower()}")
            for typ, m in self.intermediates()
        ]
        if not found:
            return None
        found.sort()
        self.cues.append(found[0][2])
        return found[0][1]

    def _placed(self, ttype: str, target: Mention | None, slicing: bool) -> TaskAnalysis:
        dest = self.destination(ttype, target)
        if dest is not None:
            parent = dest.type
        else:
            parent, why = self.fallback_destination(target.type if target else "")
            self.cues.append(why)
        t_type = self.ground_target(target, ttype, parent)
        sliced = bool(target and t_type in af.SLICEABLE and (slicing or target.sliced))
        if sliced and ttype == "Pick":
            self.cues.append(f"a slice of {t_type} is wanted → slice it first")
        return self._analysis(
            task_type=ttype,
            object_target=t_type,
            object_sliced=sliced,
            parent_target=parent,
            knife=self.knife_type() if sliced else "",
            knife_place=self.knife_place() if sliced else "",
        )

    def _pushed(self) -> TaskAnalysis:
        target = self.target(slicing=False)
        dest = self.destination("Pick", target)
        self.cues.append("'push' → slide it rather than carry it")
        return self._analysis(
            task_type="Pick",
            object_target=target.type if target else "",
            parent_target=dest.type if dest else "",
            push=True,
        )

    # -- Pick Two ----------------------------------------------------------------------------
    def _two(self) -> str | None:
        """Why two of the object are wanted, or ``None``."""
        toks = self.tokens
        objs = [m for m in self.mentions if self.is_object(m)]
        for m in objs:
            if m.count and m.count >= 2:
                word = next(
                    (w for w in reversed(toks[max(0, m.start - 4) : m.start]) if w in NUMBER_WORDS),
                    "two",
                )
                return f"'{word} {m.phrase}' → two of them"
            if m.plural and m.prep in (None, "with"):
                return f"'{m.phrase}' is plural → two of them"
            before = toks[max(0, m.start - 4) : m.start]
            if "and" in before:  # "the yellow and blue vase"
                k = before.index("and")
                if (
                    k >= 1
                    and before[k - 1] in ADJECTIVES
                    and all(w in ADJECTIVES for w in before[k + 1 :])
                ):
                    return f"'{' '.join(before[k - 1 :])} {m.phrase}' → two of them"
        bare = [m for m in objs if m.prep is None]
        for k, m in enumerate(bare):
            if any(o.type == m.type for o in bare[k + 1 :]):
                return f"'{m.phrase}' is named twice → two of them"
        for j, w in self.has_word(_TWO_WORDS):
            if w != "all" or toks[j + 1 : j + 2] == ["the"]:
                return f"'{w}' → two of them"
        for j in range(len(toks) - 2):
            if toks[j : j + 2] == ["one", "and"] and toks[j + 2] in ("two", "another"):
                return "'one and two' → two of them"
            if toks[j : j + 3] == ["one", "at", "a"]:
                return "'one at a time' → two of them"
        return None

    # -- Stack ---------------------------------------------------------------------------------
    def _stack(self, slicing: bool) -> tuple[Mention, Mention, str] | None:
        """(object, container, strength) when a movable container carries the object; "strong"
        for an explicit carrying phrase, "weak" for a sequence of puts."""
        ms = self.mentions
        for i, m in enumerate(ms):
            if m.type not in af.MOVABLE_RECEPTACLES or m.prep in ("from", "near", "under", "of"):
                continue
            carried = self._carried(i)
            if carried:
                objs = [o for o in carried if o.type not in af.KNIVES] if slicing else carried
                o = self._sliced_instead_of_knife((objs or carried)[0], slicing)
                if slicing and any(x.type in af.KNIVES for x in carried):
                    self.knife_in = m.type
                if self._fits(o, m):
                    self.cues.append(
                        f"'{m.phrase} with {o.phrase}' → the {m.phrase} carries the {o.phrase}"
                    )
                    return o, m, "strong"
            if m.prep in ("in", "on") and i > 0 and self.clause(m).kind != "take":
                hit = self._put_in_then_moved(i, slicing)
                if hit:
                    return hit
            if m.prep is None:
                hit = self._moved_together(i)
                if hit:
                    return hit
        return None

    def _cut_in_container(self, slicing: bool) -> tuple[Mention, Mention] | None:
        """ "slice the apple in the pot", "put an apple in a pan ... and cut it": the whole
        object is cut inside a movable container (not a piece put in after cutting)."""
        if not slicing:
            return None
        ms = self.mentions
        for i, m in enumerate(ms[1:], 1):
            o = ms[i - 1]
            if (
                m.type not in af.MOVABLE_RECEPTACLES
                or m.prep != "in"
                or not self.is_object(o)
                or o.type not in af.SLICEABLE
                or o.prep is not None
                or self.clause(o).index != self.clause(m).index
            ):
                continue
            c = self.clause(m)
            before = self.tokens[c.start : o.start]
            if c.verb in before:
                before.remove(c.verb)
            if any(w in lx.SLICE_WORDS for w in before + self.tokens[o.end : o.end + 2]):
                continue  # "a cut apple", "an apple slice": a piece, cut before
            cut_here = c.kind == "state" and c.verb in _CUT_VERBS
            cut_later = c.kind == "put" and any(
                k.index > c.index and k.kind == "state" and k.verb in _CUT_VERBS
                for k in self.clauses
            )
            if (cut_here or cut_later) and self._fits(o, m):
                self.cues.append(
                    f"the {o.phrase} is cut {m.prep_word} the {m.phrase}: it goes in whole"
                )
                return o, m
        return None

    knife_in = ""
    """Set when the container is said to carry the knife too ("a pot with a knife and a slice")."""
    container = ""
    """The container's type as :meth:`_fits` read it."""

    def _put_in_then_moved(self, i: int, slicing: bool) -> tuple[Mention, Mention, str] | None:
        """ "a spoon in a pan on the counter", "put a slice in a pan, put the pan in the fridge",
        "move the cup to the sink and put a knife in the cup"."""
        ms = self.mentions
        m, o = ms[i], ms[i - 1]
        c = self.clause(m)
        same = self.clause(o).index == c.index or (
            not any(c.start <= x.start < m.start for x in ms)
            and any(
                w in ("it", "them", "one", "slice", "slices", "piece", "pieces")
                for w in self.tokens[c.start : m.start]
            )
        )
        later = [
            r for r in ms[i + 1 :] if self.is_place(r) and r.prep in DEST_ROLES and r.type != m.type
        ]
        earlier = [
            r
            for r in ms[:i]
            if r.type == m.type
            and r.prep is None
            and any(
                d.start > r.end
                and self.clause(d).index == self.clause(r).index
                and self.is_place(d)
                and d.prep in DEST_ROLES
                and d.type != m.type
                for d in ms
            )
        ]
        if (
            same
            and (later or earlier)
            and self.is_object(o)
            and o.type != m.type
            and o.prep in (None, "with")
            and not (slicing and o.type in af.KNIVES)
            and self._fits(o, m)
        ):
            self.cues.append(
                f"'{o.phrase}' goes in the {m.phrase}, which goes to the {later[0].phrase if later else 'place named'}"
            )
            return o, m, "weak"
        return None

    def _moved_together(self, i: int) -> tuple[Mention, Mention, str] | None:
        """ "move a bowl and a watch to the table": a container and a small thing travel together."""
        ms = self.mentions
        m = ms[i]
        for o in ms[i + 1 : i + 2] + ms[max(0, i - 1) : i]:
            lo, hi = (m, o) if o.start > m.start else (o, m)
            between = [
                w
                for w in self.tokens[lo.end : hi.start]
                if w not in lx.DETERMINERS and w not in ADJECTIVES
            ]
            if (
                between != ["and"]
                or not self.is_object(o)
                or o.type in af.MOVABLE_RECEPTACLES
                or o.prep is not None
            ):
                continue
            if any(
                r.start > hi.end and self.is_place(r) and r.prep in DEST_ROLES for r in ms
            ) and self._fits(o, m):
                self.cues.append(
                    f"'{lo.phrase} and {hi.phrase}' travel together: the {m.phrase} carries the {o.phrase}"
                )
                return o, m, "weak"
        return None

    def _carried(self, i: int) -> list[Mention]:
        """Objects that the container at ``i`` is said to carry: "a pan with a spoon (in it)",
        "a pot containing a sponge", "the pan on the stove with a slice of tomato in it"."""
        ms = self.mentions
        m = ms[i]
        out: list[Mention] = []
        for o in ms[i + 1 :]:
            gap = self.tokens[m.end : o.start]
            if "," in gap or len(gap) > 8:
                break
            if self.is_place(o) and o.prep in ("on", "in", "at", "near"):
                continue  # where the container stands
            if o.prep == "with" and self.is_object(o) and o.type != m.type:
                inner = {j for x in ms if m.end <= x.start < o.start for j in range(x.start, x.end)}
                k = max((j for j, w in enumerate(gap) if w in _WITH_WORDS), default=-1)
                ok_before = all(
                    w in lx.DETERMINERS
                    or w in ADJECTIVES
                    or w in lx.PREPOSITIONS
                    or w in ("down", "that", "is", "has", "filled")
                    or m.end + j in inner
                    for j, w in enumerate(gap[: max(k, 0)])
                )
                ok_after = all(
                    w in lx.DETERMINERS
                    or w in ADJECTIVES
                    or w in lx.SLICE_WORDS
                    or w in NUMBER_WORDS
                    or w in ("of", "and", "few", "couple", "pair")
                    for w in gap[k + 1 :]
                )
                if k >= 0 and ok_before and ok_after:
                    out.append(o)
                    continue
            if (
                o.prep is None
                and self.is_object(o)
                and all(w in lx.DETERMINERS or w in ADJECTIVES for w in gap)
            ):
                tail = self.tokens[o.end : o.end + 3]  # "a metal pot, a potato slice in it"
                if tail[:2] in (["in", "it"], ["on", "it"], ["inside", "it"]) or tail == [
                    "inside",
                    "of",
                    "it",
                ]:
                    out.append(o)
            break
        return out

    def _sliced_instead_of_knife(self, first: Mention, slicing: bool) -> Mention:
        """ "a pan with a knife and a tomato slice": the slice is the object, the knife a tool."""
        if not slicing or first.type not in af.KNIVES:
            return first
        return next(
            (
                o
                for o in self.mentions
                if o.start > first.end and o.type in af.SLICEABLE and o.start - first.end <= 6
            ),
            first,
        )

    def _fits(self, o: Mention, m: Mention) -> bool:
        """Whether the object can ride in the container; a container word that could name
        several types ("cup") is read as one that takes the object (a mug takes a pen)."""
        if o.type in af.MOVABLE_RECEPTACLES and m.type != "Plate":
            return False
        fit = tuple(
            c for c in m.candidates if c in af.MOVABLE_RECEPTACLES and af.accepts(c, o.type)
        )
        if not fit:
            return False
        self.container = self.g.ground(fit)
        return True

    def _stacked(self, o: Mention, m: Mention, slicing: bool, cut_in: bool = False) -> TaskAnalysis:
        def places_after(k: int) -> list[Mention]:
            return [
                r
                for r in self.mentions
                if r.start >= k and self.is_place(r) and r.prep in DEST_ROLES and r.type != m.type
            ]

        # the place named after both the object and its container is where the container goes
        after = places_after(max(m.end, o.end)) or places_after(m.end)
        dest = after[0] if after else self.destination("Stack", o, exclude=(m,))
        if dest is not None:
            parent = dest.type
        else:
            parent, why = self.fallback_destination(m.type)
            self.cues.append(why)
        sliced = o.type in af.SLICEABLE and (slicing or o.sliced)
        return self._analysis(
            task_type="Stack",
            object_target=o.type,
            object_sliced=sliced,
            parent_target=parent,
            mrecep_target=self.container or m.type,
            knife=self.knife_type() if sliced else "",
            knife_place=(self.knife_in or self.knife_place()) if sliced and not cut_in else "",
            cut_in_container=cut_in and sliced,
        )


__all__ = ["TASK_TYPES", "TaskAnalysis", "interpret"]
