"""Run the Socratic Planner on the UR5e tabletop, headless, with a grasp slip to recover from.

Builds the tabletop (a UR5e with a two-finger gripper, four blocks, four cups, three lidded boxes,
a drawer, a plate and a ball; the UR5e URDF is generated into a cache directory the first time),
plans "Put the red block in the red box and the blue block in the blue box" with the offline
reasoner, executes it with the red block slipping out of the gripper on its way to the box, and
prints the plan versions, each executed step and where the blocks ended up. Runs offline in a
few seconds; the session goes to a temporary folder unless ``--out DIR`` is given.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from workbench.session.runner import EpisodeConfig, EpisodeRunner


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--instruction",
        default="Put the red block in the red box and the blue block in the blue box",
    )
    ap.add_argument("--inject", default="grasp_slip@3", help="KIND or KIND@N ('' for none)")
    ap.add_argument("--seed", type=int, default=9)
    ap.add_argument("--out", type=Path)
    args = ap.parse_args()

    out = args.out or Path(tempfile.mkdtemp(prefix="workbench-example-"))
    config = EpisodeConfig(
        scene="tabletop-ur5e-v1",
        seed=args.seed,
        instruction=args.instruction,
        inject=[args.inject] if args.inject else [],
    )
    runner = EpisodeRunner(config, session_dir=out)
    result = runner.run()
    for e in runner.log.events:
        if e.kind == "plan":
            print(f"plan v{e.plan.version}: " + "; ".join(str(s) for s in e.plan.subgoals))
        elif e.kind == "failure_injected":
            print(f"  injected {e.failure.kind}: {e.failure.detail}")
        elif e.kind == "subgoal_finished":
            print(f"  {'ok  ' if e.success else 'FAIL'} {e.subgoal}  {e.message}")
    where = {o["type"]: o["parent"] for o in result["final_state"] if o["parent"]}
    print(f"success: {result['success']} ({result['stop_reason']}); final parents: {where}")
    print(f"session: {out}")


if __name__ == "__main__":
    main()
