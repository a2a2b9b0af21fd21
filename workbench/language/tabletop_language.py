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
from workbench.language.tabletop_words import (
    COLOUR_ORDER,
    PREP_RE,
    VERB_RE,
    colour_of,
    colour_order,
    mask_order_phrases,
    mentions,
    normalise,
    split_clauses,
    stack_order,
    verb_of,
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
class Reading:
    """An instruction as read: ops in order, with notes a person (or the self-QA) can check."""

    ops: list[Op] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    stacks: list[list[str]] = field(default_factory=list)
    """Each stack bottom to top (for the self-QA)."""
    clauses: list[str] = field(default_factory=list)


_EXCEPT = re.compile(
    r"\b(?:except(?:\s+for)?|but\s+not|apart\s+from|other\s+than|save\s+for)\b(.*)$"
)
_PRONOUN_DEST = re.compile(
    r"\s*(?:the\s+)?(?:it|them|there|that(?:\s+one)?|this(?:\s+one)?)\b|\s*$"
)


class _Reader:
    """Reads clause after clause, remembering what "it", "both", "the other cups" refer to."""

    def __init__(self, vocab: set[str], order: tuple[str, ...]) -> None:
        self.vocab = vocab
        self.order = order
        self.reading = Reading()
        self.last_objs: list[str] = []
        self.last_verb: str | None = None
        self.last_dest: str | None = None
        self.recent: list[str] = []
        """Boxes and the drawer used since they were last opened or closed explicitly."""
        self.used: set[str] = set()
        self.pending: list[str] = []
        self.last_stack: list[str] = []
        self.last_verb_word = ""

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
        prep = PREP_RE.search(tail, relative.end() if relative else 0)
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
        said = VERB_RE.search(clause)
        if said:
            self.last_verb_word = said.group(1)
            reading.clauses.append(clause)
        else:
            # "... and the blue block in the blue box": the verb carries over.
            reading.clauses.append(f"{self.last_verb_word} {clause}".strip())
        verb = verb_of(clause) or self.last_verb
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
        pm = PREP_RE.search(mask_order_phrases(clause))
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
        stackable = all(o.endswith(("Cup", "Block")) for o in objs) and not is_container(dest or "")
        if verb == "place" and len(objs) > 1 and stackable and _STACKING.search(clause):
            verb = "stack"  # "put the cups on the plate in colour order": a stack
        if verb == "stack":
            self._stack(objs, dest, clause, before)
            self._done(objs, verb)
            return
        for o in objs:
            target = dest
            if corr and dest_m is not None:
                target = f"{colour_of(o)}{dest_m.kind}" if colour_of(o) else None
                if target not in vocab:
                    reading.notes.append(
                        f"There is no {colour_of(o)}{dest_m.kind}, so the {o} has no "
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
        order = stack_order(objs, clause, listed, self.order)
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


_STACKING = re.compile(
    r"\b(?:in|into)\s+(?:the\s+)?(?:reverse\w*\s+)?(?:color|rainbow)\s+order\b|\bin\s+reverse\b"
    r"|\bon\s+top\s+of\s+(?:each\s+other|one\s+another)\b|\bat\s+the\s+(?:bottom|base)\b"
)
"""Order words that make several cups or blocks put on one place a stack."""


def read_instruction(instruction: str, object_types: list[str], rules: str = "") -> Reading:
    """The instruction as ops over ``object_types`` (see the module docstring); a stack "in
    colour order" follows the colour order the scene's ``rules`` state."""
    reader = _Reader(set(object_types), colour_order(rules))
    for clause in split_clauses(normalise(instruction)):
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
