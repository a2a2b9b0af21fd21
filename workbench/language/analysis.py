"""The result of reading an instruction: :class:`TaskAnalysis` and the reader that builds it.

The result type is kept apart from the rules that fill it in; every task-level reader
(:mod:`.examine`, :mod:`.placing`) builds it through the same :class:`TaskReading`.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

from workbench.language.meaning import PhraseReading
from workbench.language.mentions import Mention
from workbench.language.reading import Reading

TASK_TYPES: tuple[str, ...] = ("Pick", "Examine", "Clean", "Heat", "Cool", "Pick Two", "Stack")
"""ALFRED's seven task types (``DOMAIN.md`` §2)."""


@dataclass(frozen=True)
class TaskAnalysis:
    """What an instruction asks for, in ALFRED's task parameters, and the evidence for it."""

    instruction: str
    task_type: str
    """One of :data:`TASK_TYPES`."""
    object_target: str
    """The type to act on (the whole object; see ``object_sliced``)."""
    object_sliced: bool = False
    """True when a slice of ``object_target`` is wanted (the plan then handles ``<T>Sliced``)."""
    parent_target: str = ""
    """Where the target (or, for Stack, its container) must end up."""
    mrecep_target: str = ""
    """Stack only: the movable container that carries the target."""
    toggle_target: str = ""
    """Examine only: the lamp to switch on."""
    knife: str = ""
    """The slicing tool, when ``object_sliced``."""
    knife_place: str = ""
    """Where the instruction says to leave the knife after slicing, if it says so."""
    source: str = ""
    """A closed container the instruction says the (whole, unsliced) target is taken out of;
    the plan opens it before the pickup and closes it after."""
    also: tuple[str, ...] = ()
    """Other objects of different types named beside the target ("the salt shaker *and the
    pepper shaker*"): each gets the same treatment and goes to the same place."""
    declined: str = ""
    """Why there is nothing to plan, when the instruction itself says so ("don't ...")."""
    container_first: bool = False
    """Stack: the container is moved to its place before the object goes in ("take a plate to
    the table and put the keys on it")."""
    lamp_off: bool = False
    """Examine: the instruction literally asks to switch the lamp *off*."""
    push: bool = False
    """The object is to be pushed, not carried (the tabletop's Push action)."""
    cut_in_container: bool = False
    """Stack: the whole object is cut inside its container ("slice the apple in the pot"), so it
    goes in whole and is sliced there; the pieces stay in the container."""
    mentions: tuple[Mention, ...] = ()
    """Every thing named in the instruction, grounded to the scene's types."""
    cues: tuple[str, ...] = field(default_factory=tuple)
    """Human-readable evidence for the reading (``'chilled' → cool it in the fridge``)."""
    described: tuple[PhraseReading, ...] = ()
    """Phrases that describe a thing instead of naming it, and what they were read as
    (:mod:`.meaning`)."""
    forbidden: tuple[str, ...] = ()
    """Types the instruction rules out ("not the butter knife", "don't use the microwave",
    :mod:`.negation`): a plan must not act on them."""
    wanted_state: str = ""
    """A state the target must be in, asked for by denying its opposite ("the mug that isn't
    dirty": ``clean``); the planner cannot choose an instance by it, the goal checks it."""
    unsure: tuple[str, ...] = ()
    """Negations the reading cannot honour ("not the red one"), one line each."""

    def lacking(self, names: Iterable[str | None], object_types: Iterable[str]) -> list[str]:
        """Those of ``names`` (types) the scene's ``object_types`` lack, in the instruction's
        words ("remote control"), once each; a piece counts as present with its whole."""
        have = set(object_types)
        words = {m.type: m.phrase for m in self.mentions}
        out: list[str] = []
        for name in names:
            if not name or name in have or name.removesuffix("Sliced") in have:
                continue
            word = words.get(name) or words.get(name.removesuffix("Sliced")) or name
            if word not in out:
                out.append(word)
        return out

    @property
    def target(self) -> str:
        """The type that is moved in the end (``AppleSliced`` for a slice of apple)."""
        return (
            f"{self.object_target}Sliced"
            if self.object_sliced and self.object_target
            else self.object_target
        )


class TaskReading(Reading):
    """A :class:`Reading` that records its mentions and cues in the :class:`TaskAnalysis` it
    returns."""

    def _analysis(self, **fields: object) -> TaskAnalysis:
        return TaskAnalysis(
            instruction=self.instruction,
            mentions=tuple(self.mentions),
            cues=tuple(dict.fromkeys(self.cues)),
            **fields,
        )  # type: ignore[arg-type]


__all__ = ["TASK_TYPES", "TaskAnalysis", "TaskReading"]
