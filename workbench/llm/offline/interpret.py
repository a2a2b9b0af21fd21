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

from collections.abc import Iterable
from dataclasses import dataclass, field

from workbench.llm.offline import affordances as af
from workbench.llm.offline import lexicon as lx
from workbench.llm.offline.language import (
    ADJECTIVES,
    NUMBER_WORDS,
    SLICE_NOUNS,
    Grounder,
    Mention,
    find_mentions,
    repair,
    singular,
    tokenize,
)
from workbench.llm.offline.reading import APPLIANCE_OF, DEST_ROLES, DIRECTIONAL, Reading

TASK_TYPES: tuple[str, ...] = ("Pick", "Examine", "Clean", "Heat", "Cool", "Pick Two", "Stack")
"""ALFRED's seven task types (``DOMAIN.md`` §2)."""

_LIVING_ROOM = lx.words("Sofa ArmChair Ottoman Television CoffeeTable RemoteControl TVStand")
"""Things that place a scene in a living room, where ALFRED's lamps stand on the floor."""
_WITH_WORDS = ("with", "containing", "holding", "carrying")
_PUSH_VERBS = lx.words("push pushing slide sliding shove nudge")
_TWO_WORDS = lx.words("both two 2 pair another each all")
_CUT_VERBS = lx.words("slice cut chop dice")
_PACK_VERBS = lx.words("pack packs packing packed boxing boxed")
_PROHIBITIONS = (("don", "t"), ("dont",), ("do", "not"), ("never",))
"""Openings that forbid rather than ask ("don't put the mug in the sink"); the word before
may be "please"."""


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
    source: str = ""
    """A closed container the instruction says the (whole, unsliced) target is taken out of;
    the plan opens it before the pickup and closes it after."""
    also: tuple[str, ...] = ()
    """Other objects of different types named beside the target ("the salt shaker *and the
    pepper shaker*"): each gets the same treatment and goes to the same place."""
    declined: str = ""
    """Why there is nothing to plan, when the instruction itself says so ("don't ...")."""
    container_first: bool = False
    """Stack: the container is moved to its place before the object goes in ("take a plate to
    the table and put the keys on it")."""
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

    def lacking(self, names: Iterable[str | None], object_types: Iterable[str]) -> list[str]:
        """Those of ``names`` (types) the scene's ``object_types`` lack, in the instruction's
        words ("remote control"), once each; a piece counts as present with its whole."""
        have = set(object_types)
        words = {m.type: m.phrase for m in self.mentions}
        out: list[str] = []
        for name in names:
            if not name or name in have or name.removesuffix("Sliced") in have:
                continue
            word = words.get(name) or words.get(name.removesuffix("Sliced")) or name
            if word not in out:
                out.append(word)
        return out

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
    words = tokenize(instruction)
    for lead in _PROHIBITIONS:
        if words[: len(lead)] == list(lead) or words[1 : 1 + len(lead)] == list(lead):
            said = " ".join(instruction.split())
            return TaskAnalysis(
                instruction=instruction,
                task_type="Pick",
                object_target="",
                declined=f'the instruction asks the robot not to act ("{said}"), so there is nothing to do',
                cues=(f"'{' '.join(lead)}' at the start → a prohibition, not a task",),
            )
    tokens, fixed = repair(_plain_conjunctions(words), g)
    reading = _Interpreter(instruction, tokens, find_mentions(tokens, g, fixed), g)
    reading.cues += [f"read '{orig}' as '{tokens[i]}'" for i, orig in sorted(fixed.items())]
    return reading.analyse()


