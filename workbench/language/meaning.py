"""Reading things by meaning: a phrase that describes a thing instead of naming it.

People name things ("the knife") as often as they describe them by use, look, material or place
("something you would cut bread with", "the wooden thing you hit baseballs with", "a spare roll
for the toilet"). Such a phrase is found by its shape, not its words:

- a vague head ("something", "thing", "item", "object", "stuff", "tool", "device", ...) with or
  without modifiers ("the wooden thing");
- any head followed by a purpose or use clause: "to X (with)", "for X-ing", "you use to X",
  "you'd / you would / you can X", "that/which X", "used for X", "people X with"; a relative
  clause that only says where the thing is ("that is in the fridge") is left to the place
  reading of :mod:`.reading`.

The phrase ends where the sentence goes on: a destination preposition with its noun phrase
("in the sink"), a comma, "then", or "and" before a new command. Its head, modifiers and clause
are then matched, as one sentence, to the descriptions of the scene's types
(``workbench/domain/descriptions.yaml``) by a sentence-embedding model
(:mod:`.embedding`): things that can be picked up for the object of a verb, receptacles for a
place. When the best score is below :data:`SURE` or too close to the next (:data:`MARGIN`), the
reading is *unsure*, and says so; the text is still rewritten with the best guess when it is
above :data:`GUESS`, so that a plan can be made, but a goal read from it is not trusted.

A head the vocabulary already names ("the leafy vegetable you'd make a salad with") keeps its
name and the clause is dropped from the words the rule-based reader sees: the clause only says
what the thing is for, never what to do with it.
"""

from __future__ import annotations

import re
import threading
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from workbench.domain import ALFRED
from workbench.domain.descriptions import DESCRIPTIONS
from workbench.language import embedding
from workbench.language import lexicon as lx

SURE = 0.45
"""Cosine similarity from which the best match is a confident reading."""
MARGIN = 0.05
"""How far the best match must be ahead of the next type for a confident reading."""
GUESS = 0.25
"""Below this the phrase is not rewritten at all (no guess worth planning with)."""

VAGUE_HEADS = lx.words(
    """something anything thing things object objects item items stuff tool tools device devices
    gadget gadgets utensil utensils implement whatever"""
)
"""Heads that say nothing of what a thing is: the rest of the phrase must."""
_CATEGORY_HEADS = lx.words(
    """vegetable vegetables fruit fruits appliance appliances container containers dish dishes toy
    toys furniture electronic electronics decoration ornament piece kitchenware"""
)
"""Heads that name a kind of thing rather than a type: read by meaning when a clause follows."""
_DETS = lx.words("the a an some any your my this that these those our his her their one")
_DEST_PREPS = lx.words("in into on onto inside to under beside near at by next over atop")
_IMPERATIVES = lx.words(
    """put place bring take set carry move drop leave get grab pick turn open close heat cool warm
    chill wash rinse clean slice cut chop go walk examine look hold"""
)
_HOLDS = lx.words("has have holds hold contains contain carries carry")
"""A relative clause with one of these says what the thing holds."""
_SUBJECTS = lx.words("you you'd you'll youd people we i someone folks")
_MODALS = lx.words("would could can might should will use used usually normally often")
_WHERE = lx.words(
    """is was are sits sitting lies lying located kept stored found see saw left placed standing
    resting sitting laying currently now"""
    + " "
    + "just"
)
"""A relative clause whose first verb is one of these says where the thing is, not what it is."""

_FUNCTION_WORDS = lx.words(
    "and or of with from then it them me please also now first next just off up down out away"
)
_PARTICLES = lx.words("over back up down away out across")
_TOKEN = re.compile(r"[A-Za-z]+(?:'[a-z]+)?|[,.;!?]")


@dataclass(frozen=True)
class Span:
    """A descriptive phrase found in an instruction (character offsets)."""

    start: int
    end: int
    text: str
    head: str
    role: str
    """``object`` (something to act on) or ``place`` (after a destination preposition)."""
    plural: bool = False


