"""An episode's motion, rebuilt from its recording: what a 3D replay of it draws.

A session's log keeps what the planner and the world did, not where everything was at each
moment (motion frames are published live and not persisted: at 30 Hz of the episode clock they
would outweigh the rest of the log). :func:`record_motion` gets them back the way
``workbench replay`` checks a session: it rebuilds the recorded world (scene and seed), answers
every model call from the recording, runs the episode again and listens to it. What it hears is
an :class:`EpisodeMotion`: the scene's geometry as it was reset, then a timeline of motion
frames (bodies and joints), the subgoals as they start and finish (with the world's parts after
each, so that sliced pieces appear and removed objects vanish), injected failures and the
outcome. Whether the rebuilt episode did exactly what the recording did is reported with it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from workbench.core.errors import ConfigError, WorkbenchError
from workbench.core.events import (
    EpisodeFinished,
    FailureInjected,
    Motion,
    SessionStarted,
    SubgoalFinished,
    SubgoalStarted,
)
from workbench.session.export import read_session
from workbench.session.live_items import SceneGeometry, current_parts, scene_geometry
from workbench.session.replay import replay_session

FRAME_DT = 1.0 / 30.0
"""Episode time between two motion frames (the movers report them at 30 Hz of the episode
clock)."""


@dataclass(frozen=True)
class Frame:
    """One motion frame: where the bodies are and how far the joints are open."""

    bodies: dict[str, tuple[tuple[float, ...], tuple[float, ...]]]
    """Instance -> (position, quaternion xyzw)."""
    joints: dict[str, dict[str, float]]
    """Instance -> joint name -> position (doors, drawers, the arm)."""
    target: str | None = None
    """The instance the current subgoal acts on."""


@dataclass(frozen=True)
class StepStarted:
    """A subgoal began."""

    number: int
    """1-based count of executions so far (redos and re-planned steps count too)."""
    subgoal: str
    attempt: int = 1


@dataclass(frozen=True)
class StepFinished:
    """A subgoal ended; ``parts`` is the world as it is after it."""

    number: int
    subgoal: str
    success: bool
    reason: str | None
    """The simulator's reason for a failure (the person sees it; the planner does not)."""
    parts: list[Any] = field(default_factory=list)
    """:class:`workbench.sim.MeshPart` of every part, with pose, colour and visibility."""


@dataclass(frozen=True)
class Injected:
    """A failure was injected during the step that just ran."""

    kind: str
    detail: str


@dataclass(frozen=True)
class Ended:
    """The episode ended."""

    success: bool
    stop_reason: str


TimelineItem = Frame | StepStarted | StepFinished | Injected | Ended


@dataclass
class EpisodeMotion:
    """What a 3D replay of one session shows, in the order it happened."""

    session_id: str
    scene: str
    instruction: str
    geometry: SceneGeometry
    """The world's parts, joints and robots as it was reset for the episode."""
    timeline: list[TimelineItem] = field(default_factory=list)
    identical: bool = True
    """Whether the rebuilt episode did what the recording did (steps, plan, outcome, calls)."""
    divergence: str | None = None
    """The first difference, when it did not."""
    notes: list[str] = field(default_factory=list)
    """How the recording was read, where a person should know (a torn ``session.json``)."""

    @property
    def frames(self) -> int:
        return sum(1 for item in self.timeline if isinstance(item, Frame))


class _Listener:
    """Collects the rebuilt episode's events into a timeline; runs in the runner's thread."""

    def __init__(self, world: Any) -> None:
        self.world = world
        self.timeline: list[TimelineItem] = []
        self._steps = 0

    def __call__(self, event: Any) -> None:
        if isinstance(event, Motion):
            self.timeline.append(
                Frame(
                    {k: (tuple(p), tuple(q)) for k, (p, q) in event.bodies.items()},
                    {k: dict(v) for k, v in event.joints.items()},
                    event.target,
                )
            )
        elif isinstance(event, SubgoalStarted):
            self._steps += 1
            self.timeline.append(StepStarted(self._steps, str(event.subgoal), event.attempt))
        elif isinstance(event, SubgoalFinished):
            self.timeline.append(
                StepFinished(
                    self._steps,
                    str(event.subgoal),
                    event.success,
                    event.reason,
                    current_parts(self.world),
                )
            )
        elif isinstance(event, FailureInjected):
            self.timeline.append(Injected(event.failure.kind, event.failure.detail))
        elif isinstance(event, EpisodeFinished):
            self.timeline.append(Ended(event.success, event.stop_reason))


def record_motion(source: str | Path, planner: str | None = None) -> EpisodeMotion:
    """Rebuild the episode recorded at ``source`` and collect its motion.

    Args:
        source: A session directory or its ``session.json``.
        planner: The planner the person chose instead of the recorded one; without it the
            recorded planner must be a registered id (nothing a session names is imported).

    Raises:
        ConfigError: ``source`` is not a readable session, its world cannot be rebuilt, or its
            planner is not a registered id and ``planner`` is not given.
    """
    from workbench.session.replay import episode_config_from_session
    from workbench.session.runner import build_world

    path = Path(source).expanduser()
    if not path.exists():
        raise ConfigError(f"no session at {path}")
    export, _ = read_session(path)  # the replay below reads it again, and says how
    start = next((e for e in export.events if isinstance(e, SessionStarted)), None)
    if start is None or not start.config:
        raise ConfigError(f"{path}: no session_started event, so nothing to rebuild")
    config = start.config
    scene = str(config.get("scene", ""))
    rebuilt = episode_config_from_session(config, path, planner=planner)
    try:
        world = build_world(rebuilt)
    except WorkbenchError as e:
        raise ConfigError(f"{path}: the recorded scene cannot be rebuilt ({e})") from None
    try:
        world.reset(int(config.get("seed", 0)))
        geometry = scene_geometry(world)
        listener = _Listener(world)
        report = replay_session(path, world=world, subscriber=listener, planner=planner)
    finally:
        world.close()
    first = report.first
    return EpisodeMotion(
        session_id=export.session_id,
        scene=scene,
        instruction=str(config.get("instruction", "")),
        geometry=geometry,
        timeline=listener.timeline,
        identical=report.identical,
        divergence=first.message if first is not None else None,
        notes=report.notes,
    )


__all__ = [
    "FRAME_DT",
    "Ended",
    "EpisodeMotion",
    "Frame",
    "Injected",
    "StepFinished",
    "StepStarted",
    "TimelineItem",
    "record_motion",
]
