"""Replay a recorded session and check that it comes out the same.

:func:`replay_session` rebuilds the episode from the recording's ``session_started`` config
(scene, seed, instruction, goal, variant, injected failures, limits), answers every model call
from the recording (the ``replay`` provider), runs it in a fresh world and compares what
happened with what was recorded:

1. the calls: each must be the recorded one (same purpose, template hash and inputs);
2. the steps: the sequence of ``subgoal_finished`` (subgoal, success);
3. the final plan;
4. the outcome: success, plan completed, stop reason; and that every recorded call was used.

The first divergence in the order it happened is what a person needs to see (a changed prompt
makes the call diverge before any step does; a world that behaves differently makes a step
diverge, and the next call after it); every difference found is listed after it.

A session folder is data, and may come from anyone: replaying it runs no code it names. The
recorded planner is rebuilt only when it is a registered id (a built-in variant or an installed
entry point); a session that names a planner spec (``package.module:Factory``,
``path/to/file.py:Factory``) or an unknown id is refused before anything is imported, unless
the person passes the planner to use (``planner``, the commands' ``--planner``).
"""

from __future__ import annotations

import tempfile
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from workbench.core.errors import ConfigError
from workbench.core.events import (
    EpisodeFinished,
    LLMRequest,
    LLMResponse,
    PlanEvent,
    SessionStarted,
    SubgoalFinished,
)
from workbench.llm.replay import ReplayModel
from workbench.planner.registry import PLANNERS
from workbench.session.export import EVENTS_FILE, read_session
from workbench.session.runner import EpisodeConfig, EpisodeRunner, ModelConfig, build_model


class RecordedPlannerRefused(ConfigError):
    """The recording names a planner that is not a registered id, and none was passed."""


@dataclass(frozen=True)
class Divergence:
    """One way the replay differs from the recording."""

    what: str
    """``call``, ``step``, ``plan``, ``outcome`` or ``calls`` (recorded calls left unused)."""
    message: str
    """One line, naming the call or step (1-based) and what differs."""
    index: int | None = None
    """The 1-based call or step number, where there is one."""
    seq: int = 0
    """The replayed event at which it showed (orders divergences by when they happened)."""


@dataclass
class EpisodeTrace:
    """What an episode did, as far as a replay compares it."""

    steps: list[tuple[str, bool]] = field(default_factory=list)
    """``(subgoal, success)`` for each executed subgoal, in order."""
    final_plan: list[str] = field(default_factory=list)
    success: bool | None = None
    plan_completed: bool | None = None
    stop_reason: str | None = None
    llm_calls: int = 0
    """Calls answered."""
    tokens: int = 0
    finished: bool = False
    """Whether the recording reaches the end of the episode."""


@dataclass
class ReplayReport:
    """The result of :func:`replay_session`."""

    source: str
    session_id: str
    identical: bool
    recorded: EpisodeTrace
    replayed: EpisodeTrace
    divergences: list[Divergence]
    """Every difference found, the first to happen first."""
    replay_dir: str | None = None
    """The replayed session's directory, when it was kept."""
    notes: list[str] = field(default_factory=list)
    """How the recording was read, where a person should know (a torn ``session.json``)."""

    @property
    def first(self) -> Divergence | None:
        return self.divergences[0] if self.divergences else None

    def to_dict(self) -> dict[str, Any]:
        out = asdict(self)
        out["first_divergence"] = asdict(self.first) if self.first else None
        return out


def trace(events: list[Any]) -> EpisodeTrace:
    """The comparable trace of an episode's events."""
    t = EpisodeTrace()
    for e in events:
        if isinstance(e, SubgoalFinished):
            t.steps.append((str(e.subgoal), e.success))
        elif isinstance(e, PlanEvent):
            t.final_plan = [str(sg) for sg in e.plan.subgoals]
        elif isinstance(e, LLMResponse):
            t.llm_calls += 1
            t.tokens += e.prompt_tokens + e.completion_tokens
        elif isinstance(e, EpisodeFinished):
            t.finished = True
            t.success = e.success
            t.plan_completed = e.plan_completed
            t.stop_reason = e.stop_reason
    return t


