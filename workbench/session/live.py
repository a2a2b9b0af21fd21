"""A live session: one runner thread that owns the world and drives episodes on command.

The browser (or a test) talks to a :class:`LiveSession` only through its command methods
(:meth:`~LiveSession.plan`, :meth:`~LiveSession.step`, :meth:`~LiveSession.run`,
:meth:`~LiveSession.pause`, :meth:`~LiveSession.reset`, :meth:`~LiveSession.inject`, ...).
They check what can be checked at once (an empty instruction, a second Plan while running) and
raise :class:`CommandRefused` with a one-line reason; everything else is put on a queue and
returns immediately. The runner thread is the only thread that touches the world (pybullet) or
waits on a chat model.

The mental model:

- the world is built once per scene and reset by seed at the start of every episode;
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
"""

from __future__ import annotations

import logging
import queue
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from workbench.core.errors import (
    CancelledError,
    ConfigError,
    LLMError,
    PlanParseError,
    PromptError,
    WorkbenchError,
)
from workbench.core.events import Notice
from workbench.session.live_items import (
    BASE_CHUNK_DELAY_S,
    BASE_MOTION_INTERVAL_S,
    BASE_STEP_DELAY_S,
    BUSY,
    MAX_SPEED,
    CommandRefused,
    EpisodeOpened,
    LiveConfig,
    SceneGeometry,
    SceneLoaded,
    Status,
    StatusChanged,
    WorldShown,
    current_parts,
    failure_kinds,
    scene_geometry,
    scene_ids,
    wrist_frame,
)
from workbench.session.runner import (
    EpisodeConfig,
    EpisodeRunner,
    ModelConfig,
    build_model,
    check_instruction,
)

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class _Command:
    name: str
    arg: Any = None
    generation: int = 0


Subscriber = Callable[[Any], None]
WorldFactory = Callable[[str, LiveConfig], Any]


def _comparable(cfg: ModelConfig) -> ModelConfig:
    return cfg.model_copy(update={"chunk_delay_s": 0.0})


