"""What a live session publishes and how it is configured: status, items, helpers.

Split from :mod:`workbench.session.live` so that consumers (the browser app, tests) can import
the small types without the runner machinery.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum
from pathlib import Path
from typing import Any

from workbench.core.errors import WorkbenchError
from workbench.core.types import Detection
from workbench.session.runner import ModelConfig
from workbench.sim import FAILURES, SCENES, Viewable, kind_of

MAX_SPEED = 10.0
"""At this speed (or above) there are no pauses between steps, chunks or motion frames."""
MIN_SPEED = 0.25
"""The slowest pace (four times the normal pauses); a slower one is taken as this."""

BASE_STEP_DELAY_S = 0.6
"""Pause between subgoals during Run at speed 1."""
BASE_CHUNK_DELAY_S = 0.02
"""The offline reasoner's pause between streamed chunks at speed 1."""
BASE_MOTION_INTERVAL_S = 1 / 30
"""Wall-clock time given to each motion frame at speed 1 (30 frames a second)."""


class Status(StrEnum):
    """What the live session is doing; shown in the browser's ``Status`` line."""

    IDLE = "idle"
    PLANNING = "planning"
    READY = "ready"
    RUNNING = "running"
    PAUSED = "paused"
    REPLANNING = "re-planning"
    SUCCEEDED = "succeeded"
    FAILED = "failed"
    UNCONFIRMED = "not confirmed"
    """The plan completed, but its goal was a doubtful reading: success is not claimed."""


ENDED = frozenset({Status.SUCCEEDED, Status.FAILED, Status.UNCONFIRMED})
"""States of an episode that is over."""


def verdict_status(result: dict | None) -> Status:
    """The status an episode's result ends in (``success`` true, false or null)."""
    success = result.get("success") if result else False
    if success is None:
        return Status.UNCONFIRMED
    return Status.SUCCEEDED if success else Status.FAILED


BUSY = frozenset({Status.PLANNING, Status.RUNNING, Status.REPLANNING})
"""States in which the runner thread is working and a new Plan is refused."""


class CommandRefused(WorkbenchError):
    """A command that cannot be carried out now; ``str(e)`` says why, in one line."""


@dataclass(frozen=True)
class StatusChanged:
    """The session's status changed."""

    status: Status
    detail: str = ""
    """One line for the person: the step being executed, why it failed, ..."""
    kind: str = "status"


@dataclass(frozen=True)
class SceneGeometry:
    """What the 3D view draws: the world's mesh parts and its door/drawer joints."""

    parts: list[Any]
    """:class:`workbench.sim.MeshPart`: instance, link, mesh, rgba, position, orientation, visible."""
    joints: list[Any] = field(default_factory=list)
    """:class:`workbench.sim.JointInfo`: instance, name, kind, parent/child link, origin, axis."""
    movable_types: set[str] = field(default_factory=set)
    """Types that can move (pickupable objects); the agent moves too. The rest is fixed."""
    robots: list[Any] = field(default_factory=list)
    """:class:`workbench.sim.RobotView`: a robot drawn from its URDF (instance,
    urdf, position, orientation, joints), moved by ``joints[instance]`` of motion events."""


@dataclass(frozen=True)
class SceneLoaded:
    """A world was built: its id and its geometry for the 3D view (sent once per scene)."""

    scene: str
    geometry: Any
    """Whatever the world offers for drawing (see :func:`scene_geometry`), or ``None``."""
    failures: tuple[str, ...] = ()
    """The failure kinds that apply in this scene (for the Inject dropdown)."""
    record: str | None = None
    """The ALFRED record whose room this world is (its id), or ``None`` for the scene as
    registered."""
    kind: str = "scene"


@dataclass(frozen=True)
class EpisodeOpened:
    """A Plan opened a new episode in its own session directory."""

    session_id: str
    session_dir: Path
    instruction: str
    kind: str = "episode"


@dataclass(frozen=True)
class WorldShown:
    """The world as it is now (after a build, a reset or a step): its parts and maybe a frame."""

    parts: list[Any] | None
    """Every mesh part with its current pose, colour and visibility (see :class:`SceneGeometry`)."""
    rgb: Any = None
    """``(h, w, 3)`` uint8, or ``None`` if the world could not be observed."""
    detections: list[Detection] = field(default_factory=list)
    reset: bool = True
    """True when this follows a reset: the browser clears the episode's panels."""
    wrist: Any = None
    """The wrist camera's frame ``(h, w, 3)`` uint8, for worlds that have one (the tabletop)."""
    kind: str = "world"


