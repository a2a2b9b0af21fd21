"""Reading words: tokens, typo repair, and mentions of objects grounded to the scene's types.

A *mention* is a span of the instruction that names a thing ("the coffee maker", "two bars of
soap"), with the type it grounds to and the grammatical cues around it: the preposition that
governs it ("from the fridge" is a source, "on the table" a destination, "by the lamp" a
landmark), whether it is plural or counted ("two", "both"), and whether it is described as a
slice. :mod:`workbench.language.interpret` assigns roles from these.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache

from workbench.language import affordances as af
from workbench.language import lexicon as lx

SLICE_NOUNS = af.words("slice piece chunk wedge half bit segment portion quarter section")
SLICE_ADJ = af.words("sliced cut chopped diced halved quartered slice")
QUANTITY_NOUNS = af.words(
    "bar set box head roll bottle pair couple loaf bunch stack pile pack packet can jar"
)
NUMBER_WORDS = {
    "one": 1,
    "single": 1,
    "two": 2,
    "2": 2,
    "both": 2,
    "pair": 2,
    "couple": 2,
    "three": 3,
    "3": 3,
    "several": 2,
    "multiple": 2,
}
COLOURS = lx.words("""yellow blue red green black white grey gray brown pink purple orange gold golden silver
    clear dark beige tan teal violet cream""")
ADJECTIVES = COLOURS | lx.words("""small large big little tall short long round square empty full dirty new old wooden
    metal plastic glass ceramic paper cardboard open closed wet dry fresh whole entire other
    same different nearest closest far left right bottom top upper lower middle front back
    second first third last another single blank used empty striped spotted shiny tiny huge
    light""")
VERBS = (
    lx.TAKE_VERBS
    | lx.PUT_VERBS
    | lx.words(
        """turn switch slice cut chop dice heat warm cook microwave chill cool refrigerate freeze wash
    rinse clean scrub examine inspect look study view observe check read use"""
    )
)
_ROLE_STOP = af.words("and or then while after before but so is are it them")


_IRREGULAR = {"cds": "cd", "dvds": "dvd", "knifes": "knife", "tvs": "tv", "mice": "mouse"}


def singular(word: str) -> str:
    """A plain English singular (``knives`` → ``knife``, ``boxes`` → ``box``)."""
    w = word
    if w in _IRREGULAR:
        return _IRREGULAR[w]
    if len(w) <= 3 or w in lx.NATURALLY_PLURAL or w.endswith("ss") or w.endswith("us"):
        return w
    if w.endswith("ives") and len(w) > 5:
        return w[:-3] + "fe"
    if w.endswith("ves"):
        return w[:-3] + "f"
    if w.endswith("ies") and len(w) > 4:
        return w[:-3] + "y"
    if w.endswith("oes"):
        return w[:-2]
    if w.endswith("ses") and not w.endswith("sses"):
        return w[:-1]
    if re.search(r"(s|x|z|ch|sh)es$", w):
        return w[:-2]
    if w.endswith("s") and not w.endswith("'s"):
        return w[:-1]
    return w


def tokenize(text: str) -> list[str]:
    """Lower-case words and ``,`` clause marks; possessives and hyphens removed."""
    t = text.lower().replace("\u2019", "'").replace("`", "'")
    t = re.sub(r"([a-z0-9])'s\b", r"\1", t)
    t = re.sub(r"[-/_]", " ", t)
    t = re.sub(r"[.,;:!?()\[\]]+", " , ", t)
    t = re.sub(r"[^a-z0-9, ]", " ", t)
    return t.split()


def edit_distance(a: str, b: str, limit: int = 3) -> int:
    """Optimal-string-alignment distance (adjacent transpositions count one)."""
    if abs(len(a) - len(b)) > limit:
        return limit + 1
    prev2: list[int] = []
    prev = list(range(len(b) + 1))
    for i, ca in enumerate(a, 1):
        cur = [i] + [0] * len(b)
        for j, cb in enumerate(b, 1):
            cost = 0 if ca == cb else 1
            cur[j] = min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost)
            if i > 1 and j > 1 and ca == b[j - 2] and a[i - 2] == cb:
                cur[j] = min(cur[j], prev2[j - 2] + 1)
        prev2, prev = prev, cur
    return prev[-1]


@dataclass(frozen=True)
class Mention:
    """A thing named in the text, grounded to one of the scene's types."""

    phrase: str
    """The words as read (after typo repair)."""
    type: str
    """The grounded type (a sliced piece is reported as its whole type with ``sliced``)."""
    candidates: tuple[str, ...]
    """Every type the words could mean, preferred first."""
    start: int
    end: int
    """Token span ``[start, end)``."""
    prep: str | None = None
    """Governing relation: ``in``/``on``/``at``/``to`` (destination-like), ``from`` (source),
    ``near``/``under`` (landmark), ``with`` (accompaniment), ``of`` (part of the previous
    mention), ``using``; ``None`` for a bare object."""
    prep_word: str = ""
    """The preposition as written (``into`` is directional, ``in`` is not)."""
    plural: bool = False
    count: int | None = None
    sliced: bool = False
    of_index: int | None = None
    """For ``of``: the index of the mention this one qualifies ("the drawer *of the desk*")."""
    modifiers: tuple[str, ...] = ()
    """Words before it in its noun phrase ("small black" in "the small black table")."""
    corrected: str = ""
    """The original spelling when a typo was repaired."""

    @property
    def is_pickupable(self) -> bool:
        """A type the robot can carry (an unknown scene type counts unless it is a place)."""
        if self.type in af.PICKUPABLE:
            return True
        return (
            self.type not in af.ALFRED_TYPES
            and self.type not in af.PLACE_TYPES
            and self.type not in af.NOT_PICKUPABLE
        )


