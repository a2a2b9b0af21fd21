"""Heat, Cool and Clean cues: which state change an instruction asks for, and its setting.

The state change is read from its earliest cue (a state word, a toggled appliance, a place the
object passes through); the same reading notes a second change named later, which decides where
the object ends up in :mod:`.placing`.
"""

from __future__ import annotations

from workbench.language import affordances as af
from workbench.language import lexicon as lx
from workbench.language.containers import ContainerReading
from workbench.language.mentions import Mention
from workbench.language.reading import APPLIANCE_OF, DEST_ROLES

_RUN = lx.words("run runs ran running")
"""Running water over a thing, or a thing under the running tap, rinses it."""


class StateReading(ContainerReading):
    """The state change asked for, and a container that carries the object into its appliance."""

    def _state(self) -> str | None:
        """The state change asked for, by its earliest cue."""
        found: list[tuple[int, str, str]] = []
        for words, typ, how in (
            (lx.HEAT_WORDS, "Heat", "heat it in the microwave"),
            (lx.COOL_WORDS, "Cool", "cool it in the fridge"),
            (lx.CLEAN_WORDS, "Clean", "rinse it in the sink"),
        ):
            found += [(j, typ, f"'{w}' → {how}") for j, w in self.has_word(words)]
        for m in self.mentions:
            c = self.clause(m)
            verb_like = m.start == c.start or self.tokens[m.start - 1] in ("and", "to", "then")
            if m.type == "Microwave" and verb_like and m.prep is None:
                found.append((m.start, "Heat", "'microwave' used as a verb → heat"))
            if c.kind == "toggle" and m.type == "Microwave":
                found.append((m.start, "Heat", "the microwave is switched on → heat"))
            if c.kind == "toggle" and m.type == "Faucet":
                found.append((m.start, "Clean", "the water is turned on → clean"))
            elif m.type == "Faucet" and _RUN & set(self.tokens[c.start : c.end]):
                found.append((m.start, "Clean", f"'{m.phrase}' runs over it → rinse it"))
        found += [
            (m.start, typ, f"it goes into the {m.phrase} and then on elsewhere → {typ.lower()}")
            for typ, m in self.intermediates()
        ]
        if not found:
            return None
        found.sort()
        self.cues.append(found[0][2])
        self.then_state = self._later_state_verb(found[0][1])
        return found[0][1]

    then_state = ""
    """A second state change named by a later verb ("chill the tomato and heat it"): its
    appliance is where the object goes when no place is named."""

    def _later_state_verb(self, first: str) -> str:
        for c in self.clauses:
            if c.kind != "state":
                continue
            for words, typ in ((lx.HEAT_WORDS, "Heat"), (lx.COOL_WORDS, "Cool")):
                if (c.verb in words or (typ == "Heat" and c.verb == "microwave")) and typ != first:
                    return typ
        return ""

    def _state_in_container(self, state: str) -> tuple[Mention, Mention, str] | None:
        """ "microwave a potato in a bowl", "chill a slice of tomato in a bowl": the container
        carries the object into the appliance."""
        appliance = self.g.best(APPLIANCE_OF[state])
        ms = self.mentions
        for i, m in enumerate(ms[1:], 1):
            o = ms[i - 1]
            c = self.clause(m)
            if (
                m.type not in af.MOVABLE_RECEPTACLES
                or not (m.prep == "in" or (m.prep == "on" and m.type == "Plate"))
                or c.kind != "state"
                or self.clause(o).index != c.index
                or not self.is_object(o)
                or o.prep is not None
            ):
                continue
            if any(
                r.start > m.end
                and self.is_place(r)
                and r.prep in DEST_ROLES
                and r.type != appliance
                for r in ms
            ):
                continue  # the container goes somewhere else
            if self._fits(o, m):
                self.cues.append(
                    f"'{o.phrase} {m.prep_word} the {m.phrase}': the {m.phrase} carries it into the {appliance}"
                )
                return o, m, appliance
        return None


__all__ = ["StateReading"]
