"""A live session's runner thread: it takes the queued commands and drives the episodes.

:class:`EpisodeDriver` takes commands off the queue of :class:`~.live_commands.Controls` one
at a time and carries them out: it opens an :class:`~workbench.session.runner.EpisodeRunner`
per Plan, executes its subgoals on Step and Run, and ends it on Reset, a new Plan, a scene
change, a picked ALFRED record or shutdown. With the :class:`~.live_world.WorldHost` it owns,
it is the only code that touches the world (pybullet) or waits on a chat model; it reports
everything through the session's :class:`~.live_fanout.Fanout`: the episode's events (motion
paced to the speed), the session's own items and the status.
"""

from __future__ import annotations

import logging
import queue
import threading
import time
from pathlib import Path
from typing import Any

from workbench.core.errors import (
    CancelledError,
    LLMError,
    PlanParseError,
    PromptError,
    WorkbenchError,
)
from workbench.core.events import Notice
from workbench.session.live_commands import AFTER_PLAN, Command, Controls
from workbench.session.live_fanout import Fanout
from workbench.session.live_items import (
    BUSY,
    EpisodeOpened,
    LiveConfig,
    Status,
    verdict_status,
)
from workbench.session.live_world import WorldFactory, WorldHost
from workbench.session.runner import EpisodeConfig, EpisodeRunner, ModelConfig

logger = logging.getLogger(__name__)


def _comparable(cfg: ModelConfig) -> ModelConfig:
    return cfg.model_copy(update={"chunk_delay_s": 0.0})


