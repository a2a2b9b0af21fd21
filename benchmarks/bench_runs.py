"""What a run folder costs: appending one episode's row to ``episodes.jsonl`` (written and
fsynced before the next episode is counted), reading a whole run back, and listing runs.

The row is a real one: an ALFRED episode of valid_seen run closed loop here, so its size (plan,
goal conditions, final state) is what an evaluation writes. The overhead is put beside the time
that episode took (its room built, the model warm).

Run: ``python benchmarks/bench_runs.py [--rows 820] [--json]``.
"""

from __future__ import annotations

import argparse
import json
import statistics
import tempfile
import time
from pathlib import Path

from workbench.evals.alfred_loop import alfred_tasks, sample
from workbench.evals.suite import SuiteEvalConfig, run_task
from workbench.session.alfred_records import load_records
from workbench.session.runs import RunFolder, list_runs

DATA = Path(__file__).resolve().parents[2] / "shared" / "data" / "alfred" / "valid_seen.jsonl"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rows", type=int, default=820, help="rows to append (valid_seen has 820)")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()

    first, task = alfred_tasks(sample(load_records(DATA), 2))
    with tempfile.TemporaryDirectory() as tmp:
        cfg = SuiteEvalConfig(sessions_dir=str(Path(tmp) / "sessions"))
        run_task(first, cfg)  # builds the model and the first room
        t0 = time.perf_counter()
        row = run_task(task, cfg)
        episode_s = time.perf_counter() - t0
        size = len(json.dumps(row))
        run = RunFolder.create(Path(tmp) / "run", {"kind": "alfred", "task_ids": []})
        times = []
        for i in range(args.rows):
            r = {**row, "id": f"{row['id']}-{i}"}
            t = time.perf_counter()
            run.append(r)
            times.append(time.perf_counter() - t)
        t = time.perf_counter()
        rows = run.rows()
        read_s = time.perf_counter() - t
        for i in range(20):
            RunFolder.create(Path(tmp) / "runs" / f"r{i:02d}", {"kind": "alfred", "task_ids": []})
        t = time.perf_counter()
        listed = list_runs(Path(tmp) / "runs")
        list_s = time.perf_counter() - t
    median = statistics.median(times)
    out = {
        "row_bytes": size,
        "append_ms": {
            "median": round(1000 * median, 3),
            "p95": round(1000 * statistics.quantiles(times, n=20)[-1], 3),
            "max": round(1000 * max(times), 3),
        },
        "episode_s": round(episode_s, 3),
        "overhead_pct_of_an_episode": round(100 * median / episode_s, 3),
        "read_ms": {"rows": len(rows), "all": round(1000 * read_s, 1)},
        "list_ms": {"runs": len(listed), "all": round(1000 * list_s, 1)},
    }
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        a = out["append_ms"]
        print(
            f"append one row ({size} bytes, fsynced): median {a['median']} ms, p95 {a['p95']} ms, "
            f"max {a['max']} ms — {out['overhead_pct_of_an_episode']}% of an episode "
            f"({out['episode_s']} s)"
        )
        print(f"read {len(rows)} rows back: {out['read_ms']['all']} ms")
        print(f"list {len(listed)} runs: {out['list_ms']['all']} ms")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