def session_planner(config: dict[str, Any], source: Path, planner: str | None = None) -> str:
    """The planner to rebuild the recorded episode with, checked; nothing the session names is
    imported to check it.

    Args:
        config: The recording's ``session_started`` config.
        source: The session (named in the error).
        planner: The planner the person chose (an id or a spec), which replaces the recorded one.

    Raises:
        RecordedPlannerRefused: the recording names a planner spec or an unknown id and
            ``planner`` is not given (one line, naming the recorded planner and
            ``--planner SPEC``).
        ConfigError: ``planner`` names no planner.
    """
    if planner is not None:
        return PLANNERS.spec(planner)
    variant = config.get("variant", "socratic")
    if not isinstance(variant, str):
        raise ConfigError(f"{source}: the recorded planner {variant!r} is not a planner id")
    if PLANNERS.is_registered(variant):
        return variant.strip()
    what = (
        "a planner spec, and a session cannot make a replay import code"
        if ":" in variant
        else "not a registered planner id"
    )
    raise RecordedPlannerRefused(
        f"{source}: the recorded planner {variant!r} is {what}; "
        "to replay it with a planner you trust, pass it explicitly: --planner SPEC"
    )


def episode_config_from_session(
    config: dict[str, Any],
    source: Path,
    prompts_dir: str | None = None,
    planner: str | None = None,
    recording: Path | None = None,
) -> EpisodeConfig:
    """The recorded episode's config, answering its calls from ``source``.

    Args:
        config: The recording's ``session_started`` config.
        source: The session.
        prompts_dir: Render the prompts from this directory instead of the recorded one.
        planner: The planner to use instead of the recorded one (see :func:`session_planner`).
        recording: The file to answer the calls from, when not ``source`` itself.

    Raises:
        ConfigError: the recording has no config, one this version cannot rebuild, or a
            planner that is not a registered id (and ``planner`` is not given).
    """
    if not config:
        raise ConfigError(f"{source}: no session_started event, so nothing to rebuild")
    fields = {k: v for k, v in config.items() if k != "model"}
    fields["variant"] = session_planner(config, source, planner)
    if prompts_dir is not None:
        fields["prompts_dir"] = prompts_dir
    answers = str(recording if recording is not None else source)
    try:
        return EpisodeConfig(**fields, model=ModelConfig(provider="replay", session=answers))
    except ValidationError as e:
        err = e.errors()[0]
        where = ".".join(map(str, err["loc"])) or "config"
        raise ConfigError(
            f"{source}: the recorded config cannot be rebuilt ({where}: {err['msg']})"
        ) from None
    except TypeError as e:
        raise ConfigError(f"{source}: the recorded config cannot be rebuilt ({e})") from None


def _seq_of_step(events: list[Any], n: int) -> int:
    steps = [e for e in events if isinstance(e, SubgoalFinished)]
    if n < len(steps):
        return steps[n].seq
    return _end_seq(events)


def _end_seq(events: list[Any]) -> int:
    end = next((e for e in reversed(events) if isinstance(e, EpisodeFinished)), None)
    return end.seq if end is not None else (events[-1].seq if events else 0)


def _step_text(step: tuple[str, bool]) -> str:
    return f"{step[0]} {'succeeded' if step[1] else 'failed'}"


def compare(
    recorded: EpisodeTrace,
    replayed: EpisodeTrace,
    replayed_events: list[Any],
    model: ReplayModel,
) -> list[Divergence]:
    """Every difference between the recorded and the replayed episode, the first to happen first."""
    found: list[Divergence] = []
    if model.divergence is not None:
        d = model.divergence
        request = next(
            (e for e in replayed_events if isinstance(e, LLMRequest) and e.call_id == d.number),
            None,
        )
        found.append(Divergence("call", str(d), d.number, request.seq if request else 0))
    for i in range(max(len(recorded.steps), len(replayed.steps))):
        old = recorded.steps[i] if i < len(recorded.steps) else None
        new = replayed.steps[i] if i < len(replayed.steps) else None
        if old == new:
            continue
        if old is None:
            assert new is not None
            message = (
                f"step {i + 1}: the recording stops before it; the replay ran {_step_text(new)}"
            )
        elif new is None:
            message = (
                f"step {i + 1}: the recording ran {_step_text(old)}; the replay stops before it"
            )
        else:
            message = (
                f"step {i + 1}: the recording ran {_step_text(old)}; "
                f"the replay ran {_step_text(new)}"
            )
        found.append(Divergence("step", message, i + 1, _seq_of_step(replayed_events, i)))
        break
    end = _end_seq(replayed_events)
    if recorded.final_plan != replayed.final_plan:
        old_plan, new_plan = recorded.final_plan, replayed.final_plan
        at = next(
            (i for i, (a, b) in enumerate(zip(old_plan, new_plan, strict=False)) if a != b),
            min(len(old_plan), len(new_plan)),
        )
        old_sg = old_plan[at] if at < len(old_plan) else "nothing"
        new_sg = new_plan[at] if at < len(new_plan) else "nothing"
        found.append(
            Divergence(
                "plan",
                f"final plan: recorded {len(old_plan)} subgoals, replayed {len(new_plan)}; "
                f"subgoal {at + 1} is {old_sg} in the recording, {new_sg} in the replay",
                at + 1,
                end,
            )
        )
    if recorded.finished:
        old_out = (recorded.success, recorded.plan_completed, recorded.stop_reason)
        new_out = (replayed.success, replayed.plan_completed, replayed.stop_reason)
        if old_out != new_out:
            found.append(
                Divergence(
                    "outcome",
                    f"outcome: recorded {'success' if recorded.success else 'failure'} "
                    f"({recorded.stop_reason}), replayed "
                    f"{'success' if replayed.success else 'failure'} ({replayed.stop_reason})",
                    seq=end,
                )
            )
    else:
        found.append(
            Divergence(
                "outcome",
                "outcome: the recording stops before the episode ends, so its outcome is unknown",
                seq=end,
            )
        )
    recorded_calls = len(model.recording.calls)
    if model.divergence is None and model.calls_made < recorded_calls:
        left = recorded_calls - model.calls_made
        found.append(
            Divergence(
                "calls",
                f"calls: the replay made {model.calls_made} of the {recorded_calls} recorded calls "
                f"({left} left unused, from call {model.calls_made + 1})",
                model.calls_made + 1,
                end,
            )
        )
    found.sort(key=lambda d: d.seq)
    return found


