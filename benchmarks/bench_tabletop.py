"""Tabletop benchmark: scene load, reset, one pick-and-place subgoal, frame cost per camera at
320x240, a scripted 9-subgoal task, and one full Socratic episode (offline reasoner).

Run ``python benchmarks/bench_tabletop.py [--repeat N] [--json]``; prints median wall times and
the targets (one pick-and-place subgoal < 2 s headless). The first scene load includes building
the UR5e URDF into the cache when it is not there yet (reported separately).
"""

from __future__ import annotations

import argparse
import json
import statistics
import tempfile
import time
from pathlib import Path

from _timing import timed

from workbench.core.types import Subgoal
from workbench.sim import load_world
from workbench.sim.tabletop.world import TabletopWorld

SCENE = "tabletop-ur5e-v1"
TASK = [
    ("Open", "RedBox", None),
    ("Pickup", "RedBlock", None),
    ("Put", "RedBlock", "RedBox"),
    ("Open", "BlueBox", None),
    ("Pickup", "BlueBlock", None),
    ("Put", "BlueBlock", "BlueBox"),
    ("Pickup", "GreenCup", None),
    ("Put", "GreenCup", "YellowCup"),
    ("Close", "RedBox", None),
]
"""Nine subgoals from a seed where both boxes start closed (suite task sort-01's seed)."""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--json", action="store_true", help="print the figures as JSON")
    args = ap.parse_args()
    r = args.repeat

    from workbench.sim.tabletop.robot import ur5e_urdf

    t0 = time.perf_counter()
    ur5e_urdf()
    t_urdf = time.perf_counter() - t0

    def load() -> TabletopWorld:
        return load_world(SCENE, seed=0)

    t_load, world = timed(load, 2)
    assert isinstance(world, TabletopWorld)
    t_reset, _ = timed(lambda: world.reset(1), r * 3)

    frames = {}
    for cam in ("overview", "wrist"):

        def frame(cam: str = cam):
            world.cameras._cache.clear()
            return world.observe(cam)

        frames[cam], _ = timed(frame, r * 4)

    def pick_and_place() -> float:
        world.reset(0)
        ok = world.execute(Subgoal(action="Pickup", object="YellowBlock")).success
        t = time.perf_counter()
        ok &= world.execute(Subgoal(action="Put", object="YellowBlock", receptacle="Plate")).success
        assert ok
        return time.perf_counter() - t

    def pickup() -> None:
        world.reset(0)
        assert world.execute(Subgoal(action="Pickup", object="YellowBlock")).success

    t_pickup, _ = timed(pickup, r)
    put_times = [pick_and_place() for _ in range(r)]
    t_put = statistics.median(put_times)
    t_reset_only = t_reset

    def task() -> int:
        world.reset(0)
        steps = 0
        for a, o, rec in TASK:
            out = world.execute(Subgoal(action=a, object=o, receptacle=rec))
            assert out.success, (a, o, rec, out.message)
            world.observe()
            steps += 1
        return steps

    t_task, n = timed(task, r)

    from workbench.llm.registry import make_model
    from workbench.session.runner import EpisodeConfig, EpisodeRunner

    model = make_model("offline")
    instruction = (
        "Arrange the red and blue blocks in their corresponding boxes, then stack the cups in "
        "reverse colour order."
    )
    with tempfile.TemporaryDirectory() as tmp:
        t = time.perf_counter()
        runner = EpisodeRunner(
            EpisodeConfig(scene=SCENE, seed=5000, instruction=instruction),
            world=world,
            model=model,
            session_dir=Path(tmp) / "s",
        )
        result = runner.run()
        t_episode = time.perf_counter() - t
    world.close()

    figures = {
        "urdf_build_or_cache_s": round(t_urdf, 3),
        "scene_load_s": round(t_load, 3),
        "reset_s": round(t_reset_only, 3),
        "frame_overview_320x240_s": round(frames["overview"], 4),
        "frame_wrist_320x240_s": round(frames["wrist"], 4),
        "pickup_subgoal_s": round(t_pickup - t_reset_only, 3),
        "put_subgoal_s": round(t_put, 3),
        "pick_and_place_s": round(t_pickup - t_reset_only + t_put, 3),
        "task_9_subgoals_s": round(t_task - t_reset_only, 3),
        "task_subgoals": n,
        "episode_s": round(t_episode, 3),
        "episode_success": bool(result["success"]),
        "episode_steps": len(result["steps"]),
    }
    if args.json:
        print(json.dumps(figures, indent=2))
        return
    print(f"UR5e URDF (build or cache hit)   {figures['urdf_build_or_cache_s']:.3f} s")
    print(f"scene load                       {figures['scene_load_s']:.3f} s")
    print(f"reset by seed                    {figures['reset_s']:.3f} s")
    print(f"overview frame 320x240           {1000 * figures['frame_overview_320x240_s']:.1f} ms")
    print(f"wrist frame 320x240              {1000 * figures['frame_wrist_320x240_s']:.1f} ms")
    pp = figures["pick_and_place_s"]
    print(
        f"one pick-and-place (Pickup+Put)  {pp:.3f} s  "
        f"(Pickup {figures['pickup_subgoal_s']:.3f} s, Put {figures['put_subgoal_s']:.3f} s; "
        f"target < 2 s {'ok' if pp < 2 else 'MISSED'})"
    )
    print(
        f"scripted 9-subgoal task          {figures['task_9_subgoals_s']:.3f} s (with a frame per step)"
    )
    print(
        f"Socratic episode (offline)       {figures['episode_s']:.3f} s, "
        f"{figures['episode_steps']} steps, success={figures['episode_success']}"
    )


if __name__ == "__main__":
    main()
