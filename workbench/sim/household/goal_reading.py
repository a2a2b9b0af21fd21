"""The household's reading of a typed instruction's goal (ALFRED task type and parameters).

A suite task carries its goal. For an instruction typed by a person the goal is read from its
words with the rule-based reading of :func:`workbench.language.interpret.interpret`, against
the scene's vocabulary, after the phrases that describe a thing instead of naming it are read by
meaning (:mod:`workbench.language.meaning`). The session records it as a ``goal`` event with
source ``planner``, so the person can check it.

Whether the reading can be trusted is judged apart from the planner's plan, from the words
alone: every type of the goal must be named in the instruction (by the vocabulary, or by a
phrase read by meaning with confidence). Otherwise the reading carries a doubt, and a verdict on
it does not claim success.
"""

from __future__ import annotations

from workbench.core.types import Goal, GoalReading, Vocabulary
from workbench.domain import ALFRED
from workbench.language.interpret import interpret
from workbench.language.meaning import read_meaning
from workbench.language.mentions import Grounder, find_mentions, repair, tokenize


def read_goal(instruction: str, vocab: Vocabulary) -> GoalReading | None:
    """The ALFRED goal the instruction asks for in this scene (``None`` when none is read)."""
    types = tuple(vocab.object_types)
    try:
        analysis = interpret(instruction, types)
    except Exception:  # noqa: BLE001 - an unreadable instruction simply has no goal
        return None
    meaning = read_meaning(instruction, types)
    if analysis is None or not analysis.object_target:
        doubts = meaning.doubts()
        return GoalReading(doubt="; ".join(doubts)) if doubts else None
    task_type = analysis.task_type or ""
    parent = analysis.parent_target or ""
    if task_type != "Examine" and not parent:
        return None
    present = set(types)
    obj = analysis.object_target
    if obj not in present and obj.removesuffix("Sliced") not in present:
        return None
    change = ALFRED.state_changes.get(task_type)
    also = [
        {"object": o, "parent": parent, **({"state": change.state} if change else {})}
        for o in analysis.also
        if o in present
    ]
    goal = Goal(
        task_type=task_type,
        conditions=also,
        object_target=obj.removesuffix("Sliced"),
        parent_target=parent,
        mrecep_target=analysis.mrecep_target or "",
        toggle_target=analysis.toggle_target or "",
        object_sliced=bool(analysis.object_sliced) or obj.endswith("Sliced"),
    )
    doubts = meaning.doubts()
    named = _named_types(meaning.text, types)
    for t in (goal.object_target, goal.parent_target, goal.mrecep_target):
        if t and t not in named:
            doubts.append(f"the instruction does not name a {t}")
    return GoalReading(goal=goal, doubt="; ".join(doubts))


def _named_types(text: str, types: tuple[str, ...]) -> set[str]:
    """Every type the words of ``text`` can name (any candidate of any mention)."""
    g = Grounder.of(types)
    tokens, fixed = repair(tokenize(text), g)
    out: set[str] = set()
    for m in find_mentions(tokens, g, fixed):
        for t in (m.type, *m.candidates):
            out.add(t)
            src = ALFRED.source_of_sliced(t)
            if src:
                out.add(src)
    # places named by the surfaces around them ("the sink" holds a SinkBasin)
    for t in list(out):
        for r in types:
            if r.startswith(t) or t.startswith(r):
                out.add(r)
    return out
