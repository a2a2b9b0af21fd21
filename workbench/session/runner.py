"""The episode runner: owns a world, a chat model, the Socratic loop and the session log.

It adapts the world to the planner's narrow view (success and frames only), records every
step with the simulator's hidden reason for the person, evaluates the goal at the end and writes
the exports. The browser drives the same runner step by step; ``run`` drives it headless.
"""

from __future__ import annotations

import logging
import random
import re
import threading
import time
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from workbench.core.errors import (
    CancelledError,
    ConfigError,
    LLMError,
    PlanParseError,
    PromptError,
    WorkbenchError,
)
from workbench.core.events import (
    EpisodeFinished,
    FailureArmed,
    FailureInjected,
    GoalSet,
    InstructionGiven,
    LLMResponse,
    Motion,
    Notice,
    SessionStarted,
    SubgoalFinished,
    SubgoalStarted,
)
from workbench.core.redact import redact_urls
from workbench.core.types import Goal, GoalReport, Subgoal, Vocabulary
from workbench.core.world import MotionFrame, World
from workbench.llm.pricing import sum_costs
from workbench.llm.protocol import ChatModel
from workbench.planner.context import PlannerContext, encode_jpeg
from workbench.planner.protocol import ExamplesProvider, Limits, Planner, StepView
from workbench.planner.registry import PLANNERS
from workbench.prompts import PromptLibrary
from workbench.session.export import recording_source, write_exports
from workbench.session.goals import check_goal, goal_for_instruction
from workbench.session.log import SessionLog, default_sessions_root, new_session_id

logger = logging.getLogger(__name__)

MAX_INSTRUCTION_CHARS = 1000