@dataclass(frozen=True)
class PhraseReading:
    """What a descriptive phrase means in a scene."""

    span: Span
    candidates: tuple[tuple[str, float], ...] = ()
    """Scene types by similarity, best first (the few best)."""
    sure: bool = False
    named: str = ""
    """The type the vocabulary names for the phrase's head, when it names one."""
    note: str = ""
    """Why the reading is unsure ('' when it is sure)."""

    @property
    def best(self) -> str | None:
        if self.named:
            return self.named
        if self.candidates and self.candidates[0][1] >= GUESS:
            return self.candidates[0][0]
        return None

    def answer(self) -> str:
        """The self-QA answer: "a knife (Knife, 0.71; ButterKnife, 0.64)"."""
        if self.named:
            return f"{_article(self.named)} (named by its head '{self.span.head}')"
        scores = "; ".join(f"{t}, {s:.2f}" for t, s in self.candidates[:3])
        if self.best is None:
            return f"unsure: nothing in this scene fits ({self.note or scores})"
        what = f"{_article(self.best)} ({scores})"
        return what if self.sure else f"unsure, perhaps {what}: {self.note}"


def _article(t: str) -> str:
    name = lx.split_camel(t)
    return f"{'an' if name[:1] in 'aeiou' else 'a'} {name}"


def _tokens(text: str) -> list[tuple[str, int, int]]:
    return [(m.group(0).lower(), m.start(), m.end()) for m in _TOKEN.finditer(text)]


def _is_clause_start(toks: list[tuple[str, int, int]], i: int, vague: bool) -> bool:
    """Whether a purpose or use clause starts at token ``i`` (right after a head).

    After a vague head ("something to write with", "a thing with a handle") an infinitive or a
    "with" phrase describes it; after a head that names a kind of thing only a relative clause
    with its own subject or verb does ("the vegetable you'd make a salad with", "the fruit that
    keeps doctors away", "the utensil for stirring"), since "a pan with a spoon" or "the knife to
    cut the bread" say what goes with what, not what the thing is.
    """
    if i >= len(toks):
        return False
    w = toks[i][0]
    nxt = toks[i + 1][0] if i + 1 < len(toks) else ""
    if w == "to":
        return vague and nxt.isalpha() and nxt not in _DETS and nxt not in _DEST_PREPS
    if w == "with":
        return vague
    if w == "for":
        return vague or nxt.endswith("ing")
    if w in ("that", "which", "who"):
        return nxt not in _WHERE and nxt not in _DETS
    if w in _SUBJECTS:
        return nxt not in _WHERE
    return w in ("used", "meant")


def _says_what_it_holds(toks: list[tuple[str, int, int]], i: int) -> bool:
    """ "the bowl *that has* an apple in it": what an object to be moved carries along, which the
    word reader reads as a container and its load (after a place, "the cup that holds the fork"
    only says which cup, and is a description)."""
    words = [t[0] for t in toks[i : i + 2]]
    return len(words) == 2 and words[0] in ("that", "which") and words[1] in _HOLDS


def _is_location_clause(toks: list[tuple[str, int, int]], i: int) -> bool:
    words = [t[0] for t in toks[i : i + 3]]
    return any(w in _WHERE for w in words[:2])


_DONE_STATES = frozenset(
    w
    for w in lx.HEAT_WORDS | lx.COOL_WORDS | lx.CLEAN_WORDS | lx.SLICE_WORDS
    if w.endswith("ed") and w != "iced"
)
"""Past forms of the state changes ("sliced", "rinsed", "microwaved")."""
_AUXILIARIES = lx.words("have has had just already recently was were been")


def _is_state_clause(toks: list[tuple[str, int, int]], i: int) -> bool:
    """ "the tomato *that you sliced*", "the mug *you have rinsed*": a relative clause whose verb
    is a state change done to the thing says what state it is in (like "the sliced tomato"), not
    what it is, and stays for the rule-based reader."""
    words = [t[0] for t in toks[i : i + 5]]
    if words[:1] and words[0] in ("that", "which"):
        words = words[1:]
    if not words or words[0] not in _SUBJECTS:
        return False
    rest = [w for w in words[1:] if w not in _AUXILIARIES]
    return bool(rest) and rest[0] in _DONE_STATES


