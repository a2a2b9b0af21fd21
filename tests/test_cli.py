"""The command line as a person uses it: exit codes, one-line errors, JSON on stdout."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

CHILLED = "Put a chilled apple slice on the dining table"


def wb(*args: str, timeout: float = 120) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k not in ("WORKBENCH_API_KEY", "OPENAI_API_KEY")}
    return subprocess.run(
        [sys.executable, "-m", "workbench.cli", *args],
        capture_output=True,
        text=True,
        timeout=timeout,
        env=env,
    )


def test_run_json_succeeds(tmp_path) -> None:
    p = wb(
        "run",
        "--scene",
        "kitchen-v1",
        "--instruction",
        CHILLED,
        "--json",
        "--out",
        str(tmp_path / "s"),
    )
    assert p.returncode == 0, p.stderr[-2000:]
    out = json.loads(p.stdout)
    for key in ("success", "plan", "steps", "replans", "llm_calls", "session_dir", "final_state"):
        assert key in out
    assert out["success"] is True
    assert {"action", "object", "receptacle"} == set(out["plan"][0])
    assert {"id", "type", "parent", "open", "on", "sliced", "hot", "cold", "clean", "held"} <= set(
        out["final_state"][0]
    )
    assert (tmp_path / "s" / "events.jsonl").is_file()
    assert "Traceback" not in p.stderr


@pytest.mark.parametrize(
    "args, message",
    [
        (["run", "--instruction", "   "], "instruction is empty"),
        (["run", "--instruction", "!!! ???"], "no words"),
        (["run", "--scene", "moon-v1", "--instruction", CHILLED], "unknown scene"),
        (["run", "--instruction", CHILLED, "--inject", "meteor_strike"], "unknown failure"),
        (["run", "--instruction", CHILLED, "--inject", "door_closed@zero"], "bad failure spec"),
        (["run", "--instruction", CHILLED, "--variant", "magic"], "unknown planner variant"),
        (["run", "--task", "nope-99"], "unknown task"),
        (["run", "--instruction", CHILLED, "--backend", "openai"], "openai needs"),
    ],
)
def test_bad_input_exits_2_with_one_line(args, message) -> None:
    p = wb(*args)
    assert p.returncode == 2, (p.returncode, p.stderr)
    err = p.stderr.strip().splitlines()
    assert err and message in err[-1]
    assert "Traceback" not in p.stderr


def test_unreachable_goal_exits_1(tmp_path) -> None:
    p = wb(
        "run",
        "--instruction",
        "Put the laptop on the dining table",
        "--json",
        "--out",
        str(tmp_path / "s"),
    )
    assert p.returncode == 1, p.stderr[-1500:]
    out = json.loads(p.stdout)
    assert out["success"] is False
    assert out["stop_reason"].endswith(
        "the planner made no plan: There is no laptop in this scene."
    )
    assert (tmp_path / "s" / "transcript.md").is_file()


def test_scenes_and_prompts() -> None:
    p = wb("scenes", "--json")
    assert p.returncode == 0, p.stderr
    scenes = json.loads(p.stdout)
    kitchen = next(s for s in scenes if s["id"] == "kitchen-v1")
    assert kitchen["objects"]["Apple"] >= 2
    assert {"livingroom-v1", "bedroom-v1", "bathroom-v1", "tabletop-ur5e-v1"} <= {
        s["id"] for s in scenes
    }
    p = wb("prompts", "--json")
    assert p.returncode == 0
    names = {t["name"] for t in json.loads(p.stdout)["templates"]}
    assert {"std", "tp", "validity", "feedback", "replan"} <= names


def test_run_task_from_suite(tmp_path) -> None:
    p = wb("run", "--task", "cool-01", "--json", "--out", str(tmp_path / "s"))
    assert p.returncode == 0, p.stderr[-1500:]
    out = json.loads(p.stdout)
    assert (
        out["task_id"] == "cool-01"
        and out["goal_conditions"]["satisfied"] == out["goal_conditions"]["total"]
    )