def _default_world_factory(scene: str, config: LiveConfig) -> Any:
    from workbench.sim import load_world

    return load_world(scene, width=config.width, height=config.height, seed=config.seed)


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
        self._world_factory = world_factory or _default_world_factory
        self._queue: queue.Queue[_Command] = queue.Queue()
        self._lock = threading.RLock()
        self._subscribers: list[Subscriber] = []
        self._status = Status.IDLE
        self._detail = "starting"
        self._cancel = threading.Event()
        self._generation = 0
        self._plan_pending = False
        self._pause_requested = False
        self._speed = self.config.speed
        self._model_config = self.config.model
        self._scene = self.config.scene
        self._pending_injections: list[str] = []
        self._thread: threading.Thread | None = None
        self._ready = threading.Event()
        self._closed = False
        # Owned by the runner thread:
        self._world: Any = None
        self._model: Any = None
        self._runner: EpisodeRunner | None = None
        self._mode = "idle"
        self._last_motion = 0.0
        self.failures: tuple[str, ...] = ()
        """The failure kinds of the current scene (set when its world is built)."""
        self.geometry: Any = None
        """The current world's geometry (set on the runner thread when the scene is loaded)."""
        self.last_world: WorldShown | None = None
        self.episode: EpisodeOpened | None = None
        """The most recent episode, if any."""

    # -- lifecycle -------------------------------------------------------------------------
    def start(self) -> LiveSession:
        """Start the runner thread; it builds the world and the model, then waits for commands."""
        if self._thread is None:
            self._thread = threading.Thread(target=self._main, name="workbench-runner", daemon=True)
            self._thread.start()
        return self

    def wait_ready(self, timeout: float | None = None) -> bool:
        """Block until the first scene has been loaded (or failed to load)."""
        return self._ready.wait(timeout)

    def close(self, timeout: float = 30.0) -> None:
        """Stop any work, finish the open episode (its log and exports intact), close the world."""
        if self._closed:
            return
        self._closed = True
        self._cancel.set()
        self._queue.put(_Command("close", generation=self._generation))
        if self._thread is not None:
            self._thread.join(timeout)

    def __enter__(self) -> LiveSession:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- observers -------------------------------------------------------------------------
    def subscribe(self, fn: Subscriber) -> Callable[[], None]:
        """Call ``fn(item)`` for every event and status change, from the runner thread."""
        with self._lock:
            self._subscribers.append(fn)

        def unsubscribe() -> None:
            with self._lock:
                if fn in self._subscribers:
                    self._subscribers.remove(fn)

        return unsubscribe

    @property
    def status(self) -> Status:
        return self._status

    @property
    def detail(self) -> str:
        return self._detail

    @property
    def scene(self) -> str:
        return self._scene

    @property
    def speed(self) -> float:
        return self._speed

    @property
    def model_config(self) -> ModelConfig:
        return self._model_config

    @property
    def sessions_root(self) -> Path:
        from workbench.session.log import default_sessions_root

        return (
            Path(self.config.sessions_root)
            if self.config.sessions_root
            else default_sessions_root()
        )

    @property
    def session_dir(self) -> Path | None:
        """The directory of the most recent episode."""
        return self.episode.session_dir if self.episode else None

    def _publish(self, item: Any) -> None:
        with self._lock:
            subscribers = list(self._subscribers)
        for fn in subscribers:
            try:
                fn(item)
            except Exception:  # noqa: BLE001 - a broken subscriber must not stop the runner
                logger.exception("live session subscriber failed")

    def _set_status(self, status: Status, detail: str = "") -> None:
        with self._lock:
            if status == self._status and detail == self._detail:
                return
            self._status = status
            self._detail = detail
        self._publish(StatusChanged(status, detail))

    def _notice(self, message: str, level: str = "warning") -> None:
        """A notice outside an episode's log (or inside it, when an episode is open)."""
        runner = self._runner
        if runner is not None and runner.result is None:
            runner.log.emit(Notice(level=level, message=message))  # type: ignore[arg-type]
        else:
            self._publish(Notice(level=level, message=message))  # type: ignore[arg-type]

    # -- commands (any thread; they never block) ---------------------------------------------
    def _enqueue(self, name: str, arg: Any = None) -> None:
        if self._closed:
            raise CommandRefused("the session is shut down")
        self._queue.put(_Command(name, arg, self._generation))

    def plan(self, instruction: str, model: ModelConfig | None = None) -> None:
        """Open a new episode for ``instruction`` and plan it (self-QA, then the Task Planner).

        Args:
            instruction: what the robot should do.
            model: a backend to switch to first (built on the runner thread; if it cannot be
                built, the Plan stops with a notice and nothing else changes).
        """
        if model is not None:
            self._check_backend(model)
        try:
            text = check_instruction(instruction if isinstance(instruction, str) else "")
        except ConfigError as e:
            raise CommandRefused(str(e)) from None
        with self._lock:
            if self._status in BUSY or self._plan_pending:
                raise CommandRefused(
                    f"already {self._status.value}: wait for it to finish, or press Pause or Reset first"
                )
            self._plan_pending = True
            self._enqueue("plan", (text, model))
        self._set_status(Status.PLANNING, "starting")

    def step(self) -> None:
        """Execute the next subgoal (with re-planning if it fails)."""
        with self._lock:
            self._check_can_execute("Step")
            self._enqueue("step")
        self._set_status(Status.RUNNING, "starting a step")

    def run(self) -> None:
        """Execute subgoals one after another until the episode ends or Pause."""
        with self._lock:
            self._check_can_execute("Run")
            self._enqueue("run")
        self._set_status(Status.RUNNING, "starting")

    def _check_can_execute(self, what: str) -> None:
        st = self._status
        if st in BUSY or self._plan_pending:
            raise CommandRefused(f"already {st.value}: press Pause first")
        if st in (Status.SUCCEEDED, Status.FAILED):
            raise CommandRefused(f"the episode has {st.value}: type an instruction and press Plan")
        if st == Status.IDLE:
            raise CommandRefused(
                f"nothing to {what.lower()} yet: type an instruction and press Plan"
            )

    def pause(self) -> None:
        """Stop after the current subgoal; an LLM call in flight is cancelled."""
        st = self._status
        if st not in BUSY and not self._plan_pending:
            raise CommandRefused(f"nothing is running (status: {st.value})")
        self._pause_requested = True
        self._cancel.set()
        self._enqueue("pause")

    def reset(self) -> None:
        """End the open episode (its log and exports intact) and reset the world by seed."""
        with self._lock:
            self._generation += 1
            self._cancel.set()
            self._plan_pending = False
            self._enqueue("reset")

    def inject(self, kind: str) -> None:
        """Arm a failure kind: it fires at the next subgoal where it applies."""
        kinds = list(self.failures) or failure_kinds()
        if kind not in kinds:
            raise CommandRefused(f"unknown failure {kind!r} (known: {', '.join(kinds)})")
        self._enqueue("inject", kind)

    def set_speed(self, speed: float) -> None:
        """Scale the pauses between steps, streamed chunks and motion frames (1 = normal)."""
        if not speed > 0:
            raise CommandRefused("speed must be positive")
        self._speed = float(speed)
        self._apply_chunk_delay()

    def set_scene(self, scene: str) -> None:
        """Build another scene (the open episode ends)."""
        if self._status in BUSY or self._plan_pending:
            raise CommandRefused(
                f"cannot change the scene while {self._status.value}: press Pause or Reset first"
            )
        known = scene_ids()
        if scene not in known:
            raise CommandRefused(f"unknown scene {scene!r} (known: {', '.join(known)})")
        self._enqueue("scene", scene)

    def set_backend(self, model: ModelConfig) -> None:
        """Use another chat model from the next Plan on (the key comes from the environment)."""
        if self._status in BUSY or self._plan_pending:
            raise CommandRefused(
                f"cannot change the backend while {self._status.value}: press Pause or Reset first"
            )
        self._check_backend(model)
        self._enqueue("backend", model)

    @staticmethod
    def _check_backend(model: ModelConfig) -> None:
        if model.provider == "openai":
            missing = [
                n for n, v in (("base URL", model.base_url), ("model name", model.model)) if not v
            ]
            if missing:
                raise CommandRefused(f"the openai backend needs a {' and a '.join(missing)}")

    # -- runner thread ---------------------------------------------------------------------
    def _chunk_delay(self) -> float:
        return 0.0 if self._speed >= MAX_SPEED else BASE_CHUNK_DELAY_S / self._speed

    def _step_delay(self) -> float:
        return 0.0 if self._speed >= MAX_SPEED else BASE_STEP_DELAY_S / self._speed

    def _motion_interval(self) -> float:
        return 0.0 if self._speed >= MAX_SPEED else BASE_MOTION_INTERVAL_S / self._speed

    def _apply_chunk_delay(self) -> None:
        model = self._model
        if model is not None and hasattr(model, "chunk_delay_s"):
            model.chunk_delay_s = self._chunk_delay()

    def _main(self) -> None:
        try:
            self._load_scene(self._scene)
            self._build_model(self._model_config)
        finally:
            self._ready.set()
        while True:
            timeout = self._step_delay() if self._mode == "run" else None
            try:
                cmd = self._queue.get(timeout=timeout)
            except queue.Empty:
                cmd = None
            if cmd is None:
                if self._mode == "run" and not self._pause_requested:
                    self._do_step(continuing=True)
                continue
            if cmd.name == "close":
                self._shutdown()
                return
            if cmd.generation < self._generation and cmd.name != "reset":
                if cmd.name == "plan":
                    self._plan_pending = False
                continue
            try:
                getattr(self, f"_on_{cmd.name}")(cmd)
            except Exception as e:  # noqa: BLE001 - the runner thread must survive anything
                logger.exception("command %s failed", cmd.name)
                self._fail_episode(f"internal error: {e.__class__.__name__}: {e}")

    def _shutdown(self) -> None:
        self._mode = "idle"
        self._finish_episode("the server stopped")
        if self._world is not None:
            try:
                self._world.close()
            except Exception:  # noqa: BLE001
                logger.exception("closing the world failed")
            self._world = None
        if self._model is not None:
            try:
                self._model.close()
            except Exception:  # noqa: BLE001
                logger.exception("closing the model failed")

    def _load_scene(self, scene: str) -> bool:
        self._set_status(Status.IDLE, f"loading {scene}")
        old = self._world
        try:
            world = self._world_factory(scene, self.config)
        except WorkbenchError as e:
            self._notice(f"cannot load scene {scene}: {e}", "error")
            self._set_status(
                Status.IDLE, "no scene loaded" if old is None else f"still on {self._scene}"
            )
            return False
        if old is not None:
            old.close()
        self._world = world
        self._scene = scene
        self.geometry = scene_geometry(world)
        self.failures = tuple(world.failure_kinds())
        self._publish(SceneLoaded(scene, self.geometry, self.failures))
        world.reset(self.config.seed)
        self._show_world()
        self._set_status(Status.IDLE, f"{scene} loaded")
        return True

    def _show_world(self, reset: bool = True, frame: bool = True) -> None:
        world = self._world
        if world is None:
            return
        try:
            parts = current_parts(world)
        except Exception:  # noqa: BLE001 - the 3D view is nice to have, not essential
            logger.exception("reading the world's meshes failed")
            parts = None
        rgb, detections = None, []
        if frame:
            try:
                obs = world.observe()
                rgb, detections = obs.rgb, list(obs.detections)
            except Exception:  # noqa: BLE001
                logger.exception("observe failed")
        try:
            wrist = wrist_frame(world)
        except Exception:  # noqa: BLE001 - the wrist view is nice to have, not essential
            logger.exception("the wrist camera failed")
            wrist = None
        shown = WorldShown(parts, rgb, detections, reset=reset, wrist=wrist)
        if frame:
            self.last_world = shown
        self._publish(shown)

    def _build_model(self, cfg: ModelConfig) -> bool:
        if cfg.provider == "offline":
            cfg = cfg.model_copy(update={"chunk_delay_s": self._chunk_delay()})
        try:
            model = build_model(cfg)
        except WorkbenchError as e:
            self._notice(f"cannot use backend {cfg.provider}: {e}", "error")
            return False
        if self._model is not None:
            try:
                self._model.close()
            except Exception:  # noqa: BLE001
                logger.exception("closing the model failed")
        self._model = model
        self._model_config = cfg
        return True

    def _on_event(self, event: Any) -> None:
        """Forward an episode event, pacing motion and tracking re-planning."""
        kind = event.kind
        if kind == "motion":
            interval = self._motion_interval()
            if interval > 0:
                wait = self._last_motion + interval - time.perf_counter()
                if 0 < wait <= interval:
                    time.sleep(wait)
            self._last_motion = time.perf_counter()
        elif kind == "subgoal_started":
            self._set_status(Status.RUNNING, f"step {event.index + 1}: {event.subgoal}")
        elif kind == "validity":
            self._set_status(
                Status.REPLANNING, f"step {event.index + 1} failed: checking the frame"
            )
        elif kind == "feedback":
            self._set_status(Status.REPLANNING, f"step {event.index + 1} failed: revising the plan")
        self._publish(event)
        if kind == "subgoal_finished":
            # The world is between steps here: let the 3D view catch up with what changed.
            self._show_world(reset=False, frame=False)

    def _finish_episode(self, reason: str | None = None) -> dict[str, Any] | None:
        runner = self._runner
        if runner is None or runner.result is not None:
            return None
        try:
            return runner.finish(reason)
        except Exception:  # noqa: BLE001 - the log is already on disk; exports may be missing
            logger.exception("finishing the episode failed")
            runner.log.close()
            return None

    def _fail_episode(self, message: str) -> None:
        self._mode = "idle"
        self._notice(message, "error")
        result = self._finish_episode(f"stopped: {message}")
        if result is not None or self._runner is not None:
            self._set_status(Status.FAILED, message)
        else:
            self._set_status(Status.IDLE, message)

    def _on_plan(self, cmd: _Command) -> None:
        self._plan_pending = False
        self._mode = "idle"
        if self._world is None:
            self._notice("no scene is loaded", "error")
            self._set_status(Status.IDLE, "no scene loaded")
            return
        instruction, wanted = cmd.arg
        switch = wanted is not None and _comparable(wanted) != _comparable(self._model_config)
        if switch and not self._build_model(wanted):
            self._set_status(Status.IDLE, "the backend could not be used")
            return
        if self._model is None and not self._build_model(self._model_config):
            self._set_status(Status.IDLE, "no backend")
            return
        self._finish_episode("replaced by a new instruction")
        self._cancel.clear()
        self._apply_chunk_delay()
        cfg = self.config
        episode = EpisodeConfig(
            scene=self._scene,
            seed=cfg.seed,
            instruction=instruction,
            variant=cfg.variant,
            model=self._model_config,
            inject=list(self._pending_injections),
            max_replans=cfg.max_replans,
            max_retries=cfg.max_retries,
            width=cfg.width,
            height=cfg.height,
            prompts_dir=cfg.prompts_dir,
        )
        self._pending_injections.clear()
        try:
            runner = EpisodeRunner(
                episode,
                world=self._world,
                model=self._model,
                sessions_root=self.sessions_root,
                cancel=self._cancel,
            )
        except WorkbenchError as e:
            self._runner = None
            self._notice(str(e), "error")
            self._set_status(Status.IDLE, str(e))
            return
        self._runner = runner
        runner.log.subscribe(self._on_event)
        self.episode = EpisodeOpened(runner.log.session_id, runner.session_dir, episode.instruction)
        self._publish(self.episode)
        self._set_status(Status.PLANNING, "self-questioning")
        try:
            runner.start()
            self._show_world(reset=False)
            runner.plan()
        except (LLMError, PlanParseError, PromptError) as e:
            self._fail_episode(str(e))
            return
        except CancelledError:
            self._mode = "idle"
            stopped = "planning stopped by the person"
            self._notice(stopped, "warning")
            self._finish_episode(stopped)
            self._set_status(Status.IDLE, stopped)
            return
        plan = runner.loop.state.plan if runner.loop else None
        n = len(plan.subgoals) if plan else 0
        self._set_status(Status.READY, f"{n} subgoals planned: press Step or Run")

    def _on_step(self, cmd: _Command) -> None:
        if self._pause_requested or not self._can_execute("Step"):
            return
        self._cancel.clear()
        self._mode = "idle"
        self._do_step(continuing=False)

    def _on_run(self, cmd: _Command) -> None:
        if self._pause_requested or not self._can_execute("Run"):
            return
        self._cancel.clear()
        self._mode = "run"
        self._set_status(Status.RUNNING, "running")
        self._do_step(continuing=True)

    def _can_execute(self, what: str) -> bool:
        runner = self._runner
        if runner is None or runner.loop is None or runner.loop.state.plan is None:
            self._notice(f"nothing to {what.lower()}: type an instruction and press Plan")
            self._set_status(Status.IDLE, "nothing planned")
            return False
        if runner.result is not None:
            self._notice("the episode is over: type an instruction and press Plan")
            ok = bool(runner.result.get("success"))
            self._set_status(
                Status.SUCCEEDED if ok else Status.FAILED, runner.result["stop_reason"]
            )
            return False
        return True

    def _do_step(self, continuing: bool) -> None:
        runner = self._runner
        if runner is None or runner.result is not None:
            self._mode = "idle"
            return
        try:
            more = runner.step()
        except (LLMError, PlanParseError, PromptError) as e:
            self._fail_episode(str(e))
            return
        except CancelledError:
            self._mode = "idle"
            self._set_status(
                Status.PAUSED, "paused while re-planning: Step or Run tries the failed step again"
            )
            return
        if not more:
            self._mode = "idle"
            result = self._finish_episode()
            ok = bool(result and result["success"])
            reason = result["stop_reason"] if result else "finished"
            self._set_status(Status.SUCCEEDED if ok else Status.FAILED, reason)
            return
        st = runner.loop.state if runner.loop else None
        total = len(st.plan.subgoals) if st and st.plan else 0
        done = st.index if st else 0
        detail = f"{done}/{total} subgoals done"
        if self._mode == "run" and continuing:
            self._set_status(Status.RUNNING, detail)
        else:
            self._set_status(Status.READY, detail + ": press Step or Run")

    def _on_pause(self, cmd: _Command) -> None:
        was_running = self._mode == "run" or self._status in BUSY
        self._mode = "idle"
        self._pause_requested = False
        self._cancel.clear()
        if self._runner is not None and self._runner.result is None and was_running:
            self._set_status(Status.PAUSED, "paused: press Step or Run to continue")

    def _on_reset(self, cmd: _Command) -> None:
        self._mode = "idle"
        self._pause_requested = False
        self._finish_episode("reset by the person")
        self._runner = None
        self._cancel.clear()
        if self._world is not None:
            self._world.reset(self.config.seed)
            self._show_world(reset=True)
        self._set_status(Status.IDLE, "reset")

    def _on_inject(self, cmd: _Command) -> None:
        runner = self._runner
        if runner is not None and runner.result is None and runner.loop is not None:
            try:
                runner.inject(cmd.arg)
            except WorkbenchError as e:
                self._notice(str(e))
                return
            self._notice(f"{cmd.arg} armed: it fires at the next subgoal where it applies", "info")
        else:
            self._pending_injections.append(cmd.arg)
            self._notice(f"{cmd.arg} armed for the next episode", "info")

    def _on_scene(self, cmd: _Command) -> None:
        self._mode = "idle"
        self._finish_episode("the scene was changed")
        self._runner = None
        self._load_scene(cmd.arg)

    def _on_backend(self, cmd: _Command) -> None:
        cfg: ModelConfig = cmd.arg
        if self._build_model(cfg):
            self._notice(
                f"backend {cfg.provider}{'/' + cfg.model if cfg.model else ''}: used from the next Plan",
                "info",
            )


__all__ = [
    "BUSY",
    "CommandRefused",
    "EpisodeOpened",
    "LiveConfig",
    "LiveSession",
    "SceneGeometry",
    "SceneLoaded",
    "Status",
    "StatusChanged",
    "WorldShown",
]
