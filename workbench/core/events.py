"""The typed events of a session (DESIGN §6). One stream feeds the browser, exports and replay.

Every event has a monotonic ``seq`` and a wall-clock ``t``; ``kind`` discriminates the union.
``LLMChunk`` and ``Motion`` are live-only: they are published to subscribers but not written to
``events.jsonl`` (the full text arrives in ``LLMResponse``; poses are re-derivable by replay).
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, TypeAdapter

from workbench.core.types import (
    GoalReport,
    InjectedFailure,
    ObjectState,
    ObservationRecord,
    Plan,
    QAPair,
    Subgoal,
)

SCHEMA_VERSION = 1


class _Event(BaseModel):
    model_config = ConfigDict(extra="forbid")
    seq: int = 0
    t: float = 0.0


class SessionStarted(_Event):
    kind: Literal["session_started"] = "session_started"
    session_id: str
    config: dict[str, Any]
    """Scene, seed, backend and model config, variant, limits, injections (never secrets)."""
    schema_version: int = SCHEMA_VERSION


class InstructionGiven(_Event):
    kind: Literal["instruction"] = "instruction"
    text: str
    task_id: str | None = None


class GoalSet(_Event):
    kind: Literal["goal"] = "goal"
    goal: dict[str, Any]
    source: str
    """``task`` (a suite task), ``alfred`` (an ALFRED record), ``user`` (given by the person)
    or ``planner`` (the planner's reading of the instruction; ``interpreted`` in older
    sessions)."""
    doubt: str = ""
    """For ``planner``: why the reading cannot be trusted ('' when it can)."""


class LLMRequest(_Event):
    kind: Literal["llm_request"] = "llm_request"
    call_id: int
    purpose: str
    template: str
    template_hash: str
    model: str
    inputs: dict[str, Any]
    messages: list[dict[str, Any]] = Field(default_factory=list)
    """The rendered messages; images are replaced by their frame path."""


class LLMChunk(_Event):
    kind: Literal["llm_chunk"] = "llm_chunk"
    call_id: int
    purpose: str
    text: str


class LLMResponse(_Event):
    kind: Literal["llm_response"] = "llm_response"
    call_id: int
    purpose: str
    text: str
    model: str
    prompt_tokens: int = 0
    completion_tokens: int = 0
    tokens_estimated: bool = False
    latency_s: float = 0.0
    cached: bool = False
    cost_usd: float | None = None


class LLMFailed(_Event):
    kind: Literal["llm_error"] = "llm_error"
    call_id: int
    purpose: str
    error: str


class QAEvent(_Event):
    kind: Literal["qa"] = "qa"
    source: str
    """``std`` (the decomposer) or ``feedback`` (VSR)."""
    pairs: list[QAPair]
    raw: str = ""


class PlanEvent(_Event):
    kind: Literal["plan"] = "plan"
    plan: Plan
    changes: list[str] = Field(default_factory=list)
    """What changed against the previous version, one line per edit."""
    start_index: int = 0
    """The index execution resumes at under this plan."""
    warnings: list[str] = Field(default_factory=list)
    """Lines the parser skipped, names it could not ground, and the like."""


class SubgoalStarted(_Event):
    kind: Literal["subgoal_started"] = "subgoal_started"
    index: int
    subgoal: Subgoal
    plan_version: int
    attempt: int = 1


class SubgoalFinished(_Event):
    kind: Literal["subgoal_finished"] = "subgoal_finished"
    index: int
    subgoal: Subgoal
    plan_version: int
    success: bool
    attempt: int = 1
    reason: str | None = None
    """The simulator's hidden reason (for the person only)."""
    message: str = ""
    instance: str | None = None
    observation: ObservationRecord | None = None
    duration_s: float = 0.0


class FailureInjected(_Event):
    kind: Literal["failure_injected"] = "failure_injected"
    failure: InjectedFailure


class FailureArmed(_Event):
    kind: Literal["failure_armed"] = "failure_armed"
    failure_kind: str
    at_step: int | None = None


class ValidityVerdict(_Event):
    kind: Literal["validity"] = "validity"
    index: int
    subgoal: Subgoal
    target_visible: bool | None
    feasible: bool | None
    valid: bool
    reason: str
    object_observed: bool
    """Whether the subgoal's object is in the set of observed objects O."""
    frame_path: str | None = None
    raw: str = ""


class Redo(_Event):
    kind: Literal["redo"] = "redo"
    index: int
    subgoal: Subgoal
    attempt: int


class Feedback(_Event):
    kind: Literal["feedback"] = "feedback"
    index: int
    subgoal: Subgoal
    pairs: list[QAPair]
    raw: str
    frame_path: str | None = None


class Revision(_Event):
    kind: Literal["revision"] = "revision"
    index: int
    from_version: int
    to_version: int
    changes: list[str]


class Motion(_Event):
    kind: Literal["motion"] = "motion"
    bodies: dict[str, list[list[float]]]
    joints: dict[str, dict[str, float]] = Field(default_factory=dict)
    target: str | None = None


class Notice(_Event):
    kind: Literal["notice"] = "notice"
    level: Literal["info", "warning", "error"] = "info"
    message: str


class EpisodeFinished(_Event):
    kind: Literal["episode_finished"] = "episode_finished"
    success: bool | None
    """``None``: the plan completed but its goal is a doubtful reading, so success is not
    claimed (``unconfirmed`` says why)."""
    plan_completed: bool
    goal: GoalReport | None = None
    goal_source: str = ""
    """``task``, ``alfred``, ``user`` or ``planner`` ('' when there was no goal)."""
    unconfirmed: str = ""
    """Why ``success`` is ``None`` ("goal not confirmed: ...")."""
    final_state: list[ObjectState] = Field(default_factory=list)
    replans: int = 0
    redos: int = 0
    llm_calls: int = 0
    tokens: int = 0
    steps: int = 0
    stop_reason: str = ""
    wall_s: float = 0.0


Event = Annotated[
    SessionStarted
    | InstructionGiven
    | GoalSet
    | LLMRequest
    | LLMChunk
    | LLMResponse
    | LLMFailed
    | QAEvent
    | PlanEvent
    | SubgoalStarted
    | SubgoalFinished
    | FailureInjected
    | FailureArmed
    | ValidityVerdict
    | Redo
    | Feedback
    | Revision
    | Motion
    | Notice
    | EpisodeFinished,
    Field(discriminator="kind"),
]

EVENT_ADAPTER: TypeAdapter[Event] = TypeAdapter(Event)

LIVE_ONLY = frozenset({"llm_chunk", "motion"})
"""Kinds published live but not persisted."""


def parse_event(data: dict[str, Any] | str) -> Event:
    """Load one event from its dict or JSON line."""
    if isinstance(data, str):
        return EVENT_ADAPTER.validate_json(data)
    return EVENT_ADAPTER.validate_python(data)
