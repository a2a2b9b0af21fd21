"""The planner's and the world's shared vocabulary: subgoals, plans, QA, detections, outcomes.

Everything here is a pydantic model so that it can cross a boundary (an event log, an export,
an HTTP response) unchanged. The one exception is :class:`Observation`, which carries the RGB
frame as a numpy array in-process; its serialisable part is :class:`ObservationRecord`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

HOUSEHOLD_ACTIONS: tuple[str, ...] = (
    "Pickup",
    "Put",
    "Open",
    "Close",
    "ToggleOn",
    "ToggleOff",
    "Slice",
)
"""The seven ALFRED interaction actions; navigation is the controller's own business."""

TABLETOP_ACTIONS: tuple[str, ...] = ("Pickup", "Put", "Open", "Close", "Push")
"""The five actions of the paper's tabletop study."""


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Subgoal(_Model):
    """One step of a plan: an admissible action on a target object, optionally into a receptacle."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    action: str
    """One of the scene's admissible actions, e.g. ``Pickup``."""
    object: str
    """The target's object type, in the scene's type names (``AppleSliced``, ``Fridge``)."""
    receptacle: str | None = None
    """Where the object goes, for ``Put`` (and ``Push`` on the tabletop)."""

    def __str__(self) -> str:
        if self.receptacle:
            return f"{self.action}({self.object}, {self.receptacle})"
        return f"{self.action}({self.object})"

    def as_triple(self) -> tuple[str, str, str | None]:
        return (self.action, self.object, self.receptacle)


class Plan(_Model):
    """A versioned list of subgoals. Version 1 is the Task Planner's; each re-plan adds one."""

    version: int = 1
    subgoals: list[Subgoal] = Field(default_factory=list)
    reason: str = ""
    """Why this version exists ("initial plan", "re-plan after step 4 failed")."""

    def render(self) -> str:
        """The plan as the numbered list the prompts use."""
        return "\n".join(f"{i}. {sg}" for i, sg in enumerate(self.subgoals, start=1))


class QAPair(_Model):
    """One self-question and its answer, from the Socratic Task Decomposer or VSR feedback."""

    question: str
    answer: str


class Detection(_Model):
    """An object instance seen in a frame, derived only from that frame's visible pixels."""

    type: str
    """The object type (``Apple``, ``Fridge``)."""
    instance: str
    """The scene's instance id (``Apple_1``)."""
    bbox: tuple[int, int, int, int]
    """Pixel box ``(x0, y0, x1, y1)``, inclusive-exclusive."""
    pixels: int
    """How many pixels of the instance are visible."""
    attributes: dict[str, bool] = Field(default_factory=dict)
    """Visible attributes: ``open``, ``on``, ``sliced``, ``held`` where they apply."""


class ObservationRecord(_Model):
    """The serialisable part of an observation: what the camera saw, without the pixels."""

    step: int
    width: int
    height: int
    detections: list[Detection] = Field(default_factory=list)
    frame_path: str | None = None
    """Where the JPEG was written, relative to the session directory."""


@dataclass
class Observation:
    """An egocentric RGB frame and the detections visible in it."""

    step: int
    rgb: np.ndarray
    """``(height, width, 3)`` uint8."""
    detections: list[Detection] = field(default_factory=list)
    camera: str = "ego"

    @property
    def visible_types(self) -> set[str]:
        return {d.type for d in self.detections}

    def record(self, frame_path: str | None = None) -> ObservationRecord:
        h, w = self.rgb.shape[:2]
        return ObservationRecord(
            step=self.step, width=w, height=h, detections=self.detections, frame_path=frame_path
        )


