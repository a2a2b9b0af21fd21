"""Failure injection, the part every scene kind shares: the kind base, its seeded random stream,
and one registry of failure kinds keyed by scene kind.

A failure kind is armed on a world with ``world.arm_failure(kind, at_step=None)``: with
``at_step=None`` it fires at the first subgoal execution where it *applies*; with ``at_step=N``
at execution N (0-based), or, if it does not apply there, at the next execution that it applies
to. It fires once. The outcome of that execution carries ``injected=InjectedFailure(kind, step,
detail)``. Any randomness comes from :func:`rng_for`, seeded by the world's seed, the step and
the kind, so a replay injects the same failure the same way.

Each scene kind implements the failures that make sense in it (its package's ``failures``
module) and lists them in its :class:`~workbench.sim.kind.SceneKind`; the registry module files
them here under the kind's name. The same name (``controller_glitch``) means the same failure in
every kind that implements it.
"""

from __future__ import annotations

import zlib
from typing import Any

import numpy as np

from workbench.core.errors import ConfigError
from workbench.core.registry import Registry
from workbench.core.types import Subgoal


class FailureKind:
    """Base class: ``available`` says whether a scene has what it needs, ``applies`` decides for
    one subgoal, ``hooks`` acts inside the execution (through the kind's controller hooks)."""

    name: str = ""

    def available(self, world: Any) -> bool:
        """Whether the scene has what this kind needs at all."""
        return True

    def applies(self, world: Any, subgoal: Subgoal) -> bool:
        raise NotImplementedError

    def hooks(self, world: Any, rng: np.random.Generator) -> Any:
        raise NotImplementedError


def rng_for(world: Any, kind: str, step: int) -> np.random.Generator:
    """The random stream of failure ``kind`` at execution ``step`` of a world (any scene kind)."""
    return np.random.default_rng([world.seed, step, zlib.crc32(kind.encode())])


class FailureRegistry:
    """Failure kinds by scene kind: ``of("household")`` is what household worlds implement.

    Iterating, ``keys()`` and ``in`` speak of failure *names* over every scene kind (the names a
    person may ask for); :meth:`check` raises for a name no kind implements, listing the known.
    """

    def __init__(self) -> None:
        self._by_kind: dict[str, Registry[FailureKind]] = {}

    def register(self, scene_kind: str, failure: FailureKind) -> None:
        reg = self._by_kind.setdefault(scene_kind, Registry(f"{scene_kind} failure kind"))
        reg.register(failure.name, failure)

    def of(self, scene_kind: str) -> Registry[FailureKind]:
        """The failure kinds scene kind ``scene_kind`` implements (empty if none)."""
        return self._by_kind.get(scene_kind) or Registry(f"{scene_kind} failure kind")

    def keys(self) -> list[str]:
        return sorted({name for reg in self._by_kind.values() for name in reg.keys()})

    def __iter__(self):
        return iter(self.keys())

    def __contains__(self, name: object) -> bool:
        return any(name in reg for reg in self._by_kind.values())

    def implementations(self) -> list[tuple[str, str, FailureKind]]:
        """``(scene kind, name, implementation)`` for every registered failure."""
        return [(k, n, f) for k, reg in sorted(self._by_kind.items()) for n, f in reg.items()]

    def check(self, name: str) -> None:
        """Raise :class:`ConfigError` if no scene kind implements ``name``."""
        if name not in self:
            known = ", ".join(self.keys()) or "none"
            raise ConfigError(f"unknown failure kind {name!r} (known: {known})")


FAILURES = FailureRegistry()
"""Every scene kind's failure kinds; filled by :mod:`workbench.sim.registry`."""


__all__ = ["FAILURES", "FailureKind", "FailureRegistry", "rng_for"]
