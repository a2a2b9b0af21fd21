"""The scenes as Gymnasium environments: the API checker, seeds, both action forms, rewards."""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

from gymnasium.utils.env_checker import check_env  # noqa: E402

import workbench.gym  # noqa: E402
from workbench.core.errors import ConfigError  # noqa: E402
from workbench.core.types import Goal, Subgoal  # noqa: E402
from workbench.gym import WorkbenchEnv, env_id, env_ids  # noqa: E402
from workbench.sim import SCENES  # noqa: E402

README = Path(__file__).resolve().parents[1] / "README.md"
PICK = "Put the apple on the dining table"


@pytest.fixture(scope="module")
def pick_env():
    env = gymnasium.make("workbench/Kitchen-v1", instruction=PICK)
    yield env
    env.close()


def test_every_scene_is_registered_under_a_versioned_id() -> None:
    assert set(env_ids().values()) == set(SCENES.keys())
    assert env_id("kitchen-v1") == "workbench/Kitchen-v1"
    assert env_id("livingroom-v1") == "workbench/Livingroom-v1"
    assert env_id("tabletop-ur5e-v1") == "workbench/TabletopUR5e-v1"
    for gym_id in env_ids():
        assert gymnasium.spec(gym_id).kwargs == {"scene": env_ids()[gym_id]}
    assert workbench.gym.register_envs() == list(env_ids())


@pytest.mark.parametrize("scene", SCENES.keys())
def test_every_environment_passes_the_gymnasium_checker(scene: str) -> None:
    env = gymnasium.make(env_id(scene), render_mode="rgb_array")
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            check_env(env.unwrapped)
        assert [str(w.message) for w in caught] == []
        obs, _ = env.reset(seed=0)
        frame = env.render()
        assert np.array_equal(frame, obs["rgb"])
        assert frame.dtype == np.uint8 and frame.shape == env.observation_space["rgb"].shape
    finally:
        env.close()


def test_the_same_seed_gives_the_same_first_observation(pick_env) -> None:
    first, _ = pick_env.reset(seed=7)
    pick_env.step("Pickup(Apple)")
    again, _ = pick_env.reset(seed=7)
    assert first["rgb"].tobytes() == again["rgb"].tobytes()
    assert np.array_equal(first["detections"], again["detections"])
    other = gymnasium.make("workbench/Kitchen-v1", instruction=PICK, seed=7)
    try:
        fresh, info = other.reset()
        assert info["seed"] == 7
        assert fresh["rgb"].tobytes() == first["rgb"].tobytes()
    finally:
        other.close()


def test_detections_are_the_types_visible_in_the_frame(pick_env) -> None:
    obs, _ = pick_env.reset(seed=0)
    types = pick_env.unwrapped.object_types
    seen = {types[i] for i in np.flatnonzero(obs["detections"])}
    assert seen == pick_env.unwrapped.world.observe().visible_types
    assert obs["instruction"] == PICK


def test_text_and_index_actions_name_the_same_subgoal(pick_env) -> None:
    env = pick_env.unwrapped
    index = env.action_indices("Put(Apple, DiningTable)")
    assert env.action_space.contains(index)
    assert env.subgoal(index) == Subgoal(action="Put", object="Apple", receptacle="DiningTable")
    assert env.subgoal("put the apple on the dining table") == env.subgoal(index)
    none = env.action_indices("Pickup(Apple)")
    assert none[2] == len(env.object_types)

    pick_env.reset(seed=3)
    by_text = pick_env.step("Pickup(Apple)")
    pick_env.reset(seed=3)
    by_index = pick_env.step(none)
    assert by_text[0]["rgb"].tobytes() == by_index[0]["rgb"].tobytes()
    assert by_text[1:] == by_index[1:]
    assert by_text[4]["subgoal"] == "Pickup(Apple)" and by_text[4]["success"]


def test_a_scripted_plan_earns_one_reward_per_condition_and_terminates() -> None:
    env = gymnasium.make("workbench/Kitchen-v1")
    plan = [
        "Pickup(Knife)",
        "Slice(Apple)",
        "Put(Knife, CounterTop)",
        "Pickup(AppleSliced)",
        "Open(Fridge)",
        "Put(AppleSliced, Fridge)",
        "Close(Fridge)",
        "Open(Fridge)",
        "Pickup(AppleSliced)",
        "Put(AppleSliced, DiningTable)",
    ]
    try:
        obs, info = env.reset(seed=0)
        assert obs["instruction"] == "Put a chilled apple slice on the dining table"
        assert (info["satisfied"], info["total"]) == (0, 4)
        rewards, ends = [], []
        for action in plan:
            _, reward, terminated, truncated, info = env.step(action)
            assert info["success"], action
            rewards.append(reward)
            ends.append((terminated, truncated))
        assert sum(rewards) == 4.0 and min(rewards) == 0.0
        assert ends == [(False, False)] * (len(plan) - 1) + [(True, False)]
        assert all(ok for _, ok in info["goal_conditions"])
    finally:
        env.close()


