"""The words of tabletop instructions: colours, kinds, verbs, prepositions, clauses, stack order.

The lexical half of :mod:`workbench.language.tabletop_language`: normalising the text,
finding object mentions ("the red and blue blocks", "all cups", "their corresponding boxes",
"the red one"), cutting an instruction into clauses at sequence words and at "and"/"," before a
new verb or a new object-destination pair, and reading a stacking order ("in reverse colour
order", "with the yellow one at the bottom", "from green to red", "in that order").
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

COLOUR_ORDER: tuple[str, ...] = ("Red", "Blue", "Green", "Yellow")
"""The colours objects are named by, in the order a scene's rules use when they state none (a
stack in colour order has the first at the bottom)."""
COLOUR_WORDS = {c.lower(): c for c in COLOUR_ORDER}
OTHER_COLOURS = frozenset(
    [
        "purple",
        "violet",
        "orange",
        "pink",
        "black",
        "white",
        "brown",
        "grey",
        "gray",
        "gold",
        "silver",
        "cyan",
        "magenta",
    ]
)
"""Colours no block, cup or box of the scene has: "the purple block" names nothing."""
KIND_WORDS = {
    "block": "Block",
    "blocks": "Block",
    "cube": "Block",
    "cubes": "Block",
    "brick": "Block",
    "bricks": "Block",
    "cup": "Cup",
    "cups": "Cup",
    "mug": "Cup",
    "mugs": "Cup",
    "box": "Box",
    "boxes": "Box",
    "bin": "Box",
    "bins": "Box",
    "container": "Box",
    "containers": "Box",
    "lid": "Box",
    "lids": "Box",
    "ball": "Ball",
    "balls": "Ball",
    "sphere": "Ball",
    "plate": "Plate",
    "dish": "Plate",
    "drawer": "Drawer",
    "drawers": "Drawer",
    "table": "Table",
    "tabletop": "Table",
    "one": "",
    "ones": "",
}
_PLURAL = {
    "blocks",
    "cubes",
    "bricks",
    "cups",
    "mugs",
    "boxes",
    "bins",
    "containers",
    "lids",
    "ones",
    "drawers",
}
VERBS: dict[str, str] = {}
for _v, _words in {
    "place": "put puts place move set drop arrange sort return store pack transfer bring insert "
    "tidy organize organise stow relocate deposit load fill go goes clear",
    "stack": "stack pile nest tower build make",
    "none": "leave leaving keep",
    "open": "open uncover",
    "close": "close shut cover",
    "push": "push slide shove nudge",
    "pickup": "pick grab take lift hold grasp fetch get",
}.items():
    for _w in _words.split():
        VERBS[_w] = _v
_PREPS = (
    "on top of",
    "next to",
    "up against",
    "up to",
    "into",
    "inside",
    "onto",
    "in",
    "on",
    "to",
    "towards",
    "toward",
    "against",
    "beside",
    "over",
    "atop",
)
_CORRESPONDING = re.compile(
    r"\b(?:(?:their|its|the|his)\s+)?(?:own\s+|corresponding\s+|matching\s+|respective\s+|"
    r"same[- ]colou?red\s+|like[- ]colou?red\s+)(box|boxes|cups?|blocks?)\b"
    r"|\b(?:their|its)\s+(box|boxes)\b"
    r"|\b(box|boxes|cups?)\s+(?:of|with|in)\s+(?:the\s+|their\s+)?(?:same|matching)\s+colou?rs?\b"
    r"|\b(box|boxes|cups?)\s+(?:that|which)\s+match(?:es)?(?:\s+(?:its|their)\s+colou?rs?)?\b"
    r"|\b(box|boxes)\s+of\s+(?:its|their)\s+(?:own\s+)?colou?rs?\b"
)
_SPLIT = re.compile(
    r"\s*(?:[.;:!?]+\s+|[.;:!?]+$|,?\s*\b(?:and\s+then|then|after\s+that|afterwards|after\s+which|"
    r"finally|lastly|next|once\s+done|when\s+done|when\s+that\s+is\s+done|subsequently)\b,?\s*)",
    re.I,
)


@dataclass
class Mention:
    types: list[str]
    kind: str
    plural: bool
    start: int
    end: int
    corresponding: bool = False
    listed: list[str] = field(default_factory=list)
    """Colours in the order written."""


def normalise(text: str) -> str:
    t = text.lower().replace("colour", "color").replace("’", "'")
    t = re.sub(r"\bplease\b|\bcarefully\b|\bthen\s+also\b", " ", t)
    t = re.sub(r"[()\"]", " ", t)
    t = re.sub(r"\bpick\s+(\w+(?:\s+\w+){0,3}?)\s+up\b", r"pick up \1", t)
    t = re.sub(r"\s+", " ", t).strip()
    cw = "|".join(COLOUR_WORDS)
    # Colour lists ("red, green and blue") become one token, so "," and "and" can split clauses.
    return re.sub(
        rf"\b(?:{cw})(?:\s*,\s*(?:and\s+|or\s+)?(?:{cw})|\s+(?:and|or)\s+(?:{cw}))+\b",
        lambda m: "+".join(re.findall(cw, m.group(0))),
        t,
    )


def _types_of(colours: list[str], kind: str, plural: bool, vocab: set[str]) -> list[str]:
    if kind in ("Ball", "Plate", "Drawer", "Table"):
        return [kind] if kind in vocab else []
    if colours:
        return [f"{c}{kind}" for c in colours if f"{c}{kind}" in vocab]
    return [f"{c}{kind}" for c in COLOUR_ORDER if f"{c}{kind}" in vocab] if plural else []


def mentions(text: str, vocab: set[str], last_kind: str = "") -> list[Mention]:
    """Object mentions in a normalised clause, in order."""
    out: list[Mention] = []
    words = list(re.finditer(r"[a-z]+(?:\+[a-z]+)*", text))
    colours: list[str] = []
    c_start = -1
    quant = False
    foreign = False
    for i, m in enumerate(words):
        w = m.group(0)
        if w in OTHER_COLOURS:
            foreign = True
            continue
        if "+" in w or w in COLOUR_WORDS:
            if not colours:
                c_start = m.start()
            colours.extend(COLOUR_WORDS[x] for x in w.split("+") if x in COLOUR_WORDS)
            continue
        if w in ("each", "every", "all"):
            quant = True
            continue
        if w in KIND_WORDS:
            kind = KIND_WORDS[w] or last_kind
            if not kind:
                colours = []
                quant = False
                continue
            plural = w in _PLURAL or len(colours) > 1 or (quant and not colours)
            quant = False
            types = _types_of(colours, kind, plural, vocab)
            if foreign and not colours and kind in ("Block", "Cup", "Box"):
                types = []  # "the orange cups": none of the cups
            foreign = False
            start = c_start if colours else m.start()
            out.append(Mention(types, kind, plural, start, m.end(), listed=list(colours)))
            last_kind = kind
            colours = []
            continue
        if w not in ("the", "a", "an"):
            foreign = False
        if colours and w not in ("the", "a", "an", "one", "ones", "each", "both"):
            kind = last_kind
            if kind:
                types = _types_of(colours, kind, len(colours) > 1, vocab)
                out.append(
                    Mention(types, kind, len(colours) > 1, c_start, m.start(), listed=colours)
                )
            colours = []
        _ = i
    if colours and last_kind:
        types = _types_of(colours, last_kind, len(colours) > 1, vocab)
        out.append(Mention(types, last_kind, len(colours) > 1, c_start, len(text), listed=colours))
    for m in _CORRESPONDING.finditer(text):
        word = next(g for g in m.groups() if g)
        kind = KIND_WORDS.get(word, "Box")
        out = [x for x in out if not (x.start >= m.start() and x.end <= m.end())]
        out.append(Mention([], kind, True, m.start(), m.end(), corresponding=True))
    out.sort(key=lambda x: x.start)
    return out


def split_clauses(text: str) -> list[str]:
    parts = [p.strip(" ,") for p in _SPLIT.split(text) if p and p.strip(" ,")]
    out: list[str] = []
    for part in parts:
        out.extend(_split_and(part))
    return [p for p in out if p]


VERB_RE = re.compile(r"\b(" + "|".join(sorted(VERBS, key=len, reverse=True)) + r")\b")
PREP_RE = re.compile(r"\b(" + "|".join(p.replace(" ", r"\s+") for p in _PREPS) + r")\b")


def mask_order_phrases(text: str) -> str:
    """The clause with order phrases blanked out, so that only destination prepositions remain
    ("in reverse colour order", "from yellow to red", "at the bottom", "on top")."""
    cw = "|".join(COLOUR_WORDS)
    masked = re.sub(
        rf"\bfrom\s+(?:the\s+)?({cw})\b(.*?)\bto\b", lambda m: "#" * len(m.group(0)), text
    )
    return re.sub(
        r"\b(?:in|into)\s+(?:the\s+|that\s+|this\s+)?(?:reverse\w*\s+)?(?:color\s+)?order\b"
        r"|\bin\s+reverse\b|\bon\s+top\b(?!\s+of)"
        r"|\b(?:at|on|as)\s+the\s+(?:bottom|base|top)\b",
        lambda m: "#" * len(m.group(0)),
        masked,
    )


def _split_and(part: str) -> list[str]:
    """Split on "and" or "," before a new verb, or between two object-destination pairs.

    A piece with neither ("the red block") joins the pair that follows it when the one before
    is already complete ("on the plate and the red block and the green block in the drawer").
    """
    pieces = [p.strip(" ,") for p in re.split(r",?\s+\band\b\s+|,\s+", part)]
    pieces = [p for p in pieces if p]
    verb_re = re.compile(r"(?:also\s+|then\s+)?(" + "|".join(VERBS) + r")\b")
    glue = re.compile(
        r"(?:except|but\s+not|apart\s+from|other\s+than|save|with|so\s+that|from|since|because"
        r"|in\s+(?:that|this|the\s+same|reverse\w*|the\s+reverse\w*)?\s*(?:color\s+)?order"
        r"|in\s+reverse|bottom\s+to\s+top|top\s+to\s+bottom)\b"
    )
    out: list[str] = []
    carry = ""
    for i, piece in enumerate(pieces):
        if carry:
            piece, carry = f"{carry} and {piece}", ""
        starts_verb = bool(verb_re.match(piece))
        has_prep = bool(PREP_RE.search(mask_order_phrases(piece)))
        prev_prep = bool(out) and bool(PREP_RE.search(mask_order_phrases(out[-1])))
        if not out or starts_verb:
            out.append(piece)
        elif glue.match(piece):
            out[-1] = f"{out[-1]}, {piece}"
        elif has_prep and prev_prep:
            out.append(piece)
        elif (
            not has_prep
            and prev_prep
            and i + 1 < len(pieces)
            and not verb_re.match(pieces[i + 1])
            and bool(PREP_RE.search(mask_order_phrases(pieces[i + 1])))
        ):
            carry = piece
        else:
            out[-1] = f"{out[-1]} and {piece}"
    if carry:
        out[-1] = f"{out[-1]} and {carry}"
    return out


def verb_of(clause: str) -> str | None:
    m = VERB_RE.search(clause)
    if not m:
        return None
    word = m.group(1)
    if word in ("take", "get", "fetch", "bring") and PREP_RE.search(clause[m.end() :]):
        return "place"
    if word in ("lift",) and re.search(r"\blift\s+(?:up\s+)?the\s+lids?\b", clause):
        return "open"
    if word in ("build", "make") and not re.search(r"\b(tower|towers|stack|stacks|pile)\b", clause):
        return "place" if word == "build" else None
    if word == "clear" and not PREP_RE.search(clause):
        return None
    return VERBS[word]


def colour_order(rules: str) -> tuple[str, ...]:
    """The colour order a scene's rules state ("The colour order is red, blue, green, yellow."),
    each colour once; :data:`COLOUR_ORDER` when they state none. Colours the rules leave out
    follow in the default order."""
    m = re.search(r"\bcolou?r order is ([a-z ,]+)", rules.lower())
    named = (
        [COLOUR_WORDS[w] for w in re.findall(r"[a-z]+", m.group(1)) if w in COLOUR_WORDS]
        if m
        else []
    )
    named = list(dict.fromkeys(named))
    return tuple(named + [c for c in COLOUR_ORDER if c not in named]) if named else COLOUR_ORDER


def stack_order(
    objs: list[str], clause: str, listed: list[str], order: tuple[str, ...] = COLOUR_ORDER
) -> list[str]:
    """Bottom to top; ``order`` is the scene's colour order."""
    by_colour = {o: next((c for c in order if o.startswith(c)), "") for o in objs}

    def canon(items: list[str], reverse: bool = False) -> list[str]:
        return sorted(
            items,
            key=lambda o: order.index(by_colour[o]) if by_colour[o] else 9,
            reverse=reverse,
        )

    reverse = bool(re.search(r"\b(reverse|reversed|backwards|inverse|opposite)\b", clause))
    colour_order = bool(
        re.search(r"\b(color|rainbow)\s+order\b|\border\s+of\s+color\b|\bby\s+color\b", clause)
    )
    cw = "|".join(COLOUR_WORDS)
    m_from = re.search(rf"\bfrom\s+(?:the\s+)?({cw})\b.*?\bto\s+(?:the\s+)?({cw})\b", clause)
    m_bottom = re.search(
        rf"\b(?:with\s+)?(?:the\s+)?({cw})(?:\s+\w+){{0,3}}?\s+(?:at|on|as)\s+the\s+(bottom|base|top)\b"
        rf"|\b(bottom|base|top)\s+(?:is|being|should\s+be)\s+(?:the\s+)?({cw})\b"
        rf"|\bstarting\s+with\s+(?:the\s+)?({cw})\b"
        rf"|\b({cw})(?:\s+\w+)?\s+(?:on\s+top|first)\b",
        clause,
    )
    if m_from:
        lo, hi = COLOUR_WORDS[m_from.group(1)], COLOUR_WORDS[m_from.group(2)]
        first = [o for o in objs if by_colour[o] == lo]
        last = [o for o in objs if by_colour[o] == hi]
        mid = [o for o in objs if o not in first + last]
        ia, ib = order.index(lo), order.index(hi)
        return first + canon(mid, reverse=ia > ib) + last
    m_pair = re.search(
        rf"\b({cw})(?:\s+\w+){{0,3}}?\s+(?:at|on|as)\s+the\s+(?:bottom|base)\b.*?\b({cw})(?:\s+\w+){{0,3}}?\s+(?:on\s+top|at\s+the\s+top)\b",
        clause,
    )
    if m_pair:
        lo, hi = COLOUR_WORDS[m_pair.group(1)], COLOUR_WORDS[m_pair.group(2)]
        first = [o for o in objs if by_colour[o] == lo]
        last = [o for o in objs if by_colour[o] == hi]
        return first + canon([o for o in objs if o not in first + last], reverse=reverse) + last
    if m_bottom:
        g = [x for x in m_bottom.groups() if x]
        colour = next(COLOUR_WORDS[x] for x in g if x in COLOUR_WORDS)
        where = next((x for x in g if x in ("bottom", "base", "top")), "")
        if not where:
            where = "top" if re.search(r"on\s+top", m_bottom.group(0)) else "bottom"
        pick = [o for o in objs if by_colour[o] == colour]
        rest = canon([o for o in objs if o not in pick], reverse=reverse)
        if not colour_order and not reverse and listed:
            rest = [o for c in listed for o in rest if by_colour[o] == c] + [
                o for o in rest if by_colour[o] not in listed
            ]
        return rest + pick if where == "top" else pick + rest
    if colour_order or reverse:
        return canon(objs, reverse=reverse)
    if listed and len(listed) > 1:
        order = [o for c in listed for o in objs if by_colour[o] == c]
        order += [o for o in objs if o not in order]
        if re.search(r"\btop\s+to\s+bottom\b|\bfrom\s+the\s+top\b", clause):
            order.reverse()
        return order
    return canon(objs)


def colour_of(t: str) -> str:
    return next((c for c in COLOUR_ORDER if t.startswith(c)), "")
