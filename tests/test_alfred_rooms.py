"""Rooms built from ALFRED records in the floor plans they were recorded in, ALFRED's 120 floor
plans from its layout files, and the closed loop on one real record of each room type.

Everything here reads the shared ALFRED data (records and ``floorplans/``), as ``eval alfred``
does; the geometry checks build specs without rendering, one shared set for all 120 plans.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from sim_support import sg

from workbench.core.errors import ConfigError
from workbench.evals.alfred_loop import sample
from workbench.evals.suite import SuiteEvalConfig, run_task
from workbench.session.alfred_records import find_record, load_records, record_task
from workbench.sim.household.alfred_room import RoomLayout, RoomWorlds, built_room, record_seed
from workbench.sim.household.floor_grid import polygon_distance
from workbench.sim.household.floorplan import floor_plan_room, floor_plans, load_floor_plan

DATA = Path(__file__).resolve().parents[2] / "shared" / "data" / "alfred" / "valid_seen.jsonl"
needs_data = pytest.mark.skipif(not DATA.is_file(), reason="shared ALFRED data not present")
pytestmark = needs_data


@pytest.fixture(scope="module")
def rooms():
    keeper = RoomWorlds()
    yield keeper
    keeper.close()


@pytest.fixture(scope="module")
def plans():
    """All 120 floor plans, built as specs (no world, no rendering)."""
    return {name: floor_plan_room(name) for name in floor_plans()}


def built(rooms: RoomWorlds, lay: RoomLayout, seed: int = 0):
    world = rooms.get(lay)
    world.reset(record_seed(lay, seed))
    return world


def _footprint_distance(f, xy) -> float:
    yaw = math.radians(f.facing_deg)
    fw, right = np.array([math.cos(yaw), math.sin(yaw)]), np.array([math.sin(yaw), -math.cos(yaw)])
    d = np.asarray(xy) - np.asarray(f.position[:2])
    return math.hypot(
        max(abs(d @ fw) - f.size[1] / 2, 0.0), max(abs(d @ right) - f.size[0] / 2, 0.0)
    )


def test_all_120_floor_plans_build_with_every_receptacle_where_alfred_has_it(plans) -> None:
    assert len(plans) == 120
    kinds = {b.plan.room for b in plans.values()}
    assert kinds == {"kitchen", "living_room", "bedroom", "bathroom"}
    for name, b in plans.items():
        fur = {f.id: f for f in b.spec.furniture}
        stands_for = {t: fid for fid, t in b.furniture_thor.items()}
        for p in b.plan.pieces:
            if p.pose is None:
                continue
            assert p.thor_id in stands_for, (name, p.thor_id, b.left_out)
            f = fur[stands_for[p.thor_id]]
            assert f.type == p.type
            xy = b.plan.to_world(p.position[0], p.position[2])
            assert _footprint_distance(f, xy) <= 0.1, (name, p.thor_id, f.position, f.size)
            assert (
                0 <= f.position[0] <= b.spec.room.width and 0 <= f.position[1] <= b.spec.room.depth
            )


def _rect(f) -> np.ndarray:
    yaw = math.radians(f.facing_deg)
    fw, right = np.array([math.cos(yaw), math.sin(yaw)]), np.array([math.sin(yaw), -math.cos(yaw)])
    c = np.asarray(f.position[:2])
    w, d = f.size[0] / 2, f.size[1] / 2
    return np.array(
        [c + a * d * fw + b * w * right for a, b in ((1, 1), (1, -1), (-1, -1), (-1, 1))]
    )


def test_every_sink_frames_its_own_basin_in_all_120(plans) -> None:
    """A sink stands where ALFRED has it, with its basin inside the opening its rims leave."""
    sinks = 0
    for name, b in plans.items():
        basins = [f for f in b.spec.furniture if f.type == "SinkBasin"]
        for s in (f for f in b.spec.furniture if f.type == "Sink"):
            sinks += 1
            basin = min(basins, key=lambda f: math.dist(f.position[:2], s.position[:2]))
            yaw = math.radians(s.facing_deg)
            fw = np.array([math.cos(yaw), math.sin(yaw)])
            right = np.array([math.sin(yaw), -math.cos(yaw)])
            off = np.asarray(basin.position[:2]) - np.asarray(s.position[:2])
            w, d, _ = s.size
            bw, bd, _ = basin.size
            # the hand-made sink's rims: 0.16 m at the back, 0.06 m at the front, 0.08 m a side
            assert -d / 2 + 0.15 <= off @ fw - bd / 2 and off @ fw + bd / 2 <= d / 2 - 0.05, name
            assert abs(off @ right) + bw / 2 <= w / 2 - 0.07, name
    assert sinks >= 40


def test_nothing_below_a_basin_reaches_into_it_in_all_120(plans) -> None:
    """A cabinet or drawer under a sink's or a bathtub's basin ends below the basin's bottom (a
    top reaching into it hid what lies in the basin)."""
    basins = 0
    for name, b in plans.items():
        for basin in b.spec.furniture:
            if basin.type not in ("SinkBasin", "BathtubBasin"):
                continue
            basins += 1
            bottom = basin.position[2]
            for f in b.spec.furniture:
                if f.type not in ("Cabinet", "Drawer") or f.position[2] >= bottom:
                    continue
                top = f.position[2] + f.size[2]
                inside = _overlap(_rect(f), _rect(basin)) > 0.01
                assert not inside or top <= bottom + 0.01, (name, f.id, basin.id, top, bottom)
    assert basins >= 90


def _overlap(a: np.ndarray, b: np.ndarray) -> float:
    """The smaller side of two footprints' axis-aligned overlap (0 when apart)."""
    lo, hi = np.maximum(a.min(axis=0), b.min(axis=0)), np.minimum(a.max(axis=0), b.max(axis=0))
    return float(max(0.0, min(hi - lo)))


