"""A registered scene as a Gymnasium environment: one subgoal per step, goal conditions as reward.

The environment is the world the planner sees, nothing more: an egocentric frame, the instruction
and the types visible in the frame come out; a subgoal goes in; the step reports whether it
succeeded. The goal is read from the instruction by the scene's kind, as for an instruction a
person types in the workbench, and scored from the simulator's state after every step.

Observation (a ``Dict``):

- ``rgb``: the egocentric frame, ``uint8`` ``(height, width, 3)``.
- ``instruction``: the episode's instruction (a ``Text`` space).
- ``detections``: a ``MultiBinary`` over the scene's object types (``vocabulary.object_types``,
  sorted; :attr:`WorkbenchEnv.object_types`): 1 where an instance of the type is visible in the
  frame.

Action: ``MultiDiscrete([n_actions, n_types, n_types + 1])`` (action, object, receptacle; the
last receptacle index is none), or the subgoal's text (``"Put(Apple, Fridge)"``), or a
:class:`~workbench.core.types.Subgoal`. A text that holds no subgoal is a failed step whose
``info["action_error"]`` says why; the world is not touched.

Reward: the change in the number of goal conditions that hold (newly met minus newly unmet), so
an episode's return is how many more conditions hold at its end than at its start, and undoing
progress costs what it earned. ``terminated`` when every condition holds; ``truncated`` after
``max_steps`` steps.

Info: ``success`` (the step's subgoal succeeded), ``subgoal`` (its text), ``goal_conditions``
(``(description, satisfied)`` pairs), ``satisfied``, ``total``, ``step``. The simulator's failure
reason (``failure_reason``, ``message``) only with ``info_failure_reason=True``: by default the
agent learns what the paper's planner learns, success or failure and what the camera shows.
"""

from __future__ import annotations

import string
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.error import ResetNeeded
from pydantic import ValidationError

from workbench.core.errors import ConfigError
from workbench.core.types import Goal, GoalReport, Observation, Outcome, Subgoal
from workbench.core.world import World
from workbench.gym.actions import ActionError, ActionReader, action_space
from workbench.session.goals import goal_for_instruction
from workbench.sim import kind_of, load_world

DEFAULT_INSTRUCTIONS: dict[str, str] = {
    "kitchen-v1": "Put a chilled apple slice on the dining table",
    "livingroom-v1": "Put the cell phone in the drawer",
    "bedroom-v1": "Put the cell phone on the bed",
    "bathroom-v1": "Put the spray bottle in the garbage can",
    "tabletop-ur5e-v1": "Put the red block in the red box and close it",
}
"""The instruction an environment of each scene gets when none is given: one whose goal the
scene's kind reads and that does not hold at the start of an episode."""

DEFAULT_MAX_STEPS = 30
_CHARSET = string.ascii_letters + string.digits + string.punctuation + " "
_MAX_TEXT = 512


