"""``workbench eval plans | suite | alfred | compare`` and ``workbench runs``.

``eval suite`` and ``eval alfred`` each write a run folder (:mod:`workbench.session.runs`):
``--run DIR`` names it, ``--resume DIR`` finishes an interrupted one.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import sys
import threading
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from workbench import __version__
from workbench.console import ProgressBar, say
from workbench.core.errors import ConfigError
from workbench.session.alfred_cli import add_split_arg
from workbench.session.model_args import add_model_args, model_config_from_args
from workbench.session.planner_args import add_planner_args, planner_from_args

if TYPE_CHECKING:
    from workbench.evals.suite import Executor, SuiteEvalConfig


def _gate(report: dict[str, Any], args: argparse.Namespace) -> int:
    from workbench.evals.report import load_report, regressions

    if report.get("interrupted"):
        resume = f"; `--resume {report['run']}` finishes it" if report.get("run") else ""
        print(
            f"interrupted after {report['n']} of {report['interrupted']} episodes{resume}",
            file=sys.stderr,
        )
        return 130
    if not args.baseline:
        return 0
    drops = regressions(load_report(args.baseline), report, args.tolerance)
    for d in drops:
        print(f"regression: {d}", file=sys.stderr)
    return 1 if drops else 0


def _emit(report: dict[str, Any], args: argparse.Namespace) -> None:
    from workbench.evals.report import markdown, summary, write_report

    if args.report:
        paths = write_report(report, args.report)
        print(f"report written: {', '.join(str(p) for p in paths)}", file=sys.stderr)
    if args.json:
        print(json.dumps(summary(report), indent=2))
    else:
        print(markdown(report))


def _model_dict(args: argparse.Namespace) -> dict[str, Any]:
    return model_config_from_args(args, cache=not args.no_cache).model_dump(exclude_none=True)


def cmd_plans(args: argparse.Namespace) -> int:
    from workbench.evals.fewshot import fewshot_from_args
    from workbench.evals.plans import PlanEvalConfig, evaluate_plans
    from workbench.session.alfred_cli import read_dataset

    planner = planner_from_args(args)
    records = read_dataset(args.dataset, args.split, args.limit)
    model = _model_dict(args)
    if model.get("provider") == "offline":
        model["knife_habit"] = args.knife_habit
    cfg = PlanEvalConfig(
        variant=planner,
        model=model,
        prompts_dir=args.prompts_dir,
        fewshot=fewshot_from_args(args),
    )
    report = evaluate_plans(records, cfg, workers=args.workers, progress=ProgressBar("plans"))
    _emit(report, args)
    return _gate(report, args)


def _executor(args: argparse.Namespace) -> Executor | None:
    """The episode executor ``--executor`` names; ``None`` is the suite's own (local) one."""
    if args.executor == "ray":
        from workbench.evals.ray_executor import RayExecutor

        return RayExecutor(args.ray_address)
    return None


def cmd_suite(args: argparse.Namespace) -> int:
    from workbench.evals.suites import suite_tasks

    if args.resume:
        return _resume(args)
    tasks = suite_tasks(args.suite)
    if args.limit:
        tasks = tasks[: args.limit]
    spec = {"kind": "suite", "suite": args.suite, "filters": {"limit": args.limit}}
    return _run(args, spec, args.suite, tasks)


def _run(args: argparse.Namespace, spec: dict[str, Any], suite: str, tasks: list[Any]) -> int:
    """Evaluate ``tasks`` into a new run folder, and report."""
    from dataclasses import asdict

    from workbench.evals.fewshot import FewShotConfig, check_fewshot, needs_examples
    from workbench.session.runs import RunFolder, default_runs_root, new_run_id

    cfg = _closed_loop_config(args, suite)
    if needs_examples(cfg.variant):
        check_fewshot(cfg.fewshot or FewShotConfig())
    folder = (
        Path(args.run) if args.run else default_runs_root() / new_run_id(spec["kind"], cfg.variant)
    )
    sessions = args.sessions or str(folder / "sessions")
    cfg = replace(cfg, sessions_dir=sessions)
    run = RunFolder.create(
        folder,
        {
            **spec,
            "variant": cfg.variant,
            "model": cfg.model,
            "prompts": prompt_hashes(cfg.prompts_dir),
            "seed": cfg.seed,
            "inject_rate": cfg.inject_rate,
            "workers": args.workers,
            "version": __version__,
            "config": asdict(cfg),
            "task_ids": [_item_id(t) for t in tasks],
        },
    )
    say(f"run: {run.path}")
    return _evaluate_into(run, args, spec["kind"], cfg, tasks, 0.0)


