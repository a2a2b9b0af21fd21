"""A live session: one runner thread that owns the world and drives episodes on command.

The browser (or a test) talks to a :class:`LiveSession` only through its command methods
(:meth:`~LiveSession.plan`, :meth:`~LiveSession.step`, :meth:`~LiveSession.run`,
:meth:`~LiveSession.pause`, :meth:`~LiveSession.reset`, :meth:`~LiveSession.inject`, ...).
They check what can be checked at once (an empty instruction, a second Plan while running) and
raise :class:`CommandRefused` with a one-line reason; everything else is put on a queue and
returns immediately. The runner thread is the only thread that touches the world (pybullet) or
waits on a chat model.

The mental model:

- the world is built once per scene and reset by seed at the start of every episode; picking
  an ALFRED record (:meth:`~LiveSession.pick_record`) builds that record's room instead, reset
  by the record's seed, and a Plan of the record's instruction is scored by the record's goal;
- each Plan opens a new episode (an :class:`~workbench.session.runner.EpisodeRunner` with its
  own session directory); Step and Run execute its subgoals; Reset ends it;
- subscribers receive every event of the current episode (including the live-only
  ``llm_chunk`` and ``motion``), plus the session's own items: :class:`StatusChanged`,
  :class:`SceneLoaded`, :class:`EpisodeOpened`, :class:`WorldShown`, and :class:`Notice`
  events that belong to no episode (``seq == 0``);
- Pause and Reset set the runner's cancel event, so an LLM call in flight stops at its next
  chunk; the episode's log stays intact and a stopped episode still writes its exports.

Subscribers are called from the runner thread and must return quickly (the browser app hands
each item to its own render thread).

This module is the session's public surface; behind it are the command queue and the checks made
on the caller's thread (:mod:`.live_commands`), the runner thread that drives the episodes
(:mod:`.live_driver`) with the world and model it holds (:mod:`.live_world`), the fan-out to
subscribers (:mod:`.live_fanout`), and the items and configuration (:mod:`.live_items`).
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from pathlib import Path

from workbench.core.errors import ConfigError
from workbench.session.alfred_records import AlfredRecord, load_records, record_task
from workbench.session.live_commands import (
    AFTER_PLAN,
    Controls,
    check_backend,
    check_can_change,
    check_can_execute,
    check_can_pause,
    check_can_plan,
    clamp_speed,
)
from workbench.session.live_driver import EpisodeDriver
from workbench.session.live_fanout import Fanout, Subscriber
from workbench.session.live_items import (
    BUSY,
    ENDED,
    MAX_SPEED,
    MIN_SPEED,
    CommandRefused,
    EpisodeOpened,
    LiveConfig,
    SceneGeometry,
    SceneLoaded,
    Status,
    StatusChanged,
    WorldShown,
    describe_planner,
    failure_kinds,
    planner_ids,
    scene_ids,
)
from workbench.session.live_world import WorldFactory, default_world_factory
from workbench.session.runner import ModelConfig, check_instruction


class LiveSession:
    """The one live session a ``workbench serve`` process drives.

    Args:
        config: scene, model, variant and where sessions go.
        world_factory: builds a world for a scene id (``workbench.sim.load_world`` by default).
    """

    def __init__(
        self, config: LiveConfig | None = None, world_factory: WorldFactory | None = None
    ) -> None:
        self.config = config or LiveConfig()
        self._lock = threading.RLock()
        self._fanout = Fanout(self._lock)
        self._controls = Controls(self.config.speed)
        self._driver = EpisodeDriver(
            self.config, world_factory or default_world_factory, self._controls, self._fanout
        )
        self._thread: threading.Thread | None = None
        self._ready = threading.Event()
        self.alfred_records: list[AlfredRecord] = []
        """The records of ``config.alfred`` (empty when there is none or it cannot be read)."""
        self.alfred_error: str | None = None
        """Why ``config.alfred`` could not be read, in one line (the session runs without it)."""
        self.alfred_skipped: list[str] = []
        """The trajectories of an ALFRED directory that gave no record, one line each."""
        if self.config.alfred:
            try:
                self.alfred_records = load_records(
                    self.config.alfred, split=self.config.alfred_split, skipped=self.alfred_skipped
                )
            except ConfigError as e:
                self.alfred_error = str(e)

    # -- lifecycle -------------------------------------------------------------------------
    def start(self) -> LiveSession:
        """Start the runner thread; it builds the world and the model, then waits for commands."""
        if self._thread is None:
            self._thread = threading.Thread(
                target=self._driver.run_forever,
                args=(self._ready,),
                name="workbench-runner",
                daemon=True,
            )
            self._thread.start()
        return self

    def wait_ready(self, timeout: float | None = None) -> bool:
        """Block until the first scene has been loaded (or failed to load)."""
        return self._ready.wait(timeout)

    def close(self, timeout: float = 30.0) -> None:
        """Stop any work, finish the open episode (its log and exports intact), close the world."""
        if not self._controls.close():
            return
        if self._thread is not None:
            self._thread.join(timeout)

    def __enter__(self) -> LiveSession:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- observers -------------------------------------------------------------------------
    def subscribe(self, fn: Subscriber) -> Callable[[], None]:
        """Call ``fn(item)`` for every event and status change, from the runner thread."""
        return self._fanout.subscribe(fn)

    @property
    def status(self) -> Status:
        return self._fanout.status

    @property
    def detail(self) -> str:
        return self._fanout.detail

    @property
    def scene(self) -> str:
        return self._driver.host.scene

    @property
    def speed(self) -> float:
        return self._controls.speed

    @property
    def model_config(self) -> ModelConfig:
        return self._driver.host.model_config

    @property
    def sessions_root(self) -> Path:
        return self._driver.sessions_root

    @property
    def failures(self) -> tuple[str, ...]:
        """The failure kinds of the current scene (set when its world is built)."""
        return self._driver.host.failures

    @property
    def geometry(self) -> SceneGeometry | None:
        """The current world's geometry (set on the runner thread when the scene is loaded)."""
        return self._driver.host.geometry

    @property
    def last_world(self) -> WorldShown | None:
        return self._driver.host.last_world

    @property
    def record(self) -> str | None:
        """The id of the ALFRED record whose room is loaded, if one is."""
        task = self._driver.host.task
        return task.id if task is not None else None

    @property
    def episode(self) -> EpisodeOpened | None:
        """The most recent episode, if any."""
        return self._driver.episode

    @property
    def session_dir(self) -> Path | None:
        """The directory of the most recent episode."""
        return self.episode.session_dir if self.episode else None

    # -- commands (any thread; they never block) ---------------------------------------------
    def plan(
        self, instruction: str, model: ModelConfig | None = None, planner: str | None = None
    ) -> None:
        """Open a new episode for ``instruction`` and plan it (self-QA, then the Task Planner).

        Args:
            instruction: what the robot should do.
            model: a backend to switch to first (built on the runner thread; if it cannot be
                built, the Plan stops with a notice and nothing else changes).
            planner: the planner for this episode (a registered id or a spec); the
                configured one (``config.variant``) when omitted.
        """
        if model is not None:
            check_backend(model)
            self._check_endpoint(model)
        if planner is not None:
            offered = self.config.offered_planners()
            if planner not in offered:
                raise CommandRefused(
                    f"planner {str(planner)[:80]!r} is not offered (offered: {', '.join(offered)})"
                )
        try:
            text = check_instruction(instruction if isinstance(instruction, str) else "")
        except ConfigError as e:
            raise CommandRefused(str(e)) from None
        c = self._controls
        with self._lock:
            check_can_plan(self.status, c.plan_pending)
            c.plan_pending = True
            c.put("plan", (text, model, planner))
        self._fanout.set_status(Status.PLANNING, "starting")

    def step(self) -> None:
        """Execute the next subgoal (with re-planning if it fails)."""
        with self._lock:
            check_can_execute(self.status, self._controls.plan_pending, "Step")
            self._controls.put("step")
        self._fanout.set_status(Status.RUNNING, "starting a step")

    def run(self, instruction: str | None = None, model: ModelConfig | None = None) -> None:
        """Execute subgoals one after another until the episode ends or Pause.

        Pressed while a plan is being made, it runs that plan once it is ready. Given an
        ``instruction`` (what is typed) that nothing has been planned for yet, it plans it
        first (with ``model``, as :meth:`plan`) and then runs.
        """
        c = self._controls
        with self._lock:
            if self.status == Status.PLANNING or c.plan_pending:
                c.put("run", AFTER_PLAN)  # commands are taken in order: after the plan
                return
            fresh = instruction is not None and self._unplanned(instruction)
            if not fresh:
                check_can_execute(self.status, c.plan_pending, "Run")
                c.put("run")
        if fresh:
            assert instruction is not None
            self.plan(instruction, model=model)
            c.put("run", AFTER_PLAN)
            return
        self._fanout.set_status(Status.RUNNING, "starting")

    def _unplanned(self, instruction: str) -> bool:
        """Whether Run with ``instruction`` typed must plan it first: nothing is planned, the
        episode is over, or a plan is ready for another instruction."""
        if self.status == Status.IDLE or self.status in ENDED:
            return bool(instruction.strip())
        planned = self.episode.instruction if self.episode else ""
        return self.status == Status.READY and " ".join(instruction.split()) != " ".join(
            planned.split()
        )

    def set_goal(self, text: str) -> None:
        """Judge the open episode by the goal the person typed (``""`` removes the goal).

        ``text`` is in the grammar of ``run --goal`` (:func:`workbench.session.goals.parse_goal`);
        a malformed one is refused with the reason.
        """
        from workbench.session.goals import parse_goal

        text = text if isinstance(text, str) else ""
        try:
            goal = parse_goal(text) if text.strip() else None
        except ConfigError as e:
            raise CommandRefused(str(e)) from None
        self._controls.put("goal", goal)

    def pause(self) -> None:
        """Stop after the current subgoal; an LLM call in flight is cancelled."""
        c = self._controls
        check_can_pause(self.status, c.plan_pending)
        c.pause_requested = True
        c.cancel.set()
        c.put("pause")

    def reset(self) -> None:
        """End the open episode (its log and exports intact) and reset the world by seed."""
        c = self._controls
        with self._lock:
            c.generation += 1
            c.cancel.set()
            c.plan_pending = False
            c.put("reset")

    def inject(self, kind: str) -> None:
        """Arm a failure kind: it fires at the next subgoal where it applies."""
        kinds = list(self.failures) or failure_kinds()
        if kind not in kinds:
            raise CommandRefused(f"unknown failure {kind!r} (known: {', '.join(kinds)})")
        self._controls.put("inject", kind)

    def set_speed(self, speed: float) -> None:
        """Scale the pauses between steps, streamed chunks and motion frames (1 = normal).

        Taken within [:data:`MIN_SPEED`, :data:`MAX_SPEED`]; a number outside is clamped.
        """
        self._controls.speed = clamp_speed(speed)
        self._driver.host.apply_chunk_delay()

    def set_scene(self, scene: str) -> None:
        """Build another scene (the open episode ends)."""
        check_can_change(self.status, self._controls.plan_pending, "scene")
        known = scene_ids()
        if scene not in known:
            raise CommandRefused(f"unknown scene {scene!r} (known: {', '.join(known)})")
        self._controls.put("scene", scene)

    def pick_record(self, index: int) -> None:
        """Build the room of ALFRED record ``index`` of ``config.alfred`` (the open episode ends).

        The record's instruction is for the caller to offer (the Run panel fills its box with
        it); a Plan of that instruction is scored by the record's goal.
        """
        check_can_change(self.status, self._controls.plan_pending, "record")
        records = self.alfred_records
        if not records:
            raise CommandRefused(self.alfred_error or "no ALFRED records (serve --alfred FILE)")
        if not 0 <= index < len(records):
            raise CommandRefused(
                f"record index {index} is out of range (the file has {len(records)})"
            )
        try:
            task = record_task(records[index])
        except ConfigError as e:
            raise CommandRefused(str(e)) from None
        self._controls.put("record", task)

    def set_backend(self, model: ModelConfig) -> None:
        """Use another chat model from the next Plan on (the key comes from the environment)."""
        check_can_change(self.status, self._controls.plan_pending, "backend")
        check_backend(model)
        self._check_endpoint(model)
        self._controls.put("backend", model)

    def _check_endpoint(self, model: ModelConfig) -> None:
        """A base URL the command line did not give is refused, unless the session allows any
        (``serve --allow-browser-endpoints``); the key goes only to those it gave."""
        if model.provider != "openai" or self.config.allow_browser_endpoints:
            return
        if not self.config.trusts(model.base_url):
            offered = ", ".join(self.config.offered_endpoints()) or "none"
            raise CommandRefused(
                "that endpoint was not given on the command line "
                f"(offered: {offered}; serve --endpoint NAME=URL adds one)"
            )


__all__ = [
    "BUSY",
    "ENDED",
    "MAX_SPEED",
    "MIN_SPEED",
    "CommandRefused",
    "EpisodeOpened",
    "LiveConfig",
    "LiveSession",
    "SceneGeometry",
    "SceneLoaded",
    "Status",
    "StatusChanged",
    "WorldShown",
    "describe_planner",
    "planner_ids",
]