def test_undoing_a_condition_costs_what_it_earned() -> None:
    env = gymnasium.make("workbench/Kitchen-v1", instruction="Put the kettle on the dining table")
    try:
        env.reset(seed=0)
        env.step("Pickup(Kettle)")
        assert env.step("Put(Kettle, DiningTable)")[1:3] == (1.0, True)
        _, reward, terminated, _, info = env.step("Pickup(Kettle)")
        assert (reward, terminated, info["satisfied"], info["success"]) == (-1.0, False, 0, True)
    finally:
        env.close()


def test_an_episode_is_truncated_at_max_steps() -> None:
    env = gymnasium.make("workbench/Kitchen-v1", instruction=PICK, max_steps=2)
    try:
        env.reset(seed=0)
        assert env.step("Close(Fridge)")[2:4] == (False, False)
        assert env.step("Close(Fridge)")[2:4] == (False, True)
    finally:
        env.close()


@pytest.mark.parametrize(
    ("action", "error"),
    [
        ("fly to the moon", r"no subgoal could be read from 'fly to the moon'"),
        ("Pickup(Apple)\nPickup(Knife)", r"one subgoal per step"),
        ([99, 0, 0], r"out of range"),
        ([1, 2], r"3 entries"),
    ],
)
def test_an_action_that_names_no_subgoal_is_a_failed_step(pick_env, action, error) -> None:
    before, _ = pick_env.reset(seed=0)
    obs, reward, terminated, truncated, info = pick_env.step(action)
    assert re.search(error, info["action_error"]), info["action_error"]
    assert "\n" not in info["action_error"]
    assert (reward, terminated, truncated, info["success"], info["subgoal"]) == (
        0.0,
        False,
        False,
        False,
        None,
    )
    assert obs["rgb"].tobytes() == before["rgb"].tobytes()


def test_the_failure_reason_is_given_only_when_asked(pick_env) -> None:
    pick_env.reset(seed=0)
    info = pick_env.step("Put(Apple, Fridge)")[4]
    assert not info["success"]
    assert "failure_reason" not in info and "message" not in info
    told = gymnasium.make("workbench/Kitchen-v1", instruction=PICK, info_failure_reason=True)
    try:
        told.reset(seed=0)
        info = told.step("Put(Apple, Fridge)")[4]
        assert info["failure_reason"] == "nothing_held" and info["message"]
        assert told.step("Pickup(Apple)")[4]["failure_reason"] is None
    finally:
        told.close()


def test_a_goal_may_be_given_instead_of_read() -> None:
    goal = Goal(task_type="Pick", object_target="Mug", parent_target="DiningTable")
    for given in (goal, goal.model_dump()):
        env = WorkbenchEnv("kitchen-v1", goal=given)
        try:
            obs, info = env.reset(seed=0)
            assert obs in env.observation_space and obs["instruction"] == ""
            assert env.goal == goal and info["goal_conditions"][0][0].startswith("a Mug")
        finally:
            env.close()


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"instruction": "Sing me a song"}, r"no goal can be read from 'Sing me a song'"),
        ({"instruction": "   "}, r"the instruction is empty"),
        ({"goal": {"task_type": "Pick"}}, r"goal: field 'object_target'"),
        ({"render_mode": "ansi"}, r"render_mode 'ansi'"),
        ({"max_steps": 0}, r"max_steps must be at least 1"),
    ],
)
@pytest.mark.filterwarnings("ignore:.*render_mode='ansi':UserWarning")
def test_bad_configuration_is_a_one_line_config_error(kwargs, message) -> None:
    with pytest.raises(ConfigError, match=message) as err:
        gymnasium.make("workbench/Kitchen-v1", **kwargs)
    assert "\n" not in str(err.value)


def test_an_unknown_scene_is_a_config_error() -> None:
    with pytest.raises(ConfigError, match="unknown scene 'attic-v1'"):
        WorkbenchEnv("attic-v1")


def _python_blocks(text: str, heading: str) -> list[str]:
    section = text.split(f"\n## {heading}\n", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```python\n(.*?)```", section, re.S)


def test_the_readme_snippets_run_as_written(capsys) -> None:
    blocks = _python_blocks(README.read_text(encoding="utf-8"), "Gymnasium")
    assert len(blocks) == 2
    for block in blocks:
        exec(compile(block, str(README), "exec"), {"__name__": "__readme__"})
    out = capsys.readouterr().out
    assert "goal conditions" in out and "Put(Apple, DiningTable) True 1.0" in out
