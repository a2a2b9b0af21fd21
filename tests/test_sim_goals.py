"""Goal evaluation per ALFRED task type, and a scripted expert episode per task type."""

from __future__ import annotations

import pytest
from sim_support import run_task, sg

from workbench.core.errors import ConfigError
from workbench.core.types import Goal
from workbench.sim import load_world
from workbench.sim.household.world import KitchenWorld


@pytest.fixture(scope="module")
def world() -> KitchenWorld:
    w = load_world("kitchen-v1", seed=0)
    yield w
    w.close()


@pytest.fixture
def w(world: KitchenWorld) -> KitchenWorld:
    world.reset(0)
    for oid in ("Apple_1", "Apple_2", "Knife_1", "Book_1"):
        world.place_object(oid, "DiningTable_1")
    return world


def score(w: KitchenWorld, **kw) -> tuple[int, int]:
    rep = w.evaluate(Goal(**kw))
    return rep.satisfied, rep.total


def test_pick(w: KitchenWorld) -> None:
    assert score(w, task_type="Pick", object_target="Apple", parent_target="DiningTable") == (1, 1)
    assert score(w, task_type="Pick", object_target="Apple", parent_target="Fridge") == (0, 1)
    assert score(
        w, task_type="pick_and_place_simple", object_target="Apple", parent_target="DiningTable"
    ) == (1, 1)
    assert score(
        w, task_type="Pick", object_target="Apple", parent_target="DiningTable", object_sliced=True
    ) == (0, 2)


def test_examine(w: KitchenWorld) -> None:
    goal = {"task_type": "Examine", "object_target": "Book", "toggle_target": "DeskLamp"}
    assert score(w, **goal) == (0, 2)
    w.place_object("Book_1", "SideTable_1")
    assert w.execute(sg("Pickup", "Book")).success
    assert score(w, **goal) == (1, 2)
    assert w.execute(sg("ToggleOn", "DeskLamp")).success
    assert score(w, **goal) == (2, 2)
    assert w.execute(sg("Put", "Book", "SideTable")).success
    assert score(w, **goal) == (1, 2)
    assert w.execute(sg("Pickup", "Apple")).success
    assert score(w, **goal) == (0, 2)


def test_heat_cool_clean_count_three(w: KitchenWorld) -> None:
    for t in ("Heat", "Cool", "Clean"):
        assert score(w, task_type=t, object_target="Apple", parent_target="DiningTable") == (1, 3)
    w.state.heated.add("Apple_1")
    assert score(w, task_type="Heat", object_target="Apple", parent_target="DiningTable") == (3, 3)
    assert score(w, task_type="Heat", object_target="Apple", parent_target="CounterTop") == (1, 3)


def test_pick_two_needs_two_in_the_same_receptacle(w: KitchenWorld) -> None:
    goal = {"task_type": "Pick Two", "object_target": "Apple", "parent_target": "DiningTable"}
    assert score(w, **goal) == (2, 2)
    w.place_object("Apple_2", "CounterTop_1")
    assert score(w, **goal) == (1, 2)
    assert score(
        w,
        task_type="Pick Two",
        object_target="Apple",
        parent_target="DiningTable",
        object_sliced=True,
    ) == (0, 4)


def test_stack(w: KitchenWorld) -> None:
    goal = {
        "task_type": "Stack",
        "object_target": "Apple",
        "mrecep_target": "Bowl",
        "parent_target": "CounterTop",
    }
    w.place_object("Bowl_1", "DiningTable_1")
    w.place_object("Apple_1", "Bowl_1")
    assert score(w, **goal) == (1, 3)
    w.place_object("Bowl_1", "CounterTop_1")
    assert w.state.objects["Apple_1"].parent == "Bowl_1"
    assert score(w, **goal) == (3, 3)