def _item_id(item: Any) -> str:
    """A task's id, or a declined row's (a record that could not become a task)."""
    return str(item["id"]) if isinstance(item, dict) else item.id


def _evaluate_into(
    run: Any, args: argparse.Namespace, kind: str, cfg: Any, items: list[Any], wall_before: float
) -> int:
    """Run ``items`` (tasks, and the declined rows of records that could not become one)
    appending each row to ``run``; then its report over all of its rows.

    Interrupted (Ctrl-C, the browser's Stop), no episode starts any more: those under way finish,
    the run is marked ``stopped`` and reported over the episodes it finished (exit 130), and
    ``--resume`` finishes it. A second Ctrl-C stops at once.
    """
    import time

    from workbench.evals.alfred_loop import alfred_report
    from workbench.evals.report import write_report
    from workbench.evals.suite import build_suite_report, run_rows

    order = {tid: i for i, tid in enumerate(run.meta().get("task_ids") or [])}
    for row in (i for i in items if isinstance(i, dict)):
        run.append(row)
    tasks = [i for i in items if not isinstance(i, dict)]
    t0 = time.perf_counter()
    stop = threading.Event()

    def on_sigint(*_: Any) -> None:
        if stop.is_set():
            raise KeyboardInterrupt  # a second Ctrl-C: stop now
        stop.set()
        say("stopping after the episodes under way (Ctrl-C again to stop at once)")

    previous = signal.signal(signal.SIGINT, on_sigint)
    try:
        run_rows(
            tasks,
            cfg,
            args.workers,
            ProgressBar(kind),
            _executor(args),
            on_row=run.append,
            stop=stop,
        )
    except KeyboardInterrupt:
        stop.set()
    finally:
        signal.signal(signal.SIGINT, previous)
    state = "stopped" if stop.is_set() else "finished"
    rows = sorted(run.rows(), key=lambda r: order.get(str(r["id"]), len(order)))
    wall = wall_before + time.perf_counter() - t0
    build = alfred_report if kind == "alfred" else build_suite_report
    report = build(rows, cfg, wall, planned=len(order))
    report["run"] = str(run.path)
    write_report(report, run.path)
    run.finish(report, state=state)
    run.update(wall_s=round(wall, 2))
    _emit(report, args)
    return _gate(report, args)


def _resume(args: argparse.Namespace) -> int:
    """Finish the run at ``--resume DIR`` with its own settings: only what it has not run."""
    from workbench.evals.fewshot import FewShotConfig
    from workbench.evals.suite import SuiteEvalConfig
    from workbench.session.runs import RunFolder

    run = RunFolder.open(args.resume)
    meta = run.meta()
    if meta.get("state") == "running":
        raise ConfigError(f"{run.path} is still running (process {meta.get('pid')})")
    kind = meta.get("kind")
    if kind != args.eval_command:
        raise ConfigError(f"{run.path} is an `eval {kind}` run: resume it with that command")
    raw = dict(meta.get("config") or {})
    fewshot = raw.pop("fewshot", None)
    try:
        cfg = SuiteEvalConfig(**raw, fewshot=FewShotConfig(**fewshot) if fewshot else None)
    except TypeError as e:
        raise ConfigError(f"{run.path / 'run.json'}: its config cannot be read ({e})") from None
    tasks = _planned_tasks(meta)
    done = run.done_ids()
    todo = [t for t in tasks if _item_id(t) not in done]
    say(f"resuming {run.path}: {len(done)} done, {len(todo)} to run")
    run.update(state="running", pid=os.getpid())
    return _evaluate_into(run, args, kind, cfg, todo, float(meta.get("wall_s") or 0.0))


def _planned_tasks(meta: dict[str, Any]) -> list[Any]:
    """The tasks ``run.json`` planned, rebuilt from its dataset or suite, in its order."""
    from workbench.evals.alfred_loop import alfred_tasks
    from workbench.evals.suites import suite_tasks
    from workbench.session.alfred_cli import read_dataset

    filters = meta.get("filters") or {}
    if meta.get("kind") == "alfred":
        records = read_dataset(meta["dataset"], meta.get("split"), filters.get("limit"))
        tasks = alfred_tasks(filter_records(records, filters))
    else:
        tasks = suite_tasks(meta["suite"])
    by_id = {_item_id(t): t for t in tasks}
    missing = [i for i in meta.get("task_ids") or [] if i not in by_id]
    if missing:
        raise ConfigError(
            f"the run's {len(missing)} task(s) are no longer in its dataset (first: {missing[0]})"
        )
    return [by_id[i] for i in meta.get("task_ids") or []]