_COVERED = frozenset(t for cands in lx.SYNONYMS.values() for t in cands)


class Grounder:
    """Maps words to the scene's types: the first candidate present wins, else the best guess."""

    def __init__(self, object_types: list[str] | tuple[str, ...]):
        self.types: tuple[str, ...] = tuple(t for t in object_types if t)
        self._lower = {t.lower(): t for t in self.types}
        self.lexicon: dict[str, tuple[str, ...]] = dict(lx.SYNONYMS)
        heads: dict[str, list[str]] = {}
        for t in self.types:
            phrase = lx.split_camel(t)
            for key in sorted({phrase, t.lower()}):
                cands = self.lexicon.get(key, ())
                if t not in cands:
                    # a scene's own name wins, unless everyday usage already says what it is
                    self.lexicon[key] = (*cands, t) if key in lx.SYNONYMS else (t, *cands)
            words = phrase.split()
            covered = t in _COVERED or t.endswith("Sliced")
            if len(words) > 1 and not covered and words[-1] not in _known_words():
                heads.setdefault(words[-1], []).append(t)
        for head, ts in heads.items():
            # "the cup" may be the scene's GreenCup when it has no plain cup
            known = self.lexicon.get(head, ())
            self.lexicon[head] = known + tuple(t for t in sorted(ts) if t not in known)
        self.max_words = max(len(k.split()) for k in self.lexicon)
        self.words = frozenset(w for k in self.lexicon for w in k.split())

    @staticmethod
    @lru_cache(maxsize=32)
    def of(object_types: tuple[str, ...]) -> Grounder:
        """A shared grounder for a vocabulary (building one indexes every synonym)."""
        return Grounder(object_types)

    def ground(self, candidates: tuple[str, ...]) -> str:
        for c in candidates:
            if c in self.types:
                return c
        for c in candidates:
            if c.lower() in self._lower:
                return self._lower[c.lower()]
        return candidates[0]

    def has(self, t: str) -> bool:
        """Whether the scene's vocabulary has the type ``t``."""
        return t in self.types or t.lower() in self._lower

    def best(self, *preferred: str) -> str:
        """The first of ``preferred`` the scene has (or the first, as the best guess)."""
        return self.ground(tuple(preferred))

    def name(self, text: str) -> str | None:
        """A type for a free phrase (``"fridge"``, ``"AppleSliced"``), or ``None``."""
        raw = text.strip()
        if raw.lower() in self._lower:
            return self._lower[raw.lower()]
        if re.fullmatch(r"[A-Z][A-Za-z]+", raw) and raw.endswith("Sliced"):
            return raw
        toks = [singular(w) for w in tokenize(raw)]
        key = " ".join(toks)
        if key in self.lexicon:
            return self.ground(self.lexicon[key])
        ms = find_mentions(toks, self)
        return ms[-1].type if ms else None


@lru_cache(maxsize=64)
def _known_words() -> frozenset[str]:
    known = set(lx.COMMON_WORDS) | set(VERBS) | set(lx.DETERMINERS) | set(ADJECTIVES)
    for group in (
        lx.HEAT_WORDS,
        lx.COOL_WORDS,
        lx.CLEAN_WORDS,
        lx.SLICE_WORDS,
        lx.EXAMINE_WORDS,
        lx.TWO_WORDS,
    ):
        known |= group
    for p in lx.PREPOSITIONS:
        known |= set(p.split())
    known |= set(NUMBER_WORDS) | QUANTITY_NOUNS | SLICE_NOUNS | lx.LOCATIVE_NOUNS
    known |= set(
        lx.words("""lit lamp light holding hand hands while also please just will would should can could
        into some all any each every which who what where how up out off away down over around
        robot you me we us him her then than too very really now let lets go going get make""")
    )
    return frozenset(known)


