"""The small protocol through which the planner and the runner reach a simulated world.

The planner sees only :meth:`World.vocabulary`, :meth:`World.observe` and the success bit of
:meth:`World.execute`; the runner additionally reads :class:`Outcome.reason` (to log it for the
person), final object states and goal reports.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol, runtime_checkable

from workbench.core.types import (
    Goal,
    GoalReport,
    InjectedFailure,
    ObjectState,
    Observation,
    Outcome,
    Subgoal,
    Vocabulary,
)


@dataclass
class MotionFrame:
    """Poses of everything that moves, sampled while the world steps physics (for the browser)."""

    t: float
    """Simulated seconds since the episode started."""
    bodies: dict[str, tuple[tuple[float, float, float], tuple[float, float, float, float]]]
    """Instance id -> (position xyz, quaternion xyzw) for every movable body (objects, agent)."""
    joints: dict[str, dict[str, float]] = field(default_factory=dict)
    """Instance id -> joint name -> position, for articulated furniture and robots."""
    target: str | None = None
    """The instance the current subgoal acts on, for highlighting."""


MotionCallback = Callable[[MotionFrame], None]


@runtime_checkable
class World(Protocol):
    """A built scene that resets by seed and executes subgoals."""

    scene_id: str

    def vocabulary(self) -> Vocabulary: ...

    def reset(self, seed: int) -> None: ...

    def observe(self) -> Observation: ...

    def execute(self, subgoal: Subgoal, on_motion: MotionCallback | None = None) -> Outcome: ...

    def arm_failure(self, kind: str, at_step: int | None = None) -> None:
        """Arm a registered failure kind: at execution ``at_step`` or at the first that applies."""
        ...

    def failure_kinds(self) -> list[str]:
        """The registered failure kinds that make sense in this scene."""
        ...

    def object_states(self, touched_only: bool = False) -> list[ObjectState]: ...

    def evaluate(self, goal: Goal) -> GoalReport: ...

    def snapshot(self) -> Any: ...

    def restore(self, snap: Any) -> None: ...

    def close(self) -> None: ...


__all__ = ["InjectedFailure", "MotionCallback", "MotionFrame", "World"]
