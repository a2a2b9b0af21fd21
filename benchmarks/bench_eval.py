"""Evaluation throughput: records/s for ``eval plans`` and episodes/s for ``eval suite``, by
worker count, with the offline backend.

Run ``python benchmarks/bench_eval.py [--dataset FILE] [--workers 1 2] [--suite-limit N]``.
Targets on a 2-core machine: all 820 valid_seen records in under 60 s; the 140-task kitchen
suite in under 10 minutes with 2 workers (``--suite-limit 0`` runs the whole suite; the default
times a slice and extrapolates).
"""

from __future__ import annotations

import argparse
import time

from workbench.evals.fewshot import default_alfred_dir
from workbench.evals.plans import PlanEvalConfig, evaluate_plans
from workbench.evals.suite import SuiteEvalConfig, evaluate_suite
from workbench.evals.suites import suite_tasks
from workbench.session.alfred_records import load_records


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--dataset", default=str(default_alfred_dir() / "valid_seen.jsonl"))
    ap.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--suite-limit", type=int, default=28, help="suite tasks to time (0: all 140)")
    args = ap.parse_args()

    records = load_records(args.dataset)
    all_tasks = suite_tasks("kitchen-v1")
    # every 5th task: all seven types, the suite's mix of short and long plans
    tasks = all_tasks if args.suite_limit <= 0 else all_tasks[::5][: args.suite_limit]
    print(f"eval plans: {len(records)} records ({args.dataset})")
    for w in args.workers:
        t = time.perf_counter()
        rep = evaluate_plans(records, PlanEvalConfig(), workers=w)
        dt = time.perf_counter() - t
        print(
            f"  workers={w}: {dt:6.2f} s, {len(records) / dt:7.1f} records/s "
            f"(target < 60 s for 820: {'ok' if dt * 820 / len(records) < 60 else 'MISSED'}); "
            f"subgoal_acc {rep['subgoal_acc']:.4f}"
        )
    print(f"eval suite kitchen-v1: {len(tasks)} of {len(all_tasks)} tasks")
    for w in args.workers:
        t = time.perf_counter()
        rep = evaluate_suite(SuiteEvalConfig(), workers=w, tasks=tasks)
        dt = time.perf_counter() - t
        full = dt * len(all_tasks) / len(tasks)
        print(
            f"  workers={w}: {dt:6.2f} s, {len(tasks) / dt:5.2f} episodes/s, "
            f"140 tasks ≈ {full:5.0f} s (target < 600 s with 2 workers: "
            f"{'ok' if full < 600 else 'MISSED'}); SR {rep['sr']:.3f}"
        )


if __name__ == "__main__":
    main()