def test_the_built_furniture_leaves_alfreds_floor_free_in_all_120(plans) -> None:
    """What stands below the agent's head keeps its radius from nearly every reachable cell
    (a cell stays blocked only where a piece could not be cut back without leaving where ALFRED
    has it)."""
    free = total = 0
    worst = (1.0, "")
    for name, b in plans.items():
        spec = b.spec
        assert spec.floor is not None and spec.floor.step == 0.25
        cells = np.array(spec.floor.cells)
        d = np.full(len(cells), np.inf)
        for f in spec.furniture:
            if f.position[2] < spec.agent.height:
                d = np.minimum(d, polygon_distance(cells, _rect(f)))
        ok = d >= spec.agent.radius
        free += int(ok.sum())
        total += len(cells)
        worst = min(worst, (float(ok.mean()), name))
    assert free / total >= 0.97, free / total
    assert worst[0] >= 0.7, worst


def _cells(plan) -> set[tuple[int, int]]:
    return {(round(x / 0.25), round(z / 0.25)) for x, z in plan.cells}


def _connected(cells: set[tuple[int, int]], start: tuple[int, int]) -> set[tuple[int, int]]:
    seen, todo = {start}, [start]
    while todo:
        i, j = todo.pop()
        for n in [(i + a, j + b) for a in (-1, 0, 1) for b in (-1, 0, 1) if a or b]:
            if n in cells and n not in seen:
                seen.add(n)
                todo.append(n)
    return seen


def test_every_interaction_pose_is_on_the_grid_and_reachable_from_every_start(plans) -> None:
    starts: dict[str, set[tuple[int, int]]] = {}
    for rec in load_records(DATA):
        init = rec.model_extra["init_action"]
        starts.setdefault(rec.model_extra["scene"], set()).add(
            (round(init["x"] / 0.25), round(init["z"] / 0.25))
        )
    split = 0
    for name, b in plans.items():
        cells = _cells(b.plan)
        if len(_connected(cells, next(iter(cells)))) < len(cells):
            # ALFRED's own file splits the floor (7 of 120): every pose is still on it
            split += 1
            for p in b.plan.pieces:
                if p.pose is not None:
                    assert (round(p.pose[0] / 0.25), round(p.pose[1] / 0.25)) in cells
            continue
        for start in starts.get(name, {next(iter(cells))}):
            # some recorded starts lie off the grid ALFRED's layout files keep (up to 1.3 m)
            cell = min(cells, key=lambda c: (c[0] - start[0]) ** 2 + (c[1] - start[1]) ** 2)
            assert (cell[0] - start[0]) ** 2 + (cell[1] - start[1]) ** 2 <= 30, (name, start)
            reach = _connected(cells, cell)
            for p in b.plan.pieces:
                if p.pose is not None:
                    cell = (round(p.pose[0] / 0.25), round(p.pose[1] / 0.25))
                    assert cell in reach, (name, p.thor_id, cell)
    assert split <= 10


def test_valid_seen_records_get_their_floor_plans() -> None:
    records = load_records(DATA)
    assert len(records) == 820
    for rec in sample(records, 160):  # all 820: `benchmarks/bench_floorplans.py`
        task = record_task(rec)
        lay = RoomLayout.model_validate(task.layout)
        assert lay.floor_plan == rec.model_extra["scene"]
        room = built_room(lay)
        types = {o.type for o in room.spec.objects}
        target = rec.pddl_params["object_target"]
        assert target.removesuffix("Sliced") in types or target in types, rec.id
        assert room.spec.id == lay.floor_plan