def test_explicit_conditions(w: KitchenWorld) -> None:
    cond = [
        {"object": "Apple", "parent": "DiningTable", "count": 2},
        {"object": "Fridge", "state": "closed"},
    ]
    rep = w.evaluate(Goal(task_type="custom", object_target="Apple", conditions=cond))
    assert rep.success and rep.total == 2
    rep = w.evaluate(
        Goal(
            task_type="Pick",
            object_target="Apple",
            parent_target="DiningTable",
            conditions=[{"object": "Apple", "state": "hot"}],
        )
    )
    assert rep.total == 2 and rep.satisfied == 1
    with pytest.raises(ConfigError):
        w.evaluate(
            Goal(task_type="custom", object_target="Apple", conditions=[{"objekt": "Apple"}])
        )
    with pytest.raises(ConfigError):
        w.evaluate(
            Goal(
                task_type="custom",
                object_target="Apple",
                conditions=[{"object": "Apple", "state": "wet"}],
            )
        )
    with pytest.raises(ConfigError, match="unknown task type"):
        w.evaluate(Goal(task_type="Juggle", object_target="Apple"))


def test_cool_sliced_apple_expert_sequence(world: KitchenWorld) -> None:
    world.reset(0)
    plan = [
        ("Pickup", "Knife"),
        ("Slice", "Apple"),
        ("Put", "Knife", "CounterTop"),
        ("Pickup", "AppleSliced"),
        ("Open", "Fridge"),
        ("Put", "AppleSliced", "Fridge"),
        ("Close", "Fridge"),
        ("Open", "Fridge"),
        ("Pickup", "AppleSliced"),
        ("Close", "Fridge"),
        ("Put", "AppleSliced", "DiningTable"),
    ]
    for step in plan:
        out = world.execute(sg(*step))
        assert out.success, out
    rep = world.evaluate(
        Goal(
            task_type="Cool", object_target="Apple", parent_target="DiningTable", object_sliced=True
        )
    )
    assert rep.success and rep.total == 4, rep.conditions
    piece = next(
        s for s in world.object_states() if s.type == "AppleSliced" and s.parent == "DiningTable"
    )
    assert piece.cold is True and piece.sliced is True


EPISODES = [
    Goal(task_type="Pick", object_target="Tomato", parent_target="Fridge"),
    Goal(task_type="Examine", object_target="Book", toggle_target="DeskLamp"),
    Goal(task_type="Clean", object_target="Plate", parent_target="CounterTop"),
    Goal(task_type="Heat", object_target="Potato", parent_target="DiningTable", object_sliced=True),
    Goal(task_type="Cool", object_target="WineBottle", parent_target="DiningTable"),
    Goal(task_type="Pick Two", object_target="Spoon", parent_target="CounterTop"),
    Goal(task_type="Stack", object_target="Fork", mrecep_target="Mug", parent_target="Shelf"),
]


@pytest.mark.parametrize("goal", EPISODES, ids=lambda g: g.task_type)
@pytest.mark.parametrize("seed", [1, 6])
def test_expert_episode_succeeds(world: KitchenWorld, goal: Goal, seed: int) -> None:
    world.reset(seed)
    rep, ex = run_task(world, goal)
    assert rep.success, (rep.conditions, [str(o.subgoal) for o in ex.log])
    assert all(o.reason is None for o in ex.log if o.success)


def test_a_typed_instruction_naming_several_objects_has_a_condition_for_each(
    w: KitchenWorld,
) -> None:
    from workbench.session.goals import goal_for_instruction

    reading = goal_for_instruction(
        "Rinse the fork and the spoon, then put them in the drawer", w.vocabulary()
    )
    goal = reading.goal
    assert goal is not None and reading.doubt == ""
    assert (goal.task_type, goal.object_target, goal.parent_target) == ("Clean", "Fork", "Drawer")
    assert goal.conditions == [{"object": "Spoon", "parent": "Drawer", "state": "clean"}]
    assert w.evaluate(goal).total == 4
