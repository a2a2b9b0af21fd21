"""ALFRED's domain table (``alfred.yaml``), loaded once into typed, immutable sets.

The file is package data, validated on load: an unknown key or a malformed entry is a
:class:`~workbench.core.errors.ConfigError` that names it. Lists in the file are strings of type
names where ``X(Sliced)`` stands for both ``X`` and ``XSliced``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from importlib import resources
from typing import Any

import yaml
from pydantic import BaseModel, ConfigDict, ValidationError

from workbench.core.errors import ConfigError


def expand(names: str) -> frozenset[str]:
    """The type names of a folded list; ``Apple(Sliced)`` yields Apple and AppleSliced."""
    out: set[str] = set()
    for name in names.split():
        if name.endswith("(Sliced)"):
            base = name[: -len("(Sliced)")]
            out.update({base, base + "Sliced"})
        else:
            out.add(name)
    return frozenset(out)


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class _StateChange(_Strict):
    state: str
    receptacle: str
    switch: str
    applies_to: str


class _File(_Strict):
    objects: str
    thor_extra: str
    sliced: dict[str, str]
    pickupable: str
    also_pickupable: str
    movable_receptacles: str
    openable: str
    toggleable: str
    lamps: str
    surfaces: str
    knives: str
    state_changes: dict[str, _StateChange]
    accepts: dict[str, str]
    names: list[dict[str, str]]


@dataclass(frozen=True)
class StateChange:
    """A state-change task (Heat, Cool, Clean): what it leaves, where, by which switch, to what."""

    task: str
    state: str
    """``hot``, ``cold`` or ``clean``."""
    receptacle: str
    """Where the object goes (Microwave, Fridge, SinkBasin)."""
    switch: str
    """What is switched on (or, for the fridge, closed) to change it."""
    applies_to: frozenset[str]


@dataclass(frozen=True)
class Domain:
    """The household domain's facts (see ``alfred.yaml`` for each table's source)."""

    objects: frozenset[str]
    """ALFRED's object types, without sliced pieces."""
    thor_extra: frozenset[str]
    sliced: dict[str, str]
    """Sliceable type -> the type of its pieces."""
    pickupable: frozenset[str]
    """What an agent can pick up: the types the expert picks up, and the few others AI2-THOR
    lets an agent pick up."""
    movable_receptacles: tuple[str, ...]
    openable: frozenset[str]
    toggleable: frozenset[str]
    lamps: tuple[str, ...]
    """Lamps, preferred first."""
    surfaces: tuple[str, ...]
    """Open surfaces to set things down on, preferred first."""
    knives: tuple[str, ...]
    state_changes: dict[str, StateChange]
    """Task type (Heat, Cool, Clean) -> its state change."""
    accepts: dict[str, frozenset[str]]
    """Receptacle type -> the object types it accepts."""
    synonyms: dict[str, tuple[str, ...]]
    """Natural name (lower case, singular) -> the types it names, preferred first."""

    @cached_property
    def scene_types(self) -> frozenset[str]:
        """Every whole-object type a scene may name."""
        return self.objects | self.thor_extra

    @cached_property
    def all_types(self) -> frozenset[str]:
        """Every type name, sliced pieces included."""
        return self.scene_types | frozenset(self.sliced.values())

    @cached_property
    def sliceable(self) -> frozenset[str]:
        return frozenset(self.sliced)

    @cached_property
    def receptacles(self) -> frozenset[str]:
        return frozenset(self.accepts)

    def changeable(self, task: str) -> frozenset[str]:
        """What the state-change task ``task`` applies to (empty for other tasks)."""
        sc = self.state_changes.get(task)
        return sc.applies_to if sc else frozenset()

    def accepts_type(self, receptacle: str, obj: str) -> bool:
        """Whether ALFRED lets an object of type ``obj`` be put in or on ``receptacle``."""
        return obj in self.accepts.get(receptacle, frozenset())

    def is_sliced_piece(self, t: str) -> bool:
        return t in self.sliced.values()

    def source_of_sliced(self, t: str) -> str | None:
        """``AppleSliced`` -> ``Apple``; ``None`` for a type that is not a sliced piece."""
        for src, piece in self.sliced.items():
            if piece == t:
                return src
        return None

    def piece_of(self, t: str) -> str:
        """The type of ``t``'s sliced pieces (``<t>Sliced`` for a type the table does not slice)."""
        return self.sliced.get(t, t + "Sliced")


def _words(text: str) -> tuple[str, ...]:
    return tuple(text.split())


def load_domain(text: str, source: str = "alfred.yaml") -> Domain:
    """Parse and validate a domain table.

    Raises:
        ConfigError: not YAML, an unknown or missing key, or a malformed entry (names ``source``).
    """
    try:
        data: Any = yaml.safe_load(text)
    except yaml.YAMLError:
        raise ConfigError(f"{source}: not valid YAML") from None
    try:
        f = _File.model_validate(data)
    except ValidationError as e:
        first = e.errors()[0]
        where = ".".join(str(x) for x in first["loc"]) or "(top level)"
        raise ConfigError(f"{source}: field {where!r}: {first['msg']}") from None
    return Domain(
        objects=expand(f.objects),
        thor_extra=expand(f.thor_extra),
        sliced=dict(f.sliced),
        pickupable=expand(f.pickupable) | expand(f.also_pickupable),
        movable_receptacles=_words(f.movable_receptacles),
        openable=expand(f.openable),
        toggleable=expand(f.toggleable),
        lamps=_words(f.lamps),
        surfaces=_words(f.surfaces),
        knives=_words(f.knives),
        state_changes={
            task: StateChange(task, s.state, s.receptacle, s.switch, expand(s.applies_to))
            for task, s in f.state_changes.items()
        },
        accepts={r: expand(objs) for r, objs in f.accepts.items()},
        synonyms=_synonyms(f.names, source),
    )


def _synonyms(entries: list[dict[str, str]], source: str) -> dict[str, tuple[str, ...]]:
    """``[{"Cup Mug": "cup"}, ...]`` -> ``{"cup": ("Cup", "Mug")}``; a later entry wins."""
    out: dict[str, tuple[str, ...]] = {}
    for k, entry in enumerate(entries):
        if len(entry) != 1:
            raise ConfigError(f"{source}: field 'names.{k}': one 'Types: phrases' pair per entry")
        ((types, phrases),) = entry.items()
        cands = tuple(types.split())
        for phrase in phrases.split(","):
            if phrase.strip():
                out[phrase.strip()] = cands
    return out


ALFRED: Domain = load_domain(
    resources.files("workbench.domain").joinpath("alfred.yaml").read_text(encoding="utf-8")
)
"""ALFRED's household domain, from the package's ``alfred.yaml``."""


__all__ = ["ALFRED", "Domain", "StateChange", "expand", "load_domain"]
