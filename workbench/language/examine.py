"""Examine: which lamp the object is looked at by, and which object is looked at.

A lamp or an examining verb decides the task before any other cue, so this reading stands on
its own, beside the placing rules of :mod:`.placing`.
"""

from __future__ import annotations

from workbench.language import affordances as af
from workbench.language import lexicon as lx
from workbench.language.analysis import TaskAnalysis, TaskReading
from workbench.language.mentions import Mention, singular

_LIVING_ROOM = lx.words("Sofa ArmChair Ottoman Television CoffeeTable RemoteControl TVStand")
"""Things that place a scene in a living room, where ALFRED's lamps stand on the floor."""


class ExamineReading(TaskReading):
    """The Examine task: its lamp, whether it is switched off, and its object."""

    def _examine(self, lamps: list[Mention], words: list[str]) -> TaskAnalysis:
        lamp = self._lamp_type(lamps)
        if lamps:
            self.cues.append(f"'{lamps[0].phrase}' → {lamp}: look at the object by its light")
        if words:
            self.cues.append(f"'{words[0]}' → examine the object")
        target = next(
            (
                m
                for m in self.mentions
                if self.is_object(m)
                and (
                    m.prep in (None, "with")
                    or (
                        m.prep in ("in", "on", "at")
                        and (m.type not in af.RECEPTACLES or m.type in af.MOVABLE_RECEPTACLES)
                    )
                )
                and not self._lamp_site(m, lamps)
            ),
            None,
        )
        if target is None:
            target = next(
                (m for m in self.mentions if self.is_object(m) and m.type not in af.RECEPTACLES),
                None,
            )
        toggles = [c.verb for c in self.clauses if c.kind == "toggle"]
        off = any(v.endswith("off") for v in toggles) and not any(v.endswith("on") for v in toggles)
        return self._analysis(
            task_type="Examine",
            object_target=target.type if target else "",
            toggle_target=lamp,
            lamp_off=off,
        )

    def _lamp_site(self, m: Mention, lamps: list[Mention]) -> bool:
        """ "the lamp *on the desk*": furniture that only says where the lamp is."""
        return (
            any(0 < m.start - lp.end <= 3 for lp in lamps)
            and m.prep in ("on", "at", "in", "near")
            and m.type not in af.PICKUPABLE
        )

    def _names_a_kind(self, lp: Mention) -> bool:
        """ "floor lamp", "reading lamp": a word that is not itself a lamp word says which kind;
        "lamp light" only names a lamp twice."""
        words = lp.phrase.split()
        return len(words) > 1 and any(
            not set(self.g.lexicon.get(singular(w), ())) & set(af.LAMPS) for w in words
        )

    def _lamp_type(self, lamps: list[Mention]) -> str:
        """A named kind ("floor lamp", "desk lamp"), else where it stands (a lamp on furniture
        is a desk lamp, one in a corner or a living room a floor lamp), else the usual kind."""
        for lp in lamps:
            if lp.candidates[0] in af.LAMPS and self._names_a_kind(lp):
                return self.g.best(lp.candidates[0], *af.LAMPS)
        for lp in lamps:
            if "corner" in self.tokens[lp.end : lp.end + 4]:
                return self.g.best("FloorLamp", "DeskLamp")
            if any(
                0 < m.start - lp.end <= 3 and m.prep in ("on", "at") and m.type in af.RECEPTACLES
                for m in self.mentions
            ):
                return self.g.best("DeskLamp", "FloorLamp")
        living = [m for m in self.mentions if m.type in _LIVING_ROOM]
        if living or "living" in self.tokens:
            self.cues.append(
                f"'{living[0].phrase if living else 'living room'}' → a living room, where lamps stand on the floor"
            )
            return self.g.best("FloorLamp", "DeskLamp")
        return self.g.best(*af.LAMPS)


__all__ = ["ExamineReading"]