def repair(tokens: list[str], grounder: Grounder) -> tuple[list[str], dict[int, str]]:
    """Fix typos of object words and a few key words by edit distance; returns tokens and
    ``{index: original}`` for every repaired word."""
    known = _known_words() | grounder.words
    nouns = {k for k in grounder.lexicon if " " not in k and len(k) >= 4 and k.isalpha()}
    extra = {
        "place",
        "table",
        "with",
        "into",
        "inside",
        "slice",
        "heated",
        "chilled",
        "cleaned",
        "rinsed",
        "washed",
        "cooked",
    }
    targets: dict[str, int] = {w: 1 for w in grounder.words if len(w) >= 4 and w.isalpha()}
    targets.update({w: 0 for w in nouns | extra})
    targets.update({w + "s": 0 for w in nouns})
    out = list(tokens)
    fixed: dict[int, str] = {}
    for i, w in enumerate(tokens):
        if w == "," or len(w) < 4 or not w.isalpha() or w in known or singular(w) in known:
            continue
        limit = 2 if len(w) >= 8 else 1
        best: tuple[int, int, int, str] | None = None
        for t, rank in sorted(targets.items()):
            if t[0] != w[0] and not (len(w) > 1 and t[:2] == w[1] + w[0]):
                continue
            d = edit_distance(w, t, limit)
            if d <= limit:
                prefix = len(_common_prefix(w, t))
                key = (d, rank, -prefix, t)
                if best is None or key < best:
                    best = key
        if best is not None:
            out[i] = best[3]
            fixed[i] = w
    return out, fixed


def _common_prefix(a: str, b: str) -> str:
    n = 0
    while n < min(len(a), len(b)) and a[n] == b[n]:
        n += 1
    return a[:n]


_PREP_KEYS = sorted(lx.PREPOSITIONS, key=lambda p: -len(p.split()))


def _prep_ending_at(tokens: list[str], j: int) -> tuple[str, int] | None:
    for p in _PREP_KEYS:
        words = p.split()
        k = len(words)
        if j - k + 1 >= 0 and tokens[j - k + 1 : j + 1] == words:
            return p, k
    return None


def find_mentions(
    tokens: list[str], grounder: Grounder, fixed: dict[int, str] | None = None
) -> list[Mention]:
    """Greedy longest-match spans of object words, with their governing relations."""
    fixed = fixed or {}
    spans: list[tuple[int, int, str, tuple[str, ...], bool]] = []
    i = 0
    n = len(tokens)
    while i < n:
        hit = None
        for k in range(min(grounder.max_words, n - i), 0, -1):
            words = tokens[i : i + k]
            if "," in words or (words[-1] == "light" and i + k < n and tokens[i + k] in COLOURS):
                continue  # "light blue" is a shade, not a lamp
            for variant in _variants(words):
                if variant in grounder.lexicon:
                    hit = (k, variant)
                    break
            if hit:
                break
        if hit is None:
            i += 1
            continue
        k, key = hit
        words = tokens[i : i + k]
        head = words[0] if len(words) > 2 and words[1] == "of" else words[-1]
        plural = head != singular(head) and head not in lx.NATURALLY_PLURAL
        spans.append((i, i + k, " ".join(words), grounder.lexicon[key], plural))
        i += k
    # merge adjacent spans into one compound noun: the last word is the head
    merged: list[tuple[int, int, str, tuple[str, ...], bool]] = []
    for sp in spans:
        if merged and merged[-1][1] == sp[0]:
            prev = merged.pop()
            # the last word is the head, unless the first narrows it ("hand soap bottle")
            cands = (
                (prev[3][0],) + tuple(c for c in sp[3] if c != prev[3][0])
                if prev[3][0] in sp[3]
                else sp[3]
            )
            sp = (prev[0], sp[1], prev[2] + " " + sp[2], cands, sp[4])
        merged.append(sp)
    mentions: list[Mention] = []
    for start, end, phrase, cands, plural in merged:
        sliced = False
        ctx = _context(tokens, start, mentions)
        cands = _by_modifiers(cands, ctx.modifiers or [], phrase)
        cands = _by_part(cands, tokens, end, grounder)
        t = grounder.ground(cands)
        if t.endswith("Sliced") and len(t) > 6:
            t, sliced = t[: -len("Sliced")], True
        sliced = sliced or ctx.sliced or (end < n and singular(tokens[end]) in SLICE_NOUNS)
        corrected = " ".join(fixed[j] for j in range(start, end) if j in fixed)
        mentions.append(
            Mention(
                phrase=phrase,
                type=t,
                candidates=tuple(cands),
                start=start,
                end=end,
                prep=ctx.role,
                prep_word=ctx.word,
                plural=plural,
                count=ctx.count,
                sliced=sliced,
                of_index=ctx.of_index,
                modifiers=tuple(reversed(ctx.modifiers or [])),
                corrected=corrected,
            )
        )
    return mentions


