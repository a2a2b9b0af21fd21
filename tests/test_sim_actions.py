"""Controller actions: every precondition's typed failure reason, and ALFRED's state rules."""

from __future__ import annotations

import numpy as np
import pytest
from sim_support import Expert, sg

from workbench.core.types import FailureReason as R
from workbench.sim import load_world
from workbench.sim.household import rules
from workbench.sim.household.world import KitchenWorld


@pytest.fixture(scope="module")
def world() -> KitchenWorld:
    w = load_world("kitchen-v1", seed=0)
    yield w
    w.close()


@pytest.fixture
def w(world: KitchenWorld) -> KitchenWorld:
    """Seed 0, with both apples, both mugs and the bread on the dining table, the fridge closed."""
    world.reset(0)
    for oid in ("Apple_1", "Apple_2", "Bread_1", "Mug_1", "Mug_2", "Knife_1"):
        world.place_object(oid, "DiningTable_1")
    return world


def run(w: KitchenWorld, *args):
    return w.execute(sg(*args))


def expect(w: KitchenWorld, reason: R, *args) -> None:
    out = run(w, *args)
    assert not out.success and out.reason == reason, out
    assert out.message


def ok(w: KitchenWorld, *args):
    out = run(w, *args)
    assert out.success, out
    return out


@pytest.mark.parametrize(
    ("setup", "step", "reason"),
    [
        ([], ("Dance", "Apple"), R.UNKNOWN_ACTION),
        ([], ("Pickup", "Vase"), R.UNKNOWN_OBJECT),
        ([], ("Pickup", "Fridge"), R.NOT_PICKUPABLE),
        ([("Pickup", "Apple")], ("Pickup", "Bread"), R.HANDS_FULL),
        ([], ("Put", "Apple", "DiningTable"), R.NOTHING_HELD),
        ([("Pickup", "Apple")], ("Put", "Bread", "DiningTable"), R.WRONG_OBJECT_HELD),
        ([("Pickup", "Apple")], ("Put", "Apple", "Faucet"), R.NOT_A_RECEPTACLE),
        ([("Pickup", "Apple")], ("Put", "Apple", "Vase"), R.UNKNOWN_OBJECT),
        ([("Pickup", "Apple")], ("Put", "Apple", "Drawer"), R.DOES_NOT_FIT),
        ([("Pickup", "Apple")], ("Put", "Apple", "Fridge"), R.RECEPTACLE_CLOSED),
        ([], ("Open", "DiningTable"), R.NOT_OPENABLE),
        ([("Open", "Fridge")], ("Open", "Fridge"), R.ALREADY_OPEN),
        ([], ("Close", "Drawer"), R.ALREADY_CLOSED),
        ([], ("ToggleOn", "Fridge"), R.NOT_TOGGLEABLE),
        ([("ToggleOn", "DeskLamp")], ("ToggleOn", "DeskLamp"), R.ALREADY_ON),
        ([], ("ToggleOff", "Faucet"), R.ALREADY_OFF),
        ([("Open", "Microwave")], ("ToggleOn", "Microwave"), R.DOOR_OPEN),
        ([("Pickup", "Knife")], ("Slice", "Mug"), R.NOT_SLICEABLE),
        ([("Pickup", "Knife")], ("Slice", "AppleSliced"), R.ALREADY_SLICED),
        ([], ("Slice", "Apple"), R.NO_KNIFE),
        ([("Pickup", "Mug")], ("Slice", "Apple"), R.NO_KNIFE),
        ([], ("Pickup", "AppleSliced"), R.NOT_VISIBLE),
        (
            [
                ("Pickup", "Knife"),
                ("Slice", "Apple"),
                ("Put", "Knife", "DiningTable"),
                ("Pickup", "AppleSliced"),
            ],
            ("Pickup", "Knife"),
            R.HANDS_FULL,
        ),
    ],
    ids=lambda v: v.value if isinstance(v, R) else None,
)
def test_precondition_failures(w: KitchenWorld, setup, step, reason: R) -> None:
    for s in setup:
        ok(w, *s)
    before = w.object_states()
    expect(w, reason, *step)
    assert w.object_states() == before


def test_no_room(w: KitchenWorld) -> None:
    w.place_object("Mug_1", "CoffeeMachine_1")
    ok(w, "Pickup", "Mug")
    assert w.state.held == "Mug_2"
    expect(w, R.NO_ROOM, "Put", "Mug", "CoffeeMachine")
    ok(w, "Put", "Mug", "DiningTable")


