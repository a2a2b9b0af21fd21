"""The goal reader: a typed instruction's end state read on its own, and checked against the
planner's reading. Every sentence here was written for these tests."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from workbench.language.goal_check import compare, read_goal
from workbench.language.goal_words import read_goal_words

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def kitchen_types(kitchen) -> tuple[str, ...]:
    """The shared kitchen's vocabulary."""
    return tuple(kitchen.vocabulary().object_types)


def _conditions(text: str, kitchen_types: tuple[str, ...]) -> list[dict[str, object]]:
    return read_goal_words(text, kitchen_types).all_conditions


def test_the_goal_reader_shares_only_the_vocabulary_with_the_planner() -> None:
    """Its module imports none of the planner's role, clause or task-type readers."""
    planner = {
        "workbench.language.interpret",
        "workbench.language.reading",
        "workbench.language.placing",
        "workbench.language.state_change",
        "workbench.language.containers",
        "workbench.language.examine",
        "workbench.language.analysis",
        "workbench.llm",
    }
    tree = ast.parse((ROOT / "workbench/language/goal_words.py").read_text())
    imported = {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.module} | {
        a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names
    }
    assert not {m for m in imported if any(m.startswith(p) for p in planner)}


@pytest.mark.parametrize(
    ("text", "conditions"),
    [
        ("Set the ladle down in the sink.", [{"object": "Ladle", "parent": "SinkBasin"}]),
        (
            "Grab the egg from the pan and drop it into the pot.",
            [{"object": "Egg", "parent": "Pot"}],
        ),
        (
            "Warm the mug up and leave it on the dining table.",
            [{"object": "Mug", "state": "hot", "parent": "DiningTable"}],
        ),
        ("Chill a tomato in the fridge.", [{"object": "Tomato", "state": "cold"}]),
        (
            "Put the potato in the fridge for a while, then on the counter.",
            [{"object": "Potato", "state": "cold", "parent": "CounterTop"}],
        ),
        (
            "Cut the lettuce and put a piece in the bowl.",
            [{"object": "LettuceSliced", "parent": "Bowl"}],
        ),
        ("Put both forks in the drawer.", [{"object": "Fork", "parent": "Drawer", "count": 2}]),
        (
            "Put the salt shaker and the pepper shaker in the cabinet.",
            [
                {"object": "SaltShaker", "parent": "Cabinet"},
                {"object": "PepperShaker", "parent": "Cabinet"},
            ],
        ),
        (
            "Put the spoon in a cup and put the cup on the side table.",
            [{"object": "Spoon", "parent": "Cup"}, {"object": "Cup", "parent": "SideTable"}],
        ),
        (
            "Carry a bowl with an egg in it to the dining table.",
            [{"object": "Egg", "parent": "Bowl"}, {"object": "Bowl", "parent": "DiningTable"}],
        ),
        (
            "Look at the kettle by the light of the lamp.",
            [{"object": "Kettle", "state": "held"}, {"object": "DeskLamp", "state": "on"}],
        ),
        (
            "Leave the knife in the drawer and take the spatula to the counter.",
            [{"object": "Spatula", "parent": "CounterTop"}],
        ),
        ("Pick up the plate on the shelf.", [{"object": "Plate", "state": "held"}]),
    ],
)
def test_an_end_state_is_read_from_the_words(text, conditions, kitchen_types) -> None:
    assert _conditions(text, kitchen_types) == conditions


def test_negations_reach_the_goal(kitchen_types) -> None:
    assert _conditions("Put any knife but the butter knife on the counter.", kitchen_types) == [
        {"object": "Knife", "parent": "CounterTop"}
    ]
    words = read_goal_words("Put the plate that isn't dirty in the cabinet.", kitchen_types)
    assert words.conditions == ({"object": "Plate", "parent": "Cabinet"},)
    assert words.wanted == ({"object": "Plate", "parent": "Cabinet", "state": "clean"},)
    # judged as ALFRED's Pick, with the clean plate checked beside it (not a Clean task)
    assert words.goal is not None and words.goal.task_type == "Pick"
    assert words.goal.conditions == [{"object": "Plate", "parent": "Cabinet", "state": "clean"}]
    reading = read_goal("Put the egg in the bowl, not the brown one.", kitchen_types)
    assert reading is not None and "cannot be honoured" in reading.doubt