_TABLE_KINDS = (
    (
        af.words("small little side end night bedside corner short tiny"),
        ("SideTable", "DiningTable", "CoffeeTable"),
    ),
    (
        af.words("coffee center centre low living glass"),
        ("CoffeeTable", "SideTable", "DiningTable"),
    ),
    (
        af.words("kitchen dining round big large long dinner"),
        ("DiningTable", "SideTable", "CoffeeTable"),
    ),
)


_SPOON_KINDS = ((af.words("large big huge giant long serving soup"), ("Ladle", "Spoon")),)
"""A large spoon is a ladle."""


def _by_modifiers(cands: tuple[str, ...], modifiers: list[str], phrase: str) -> tuple[str, ...]:
    """Re-rank a generic "table" by the words before it ("small table" is a side table), and a
    "spoon" ("a large spoon" is a ladle)."""
    head = phrase.split()[-1]
    if len(phrase.split()) > 1 or head not in ("table", "tables", "spoon", "spoons"):
        return cands
    spoon = head.startswith("spoon")
    for words, order in _SPOON_KINDS if spoon else _TABLE_KINDS:
        if words & set(modifiers):
            # a spoon's kinds are other types (a ladle), a table's are among its candidates
            first = order if spoon else tuple(t for t in order if t in cands)
            return first + tuple(t for t in cands if t not in order)
    return cands


def _by_part(
    cands: tuple[str, ...], tokens: list[str], end: int, grounder: Grounder
) -> tuple[str, ...]:
    """ "a bottle *with a pump*" is a pump bottle: a name that could mean several types, followed
    by "with" and a word that makes a compound name with it, means the compound's type (when that
    is one of its readings; "a box with tissues" stays a box that holds something)."""
    if len(cands) < 2 or end >= len(tokens) or tokens[end] != "with":
        return cands
    j = end + 1
    while (
        j < len(tokens) and j <= end + 3 and (tokens[j] in lx.DETERMINERS or tokens[j] in COLOURS)
    ):
        j += 1
    if j >= len(tokens):
        return cands
    head = singular(tokens[end - 1])
    compound = grounder.lexicon.get(f"{singular(tokens[j])} {head}", ())
    if not compound or compound[0] not in cands:
        return cands
    return (compound[0], *(c for c in cands if c != compound[0]))


def _variants(words: list[str]) -> list[str]:
    out = [" ".join(words)]
    sing = [singular(w) for w in words]
    out.append(" ".join(sing))
    if len(words) > 1:
        out.append(" ".join([*words[:-1], sing[-1]]))
        out.append(" ".join([sing[0], *words[1:]]))
    return out


@dataclass
class _Ctx:
    role: str | None = None
    word: str = ""
    count: int | None = None
    sliced: bool = False
    of_index: int | None = None
    modifiers: list[str] | None = None


def _context(tokens: list[str], start: int, previous: list[Mention]) -> _Ctx:
    """Scan left from a mention for its governing relation, count, slice words and modifiers."""
    ends = {m.end: idx for idx, m in enumerate(previous)}
    ctx = _Ctx(modifiers=[])
    mods = ctx.modifiers
    assert mods is not None
    j = start - 1
    while j >= 0:
        w = tokens[j]
        if w == "," or w in _ROLE_STOP or (j + 1 in ends and j + 1 != start):
            return ctx
        if (
            w in ("on", "off")
            and j > 0
            and tokens[j - 1] in ("turn", "switch", "turning", "switching", "flip")
        ):
            return ctx
        hit = _prep_ending_at(tokens, j)
        if hit:
            phrase, _k = hit
            if phrase != "of":
                ctx.role, ctx.word = lx.PREPOSITIONS[phrase], phrase
                return ctx
            prev = tokens[j - 1] if j > 0 else ""
            if singular(prev) in SLICE_NOUNS:
                ctx.sliced = True
            elif prev in ("left", "right", "front"):
                ctx.role, ctx.word = "near", prev + " of"
                return ctx
            elif singular(prev) in QUANTITY_NOUNS or prev in ("pair", "couple"):
                if prev in ("pair", "couple"):
                    ctx.count = 2
            elif singular(prev) not in lx.LOCATIVE_NOUNS:
                ctx.role, ctx.word = "of", "of"
                ctx.of_index = ends.get(j)
                return ctx
            j -= 2
            continue
        if w in NUMBER_WORDS:
            ctx.count = ctx.count or NUMBER_WORDS[w]
        elif w in SLICE_ADJ or singular(w) in SLICE_NOUNS:
            ctx.sliced = True
        elif w in VERBS and w not in ADJECTIVES and w not in lx.DETERMINERS:
            return ctx
        elif w not in lx.DETERMINERS:
            mods.append(w)
        j -= 1
    return ctx
