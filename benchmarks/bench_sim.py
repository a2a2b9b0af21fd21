"""Simulation benchmark: scene load, reset, one frame, one navigation, a 10-subgoal episode.

Run ``python benchmarks/bench_sim.py [--repeat N]``; prints median wall times and the targets
(load < 1.5 s, reset < 50 ms, episode with one frame per step < 3 s).
"""

from __future__ import annotations

import argparse
import statistics
import time

from workbench.core.types import Subgoal
from workbench.sim import load_world
from workbench.sim.world import KitchenWorld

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


def timed(fn, repeat: int) -> tuple[float, object]:
    times, out = [], None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times), out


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
    world.close()


if __name__ == "__main__":
    main()
