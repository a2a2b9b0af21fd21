"""Drive the kitchen world by hand: an ALFRED expert plan, step by step, with what the camera sees.

Builds ``kitchen-v1`` (seed 0), executes the expert plan for "put a chilled apple slice on the
dining table", prints each outcome and the object types visible afterwards, evaluates the goal
and, with ``--frames DIR``, writes each egocentric frame as a PNG. Runs offline in a few seconds.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from workbench.core.types import Goal, Subgoal
from workbench.sim import load_world

PLAN = [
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
    ("Put", "AppleSliced", "DiningTable"),
]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--frames", type=Path, default=None, help="directory to write PNG frames to")
    args = ap.parse_args()
    world = load_world("kitchen-v1", seed=args.seed)
    if args.frames:
        import cv2

        args.frames.mkdir(parents=True, exist_ok=True)
    for action, obj, rec in PLAN:
        out = world.execute(Subgoal(action=action, object=obj, receptacle=rec))
        obs = world.observe()
        status = "ok  " if out.success else f"FAIL {out.reason}"
        print(f"{obs.step:2d} {status} {out.subgoal}  -> sees {sorted(obs.visible_types)}")
        if args.frames:
            cv2.imwrite(str(args.frames / f"step_{obs.step:02d}.png"), obs.rgb[:, :, ::-1])
    goal = Goal(
        task_type="Cool", object_target="Apple", parent_target="DiningTable", object_sliced=True
    )
    report = world.evaluate(goal)
    for desc, ok in report.conditions:
        print(f"   [{'x' if ok else ' '}] {desc}")
    print("success" if report.success else "not yet")
    world.close()


if __name__ == "__main__":
    main()
