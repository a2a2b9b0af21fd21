"""Floor plan benchmark: ALFRED's 120 floor plans built from their layout files.

Run ``python benchmarks/bench_floorplans.py [--plans N]``. Prints, over the floor plans (all 120
by default): the spec build from the layout files and the world build (pybullet bodies), median
and max; a reset; which of ALFRED's reachable cells and interaction poses the agent can stand
on, and a route over them; one egocentric frame (320x240) in the record with the most objects; the
specs of all valid_seen records (what the geometry test samples); and, over all of them reset,
how many objects start within 0.1 m of their recorded poses and in the receptacle of their pose.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from pathlib import Path

import numpy as np
from _timing import timed

from workbench.console import stdout_to_stderr
from workbench.session.alfred_records import load_records, record_task
from workbench.sim.household.alfred_room import RoomLayout, RoomWorlds, built_room, record_seed
from workbench.sim.household.floorplan import floor_plan_room, floor_plans
from workbench.sim.household.world import KitchenWorld

DATA = Path(__file__).resolve().parents[2] / "shared" / "data" / "alfred" / "valid_seen.jsonl"


def _stats(xs: list[float]) -> str:
    return f"median {1000 * statistics.median(xs):7.1f} ms, max {1000 * max(xs):7.1f} ms"


def _poses(layouts: list[RoomLayout]) -> tuple[int, int, int]:
    """Objects in play at reset: how many lie within 0.1 m (horizontally) of their recorded
    pose, how many on or in the receptacle that holds that pose, and how many there are."""
    near = held = total = 0
    rooms = RoomWorlds()
    with stdout_to_stderr():
        for lay in layouts:
            world = rooms.get(lay)
            world.reset(record_seed(lay))
            for oid, info in world.scene.objects.items():
                st = world.state.objects[oid]
                if info.spec is None or info.spec.at is None or not st.active:
                    continue
                pos, _ = world.scene.pose(oid)
                total += 1
                near += math.dist(pos[:2], info.spec.at[:2]) <= 0.1
                held += st.parent == info.spec.candidates[0]
    rooms.close()
    return near, held, total


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--plans", type=int, default=120)
    ap.add_argument("--dataset", default=str(DATA))
    args = ap.parse_args()
    specs, worlds, resets, grids, routes, usable = [], [], [], [], [], []
    poses, poses_ok = 0, 0
    with stdout_to_stderr():
        for name in floor_plans()[: args.plans]:
            t = time.perf_counter()
            room = floor_plan_room(name)
            specs.append(time.perf_counter() - t)
            t = time.perf_counter()
            world = KitchenWorld(room.spec)
            worlds.append(time.perf_counter() - t)
            # laid out anew each time (a seed reset again is restored from the one kept)
            t_reset, _ = timed(lambda world=world: (world._resets.clear(), world.reset(0)), 3)
            resets.append(t_reset)
            fg = world.floor_grid
            t = time.perf_counter()
            ok, _, labels = fg.usable()  # the cells, first time for these door positions
            grids.append(time.perf_counter() - t)
            start = fg.start_cell(world.controller.agent_xy())
            same = np.nonzero(labels == labels[start])[0]
            far = int(same[np.argmax(np.linalg.norm(fg.points[same] - fg.points[start], axis=1))])
            t = time.perf_counter()
            fg.route(start, 0.0, far)
            routes.append(time.perf_counter() - t)
            usable.append(float(ok.mean()))
            for f in room.spec.furniture:  # ALFRED's interaction poses: stood on and reached
                if f.stand is None:
                    continue
                poses += 1
                k = int(np.argmin(np.linalg.norm(fg.points - np.asarray(f.stand), axis=1)))
                poses_ok += bool(ok[k] and labels[k] == labels[start])
            world.close()
    print(f"{len(specs)} floor plans (no record: one object of each movable type)")
    print(f"  spec from the layout files: {_stats(specs)}")
    print(f"  world (pybullet bodies):    {_stats(worlds)}")
    print(f"  reset:                      {_stats(resets)}")
    print(f"  ALFRED's cells, usable:     {_stats(grids)} (cold; then cached per door state)")
    print(f"  route to the farthest cell: {_stats(routes)}")
    print(
        f"  cells the agent can stand on: median {100 * statistics.median(usable):.1f}%, "
        f"least {100 * min(usable):.1f}%"
    )
    print(
        f"  ALFRED's interaction poses the agent can stand on and reach from its start: "
        f"{poses_ok} of {poses} ({100 * poses_ok / max(poses, 1):.1f}%)"
    )
    records = load_records(args.dataset)
    t = time.perf_counter()
    layouts = [RoomLayout.model_validate(record_task(r).layout) for r in records]
    for lay in layouts:
        built_room(lay)
    wall = time.perf_counter() - t
    print(
        f"{len(layouts)} records' room specs: {wall:5.1f} s ({1000 * wall / len(layouts):.1f} ms each)"
    )
    near, held, total = _poses(layouts)
    print(
        f"{len(layouts)} records' objects at reset: {100 * near / total:.1f}% within 0.1 m of "
        f"their recorded poses, {100 * held / total:.1f}% in the receptacle of their pose "
        f"({total} in play)"
    )
    biggest = max(layouts, key=lambda lay: len(lay.object_poses))
    rooms = RoomWorlds()
    with stdout_to_stderr():
        t = time.perf_counter()
        world = rooms.get(biggest)
        world.reset(record_seed(biggest))
        build = time.perf_counter() - t
        t_frame, _ = timed(world.observe, 10)
    rooms.close()
    print(
        f"the fullest record ({biggest.floor_plan}, {len(biggest.object_poses)} objects): "
        f"build and reset {1000 * build:.0f} ms, a 320x240 frame {1000 * t_frame:.1f} ms"
    )


if __name__ == "__main__":
    main()