def test_out_of_reach(w: KitchenWorld) -> None:
    spec = w.scene.spec.agent
    old = spec.reach
    spec.reach = 0.3
    try:
        expect(w, R.OUT_OF_REACH, "Pickup", "Apple")
    finally:
        spec.reach = old


def test_already_sliced_when_every_whole_is_cut(w: KitchenWorld) -> None:
    ok(w, "Pickup", "Knife")
    ok(w, "Slice", "Bread")
    expect(w, R.ALREADY_SLICED, "Slice", "Bread")


def test_hidden_object_needs_the_container_opened(w: KitchenWorld) -> None:
    w.place_object("Apple_1", "Fridge_1")
    w.place_object("Apple_2", "Fridge_1")
    out = run(w, "Pickup", "Apple")
    assert out.reason == R.NOT_VISIBLE and out.instance in ("Apple_1", "Apple_2")
    ok(w, "Open", "Fridge")
    picked = ok(w, "Pickup", "Apple")
    assert w.state.held == picked.instance
    ok(w, "Close", "Fridge")


def test_open_after_failure_opens_the_cabinet_in_front(w: KitchenWorld) -> None:
    w.place_object("SaltShaker_1", "Cabinet_4")
    w.place_object("SaltShaker_2", "Cabinet_4")
    out = run(w, "Pickup", "SaltShaker")
    assert out.reason == R.NOT_VISIBLE
    assert ok(w, "Open", "Cabinet").instance == "Cabinet_4"
    ok(w, "Pickup", "SaltShaker")


def test_heat_only_what_is_inside_a_closed_running_microwave(w: KitchenWorld) -> None:
    ok(w, "Pickup", "Mug")
    mug = w.state.held
    ok(w, "Open", "Microwave")
    ok(w, "Put", "Mug", "Microwave")
    ok(w, "Close", "Microwave")
    ok(w, "ToggleOn", "Microwave")
    states = {s.id: s for s in w.object_states()}
    assert states[mug].hot is True and states["Microwave_1"].on is True
    assert states["Apple_1"].hot is False and states["Knife_1"].hot is None
    ok(w, "ToggleOff", "Microwave")
    ok(w, "Open", "Microwave")
    ok(w, "Pickup", "Mug")
    assert w.state.objects[mug].hot
    assert mug in w.state.heated


def test_cool_when_the_fridge_closes(w: KitchenWorld) -> None:
    ok(w, "Pickup", "Apple")
    apple = w.state.held
    ok(w, "Open", "Fridge")
    ok(w, "Put", "Apple", "Fridge")
    assert not w.state.objects[apple].cold
    ok(w, "Close", "Fridge")
    assert w.state.objects[apple].cold and apple in w.state.cooled
    assert {s.id: s for s in w.object_states()}[apple].parent == "Fridge"


def test_clean_what_is_in_the_basin_when_the_faucet_runs(w: KitchenWorld) -> None:
    w.place_object("Plate_1", "DiningTable_1")
    assert w.state.objects["Plate_1"].dirty and w.state.objects["Mug_2"].dirty
    ok(w, "Pickup", "Plate")
    ok(w, "Put", "Plate", "SinkBasin")
    ok(w, "ToggleOn", "Faucet")
    states = {s.id: s for s in w.object_states()}
    assert states["Plate_1"].clean is True and states["Mug_2"].clean is False
    assert "Plate_1" in w.state.cleaned
    detected = {d.instance: d for d in w.observe().detections}
    assert detected["Faucet_1"].attributes["on"] is True


def test_slice_replaces_the_object_by_three_pieces_in_place(w: KitchenWorld) -> None:
    ok(w, "Pickup", "Knife")
    out = ok(w, "Slice", "Apple")
    apple = out.instance
    pieces = [f"{apple}_Slice_{k}" for k in (1, 2, 3)]
    st = w.state
    assert not st.objects[apple].active and st.objects[apple].sliced
    for p in pieces:
        assert (
            st.objects[p].active
            and st.objects[p].parent == "DiningTable_1"
            and st.objects[p].type == "AppleSliced"
        )
    assert st.held == "Knife_1"
    detected = {d.instance: d for d in w.observe().detections}
    assert any(detected[p].attributes.get("sliced") for p in pieces if p in detected)
    expect(w, R.HANDS_FULL, "Pickup", "AppleSliced")
    ok(w, "Put", "Knife", "DiningTable")
    ok(w, "Pickup", "AppleSliced")
    assert w.state.objects[w.state.held].type == "AppleSliced"


