"""A worker's memory over many episodes: flat once warmed up, floor-plan rooms rebuilt included."""

from __future__ import annotations

import gc
import os

import pytest

from workbench.core.tasks import Task
from workbench.evals.alfred_loop import alfred_tasks
from workbench.evals.fewshot import default_alfred_dir
from workbench.evals.suite import SuiteEvalConfig, run_task
from workbench.session.alfred_records import load_records

VALID = default_alfred_dir() / "valid_seen.jsonl"
EPISODES = 60
WARM_UP = 20


def _rss_mb() -> float:
    with open(f"/proc/{os.getpid()}/status", encoding="utf-8") as f:
        return next(int(line.split()[1]) / 1024 for line in f if line.startswith("VmRSS:"))


def _cheap_rebuilding_tasks() -> list[Task]:
    """Pick records of the smallest bathrooms, taken in turn from each floor plan, so that every
    episode builds its room afresh (a worker keeps one world per room type)."""
    records = [r for r in load_records(VALID) if r.task_type == "Pick" and r.room == "bathroom"]
    by_plan: dict[str, list[Task]] = {}
    for t in alfred_tasks(records):
        if isinstance(t, Task) and t.layout is not None:
            by_plan.setdefault(t.layout["floor_plan"], []).append(t)
    plans = sorted(by_plan, key=lambda fp: len(by_plan[fp][0].layout["object_poses"]))[:6]
    tasks = [by_plan[fp][k % len(by_plan[fp])] for k in range(EPISODES) for fp in plans]
    return tasks[:EPISODES]


@pytest.mark.skipif(not VALID.is_file(), reason=f"the shared ALFRED data is not at {VALID}")
@pytest.mark.skipif(not os.path.exists("/proc/self/status"), reason="reads RSS from /proc")
def test_worker_memory_is_flat_over_sixty_episodes_in_rebuilt_rooms() -> None:
    tasks = _cheap_rebuilding_tasks()
    assert len({t.layout["floor_plan"] for t in tasks[:6]}) == 6, "each episode a new room"
    cfg = SuiteEvalConfig(suite="alfred")
    memory = []
    for t in tasks:
        row = run_task(t, cfg)
        assert not row["stop_reason"].startswith("declined"), row["stop_reason"]
        gc.collect()
        memory.append(_rss_mb())
    per_episode = (memory[-1] - memory[WARM_UP - 1]) / (EPISODES - WARM_UP)
    # 1.5 MB an episode when every room's mesh lists stayed in memory; 0.1 is the target,
    # measured by benchmarks/bench_scale.py; this bound is loose so the allocator cannot flake it.
    assert per_episode < 0.5, f"{per_episode:.2f} MB per episode: {memory[::10]}"
