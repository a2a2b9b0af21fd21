"""Room benchmark: for every registered household scene (ALFRED's four room types), scene load,
reset, one frame, and one full Socratic episode on the offline reasoner.

Run ``python benchmarks/bench_rooms.py [--repeat N]``; prints median wall times beside the
kitchen's targets (load < 1.5 s, reset < 50 ms), so a room whose frames cost more than the
kitchen's shows at once.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from _timing import timed

from workbench.console import stdout_to_stderr
from workbench.llm.registry import make_model
from workbench.session.runner import EpisodeConfig, EpisodeRunner
from workbench.sim import SCENES, kind_of, load_world

EPISODES = {
    "kitchen-v1": "Put a chilled apple slice on the dining table.",
    "livingroom-v1": "Put the remote on the sofa.",
    "bedroom-v1": "Examine the alarm clock by the light of the desk lamp.",
    "bathroom-v1": "Wash a cloth and put it on the counter.",
}
"""One instruction per room (a scene without one is timed without an episode)."""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    r = args.repeat
    model = make_model("offline")
    print(f"{'scene':<16} {'load':>9} {'reset':>9} {'frame':>9} {'episode':>9}  result")
    for scene in SCENES.keys():
        if kind_of(scene).name != "household":
            continue
        t_load, world = timed(lambda scene=scene: load_world(scene, seed=0), 3)
        t_reset, _ = timed(lambda world=world: world.reset(1), r * 4)

        def frame(world=world):
            world.camera._cache = None
            return world.observe()

        t_frame, _ = timed(frame, r * 4)
        t_ep, result = float("nan"), "-"
        if scene in EPISODES:

            def episode(world=world, scene=scene):
                cfg = EpisodeConfig(scene=scene, instruction=EPISODES[scene], seed=0)
                with tempfile.TemporaryDirectory() as tmp, stdout_to_stderr():
                    runner = EpisodeRunner(
                        cfg, world=world, model=model, session_dir=Path(tmp) / "s"
                    )
                    return runner.run()

            t_ep, out = timed(episode, r)
            result = f"{'succeeded' if out['success'] else 'failed'}, {len(out['steps'])} steps"
        ms = [t * 1000 for t in (t_load, t_reset, t_frame, t_ep)]
        print(f"{scene:<16} " + " ".join(f"{m:7.1f}ms" for m in ms) + f"  {result}")
        world.close()
    print("targets: load < 1500 ms, reset < 50 ms (the kitchen's)")


if __name__ == "__main__":
    main()