def test_contents_of_a_movable_receptacle_move_with_it(w: KitchenWorld) -> None:
    w.place_object("Bowl_1", "DiningTable_1")
    ok(w, "Pickup", "Apple")
    apple = w.state.held
    ok(w, "Put", "Apple", "Bowl")
    assert w.state.objects[apple].parent == "Bowl_1"
    picked = ok(w, "Pickup", "Bowl")
    assert picked.instance == "Bowl_1"
    bowl = w.controller.object_point("Bowl_1")
    assert np.linalg.norm(w.controller.object_point(apple) - bowl) < 0.08
    ok(w, "Put", "Bowl", "CounterTop")
    bowl = w.controller.object_point("Bowl_1")
    assert np.linalg.norm(w.controller.object_point(apple) - bowl) < 0.08
    states = {s.id: s for s in w.object_states()}
    assert states[apple].parent == "Bowl" and states["Bowl_1"].parent == "CounterTop"


def test_drawer_contents_slide_with_the_drawer(w: KitchenWorld) -> None:
    w.place_object("Spoon_2", "Drawer_1")
    before = w.controller.object_point("Spoon_2")
    w.set_open("Drawer_1", True)
    after = w.controller.object_point("Spoon_2")
    travel = w.scene.furniture["Drawer_1"].open_position
    assert np.linalg.norm(after - before) == pytest.approx(travel, abs=0.01)


def test_held_object_is_kinematic_and_dynamics_return(w: KitchenWorld) -> None:
    ok(w, "Pickup", "Apple")
    apple = w.state.held
    info = w.scene.client.getDynamicsInfo(w.scene.objects[apple].body, -1)
    assert info[0] == 0.0
    detected = {d.instance: d for d in w.observe().detections}
    assert detected[apple].attributes["held"] is True
    ok(w, "Put", "Apple", "CounterTop")
    assert w.state.objects[apple].parent.startswith("CounterTop")
    pos = w.controller.object_point(apple)
    assert 0.9 < pos[2] < 1.0


def test_pick_two_picks_a_second_instance(w: KitchenWorld) -> None:
    first = ok(w, "Pickup", "Apple").instance
    ok(w, "Put", "Apple", "CounterTop")
    second = ok(w, "Pickup", "Apple").instance
    assert second != first


def test_a_pickup_right_after_an_open_takes_from_that_container(w: KitchenWorld) -> None:
    w.place_object("Apple_2", "Fridge_1")
    ok(w, "Open", "Fridge")
    assert w.state.just_opened == "Fridge_1"
    x, y, yaw = w.state.agent
    ax, ay = w.controller.object_point("Apple_1")[:2]
    w.state.agent = (float(ax), float(ay), yaw)  # now Apple_1 is the nearer apple
    assert w.controller.select_object("Apple") == "Apple_2"
    w.state.just_opened = None
    assert w.controller.select_object("Apple") == "Apple_1"
    w.state.agent = (x, y, yaw)
    w.state.just_opened = "Fridge_1"
    assert ok(w, "Pickup", "Apple").instance == "Apple_2"
    ok(w, "Close", "Fridge")
    assert w.state.just_opened is None


def test_pick_two_picks_a_second_instance_across_a_container_opened_between(
    w: KitchenWorld,
) -> None:
    first = ok(w, "Pickup", "Apple").instance
    ok(w, "Put", "Apple", "CounterTop")
    ok(w, "Open", "Fridge")
    second = ok(w, "Pickup", "Apple").instance
    assert second != first
    ok(w, "Close", "Fridge")


def test_pick_two_opens_the_drawer_the_first_one_went_into(w: KitchenWorld) -> None:
    ok(w, "Pickup", "Spoon")
    first = ok(w, "Open", "Drawer").instance
    ok(w, "Put", "Spoon", "Drawer")
    ok(w, "Close", "Drawer")
    ok(w, "Pickup", "Spoon")
    assert ok(w, "Open", "Drawer").instance == first
    assert ok(w, "Put", "Spoon", "Drawer").instance == first


