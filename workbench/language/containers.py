"""Stack cues: whether a movable container carries the object, and which reading of it fits.

The phrasings that put an object in a container ("a pan with a spoon", "put a slice in a pan,
put the pan in the fridge", "box the remote", "slice the apple in the pot") are the largest
group of rules; they only find the (object, container) pair, which :mod:`.placing` turns into a
Stack analysis and :mod:`.state_change` uses to carry an object into an appliance.
"""

from __future__ import annotations

from workbench.language import affordances as af
from workbench.language import lexicon as lx
from workbench.language.mentions import ADJECTIVES, NUMBER_WORDS, Mention
from workbench.language.reading import DEST_ROLES, DIRECTIONAL, Reading

_WITH_WORDS = ("with", "containing", "holding", "carrying", "has", "holds", "contains", "carries")
_CUT_VERBS = lx.words("slice cut chop dice")


class ContainerReading(Reading):
    """Finds the movable container that carries the object, and the types :meth:`_fits` read."""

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
            if m.prep in ("in", "on") and i > 0 and self.clause(m).kind not in ("take", "where"):
                hit = self._put_in_then_moved(i, slicing)
                if hit:
                    return hit
            if m.prep is None:
                hit = self._moved_together(i) or self._put_in_it(i)
                if hit:
                    return hit
        return None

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
            after = self.tokens[o.end : o.end + 3]
            if (
                gap[:1] == [","]
                and gap[1:2]
                and gap[1] in _WITH_WORDS
                and ("it" in after or "them" in after or after[:1] == ["inside"])
            ):
                gap = gap[1:]  # "the bowl, with an apple in it, ...": what it holds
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
                    or w in ("down", "that", "which", "is", "has", "filled")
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


__all__ = ["ContainerReading"]