RECORDS_SAMPLED = 24
"""Records (spread over valid_seen) whose worlds are built and reset here."""


@pytest.fixture(scope="module")
def sampled(rooms):
    out = []
    for rec in sample(load_records(DATA), RECORDS_SAMPLED):
        lay = RoomLayout.model_validate(record_task(rec).layout)
        world = built(rooms, lay)
        objs = []
        for oid, info in world.scene.objects.items():
            spec = info.spec
            if spec is None or spec.at is None:
                continue
            st = world.state.objects[oid]
            pos, _ = world.scene.pose(oid)
            objs.append((oid, spec, st.active, st.parent, np.asarray(pos)))
        out.append((rec, lay, world.state.agent, objs, world.spec))
    return out


def test_record_objects_start_at_their_poses_in_the_receptacle_that_holds_them(sampled) -> None:
    near, total, in_parent = 0, 0, 0
    for rec, _lay, _agent, objs, _spec in sampled:
        for oid, spec, active, parent, pos in objs:
            if not active:
                assert spec.optional, (rec.id, oid)  # only what the goal does not name
                continue
            total += 1
            d = float(np.hypot(*(pos[:2] - np.asarray(spec.at[:2]))))
            near += d <= 0.1
            in_parent += parent == spec.candidates[0]
            assert parent in spec.candidates, (rec.id, oid)
    # measured on this sample: 71.4% within 0.1 m (most of the rest where a piece was cut back
    # from a neighbour or from the floor the agent walks, or beside a crowded spot), 92.8% in the
    # receptacle of their pose
    assert total > 500 and near / total >= 0.70 and in_parent / total >= 0.91, (
        near,
        in_parent,
        total,
    )


def test_cabinets_fridges_and_drawers_hold_things_through_their_whole_depth(plans) -> None:
    from workbench.sim.household.furniture import build_furniture_model

    seen = set()
    for b in plans.values():
        for f in b.spec.furniture:
            if f.type not in ("Cabinet", "Fridge", "Drawer") or f.type in seen:
                continue
            seen.add(f.type)
            model = build_furniture_model(f)
            w, d, _h = f.size
            for r in model.regions:
                # a region reaches from just behind the front to just before the back wall
                assert r.size[0] >= d - 0.17, (b.spec.id, f.id, r.name, r.size, f.size)
            if f.type == "Drawer":  # and a drawer comes out as far as what it holds
                assert f.articulation.travel >= d - 0.06
    assert seen == {"Cabinet", "Fridge", "Drawer"}


def test_what_lies_on_a_top_is_on_it_not_in_the_drawer_below() -> None:
    """An object recorded at a dresser's or a counter's top, over a drawer, is on the top; one
    recorded lower, in the drawer."""
    on_top = 0
    for rec in sample(load_records(DATA), 200):
        room = built_room(RoomLayout.model_validate(record_task(rec).layout))
        fur = {f.id: f for f in room.spec.furniture}
        tops = [f for f in fur.values() if f.type in ("Dresser", "CounterTop", "Desk")]
        drawers = [f for f in fur.values() if f.type == "Drawer"]
        for o in room.spec.objects:
            parent = fur[o.candidates[0]]
            for top in tops:
                under = [
                    dr
                    for dr in drawers
                    if _footprint_distance(dr, o.at[:2]) == 0.0
                    and _footprint_distance(top, o.at[:2]) == 0.0
                ]
                if not under:
                    continue
                surface = top.position[2] + top.size[2]
                if o.at[2] >= surface - 0.01:
                    assert parent.type != "Drawer", (rec.id, o.id, parent.id, top.id)
                    on_top += 1
    assert on_top >= 20


