"""The ``workbench`` command line: run, scenes, prompts, export (and the commands other modules add).

Exit codes: 0 success, 1 an episode ran but failed its goal (or, on a doubtful reading of a
typed instruction, did not confirm it: ``success`` is null), 2 bad input (a one-line reason on
stderr, no traceback). ``--json`` prints one JSON object on stdout and nothing else there.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import traceback
from collections.abc import Callable
from typing import Any

from workbench.console import (
    EXIT_BAD_INPUT,
    EXIT_FAILED,
    EXIT_OK,
    EpisodeProgress,
    say,
    stdout_to_stderr,
)
from workbench.core.errors import ConfigError, LLMConfigError, WorkbenchError
from workbench.session.alfred_cli import add_split_arg
from workbench.session.model_args import add_model_args, model_config_from_args
from workbench.session.planner_args import add_planner_args, planner_from_args
from workbench.session.replay_cli import add_replay_planner_arg
from workbench.session.scene_args import add_scene_arg, scene_from_args


def cmd_run(args: argparse.Namespace) -> int:
    from dataclasses import asdict

    from workbench.evals.fewshot import ExampleRetriever, fewshot_from_args
    from workbench.evals.suites import find_task
    from workbench.session.log import check_new_session_dir
    from workbench.session.runner import EpisodeConfig, EpisodeRunner

    if args.out is not None:
        check_new_session_dir(args.out)
    scene = scene_from_args(args.scene)
    if args.alfred and args.task:
        raise ConfigError("give --alfred FILE --record N or --task ID, not both")
    if args.record is not None and not args.alfred:
        raise ConfigError("--record needs --alfred FILE.jsonl")
    if args.split is not None and not args.alfred:
        raise ConfigError("--split needs --alfred ALFRED_DIR")
    world = None
    if args.alfred:
        task, world = _alfred_task(args)
    else:
        task = find_task(args.task, scene) if args.task else None
    planner = planner_from_args(args)
    fewshot = fewshot_from_args(args)
    instruction = (
        args.instruction if args.instruction is not None else (task.instruction if task else None)
    )
    if instruction is None:
        raise ConfigError("give --instruction TEXT or --task ID")
    goal, goal_source = None, None
    if task is not None and args.instruction is None:
        goal, goal_source = task.goal, ("alfred" if task.layout is not None else "task")
    if args.goal is not None:
        from workbench.session.goals import parse_goal

        goal, goal_source = parse_goal(args.goal), "user"
    config = EpisodeConfig(
        scene=task.scene if task else scene,
        seed=args.seed if args.seed is not None else (task.seed if task else 0),
        room=task.layout if task is not None else None,
        instruction=instruction,
        task_id=task.id if task else None,
        goal=goal,
        goal_source=goal_source,
        variant=planner,
        model=model_config_from_args(args),
        inject=args.inject or [],
        max_replans=args.max_replans,
        max_retries=args.max_retries,
        fewshot=asdict(fewshot) if fewshot else None,
    )
    examples = ExampleRetriever.from_config(fewshot).render if fewshot else None
    room = None
    if world is not None and task is not None and task.layout is not None:
        from workbench.sim.household.alfred_room import room_block

        with stdout_to_stderr():
            world.reset(config.seed)  # as the episode starts: what was built, said
            room = room_block(world)
    with stdout_to_stderr():
        runner = EpisodeRunner(config, world=world, session_dir=args.out, examples=examples)
        if not args.quiet:
            runner.log.subscribe(EpisodeProgress(), live=False)
        result = runner.run()
    if task is not None and task.layout is not None:
        result["alfred"] = {
            k: task.layout.get(k)
            for k in ("id", "room", "task_type", "floor_plan", "expert_path_length")
        }
        if room is not None:
            result["room"] = room
    if args.json:
        print(json.dumps(result, indent=2))
    elif task is not None and task.layout is not None and result["goal_conditions"]:
        for desc, ok in result["goal_conditions"]["conditions"]:
            say(f"  {'met' if ok else 'NOT met'}: {desc}")
    error = runner.error
    if error is not None:
        # The model refused or failed: the session is written; say why in one line.
        say(f"error: {error} (session log: {result['session_dir']})")
        return EXIT_BAD_INPUT if isinstance(error, ConfigError) else EXIT_FAILED
    if not args.json:
        say(f"Session: {result['session_dir']} (transcript.md, session.json)")
    return EXIT_OK if result["success"] else EXIT_FAILED


def _alfred_task(args: argparse.Namespace) -> tuple[Any, Any]:
    """The task and a world of its room for ``--alfred FILE --record N``."""
    from workbench.session.alfred_cli import read_dataset
    from workbench.session.alfred_records import find_record, record_task, record_world

    if args.record is None:
        raise ConfigError("--alfred needs --record ID_OR_INDEX")
    task = record_task(find_record(read_dataset(args.alfred, args.split), args.record))
    with stdout_to_stderr():
        world = record_world(task)
    return task, world


def cmd_scenes(args: argparse.Namespace) -> int:
    from workbench.sim import SCENES, load_world

    out = []
    with stdout_to_stderr():
        for sid in SCENES.keys():
            world = load_world(sid)
            vocab = world.vocabulary()
            states = world.object_states()
            counts: dict[str, int] = {}
            for s in states:
                counts[s.type] = counts.get(s.type, 0) + 1
            out.append(
                {
                    "id": sid,
                    "actions": vocab.actions,
                    "objects": counts,
                    "types": vocab.object_types,
                }
            )
            world.close()
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        for s in out:
            print(f"{s['id']}: actions {', '.join(s['actions'])}")
            print(
                "  objects: "
                + ", ".join(f"{t}×{n}" if n > 1 else t for t, n in sorted(s["objects"].items()))
            )
    return EXIT_OK


def cmd_prompts(args: argparse.Namespace) -> int:
    from workbench.prompts import PromptLibrary

    lib = PromptLibrary(args.prompts_dir)
    scan = lib.scan()
    rows = []
    for name in scan.names:
        try:
            t = lib.get(name)
            rows.append(
                {
                    "name": name,
                    "purpose": t.purpose,
                    "hash": t.hash,
                    "placeholders": list(t.placeholders),
                    "description": t.description,
                }
            )
        except WorkbenchError as e:
            rows.append({"name": name, "error": str(e)})
    if args.show:
        print(lib.get(args.show).source, end="")
        return EXIT_OK
    if args.copy_to:
        copied = lib.copy_to(args.copy_to)
        say(f"copied {len(copied)} templates to {args.copy_to} (use them with --prompts-dir)")
        return EXIT_OK
    if args.json:
        listing = {"directory": str(lib.directory), "templates": rows, "skipped": scan.skipped}
        print(json.dumps(listing, indent=2))
        return EXIT_OK
    print(f"Prompt templates in {lib.directory}:")
    for r in rows:
        if "error" in r:
            print(f"  {r['name']:10s} INVALID: {r['error']}")
        else:
            print(
                f"  {r['name']:10s} {r['hash']}  {{{', '.join(r['placeholders'])}}}  {r['description']}"
            )
    for note in scan.skipped:
        print(f"  (skipped) {note}")
    return EXIT_OK if all("error" not in r for r in rows) else EXIT_BAD_INPUT


def cmd_export(args: argparse.Namespace) -> int:
    from pathlib import Path

    source = Path(args.session).expanduser()
    if not source.exists():
        raise ConfigError(f"no session at {source}")
    if args.three_d is None:
        from workbench.session.export import write_exports

        if args.planner is not None:
            raise ConfigError("--planner is for --3d (the export rebuilds no episode without it)")

        if not source.is_dir():
            raise ConfigError(f"{source} is not a session directory")
        written = write_exports(source)
        if args.json:
            print(json.dumps({"files": [str(p) for p in written]}, indent=2))
        say(f"Wrote {written[0]} and {written[1].name}")
        return EXIT_OK
    from dataclasses import asdict

    from workbench.ui.replay3d import export_replay3d

    with stdout_to_stderr():
        replay = export_replay3d(source, args.three_d, planner=args.planner)
    for note in replay.notes:
        say(f"note: {note}")
    if args.json:
        print(json.dumps(asdict(replay), indent=2))
    if not replay.identical:
        say(
            f"warning: the rebuilt episode differs from the recording ({replay.divergence}); "
            "the replay shows the rebuilt one"
        )
    say(
        f"3D replay ({replay.duration_s:.1f} s, {replay.steps} steps): {replay.index} "
        "(open it in a browser, from disk or any static file server)"
    )
    return EXIT_OK


Command = Callable[[argparse.Namespace], int]


def build_parser() -> argparse.ArgumentParser:
    from workbench.evals.fewshot import add_fewshot_args

    p = argparse.ArgumentParser(
        prog="workbench",
        description="Socratic Workbench: zero-shot LLM task planning, made visible.",
    )
    sub = p.add_subparsers(dest="command", required=True)

    run = sub.add_parser("run", help="plan and execute one instruction headless")
    add_scene_arg(run)
    run.add_argument("--instruction", help="what the robot should do")
    run.add_argument("--task", help="a suite task id instead of an instruction (e.g. cool-01)")
    run.add_argument(
        "--goal",
        metavar="CONDITIONS",
        help="the goal to judge the episode by, e.g. 'Knife in SinkBasin; Mug heated' "
        "(conditions separated by ';': Type [STATE] [in Receptacle], STATE one of heated, "
        "cooled, cleaned, sliced, held, on, off, open, closed; a count first: '2 Pencil in "
        "Drawer'); without it the planner's reading of the instruction is the goal",
    )
    run.add_argument(
        "--alfred",
        metavar="FILE.jsonl|DIR",
        help="run an ALFRED record in its room (with --record): from a records file, or from an "
        "ALFRED directory with --split",
    )
    run.add_argument("--record", metavar="ID_OR_INDEX", help="which record of --alfred's file")
    add_split_arg(run)
    run.add_argument("--seed", type=int)
    add_planner_args(run)
    run.add_argument(
        "--inject", action="append", metavar="KIND[@N]", help="arm a failure (repeatable)"
    )
    add_fewshot_args(run)
    run.add_argument("--max-replans", type=int, default=8)
    run.add_argument("--max-retries", type=int, default=2)
    run.add_argument(
        "--out",
        help="session directory, new or empty (default: a new folder under "
        "$WORKBENCH_SESSIONS_DIR or ./sessions/)",
    )
    run.add_argument("--json", action="store_true", help="print one JSON summary on stdout")
    run.add_argument("--quiet", action="store_true", help="no progress on stderr")
    add_model_args(run)
    run.set_defaults(func=cmd_run)

    sc = sub.add_parser("scenes", help="list scenes and their objects")
    sc.add_argument("--json", action="store_true")
    sc.set_defaults(func=cmd_scenes)

    pr = sub.add_parser("prompts", help="list (and validate) the prompt templates")
    pr.add_argument("--prompts-dir")
    pr.add_argument("--show", metavar="NAME", help="print one template")
    pr.add_argument("--copy-to", metavar="DIR", help="copy the templates into DIR to edit them")
    pr.add_argument("--json", action="store_true")
    pr.set_defaults(func=cmd_prompts)

    ex = sub.add_parser(
        "export",
        help="write a session's exports again, or its 3D replay (--3d DIR)",
        description="Without --3d: rewrite session.json and transcript.md from events.jsonl. "
        "With --3d DIR: rebuild the episode from its recording and write a 3D replay into DIR "
        "(index.html plays it in any browser, with nothing else installed); the recorded "
        "planner is rebuilt only when it is a registered id, else give --planner. "
        "Exit 0 written, 2 bad input.",
    )
    ex.add_argument(
        "session", metavar="SESSION_DIR_OR_JSON", help="a session directory (or its session.json)"
    )
    ex.add_argument(
        "--3d", dest="three_d", metavar="DIR", help="write the 3D replay into this folder"
    )
    add_replay_planner_arg(ex)
    ex.add_argument("--json", action="store_true", help="print what was written as JSON")
    ex.set_defaults(func=cmd_export)

    for register in _extensions():
        register(sub)
    return p


def _extensions() -> list[Callable[[Any], None]]:
    """Sub-commands defined next to the code they drive (serve, eval, replay, alfred)."""
    found = []
    for mod, attr in (
        ("workbench.ui.cli", "register"),
        ("workbench.evals.cli", "register"),
        ("workbench.session.replay_cli", "register"),
        ("workbench.session.alfred_cli", "register"),
    ):
        try:
            module = __import__(mod, fromlist=[attr])
        except ModuleNotFoundError as e:
            if e.name == mod:
                continue
            raise
        found.append(getattr(module, attr))
    return found


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except KeyboardInterrupt:
        say("interrupted")
        return 130
    except (ConfigError, LLMConfigError) as e:
        say(f"error: {e}")
        return EXIT_BAD_INPUT
    except WorkbenchError as e:
        say(f"error: {e}")
        return EXIT_FAILED
    except Exception as e:  # noqa: BLE001 - the person gets one line, not a traceback
        if os.environ.get("WORKBENCH_DEBUG"):
            traceback.print_exc()
        say(f"internal error: {e.__class__.__name__}: {e} (set WORKBENCH_DEBUG=1 for details)")
        return EXIT_FAILED


if __name__ == "__main__":
    sys.exit(main())
