"""Floor plans are walked on ALFRED's grid: the built furniture leaves ALFRED's reachable cells
free, the agent stands on cells and moves between neighbours, a receptacle is approached from the
interaction pose ALFRED gives, and a route is the fewest moves and quarter turns."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from workbench.core.types import Subgoal
from workbench.sim.household.floor_grid import SEEN_TRIES, FloorGrid
from workbench.sim.household.floorplan import floor_plan_room
from workbench.sim.household.world import KitchenWorld

LAYOUTS = Path(__file__).resolve().parents[2] / "shared" / "data" / "alfred" / "floorplans"
pytestmark = pytest.mark.skipif(not LAYOUTS.is_dir(), reason="ALFRED floor plans not present")

SAMPLE = ("FloorPlan1", "FloorPlan18", "FloorPlan201", "FloorPlan224", "FloorPlan301")
"""Floor plans built as worlds here (a kitchen with many drawers, a long galley, two living
rooms, a bedroom)."""


@pytest.fixture(scope="module")
def worlds():
    built = {name: KitchenWorld(floor_plan_room(name).spec) for name in SAMPLE}
    for w in built.values():
        w.reset(0)
    yield built
    for w in built.values():
        w.scene.close()


def test_the_agent_stands_on_a_cell_and_interaction_poses_are_reachable(worlds) -> None:
    usable = poses = 0
    for name, w in worlds.items():
        fg = w.floor_grid
        assert isinstance(fg, FloorGrid)
        ok, _, labels = fg.usable()
        here = w.controller.agent_xy()
        start = fg.nearest(here)
        assert start is not None and np.linalg.norm(fg.points[start] - here) < 1e-6, name
        for f in w.spec.furniture:
            if f.stand is None:
                continue
            poses += 1
            k = fg.nearest(np.asarray(f.stand))
            on = np.linalg.norm(fg.points[k] - np.asarray(f.stand)) < 0.13
            usable += bool(on and labels[k] == labels[start])
    assert usable / poses >= 0.9, (usable, poses)


def test_a_route_is_the_fewest_moves_and_quarter_turns(worlds) -> None:
    fg = worlds["FloorPlan201"].floor_grid
    ok, edge, labels = fg.usable()
    start = fg.nearest(worlds["FloorPlan201"].controller.agent_xy())
    same = np.nonzero(labels == labels[start])[0]
    goal = int(same[np.argmax(np.linalg.norm(fg.points[same] - fg.points[start], axis=1))])
    cells = fg.route(start, 0.0, goal)
    assert cells[0] == start and cells[-1] == goal
    for a, b in zip(cells, cells[1:], strict=False):  # neighbours, joined
        assert abs(np.linalg.norm(fg.points[a] - fg.points[b]) - 0.25) < 1e-6
        assert b in fg.neighbours[a]
    moves = len(cells) - 1
    manhattan = np.abs(fg.points[goal] - fg.points[start]).sum() / 0.25
    assert moves >= round(manhattan)
    wps = fg.waypoints(cells)
    assert len(wps) == moves and np.allclose(wps[-1], fg.points[goal])
    steps = np.diff(np.array([fg.points[start], *wps]), axis=0)
    turns_taken = int(np.sum(np.any(np.abs(np.diff(steps, axis=0)) > 1e-9, axis=1)))
    assert turns_taken <= 4  # no zig-zag: every turn costs an action


def test_an_open_door_takes_cells_away_until_it_is_closed(worlds) -> None:
    w = worlds["FloorPlan1"]
    fridge = next(f for f in w.spec.furniture if f.type == "Fridge")
    before = w.floor_grid.usable()[0].sum()
    w.set_open(fridge.id, True)
    opened = w.floor_grid.usable()[0].sum()
    w.set_open(fridge.id, False)
    assert opened < before
    assert w.floor_grid.usable()[0].sum() == before
    w.reset(0)


def test_opening_a_receptacle_walks_to_alfreds_pose_for_it(worlds) -> None:
    w = worlds["FloorPlan301"]
    w.reset(0)
    drawer = next(f for f in w.spec.furniture if f.type == "Drawer" and f.stand is not None)
    out = w.controller.execute(Subgoal(action="Open", object="Drawer"))
    assert out.success, out.message
    inst = w.spec.furniture_by_id()[out.instance]
    here = w.controller.agent_xy()
    if (
        inst.stand is not None
        and not w.floor_grid.sweep_cells(inst.id)[w.floor_grid.nearest(np.asarray(inst.stand))]
    ):
        assert np.linalg.norm(here - np.asarray(inst.stand)) < 0.13
    assert w.path_length() >= 2
    assert drawer.type == "Drawer"
    w.reset(0)


def test_an_object_the_agent_cannot_see_where_it_went_is_not_tried_again_first() -> None:
    """Record 186 (FloorPlan302): the nearest key chain lies out of view on a shelf; the next
    try walks to another key chain instead of the same hidden one."""
    from workbench.session.alfred_records import load_records, record_task
    from workbench.sim.household.alfred_room import RoomLayout, RoomWorlds, record_seed

    data = LAYOUTS.parent / "valid_seen.jsonl"
    rec = load_records(data)[186]
    lay = RoomLayout.model_validate(record_task(rec).layout)
    rooms = RoomWorlds()
    try:
        w = rooms.get(lay)
        w.reset(record_seed(lay, 0))
        first = w.controller.execute(Subgoal(action="Pickup", object="KeyChain"))
        assert not first.success and first.instance in w.state.unseen, first.message
        again = w.controller.execute(Subgoal(action="Pickup", object="KeyChain"))
        assert again.instance != first.instance
        assert again.success, again.message
    finally:
        rooms.close()


def test_the_interaction_pose_gives_way_to_a_cell_the_target_shows_from(worlds) -> None:
    """ALFRED's pose is taken when the target shows from it; when it does not, the next best
    cell within reach it shows from; when it shows from none of them, the pose all the same."""
    from workbench.sim.household.navigation import GoalRequest

    w = worlds["FloorPlan301"]
    w.reset(0)
    fg = w.floor_grid
    reach = w.scene.spec.agent.reach
    cam_h = w.scene.spec.agent.camera_height
    start = fg.nearest(w.controller.agent_xy())
    checked = 0
    for f in w.spec.furniture:
        if f.stand is None:
            continue
        point = w.scene.furniture[f.id].interact_point
        req = GoalRequest(np.asarray(point[:2]), float(point[2]), None, None, reach)
        posed = fg.choose(start, req, cam_h, f.stand)
        if np.linalg.norm(fg.points[posed] - np.asarray(f.stand)) >= 0.13:
            continue  # the pose is not usable or out of reach: not this test's case
        assert fg.choose(start, req, cam_h, f.stand, lambda cell: True) == posed
        tried: list[np.ndarray] = []

        def from_nowhere(cell, tried=tried) -> bool:
            tried.append(cell)
            return False

        assert fg.choose(start, req, cam_h, f.stand, from_nowhere) == posed
        assert 1 < len(tried) <= 1 + SEEN_TRIES
        far = [c for c in tried if np.linalg.norm(c - req.target_xy) > reach]
        assert not far, far  # a cell the target shows from but cannot be reached is no use
        tried.clear()

        def not_from_the_pose(cell, posed=posed, tried=tried) -> bool:
            tried.append(cell)
            return not np.allclose(cell, fg.points[posed])

        other = fg.choose(start, req, cam_h, f.stand, not_from_the_pose)
        assert other != posed and np.allclose(tried[0], fg.points[posed])
        checked += 1
    assert checked >= 3, checked
