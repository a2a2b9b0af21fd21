"""The contract of a scene kind: everything the rest of the workbench needs to know of one.

A scene kind (``household``, ``tabletop``) is a package under :mod:`workbench.sim` with one
:class:`SceneKind` value, registered once in :mod:`workbench.sim.registry` together with the
scene ids of that kind. Code outside the registry never asks which kind a scene is: it looks the
kind up by the scene's id and uses what the kind bundles.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from workbench.core.tasks import Task
from workbench.core.types import Goal, GoalReading, Vocabulary
from workbench.core.world import World
from workbench.sim.failures import FailureKind

GoalReader = Callable[[str, Vocabulary], Goal | GoalReading | None]
"""Reads the goal of a typed instruction from its words and the scene's vocabulary (``None``
when nothing can be read); a :class:`GoalReading` also says when the reading is doubtful."""


@dataclass(frozen=True)
class SceneKind:
    """What one kind of scene bundles."""

    name: str
    """The kind's id, as a scene file's ``kind`` field names it."""
    validate: Callable[[dict[str, Any], Path], Any]
    """The scene-file schema: a file's fields (and its path, for errors) -> a validated spec."""
    build: Callable[..., World]
    """``build(spec, width=, height=)`` -> a world (not yet reset)."""
    actions: tuple[str, ...]
    """The actions the prompts offer the planner."""
    failures: tuple[FailureKind, ...] = ()
    """The failure kinds its worlds implement."""
    read_goal: GoalReader | None = None
    """How a typed instruction's goal is read (``None``: success means the plan completed)."""
    suites: Mapping[str, Callable[[str], list[Task]]] = field(default_factory=dict)
    """Task suites by id; each factory gets the scene id its tasks run in."""
    cameras: tuple[str, ...] = ("ego",)
    """The cameras a world renders, the planner's first; the browser shows the others too."""
    robot: bool = False
    """Whether the browser draws a robot from its URDF (else the world's meshes hold an agent)."""
    fresh_per_episode: bool = False
    """Evaluations build a new world for every episode instead of resetting one (for worlds whose
    physics can carry state from one episode into the next, so that reports do not depend on
    which episodes a worker ran before)."""
    rooms: Callable[..., Any] | None = None
    """For tasks that bring their own room (``Task.layout``): ``rooms(width=, height=)`` -> a
    keeper whose ``get(layout)`` gives a world of that room (not yet reset) and whose ``seed(layout,
    seed)`` the reset seed; ``None`` when the kind builds no rooms from records."""


@dataclass(frozen=True)
class SceneEntry:
    """A registered scene: its file and its kind's name."""

    file: str
    """The shipped file's name without ``.yaml`` (``scenes/<file>.yaml``)."""
    kind: str
    path: Path | None = None
    """A scene file of one's own (absolute), registered at run time; ``None`` for a shipped one."""


__all__ = ["GoalReader", "SceneEntry", "SceneKind"]
