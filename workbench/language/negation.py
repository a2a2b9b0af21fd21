"""Negation in an instruction: what a person excludes, forbids or asks for by denying its opposite.

People narrow what they mean by saying what they do not mean. The shapes are general English,
never particular sentences:

- **exclusion** — "the knife, *not the butter knife*", "any knife *but the butter knife*",
  "everything *except the pen*", "a cup *other than the mug*", "the pen *rather than* the
  pencil", "not in the fridge": the negated noun phrase names a thing (or a place) that must not
  be used;
- **prohibition** — "*don't use the microwave*", "*without using* the sink", "*never open* the
  fridge", "*avoid* the cabinet": the thing after the verb must not be used; at the very start of
  an instruction it forbids the whole task, which :func:`~.interpret.interpret` declines;
- **a denied state** — "the mug *that isn't dirty*", "a bowl *that is not clean*", "an apple that
  hasn't been sliced": the opposite state is wanted, where the domain has one (dirty/clean,
  hot/cold is not an opposite pair: a thing may be neither; "not sliced" has no state to check);
- **a denied look or place** — "*not the red one*", "the mug that isn't on the table": the
  workbench cannot tell instances of one type apart by colour or by where they are, so such a
  negation is kept as a note that the reading is *unsure*, never silently dropped.

:func:`read_negation` finds these by their shape and returns the instruction with the negated
phrases cut out, so that the readers see only what is asked, plus what was excluded. Grounding
the excluded words to the scene's types (:func:`ruled_out_types`, :func:`without`) uses the
vocabulary every reader shares.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, replace

from workbench.language import lexicon as lx
from workbench.language.mentions import Grounder, Mention

_NOT = r"(?:not|never|n't|nt)"
_DET = r"(?:the|a|an|any|my|your|that|this|those|these|some)"
_NP = r"(?:(?:the|a|an|any|my|your|that|this|those|these|some)\s+)?[a-z][a-z' ]*?"
_STOP = r"(?=\s*(?:[,.;!?]|$|\b(?:and|then|but|please|in|into|on|onto|to|from|inside|under|near|by|next)\b))"

_EXCLUDE = re.compile(
    rf"(?:,\s*|\s)(?P<cue>(?:and\s+|but\s+)?not|but\s+not|except(?:\s+for)?|but|other\s+than|"
    rf"rather\s+than|instead\s+of|apart\s+from|save\s+for|excluding)\s+"
    rf"(?P<np>(?:(?:in|on|into|onto|inside|from)\s+)?{_NP}){_STOP}",
    re.I,
)
_PROHIBIT = re.compile(
    r"(?:,\s*|\s)(?:and\s+|but\s+|please\s+)?(?P<cue>(?:do|does)\s+not\s+|don'?t\s+|dont\s+|"
    r"never\s+|without\s+|avoid(?:ing)?\s+)"
    rf"(?P<verb>use|using|touch|touching|open|opening|turn\s+on|turning\s+on|switch\s+on|"
    rf"put\s+it\s+(?:in|on|into|onto)|putting\s+it\s+(?:in|on|into|onto)|go\s+near|)\s*"
    rf"(?P<np>{_NP}){_STOP}",
    re.I,
)
_DENIED = re.compile(
    rf"\b(?P<rel>that|which|who)\s+(?:is|are|was|were|has|have)?\s*"
    rf"(?:{_NOT}|n't)\s*(?:been\s+|being\s+|yet\s+)?(?P<what>[a-z]+(?:\s+(?:the|a|an)\s+[a-z]+)?)",
    re.I,
)
_DENIED_SHORT = re.compile(
    r"\b(?P<rel>that|which|who)\s+(?:isn't|isnt|aren't|arent|wasn't|hasn't|haven't)\s+"
    r"(?:been\s+|yet\s+)?(?P<what>[a-z]+(?:\s+(?:the|a|an)\s+[a-z]+)?)",
    re.I,
)

OPPOSITE_STATE: dict[str, str] = {
    "dirty": "clean",
    "unwashed": "clean",
    "filthy": "clean",
    "used": "clean",
    "clean": "dirty",
    "washed": "dirty",
    "cleaned": "dirty",
    "rinsed": "dirty",
}
"""Denied states the domain has an opposite for (a thing is either clean or dirty)."""
_WHERE = lx.words("in on at inside under near by beside next")
_PRONOUN_HEADS = lx.words("one ones kind sort type")


@dataclass(frozen=True)
class Denial:
    """One negation found in an instruction."""

    kind: str
    """``exclude`` (a thing or place not to use), ``forbid`` (a prohibition), ``state`` (the
    opposite state is wanted) or ``unsure`` (a look or place the workbench cannot honour)."""
    said: str
    """The words as written ("not the butter knife")."""
    phrase: str = ""
    """The noun phrase denied ("butter knife"), for ``exclude`` and ``forbid``."""
    state: str = ""
    """For ``state``: the state wanted instead (``clean`` for "that isn't dirty")."""
    place: bool = False
    """For ``exclude``: the phrase is a place ("not in the fridge")."""

    def note(self) -> str:
        """How the reading honours it, in one line."""
        if self.kind == "state":
            return f"'{self.said}' → wants it {self.state}"
        if self.kind == "unsure":
            return (
                f"'{self.said}' cannot be honoured: things of one type are not told apart by "
                "their look or where they are"
            )
        return f"'{self.said}' → the {self.phrase} is not to be used"


@dataclass(frozen=True)
class Negation:
    """An instruction with its negated phrases cut out, and what they deny."""

    instruction: str
    text: str
    """The instruction without the negated phrases (what is asked)."""
    denials: tuple[Denial, ...] = ()

    def phrases(self, *kinds: str) -> tuple[str, ...]:
        """The denied noun phrases of the given kinds (all exclusions and prohibitions)."""
        kinds = kinds or ("exclude", "forbid")
        return tuple(d.phrase for d in self.denials if d.kind in kinds and d.phrase)

    def state(self) -> str:
        """The state a denied state asks for ('' when none)."""
        return next((d.state for d in self.denials if d.kind == "state"), "")

    def unsure(self) -> list[str]:
        return [d.note() for d in self.denials if d.kind == "unsure"]


def _clean_np(np: str) -> tuple[str, bool]:
    words = np.lower().replace("'", " ").split()
    place = bool(words) and words[0] in _WHERE
    words = [w for w in words if w not in _WHERE or not place]
    while words and (w := words[0]) and re.fullmatch(_DET, w):
        words = words[1:]
    return " ".join(words), place


def _is_look(phrase: str) -> bool:
    """ "the red one", "the big ones": a look or size that picks an instance, not a type."""
    words = phrase.split()
    return bool(words) and words[-1] in _PRONOUN_HEADS


def read_negation(instruction: str) -> Negation:
    """The negations of ``instruction`` (no vocabulary needed); an instruction without any is
    returned unchanged."""
    text = " ".join(instruction.replace("\u2019", "'").split())
    denials: list[Denial] = []
    cuts: list[tuple[int, int]] = []

    def free(span: tuple[int, int]) -> bool:
        return not any(a < span[1] and span[0] < b for a, b in cuts)

    for m in _PROHIBIT.finditer(text):
        phrase, place = _clean_np(m.group("np"))
        if m.start() == 0 or not phrase:
            continue
        denials.append(Denial("forbid", m.group(0).strip(" ,"), phrase, place=place))
        cuts.append(m.span())
    for pattern in (_DENIED_SHORT, _DENIED):
        for m in pattern.finditer(text):
            if not free(m.span()):
                continue
            what = m.group("what").lower().split()
            said = m.group(0).strip()
            if what[0] in OPPOSITE_STATE:
                denials.append(Denial("state", said, state=OPPOSITE_STATE[what[0]]))
            else:
                denials.append(Denial("unsure", said, " ".join(what)))
            cuts.append(m.span())
    for m in _EXCLUDE.finditer(text):
        cue = m.group("cue").lower()
        phrase, place = _clean_np(m.group("np"))
        if not free(m.span()) or not phrase or (cue == "but" and not _after_any(text, m.start())):
            continue
        said = m.group(0).strip(" ,")
        kind = "unsure" if _is_look(phrase) else "exclude"
        denials.append(Denial(kind, said, phrase, place=place and kind == "exclude"))
        a, b = m.span()
        if text[a] == "," and text[b : b + 1] == ",":
            b += 1  # "the card, not the keys, in the box": one aside, both its commas
        cuts.append((a, b))
    if not denials:
        return Negation(instruction, instruction)
    out = text
    for a, b in sorted(cuts, reverse=True):
        out = out[:a] + " " + out[b:]
    out = re.sub(r"\s+([,.;!?])", r"\1", " ".join(out.split()))
    return Negation(instruction, out.strip(" ,"), tuple(denials))


def _after_any(text: str, at: int) -> bool:
    """ "but" excludes only after a universal ("any knife but ...", "everything but ...")."""
    before = text[:at].lower().split()[-4:]
    return any(w in ("any", "anything", "everything", "all", "every", "whatever") for w in before)


_TASK_PROHIBITIONS = (("don", "t"), ("dont",), ("do", "not"), ("never",))
"""Openings that forbid the whole task rather than ask for one ("don't put the mug in the
sink"); the word before may be "please"."""


def forbids_the_task(words: list[str]) -> str:
    """The opening of tokenized ``words`` that forbids the whole task ('' when none does)."""
    for lead in _TASK_PROHIBITIONS:
        if words[: len(lead)] == list(lead) or words[1 : 1 + len(lead)] == list(lead):
            return " ".join(lead)
    return ""


def ruled_out_types(negation: Negation, g: Grounder) -> frozenset[str]:
    """The scene's types the negated phrases name ("not the butter knife": ButterKnife)."""
    out = set()
    for phrase in negation.phrases():
        t = g.name(phrase)
        if t is not None and g.has(t):
            out.add(t)
    return frozenset(out)


def without(m: Mention, ruled_out: frozenset[str], g: Grounder) -> Mention:
    """``m`` grounded to a type the instruction does not rule out ("any knife but the butter
    knife" is a Knife), when its words allow one."""
    if m.type not in ruled_out:
        return m
    rest = tuple(c for c in m.candidates if c not in ruled_out and g.has(c))
    return replace(m, type=rest[0], candidates=rest) if rest else m


__all__ = [
    "OPPOSITE_STATE",
    "Denial",
    "Negation",
    "forbids_the_task",
    "read_negation",
    "ruled_out_types",
    "without",
]
