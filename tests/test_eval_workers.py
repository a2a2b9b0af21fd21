"""Worker processes of a local evaluation: a worker that dies costs its episode, not the run."""

from __future__ import annotations

import multiprocessing as mp
import os
import signal

import pytest

from workbench.core.errors import ConfigError
from workbench.evals.pool import Lost, choose, exit_reason, run_pool


def _square_or_die(x: int) -> int:
    if x == 3:
        os.kill(os.getpid(), signal.SIGKILL)
    if x == 5:
        os._exit(7)
    return x * x


def _raise_on_two(x: int) -> int:
    if x == 2:
        raise ConfigError("two is not allowed")
    return x


def _children() -> set[int | None]:
    return {c.pid for c in mp.active_children()}


def test_a_dead_process_loses_its_item_and_the_others_run() -> None:
    before = _children()
    out = dict(run_pool(_square_or_die, list(range(8)), 2))
    assert sorted(out) == list(range(8))
    assert out[3] == Lost("was killed by SIGKILL (out of memory, or killed)")
    assert out[5] == Lost("exited with code 7")
    assert {k: v for k, v in out.items() if k not in (3, 5)} == {
        k: k * k for k in range(8) if k not in (3, 5)
    }
    assert _children() <= before, "every process ended with the run"


def test_an_error_raised_by_the_function_stops_the_run_and_its_processes() -> None:
    before = _children()
    with pytest.raises(ConfigError, match="two is not allowed"):
        list(run_pool(_raise_on_two, list(range(6)), 2))
    assert _children() <= before


def test_no_item_starts_once_stopped() -> None:
    seen: list[int] = []
    for index, _ in run_pool(_square_or_die, [0, 1, 2, 4, 6, 7], 1, stopped=lambda: bool(seen)):
        seen.append(index)
    assert seen == [0, 1], "item 1 started as item 0 ended, before the stop; none after"


def _pid(_x: object) -> int:
    return os.getpid()


def _first(x: tuple[str, int]) -> str:
    return x[0]


def test_a_process_keeps_to_its_group_while_it_has_items_of_it() -> None:
    pending = ["a", "b", "a", None, "c", "b"]
    assert choose(pending, "b", {"a"}) == 1, "its own group first"
    assert choose(pending, None, {"a"}) == 1, "else a group nobody is on"
    assert choose(pending, None, {"a", "b"}) == 3, "an item of no group is anybody's"
    assert choose(["a", "a"], None, {"a"}) == 0, "else help with another's group"
    # one process: every item runs, in order
    items = [("a", 0), ("b", 0), ("a", 1), ("b", 1)]
    ran = [i for i, _ in run_pool(_pid, items, 1, group=_first)]
    assert ran == [0, 2, 1, 3], "a group's items run together"


def test_exit_reasons() -> None:
    assert exit_reason(-int(signal.SIGSEGV)) == "was killed by SIGSEGV"
    assert exit_reason(1) == "exited with code 1"


def test_a_worker_killed_mid_run_costs_one_episode() -> None:
    """Real kitchen episodes on two workers; one worker is killed while it runs an episode."""
    from workbench.evals.suite import SuiteEvalConfig, run_local
    from workbench.evals.suites import suite_tasks

    tasks = suite_tasks("kitchen-v1")[::35]
    killed: list[int] = []
    before = {c.pid for c in mp.active_children()}

    def on_row(row: dict) -> None:
        if not killed:  # both workers are under way: the next episode started before this row
            victim = next(c for c in mp.active_children() if c.pid not in before)
            assert victim.pid is not None
            os.kill(victim.pid, signal.SIGKILL)
            killed.append(victim.pid)

    rows = run_local(tasks, SuiteEvalConfig(), workers=2, on_row=on_row)
    assert [r["id"] for r in rows] == [t.id for t in tasks], "every episode has its row"
    lost = [r for r in rows if "worker process" in r["stop_reason"]]
    assert len(lost) == 1, [r["stop_reason"] for r in rows]
    assert lost[0]["category"] == "execution error"
    assert "SIGKILL" in lost[0]["stop_reason"] and lost[0]["id"] in lost[0]["stop_reason"]
    assert all(r["steps"] > 0 for r in rows if r is not lost[0]), "the others ran"
    assert {c.pid for c in mp.active_children()} <= before, "the workers ended with the run"