def _plain_conjunctions(tokens: list[str]) -> list[str]:
    """ "as well as" and "plus" join things or actions as "and" does ("cut it as well as chill
    it", "a knife plus a slice")."""
    out: list[str] = []
    j = 0
    while j < len(tokens):
        if tokens[j : j + 3] == ["as", "well", "as"]:
            out.append("and")
            j += 3
            continue
        out.append("and" if tokens[j] == "plus" else tokens[j])
        j += 1
    return out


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
        if stack and state in APPLIANCE_OF:
            dest = self._stack_place(stack[0], stack[1])
            if dest is not None and dest.type == self.g.best(APPLIANCE_OF[state]):
                self.cues.append(
                    f"the {stack[1].phrase} goes into the {dest.phrase}, which {state.lower()}s it"
                )
                return self._stacked(stack[0], stack[1], slicing)
        if state in ("Heat", "Cool"):
            held = self._state_in_container(state)
            if held is not None:
                return self._stacked(held[0], held[1], slicing, parent=held[2])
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
        out = self._taken_out_of_fridge()
        if out is not None:
            found.append((out.start, "Cool", f"it goes into the {out.phrase} and out again → cool"))
            self.taken_out = True
        if not found:
            return None
        found.sort()
        self.cues.append(found[0][2])
        self.then_state = self._later_state_verb(found[0][1])
        return found[0][1]

    then_state = ""
    """A second state change named by a later verb ("chill the tomato and heat it"): its
    appliance is where the object goes when no place is named."""
    taken_out = False
    """The object is put in the fridge and taken out again ("... in the fridge and take it out")."""

    def _later_state_verb(self, first: str) -> str:
        for c in self.clauses:
            if c.kind != "state":
                continue
            for words, typ in ((lx.HEAT_WORDS, "Heat"), (lx.COOL_WORDS, "Cool")):
                if (c.verb in words or (typ == "Heat" and c.verb == "microwave")) and typ != first:
                    return typ
        return ""

    def _taken_out_of_fridge(self) -> Mention | None:
        """ "put the pan in the fridge and take it out": the fridge is visited, not the goal."""
        fridge = self.g.best("Fridge")
        for m in self.mentions:
            c = self.clause(m)
            if m.type != fridge or m.prep not in DEST_ROLES or c.kind != "put":
                continue
            for k in self.clauses[c.index + 1 :]:
                words = self.tokens[k.start : k.end]
                if k.kind == "take" and "out" in words or (k.verb == "remove" and "it" in words):
                    return m
        return None

    def _state_in_container(self, state: str) -> tuple[Mention, Mention, str] | None:
        """ "microwave a potato in a bowl", "chill a slice of tomato in a bowl": the container
        carries the object into the appliance."""
        appliance = self.g.best(APPLIANCE_OF[state])
        ms = self.mentions
        for i, m in enumerate(ms[1:], 1):
            o = ms[i - 1]
            c = self.clause(m)
            if (
                m.type not in af.MOVABLE_RECEPTACLES
                or not (m.prep == "in" or (m.prep == "on" and m.type == "Plate"))
                or c.kind != "state"
                or self.clause(o).index != c.index
                or not self.is_object(o)
                or o.prep is not None
            ):
                continue
            if any(
                r.start > m.end
                and self.is_place(r)
                and r.prep in DEST_ROLES
                and r.type != appliance
                for r in ms
            ):
                continue  # the container goes somewhere else
            if self._fits(o, m):
                self.cues.append(
                    f"'{o.phrase} {m.prep_word} the {m.phrase}': the {m.phrase} carries it into the {appliance}"
                )
                return o, m, appliance
        return None

    def _placed(self, ttype: str, target: Mention | None, slicing: bool) -> TaskAnalysis:
        dest = self.destination(ttype, target)
        if dest is not None and self.taken_out and dest.type == self.g.best("Fridge"):
            dest = None  # taken out of the fridge again: it ends elsewhere
        if dest is not None:
            parent = dest.type
        elif self.then_state:
            parent = self.g.best(APPLIANCE_OF[self.then_state])
            self.cues.append(f"then {self.then_state.lower()}ed → it goes to the {parent}")
        else:
            parent, why = self.fallback_destination(target.type if target else "")
            self.cues.append(why)
        t_type = self.ground_target(target, ttype, parent)
        sliced = bool(target and t_type in af.SLICEABLE and (slicing or target.sliced))
        if t_type:
            parent = self.taking_place(parent, f"{t_type}Sliced" if sliced else t_type)
        if sliced and ttype == "Pick":
            self.cues.append(f"a slice of {t_type} is wanted → slice it first")
        return self._analysis(
            task_type=ttype,
            object_target=t_type,
            object_sliced=sliced,
            parent_target=parent,
            knife=self.knife_type() if sliced else "",
            knife_place=self.knife_place() if sliced else "",
            source="" if sliced else self.source(target),
            also=() if sliced or target is None else self._also(target, ttype),
        )

    def _also(self, target: Mention, ttype: str) -> tuple[str, ...]:
        """Objects of other types listed right after the target, joined by "and" or commas ("put
        the salt shaker and the pepper shaker in the cabinet", "rinse a fork, a spoon and a
        ladle"); a state change keeps only those it can apply to."""
        allowed = af.CHANGEABLE.get(ttype)
        out: list[str] = []
        prev = target
        for m in self.mentions[self.mentions.index(target) + 1 :]:
            between = self.tokens[prev.end : m.start - len(m.modifiers)]
            joined = "and" in between or "," in between
            if (
                m.prep is not None
                or not joined
                or any(w not in ("and", ",", *lx.DETERMINERS) for w in between)
                or not self.is_object(m)
                or m.type not in af.PICKUPABLE
            ):
                break
            if allowed is not None and m.type not in allowed:
                break
            if m.type != target.type and m.type not in out:
                out.append(m.type)
            prev = m
        if out:
            self.cues.append(f"{', '.join(out)} named beside the {target.phrase} → them as well")
        return tuple(out)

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
            if any(o.type == m.type and self._indefinite(o) for o in bare[k + 1 :]):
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

    def _indefinite(self, m: Mention) -> bool:
        """ "*a* pencil", "*another* fork": a new one; "*the* mug" again is the same mug."""
        j = m.start - 1
        while j >= 0 and (self.tokens[j] in m.modifiers or self.tokens[j] in ADJECTIVES):
            j -= 1
        return j >= 0 and self.tokens[j] in ("a", "an", "another", "second", "one", "more")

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
                hit = self._moved_together(i) or self._put_in_it(i)
                if hit:
                    return hit
        return self._boxed()

    def _put_in_it(self, i: int) -> tuple[Mention, Mention, str] | None:
        """ "take a plate to the table and put the keys on it": a later clause puts an object in
        or on the container moved before (*it* is the container)."""
        ms = self.mentions
        m = ms[i]
        c = self.clause(m)
        if c.kind == "take" and not any(
            self.clause(r).index == c.index and r.prep_word in DIRECTIONAL for r in ms[i + 1 :]
        ):
            moved = any(
                self.clause(r).index > c.index
                and self.is_place(r)
                and r.prep in DEST_ROLES
                and "it" in self.tokens[self.clause(r).start : r.start]
                for r in ms[i + 1 :]
            )
            if not moved:
                return None
        for o in ms[i + 1 :]:
            if (
                self.clause(o).index <= c.index
                or o.prep is not None
                or not self.is_object(o)
                or o.type == m.type
            ):
                continue
            after = self.tokens[o.end : o.end + 2]
            if (
                len(after) == 2
                and after[0] in ("in", "on", "into", "onto", "inside")
                and after[1] in ("it", "them")
                and self._fits(o, m)
            ):
                self.cues.append(f"'{o.phrase} {' '.join(after)}': *it* is the {m.phrase}")
                return o, m, "strong"
        return None

    def _boxed(self) -> tuple[Mention, Mention, str] | None:
        """ "box the remote", "pack the watch": to box or pack a thing is to put it in a box."""
        toks = self.tokens
        box = self.g.best("Box")
        for j, w in enumerate(toks):
            verb = w in _PACK_VERBS or (
                w == "box"
                and (j == 0 or toks[j - 1] in ("to", "and", "then", "please", ","))
                and j + 1 < len(toks)
                and (toks[j + 1] in lx.DETERMINERS or toks[j + 1] == "up")
            )
            if not verb:
                continue
            if any(m.type in af.MOVABLE_RECEPTACLES and m.start != j for m in self.mentions):
                return None  # "pack the pen in the mug" names its container
            o = next(
                (
                    m
                    for m in self.mentions
                    if m.start > j and m.prep is None and self.is_object(m) and m.type != box
                ),
                None,
            )
            if o is None:
                return None
            m = next(
                (x for x in self.mentions if x.start == j),
                Mention(phrase=w, type=box, candidates=(box,), start=j, end=j + 1),
            )
            if self._fits(o, m):
                self.cues.append(f"'{w} the {o.phrase}' → put it in a box")
                return o, m, "strong"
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
    carried = ""
    """The carried object's type as :meth:`_fits` read it (a cup holds a butter knife)."""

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
                    or w in ("of", "and", "few", "couple", "pair", "up")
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
                k = o.end
                while k < len(self.tokens) and singular(self.tokens[k]) in SLICE_NOUNS:
                    k += 1  # "a potato *slice* in it"
                tail = self.tokens[k : k + 3]  # "a metal pot, a potato slice in it"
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
        several types ("cup") is read as one that takes the object (a mug takes a pen); when no
        reading of the container takes the object, an object word that could name several types
        ("knife") is read as one the container takes (a glass holds a butter knife)."""
        if o.type in af.MOVABLE_RECEPTACLES and m.type != "Plate":
            return False

        def in_scene_first(cands: tuple[str, ...]) -> list[str]:
            return sorted(cands, key=lambda c: not self.g.has(c))

        containers = in_scene_first(tuple(c for c in m.candidates if c in af.MOVABLE_RECEPTACLES))
        objects = [o.type] + [c for c in in_scene_first(o.candidates) if c != o.type]
        for t in objects:
            for c in containers:
                base = t.removesuffix("Sliced") if len(t) > 6 else t
                if af.accepts(c, t) or af.accepts(c, base):
                    self.container = c
                    self.carried = base
                    return True
        return False

    def _stack_place(self, o: Mention, m: Mention) -> Mention | None:
        """Where the container goes: the place named after both the object and its container."""

        def places_after(k: int) -> list[Mention]:
            return [
                r
                for r in self.mentions
                if r.start >= k and self.is_place(r) and r.prep in DEST_ROLES and r.type != m.type
            ]

        after = places_after(max(m.end, o.end)) or places_after(m.end)
        return after[0] if after else self.destination("Stack", o, exclude=(m,))

    def _stacked(
        self, o: Mention, m: Mention, slicing: bool, cut_in: bool = False, parent: str = ""
    ) -> TaskAnalysis:
        dest = None if parent else self._stack_place(o, m)
        if parent:
            pass
        elif dest is not None:
            parent = dest.type
        else:
            parent, why = self.fallback_destination(m.type)
            self.cues.append(why)
        o_type = self.carried or o.type
        parent = self.taking_place(parent, self.container or m.type)
        sliced = o_type in af.SLICEABLE and (slicing or o.sliced)
        return self._analysis(
            task_type="Stack",
            object_target=o_type,
            object_sliced=sliced,
            parent_target=parent,
            mrecep_target=self.container or m.type,
            knife=self.knife_type() if sliced else "",
            knife_place=(self.knife_in or self.knife_place()) if sliced and not cut_in else "",
            cut_in_container=cut_in and sliced,
            source="" if sliced or o_type != o.type else self.source(o),
            container_first=not sliced and not cut_in and self._container_first(o, m),
        )

    def _container_first(self, o: Mention, m: Mention) -> bool:
        """The container is moved to a place in a clause before the one that puts the object in
        it: "take a dish to the table to put the tissue box on it", "grab the plate, put it on
        the table, put the keys in it", "move the cup to the sink and put a knife in the cup"."""
        oc = self.clause(o).index
        for r in self.mentions:
            if r.start >= o.start:
                return False
            if r.type != m.type or r.prep is not None or self.clause(r).index >= oc:
                continue
            moved = any(
                d.start > r.end
                and self.clause(r).index <= self.clause(d).index < oc
                and self.is_place(d)
                and d.prep in DEST_ROLES
                and d.type != m.type
                for d in self.mentions
            )
            if moved:
                self.cues.append(
                    f"the {r.phrase} is moved before the {o.phrase} goes in it → the {r.phrase} first"
                )
                return True
        return False


__all__ = ["TASK_TYPES", "TaskAnalysis", "interpret"]
