"""A task of a suite: an instruction in a scene, seeded, with the goal that says it succeeded."""

from __future__ import annotations

from dataclasses import dataclass

from workbench.core.types import Goal


@dataclass(frozen=True)
class Task:
    """One suite task. Success: every goal condition of ``goal`` holds at the end."""

    id: str
    task_type: str
    instruction: str
    goal: Goal
    seed: int
    scene: str
    expert: tuple = ()
    """The expert subgoal sequence as ``(action, object, receptacle or None)`` triples, where the
    suite has one (it gives the report its Subgoal ACC)."""
    layout: dict | None = None
    """The environment the episode's world is built from, where the task brings its own (an
    ALFRED record's room: ``room``, ``scene_objects``, ``receptacles``, ``sources``); ``None``
    runs it in the registered scene ``scene`` as it is."""


__all__ = ["Task"]
