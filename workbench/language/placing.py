"""Pick, Pick Two, state-change and Stack analyses: the object, where it ends up, the knife.

Once the task type is known these rules ground the object and its destination, and add what goes
with it: a slice and its knife, a closed source, other objects named beside it, the count that
makes it Pick Two, the container of a Stack and whether the container is moved first.
"""

from __future__ import annotations

from workbench.language import affordances as af
from workbench.language import lexicon as lx
from workbench.language.analysis import TaskAnalysis, TaskReading
from workbench.language.mentions import ADJECTIVES, NUMBER_WORDS, Mention
from workbench.language.reading import APPLIANCE_OF, DEST_ROLES
from workbench.language.state_change import StateReading

_TWO_WORDS = lx.words("both two 2 pair another each all")


class PlacingReading(StateReading, TaskReading):
    """The analyses of tasks that move the object to a place, built from the role helpers."""

    def _placed(self, ttype: str, target: Mention | None, slicing: bool) -> TaskAnalysis:
        dest = self.destination(ttype, target)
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
        bare = [m for m in objs if m.prep is None]
        for k, m in enumerate(bare):
            if any(o.type == m.type and self._indefinite(o) for o in bare[k + 1 :]):
                return f"'{m.phrase}' is named twice → two of them"
        for j, w in self.has_word(_TWO_WORDS):
            if w != "all" or toks[j + 1 : j + 2] == ["the"]:
                return f"'{w}' → two of them"
        for j in range(1, len(toks) - 1):
            # "put a mug in the sink and then the other one / a second one": the second of a pair
            # ("next to the other one", "the second one of the shelves" name a place)
            pair = toks[j : j + 2] in (["other", "one"], ["other", "ones"], ["second", "one"])
            in_place = (j >= 2 and toks[j - 2] in lx.PREPOSITIONS) or toks[j + 2 : j + 3] == ["of"]
            if pair and not in_place and any(m.end <= j and m.prep is None for m in objs):
                return f"'the {toks[j]} one' → the second of two"
        for j in range(len(toks) - 2):
            if toks[j : j + 3] == ["one", "at", "a"]:
                return "'one at a time' → two of them"
        return None

    def _indefinite(self, m: Mention) -> bool:
        """ "*a* pencil", "*another* fork", "the *other* mug": a new one; "*the* mug" again is the
        same mug."""
        j = m.start - 1
        while j >= 0 and (self.tokens[j] in m.modifiers or self.tokens[j] in ADJECTIVES):
            if self.tokens[j] in ("other", "second"):
                return True
            j -= 1
        return j >= 0 and self.tokens[j] in ("a", "an", "another", "second", "one", "more")

    # -- Stack ---------------------------------------------------------------------------------
    def _stack_place(self, o: Mention, m: Mention) -> Mention | None:
        """Where the container goes: the place named after both the object and its container."""

        def places_after(k: int) -> list[Mention]:
            return [
                r
                for r in self.mentions
                if r.start >= k and self.is_place(r) and r.prep in DEST_ROLES and r.type != m.type
            ]

        after = places_after(max(m.end, o.end)) or places_after(m.end)
        return self.as_place(after[0]) if after else self.destination("Stack", o, exclude=(m,))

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


__all__ = ["PlacingReading"]