def test_the_agent_starts_at_init_action(sampled) -> None:
    off = []
    for rec, _lay, agent, _objs, _spec in sampled:
        init = rec.model_extra["init_action"]
        plan = load_floor_plan(rec.model_extra["scene"])
        x, y = plan.to_world(init["x"], init["z"])
        off.append(math.hypot(agent[0] - x, agent[1] - y))
        # on the nearest free floor where a piece built wider than ALFRED's stands on the spot
        assert off[-1] <= 0.5, (rec.id, agent, (x, y))
        yaw = math.degrees(agent[2])
        assert abs(((yaw - (90 - init["rotation"])) + 180) % 360 - 180) < 1.0
    assert sorted(off)[len(off) // 2] <= 0.05


def test_closed_containers_start_closed_with_their_contents(sampled) -> None:
    for rec, _lay, _agent, objs, spec in sampled:
        openable = {f.id for f in spec.furniture if f.articulation is not None}
        for f in spec.furniture:
            assert not f.initial.open
        inside = [parent for _o, _s, active, parent, _p in objs if active and parent in openable]
        assert all(p in openable for p in inside), rec.id


def test_what_the_workbench_cannot_build_is_declined_with_a_reason() -> None:
    rec = load_records(DATA)[3]
    data = rec.model_dump()
    lay = RoomLayout.model_validate(record_task(rec).layout)
    with pytest.raises(ConfigError, match="unknown floor plan 'FloorPlan99'"):
        built_room(lay.model_copy(update={"floor_plan": "FloorPlan99"}))
    ghost = [
        *data["object_poses"],
        {"type": "Hammer", "name": "Hammer_1", "position": {"x": 0, "y": 1, "z": 0}},
    ]
    with pytest.raises(ConfigError, match=f"record {rec.id}: the workbench has no Hammer"):
        built_room(lay.model_copy(update={"object_poses": ghost}))


def test_a_room_of_the_same_trial_is_reused_and_another_is_built(rooms: RoomWorlds) -> None:
    records = load_records(DATA)
    a, b = records[0], records[1]
    assert a.id.rpartition("#")[0] == b.id.rpartition("#")[0]
    n = rooms.built
    w1 = rooms.get(record_task(a).layout)
    w2 = rooms.get(record_task(b).layout)
    assert w1 is w2 and rooms.built <= n + 1
    other = next(
        r for r in records if r.model_extra["scene"] != a.model_extra["scene"] and r.room == a.room
    )
    assert rooms.get(record_task(other).layout) is not w1


def test_the_annotations_of_a_trial_share_one_built_room_each_said_to_be_its_own() -> None:
    records = load_records(DATA)
    a, b = records[0], records[1]
    ra = built_room(RoomLayout.model_validate(record_task(a).layout))
    rb = built_room(RoomLayout.model_validate(record_task(b).layout))
    assert ra.spec.furniture == rb.spec.furniture and ra.spec.objects == rb.spec.objects
    assert a.id in ra.spec.description and b.id in rb.spec.description
    assert b.id not in ra.spec.description
    again = built_room(RoomLayout.model_validate(record_task(a).layout))
    assert again.spec.description == ra.spec.description


def test_a_room_is_deterministic_from_record_and_seed(rooms: RoomWorlds) -> None:
    lay = RoomLayout.model_validate(record_task(load_records(DATA)[37]).layout)
    w = built(rooms, lay)
    first = {
        o: (s.parent, tuple(np.round(w.scene.pose(o)[0], 4))) for o, s in w.state.objects.items()
    }
    w = built(rooms, lay)
    again = {
        o: (s.parent, tuple(np.round(w.scene.pose(o)[0], 4))) for o, s in w.state.objects.items()
    }
    assert first == again


REAL = {"kitchen": 0, "living_room": 369, "bedroom": 287, "bathroom": 225}
"""A record of each room type by index in valid_seen, each in its own floor plan: a sliced Heat
(FloorPlan13: a potato in the fridge), a Pick Two, a Stack, a Pick."""


@needs_data
@pytest.mark.parametrize("room", list(REAL))
def test_one_real_record_of_each_room_closed_loop(room: str) -> None:
    rec = load_records(DATA)[REAL[room]]
    task = record_task(rec)
    row = run_task(task, SuiteEvalConfig(suite="alfred:test"))
    assert row["room"] == room and row["floor_plan"] == rec.model_extra["scene"]
    assert row["success"], (row["instruction"], row["plan"], row["goal_conditions"])
    assert row["expert_path_length"] == rec.model_extra["expert_path_length"]
    assert row["path_length"] >= len(row["plan"])  # every interaction counts, and the walks
    assert row["gc_satisfied"] == row["gc_total"] >= 1
    g = task.goal
    target = g.object_target + ("Sliced" if g.object_sliced else "")
    where = {o.get("parent") for o in row["final_state"] if o["type"] == target}
    assert (g.mrecep_target or g.parent_target) in where  # one of the pieces, for a slice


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


@needs_data
def test_a_laptop_closes_and_opens_as_object_state(rooms: RoomWorlds) -> None:
    records = load_records(DATA)
    rec = next(r for r in records if r.pddl_params.get("object_target") == "Laptop")
    world = built(rooms, RoomLayout.model_validate(record_task(rec).layout))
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