def test_close_acts_on_the_open_instance(w: KitchenWorld) -> None:
    first = ok(w, "Open", "Cabinet").instance
    by_first = w.state.agent
    ok(w, "Close", "Cabinet")
    ok(w, "Pickup", "Apple")
    near_b = ok(w, "Open", "Cabinet").instance  # the cabinet nearest the dining table
    by_b = w.state.agent
    ok(w, "Close", "Cabinet")
    assert near_b != first
    w.state.agent = by_first
    opened = ok(w, "Open", "Cabinet").instance
    assert opened == first
    w.state.agent = by_b  # standing at the other cabinet, which is closed
    assert ok(w, "Close", "Cabinet").instance == opened
    out = w.execute(sg("Close", "Cabinet"))
    assert not out.success and out.reason == R.ALREADY_CLOSED


def test_compatibility_table_matches_domain_counts() -> None:
    counts = {
        "CounterTop": 58,
        "Shelf": 36,
        "Cabinet": 29,
        "Drawer": 29,
        "SinkBasin": 27,
        "GarbageCan": 26,
        "Fridge": 19,
        "Microwave": 14,
        "Bowl": 28,
        "Plate": 31,
        "Pan": 16,
        "Pot": 16,
        "Mug": 8,
        "Cup": 3,
        "CoffeeMachine": 1,
        "StoveBurner": 3,
    }
    for rtype, n in counts.items():
        assert len(rules.RECEPTACLE_ACCEPTS[rtype]) == n, rtype
    assert rules.accepts("Fridge", "AppleSliced") and not rules.accepts("Cabinet", "Apple")
    assert rules.accepts("Drawer", "Knife") and not rules.accepts("Drawer", "Mug")


def test_expert_recovers_a_hidden_target(w: KitchenWorld) -> None:
    w.place_object("Mug_1", "Cabinet_1")
    w.place_object("Mug_2", "Cabinet_1")
    ex = Expert(w)
    ex.must("Pickup", "Mug")
    assert [str(o.subgoal) for o in ex.log] == [
        "Pickup(Mug)",
        "Open(Cabinet)",
        "Pickup(Mug)",
        "Close(Cabinet)",
    ]


def test_open_opens_a_closed_one_when_the_nearest_is_open(w: KitchenWorld) -> None:
    first = ok(w, "Open", "Cabinet").instance
    second = ok(w, "Open", "Cabinet").instance  # from where the first was opened
    assert second != first
    assert w.state.furniture[first].open and w.state.furniture[second].open
    for _ in range(2):  # the kitchen has four
        ok(w, "Open", "Cabinet")
    expect(w, R.ALREADY_OPEN, "Open", "Cabinet")  # only when every one is open


def test_open_while_holding_something_opens_one_with_room_for_it(w: KitchenWorld) -> None:
    ok(w, "Pickup", "Mug")
    nearest = ok(w, "Open", "Cabinet").instance
    ok(w, "Close", "Cabinet")
    mug = w.state.held
    # fill the nearest cabinet so that the mug no longer fits
    fillers = [o for o in sorted(w.state.objects) if o != mug and w.state.objects[o].active]
    for oid in fillers:
        if not w.controller.has_room(nearest, mug):
            break
        try:
            w.place_object(oid, nearest)
        except Exception:
            continue
    assert not w.controller.has_room(nearest, mug)
    opened = ok(w, "Open", "Cabinet").instance
    assert opened != nearest and w.controller.has_room(opened, mug)
    assert ok(w, "Put", "Mug", "Cabinet").instance == opened


def test_open_right_after_a_failed_look_opens_what_the_robot_looks_into() -> None:
    """Whichever cabinet of a floor plan hides the spray bottle (in FloorPlan407 two of the three
    that take one stand nearer another cabinet's front), the Open after the robot came to it and could not
    see it opens that cabinet, not the one nearest where it stands."""
    from workbench.sim.household.floorplan import floor_plan_room

    w = KitchenWorld(floor_plan_room("FloorPlan407").spec)
    try:
        cabinets = sorted(f for f in w.scene.furniture if f.startswith("Cabinet"))
        checked = []
        for cabinet in cabinets:
            w.reset(0)
            bottles = [
                o
                for o in sorted(w.state.objects)
                if w.state.objects[o].type == "SprayBottle" and w.state.objects[o].active
            ]
            if not all(w.controller.has_room(cabinet, o) for o in bottles[:1]):
                continue  # a cabinet too small for a spray bottle
            for oid in bottles:
                w.place_object(oid, cabinet)
            out = run(w, "Pickup", "SprayBottle")
            assert out.reason == R.NOT_VISIBLE, out
            assert ok(w, "Open", "Cabinet").instance == cabinet
            ok(w, "Pickup", "SprayBottle")
            checked.append(cabinet)
        assert len(checked) >= 3, checked
    finally:
        w.close()