def filter_records(records: list[Any], filters: dict[str, Any]) -> list[Any]:
    """The records of ``filters``' task type and room, then ``sample`` of them spread evenly.

    Raises:
        ConfigError: no record matches.
    """
    from workbench.evals.alfred_loop import sample
    from workbench.session.alfred_records import ANY, matching

    task_type, room = filters.get("task_type") or ANY, filters.get("room") or ANY
    picked = [records[i] for i in matching(records, task_type, room)]
    if not picked:
        raise ConfigError(f"no record of task type {task_type!r} in room {room!r}")
    return sample(picked, filters.get("sample"))


def prompt_hashes(prompts_dir: str | None) -> dict[str, str]:
    """Each template's hash (what a run was run with); a broken template is named, not hashed."""
    from workbench.core.errors import PromptError
    from workbench.prompts import PromptLibrary

    lib = PromptLibrary(prompts_dir)
    out = {}
    for name in lib.names():
        try:
            out[name] = lib.get(name).hash
        except PromptError:
            out[name] = "unreadable"
    return out


def _closed_loop_config(args: argparse.Namespace, suite: str) -> SuiteEvalConfig:
    """The config ``eval suite`` and ``eval alfred`` share (the planner checked first)."""
    from workbench.evals.fewshot import fewshot_from_args
    from workbench.evals.suite import SuiteEvalConfig

    return SuiteEvalConfig(
        suite=suite,
        variant=planner_from_args(args),
        model=_model_dict(args),
        seed=args.seed,
        inject_rate=args.inject_rate,
        prompts_dir=args.prompts_dir,
        sessions_dir=args.sessions,
        fewshot=fewshot_from_args(args),
    )


def cmd_alfred(args: argparse.Namespace) -> int:
    from workbench.evals.alfred_loop import alfred_tasks
    from workbench.session.alfred_cli import read_dataset

    if args.resume:
        return _resume(args)
    planner_from_args(args)  # a bad planner is said before anything is read
    if not args.dataset:
        raise ConfigError(
            "eval alfred needs --dataset FILE.jsonl or --dataset ALFRED_DIR --split NAME "
            "(or --resume RUN_DIR)"
        )
    filters = {
        "limit": args.limit,
        "task_type": args.task_type,
        "room": args.room,
        "sample": args.sample,
    }
    records = filter_records(read_dataset(args.dataset, args.split, args.limit), filters)
    spec = {"kind": "alfred", "dataset": str(Path(args.dataset).resolve()), "filters": filters}
    name = Path(args.dataset).name
    if args.split:
        spec["split"] = args.split
        name = f"{name}/{args.split}"
    return _run(args, spec, f"alfred:{name}", alfred_tasks(records))


def cmd_compare(args: argparse.Namespace) -> int:
    """Two run folders (or reports with episodes): the paired comparison; two plan reports:
    their difference table."""
    from workbench.evals.report import compare_table, load_report
    from workbench.session.compare import compare_runs, comparison_markdown

    paired = [_has_episodes(p) for p in (args.a, args.b)]
    if any(paired) and not all(paired):
        raise ConfigError(
            f"cannot compare {args.a} ({_what(args.a)}) with {args.b} ({_what(args.b)}): "
            "give two runs, or two reports of one kind"
        )
    if all(paired):
        result = compare_runs(args.a, args.b)
        print(json.dumps(result, indent=2) if args.json else comparison_markdown(result))
        return 0
    a, b = load_report(args.a), load_report(args.b)
    if a.get("kind") != b.get("kind"):
        raise ConfigError(
            f"cannot compare a {a.get('kind', 'plans')} report with a {b.get('kind', 'plans')} report"
        )
    if args.json:
        from workbench.evals.report import compare

        print(json.dumps(compare(a, b), indent=2))
        return 0
    print(compare_table(a, b, (args.a, args.b)))
    return 0


def _what(source: str) -> str:
    """What ``source`` is, in a few words, for an error."""
    from workbench.session.runs import RUN_FILE

    path = Path(source)
    if path.is_dir() and (path / RUN_FILE).is_file():
        return "a run"
    file = path / "report.json" if path.is_dir() else path
    try:
        data = json.loads(file.read_text(encoding="utf-8"))
    except FileNotFoundError:
        return "not found"
    except (OSError, ValueError):
        return "not readable"
    kind = data.get("kind", "plans") if isinstance(data, dict) else "?"
    if kind in ("suite", "alfred") and "episodes" not in data:
        return f"a {kind} summary without episodes"
    return f"a {kind} report"


def _has_episodes(source: str) -> bool:
    """A run folder, or a closed-loop report (it has per-episode rows)."""
    from workbench.session.runs import RUN_FILE

    path = Path(source)
    if path.is_dir():
        if (path / RUN_FILE).is_file():
            return True
        path = path / "report.json"
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return False
    return isinstance(data, dict) and data.get("kind") in ("suite", "alfred") and "episodes" in data


