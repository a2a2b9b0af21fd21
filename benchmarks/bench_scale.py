"""Evaluations at scale: ``eval alfred`` records/s and worker memory as runs grow, and the whole
of valid_seen.

Run ``python benchmarks/bench_scale.py [--episodes 20 100 300] [--workers 1 2] [--parts scale full]``.
``scale`` runs the first N records of an evenly spread sample (:func:`sample`) for each N and
worker count and prints records/s and the workers' resident memory (RSS): at the start, at the
end, and its growth per episode after the first 20 (the target is at most 0.1 MB per episode).
``full`` runs all 820 valid_seen records on 2 workers (target: under 5 minutes) and prints SR and
GC; ``--save DIR`` writes each run's report there (``alfred-N-wW.json``) to compare runs record by
record. Wall times depend on the load of the machine, which is printed with them.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import os
import time
from pathlib import Path
from typing import Any

from workbench.evals.alfred_loop import evaluate_alfred, sample
from workbench.evals.fewshot import default_alfred_dir
from workbench.evals.suite import SuiteEvalConfig
from workbench.session.alfred_records import load_records

WARM_UP = 20
"""Episodes after which memory is expected to stay flat."""


def rss_mb(pid: int) -> float:
    """Resident memory of process ``pid`` (MB), 0 when it has ended."""
    try:
        with open(f"/proc/{pid}/status", encoding="utf-8") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024
    except OSError:
        pass
    return 0.0


def cpu_s(pid: int) -> float:
    """CPU time (user and system, s) process ``pid`` has used, 0 when it has ended."""
    try:
        with open(f"/proc/{pid}/stat", encoding="utf-8") as f:
            fields = f.read().rpartition(")")[2].split()
    except OSError:
        return 0.0
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def worker_pids(workers: int) -> list[int]:
    """The processes running episodes: this one alone, or the pool's."""
    if workers <= 1:
        return [os.getpid()]
    return [c.pid for c in mp.active_children() if c.pid is not None]


def load() -> str:
    return " ".join(f"{x:.1f}" for x in os.getloadavg())


def run(records: list, workers: int) -> tuple[dict[str, Any], list[float], float, float]:
    """The report, the workers' summed RSS after each episode, the wall time and the CPU time
    the workers used (less noisy than the wall time on a shared machine)."""
    memory: list[float] = []
    cpu: dict[int, float] = {}
    start = cpu_s(os.getpid()) if workers <= 1 else 0.0

    def on_row(_row: dict[str, Any]) -> None:
        pids = worker_pids(workers)
        memory.append(sum(rss_mb(pid) for pid in pids))
        cpu.update({pid: cpu_s(pid) for pid in pids})

    t = time.perf_counter()
    report = evaluate_alfred(records, SuiteEvalConfig(suite="alfred"), workers, on_row=on_row)
    return report, memory, time.perf_counter() - t, sum(cpu.values()) - start


def growth(memory: list[float], workers: int) -> float | None:
    """MB per episode a worker runs, once every worker is past its first :data:`WARM_UP`: the
    summed RSS grows by ``workers * g`` while the run does ``workers`` episodes."""
    start = WARM_UP * max(1, workers)
    if len(memory) <= start + 1:
        return None
    return (memory[-1] - memory[start]) / (len(memory) - 1 - start)


def trace(memory: list[float]) -> str:
    """The summed RSS at a few points of the run, and the growth per episode over its second
    half: a one-off step (the sentence-embedding runtime loaded by the first record that needs
    it, a bigger room than any before) shows in the points and not in that slope."""
    points = sorted({k for k in (0, 19, 99, 199, 299, len(memory) - 1) if k < len(memory)})
    half = len(memory) // 2
    tail = (memory[-1] - memory[half]) / (len(memory) - 1 - half) if len(memory) > 3 else 0.0
    at = ", ".join(f"{memory[k]:.0f}@{k + 1}" for k in points)
    return f"RSS MB {at}; second half {tail:+.3f} MB/episode"


def save(report: dict[str, Any], directory: str | None, name: str) -> None:
    if directory:
        Path(directory).mkdir(parents=True, exist_ok=True)
        (Path(directory) / name).write_text(json.dumps(report, indent=1), encoding="utf-8")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--dataset", default=str(default_alfred_dir() / "valid_seen.jsonl"))
    ap.add_argument("--episodes", type=int, nargs="+", default=[20, 100, 300])
    ap.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--parts", nargs="+", choices=("scale", "full"), default=["scale", "full"])
    ap.add_argument("--save", metavar="DIR", help="write each run's report here")
    args = ap.parse_args()

    records = load_records(args.dataset)
    if "scale" in args.parts:
        print(f"eval alfred, offline, {args.dataset}")
        for n in args.episodes:
            for w in args.workers:
                before = load()
                report, memory, dt, cpu = run(sample(records, n), w)
                g = growth(memory, w)
                print(
                    f"  {n:4d} episodes, workers={w}: {dt:7.1f} s, {n / dt:5.2f} records/s, "
                    f"{cpu / n:.2f} CPU s/record; "
                    f"worker RSS {memory[0]:6.0f} -> {memory[-1]:6.0f} MB, "
                    + (
                        f"{g:+.3f} MB/episode after {WARM_UP} per worker "
                        f"({'ok' if g <= 0.1 else 'MISSED'}: target <= 0.1)"
                        if g is not None
                        else f"(growth needs more than {WARM_UP * w + 1} episodes)"
                    )
                    + f"; {trace(memory)}"
                    + f"; SR {report['sr']:.3f} GC {report['gc']:.3f}; load {before} -> {load()}"
                )
                save(report, args.save, f"alfred-{n}-w{w}.json")
    if "full" in args.parts:
        before = load()
        report, memory, dt, cpu = run(records, 2)
        print(
            f"  all {len(records)} records, workers=2: {dt:6.1f} s, {cpu / len(records):.2f} CPU s/record "
            f"({'ok' if dt < 300 else 'MISSED'}: target < 300 s), {len(records) / dt:.2f} records/s; "
            f"SR {report['sr']:.4f} GC {report['gc']:.4f}; {trace(memory)}; "
            f"load {before} -> {load()}"
        )
        save(report, args.save, f"alfred-{len(records)}-w2.json")


if __name__ == "__main__":
    main()