def _recorded_examples(model: ReplayModel) -> Any:
    """For few-shot variants: the examples the recording showed the Task Planner.

    The retriever lives above the session layer; a replay shows the planner what it was shown
    then (so the replay checks the planner and the prompts, not the retriever).
    """
    shown = next(
        (c.inputs["examples"] for c in model.recording.calls if "examples" in c.inputs), ""
    )

    def examples(instruction: str) -> str:
        return str(shown)

    return examples


def replay_session(
    source: str | Path,
    out: str | Path | None = None,
    prompts_dir: str | None = None,
    world: Any = None,
    subscriber: Any = None,
    planner: str | None = None,
) -> ReplayReport:
    """Rerun a recorded session from its recorded answers and compare.

    Args:
        source: The session directory or its ``session.json``.
        out: Keep the replayed session here; a temporary directory (discarded) when omitted.
        prompts_dir: Render the prompts from this directory instead of the recorded one (to see
            whether an edit changes anything).
        world: A built world of the recorded scene to reuse (reset to the recorded seed).
        subscriber: Called with each event of the replayed episode (progress display).
        planner: The planner to run (an id or a spec the person chose) instead of the recorded
            one; without it, the recorded planner must be a registered id.

    Raises:
        ConfigError: ``source`` is not a session, its config cannot be rebuilt, or it names a
            planner that is not a registered id and ``planner`` is not given.
    """
    path = Path(source).expanduser()
    if not path.exists():
        raise ConfigError(f"no session at {path}")
    if out is not None:
        target = Path(out).expanduser()
        if (target / "events.jsonl").exists():
            raise ConfigError(f"{target} already holds a session; give a new directory to --out")
    export, note = read_session(path)
    start = next((e for e in export.events if isinstance(e, SessionStarted)), None)
    # A torn session.json: the calls are answered from the events the session was read from.
    recording = (path if path.is_dir() else path.parent) / EVENTS_FILE if note else None
    config = episode_config_from_session(
        start.config if start else {}, path, prompts_dir, planner=planner, recording=recording
    )
    model = build_model(config.model)
    assert isinstance(model, ReplayModel)
    recorded = trace(export.events)
    extra: dict[str, Any] = {}
    if PLANNERS.needs_examples(config.variant):
        extra["examples"] = _recorded_examples(model)
    with tempfile.TemporaryDirectory(prefix="workbench-replay-") as tmp:
        session_dir = Path(out) if out is not None else Path(tmp) / "replay"
        runner = EpisodeRunner(config, world=world, model=model, session_dir=session_dir, **extra)
        if subscriber is not None:
            runner.log.subscribe(subscriber)
        try:
            runner.run()
        finally:
            model.close()
            if world is None:
                runner.world.close()
        events = list(runner.log.events)
    replayed = trace(events)
    divergences = compare(recorded, replayed, events, model)
    return ReplayReport(
        source=str(path),
        session_id=export.session_id,
        identical=not divergences,
        recorded=recorded,
        replayed=replayed,
        divergences=divergences,
        replay_dir=str(session_dir) if out is not None else None,
        notes=[note] if note is not None else [],
    )