def find_phrases(instruction: str, named: frozenset[str] = frozenset()) -> list[Span]:
    """The descriptive phrases of an instruction, in order (no model needed).

    Args:
        named: Words the vocabulary names as things; a head among them is described only when
            a purpose or use clause follows it.
    """
    toks = _tokens(instruction)
    out: list[Span] = []
    i = 0
    while i < len(toks):
        w = toks[i][0]
        vague = w in VAGUE_HEADS
        clause = _is_clause_start(toks, i + 1, vague)
        if not vague and not clause:
            i += 1
            continue
        if not vague and (not w.isalpha() or w in _DETS or w in lx.COMMON_WORDS):
            i += 1
            continue
        if not vague and w not in _CATEGORY_HEADS and w not in named:
            i += 1
            continue
        if not vague and (_is_location_clause(toks, i + 1) or _is_state_clause(toks, i + 1)):
            i += 1
            continue
        start = i
        while start > 0 and toks[start - 1][0].isalpha() and toks[start - 1][0] not in _DETS:
            prev = toks[start - 1][0]
            if prev in _IMPERATIVES or prev in _DEST_PREPS or prev in _FUNCTION_WORDS:
                break
            start -= 1
        if start > 0 and toks[start - 1][0] in _DETS:
            start -= 1
        end = i + 1
        if clause or vague:
            end = _clause_end(toks, i + 1)
        role = "place" if start > 0 and toks[start - 1][0] in _DEST_PREPS else "object"
        if not vague and role == "object" and _says_what_it_holds(toks, i + 1):
            i += 1  # "move the cup that has a spoon in it": the word reader carries the spoon
            continue
        a, b = toks[start][1], toks[end - 1][2]
        out.append(
            Span(
                start=a,
                end=b,
                text=instruction[a:b],
                head=w,
                role=role,
                plural=w.endswith("s") and w not in ("stuff", "glass", "whatever"),
            )
        )
        i = end
    return out


def _clause_end(toks: list[tuple[str, int, int]], i: int) -> int:
    """Where a phrase's modifiers and clause stop (exclusive token index)."""
    j = i
    while j < len(toks):
        w = toks[j][0]
        nxt = toks[j + 1][0] if j + 1 < len(toks) else ""
        if w in ",.;!?" or w == "then":
            break
        if w == "and" and (nxt in _IMPERATIVES or nxt == "then"):
            break
        if w in _PARTICLES and nxt in _DEST_PREPS:  # "over to the desk", "back into the box"
            break
        if w in (*_DEST_PREPS, "like", "while", "from") and (
            nxt in _DETS or nxt in ("it", "there")
        ):
            break
        j += 1
    return max(j, i)


@dataclass
class _DescriptionIndex:
    """Embeddings of the type descriptions, computed once per process."""

    vectors: dict[str, np.ndarray] = field(default_factory=dict)
    lock: threading.Lock = field(default_factory=threading.Lock)

    def of(self, model: embedding.MiniLMEmbedder, types: list[str]) -> np.ndarray:
        with self.lock:
            missing = [t for t in types if t not in self.vectors]
            if missing:
                vecs = model.encode([describe(t) for t in missing])
                self.vectors.update(zip(missing, vecs, strict=True))
            return np.stack([self.vectors[t] for t in types])


_INDEX = _DescriptionIndex()


def warm_up() -> None:
    """Load the model and embed every type's description now (an evaluation worker does this
    as it starts, so that memory reaches its size before the first episode); nothing without
    the model."""
    model = embedding.shared_embedder()
    if model is not None:
        _INDEX.of(model, sorted(DESCRIPTIONS))


def describe(t: str) -> str:
    """The text a type is matched by: its spoken name and its description."""
    src = ALFRED.source_of_sliced(t)
    if src is not None:
        return f"{lx.split_camel(src)} slice: a slice of {DESCRIPTIONS.get(src, '')}"
    return f"{lx.split_camel(t)}: {DESCRIPTIONS.get(t, '')}"


def _query(span: Span) -> str:
    text = re.sub(r"\b(you)'d\b", r"\1 would", span.text, flags=re.IGNORECASE)
    return re.sub(r"\bthat\s+you\b", "you", text, flags=re.IGNORECASE)


def candidates_for(role: str, object_types: tuple[str, ...]) -> list[str]:
    """The scene's types a phrase of ``role`` may mean."""
    whole = [t for t in object_types if not ALFRED.is_sliced_piece(t)]
    if role == "place":
        return [t for t in whole if t in ALFRED.receptacles]
    return [t for t in whole if t in ALFRED.pickupable]


