"""Language understanding: what an ALFRED-style instruction asks for, as a :class:`TaskAnalysis`.

The reading is compositional and zero-shot. Mentions of things (:mod:`.language`) get roles from
the words around them (:mod:`.reading`): the verb of their clause, their preposition
(destination, source, landmark, accompaniment) and cue words — state words ("chilled",
"rinsed", "microwaved"), counts ("two", "both", a plural), slices ("a piece of"), containers
("a mug with a pen in it"), lamps ("by the light of"). The task type follows from the cues, in
this order: a lamp or an examining verb (Examine); a container that carries the object (Stack);
a state change (Heat, Cool, Clean); two of the object (Pick Two); else Pick. Nothing here knows
any particular instruction.

The task-type decision is here; the rules behind it live beside it: the result type in
:mod:`.analysis`, Examine in :mod:`.examine`, state changes in :mod:`.state_change`, carrying
containers in :mod:`.containers`, and the placed and stacked analyses in :mod:`.placing`.
"""

from __future__ import annotations

from dataclasses import replace

from workbench.language import lexicon as lx
from workbench.language.analysis import TASK_TYPES, TaskAnalysis
from workbench.language.examine import ExamineReading
from workbench.language.meaning import read_meaning
from workbench.language.mentions import Grounder, find_mentions, repair, tokenize
from workbench.language.negation import (
    forbids_the_task,
    read_negation,
    ruled_out_types,
    without,
)
from workbench.language.placing import PlacingReading
from workbench.language.reading import APPLIANCE_OF

_PUSH_VERBS = lx.words("push pushing slide sliding shove nudge")


def interpret(instruction: str, object_types: list[str] | tuple[str, ...]) -> TaskAnalysis:
    """Read an instruction into ALFRED task parameters grounded in ``object_types``.

    Args:
        instruction: What a person asked, in their words (typos and paraphrases welcome).
        object_types: The scene's vocabulary; names are grounded only to these types (the best
            guess is kept when the scene lacks a type, so the planner can flag it).
    """
    g = Grounder.of(tuple(object_types))
    words = tokenize(instruction)
    lead = forbids_the_task(words)
    if lead:
        said = " ".join(instruction.split())
        return TaskAnalysis(
            instruction=instruction,
            task_type="Pick",
            object_target="",
            declined=f'the instruction asks the robot not to act ("{said}"), so there is nothing to do',
            cues=(f"'{lead}' at the start → a prohibition, not a task",),
        )
    negation = read_negation(instruction)
    ruled_out = ruled_out_types(negation, g)
    # a described thing is read among the types the instruction does not rule out
    meaning = read_meaning(negation.text, tuple(t for t in object_types if t not in ruled_out))
    words = tokenize(meaning.text)
    tokens, fixed = repair(_plain_conjunctions(words), g)
    mentions = [without(m, ruled_out, g) for m in find_mentions(tokens, g, fixed)]
    reading = _Interpreter(instruction, tokens, mentions, g)
    reading.cues += [d.note() for d in negation.denials]
    reading.cues += [f"read '{p.span.text}' as {p.answer()}" for p in meaning.phrases]
    reading.cues += [f"read '{orig}' as '{tokens[i]}'" for i, orig in sorted(fixed.items())]
    analysis = reading.analyse()
    if meaning.phrases:
        analysis = replace(analysis, described=meaning.phrases)
    if negation.denials:
        analysis = replace(
            analysis,
            forbidden=tuple(sorted(ruled_out)),
            wanted_state=negation.state(),
            unsure=tuple(negation.unsure()),
        )
    return analysis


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


class _Interpreter(ExamineReading, PlacingReading):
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


__all__ = ["TASK_TYPES", "TaskAnalysis", "interpret"]