@pytest.mark.parametrize(
    ("text", "task"),
    [
        (
            "Put a chilled tomato slice on the dining table.",
            ("Cool", "Tomato", True, "DiningTable"),
        ),
        ("Put both forks in the drawer.", ("Pick Two", "Fork", False, "Drawer")),
        (
            "Put the spoon in a cup and put the cup on the side table.",
            ("Stack", "Spoon", False, "SideTable"),
        ),
        ("Look at the kettle by the light of the lamp.", ("Examine", "Kettle", False, "")),
        ("Chill a tomato in the fridge.", ("conditions", "Tomato", False, "")),
    ],
)
def test_conditions_of_a_task_s_shape_are_judged_as_that_task(text, task, kitchen_types) -> None:
    goal = read_goal_words(text, kitchen_types).goal
    assert goal is not None
    assert (goal.task_type, goal.object_target, goal.object_sliced, goal.parent_target) == task


def test_a_prohibition_has_no_goal(kitchen_types) -> None:
    assert read_goal_words("Don't move the kettle.", kitchen_types).goal is None


def test_readings_that_ask_for_the_same_agree() -> None:
    goal = [{"object": "Egg", "state": "cold"}]
    # the planner's own choice of a place where the words name none is not a disagreement
    assert compare(goal, [{"object": "Egg", "state": "cold", "parent": "CounterTop"}]) == ""
    assert compare(goal, [{"object": "Egg", "parent": "CounterTop"}]) != ""  # not chilled
    assert compare(goal, [{"object": "Tomato", "state": "cold"}]) != ""
    assert (
        compare([{"object": "Fork", "parent": "Drawer"}], [{"object": "Fork", "parent": "Sink"}])
        != ""
    )
    assert compare(
        [{"object": "Fork", "parent": "Drawer", "count": 2}],
        [{"object": "Fork", "parent": "Drawer"}],
    )


def test_a_planner_misreading_is_a_doubt_naming_both_readings(kitchen_types) -> None:
    reading = read_goal(
        "Leave the spoon in the drawer and bring the fork to the table.", kitchen_types
    )
    assert reading is not None and reading.goal is not None
    assert (reading.goal.object_target, reading.goal.parent_target) == ("Fork", "DiningTable")
    assert "the planner read 'Spoon in DiningTable'" in reading.doubt
    assert "the goal reader 'Fork in DiningTable'" in reading.doubt


def test_two_agreeing_readings_carry_no_doubt(kitchen_types) -> None:
    reading = read_goal("Rinse a plate and set it on the dining table.", kitchen_types)
    assert reading is not None and reading.doubt == ""
    assert reading.goal is not None
    assert (reading.goal.task_type, reading.goal.object_target) == ("Clean", "Plate")


def test_a_planner_misreading_cannot_confirm_itself(run_episode) -> None:
    """The planner moves the spoon; the goal reader wants the fork: no success is claimed."""
    result, runner = run_episode("Leave the spoon in the drawer and bring the fork to the table.")
    moved = {s["object"] for s in result["plan"] if s["action"] == "Pickup"}
    assert "Spoon" in moved  # the planner's misreading, which this test is about
    assert result["success"] is not True
    if result["plan_completed"]:
        assert result["success"] is None
        assert "the planner read 'Spoon in DiningTable'" in result["unconfirmed"]
    (goal,) = [e for e in runner.log.events if e.kind == "goal"]
    assert goal.source == "planner" and "Fork" in str(goal.goal)