class FailureReason(StrEnum):
    """Why the simulator refused or could not complete a subgoal (never shown to the planner)."""

    UNKNOWN_ACTION = "unknown_action"
    UNKNOWN_OBJECT = "unknown_object"
    NOT_VISIBLE = "not_visible"
    OUT_OF_REACH = "out_of_reach"
    NAVIGATION_FAILED = "navigation_failed"
    HANDS_FULL = "hands_full"
    NOTHING_HELD = "nothing_held"
    WRONG_OBJECT_HELD = "wrong_object_held"
    NOT_PICKUPABLE = "not_pickupable"
    RECEPTACLE_CLOSED = "receptacle_closed"
    NOT_A_RECEPTACLE = "not_a_receptacle"
    DOES_NOT_FIT = "does_not_fit"
    NO_ROOM = "no_room"
    NOT_OPENABLE = "not_openable"
    ALREADY_OPEN = "already_open"
    ALREADY_CLOSED = "already_closed"
    NOT_TOGGLEABLE = "not_toggleable"
    ALREADY_ON = "already_on"
    ALREADY_OFF = "already_off"
    DOOR_OPEN = "door_open"
    NOT_SLICEABLE = "not_sliceable"
    ALREADY_SLICED = "already_sliced"
    NO_KNIFE = "no_knife"
    GRASP_MISSED = "grasp_missed"
    OBJECT_SLIPPED = "object_slipped"
    TARGET_OCCUPIED = "target_occupied"
    LID_CLOSED = "lid_closed"
    UNREACHABLE = "unreachable"
    CONTROLLER_GLITCH = "controller_glitch"


class InjectedFailure(_Model):
    """A failure the injector applied, recorded as an event."""

    kind: str
    step: int
    """The 0-based index of the subgoal execution it fired at."""
    detail: str
    """What was done to the world, for the person (e.g. "Fridge_1 swung shut")."""


class Outcome(_Model):
    """What happened when the controller executed a subgoal."""

    subgoal: Subgoal
    success: bool
    reason: FailureReason | None = None
    """The simulator's typed reason on failure; logged for the person, never given to the planner."""
    message: str = ""
    """A one-line human description of what happened."""
    instance: str | None = None
    """The instance the controller chose for the target, if any."""
    injected: InjectedFailure | None = None


class ObjectState(_Model):
    """One object's state as reported in ``final_state``; ``None`` where a property does not apply."""

    id: str
    type: str
    parent: str | None = None
    """The type of the receptacle it is in or on (``None`` when held or on the floor)."""
    open: bool | None = None
    on: bool | None = None
    sliced: bool | None = None
    hot: bool | None = None
    cold: bool | None = None
    clean: bool | None = None
    held: bool | None = None


class Vocabulary(_Model):
    """What the planner may know of a scene: its actions and the object types present."""

    scene: str
    actions: list[str]
    object_types: list[str]
    """Every type present (pickupable objects, receptacles, appliances), sorted."""
    receptacle_types: list[str] = Field(default_factory=list)
    openable_types: list[str] = Field(default_factory=list)
    toggleable_types: list[str] = Field(default_factory=list)
    sliceable_types: list[str] = Field(default_factory=list)
    pickupable_types: list[str] = Field(default_factory=list)
    rules: str = ""
    """The scene's rules in plain language, rendered into the prompts."""
    kind: str = "household"
    """The scene's kind (``household``, ``tabletop``): the kind of world the prompts describe."""


class Goal(_Model):
    """An ALFRED-style goal, by task type and PDDL parameters (``DOMAIN.md`` §2)."""

    task_type: str
    """Pick, Examine, Clean, Heat, Cool, Pick Two or Stack (tabletop suites add their own)."""
    object_target: str
    parent_target: str = ""
    mrecep_target: str = ""
    toggle_target: str = ""
    object_sliced: bool = False
    conditions: list[dict[str, Any]] = Field(default_factory=list)
    """Explicit extra conditions (tabletop suites): ``{"object": T, "parent": R}`` and the like."""


GOAL_SOURCES = ("task", "alfred", "user", "planner")
"""Where an episode's goal came from: a suite task, an ALFRED record, the person who typed it
(``run --goal``, the browser's goal field), or the planner's own reading of the instruction."""


class GoalReading(_Model):
    """A goal read from a typed instruction, and whether it can be trusted."""

    goal: Goal | None = None
    doubt: str = ""
    """Why a verdict on this goal cannot be trusted ('' when it can): an unsure reading of a
    phrase, a goal type the instruction does not name, or no goal at all."""


class GoalReport(_Model):
    """Goal conditions evaluated on a world: success is all conditions holding."""

    conditions: list[tuple[str, bool]] = Field(default_factory=list)
    """``(description, satisfied)`` per condition."""

    @property
    def satisfied(self) -> int:
        return sum(1 for _, ok in self.conditions if ok)

    @property
    def total(self) -> int:
        return len(self.conditions)

    @property
    def success(self) -> bool:
        return self.total > 0 and self.satisfied == self.total
