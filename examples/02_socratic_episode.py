"""Run the Socratic Planner on one instruction, headless, and read its session back.

Builds the kitchen, plans "Put a chilled apple slice on the dining table" with the offline
reasoner (self-QA, then a subgoal plan), executes it with a ``door_closed`` failure injected so
Vision-based Socratic Re-planning has something to repair, and prints what happened from the
session's events: the QA, each plan version, the VSR exchange, and the goal conditions. The
session (``events.jsonl``, frames, ``session.json``, ``transcript.md``) is written to a
temporary folder unless ``--out DIR`` is given. Runs offline in a few seconds.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from workbench.session.export import load_export
from workbench.session.runner import EpisodeConfig, EpisodeRunner


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--instruction", default="Put a chilled apple slice on the dining table")
    ap.add_argument("--inject", default="door_closed")
    ap.add_argument("--out", type=Path)
    args = ap.parse_args()

    out = args.out or Path(tempfile.mkdtemp(prefix="workbench-example-"))
    config = EpisodeConfig(
        instruction=args.instruction, inject=[args.inject] if args.inject else []
    )
    result = EpisodeRunner(config, session_dir=out).run()

    session = load_export(out / "session.json")
    for e in session.events:
        if e.kind == "qa":
            for p in e.pairs:
                print(f"Q: {p.question}\nA: {p.answer}")
        elif e.kind == "plan":
            print(f"plan v{e.plan.version}: " + "; ".join(str(s) for s in e.plan.subgoals))
        elif e.kind == "validity":
            print(f"validity of {e.subgoal}: {'valid' if e.valid else 'invalid'} ({e.reason})")
        elif e.kind == "revision":
            print("revision: " + "; ".join(e.changes))
    print(f"success: {result['success']}  goal: {result['goal_conditions']}")
    print(f"session: {out}")


if __name__ == "__main__":
    main()
