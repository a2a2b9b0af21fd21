"""Runs that last: run folders, --resume after a kill, ``workbench runs``, ``eval compare`` and
the failure categories."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from cli_support import wb as run_cli

from workbench.session.categories import CATEGORIES, category, category_counts
from workbench.session.compare import compare_runs, mcnemar_exact
from workbench.session.runs import RunFolder, list_runs

ROOT = Path(__file__).resolve().parents[1]


def wb(*args: str, cwd: Path, timeout: float = 600) -> subprocess.CompletedProcess[str]:
    return run_cli(
        *args,
        cwd=cwd,
        timeout=timeout,
        python_path=ROOT,
        env={"WORKBENCH_RUNS_DIR": str(cwd / "runs")},
    )


def lines(path: Path) -> list[dict]:
    return [json.loads(x) for x in (path / "episodes.jsonl").read_text().splitlines()]


def test_a_run_killed_part_way_keeps_its_episodes_and_resume_finishes_it(tmp_path: Path) -> None:
    run = tmp_path / "r"
    proc = subprocess.Popen(
        [sys.executable, "-m", "workbench.cli", "eval", "suite", "--limit", "6", "--run", str(run)],
        cwd=tmp_path,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
    )
    try:
        end = time.monotonic() + 300
        while time.monotonic() < end:
            f = run / "episodes.jsonl"
            if f.is_file() and len(f.read_text().splitlines()) >= 2:
                break
            time.sleep(0.05)
        proc.send_signal(signal.SIGKILL)
        proc.wait(30)
    finally:
        if proc.poll() is None:
            proc.kill()
    kept = lines(run)
    assert 2 <= len(kept) < 6
    meta = RunFolder.open(run).meta()
    assert meta["state"] == "interrupted" and len(meta["task_ids"]) == 6
    assert meta["variant"] == "socratic" and meta["prompts"] and meta["version"]
    assert all(r["session"].startswith(str(run / "sessions")) for r in kept)

    again = wb("eval", "suite", "--resume", str(run), "--json", cwd=tmp_path)
    assert again.returncode == 0, again.stderr[-2000:]
    rows = lines(run)
    assert [r["id"] for r in rows[: len(kept)]] == [r["id"] for r in kept]
    assert sorted(r["id"] for r in rows) == sorted(meta["task_ids"])  # none ran twice
    assert json.loads(again.stdout)["n"] == 6
    finished = RunFolder.open(run).meta()
    assert finished["state"] == "finished" and finished["n"] == 6
    assert (run / "report.json").is_file() and (run / "report.md").is_file()

    # Resuming a finished run runs nothing; a folder in use is refused for a new run.
    assert wb("eval", "suite", "--resume", str(run), cwd=tmp_path).returncode == 0
    assert len(lines(run)) == 6
    busy = wb("eval", "suite", "--limit", "1", "--run", str(run), cwd=tmp_path)
    assert busy.returncode == 2 and "not empty" in busy.stderr and "--resume" in busy.stderr


def test_runs_lists_every_run_and_a_default_folder_is_made(tmp_path: Path) -> None:
    first = wb("eval", "suite", "--limit", "2", "--json", cwd=tmp_path)
    assert first.returncode == 0, first.stderr[-2000:]
    (tmp_path / "runs" / "not-a-run").mkdir()
    listed = wb("runs", "--json", cwd=tmp_path)
    runs = json.loads(listed.stdout)
    assert len(runs) == 1 and runs[0]["state"] == "finished" and runs[0]["n"] == 2
    assert runs[0]["sr"] == 1.0 and "kitchen-v1" in runs[0]["what"]
    table = wb("runs", cwd=tmp_path).stdout
    assert runs[0]["id"] in table and "finished" in table
    assert list_runs(tmp_path / "nowhere") == []


def _fake_run(path: Path, successes: list[bool], variant: str) -> None:
    run = RunFolder.create(path, {"kind": "suite", "variant": variant, "task_ids": []})
    for i, ok in enumerate(successes):
        run.append(
            {
                "id": f"t{i}",
                "success": ok,
                "gc_satisfied": 1 if ok else 0,
                "gc_total": 1,
                "stop_reason": "plan completed",
                "plan": [["Pickup", "Apple", None]],
                "goal": {"task_type": "Pick", "object_target": "Apple", "parent_target": "Fridge"},
                "goal_conditions": [["an Apple is in a Fridge", ok]],
            }
        )


def test_compare_pairs_records_and_gives_a_hand_checked_mcnemar_p(tmp_path: Path) -> None:
    a = [i < 6 for i in range(12)]  # records 0-5 succeed
    b = [2 <= i < 10 for i in range(12)]  # 2-9 succeed: 6-9 gained, 0-1 lost
    _fake_run(tmp_path / "a", a, "static")
    _fake_run(tmp_path / "b", b, "socratic")
    (tmp_path / "a" / "episodes.jsonl").open("a").write(
        '{"id": "torn',
    )  # a killed writer
    out = wb("eval", "compare", str(tmp_path / "a"), str(tmp_path / "b"), "--json", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    c = json.loads(out.stdout)
    assert c["n"] == 12 and c["sr_a"] == 0.5 and c["sr_b"] == round(8 / 12, 4)
    assert c["delta_sr"] == round(8 / 12 - 0.5, 4)
    assert c["gained"] == ["t6", "t7", "t8", "t9"] and c["lost"] == ["t0", "t1"]
    # Exact: 6 discordant pairs, the smaller side 2: p = 2 * (C(6,0)+C(6,1)+C(6,2)) / 2^6.
    assert c["mcnemar_p"] == pytest.approx(2 * (1 + 6 + 15) / 64)
    lo, hi = c["ci95"]
    assert lo <= c["delta_sr"] <= hi and lo < 0 < hi  # 4 vs 2 flips: not significant
    assert c["categories"] == {"wrong receptacle": {"a": 6, "b": 4}}
    text = wb("eval", "compare", str(tmp_path / "a"), str(tmp_path / "b"), cwd=tmp_path).stdout
    assert "McNemar" in text and "t6" in text
    assert mcnemar_exact(0, 0) == 1.0 and mcnemar_exact(0, 6) == pytest.approx(2 / 64)
    assert compare_runs(tmp_path / "b", tmp_path / "b")["mcnemar_p"] == 1.0
    none = wb("eval", "compare", str(tmp_path / "a"), str(tmp_path / "nowhere"), cwd=tmp_path)
    assert none.returncode == 2 and "nowhere" in none.stderr and "Traceback" not in none.stderr


@pytest.mark.parametrize(
    ("row", "expected"),
    [
        ({"success": True}, None),
        ({"stop_reason": "declined: the room has no Safe"}, "declined"),
        (
            {"stop_reason": "stopped: endpoint unreachable", "plan": [["Pickup", "Apple", None]]},
            "execution error",
        ),
        (
            {
                "stop_reason": "plan completed",
                "plan": [["Pickup", "Vase", None], ["Put", "Vase", "Shelf"]],
                "goal": {"task_type": "Pick", "object_target": "Statue", "parent_target": "Shelf"},
            },
            "wrong object",
        ),
        (
            {
                "stop_reason": "plan completed",
                "plan": [["Pickup", "AppleSliced", None], ["Put", "AppleSliced", "Plate"]],
                "goal": {"task_type": "Pick", "object_target": "Apple", "parent_target": "Fridge"},
            },
            "wrong receptacle",
        ),
        (
            {
                "stop_reason": "re-plan limit reached (8)",
                "plan": [["Pickup", "Mug", None], ["Put", "Mug", "Sink"]],
                "goal": {"task_type": "Pick", "object_target": "Mug", "parent_target": "Sink"},
            },
            "re-plan limit",
        ),
        (
            {
                "stop_reason": "too many failed steps (6)",
                "plan": [["Pickup", "Mug", None], ["Put", "Mug", "Sink"]],
                "goal": {"task_type": "Pick", "object_target": "Mug", "parent_target": "Sink"},
            },
            "step failed, not recovered",
        ),
        (
            {
                "stop_reason": "plan completed",
                "plan": [["Pickup", "Mug", None], ["Put", "Mug", "CounterTop"]],
                "goal": {
                    "task_type": "Heat",
                    "object_target": "Mug",
                    "parent_target": "CounterTop",
                },
                "goal_conditions": [
                    ["a Mug is in a CounterTop", True],
                    ["a Mug has been heated", False],
                ],
            },
            "state change missing",
        ),
        (
            {
                "stop_reason": "plan completed",
                "plan": [["Pickup", "Pen", None], ["Put", "Pen", "Desk"]],
                "goal": {"task_type": "Pick Two", "object_target": "Pen", "parent_target": "Desk"},
                "goal_conditions": [
                    ["a Pen is in a Desk", True],
                    ["two Pen are in the same Desk", False],
                ],
            },
            "second object missing",
        ),
        (
            {
                "stop_reason": "plan completed",
                "plan": [["Pickup", "Pen", None], ["Put", "Pen", "Desk"]],
                "goal": {"task_type": "Pick", "object_target": "Pen", "parent_target": "Desk"},
                "goal_conditions": [["a Pen is in a Desk", False]],
            },
            "goal not met",
        ),
    ],
)
def test_each_failure_has_one_category(row: dict, expected: str | None) -> None:
    assert category(row) == expected


def test_category_counts_follow_the_table() -> None:
    rows = [{"stop_reason": "declined: x"}, {"success": True}, {"stop_reason": "stopped: y"}]
    assert category_counts(rows) == {"declined": 1, "execution error": 1}
    assert [name for name, _ in CATEGORIES][-1] == "goal not met"
