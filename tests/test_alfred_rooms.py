"""Rooms built from ALFRED records, their scoring by ALFRED's goal conditions, and the closed loop
on one real record of each room type.

The layouts here are written for the tests (not copied from the data); the closed-loop tests and
the coverage test read the shared valid_seen file, as ``eval alfred`` does.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from sim_support import sg

from workbench.core.errors import ConfigError
from workbench.core.types import Goal
from workbench.evals.alfred_loop import sample
from workbench.evals.suite import SuiteEvalConfig, run_task
from workbench.session.alfred_records import find_record, load_records, record_task
from workbench.sim import ROOMS
from workbench.sim.household.alfred_room import (
    RoomLayout,
    RoomWorlds,
    base_spec,
    record_seed,
    room_spec,
)

DATA = Path(__file__).resolve().parents[2] / "shared" / "data" / "alfred" / "valid_seen.jsonl"
needs_data = pytest.mark.skipif(not DATA.is_file(), reason="shared ALFRED data not present")


def layout(room: str, task_type: str, **kw) -> RoomLayout:
    return RoomLayout.model_validate(
        {
            "id": f"test/{room}-{task_type}/trial_1#0",
            "scene": ROOMS[room],
            "room": room,
            "task_type": task_type,
            **kw,
        }
    )


LIVING_STACK = layout(
    "living_room",
    "Stack",
    scene_objects={"RemoteControl": 2, "Box": 1, "KeyChain": 3, "Pillow": 2, "Statue": 1},
    receptacles=["Sofa", "Box", "Dresser"],
    sources=[["RemoteControl", "Sofa"], ["Box", "CoffeeTable"]],
    pddl_params={
        "object_target": "RemoteControl",
        "mrecep_target": "Box",
        "parent_target": "Dresser",
    },
)
KITCHEN_HEAT = layout(
    "kitchen",
    "Heat",
    scene_objects={"Potato": 2, "Knife": 1, "Apple": 3, "Mug": 2, "Egg": 1},
    receptacles=["Fridge", "Microwave", "DiningTable"],
    sources=[["Knife", "CounterTop"], ["PotatoSliced", "Fridge"]],
    pddl_params={"object_target": "Potato", "object_sliced": True, "parent_target": "DiningTable"},
)
BATH_TWO = layout(
    "bathroom",
    "Pick Two",
    scene_objects={"SoapBar": 3, "Candle": 1, "Cloth": 1},
    receptacles=["Cabinet", "Toilet"],
    sources=[["SoapBar", "Cabinet"]],
    pddl_params={"object_target": "SoapBar", "parent_target": "Toilet"},
)
BED_EXAMINE = layout(
    "bedroom",
    "Examine",
    scene_objects={"AlarmClock": 1, "Book": 2, "Pillow": 1, "Laptop": 1},
    receptacles=["Dresser", "DeskLamp"],
    sources=[["AlarmClock", "Dresser"]],
    pddl_params={"object_target": "AlarmClock", "toggle_target": "DeskLamp"},
)


@pytest.fixture(scope="module")
def rooms():
    keeper = RoomWorlds()
    yield keeper
    keeper.close()


def built(rooms: RoomWorlds, lay: RoomLayout, seed: int = 0):
    world = rooms.get(lay)
    world.reset(record_seed(lay, seed))
    return world


def parents(world, typ: str) -> list[str | None]:
    st = world.state
    return sorted(
        (world.controller.type_of(o.parent) if o.parent else None) or ""
        for o in st.objects.values()
        if o.active and o.type == typ
    )


@pytest.mark.parametrize(
    "lay", [LIVING_STACK, KITCHEN_HEAT, BATH_TWO, BED_EXAMINE], ids=lambda x: x.room
)
def test_sources_start_in_their_receptacles(rooms: RoomWorlds, lay: RoomLayout) -> None:
    for seed in (0, 1, 2):
        world = built(rooms, lay, seed)
        for typ, where in lay.sources:
            whole = typ.removesuffix("Sliced")
            assert where in parents(world, whole), (typ, where, seed)


def test_closed_containers_start_closed_with_their_contents(rooms: RoomWorlds) -> None:
    world = built(rooms, BATH_TWO)
    st = world.state
    soap_in = [o.parent for o in st.objects.values() if o.type == "SoapBar" and o.parent]
    cabinet = next(p for p in soap_in if world.controller.type_of(p) == "Cabinet")
    assert st.furniture[cabinet].open is False
    world = built(rooms, KITCHEN_HEAT)
    fridge = next(f for f in world.scene.furniture if world.scene.furniture[f].type == "Fridge")
    assert world.state.furniture[fridge].open is False
    assert "Fridge" in parents(world, "Potato")


def test_targets_are_present_and_not_already_where_the_goal_wants_them(rooms: RoomWorlds) -> None:
    world = built(rooms, BATH_TWO)
    assert len(parents(world, "SoapBar")) >= 2  # Pick Two: at least two of the target type
    assert "Toilet" not in parents(world, "SoapBar")
    assert (
        world.evaluate(
            Goal(task_type="Pick Two", object_target="SoapBar", parent_target="Toilet")
        ).satisfied
        == 0
    )
    world = built(rooms, LIVING_STACK)
    assert parents(world, "Box") == ["CoffeeTable"]
    assert "Dresser" not in parents(world, "RemoteControl")


def test_the_other_objects_lie_where_their_type_belongs(rooms: RoomWorlds) -> None:
    world = built(rooms, LIVING_STACK)
    keys = parents(world, "KeyChain")
    assert 1 <= len(keys) <= 3 and all(keys)
    assert "Dresser" not in keys  # extras leave the goal's receptacle free
    assert parents(world, "Pillow") and set(parents(world, "Pillow")) <= {
        "Sofa",
        "ArmChair",
        "Ottoman",
        "Bed",
    }


def test_a_room_is_deterministic_from_record_and_seed(rooms: RoomWorlds) -> None:
    def placement(seed: int) -> dict:
        w = built(rooms, LIVING_STACK, seed)
        return {o: (s.parent, s.region) for o, s in w.state.objects.items()} | {
            "agent": tuple(round(v, 6) for v in w.state.agent)
        }

    a, b, c = placement(0), placement(0), placement(5)
    assert a == b
    assert a != c
    # the annotations of one trial share a room and a seed
    other = LIVING_STACK.model_copy(update={"id": LIVING_STACK.id.replace("#0", "#2")})
    assert record_seed(other) == record_seed(LIVING_STACK)
    assert (
        room_spec(base_spec(other.scene), other).objects
        == room_spec(base_spec(LIVING_STACK.scene), LIVING_STACK).objects
    )


def test_a_room_of_the_same_trial_is_reused_and_another_is_built(rooms: RoomWorlds) -> None:
    w1 = rooms.get(LIVING_STACK)
    n = rooms.built
    w2 = rooms.get(LIVING_STACK.model_copy(update={"id": LIVING_STACK.id.replace("#0", "#1")}))
    assert w1 is w2 and rooms.built == n
    w3 = rooms.get(LIVING_STACK.model_copy(update={"sources": [["RemoteControl", "ArmChair"]]}))
    assert w3 is not w1 and rooms.built == n + 1


def test_what_the_workbench_cannot_build_is_declined_with_a_reason() -> None:
    bad = layout(
        "bedroom",
        "Pick",
        receptacles=["Fridge"],
        sources=[["Book", "Bed"]],
        pddl_params={"object_target": "Book", "parent_target": "Fridge"},
    )
    with pytest.raises(ConfigError, match="no Fridge"):
        room_spec(base_spec(bad.scene), bad)
    ghost = layout(
        "kitchen",
        "Pick",
        sources=[["Hammer", "CounterTop"]],
        pddl_params={"object_target": "Hammer", "parent_target": "DiningTable"},
    )
    with pytest.raises(ConfigError, match="no Hammer"):
        room_spec(base_spec(ghost.scene), ghost)


def test_scoring_in_the_new_rooms_on_hand_made_states(rooms: RoomWorlds) -> None:
    world = built(rooms, BED_EXAMINE)
    goal = Goal(task_type="Examine", object_target="AlarmClock", toggle_target="DeskLamp")
    assert world.evaluate(goal).satisfied == 0
    assert world.execute(sg("Pickup", "AlarmClock")).success
    assert (world.evaluate(goal).satisfied, world.evaluate(goal).total) == (1, 2)
    lamp = world.execute(sg("ToggleOn", "DeskLamp"))
    assert lamp.success
    assert world.evaluate(goal).success  # holding it with a lamp on near the agent

    world = built(rooms, LIVING_STACK)
    goal = Goal(
        task_type="Stack",
        object_target="RemoteControl",
        mrecep_target="Box",
        parent_target="Dresser",
    )
    box = next(o for o, s in world.state.objects.items() if s.type == "Box")
    remote = next(o for o, s in world.state.objects.items() if s.type == "RemoteControl")
    world.set_open(box, True) if box in world.scene.furniture else None
    world.place_object(box, "Dresser_1")
    assert world.evaluate(goal).satisfied == 1
    world.place_object(remote, box)
    assert world.evaluate(goal).success


def test_scoring_a_sliced_target(rooms: RoomWorlds) -> None:
    world = built(rooms, KITCHEN_HEAT)
    goal = Goal(
        task_type="Heat", object_target="Potato", object_sliced=True, parent_target="DiningTable"
    )
    rep = world.evaluate(goal)
    assert (rep.satisfied, rep.total) == (0, 4)
    pick = Goal(
        task_type="Pick", object_target="Potato", object_sliced=True, parent_target="DiningTable"
    )
    potato = next(o for o, s in world.state.objects.items() if s.type == "Potato" and s.active)
    world.place_object(potato, "CounterTop_1")
    assert world.execute(sg("Pickup", "Knife")).success
    assert world.execute(sg("Slice", "Potato")).success
    assert world.evaluate(pick).satisfied == 1  # sliced, but no slice on the table yet
    assert world.execute(sg("Put", "Knife", "CounterTop")).success
    assert world.execute(sg("Pickup", "PotatoSliced")).success
    assert world.execute(sg("Put", "PotatoSliced", "DiningTable")).success
    assert world.evaluate(pick).success
    piece = world.state.held or next(
        o
        for o, s in world.state.objects.items()
        if s.type == "PotatoSliced"
        and s.parent
        and world.controller.type_of(s.parent) == "DiningTable"
    )
    world.state.heated.add(piece)
    assert world.evaluate(goal).success


@needs_data
def test_every_valid_seen_record_gets_a_room() -> None:
    records = load_records(DATA)
    assert len(records) == 820
    for rec in records:
        task = record_task(rec)
        lay = RoomLayout.model_validate(task.layout)
        spec = room_spec(base_spec(lay.scene), lay)
        types = {o.type for o in spec.objects}
        assert rec.pddl_params["object_target"].removesuffix("Sliced") in types or (
            rec.pddl_params["object_target"] in types
        ), rec.id


REAL = {"kitchen": 1, "living_room": 3, "bedroom": 37, "bathroom": 40}
"""A record of each room type by index in valid_seen: a sliced Heat (a potato in the fridge), a
Pick, a Stack with a bowl, a Pick Two."""


@needs_data
@pytest.mark.parametrize("room", list(REAL))
def test_one_real_record_of_each_room_closed_loop(room: str) -> None:
    rec = load_records(DATA)[REAL[room]]
    task = record_task(rec)
    row = run_task(task, SuiteEvalConfig(suite="alfred:test"))
    assert row["room"] == room
    assert row["success"], (row["instruction"], row["plan"], row["goal_conditions"])
    assert row["gc_satisfied"] == row["gc_total"] >= 1
    g = task.goal
    target = g.object_target + ("Sliced" if g.object_sliced else "")
    where = {o["type"]: o.get("parent") for o in row["final_state"]}
    assert where.get(target) == (g.mrecep_target or g.parent_target)


@needs_data
def test_records_by_id_index_and_spread_sample() -> None:
    records = load_records(DATA)
    assert find_record(records, "5").id == records[5].id
    assert find_record(records, records[7].id) is records[7]
    with pytest.raises(ConfigError, match="out of range"):
        find_record(records, "9999")
    with pytest.raises(ConfigError, match="no record"):
        find_record(records, "valid_seen/nothing#0")
    picked = sample(records, 10)
    assert len(picked) == 10 and len({r.id for r in picked}) == 10
    assert {json.dumps(r.task_type) for r in picked} != {json.dumps(records[0].task_type)}


def test_a_laptop_closes_and_opens_as_object_state(rooms: RoomWorlds) -> None:
    lay = layout(
        "bedroom",
        "Examine",
        scene_objects={"Laptop": 1, "Book": 1},
        receptacles=["Desk", "DeskLamp"],
        sources=[["Laptop", "Desk"]],
        pddl_params={"object_target": "Laptop", "toggle_target": "DeskLamp"},
    )
    world = built(rooms, lay)
    assert not world.execute(sg("Open", "Laptop")).success  # laptops start open
    out = world.execute(sg("Close", "Laptop"))
    assert out.success and out.instance
    state = {s.id: s for s in world.object_states()}
    assert state[out.instance].open is False
    assert world.execute(sg("Pickup", "Laptop")).success
    assert world.execute(sg("Open", "Laptop")).success  # the one in hand
    assert world.state.objects[out.instance].open


@needs_data
def test_a_record_session_records_its_room_and_replays_identically(tmp_path: Path) -> None:
    from workbench.session.replay import replay_session

    task = record_task(load_records(DATA)[REAL["bedroom"]])
    row = run_task(task, SuiteEvalConfig(suite="alfred:test", sessions_dir=str(tmp_path)))
    assert row["success"]
    session = next(tmp_path.rglob("events.jsonl")).parent
    started = json.loads(session.joinpath("events.jsonl").read_text().splitlines()[0])
    assert started["config"]["room"]["room"] == "bedroom"
    assert replay_session(session).identical
