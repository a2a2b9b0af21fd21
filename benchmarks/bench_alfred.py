"""ALFRED closed-loop benchmark: a record's room built per room type, one episode per room type,
and records per second through ``eval alfred`` with 1 and 2 workers.

Run ``python benchmarks/bench_alfred.py [--dataset FILE] [--records N] [--repeat N]``. Prints the
median room build (spec + pybullet bodies) and reset per room type, one offline Socratic episode
per room type, and the throughput of ``N`` records spread over the file, beside the targets
(build well under 1 s; all 820 valid_seen records in under 10 minutes with 2 workers, i.e.
≥ 1.37 records/s).
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from _timing import timed

from workbench.console import stdout_to_stderr
from workbench.evals.alfred_loop import evaluate_alfred, record_task, sample
from workbench.evals.suite import SuiteEvalConfig, run_task
from workbench.session.alfred_records import load_records
from workbench.sim import ROOMS, kind_of

DATA = Path(__file__).resolve().parents[2] / "shared" / "data" / "alfred" / "valid_seen.jsonl"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--dataset", default=str(DATA))
    ap.add_argument("--records", type=int, default=60, help="records for the throughput runs")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    records = load_records(args.dataset)
    print(f"{'room':<12} {'build':>9} {'reset':>9} {'episode':>9}  result")
    for room, scene in ROOMS.items():
        recs = [r for r in records if (r.model_extra or {}).get("room") == room]
        if not recs:
            continue
        task = record_task(recs[0])
        rooms = kind_of(scene).rooms
        assert rooms is not None and task.layout is not None

        def build(task=task, rooms=rooms):
            keeper = rooms()
            world = keeper.get(task.layout)
            world.reset(task.seed)
            keeper.close()

        with stdout_to_stderr():
            t_build, _ = timed(build, args.repeat)
            keeper = rooms()
            world = keeper.get(task.layout)
            t_reset, _ = timed(lambda world=world, task=task: world.reset(task.seed), 10)
            keeper.close()
            with tempfile.TemporaryDirectory() as tmp:
                cfg = SuiteEvalConfig(suite="bench", sessions_dir=tmp)
                t0 = time.perf_counter()
                row = run_task(task, cfg)
                t_ep = time.perf_counter() - t0
        result = f"{'succeeded' if row['success'] else 'failed'}, {row['steps']} steps"
        ms = [t * 1000 for t in (t_build, t_reset, t_ep)]
        print(f"{room:<12} " + " ".join(f"{m:7.1f}ms" for m in ms) + f"  {result}")
    picked = sample(records, args.records)
    for workers in (1, 2):
        with stdout_to_stderr():
            t0 = time.perf_counter()
            rep = evaluate_alfred(picked, SuiteEvalConfig(suite="bench"), workers=workers)
            wall = time.perf_counter() - t0
        rate = len(picked) / wall
        print(
            f"{len(picked)} records, {workers} worker(s): {wall:6.1f} s, {rate:5.2f} records/s "
            f"(820 in {820 / rate / 60:4.1f} min); SR {rep['sr']:.3f} GC {rep['gc']:.3f}"
        )
    print("targets: build < 1000 ms; 820 records < 10 min with 2 workers (>= 1.37 records/s)")


if __name__ == "__main__":
    main()
