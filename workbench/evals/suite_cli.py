"""``workbench eval suite``: closed-loop SR/GC over a scene's task suite."""

from __future__ import annotations

import argparse
from typing import Any


def register_suite(evs: Any, common: Any, emit: Any, gate: Any) -> None:
    def cmd(args: argparse.Namespace) -> int:
        from workbench.evals.cli import _Bar, _model_dict
        from workbench.evals.fewshot import fewshot_from_args
        from workbench.evals.suite import SuiteEvalConfig, evaluate_suite
        from workbench.evals.suites import suite_tasks

        cfg = SuiteEvalConfig(
            suite=args.suite,
            variant=args.variant,
            model=_model_dict(args),
            seed=args.seed,
            inject_rate=args.inject_rate,
            prompts_dir=args.prompts_dir,
            sessions_dir=args.sessions,
            fewshot=fewshot_from_args(args),
        )
        tasks = suite_tasks(args.suite)
        if args.limit:
            tasks = tasks[: args.limit]
        report = evaluate_suite(
            cfg,
            workers=args.workers,
            tasks=tasks,
            progress=_Bar("suite"),
            executor=args.executor,
            ray_address=args.ray_address,
        )
        emit(report, args)
        return gate(report, args)

    su = evs.add_parser("suite", help="run a scene's task suite through the full loop (SR, GC)")
    su.add_argument("--suite", default="kitchen-v1")
    su.add_argument("--seed", type=int, default=0)
    su.add_argument("--inject-rate", type=float, default=0.0)
    su.add_argument("--limit", type=int)
    su.add_argument("--sessions", metavar="DIR", help="keep every episode's session here")
    su.add_argument("--executor", choices=["local", "ray"], default="local")
    su.add_argument("--ray-address")
    common(su)
    su.set_defaults(func=cmd)
