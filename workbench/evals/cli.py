"""``workbench eval plans | suite | compare``."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from workbench.core.errors import ConfigError


class _Bar:
    """A progress bar on stderr when it is a terminal; silent otherwise."""

    def __init__(self, label: str) -> None:
        self.label = label
        self.tty = sys.stderr.isatty()

    def __call__(self, done: int, total: int) -> None:
        if not self.tty:
            return
        width = 30
        filled = int(width * done / max(total, 1))
        sys.stderr.write(f"\r{self.label} [{'#' * filled}{'.' * (width - filled)}] {done}/{total}")
        if done == total:
            sys.stderr.write("\n")
        sys.stderr.flush()


def _gate(report: dict[str, Any], args: argparse.Namespace) -> int:
    from workbench.evals.report import load_report, regressions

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
    from workbench.cli import model_config_from_args

    return model_config_from_args(args, cache=not args.no_cache).model_dump(exclude_none=True)


def cmd_plans(args: argparse.Namespace) -> int:
    from workbench.evals.alfred import load_records
    from workbench.evals.fewshot import fewshot_from_args
    from workbench.evals.plans import PlanEvalConfig, evaluate_plans

    records = load_records(args.dataset, args.limit)
    model = _model_dict(args)
    if model.get("provider") == "offline":
        model["knife_habit"] = args.knife_habit
    cfg = PlanEvalConfig(
        variant=args.variant,
        model=model,
        prompts_dir=args.prompts_dir,
        fewshot=fewshot_from_args(args),
    )
    report = evaluate_plans(records, cfg, workers=args.workers, progress=_Bar("plans"))
    _emit(report, args)
    return _gate(report, args)


def cmd_compare(args: argparse.Namespace) -> int:
    from workbench.evals.report import compare_table, load_report

    a, b = load_report(args.a), load_report(args.b)
    if a.get("kind") != b.get("kind"):
        raise ConfigError("cannot compare a plans report with a suite report")
    print(compare_table(a, b, (args.a, args.b)))
    return 0


def _common(p: argparse.ArgumentParser) -> None:
    from workbench.cli import add_model_args
    from workbench.evals.fewshot import add_fewshot_args

    p.add_argument(
        "--variant", default="socratic", help="socratic, static, no-std, cot, llm-planner"
    )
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
        choices=("expert", "feasible"),
        default="expert",
        help="offline backend: lay the knife down where the ALFRED expert most often does "
        "(expert, the default here) or only where the simulator accepts a knife (feasible)",
    )
    _common(pl)
    pl.set_defaults(func=cmd_plans)

    try:
        from workbench.evals.suite_cli import register_suite
    except ModuleNotFoundError as e:
        if e.name != "workbench.evals.suite_cli":
            raise
    else:
        register_suite(evs, _common, _emit, _gate)

    cp = evs.add_parser("compare", help="the difference table of two reports")
    cp.add_argument("a")
    cp.add_argument("b")
    cp.set_defaults(func=cmd_compare)
