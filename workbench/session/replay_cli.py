"""``workbench replay SESSION``: rerun a recorded session from its answers and compare.

Exit codes: 0 the replay did exactly what the recording did, 1 it diverged (the first
divergence is printed), 2 bad input (not a session, a config this version cannot rebuild, a
recorded planner that is not a registered id while no ``--planner`` is given).
"""

from __future__ import annotations

import argparse
import json
from typing import Any

from workbench.console import EXIT_FAILED, EXIT_OK, EpisodeProgress, say, stdout_to_stderr


def _describe(trace: Any) -> str:
    if not trace.finished:
        return f"{len(trace.steps)} steps, {trace.llm_calls} LLM calls, no outcome recorded"
    verdict = "succeeded" if trace.success else "failed"
    return (
        f"{len(trace.steps)} steps, {trace.llm_calls} LLM calls, final plan of "
        f"{len(trace.final_plan)} subgoals, {verdict} ({trace.stop_reason})"
    )


def cmd_replay(args: argparse.Namespace) -> int:
    from workbench.session.replay import replay_session

    with stdout_to_stderr():
        report = replay_session(
            args.session,
            out=args.out,
            prompts_dir=args.prompts_dir,
            subscriber=EpisodeProgress() if args.verbose else None,
            planner=args.planner,
        )
    for note in report.notes:
        say(f"note: {note}")
    if args.json:
        print(json.dumps(report.to_dict(), indent=2))
    first = report.first
    if first is None:
        say(f"identical: {_describe(report.replayed)}")
    else:
        say(f"DIVERGED: {first.message}")
        for other in report.divergences[1:]:
            say(f"  also: {other.message}")
        say(f"  recorded: {_describe(report.recorded)}")
        say(f"  replayed: {_describe(report.replayed)}")
    if report.replay_dir:
        say(f"Replayed session: {report.replay_dir}")
    return EXIT_OK if report.identical else EXIT_FAILED


def add_replay_planner_arg(p: argparse.ArgumentParser) -> None:
    """``--planner`` for the commands that rebuild a recorded episode (replay, export --3d)."""
    p.add_argument(
        "--planner",
        metavar="SPEC",
        help="rebuild the episode with this planner (a registered id, package.module:Factory "
        "or path/to/file.py:Factory) instead of the recorded one; needed when the session names "
        "a planner of its own, which is never loaded from the session",
    )


def register(sub: Any) -> None:
    p = sub.add_parser(
        "replay",
        help="rerun a recorded session from its recorded answers; report whether it matches",
        description="Rebuild a recorded episode (scene, seed, instruction, goal, variant, "
        "failures, limits), answer every LLM call from the recording, run it, and compare the "
        "steps, the final plan and the outcome. The recorded planner is rebuilt only when it is "
        "a registered id; a session that names planner code is replayed only with --planner. "
        "Exit 0 identical, 1 divergent, 2 bad input.",
    )
    p.add_argument(
        "session", metavar="SESSION_DIR_OR_JSON", help="a session directory or its session.json"
    )
    p.add_argument("--json", action="store_true", help="print the comparison as JSON on stdout")
    p.add_argument(
        "--out", metavar="DIR", help="keep the replayed session here (default: discarded)"
    )
    p.add_argument(
        "--prompts-dir",
        metavar="DIR",
        help="render prompts from this directory instead of the recorded one",
    )
    add_replay_planner_arg(p)
    p.add_argument("--verbose", action="store_true", help="show the replayed episode's progress")
    p.set_defaults(func=cmd_replay)
