"""Episode benchmark: scene load, reset, one frame, one navigation, a scripted 10-subgoal
episode, and one full Socratic episode (offline reasoner, STD + TP + execution + session log)
per ALFRED task type.

Run ``python benchmarks/bench_episode.py [--repeat N]``; prints median wall times and the targets
(load < 1.5 s, reset < 50 ms, a 10-subgoal episode with one frame per step < 3 s).
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from _timing import timed

from workbench.core.types import Subgoal
from workbench.sim import load_world
from workbench.sim.household.world import KitchenWorld

EPISODE = [
    ("Pickup", "Knife", None),
    ("Slice", "Apple", None),
    ("Put", "Knife", "CounterTop"),
    ("Pickup", "AppleSliced", None),
    ("Open", "Fridge", None),
    ("Put", "AppleSliced", "Fridge"),
    ("Close", "Fridge", None),
    ("Open", "Fridge", None),
    ("Pickup", "AppleSliced", None),
    ("Close", "Fridge", None),
]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    r = args.repeat

    def load() -> KitchenWorld:
        return load_world("kitchen-v1", seed=0)

    t_load, world = timed(load, 3)
    assert isinstance(world, KitchenWorld)
    t_reset, _ = timed(lambda: world.reset(1), r * 4)

    def frame():
        world.camera._cache = None
        return world.observe()

    t_frame, _ = timed(frame, r * 4)

    def nav():
        world.reset(0)
        world.camera._centre = None
        t = time.perf_counter()
        out = world.execute(Subgoal(action="Open", object="Fridge"))
        assert out.success, out
        return time.perf_counter() - t

    navs = [nav() for _ in range(r)]
    t_nav = statistics.median(navs)
    frames: list = []

    def episode():
        world.reset(0)
        for a, o, rec in EPISODE:
            out = world.execute(
                Subgoal(action=a, object=o, receptacle=rec), on_motion=frames.append
            )
            assert out.success, out
            world.observe()

    t_ep, _ = timed(episode, r)
    rows = [
        ("scene load", t_load, 1.5),
        ("reset", t_reset, 0.05),
        ("one frame 320x240 (render + detections)", t_frame, None),
        ("one navigation + Open Fridge", t_nav, None),
        ("10-subgoal episode, one frame per step", t_ep, 3.0),
    ]
    for name, t, target in rows:
        tgt = f"(target < {target * 1000:.0f} ms)" if target else ""
        print(f"{name:<42} {t * 1000:8.1f} ms {tgt}")
    print(f"motion frames per episode: {len(frames) / r:.0f}")
    full_episodes(world, r)
    world.close()


def full_episodes(world: KitchenWorld, repeat: int) -> None:
    """The whole loop per task type: the suite's first task of each type, offline."""
    from workbench.console import stdout_to_stderr
    from workbench.evals.suites import suite_tasks
    from workbench.llm.registry import make_model
    from workbench.session.runner import EpisodeConfig, EpisodeRunner

    model = make_model("offline")
    seen: dict[str, object] = {}
    for t in suite_tasks("kitchen-v1"):
        seen.setdefault(t.task_type, t)
    print("full Socratic episode per task type (offline, incl. session log and exports):")
    for kind, task in seen.items():
        times, steps, ok = [], 0, True
        for _ in range(max(1, repeat // 2)):
            with tempfile.TemporaryDirectory() as tmp, stdout_to_stderr():
                cfg = EpisodeConfig(instruction=task.instruction, goal=task.goal, seed=task.seed)
                t0 = time.perf_counter()
                res = EpisodeRunner(
                    cfg, world=world, model=model, session_dir=Path(tmp) / "s"
                ).run()
                times.append(time.perf_counter() - t0)
            steps, ok = len(res["steps"]), ok and res["success"]
        print(
            f"  {kind:<9} {statistics.median(times) * 1000:8.1f} ms  "
            f"{steps:2d} subgoals  {'succeeded' if ok else 'FAILED'}  ({task.instruction})"
        )


if __name__ == "__main__":
    main()