class ModelConfig(BaseModel):
    """How to build the chat model; recorded in the session (never the key)."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    provider: str = "offline"
    model: str | None = None
    base_url: str | None = None
    vision_model: str | None = None
    temperature: float | None = None
    max_tokens: int | None = None
    stream: bool = True
    session: str | None = None
    """For ``replay``: the recorded session to answer from."""
    chunk_delay_s: float = 0.0
    """For ``offline`` and ``replay``: pause between streamed chunks (the browser uses it to show
    streaming)."""
    knife_habit: str | None = None
    """For ``offline``: where plans lay the knife down after slicing (``feasible``, the default,
    or ``expert``: the ALFRED expert's habit, for plan-accuracy studies)."""
    cache_dir: str | None = None
    """Answer repeated calls from a response cache in this directory (evaluations turn it on)."""


class EpisodeConfig(BaseModel):
    """Everything an episode depends on; echoed into ``session_started``."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    scene: str = "kitchen-v1"
    scene_file: str | None = None
    """The file of a scene of one's own (``--scene FILE.yaml``) that ``scene`` is registered from;
    recorded so that replay can rebuild it. ``None`` for a shipped scene."""
    seed: int = 0
    room: dict[str, Any] | None = None
    """The environment of an ALFRED record the episode runs in (``room``, ``scene_objects``,
    ``receptacles``, ``sources``), from which the scene's kind builds the world; recorded so
    that replay and the 3D export rebuild that room. The planner never sees it."""
    instruction: str
    task_id: str | None = None
    goal: Goal | None = None
    goal_source: Literal["task", "alfred", "user"] | None = None
    """Where ``goal`` came from (``task`` when omitted); without a goal the planner reads one
    (source ``planner``)."""
    variant: str = "socratic"
    """The planner: a registered id (``socratic``, ``static``, ..., an entry point's name) or a
    spec (``package.module:Factory``, ``/abs/path/file.py:Factory``); see
    :mod:`workbench.planner.registry`."""
    model: ModelConfig = Field(default_factory=ModelConfig)
    inject: list[str] = Field(default_factory=list)
    inject_rate: float = Field(default=0.0, ge=0.0, le=1.0)
    """Probability of arming a random registered failure before each subgoal (seeded)."""
    max_retries: int = 2
    max_replans: int = 8
    max_steps: int = 80
    max_failures: int = 10
    width: int = 320
    height: int = 240
    prompts_dir: str | None = None
    fewshot: dict[str, Any] | None = None
    """How the few-shot variant's examples were chosen (shots, pool, retriever); recorded
    here, while the examples provider itself is handed to the runner by its caller."""


def build_world(config: EpisodeConfig) -> World:
    """The world an episode's config describes: its scene, or the record's room built over it.

    Raises:
        ConfigError: an unknown scene, or a room its kind cannot build.
    """
    from workbench.sim import kind_of, load_world

    if config.room is None:
        return load_world(config.scene, width=config.width, height=config.height, seed=config.seed)
    rooms = kind_of(config.scene).rooms
    if rooms is None:
        raise ConfigError(f"scene {config.scene!r} builds no rooms from records")
    world = rooms(width=config.width, height=config.height).get(config.room)
    world.reset(config.seed)
    return world


def check_instruction(text: str) -> str:
    """Refuse instructions no planner could act on, with a one-line reason."""
    clean = " ".join(text.split())
    if not clean:
        raise ConfigError("the instruction is empty")
    if len(clean) > MAX_INSTRUCTION_CHARS:
        raise ConfigError(
            f"the instruction is too long ({len(clean)} characters; at most {MAX_INSTRUCTION_CHARS})"
        )
    if not re.search(r"[A-Za-z]{2,}", clean):
        raise ConfigError("the instruction has no words in it")
    return clean


def parse_injection(spec: str) -> tuple[str, int | None]:
    """``KIND`` or ``KIND@N`` (N: the 1-based subgoal execution it fires at)."""
    kind, _, at = spec.strip().partition("@")
    if not kind:
        raise ConfigError(f"bad failure spec {spec!r} (use KIND or KIND@N)")
    if not at:
        return kind, None
    if not at.isdigit() or int(at) < 1:
        raise ConfigError(f"bad failure spec {spec!r}: N must be a step number from 1")
    return kind, int(at) - 1


class _PlannerEnv:
    """The world as the planner sees it; logs what the planner may not see."""

    def __init__(self, runner: EpisodeRunner) -> None:
        self.runner = runner

    def vocabulary(self) -> Vocabulary:
        return self.runner.vocab

    def execute(self, subgoal: Subgoal, index: int, attempt: int, plan_version: int) -> StepView:
        r = self.runner
        r._maybe_inject()
        r.log.emit(
            SubgoalStarted(index=index, subgoal=subgoal, plan_version=plan_version, attempt=attempt)
        )
        t0 = time.perf_counter()
        outcome = r.world.execute(subgoal, on_motion=r._on_motion if r.log.wants_live else None)
        if outcome.injected is not None:
            r.log.emit(FailureInjected(failure=outcome.injected))
        obs = r.world.observe()
        path = r.log.save_frame(obs, encode_jpeg)
        r.log.emit(
            SubgoalFinished(
                index=index,
                subgoal=subgoal,
                plan_version=plan_version,
                success=outcome.success,
                attempt=attempt,
                reason=outcome.reason.value if outcome.reason else None,
                message=outcome.message,
                instance=outcome.instance,
                observation=obs.record(path),
                duration_s=round(time.perf_counter() - t0, 4),
            )
        )
        return StepView(outcome.success, obs, path)


def _with_scene_file(config: EpisodeConfig) -> EpisodeConfig:
    """``config`` with the scene of one's own registered (from a recording) or recorded (from the
    registry); a shipped scene's config is returned as it is.

    Raises:
        ConfigError: the recorded file is not the scene's any more (another id, or invalid).
    """
    from workbench.sim import SCENES, register_scene_file

    if config.scene_file is not None:
        scene = register_scene_file(config.scene_file)
        if scene != config.scene:
            raise ConfigError(
                f"{config.scene_file}: field 'id': {scene!r}, but the episode ran in {config.scene!r}"
            )
        return config
    entry = SCENES.get(config.scene) if config.scene in SCENES else None
    if entry is not None and entry.path is not None:
        return config.model_copy(update={"scene_file": str(entry.path)})
    return config


class EpisodeRunner:
    """One episode in one session directory.

    Args:
        config: the episode's settings.
        world: a built world to reuse (it is reset to ``config.seed``); built when omitted.
        model: a chat model to reuse; built from ``config.model`` when omitted.
        session_dir: where the session goes; a new folder under ``sessions_root`` (default
            :func:`~workbench.session.log.default_sessions_root`) when omitted.
        cancel: set it to stop planning or running at the next safe point.
    """

    def __init__(
        self,
        config: EpisodeConfig,
        world: World | None = None,
        model: ChatModel | None = None,
        session_dir: Path | None = None,
        sessions_root: Path | None = None,
        cancel: threading.Event | None = None,
        examples: ExamplesProvider | None = None,
    ) -> None:
        instruction = check_instruction(config.instruction)
        if instruction != config.instruction:
            config = config.model_copy(update={"instruction": instruction})
        config = _with_scene_file(config)
        PLANNERS.get(config.variant)
        if PLANNERS.needs_examples(config.variant) and examples is None:
            raise ConfigError(
                f"variant {config.variant!r} needs retrieved examples "
                "(run it with `workbench run|eval ... --variant llm-planner [--shots N]`)"
            )
        self.examples = examples
        if config.seed < 0:
            raise ConfigError(f"bad seed {config.seed}: a seed is a whole number from 0")
        self.injections = [parse_injection(s) for s in config.inject]
        self.prompts = PromptLibrary(config.prompts_dir)
        self.prompts.validate_all()
        if world is None:
            world = build_world(config)
        self._check_failure_kinds(world)
        self.world = world
        self.model = model or build_model(config.model)
        self.config = config
        self.cancel = cancel or threading.Event()
        sid = new_session_id() if session_dir is None else Path(session_dir).name
        directory = (
            Path(session_dir) if session_dir else (sessions_root or default_sessions_root()) / sid
        )
        self.vocab = world.vocabulary()
        if config.goal is not None and config.goal_source == "user":
            # before the session folder exists: a refused goal leaves nothing behind
            checked = check_goal(config.goal, self.vocab.object_types)
            self.config = config = config.model_copy(update={"goal": checked})
        self.log = SessionLog(directory, sid)
        self.loop: Planner | None = None
        """The episode's planner (built by :meth:`start`)."""
        self.goal: Goal | None = None
        self.goal_source: str = ""
        self.goal_doubt: str = ""
        self.result: dict[str, Any] | None = None
        self.error: WorkbenchError | None = None
        """What stopped the episode early (a failed model call, unusable output), if anything."""
        self._t0 = time.perf_counter()
        self._started = False
        self._rng = random.Random(f"inject:{config.seed}:{config.instruction}")

    def _check_failure_kinds(self, world: World) -> None:
        from workbench.sim import FAILURES

        for kind, _ in self.injections:
            if kind in world.failure_kinds():
                continue
            has = ", ".join(world.failure_kinds()) or "none"
            if kind not in FAILURES:
                raise ConfigError(
                    f"unknown failure kind {kind!r} (scene {world.scene_id} has: {has})"
                )
            raise ConfigError(
                f"failure kind {kind!r} does not apply to scene {world.scene_id!r} (it has: {has})"
            )

    @property
    def session_dir(self) -> Path:
        return self.log.directory

    def _on_motion(self, frame: MotionFrame) -> None:
        self.log.emit(
            Motion(
                bodies={k: [list(p), list(q)] for k, (p, q) in frame.bodies.items()},
                joints=frame.joints,
                target=frame.target,
            )
        )

    # -- phases ----------------------------------------------------------------------------
    def start(self) -> None:
        """Reset the world, arm failures and record the session's configuration."""
        if self._started:
            return
        self._started = True
        cfg = self.config
        self.world.reset(cfg.seed)
        self.model.begin_episode()
        self.log.emit(
            SessionStarted(
                session_id=self.log.session_id,
                config=redact_urls(
                    cfg.model_dump(mode="json", exclude_none=True) | {"model": self.model.config()}
                ),
            )
        )
        self.log.emit(InstructionGiven(text=cfg.instruction, task_id=cfg.task_id))
        if cfg.goal is not None:
            self.goal = cfg.goal
            self.goal_source = cfg.goal_source or "task"
            self.log.emit(GoalSet(goal=cfg.goal.model_dump(), source=self.goal_source))
        else:
            reading = goal_for_instruction(cfg.instruction, self.vocab)
            self.goal, self.goal_doubt = reading.goal, reading.doubt
            self.goal_source = "planner"
            if self.goal is not None:
                self.log.emit(
                    GoalSet(goal=self.goal.model_dump(), source="planner", doubt=self.goal_doubt)
                )
        for kind, at in self.injections:
            self.world.arm_failure(kind, at)
            self.log.emit(FailureArmed(failure_kind=kind, at_step=at))
        context = PlannerContext(
            self.model,
            self.prompts,
            _PlannerEnv(self),
            self.log.emit,
            Limits(cfg.max_retries, cfg.max_replans, cfg.max_steps, cfg.max_failures),
            cancel=self.cancel,
            examples=self.examples,
        )
        self.loop = PLANNERS.build(cfg.variant, context)

    def set_goal(self, goal: Goal | None) -> None:
        """Judge the episode by the goal the person gave (``None``: they removed the goal).

        Raises:
            ConfigError: a condition names a type the scene does not have.
        """
        self.start()
        if goal is not None:
            goal = check_goal(goal, self.vocab.object_types)
        self.goal, self.goal_source = goal, "user"
        self.goal_doubt = "" if goal is not None else "the goal was removed"
        if goal is not None:
            self.log.emit(GoalSet(goal=goal.model_dump(), source="user"))

    def plan(self) -> None:
        self.start()
        assert self.loop is not None
        self.loop.plan(self.config.instruction)

    def step(self) -> bool:
        """One subgoal (with VSR); False when the episode is over."""
        assert self.loop is not None
        if self.cancel.is_set():
            raise CancelledError("stopped by the person")
        return self.loop.step()

    def _maybe_inject(self) -> None:
        rate = self.config.inject_rate
        if rate <= 0.0 or self._rng.random() >= rate:
            return
        from workbench.sim import FAILURES

        kinds = [k for k in FAILURES.keys() if k in self.world.failure_kinds()]
        if kinds:
            self.inject(self._rng.choice(kinds))

    def inject(self, kind: str, at_step: int | None = None) -> None:
        """Arm a failure during the episode (the browser's Inject button)."""
        from workbench.sim import FAILURES

        FAILURES.check(kind)
        self.world.arm_failure(kind, at_step)
        self.log.emit(FailureArmed(failure_kind=kind, at_step=at_step))

    def finish(self, stop_reason: str | None = None) -> dict[str, Any]:
        """Evaluate the goal, record the end of the episode and write the exports."""
        if self.result is not None:
            return self.result
        st = self.loop.state if self.loop else None
        completed = bool(st and st.completed)
        reason = stop_reason or (st.stop_reason if st and st.stop_reason else "stopped")
        report: GoalReport | None = (
            self.world.evaluate(self.goal) if self.goal is not None else None
        )
        success: bool | None = completed and (report.success if report is not None else True)
        unconfirmed = ""
        if completed and self.goal_doubt:
            # the plan completed, but the goal it is judged by is a doubtful reading: neither a
            # success nor a failure on it is claimed
            success = None
            unconfirmed = f"goal not confirmed: {self.goal_doubt}"
        goal_source = self.goal_source if self.goal is not None else ""
        final_state = self.world.object_states(touched_only=True)
        steps = [
            {
                "subgoal": e.subgoal.model_dump(),
                "success": e.success,
                "attempt": e.attempt,
                "reason": e.reason,
            }
            for e in self.log.events
            if isinstance(e, SubgoalFinished)
        ]
        wall = round(time.perf_counter() - self._t0, 3)
        answers = [e for e in self.log.events if isinstance(e, LLMResponse)]
        self.log.emit(
            EpisodeFinished(
                success=success,
                plan_completed=completed,
                goal=report,
                goal_source=goal_source,
                unconfirmed=unconfirmed,
                final_state=final_state,
                replans=st.replans if st else 0,
                redos=st.redos if st else 0,
                llm_calls=st.llm_calls if st else 0,
                tokens=st.tokens if st else 0,
                steps=len(steps),
                stop_reason=reason,
                wall_s=wall,
            )
        )
        self.log.close()
        write_exports(self.session_dir)
        plan = st.plan.subgoals if st and st.plan else []
        self.result = {
            "success": success,
            "unconfirmed": unconfirmed or None,
            "goal_source": goal_source or None,
            "plan_completed": completed,
            "stop_reason": reason,
            "instruction": self.config.instruction,
            "task_id": self.config.task_id,
            "qa": [p.model_dump() for p in st.qa] if st else [],
            "plan": [sg.model_dump() for sg in plan],
            "plan_versions": st.plan.version if st and st.plan else 0,
            "steps": steps,
            "replans": st.replans if st else 0,
            "redos": st.redos if st else 0,
            "llm_calls": st.llm_calls if st else 0,
            "tokens": st.tokens if st else 0,
            "cost_usd": sum_costs(e.cost_usd for e in answers),
            "llm_latency_s": round(sum(e.latency_s for e in answers), 4),
            "cached_calls": sum(1 for e in answers if e.cached),
            "error": str(self.error) if self.error is not None else None,
            "goal": self.goal.model_dump() if self.goal else None,
            "goal_conditions": (
                {
                    "satisfied": report.satisfied,
                    "total": report.total,
                    "conditions": report.conditions,
                }
                if report is not None
                else None
            ),
            "final_state": [o.model_dump() for o in final_state],
            "path_length": _path_length(self.world),
            "session_dir": str(self.session_dir),
            "wall_s": wall,
        }
        return self.result

    def run(self) -> dict[str, Any]:
        """Plan and execute to the end; a failing model or unusable output ends it cleanly."""
        try:
            self.plan()
            while self.step():
                pass
            return self.finish()
        except (LLMError, PlanParseError, PromptError) as e:
            self.error = e
            self.log.emit(Notice(level="error", message=str(e)))
            return self.finish(f"stopped: {e}")
        except CancelledError:
            self.log.emit(Notice(level="warning", message="stopped by the person"))
            return self.finish("stopped by the person")


def _path_length(world: World) -> int | None:
    length = getattr(world, "path_length", None)
    return length() if callable(length) else None


def build_model(cfg: ModelConfig, send_key: bool = True) -> ChatModel:
    """The chat model ``cfg`` describes (wrapped in a response cache when it names one).

    A ``replay`` of a session whose ``session.json`` is torn or invalid answers from its
    ``events.jsonl`` (the note is logged).

    Args:
        send_key: For ``openai``: send the key from the environment. ``False`` sends none (the
            browser's own base URLs get no key).
    """
    from workbench.llm.registry import make_model

    fields = {
        "offline": ("chunk_delay_s", "knife_habit"),
        "openai": ("base_url", "model", "vision_model", "temperature", "max_tokens", "stream"),
        "replay": ("session", "chunk_delay_s"),
    }.get(cfg.provider, ())
    data = cfg.model_dump(exclude_none=True)
    options = {k: data[k] for k in fields if k in data}
    if options.get("chunk_delay_s") == 0.0:
        options.pop("chunk_delay_s")
    if "session" in options:
        source, note = recording_source(Path(options["session"]).expanduser())
        if note is not None:
            logger.warning(note)
            options["session"] = str(source)
    if cfg.cache_dir:
        options["cache_dir"] = cfg.cache_dir
    if cfg.provider == "openai" and not send_key:
        options["api_key"] = ""
    return make_model(cfg.provider, **options)