@dataclass(frozen=True)
class LiveConfig:
    """How a live session builds its worlds and episodes."""

    scene: str = "kitchen-v1"
    seed: int = 0
    model: ModelConfig = field(default_factory=ModelConfig)
    variant: str = "socratic"
    """The planner a Plan uses unless it names another (an id or a spec, as ``--planner``)."""
    sessions_root: Path | None = None
    """Where episodes are written (``$WORKBENCH_SESSIONS_DIR``, else ``sessions/`` in the current
    directory, when ``None``)."""
    prompts_dir: str | None = None
    """The prompt templates the episodes use (the shipped ones when ``None``)."""
    speed: float = 1.0
    width: int = 320
    height: int = 240
    max_replans: int = 8
    max_retries: int = 2
    alfred: str | None = None
    """An ALFRED-format JSONL file, or an ALFRED directory, whose records the browser offers to
    pick (room, instruction and goal); ``None`` offers none."""
    alfred_split: str | None = None
    """The split of ``alfred`` to read when it is an ALFRED directory (``valid_unseen``)."""
    endpoints: tuple[tuple[str, str], ...] = ()
    """``(name, base URL)`` of the OpenAI-compatible endpoints the browser may switch to
    (``serve --endpoint NAME=URL``), besides the one ``model`` names."""
    allow_browser_endpoints: bool = False
    """Whether the browser may name any base URL (``serve --allow-browser-endpoints``). The key
    is sent only to the command line's endpoints all the same."""

    def offered_endpoints(self) -> dict[str, str]:
        """Name → base URL of every endpoint given on the command line (``default`` for the one
        ``model`` names), in the order given."""
        out: dict[str, str] = {}
        if self.model.base_url:
            out["default"] = self.model.base_url
        for name, url in self.endpoints:
            out[name] = url
        return out

    def trusts(self, base_url: str | None) -> bool:
        """Whether ``base_url`` is one the command line gave (the only ones the key goes to)."""
        if not base_url:
            return False
        wanted = base_url.strip().rstrip("/")
        return any(u.strip().rstrip("/") == wanted for u in self.offered_endpoints().values())

    def offered_planners(self) -> list[str]:
        """The planners the browser may choose: the registered ones and ``variant``."""
        return planner_ids(also=self.variant)


def scene_geometry(world: Viewable) -> SceneGeometry:
    """The world's mesh parts, joints and robots, for the 3D view."""
    return SceneGeometry(
        list(world.meshes()),
        list(world.articulations()),
        set(world.vocabulary().pickupable_types),
        list(world.robots()),
    )


def wrist_frame(world: Viewable) -> Any:
    """The frame of the scene kind's second camera (the tabletop's wrist), if it has one."""
    cameras = kind_of(world.scene_id).cameras
    if len(cameras) < 2:
        return None
    return world.observe(cameras[1]).rgb


def current_parts(world: Viewable) -> list[Any]:
    """Every mesh part with its current pose, colour and visibility."""
    return list(world.meshes())


def failure_kinds() -> list[str]:
    """The registered failure kinds, for the Inject dropdown."""
    return list(FAILURES.keys())


def suite_ids() -> list[str]:
    """The registered task suites (the Evaluate tab's datasets besides an ALFRED file)."""
    from workbench.sim import SUITES

    return list(SUITES.keys())


def scene_ids() -> list[str]:
    """The Scene menu: the hand-made scenes, then ALFRED's floor plans by room type (kitchens,
    living rooms, bedrooms, bathrooms) where their layout files are present."""
    from workbench.sim.household.floorplan import default_floorplans_dir, floor_plans

    plans = floor_plans() if default_floorplans_dir().is_dir() else []
    return list(SCENES.keys()) + plans


def planner_ids(also: str | None = None) -> list[str]:
    """Every registered planner, for the Planner menu (``also``, e.g. a ``--planner`` spec, last)."""
    from workbench.planner.registry import PLANNERS

    ids = PLANNERS.ids()
    return ids + [also] if also and also not in ids else ids


def describe_planner(planner: str) -> str:
    """One line about a planner, for the browser ('' when it cannot be loaded)."""
    from workbench.planner.registry import PLANNERS

    try:
        return PLANNERS.describe(planner)
    except WorkbenchError:
        return ""
