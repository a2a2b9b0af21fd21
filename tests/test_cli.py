"""The command line as a person uses it: exit codes, one-line errors, JSON on stdout."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from cli_support import wb as run_cli

CHILLED = "Put a chilled apple slice on the dining table"


def wb(*args: str, timeout: float = 120, cwd: Path | None = None) -> subprocess.CompletedProcess:
    return run_cli(*args, timeout=timeout, cwd=cwd, keep_sessions_dir=False)


def test_run_json_succeeds(tmp_path) -> None:
    (tmp_path / "s").mkdir()  # an empty folder takes a session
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

    # A folder holding a session gets no second episode appended to it.
    events = (tmp_path / "s" / "events.jsonl").read_bytes()
    p = wb("run", "--instruction", CHILLED, "--out", str(tmp_path / "s"))
    assert p.returncode == 2, (p.returncode, p.stderr)
    assert p.stderr.strip().splitlines() == [
        f"error: {tmp_path / 's'} is not empty (it holds a session); "
        "give a new or empty folder for the session"
    ]
    assert (tmp_path / "s" / "events.jsonl").read_bytes() == events
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "notes.txt").write_text("mine")
    p = wb("run", "--instruction", CHILLED, "--out", str(tmp_path / "other"))
    assert p.returncode == 2 and "is not empty (it holds notes.txt)" in p.stderr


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


def test_run_goal_judges_by_the_persons_goal_and_bad_goals_are_one_line(tmp_path) -> None:
    p = wb(
        "run",
        "--scene",
        "bedroom-v1",
        "--instruction",
        "Put something to write with in the drawer.",
        "--goal",
        "pen in drawer",
        "--json",
        "--out",
        str(tmp_path / "s"),
    )
    assert p.returncode == 0, p.stderr[-2000:]
    out = json.loads(p.stdout)
    assert (out["success"], out["goal_source"]) == (True, "user")
    assert out["goal"]["conditions"] == [{"object": "Pen", "parent": "Drawer"}]
    assert "Q1: What is 'something to write with'?" in p.stderr
    for bad, says in (
        ("Pen in", "bad goal condition 'Pen in'"),
        ("Plunger in Drawer", "this scene has no Plunger"),
    ):
        p = wb("run", "--scene", "bedroom-v1", "--instruction", "Tidy up", "--goal", bad)
        assert p.returncode == 2, (bad, p.stderr)
        lines = p.stderr.strip().splitlines()
        assert len(lines) == 1 and says in lines[0], p.stderr
        assert "Traceback" not in p.stderr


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


def test_sessions_go_to_the_current_directory(tmp_path: Path) -> None:
    p = wb("run", "--instruction", CHILLED, "--json", "--quiet", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    session = Path(json.loads(p.stdout)["session_dir"])
    assert session.parent == tmp_path / "sessions"
    assert (session / "events.jsonl").is_file()


def test_run_in_a_scene_file_of_ones_own(tmp_path: Path) -> None:
    from workbench.sim import scenes_dir

    data = yaml.safe_load((scenes_dir() / "kitchen-v1.yaml").read_text(encoding="utf-8"))
    room = tmp_path / "room.yaml"
    room.write_text(yaml.safe_dump({**data, "id": "my-kitchen-v1"}), encoding="utf-8")
    p = wb(
        "run",
        "--scene",
        str(room),
        "--instruction",
        CHILLED,
        "--json",
        "--out",
        str(tmp_path / "s"),
    )
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)["success"] is True
    started = json.loads((tmp_path / "s" / "events.jsonl").read_text().splitlines()[0])
    assert started["config"]["scene"] == "my-kitchen-v1"
    assert started["config"]["scene_file"] == str(room.resolve())
    p = wb("replay", str(tmp_path / "s"), "--json")
    assert p.returncode == 0, p.stderr

    del data["rules"]
    room.write_text(yaml.safe_dump({**data, "id": "my-kitchen-v1"}), encoding="utf-8")
    p = wb("run", "--scene", str(room), "--instruction", CHILLED)
    assert p.returncode == 2, p.stderr
    last = p.stderr.strip().splitlines()[-1]
    assert last.startswith(f"error: {room}: field 'rules'"), last
    assert "Traceback" not in p.stderr


def test_prompts_copy_to_makes_an_editable_copy(tmp_path: Path) -> None:
    p = wb("prompts", "--copy-to", str(tmp_path / "mine"))
    assert p.returncode == 0, p.stderr
    p = wb("prompts", "--prompts-dir", str(tmp_path / "mine"), "--json")
    assert p.returncode == 0, p.stderr
    assert {"std", "tp", "validity"} <= {t["name"] for t in json.loads(p.stdout)["templates"]}
    p = wb("prompts", "--copy-to", str(tmp_path / "mine"))
    assert p.returncode == 2 and "already holds" in p.stderr.strip().splitlines()[-1]


def test_run_task_from_suite(tmp_path) -> None:
    p = wb("run", "--task", "cool-01", "--json", "--out", str(tmp_path / "s"))
    assert p.returncode == 0, p.stderr[-1500:]
    out = json.loads(p.stdout)
    assert (
        out["task_id"] == "cool-01"
        and out["goal_conditions"]["satisfied"] == out["goal_conditions"]["total"]
    )


ALFRED_FILE = os.path.join(
    os.path.dirname(__file__), "..", "..", "shared", "data", "alfred", "valid_seen.jsonl"
)
needs_alfred = pytest.mark.skipif(not os.path.isfile(ALFRED_FILE), reason="no shared ALFRED data")


@needs_alfred
def test_run_an_alfred_record_in_its_room(tmp_path) -> None:
    p = wb("run", "--alfred", ALFRED_FILE, "--record", "3", "--json", "--out", str(tmp_path / "s"))
    assert p.returncode == 0, p.stderr[-2000:]
    out = json.loads(p.stdout)
    assert out["alfred"]["room"] == "living_room" and out["alfred"]["task_type"] == "Pick"
    assert out["goal_conditions"]["satisfied"] == out["goal_conditions"]["total"] == 1
    assert any(o["type"] == "Vase" and o["parent"] == "CoffeeTable" for o in out["final_state"])
    # without --json the conditions are listed on stderr
    p = wb("run", "--alfred", ALFRED_FILE, "--record", "3", "--quiet", "--out", str(tmp_path / "t"))
    assert "met: a Vase is in a CoffeeTable" in p.stderr


@needs_alfred
@pytest.mark.parametrize(
    "args, message",
    [
        (["--record", "99999"], "out of range"),
        (["--record", "valid_seen/none#0"], "no record"),
        ([], "--alfred needs --record"),
        (["--record", "1", "--task", "cool-01"], "not both"),
    ],
)
def test_bad_alfred_input_exits_2_with_one_line(args, message) -> None:
    p = wb("run", "--alfred", ALFRED_FILE, *args)
    assert p.returncode == 2, (p.returncode, p.stderr)
    assert message in p.stderr.strip().splitlines()[-1]
    assert "Traceback" not in p.stderr


def test_alfred_file_that_is_not_there_or_broken(tmp_path) -> None:
    p = wb("run", "--alfred", str(tmp_path / "none.jsonl"), "--record", "0")
    assert p.returncode == 2 and "dataset not found" in p.stderr
    bad = tmp_path / "bad.jsonl"
    bad.write_text('{"id": "x"}\n')
    p = wb("eval", "alfred", "--dataset", str(bad), "--json")
    assert p.returncode == 2 and "line 1 is not an ALFRED record" in p.stderr
    assert "Traceback" not in p.stderr
    norooms = tmp_path / "noroom.jsonl"
    norooms.write_text('{"id": "a#0", "task_type": "Pick", "instruction": "Put a mug away"}\n')
    p = wb("run", "--alfred", str(norooms), "--record", "0")
    assert p.returncode == 2 and "no room type" in p.stderr


@needs_alfred
def test_eval_alfred_json_has_rooms_and_task_types(tmp_path) -> None:
    p = wb(
        "eval",
        "alfred",
        "--dataset",
        ALFRED_FILE,
        "--sample",
        "8",
        "--workers",
        "2",
        "--json",
        "--report",
        str(tmp_path / "r"),
        timeout=600,
    )
    assert p.returncode == 0, p.stderr[-2000:]
    out = json.loads(p.stdout)
    assert out["n"] == 8 and out["kind"] == "alfred"
    assert 0.0 <= out["gc"] <= 1.0 and 0.0 <= out["sr"] <= 1.0
    assert set(out["by_room"]) <= {"kitchen", "living_room", "bedroom", "bathroom"}
    assert sum(b["n"] for b in out["by_room"].values()) == 8
    assert sum(b["n"] for b in out["by_task_type"].values()) == 8
    for block in (*out["by_room"].values(), *out["by_task_type"].values()):
        assert {"n", "sr", "gc"} <= set(block)
    report = json.loads((tmp_path / "r" / "report.json").read_text())
    ep = report["episodes"][0]
    for key in (
        "id",
        "instruction",
        "room",
        "plan",
        "steps",
        "replans",
        "success",
        "gc_satisfied",
        "gc_total",
        "goal_conditions",
        "final_state",
    ):
        assert key in ep
    md = (tmp_path / "r" / "report.md").read_text()
    assert "Socratic Planner" in md and "18.78" in md and "| Room |" in md
    assert (tmp_path / "r" / "by_task_type.png").stat().st_size > 10_000


def _stderr_lines(p: subprocess.CompletedProcess) -> list[str]:
    return [line for line in p.stderr.splitlines() if line.strip()]


def test_a_rejected_key_an_unreachable_endpoint_and_an_unknown_scene_say_one_line(
    tmp_path,
) -> None:
    from openai_server import reply_json, serve

    with serve() as server:
        server.then(*[reply_json(401, {"error": {"message": "bad key"}})] * 4)
        p = subprocess.run(
            [
                sys.executable,
                "-m",
                "workbench.cli",
                "run",
                "--instruction",
                CHILLED,
                "--backend",
                "openai",
                "--base-url",
                server.url,
                "--model",
                "m",
                "--out",
                str(tmp_path / "a"),
            ],
            capture_output=True,
            text=True,
            timeout=120,
            env={**os.environ, "OPENAI_API_KEY": "sk-wrong"},
        )
    lines = _stderr_lines(p)
    assert p.returncode == 2 and len(lines) == 1, p.stderr
    assert "API key rejected" in lines[0] and "sk-wrong" not in p.stderr
    assert (tmp_path / "a" / "events.jsonl").is_file()  # the session log is intact

    p = subprocess.run(
        [
            sys.executable,
            "-m",
            "workbench.cli",
            "run",
            "--instruction",
            CHILLED,
            "--backend",
            "openai",
            "--base-url",
            "http://127.0.0.1:9/v1",
            "--model",
            "m",
            "--out",
            str(tmp_path / "b"),
        ],
        capture_output=True,
        text=True,
        timeout=300,
        env={**os.environ, "OPENAI_API_KEY": "sk-x"},
    )
    lines = _stderr_lines(p)
    assert p.returncode == 1 and len(lines) == 1, p.stderr
    assert "unreachable" in lines[0]

    p = wb("run", "--scene", "moon-v1", "--instruction", CHILLED)
    lines = _stderr_lines(p)
    assert p.returncode == 2 and len(lines) == 1 and "unknown scene" in lines[0], p.stderr
    assert "pybullet" not in p.stderr


def test_no_pybullet_banner_and_scene_specific_failure_kinds() -> None:
    p = wb("run", "--instruction", CHILLED, "--inject", "lid_closed")
    assert p.returncode == 2 and "pybullet" not in p.stderr + p.stdout
    assert "does not apply to scene 'kitchen-v1'" in p.stderr
    assert "lid_closed" not in p.stderr.split("it has:")[-1]
    p = wb("run", "--instruction", CHILLED, "--seed", "-5")
    assert p.returncode == 2 and _stderr_lines(p) == [
        "error: bad seed -5: a seed is a whole number from 0"
    ]


def test_progress_bar_draws_on_a_terminal_only(monkeypatch) -> None:
    import io

    from workbench.console import ProgressBar

    class Terminal(io.StringIO):
        def isatty(self) -> bool:
            return True

    for stream, drawn in ((Terminal(), True), (io.StringIO(), False)):
        monkeypatch.setattr(sys, "stderr", stream)
        bar = ProgressBar("suite")
        for i in range(1, 4):
            bar(i, 3)
        out = stream.getvalue()
        assert ("3/3" in out and "suite" in out) is drawn, out


@needs_alfred
def test_a_broken_record_between_good_ones_is_one_declined_row(tmp_path) -> None:
    lines = Path(ALFRED_FILE).read_text(encoding="utf-8").splitlines()
    good = [json.loads(lines[i]) for i in (3, 225)]
    no_room = dict(good[0], id="broken/no-room#0", room="garage")
    crowded = dict(
        good[0],
        id="broken/crowded#0",
        scene="FloorPlanNone",
        sources=[["Pillow", "ArmChair"]] * 40,
        object_poses=[{"type": "Pillow", "name": "Pillow_x", "position": {}}],
    )
    data = tmp_path / "mixed.jsonl"
    data.write_text(
        "\n".join(json.dumps(r) for r in (good[0], no_room, crowded, good[1])) + "\n",
        encoding="utf-8",
    )
    p = wb("eval", "alfred", "--dataset", str(data), "--json", "--report", str(tmp_path / "r"))
    assert p.returncode == 0, p.stderr[-2000:]
    out = json.loads(p.stdout)
    assert out["n"] == 4 and out["declined"] == 2
    rows = json.loads((tmp_path / "r" / "report.json").read_text())["episodes"]
    assert [r["id"] for r in rows] == [good[0]["id"], no_room["id"], crowded["id"], good[1]["id"]]
    for row in rows[1:3]:
        assert row["stop_reason"].startswith("declined: ") and row["id"] in row["stop_reason"]
        assert not row["success"]
    assert rows[0]["success"] and rows[3]["success"]


@needs_alfred
def test_an_interrupted_evaluation_keeps_the_episodes_it_finished(tmp_path) -> None:
    import signal
    import time

    lines = Path(ALFRED_FILE).read_text(encoding="utf-8").splitlines()
    data = tmp_path / "some.jsonl"
    data.write_text("\n".join(lines[i] for i in (3, 225, 307, 369, 0)) + "\n", encoding="utf-8")
    env = {k: v for k, v in os.environ.items() if k not in ("WORKBENCH_API_KEY", "OPENAI_API_KEY")}
    cmd = [sys.executable, "-m", "workbench.cli", "eval", "alfred", "--dataset", str(data)]
    cmd += ["--json", "--report", str(tmp_path / "r"), "--sessions", str(tmp_path / "s")]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    deadline = time.monotonic() + 300
    while not list((tmp_path / "s").rglob("session.json")) and time.monotonic() < deadline:
        time.sleep(0.2)
    proc.send_signal(signal.SIGINT)  # as Ctrl-C does, once the first episode has finished
    out, err = proc.communicate(timeout=300)
    assert proc.returncode == 130 and "Traceback" not in err, err[-2000:]
    assert "interrupted after" in err.strip().splitlines()[-1]
    summary = json.loads(out)
    assert summary["interrupted"] == 5 and 1 <= summary["n"] < 5
    rows = json.loads((tmp_path / "r" / "report.json").read_text())["episodes"]
    assert len(rows) == summary["n"] and rows[0]["id"].endswith("807206#0")
