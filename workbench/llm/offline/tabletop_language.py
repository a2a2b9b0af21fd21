"""Reading tabletop instructions: colours, plurals, "the corresponding box", stacking order, sequences.

:func:`read_instruction` turns an instruction for the UR5e tabletop into an ordered list of
:class:`Op` (place an object in or on something, open, close, push, pick up) over the scene's type
names. It understands

- colours and kinds: "the red block", "the red and blue blocks", "the red, green and yellow
  cups", "all the cups", "every block", "the blocks", "the other cups", "the red one", "it/them";
- destinations: "in the blue box", "on the plate", "into the drawer", "on the table", "on top
  of the green cup", and per object: "their corresponding boxes", "the box of the same colour",
  "the matching box", "their own boxes";
- stacking: "stack the cups in colour order / in reverse colour order / with the yellow one at
  the bottom / from green to red / in that order (bottom to top)", on a base ("on the plate");
- sequences: ".", ";", "then", "after that", "afterwards", "next", "finally", "lastly", and "and"
  before a new verb or a new object-destination pair ("put the red block in the red box and the
  blue block in the blue box");
- open/close ("close the lids", "open the drawer", "close it"), push ("push the ball against
  the red box", "slide the yellow block towards the plate", "push the ball forward").

The colour order is red, blue, green, yellow (the scene's rules say so): a stack in colour order
has red at the bottom. :func:`plan_ops` expands ops into subgoals (opening a box or the drawer
before the first Pickup of something that goes in, since opening needs an empty gripper), and
:func:`goal_conditions` states what must hold at the end.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from workbench.core.types import Subgoal

COLOUR_ORDER: tuple[str, ...] = ("Red", "Blue", "Green", "Yellow")
_COLOUR_WORDS = {c.lower(): c for c in COLOUR_ORDER}
_KIND_WORDS = {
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
_VERBS: dict[str, str] = {}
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
        _VERBS[_w] = _v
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


@dataclass(frozen=True)
class Op:
    """One thing the instruction asks for."""

    kind: str
    """``place``, ``open``, ``close``, ``push`` or ``pickup``."""
    obj: str
    target: str | None = None
    explicit: bool = True
    """For ``open``: asked for by the instruction (not only needed for a Put)."""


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


@dataclass
class Reading:
    """An instruction as read: ops in order, with notes a person (or the self-QA) can check."""

    ops: list[Op] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    stacks: list[list[str]] = field(default_factory=list)
    """Each stack bottom to top (for the self-QA)."""
    clauses: list[str] = field(default_factory=list)


def _norm(text: str) -> str:
    t = text.lower().replace("colour", "color").replace("’", "'")
    t = re.sub(r"\bplease\b|\bcarefully\b|\bthen\s+also\b", " ", t)
    t = re.sub(r"[()\"]", " ", t)
    t = re.sub(r"\bpick\s+(\w+(?:\s+\w+){0,3}?)\s+up\b", r"pick up \1", t)
    t = re.sub(r"\s+", " ", t).strip()
    cw = "|".join(_COLOUR_WORDS)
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
    for i, m in enumerate(words):
        w = m.group(0)
        if "+" in w or w in _COLOUR_WORDS:
            if not colours:
                c_start = m.start()
            colours.extend(_COLOUR_WORDS[x] for x in w.split("+") if x in _COLOUR_WORDS)
            continue
        if w in ("each", "every", "all"):
            quant = True
            continue
        if w in _KIND_WORDS:
            kind = _KIND_WORDS[w] or last_kind
            if not kind:
                colours = []
                quant = False
                continue
            plural = w in _PLURAL or len(colours) > 1 or (quant and not colours)
            quant = False
            types = _types_of(colours, kind, plural, vocab)
            start = c_start if colours else m.start()
            out.append(Mention(types, kind, plural, start, m.end(), listed=list(colours)))
            last_kind = kind
            colours = []
            continue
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
        kind = _KIND_WORDS.get(word, "Box")
        out = [x for x in out if not (x.start >= m.start() and x.end <= m.end())]
        out.append(Mention([], kind, True, m.start(), m.end(), corresponding=True))
    out.sort(key=lambda x: x.start)
    return out


def _split_clauses(text: str) -> list[str]:
    parts = [p.strip(" ,") for p in _SPLIT.split(text) if p and p.strip(" ,")]
    out: list[str] = []
    for part in parts:
        out.extend(_split_and(part))
    return [p for p in out if p]


_VERB_RE = re.compile(r"\b(" + "|".join(sorted(_VERBS, key=len, reverse=True)) + r")\b")
_PREP_RE = re.compile(r"\b(" + "|".join(p.replace(" ", r"\s+") for p in _PREPS) + r")\b")


def _mask(text: str) -> str:
    """The clause with order phrases blanked out, so that only destination prepositions remain
    ("in reverse colour order", "from yellow to red", "at the bottom", "on top")."""
    cw = "|".join(_COLOUR_WORDS)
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
    verb_re = re.compile(r"(?:also\s+|then\s+)?(" + "|".join(_VERBS) + r")\b")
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
        has_prep = bool(_PREP_RE.search(_mask(piece)))
        prev_prep = bool(out) and bool(_PREP_RE.search(_mask(out[-1])))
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
            and bool(_PREP_RE.search(_mask(pieces[i + 1])))
        ):
            carry = piece
        else:
            out[-1] = f"{out[-1]} and {piece}"
    if carry:
        out[-1] = f"{out[-1]} and {carry}"
    return out


def _verb(clause: str) -> str | None:
    m = _VERB_RE.search(clause)
    if not m:
        return None
    word = m.group(1)
    if word in ("take", "get", "fetch", "bring") and _PREP_RE.search(clause[m.end() :]):
        return "place"
    if word in ("lift",) and re.search(r"\blift\s+(?:up\s+)?the\s+lids?\b", clause):
        return "open"
    if word in ("build", "make") and not re.search(r"\b(tower|towers|stack|stacks|pile)\b", clause):
        return "place" if word == "build" else None
    if word == "clear" and not _PREP_RE.search(clause):
        return None
    return _VERBS[word]


def _stack_order(objs: list[str], clause: str, listed: list[str]) -> list[str]:
    """Bottom to top."""
    by_colour = {o: next((c for c in COLOUR_ORDER if o.startswith(c)), "") for o in objs}

    def canon(items: list[str], reverse: bool = False) -> list[str]:
        return sorted(
            items,
            key=lambda o: COLOUR_ORDER.index(by_colour[o]) if by_colour[o] else 9,
            reverse=reverse,
        )

    reverse = bool(re.search(r"\b(reverse|reversed|backwards|inverse|opposite)\b", clause))
    colour_order = bool(
        re.search(r"\b(color|rainbow)\s+order\b|\border\s+of\s+color\b|\bby\s+color\b", clause)
    )
    cw = "|".join(_COLOUR_WORDS)
    m_from = re.search(rf"\bfrom\s+(?:the\s+)?({cw})\b.*?\bto\s+(?:the\s+)?({cw})\b", clause)
    m_bottom = re.search(
        rf"\b(?:with\s+)?(?:the\s+)?({cw})(?:\s+\w+){{0,3}}?\s+(?:at|on|as)\s+the\s+(bottom|base|top)\b"
        rf"|\b(bottom|base|top)\s+(?:is|being|should\s+be)\s+(?:the\s+)?({cw})\b"
        rf"|\bstarting\s+with\s+(?:the\s+)?({cw})\b"
        rf"|\b({cw})(?:\s+\w+)?\s+(?:on\s+top|first)\b",
        clause,
    )
    if m_from:
        lo, hi = _COLOUR_WORDS[m_from.group(1)], _COLOUR_WORDS[m_from.group(2)]
        first = [o for o in objs if by_colour[o] == lo]
        last = [o for o in objs if by_colour[o] == hi]
        mid = [o for o in objs if o not in first + last]
        ia, ib = COLOUR_ORDER.index(lo), COLOUR_ORDER.index(hi)
        return first + canon(mid, reverse=ia > ib) + last
    m_pair = re.search(
        rf"\b({cw})(?:\s+\w+){{0,3}}?\s+(?:at|on|as)\s+the\s+(?:bottom|base)\b.*?\b({cw})(?:\s+\w+){{0,3}}?\s+(?:on\s+top|at\s+the\s+top)\b",
        clause,
    )
    if m_pair:
        lo, hi = _COLOUR_WORDS[m_pair.group(1)], _COLOUR_WORDS[m_pair.group(2)]
        first = [o for o in objs if by_colour[o] == lo]
        last = [o for o in objs if by_colour[o] == hi]
        return first + canon([o for o in objs if o not in first + last], reverse=reverse) + last
    if m_bottom:
        g = [x for x in m_bottom.groups() if x]
        colour = next(_COLOUR_WORDS[x] for x in g if x in _COLOUR_WORDS)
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


def _colour_of(t: str) -> str:
    return next((c for c in COLOUR_ORDER if t.startswith(c)), "")


_EXCEPT = re.compile(
    r"\b(?:except(?:\s+for)?|but\s+not|apart\s+from|other\s+than|save\s+for)\b(.*)$"
)
_PRONOUN_DEST = re.compile(
    r"\s*(?:the\s+)?(?:it|them|there|that(?:\s+one)?|this(?:\s+one)?)\b|\s*$"
)


class _Reader:
    """Reads clause after clause, remembering what "it", "both", "the other cups" refer to."""

    def __init__(self, vocab: set[str]) -> None:
        self.vocab = vocab
        self.reading = Reading()
        self.last_objs: list[str] = []
        self.last_verb: str | None = None
        self.last_dest: str | None = None
        self.recent: list[str] = []
        """Boxes and the drawer used since they were last opened or closed explicitly."""
        self.used: set[str] = set()
        self.pending: list[str] = []
        self.last_stack: list[str] = []

    # -- helpers ---------------------------------------------------------------------------
    def place(self, obj: str, target: str) -> None:
        _place(self.reading, obj, target, self.pending)
        if is_container(target) and target not in self.recent:
            self.recent.append(target)

    def _except(self, clause: str) -> tuple[str, list[str], list[tuple[str, str]]]:
        m_ex = _EXCEPT.search(clause)
        if not m_ex:
            return clause, [], []
        tail = m_ex.group(1)
        head_types = [t for m in mentions(clause[: m_ex.start()], self.vocab) for t in m.types]
        ex_ms = mentions(tail, self.vocab, last_kind=_kind_of(head_types))
        relative = re.search(r"\b(?:which|that|who)\b", tail)
        prep = _PREP_RE.search(tail, relative.end() if relative else 0)
        excluded: list[str] = []
        extra: list[tuple[str, str]] = []
        for m in ex_ms:
            if prep is not None and m.start >= prep.start():
                if relative is not None and m.types and excluded:
                    extra.extend((o, m.types[0]) for o in excluded)
                continue
            excluded.extend(m.types)
        head = clause[: m_ex.start()].strip(" ,")
        if prep is not None and relative is None:
            head = f"{head} {tail[prep.start() :]}"
        return head, excluded, extra

    def _special_dest(self, text: str) -> str | None:
        """ "the top cup", "the bottom one" of the last stack."""
        m = re.match(r"\s*(?:the\s+)?(top|topmost|upper|bottom|lowest)\s+(?:cup|block|one)\b", text)
        if m and self.last_stack:
            return (
                self.last_stack[-1]
                if m.group(1) in ("top", "topmost", "upper")
                else self.last_stack[0]
            )
        return None

    # -- one clause ------------------------------------------------------------------------
    def clause(self, clause: str) -> None:
        vocab, reading = self.vocab, self.reading
        reading.clauses.append(clause)
        verb = _verb(clause) or self.last_verb
        if verb is None or verb == "none":
            return
        clause, excluded, extra = self._except(clause)
        m_out = re.search(r"\bout\s+of\s+(?:the\s+)?([a-z+]+\s+)?(box|drawer)\b", clause)
        if m_out:
            for m in mentions(m_out.group(0), vocab):
                for t in m.types:
                    if is_container(t):
                        reading.ops.append(Op("open", t, explicit=False))
            clause = (clause[: m_out.start()] + clause[m_out.end() :]).strip()
        ms = mentions(clause, vocab, last_kind=_kind_of(self.last_objs))
        pm = _PREP_RE.search(_mask(clause))
        before = [m for m in ms if pm is None or m.start < pm.start()]
        after = [m for m in ms if pm is not None and m.start >= pm.start()]
        head = clause[: pm.start() if pm else None]
        pron = bool(re.search(r"\b(it|them|those|these|both|that\s+one|this\s+one)\b", head))
        objs: list[str] = []
        for m in before:
            types = m.types
            if m.plural and re.search(r"\b(other|remaining|rest)\b", clause[: m.end]):
                types = [t for t in types if t not in self.used]
            objs.extend(t for t in types if t not in objs)
        if not objs and pron:
            objs = list(self.last_objs)
        objs = [o for o in objs if o not in excluded]
        if verb in ("open", "close"):
            self._open_close(verb, clause, objs, before, pron)
            return
        dest_m = after[0] if after else None
        dest: str | None = None
        corr = dest_m is not None and dest_m.corresponding
        rest = clause[pm.end() :] if pm is not None else ""
        special = self._special_dest(rest) if pm is not None else None
        if special:
            dest = special
        elif dest_m is not None and not corr:
            dest = dest_m.types[0] if dest_m.types else None
        elif dest_m is None and pm is not None and _PRONOUN_DEST.match(rest):
            dest = self._pronoun_dest(objs)
        if corr and not objs:
            bare = next((m for m in before if not m.listed and m.kind in ("Block", "Cup")), None)
            if bare is not None:
                objs = [f"{c}{bare.kind}" for c in COLOUR_ORDER if f"{c}{bare.kind}" in vocab]
        objs = [o for o in objs if not (is_container(o) or o in ("Table", "Plate"))]
        if verb == "pickup" and dest_m is None and dest is None:
            for o in objs:
                reading.ops.append(Op("pickup", o))
                self.pending.append(o)
            self._done(objs, verb)
            return
        if verb == "push":
            for o in objs:
                reading.ops.append(Op("push", o, dest))
            self._done(objs, verb)
            return
        if verb == "stack":
            self._stack(objs, dest, clause, before)
            self._done(objs, verb)
            return
        for o in objs:
            target = dest
            if corr and dest_m is not None:
                target = f"{_colour_of(o)}{dest_m.kind}" if _colour_of(o) else None
                if target not in vocab:
                    reading.notes.append(
                        f"There is no {_colour_of(o)}{dest_m.kind}, so the {o} has no "
                        f"corresponding {dest_m.kind.lower()} and stays where it is."
                    )
                    continue
            if target is None and dest_m is None and self.last_dest and verb == "place":
                target = self.last_dest
            if target is None or target == o:
                continue
            self.place(o, target)
            self.last_dest = target if not corr else None
        for o, t in extra:
            self.place(o, t)
            objs.append(o)
        self._done(objs, verb)

    def _pronoun_dest(self, objs: list[str]) -> str | None:
        """ "in it", "on it", "inside": the object just handled, if things can go in or on it,
        else the box or drawer last used."""
        for o in reversed(self.last_objs):
            if o not in objs and (o.endswith(("Cup", "Block")) or is_container(o) or o == "Plate"):
                return o
        if self.recent:
            return self.recent[-1]
        return self.last_dest

    def _open_close(self, verb: str, clause: str, objs: list[str], before, pron: bool) -> None:
        targets = [t for t in objs if t in self.vocab and is_container(t)]
        both = bool(re.search(r"\b(both|the\s+two|them|those|these)\b", clause))
        explicit = [
            t for m in before if m.listed or not m.plural for t in m.types if is_container(t)
        ]
        if both and self.recent and not explicit:
            kinds = {m.kind for m in before}
            pool = [t for t in self.recent if not kinds or any(t.endswith(k) for k in kinds)]
            targets = pool[-2:] if re.search(r"\b(both|the\s+two)\b", clause) else pool
        elif not targets and pron and self.recent:
            targets = [self.recent[-1]]
        elif not targets and re.search(r"\b(everything|all)\b", clause):
            targets = sorted(t for t in self.vocab if is_container(t))
        if verb == "close" and not targets and self.recent and re.search(r"\b(it|lid)\b", clause):
            targets = [self.recent[-1]]
        for t in targets:
            self.reading.ops.append(Op(verb, t))
        self.recent = [r for r in self.recent if r not in targets]
        if verb == "open":
            self.recent.extend(targets)
        self.last_verb = verb

    def _stack(self, objs: list[str], base: str | None, clause: str, before) -> None:
        listed = before[0].listed if before else []
        if objs and len(objs) == 1 and base:
            self.place(objs[0], base)
            self.last_stack = [base, objs[0]]
            return
        if not objs:
            return
        order = _stack_order(objs, clause, listed)
        if base and base in order:
            order.remove(base)
            order = [base, *order]
            base = None
        if base and base.endswith(("Cup", "Block")) and base not in order:
            self.reading.stacks.append([base, *order])
            chain = [base, *order]
        else:
            self.reading.stacks.append(order)
            chain = order
            if base:
                self.place(order[0], base)
        for below, above in zip(chain, chain[1:], strict=False):
            self.place(above, below)
        self.last_stack = chain

    def _done(self, objs: list[str], verb: str) -> None:
        if objs:
            self.last_objs = list(objs)
        self.last_verb = verb
        self.used.update(objs)


def read_instruction(instruction: str, object_types: list[str]) -> Reading:
    """The instruction as ops over ``object_types`` (see the module docstring)."""
    reader = _Reader(set(object_types))
    for clause in _split_clauses(_norm(instruction)):
        reader.clause(clause)
    return reader.reading


def _kind_of(objs: list[str]) -> str:
    for o in objs:
        for k in ("Block", "Cup", "Box"):
            if o.endswith(k):
                return k
    return ""


def _place(reading: Reading, obj: str, target: str, pending: list[str]) -> None:
    if obj in pending:
        pending.remove(obj)
        for k in range(len(reading.ops) - 1, -1, -1):
            if reading.ops[k].kind == "pickup" and reading.ops[k].obj == obj:
                del reading.ops[k]
                break
    reading.ops.append(Op("place", obj, target))


def is_container(t: str) -> bool:
    return t.endswith("Box") or t == "Drawer"


def plan_ops(ops: list[Op]) -> list[Subgoal]:
    """Subgoals for the ops: a box or the drawer is opened before the first Pickup of something
    that goes into it (unless the plan already opened it); a pushed or placed object is picked
    up right before it is put."""
    out: list[Subgoal] = []
    opened: set[str] = set()
    for op in ops:
        if op.kind == "open":
            if op.obj not in opened:
                out.append(Subgoal(action="Open", object=op.obj))
                opened.add(op.obj)
        elif op.kind == "close":
            out.append(Subgoal(action="Close", object=op.obj))
            opened.discard(op.obj)
        elif op.kind == "push":
            out.append(Subgoal(action="Push", object=op.obj, receptacle=op.target))
        elif op.kind == "pickup":
            out.append(Subgoal(action="Pickup", object=op.obj))
        elif op.kind == "place" and op.target:
            if is_container(op.target) and op.target not in opened:
                out.append(Subgoal(action="Open", object=op.target))
                opened.add(op.target)
            out.append(Subgoal(action="Pickup", object=op.obj))
            out.append(Subgoal(action="Put", object=op.obj, receptacle=op.target))
    return out


def goal_conditions(ops: list[Op]) -> list[dict]:
    """What must hold at the end: each object's last place, pushes, states asked for."""
    parent: dict[str, str] = {}
    near: dict[str, str] = {}
    state: dict[str, str] = {}
    held: list[str] = []
    for op in ops:
        if op.kind == "place" and op.target:
            parent[op.obj] = op.target
            near.pop(op.obj, None)
            if op.obj in held:
                held.remove(op.obj)
        elif op.kind == "push":
            parent.pop(op.obj, None)
            if op.target:
                near[op.obj] = op.target
        elif op.kind in ("open", "close") and op.explicit:
            state[op.obj] = "open" if op.kind == "open" else "closed"
        elif op.kind == "pickup":
            held = [op.obj]
    out: list[dict] = [{"object": o, "parent": r} for o, r in parent.items()]
    out += [{"object": o, "near": t} for o, t in near.items()]
    out += [{"object": c, "state": s} for c, s in state.items()]
    out += [{"object": o, "state": "held"} for o in held if o not in parent]
    return out


__all__ = ["COLOUR_ORDER", "Op", "Reading", "goal_conditions", "plan_ops", "read_instruction"]