def read_phrase(
    span: Span,
    object_types: tuple[str, ...],
    named: str = "",
    participants: frozenset[str] = frozenset(),
) -> PhraseReading:
    """What one phrase means in a scene with ``object_types``.

    Args:
        named: The type the phrase's head names, when the vocabulary names it.
        participants: Types the phrase's own clause names ("bread" in "something you would cut
            bread with"): the other participants of the clause, never the thing described.
    """
    if named:
        return PhraseReading(span=span, sure=True, named=named)
    types = [t for t in candidates_for(span.role, object_types) if t not in participants]
    if not types:
        return PhraseReading(span=span, note="the scene has nothing of that kind")
    model = embedding.shared_embedder()
    if model is None:
        return PhraseReading(
            span=span,
            note=f"no sentence-embedding model to read it with ({embedding.INSTALL_HINT})",
        )
    q = model.encode([_query(span)])[0]
    scores = _INDEX.of(model, types) @ q
    order = np.argsort(-scores, kind="stable")
    ranked = tuple((types[k], round(float(scores[k]), 3)) for k in order[:4])
    top = ranked[0][1]
    gap = top - (ranked[1][1] if len(ranked) > 1 else 0.0)
    if top < SURE:
        note = f"the best match scores {top:.2f}, below {SURE:.2f}"
    elif gap < MARGIN:
        note = (
            f"{ranked[0][0]} and {ranked[1][0]} fit almost equally ({top:.2f}, {ranked[1][1]:.2f})"
        )
    else:
        note = ""
    return PhraseReading(span=span, candidates=ranked, sure=not note, note=note)


@dataclass(frozen=True)
class MeaningReading:
    """An instruction with its descriptive phrases read and replaced by the names they mean."""

    instruction: str
    text: str
    """The instruction with each phrase read replaced by its type's name."""
    phrases: tuple[PhraseReading, ...] = ()

    @property
    def sure(self) -> bool:
        return all(p.sure for p in self.phrases)

    def doubts(self) -> list[str]:
        """One line per unsure phrase: "'the blue thing' read as Vase, unsure"."""
        out = []
        for p in self.phrases:
            if p.sure:
                continue
            if p.best:
                out.append(f"'{p.span.text}' read as {p.best}, unsure ({p.note})")
            else:
                out.append(f"'{p.span.text}' not understood ({p.note})")
        return out


def _plural(name: str) -> str:
    if name.endswith("fe"):
        return name[:-2] + "ves"
    if re.search(r"(s|x|ch|sh)$", name):
        return name + "es"
    return name + "s"


def _named_head(span: Span, grounder_name: object, object_types: tuple[str, ...]) -> str:
    """The type the phrase's words before its clause name (``""`` for a vague head)."""
    if span.head in VAGUE_HEADS or span.head in _CATEGORY_HEADS:
        return ""  # "the round red fruit you'd put in a salad" is read by meaning, not as "fruit"
    if not callable(grounder_name):
        return ""
    head_text = span.text[: span.text.lower().rfind(span.head) + len(span.head)]
    t = grounder_name(head_text)
    return t if isinstance(t, str) and t in object_types else ""


def _participants(span: Span, g: object) -> frozenset[str]:
    """The types named inside the phrase's clause (after its head)."""
    from workbench.language.mentions import find_mentions, tokenize

    after = span.text.lower()
    k = after.find(span.head)
    clause = tokenize(after[k + len(span.head) :]) if k >= 0 else []
    if not clause:
        return frozenset()
    out = set()
    for m in find_mentions(clause, g):
        said = " ".join(clause[m.start : m.end])
        before = clause[m.start - 1] if m.start > 0 else ""
        if m.start == 0 or before in _SUBJECTS or before in _MODALS or before == "to":
            continue  # in a verb's place: "people ladle soup", "to brush"
        # "cut bread with": the bread is cut, not what cuts; "hit baseballs with" names the ball,
        # which is not the bat even though "baseball" alone may name the bat
        if said.rstrip("s") == lx.split_camel(m.type).rstrip("s"):
            out.add(m.type)
    return frozenset(out)


@lru_cache(maxsize=256)
def read_meaning(instruction: str, object_types: tuple[str, ...]) -> MeaningReading:
    """Find and read the descriptive phrases of ``instruction`` against the scene's types
    (cached: the reasoner reads one instruction several times in an episode)."""
    from workbench.language.mentions import Grounder

    g = Grounder.of(tuple(object_types))
    spans = find_phrases(instruction, named=g.words)
    if not spans:
        return MeaningReading(instruction, instruction)
    readings = []
    for sp in spans:
        named = _named_head(sp, g.name, object_types)
        readings.append(read_phrase(sp, object_types, named, _participants(sp, g)))
    text = instruction
    for r in sorted(readings, key=lambda r: -r.span.start):
        best = r.best
        if best is None:
            continue
        name = lx.split_camel(best)
        count = re.match(r"(two|both|three|a pair of|a couple of)\b", r.span.text.lower())
        if r.span.plural or count:
            name = _plural(name)
        lead = f"{count.group(1)} " if count else "the "
        text = f"{text[: r.span.start]}{lead}{name}{text[r.span.end :]}"
    return MeaningReading(instruction, text, tuple(readings))