def cmd_runs(args: argparse.Namespace) -> int:
    from workbench.session.runs import list_runs, runs_table

    runs = list_runs(args.dir)
    if args.json:
        print(json.dumps(runs, indent=2))
    else:
        print(runs_table(runs) if runs else f"no runs under {args.dir or 'runs/'}")
    return 0


def _common(p: argparse.ArgumentParser) -> None:
    from workbench.evals.fewshot import add_fewshot_args

    add_planner_args(p)
    p.add_argument("--workers", type=int, default=1)
    p.add_argument("--json", action="store_true", help="print the summary as JSON on stdout")
    p.add_argument("--report", metavar="DIR", help="write report.json, report.md and a PNG chart")
    p.add_argument("--baseline", metavar="REPORT.json", help="exit 1 when a headline metric drops")
    p.add_argument("--tolerance", type=float, default=0.02)
    p.add_argument("--prompts-dir")
    p.add_argument(
        "--no-cache",
        action="store_true",
        help="always ask the model (remote models are cached in .cache/llm/ by default)",
    )
    add_model_args(p)
    add_fewshot_args(p)


def register(sub: Any) -> None:
    ev = sub.add_parser("eval", help="measure planners: plan accuracy, closed-loop suites")
    evs = ev.add_subparsers(dest="eval_command", required=True)

    pl = evs.add_parser("plans", help="static plans for ALFRED records against the expert's")
    pl.add_argument(
        "--dataset",
        required=True,
        help="a JSONL file of ALFRED-format records, or an ALFRED directory (with --split)",
    )
    add_split_arg(pl)
    pl.add_argument("--limit", type=int)
    pl.add_argument(
        "--knife-habit",
        choices=("feasible", "expert"),
        default="feasible",
        help="offline backend: lay the knife down where the instruction or the slice's place "
        "allows a knife (feasible, the default) or, opt-in, where the ALFRED expert's "
        "demonstrations most often put it (expert)",
    )
    _common(pl)
    pl.set_defaults(func=cmd_plans)

    su = evs.add_parser("suite", help="run a scene's task suite through the full loop (SR, GC)")
    su.add_argument("--suite", default="kitchen-v1")
    su.add_argument("--seed", type=int, default=0)
    su.add_argument("--inject-rate", type=float, default=0.0)
    su.add_argument("--limit", type=int)
    su.add_argument("--sessions", metavar="DIR", help="keep every episode's session here")
    su.add_argument("--executor", choices=["local", "ray"], default="local")
    su.add_argument("--ray-address")
    _run_args(su)
    _common(su)
    su.set_defaults(func=cmd_suite)

    al = evs.add_parser(
        "alfred", help="ALFRED records closed-loop, each in its own room (SR, GC by type and room)"
    )
    al.add_argument(
        "--dataset",
        help="a JSONL file of ALFRED records with rooms, or an ALFRED directory (with --split)",
    )
    add_split_arg(al)
    al.add_argument("--limit", type=int, help="the first N records")
    al.add_argument("--sample", type=int, metavar="N", help="N records spread over the file")
    al.add_argument(
        "--task-type", help="only records of this task type (Pick, Heat, Pick Two, ...)"
    )
    al.add_argument("--room", help="only records of this room (kitchen, living_room, ...)")
    al.add_argument("--seed", type=int, default=0, help="added to each record's own seed")
    al.add_argument("--inject-rate", type=float, default=0.0)
    al.add_argument("--sessions", metavar="DIR", help="keep every episode's session here")
    al.add_argument("--executor", choices=["local", "ray"], default="local")
    al.add_argument("--ray-address")
    _run_args(al)
    _common(al)
    al.set_defaults(func=cmd_alfred)

    cp = evs.add_parser(
        "compare",
        help="two runs record by record (SR, GC, delta, 95%% CI, McNemar's p, flips), "
        "or two plan reports",
    )
    cp.add_argument("a", help="a run folder or a report.json")
    cp.add_argument("b", help="a run folder or a report.json")
    cp.add_argument("--json", action="store_true", help="print the comparison as JSON")
    cp.set_defaults(func=cmd_compare)

    rn = sub.add_parser("runs", help="list the evaluation runs (id, when, what, n, SR, GC, state)")
    rn.add_argument("--dir", help="where the runs are (default: $WORKBENCH_RUNS_DIR or ./runs/)")
    rn.add_argument("--json", action="store_true")
    rn.set_defaults(func=cmd_runs)


def _run_args(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--run", metavar="DIR", help="the run folder (default: runs/<id>/, a new empty folder)"
    )
    p.add_argument("--resume", metavar="DIR", help="finish the run in DIR with its own settings")