class EpisodeDriver:
    """Everything the runner thread owns, and the handlers of the commands it takes.

    Args:
        config: The session's configuration.
        world_factory: Builds a world for a scene id.
        controls: The command queue and the flags shared with the command methods.
        fanout: Where items and status changes go.
    """

    def __init__(
        self, config: LiveConfig, world_factory: WorldFactory, controls: Controls, fanout: Fanout
    ) -> None:
        self.config = config
        self._controls = controls
        self._fanout = fanout
        self._runner: EpisodeRunner | None = None
        self.host = WorldHost(config, world_factory, controls, fanout, self._notice)
        """The world and the chat model."""
        self.episode: EpisodeOpened | None = None
        """The most recent episode, if any."""
        self._mode = "idle"
        self._last_motion = 0.0
        self._pending_injections: list[str] = []

    @property
    def sessions_root(self) -> Path:
        from workbench.session.log import default_sessions_root

        return (
            Path(self.config.sessions_root)
            if self.config.sessions_root
            else default_sessions_root()
        )

    # -- the loop --------------------------------------------------------------------------
    def run_forever(self, ready: threading.Event) -> None:
        """The runner thread: build the first scene and model, then take commands until close.

        It never dies of an exception: one that escapes a command (or a step of Run) ends the
        open episode with the reason, its log and exports written, and the loop goes on.
        """
        try:
            self.host.load_scene(self.host.scene)
            self.host.build_model(self.host.model_config)
        except Exception:  # noqa: BLE001 - said as a notice; the session serves on
            logger.exception("building the first scene failed")
        finally:
            ready.set()
        while True:
            try:
                if self._take_one():
                    return
            except Exception as e:  # noqa: BLE001 - the runner thread must survive anything
                logger.exception("the runner failed")
                try:
                    self._fail_episode(f"internal error: {e.__class__.__name__}: {e}")
                except Exception:  # noqa: BLE001
                    logger.exception("ending the episode after an internal error failed")
                    self._mode = "idle"

    def _take_one(self) -> bool:
        """Take and carry out one command (or one step of Run); ``True`` once closed."""
        c = self._controls
        timeout = c.step_delay() if self._mode == "run" else None
        try:
            cmd = c.queue.get(timeout=timeout)
        except queue.Empty:
            cmd = None
        if cmd is None:
            if self._mode == "run" and not c.pause_requested:
                self._do_step(continuing=True)
            return False
        c.taken(cmd)
        if cmd.name == "close":
            self._shutdown()
            return True
        if c.is_stale(cmd):
            if cmd.name == "plan":
                c.plan_pending = False
            return False
        getattr(self, f"_on_{cmd.name}")(cmd)
        return False

    def _set_status(self, status: Status, detail: str = "") -> None:
        self._fanout.set_status(status, detail)

    def _notice(self, message: str, level: str = "warning") -> None:
        """A notice outside an episode's log (or inside it, when an episode is open)."""
        runner = self._runner
        if runner is not None and runner.result is None:
            runner.log.emit(Notice(level=level, message=message))  # type: ignore[arg-type]
        else:
            self._fanout.publish(Notice(level=level, message=message))  # type: ignore[arg-type]

    def _shutdown(self) -> None:
        self._mode = "idle"
        self._finish_episode("the server stopped")
        self.host.close()

    # -- the episode -----------------------------------------------------------------------
    def _on_event(self, event: Any) -> None:
        """Forward an episode event, pacing motion and tracking re-planning."""
        kind = event.kind
        if kind == "motion":
            interval = self._controls.motion_interval()
            if interval > 0:
                wait = self._last_motion + interval - time.perf_counter()
                if 0 < wait <= interval:
                    self._controls.cancel.wait(wait)  # Pause and Reset cut it short
            self._last_motion = time.perf_counter()
        elif kind == "subgoal_started":
            self._set_status(Status.RUNNING, f"step {event.index + 1}: {event.subgoal}")
        elif kind == "validity":
            self._set_status(
                Status.REPLANNING, f"step {event.index + 1} failed: checking the frame"
            )
        elif kind == "feedback":
            self._set_status(Status.REPLANNING, f"step {event.index + 1} failed: revising the plan")
        self._fanout.publish(event)
        if kind == "subgoal_finished":
            # The world is between steps here: let the 3D view catch up with what changed.
            self.host.show(reset=False, frame=False)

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

    def _on_plan(self, cmd: Command) -> None:
        self._controls.plan_pending = False
        self._mode = "idle"
        if self.host.world is None:
            self._notice("no scene is loaded", "error")
            self._set_status(Status.IDLE, "no scene loaded")
            return
        instruction, wanted, planner = cmd.arg
        switch = wanted is not None and _comparable(wanted) != _comparable(self.host.model_config)
        if switch and not self.host.build_model(wanted):
            self._set_status(Status.IDLE, "the backend could not be used")
            return
        if self.host.model is None and not self.host.build_model(self.host.model_config):
            self._set_status(Status.IDLE, "no backend")
            return
        self._finish_episode("replaced by a new instruction")
        self._controls.cancel.clear()
        self.host.apply_chunk_delay()
        cfg = self.config
        task = self.host.task
        # A picked record's goal scores the episode while its instruction is the one planned;
        # the planner is given the instruction only, as for any typed instruction.
        if task is not None and " ".join(task.instruction.split()) != instruction:
            task = None
        episode = EpisodeConfig(
            scene=self.host.scene,
            seed=self.host.seed,
            room=task.layout if task is not None else None,
            instruction=instruction,
            task_id=task.id if task is not None else None,
            goal=task.goal if task is not None else None,
            goal_source="alfred" if task is not None else None,
            variant=planner or cfg.variant,
            model=self.host.model_config,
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
                world=self.host.world,
                model=self.host.model,
                sessions_root=self.sessions_root,
                cancel=self._controls.cancel,
            )
        except WorkbenchError as e:
            self._runner = None
            self._notice(str(e), "error")
            self._set_status(Status.IDLE, str(e))
            return
        self._runner = runner
        runner.log.subscribe(self._on_event)
        self.episode = EpisodeOpened(runner.log.session_id, runner.session_dir, episode.instruction)
        self._fanout.publish(self.episode)
        self._set_status(Status.PLANNING, "self-questioning")
        try:
            runner.start()
            self.host.show(reset=False)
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

    def _on_step(self, cmd: Command) -> None:
        if self._controls.pause_requested or not self._can_execute("Step"):
            return
        self._controls.cancel.clear()
        self._mode = "idle"
        self._do_step(continuing=False)

    def _on_run(self, cmd: Command) -> None:
        runner = self._runner
        if cmd.arg == AFTER_PLAN and (
            runner is None
            or runner.loop is None
            or runner.loop.state.plan is None
            or runner.result is not None
        ):
            return  # the plan it waited for did not come (failed or stopped): nothing to run
        if self._controls.pause_requested or not self._can_execute("Run"):
            return
        self._controls.cancel.clear()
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
            self._set_status(verdict_status(runner.result), _verdict_detail(runner.result))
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
            self._set_status(verdict_status(result), _verdict_detail(result))
            return
        st = runner.loop.state if runner.loop else None
        total = len(st.plan.subgoals) if st and st.plan else 0
        done = st.index if st else 0
        detail = f"{done}/{total} subgoals done"
        if self._mode == "run" and continuing:
            self._set_status(Status.RUNNING, detail)
        else:
            self._set_status(Status.READY, detail + ": press Step or Run")

    def _on_pause(self, cmd: Command) -> None:
        was_running = self._mode == "run" or self._fanout.status in BUSY
        self._mode = "idle"
        self._controls.pause_requested = False
        self._controls.cancel.clear()
        if self._runner is not None and self._runner.result is None and was_running:
            self._set_status(Status.PAUSED, "paused: press Step or Run to continue")

    def _on_reset(self, cmd: Command) -> None:
        self._mode = "idle"
        self._controls.pause_requested = False
        self._finish_episode("reset by the person")
        self._runner = None
        self._controls.cancel.clear()
        if self.host.world is not None:
            self.host.world.reset(self.host.seed)
            self.host.show(reset=True)
        self._set_status(Status.IDLE, "reset")

    def _on_goal(self, cmd: Command) -> None:
        runner = self._runner
        if runner is None or runner.result is not None:
            self._notice("no open episode to set a goal for: press Plan first")
            return
        try:
            runner.set_goal(cmd.arg)
        except WorkbenchError as e:
            self._notice(str(e))

    def _on_inject(self, cmd: Command) -> None:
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

    def _on_scene(self, cmd: Command) -> None:
        self._mode = "idle"
        self._finish_episode("the scene was changed")
        self._runner = None
        self.host.load_scene(cmd.arg)

    def _on_record(self, cmd: Command) -> None:
        self._mode = "idle"
        self._finish_episode("an ALFRED record was picked")
        self._runner = None
        self.host.load_record(cmd.arg)

    def _on_backend(self, cmd: Command) -> None:
        cfg: ModelConfig = cmd.arg
        if self.host.build_model(cfg):
            self._notice(
                f"backend {cfg.provider}{'/' + cfg.model if cfg.model else ''}: used from the next Plan",
                "info",
            )


def _verdict_detail(result: dict | None) -> str:
    """The stop reason, and why success is not claimed when it is not."""
    if not result:
        return "finished"
    reason = result["stop_reason"]
    return f"{reason}; {result['unconfirmed']}" if result.get("unconfirmed") else reason
