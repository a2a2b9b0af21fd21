"""ALFRED records whose plan is right, executed in their rooms: the instance each step acts on, the
place the agent stands, and where a Put measures its reach.

Each test runs the expert's subgoals of one real record of ``valid_seen`` (the room built from it,
at the record's seed) and checks the step that failed before: the faucet over the basin the object
went into, the apple put into the pan is the one sliced, the second Pickup of a Pick Two after
closing the drawer fetches the other newspaper, a drawer is opened from where it shows, a mug goes
on the near edge of a large night stand, the card that fills an armchair is the one cleared off.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from workbench.core.types import Subgoal
from workbench.session.alfred_records import load_records, record_task
from workbench.sim.household.alfred_room import RoomLayout, RoomWorlds, record_seed

DATA = Path(__file__).resolve().parents[2] / "shared" / "data" / "alfred" / "valid_seen.jsonl"
pytestmark = pytest.mark.skipif(not DATA.is_file(), reason="ALFRED records not present")


@pytest.fixture(scope="module")
def records():
    return {r.id: r for r in load_records(DATA)}


@pytest.fixture(scope="module")
def rooms():
    built = RoomWorlds()
    yield built
    built.close()


def room(records, rooms, trial: str):
    """The world of the record whose id ends with ``trial``, reset to the record's seed."""
    rec = next(r for rid, r in records.items() if rid.endswith(trial))
    lay = RoomLayout.model_validate(record_task(rec).layout)
    w = rooms.get(lay)
    w.reset(record_seed(lay, 0))
    return w


def run(w, text: str):
    """Execute ``"Pickup SoapBar; Put SoapBar SinkBasin"``; every step must succeed."""
    outs = []
    for step in text.split(";"):
        action, obj, *rec = step.split()
        out = w.controller.execute(
            Subgoal(action=action, object=obj, receptacle=rec[0] if rec else None)
        )
        assert out.success, (step, out.reason, out.message)
        outs.append(out)
    return outs


def test_the_faucet_switched_on_is_the_one_over_the_basin_the_object_went_into(
    records, rooms
) -> None:
    """FloorPlan413 has two basins side by side, each under its own faucet: the agent stands
    nearer the other faucet once the soap is in, and the water must still fall on the soap."""
    w = room(records, rooms, "SoapBar-None-BathtubBasin-413/trial_T20190908_191121_189259#0")
    ctl = w.controller
    assert len(ctl.furniture_of("Faucet")) == 2
    _, put, on, off = run(
        w, "Pickup SoapBar; Put SoapBar SinkBasin; ToggleOn Faucet; ToggleOff Faucet"
    )
    assert ctl.serves(on.instance) == put.instance
    soap = w.state.held or next(
        o for o in w.state.objects if w.state.objects[o].parent == put.instance
    )
    assert soap in w.state.cleaned and not w.state.objects[soap].dirty
    assert off.instance == on.instance  # the one that is on, not the nearest


def test_toggle_off_takes_the_appliance_that_is_on(records, rooms) -> None:
    w = room(records, rooms, "SoapBar-None-BathtubBasin-413/trial_T20190908_191121_189259#0")
    ctl = w.controller
    faucets = ctl.furniture_of("Faucet")
    on = run(w, "ToggleOn Faucet")[0].instance
    other = next(f for f in faucets if f != on)
    run(w, "ToggleOn Faucet")  # the other one: the one that is off
    assert w.state.furniture[other].on
    run(w, "ToggleOff Faucet; ToggleOff Faucet")
    assert not any(w.state.furniture[f].on for f in faucets)