class WorkbenchEnv(gymnasium.Env):
    """One registered scene, one instruction, one subgoal per step.

    The world is built once, at construction, and reset by seed on :meth:`reset` (a scene kind
    whose physics can carry state between episodes gets a new world after an episode that
    stepped it). ``seed`` seeds the first reset that is given none; later unseeded resets draw
    their seeds from the environment's generator, so a seeded run is reproducible throughout.

    Args:
        scene: a scene id of :data:`workbench.sim.SCENES` (``kitchen-v1``).
        instruction: the task; its goal is read by the scene's kind. Default: the scene's entry
            in :data:`DEFAULT_INSTRUCTIONS`, or empty when ``goal`` is given.
        goal: a :class:`~workbench.core.types.Goal` (or its dict) to score instead of the one
            read from the instruction.
        seed: the seed of the first reset that is given none.
        render_mode: ``"rgb_array"`` (``render()`` returns the last frame) or ``None``.
        max_steps: steps before ``truncated``.
        info_failure_reason: put the simulator's failure reason in ``info`` (an ablation: the
            paper's planner never sees it).
        width, height: the frame's size in pixels.

    Raises:
        ConfigError: unknown scene, no goal can be read from the instruction, a malformed
            ``goal``, a goal with no conditions, a bad ``render_mode`` or ``max_steps``.
    """

    metadata: dict[str, Any] = {"render_modes": ["rgb_array"], "render_fps": 2}

    def __init__(
        self,
        scene: str,
        instruction: str | None = None,
        goal: Goal | dict[str, Any] | None = None,
        seed: int | None = None,
        render_mode: str | None = None,
        max_steps: int = DEFAULT_MAX_STEPS,
        info_failure_reason: bool = False,
        width: int = 320,
        height: int = 240,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ConfigError(
                f"render_mode {render_mode!r} is not supported (allowed: rgb_array or None)"
            )
        if int(max_steps) < 1:
            raise ConfigError(f"max_steps must be at least 1, not {max_steps}")
        kind = kind_of(scene)
        self.scene = scene
        self.render_mode = render_mode
        self.max_steps = int(max_steps)
        self.info_failure_reason = bool(info_failure_reason)
        self._size = (width, height)
        self._fresh_per_episode = kind.fresh_per_episode
        self._first_seed = seed
        self._world: World | None = load_world(scene, width=width, height=height, seed=seed or 0)
        try:
            self.vocabulary = self._world.vocabulary()
            self.instruction, self.goal = self._task(instruction, goal)
        except Exception:
            self.close()
            raise
        self.object_types: list[str] = list(self.vocabulary.object_types)
        self._index = {t: i for i, t in enumerate(self.object_types)}
        self._reader = ActionReader(self.vocabulary)
        self.action_space = action_space(self.vocabulary)
        self.observation_space = spaces.Dict(
            {
                "rgb": spaces.Box(0, 255, (height, width, 3), np.uint8),
                "instruction": spaces.Text(
                    max(_MAX_TEXT, len(self.instruction)),
                    min_length=0,
                    charset="".join(sorted(set(_CHARSET) | set(self.instruction))),
                ),
                "detections": spaces.MultiBinary(len(self.object_types)),
            }
        )
        self._steps = 0
        self._stepped = False
        self._started = False
        self._report: GoalReport | None = None
        self._frame: np.ndarray | None = None

    def _task(
        self, instruction: str | None, goal: Goal | dict[str, Any] | None
    ) -> tuple[str, Goal]:
        """The instruction and the goal the episodes score."""
        scene = self.scene
        if instruction is None and goal is None:
            if scene not in DEFAULT_INSTRUCTIONS:
                raise ConfigError(f"scene {scene!r} has no default instruction; pass instruction=")
            instruction = DEFAULT_INSTRUCTIONS[scene]
        instruction = " ".join((instruction or "").split())
        if goal is not None:
            try:
                goal = goal if isinstance(goal, Goal) else Goal.model_validate(goal)
            except ValidationError as e:
                err = e.errors()[0]
                where = ".".join(str(p) for p in err["loc"]) or "goal"
                raise ConfigError(f"goal: field {where!r}: {err['msg']}") from None
        else:
            if not instruction:
                raise ConfigError("the instruction is empty")
            goal = goal_for_instruction(instruction, self.vocabulary).goal
            if goal is None:
                raise ConfigError(
                    f"no goal can be read from {instruction!r} in {scene} (name objects of "
                    "the scene, e.g. 'Put the apple on the dining table', or pass goal=)"
                )
        assert self._world is not None
        if self._world.evaluate(goal).total == 0:
            raise ConfigError(
                f"the goal {goal.task_type} of {goal.object_target!r} has no conditions"
            )
        return instruction, goal

    @property
    def world(self) -> World:
        """The simulated world (for inspection: object states, snapshots)."""
        if self._world is None:
            raise ConfigError("the environment is closed")
        return self._world

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, Any], dict[str, Any]]:
        """Reset the world by seed; ``info`` holds the goal conditions at the start."""
        if seed is None and not self._started:
            seed = self._first_seed
        super().reset(seed=seed)
        if seed is None:
            seed = int(self.np_random.integers(2**31 - 1))
        if self._fresh_per_episode and self._stepped:
            self.world.close()
            self._world = load_world(
                self.scene, width=self._size[0], height=self._size[1], seed=seed
            )
        else:
            self.world.reset(int(seed))
        self._started, self._stepped, self._steps = True, False, 0
        self._report = self.world.evaluate(self.goal)
        return self._observe(), {**self._report_info(self._report), "seed": int(seed)}

    def step(self, action: object) -> tuple[dict[str, Any], float, bool, bool, dict[str, Any]]:
        """Execute one subgoal (indices, text or ``Subgoal``)."""
        if not self._started or self._report is None:
            raise ResetNeeded("call reset() before step()")
        self._steps += 1
        info: dict[str, Any] = {"step": self._steps}
        try:
            subgoal: Subgoal | None = self._reader.read(action)
        except ActionError as e:
            subgoal, info["action_error"] = None, str(e)
        outcome: Outcome | None = None
        if subgoal is not None:
            self._stepped = True
            outcome = self.world.execute(subgoal)
        before, report = self._report, self.world.evaluate(self.goal)
        self._report = report
        info.update(
            success=bool(outcome and outcome.success),
            subgoal=str(subgoal) if subgoal is not None else None,
            **self._report_info(report),
        )
        if self.info_failure_reason and outcome is not None:
            info["failure_reason"] = outcome.reason.value if outcome.reason else None
            info["message"] = outcome.message
        terminated = report.success
        truncated = not terminated and self._steps >= self.max_steps
        reward = float(report.satisfied - before.satisfied)
        return self._observe(), reward, terminated, truncated, info

    def render(self) -> np.ndarray | None:
        """The last frame, for ``render_mode="rgb_array"``."""
        if self.render_mode != "rgb_array":
            return None
        if self._frame is None:
            self._observe()
        assert self._frame is not None
        return self._frame.copy()

    def close(self) -> None:
        """Close the world (and its pybullet client); closing twice is harmless."""
        if self._world is not None:
            self._world.close()
            self._world = None

    def subgoal(self, action: object) -> Subgoal:
        """The subgoal an action names (indices, text or ``Subgoal``).

        Raises:
            ActionError: the action names no subgoal of this scene.
        """
        return self._reader.read(action)

    def action_indices(self, subgoal: Subgoal | str) -> np.ndarray:
        """The index form of a subgoal (or its text) in this scene's action space."""
        return self._reader.indices(self._reader.read(subgoal))

    def _observe(self) -> dict[str, Any]:
        obs: Observation = self.world.observe()
        self._frame = obs.rgb
        seen = np.zeros(len(self.object_types), dtype=np.int8)
        for typ in obs.visible_types:
            if typ in self._index:
                seen[self._index[typ]] = 1
        return {"rgb": obs.rgb, "instruction": self.instruction, "detections": seen}

    @staticmethod
    def _report_info(report: GoalReport) -> dict[str, Any]:
        return {
            "goal_conditions": [(desc, bool(ok)) for desc, ok in report.conditions],
            "satisfied": report.satisfied,
            "total": report.total,
        }


__all__ = ["DEFAULT_INSTRUCTIONS", "DEFAULT_MAX_STEPS", "WorkbenchEnv"]
