"""``workbench eval plans | suite | alfred | compare``."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from workbench.console import ProgressBar
from workbench.core.errors import ConfigError
from workbench.session.model_args import add_model_args, model_config_from_args
from workbench.session.planner_args import add_planner_args, planner_from_args

if TYPE_CHECKING:
    from workbench.evals.suite import Executor, SuiteEvalConfig


def _gate(report: dict[str, Any], args: argparse.Namespace) -> int:
    from workbench.evals.report import load_report, regressions

    if report.get("interrupted"):
        print(
            f"interrupted after {report['n']} of {report['interrupted']} episodes", file=sys.stderr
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
    from workbench.session.alfred_records import load_records

    planner = planner_from_args(args)
    records = load_records(args.dataset, args.limit)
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
    from workbench.evals.suite import evaluate_suite
    from workbench.evals.suites import suite_tasks

    cfg = _closed_loop_config(args, args.suite)
    tasks = suite_tasks(args.suite)
    if args.limit:
        tasks = tasks[: args.limit]
    report = evaluate_suite(
        cfg,
        workers=args.workers,
        tasks=tasks,
        progress=ProgressBar("suite"),
        executor=_executor(args),
    )
    _emit(report, args)
    return _gate(report, args)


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
    from workbench.evals.alfred_loop import evaluate_alfred, sample
    from workbench.session.alfred_records import load_records

    cfg = _closed_loop_config(args, f"alfred:{Path(args.dataset).name}")
    records = sample(load_records(args.dataset, args.limit), args.sample)
    report = evaluate_alfred(
        records,
        cfg,
        workers=args.workers,
        progress=ProgressBar("alfred"),
        executor=_executor(args),
    )
    _emit(report, args)
    return _gate(report, args)


def cmd_compare(args: argparse.Namespace) -> int:
    from workbench.evals.report import compare_table, load_report

    a, b = load_report(args.a), load_report(args.b)
    if a.get("kind") != b.get("kind"):
        raise ConfigError(
            f"cannot compare a {a.get('kind', 'plans')} report with a {b.get('kind', 'plans')} report"
        )
    print(compare_table(a, b, (args.a, args.b)))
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
    pl.add_argument("--dataset", required=True, help="a JSONL file of ALFRED-format records")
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
    _common(su)
    su.set_defaults(func=cmd_suite)

    al = evs.add_parser(
        "alfred", help="ALFRED records closed-loop, each in its own room (SR, GC by type and room)"
    )
    al.add_argument("--dataset", required=True, help="a JSONL file of ALFRED records with rooms")
    al.add_argument("--limit", type=int, help="the first N records")
    al.add_argument("--sample", type=int, metavar="N", help="N records spread over the file")
    al.add_argument("--seed", type=int, default=0, help="added to each record's own seed")
    al.add_argument("--inject-rate", type=float, default=0.0)
    al.add_argument("--sessions", metavar="DIR", help="keep every episode's session here")
    al.add_argument("--executor", choices=["local", "ray"], default="local")
    al.add_argument("--ray-address")
    _common(al)
    al.set_defaults(func=cmd_alfred)

    cp = evs.add_parser("compare", help="the difference table of two reports")
    cp.add_argument("a")
    cp.add_argument("b")
    cp.set_defaults(func=cmd_compare)