@pytest.mark.parametrize(
    "trial",
    [
        "AppleSliced-Pan-CounterTop-8/trial_T20190909_002950_338362#0",
        "AppleSliced-Pot-CounterTop-4/trial_T20190906_180021_201134#1",
    ],
)
def test_the_apple_put_into_the_pan_is_the_one_sliced(records, rooms, trial) -> None:
    w = room(records, rooms, trial)
    vessel = "Pan" if "-Pan-" in trial else "Pot"
    outs = run(
        w,
        f"Pickup {vessel}; Put {vessel} CounterTop; Pickup Apple; Put Apple {vessel};"
        " Pickup Knife; Slice Apple",
    )
    apple, sliced = outs[2].instance, outs[5].instance
    assert len(w.controller.active_objects("Apple")) >= 1  # another apple is in the room
    assert sliced == apple
    pieces = [o for o, s in w.state.objects.items() if s.active and s.type == "AppleSliced"]
    assert pieces and all(w.state.objects[p].parent == outs[3].instance for p in pieces)


def test_pick_two_after_closing_the_drawer_fetches_the_other_one(records, rooms) -> None:
    """FloorPlan224: one newspaper on the sofa, the other shut in a drawer; closing the drawer
    the first went into does not make the next Pickup go back for that one."""
    w = room(records, rooms, "Newspaper-None-Drawer-224/trial_T20190911_101248_326533#0")
    first = run(w, "Pickup Newspaper; Open Drawer; Put Newspaper Drawer; Close Drawer")[0]
    again = w.controller.execute(Subgoal(action="Pickup", object="Newspaper"))
    assert again.instance != first.instance, again.message


def test_a_drawer_is_opened_from_where_it_shows(records, rooms) -> None:
    """FloorPlan13: from the pose that suits the drawer's height best its front barely shows
    past the counter; the agent stands where the head camera sees it."""
    w = room(records, rooms, "Spatula-None-Drawer-13/trial_T20190908_183331_203888#0")
    opened = run(w, "Pickup Spatula; Open Drawer")[1]
    ctl = w.controller
    assert ctl.camera.target_pixels(w.state, opened.instance) >= ctl.camera.min_pixels


def test_a_put_reaches_the_near_edge_of_a_large_table(records, rooms) -> None:
    """FloorPlan329's night stand is over a metre across and stands behind the bed: its middle
    is out of reach from every cell, its near edge is not."""
    w = room(records, rooms, "Mug-None-SideTable-329/trial_T20190909_032340_274147#1")
    ctl = w.controller
    held = run(w, "Pickup Mug")[0].instance
    middle = ctl.receptacle_point("SideTable_1", held)[0]
    ok, _, _ = w.floor_grid.usable()
    cells = w.floor_grid.points[ok]
    assert np.linalg.norm(cells - middle[:2], axis=1).min() > w.scene.spec.agent.reach
    put = run(w, "Put Mug SideTable")[0]
    mug = next(o for o in w.state.objects if w.state.objects[o].parent == put.instance)
    assert ctl.horizontal_distance(ctl.object_point(mug)) <= w.scene.spec.agent.reach


def test_an_open_after_a_failed_look_opens_the_drawer_the_gaze_rests_inside(records, rooms) -> None:
    """FloorPlan222's coffee table has drawers stacked close: the gaze on a watch shut in one
    of them lies within a few centimetres of a neighbour's bounds too, and inside those of the
    drawer that holds it. Whichever drawer holds the watch, the Open opens that one."""
    trial = "Watch-None-SideTable-222/trial_T20190909_051813_197569#0"
    w = room(records, rooms, trial)
    ctl = w.controller
    drawers = [d for d in ctl.furniture_of("Drawer") if d.startswith("Drawer")]
    checked = 0
    for drawer in drawers:
        w = room(records, rooms, trial)
        watches = ctl.active_objects("Watch")
        if not ctl.has_room(drawer, watches[0]):
            continue
        for oid in watches:
            try:
                w.place_object(oid, drawer)
            except Exception:
                break
        else:
            missed = ctl.execute(Subgoal(action="Pickup", object="Watch"))
            assert not missed.success and ctl.enclosed(missed.instance), missed.message
            assert run(w, "Open Drawer")[0].instance == drawer
            checked += 1
    assert checked >= 4, checked


def test_an_object_hidden_in_an_open_drawer_gives_way_to_one_shut_in_another(
    records, rooms
) -> None:
    """FloorPlan423 keeps its cloths in drawers. One the agent came to and could not see with
    its drawer open is not fetched again while other cloths lie in drawers still shut; one it
    could not see because its drawer was shut is fetched once the drawer is open."""
    w = room(records, rooms, "Cloth-None-Drawer-423/trial_T20190908_140701_251653#2")
    ctl = w.controller
    cloths = ctl.active_objects("Cloth")
    assert len(cloths) >= 2 and all(ctl.enclosed(c) for c in cloths)
    first = ctl.execute(Subgoal(action="Pickup", object="Cloth"))
    assert not first.success and first.instance in w.state.unseen
    assert first.instance not in w.state.hidden  # its drawer was shut
    drawer = run(w, "Open Drawer")[0].instance
    assert drawer == ctl.root_furniture(first.instance)
    assert ctl.select_object("Cloth") == first.instance
    w.state.hidden.add(first.instance)  # as if it stayed out of sight with the drawer open
    other = ctl.select_object("Cloth")
    assert other != first.instance and ctl.enclosed(other)


def test_a_pickup_after_a_put_found_no_room_clears_that_place(records, rooms) -> None:
    """FloorPlan214: a credit card on the armchair leaves no room for the box; the card picked
    up next is that one, not the nearest card, and the box then goes on the armchair."""
    w = room(records, rooms, "RemoteControl-Box-ArmChair-214/trial_T20190907_120634_187855#0")
    ctl = w.controller
    run(w, "Pickup RemoteControl; Put RemoteControl Box; Pickup Box")
    full = ctl.execute(Subgoal(action="Put", object="Box", receptacle="ArmChair"))
    assert not full.success and full.reason == "no_room", full
    cards = [
        o for o in ctl.active_objects("CreditCard") if w.state.objects[o].parent == full.instance
    ]
    assert cards
    card = run(w, "Put Box SideTable; Pickup CreditCard")[1].instance
    assert card in cards
    run(w, "Put CreditCard SideTable; Pickup Box; Put Box ArmChair")


def test_the_pickup_after_rinsing_takes_the_bar_that_was_rinsed(records, rooms) -> None:
    """FloorPlan423 has soap bars about the room: the Pickup after the faucet ran takes the one
    in the basin, not the one nearest where the agent stands at the faucet."""
    w = room(records, rooms, "SoapBar-None-Drawer-423/trial_T20190906_202340_749336#0")
    ctl = w.controller
    assert len(ctl.active_objects("SoapBar")) >= 2
    washed = run(w, "Pickup SoapBar; Put SoapBar SinkBasin; ToggleOn Faucet; ToggleOff Faucet")[0]
    again = ctl.execute(Subgoal(action="Pickup", object="SoapBar"))
    assert again.instance == washed.instance, again.message


def test_a_put_that_could_not_reach_one_table_tries_another_next(records, rooms) -> None:
    """FloorPlan329 has two night stands: once the agent came to one and could not reach it
    (WorldState.unreached, as a Put that fails out of reach records it), the Put takes the
    other."""
    w = room(records, rooms, "Book-None-SideTable-329/trial_T20190908_050633_745514#1")
    ctl = w.controller
    held = run(w, "Pickup Book")[0].instance
    first = ctl.select_receptacle("SideTable", held)
    w.state.unreached.add(first)
    other = ctl.select_receptacle("SideTable", held)
    assert other != first and w.scene.furniture[other].type == "SideTable"
    put = ctl.execute(Subgoal(action="Put", object="Book", receptacle="SideTable"))
    assert put.instance == other
    if not put.success:  # this one is out of reach too: the failure records it
        assert put.reason == "out_of_reach" and other in w.state.unreached
