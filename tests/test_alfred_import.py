"""ALFRED as its users have it: a download's own layout read into records, and accepted wherever a
records file is.

``../shared/data/alfred/raw/`` is an ALFRED directory in miniature (six real valid_seen
trajectories and their split index); imported, it must give exactly those trials' records of the
shared ``valid_seen.jsonl``, byte for byte. The broken directories are copies of it with one
trajectory cut short, one without its expert plan and one missing.
"""

from __future__ import annotations

import fcntl
import json
import os
import pty
import shutil
import struct
import subprocess
import sys
import termios
from pathlib import Path

import pytest
from cli_support import ROOT, wb

from workbench.cli import main
from workbench.core.errors import ConfigError
from workbench.session.alfred_import import open_alfred_dir, read_split, trajectory_records
from workbench.session.alfred_records import load_records, record_task
from workbench.sim.household.alfred_room import RoomLayout, built_room
from workbench.sim.household.floorplan import (
    LAYOUT_SUFFIXES,
    floor_plans,
    layout_dirs,
    load_floor_plan,
    shipped_floorplans_dir,
)

SHARED = ROOT.parent / "shared" / "data" / "alfred"
RAW = SHARED / "raw"
VALID = SHARED / "valid_seen.jsonl"
pytestmark = pytest.mark.skipif(not RAW.is_dir(), reason="the shared ALFRED data is not present")

TRIALS = RAW / "data" / "json_2.1.0" / "valid_seen"
VASE = "pick_and_place_simple-Vase-None-CoffeeTable-207"


def _trial(task: str) -> str:
    (trial,) = (TRIALS / task).iterdir()
    return f"{task}/{trial.name}"


def _expected_lines() -> dict[str, str]:
    """valid_seen.jsonl's lines of the six trials, by id."""
    trials = {f"valid_seen/{_trial(t.name)}" for t in TRIALS.iterdir()}
    out = {}
    for line in VALID.read_text(encoding="utf-8").splitlines(keepends=True):
        rid = json.loads(line)["id"]
        if rid.rpartition("#")[0] in trials:
            out[rid] = line
    return out


@pytest.fixture(scope="module")
def clone(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A copy of ``raw/`` laid out as a clone: ``data/`` and a ``gen/layouts/`` whose FloorPlan207
    names a type the shipped files lack (and, like ALFRED's, has no ``-interacted.json``)."""
    root = tmp_path_factory.mktemp("clone") / "alfred"
    shutil.copytree(RAW, root)
    layouts = root / "gen" / "layouts"
    layouts.mkdir(parents=True)
    shipped = shipped_floorplans_dir()
    for suffix in ("-openable.json", "-layout.npy"):
        shutil.copy(shipped / f"FloorPlan207{suffix}", layouts)
    types = json.loads((shipped / "FloorPlan207-objects.json").read_text(encoding="utf-8"))
    (layouts / "FloorPlan207-objects.json").write_text(json.dumps([*types, "DeskLamp"]))
    return root


@pytest.fixture(scope="module")
def broken(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """``raw/`` with three bad trajectories among three good ones."""
    root = tmp_path_factory.mktemp("broken") / "alfred"
    shutil.copytree(RAW, root)
    trials = root / "data" / "json_2.1.0" / "valid_seen"
    cut = trials / _trial("pick_heat_then_place_in_recep-PotatoSliced-None-SinkBasin-13")
    text = (cut / "traj_data.json").read_text(encoding="utf-8")
    (cut / "traj_data.json").write_text(text[: len(text) // 2], encoding="utf-8")
    planless = trials / _trial("look_at_obj_in_light-Pillow-None-DeskLamp-323") / "traj_data.json"
    traj = json.loads(planless.read_text(encoding="utf-8"))
    del traj["plan"]
    planless.write_text(json.dumps(traj), encoding="utf-8")
    (
        trials / _trial("pick_two_obj_and_place-Newspaper-None-Drawer-224") / "traj_data.json"
    ).unlink()
    return root


def test_importing_raw_gives_exactly_its_records_of_valid_seen(tmp_path: Path) -> None:
    out = tmp_path / "records.jsonl"
    p = wb("alfred", "import", str(RAW), "--out", str(out), cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert "valid_seen: 18 records from 6 trajectories" in p.stderr
    assert "skipped" not in p.stderr
    assert "6/6" not in p.stderr  # no progress bar off a terminal
    want = _expected_lines()
    got = out.read_text(encoding="utf-8").splitlines(keepends=True)
    assert len(want) == 18 and len(got) == 18
    by_id = {json.loads(line)["id"]: line for line in got}
    assert by_id.keys() == want.keys()
    for rid, line in by_id.items():
        mine, theirs = json.loads(line), json.loads(want[rid])
        for field in theirs:
            assert mine[field] == theirs[field], (rid, field)
        assert list(mine) == list(theirs), rid
        assert line == want[rid], rid


def test_a_broken_trajectory_among_good_ones_is_one_line_of_the_summary(
    broken: Path, tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    out = tmp_path / "records.jsonl"
    assert main(["alfred", "import", str(broken), "--splits", "valid_seen", "--out", str(out)]) == 0
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert "valid_seen: 9 records from 3 trajectories" in err
    assert "skipped 3 trajectories:" in err
    lines = [line.strip() for line in err.splitlines() if line.startswith("  ")]
    assert len(lines) == 3, err
    reasons = {line.split("/")[1]: line for line in lines}
    assert (
        "not valid JSON" in reasons["pick_heat_then_place_in_recep-PotatoSliced-None-SinkBasin-13"]
    )
    assert "no expert plan" in reasons["look_at_obj_in_light-Pillow-None-DeskLamp-323"]
    assert "no traj_data.json" in reasons["pick_two_obj_and_place-Newspaper-None-Drawer-224"]
    want = _expected_lines()
    got = out.read_text(encoding="utf-8").splitlines(keepends=True)
    assert all(line == want[json.loads(line)["id"]] for line in got)

    skipped: list[str] = []
    records = load_records(broken, split="valid_seen", skipped=skipped)
    assert len(records) == 9 and len(skipped) == 3


def test_without_a_split_index_every_annotation_of_every_trial_is_read(tmp_path: Path) -> None:
    data = tmp_path / "json_2.1.0"
    shutil.copytree(RAW / "data" / "json_2.1.0", data)
    alfred = open_alfred_dir(data)
    assert alfred.index is None and alfred.splits() == ["valid_seen"]
    read = read_split(alfred, "valid_seen")
    want = _expected_lines()
    assert {r["id"] for r in read.records} == want.keys()
    assert all(json.dumps(r) + "\n" == want[r["id"]] for r in read.records)
    assert len(read_split(alfred, "valid_seen", limit=4).records) == 4


def test_step_instructions_that_do_not_match_the_plan_are_noted() -> None:
    path = TRIALS / _trial(VASE) / "traj_data.json"
    traj = json.loads(path.read_text(encoding="utf-8"))
    traj["turk_annotations"]["anns"][1]["high_descs"].pop()
    first, second = trajectory_records(traj, "valid_seen", _trial(VASE), [0, 1])
    assert first["notes"] == []
    assert second["notes"] == [
        "step_instructions has 3 entries, expert plan has 4 high-level steps"
    ]
    assert len(second["expert_subgoals_by_step"]) == 4


def test_a_directory_is_read_where_a_records_file_is(clone: Path) -> None:
    from_dir = load_records(clone, split="valid_seen")
    from_file = {r.id: r for r in load_records(VALID)}
    assert len(from_dir) == 18
    layouts = str(clone / "gen" / "layouts")
    for rec in from_dir:
        data = rec.model_dump()
        assert data.pop("layouts") == layouts
        assert data == from_file[rec.id].model_dump()
    assert len(load_records(clone, limit=5, split="valid_seen")) == 5
    with pytest.raises(ConfigError, match=r"is an ALFRED directory: .*--split .*valid_seen"):
        load_records(clone)
    with pytest.raises(ConfigError, match=r"has no split 'valid_unseen' \(it has: valid_seen\)"):
        load_records(clone, split="valid_unseen")
    with pytest.raises(ConfigError, match="is a records file"):
        load_records(VALID, split="valid_seen")


def test_the_clones_own_layouts_build_its_records_rooms(clone: Path) -> None:
    rec = next(r for r in load_records(clone, split="valid_seen") if VASE in r.id)
    task = record_task(rec)
    assert task.layout["layouts"] == str(clone / "gen" / "layouts")
    room = built_room(RoomLayout.model_validate(task.layout))
    assert "DeskLamp" in room.plan.types  # the clone's FloorPlan207-objects.json
    shipped = load_floor_plan("FloorPlan207")
    assert "DeskLamp" not in shipped.types
    # ALFRED's gen/layouts has no -interacted.json: the shipped one completes the floor plan
    assert [p.thor_id for p in room.plan.pieces] == [p.thor_id for p in shipped.pieces]
    # a floor plan the clone lacks comes from the shipped files
    assert load_floor_plan("FloorPlan12", str(clone / "gen" / "layouts")).pieces


def test_workbench_alfred_dir_names_a_clone_whose_layouts_come_first(
    clone: Path, monkeypatch
) -> None:
    monkeypatch.setenv("WORKBENCH_ALFRED_DIR", str(clone))
    assert layout_dirs() == [clone / "gen" / "layouts", shipped_floorplans_dir()]
    assert layout_dirs(clone / "data")[0] == clone / "data"  # a folder given comes first
    assert layout_dirs(clone / "missing") == layout_dirs()


def test_the_floor_plans_ship_in_the_package_with_alfreds_licence(monkeypatch) -> None:
    monkeypatch.delenv("WORKBENCH_ALFRED_DIR", raising=False)
    shipped = shipped_floorplans_dir()
    assert shipped.is_relative_to(ROOT / "workbench")
    assert layout_dirs() == [shipped]
    names = {p.name for p in shipped.iterdir()}
    for plan in floor_plans():
        assert {plan + s for s in LAYOUT_SUFFIXES[:3]} <= names, plan
    assert "MIT License" in (shipped / "LICENSE").read_text(encoding="utf-8")
    assert "askforalfred/alfred" in (shipped / "ATTRIBUTION.md").read_text(encoding="utf-8")
    assert sorted(names - {"LICENSE", "ATTRIBUTION.md"}) == sorted(
        p.name for p in (SHARED / "floorplans").iterdir()
    )


def test_commands_take_a_directory_and_say_a_bad_split_in_one_line(
    clone: Path, capsys: pytest.CaptureFixture
) -> None:
    assert main(["eval", "plans", "--dataset", str(clone), "--split", "valid_seen", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["n"] == 18
    assert main(["alfred", "import", str(clone)]) == 0  # stdout is no terminal here: records
    assert len(capsys.readouterr().out.splitlines()) == 18
    for args, said in (
        (("eval", "plans", "--dataset", str(clone)), "name a split with --split"),
        (("eval", "alfred", "--dataset", str(clone), "--split", "train"), "has no split 'train'"),
        (("run", "--alfred", str(clone), "--split", "x", "--record", "0"), "has no split 'x'"),
        (("run", "--split", "valid_seen", "--instruction", "x"), "--split needs --alfred"),
        (("alfred", "import", str(clone / "gen")), "is not an ALFRED directory"),
        (("alfred", "import", str(clone), "--splits", "valid_unseen"), "no split 'valid_unseen'"),
    ):
        assert main(list(args)) == 2, args
        err = capsys.readouterr().err.strip()
        assert "\n" not in err and err.startswith("error: ") and said in err, (args, err)


def test_import_progress_is_drawn_on_a_terminal_only(tmp_path: Path) -> None:
    out = tmp_path / "records.jsonl"
    argv = [sys.executable, "-m", "workbench.cli", "alfred", "import", str(RAW), "--out", str(out)]
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = os.pathsep.join(filter(None, (str(ROOT), os.environ.get("PYTHONPATH"))))
    leader, follower = pty.openpty()
    fcntl.ioctl(follower, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 100, 0, 0))
    try:
        proc = subprocess.run(
            argv, stderr=follower, stdout=subprocess.DEVNULL, env=env, timeout=120
        )
        os.close(follower)
        drawn = b""
        while True:
            try:
                chunk = os.read(leader, 65536)
            except OSError:
                break
            if not chunk:
                break
            drawn += chunk
    finally:
        os.close(leader)
    assert proc.returncode == 0
    assert b"6/6" in drawn and b"traj" in drawn, drawn[-500:]


def test_an_alfred_run_of_a_directory_resumes_from_it(
    clone: Path, tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    run = tmp_path / "run"
    args = ["eval", "alfred", "--dataset", str(clone), "--split", "valid_seen"]
    assert main([*args, "--task-type", "Pick", "--sample", "1", "--run", str(run), "--json"]) == 0
    meta = json.loads((run / "run.json").read_text(encoding="utf-8"))
    assert meta["split"] == "valid_seen" and meta["dataset"] == str(clone.resolve())
    assert meta["task_ids"] == [f"valid_seen/{_trial(VASE)}#0"]
    capsys.readouterr()
    assert main(["eval", "alfred", "--resume", str(run), "--json"]) == 0
    assert "1 done, 0 to run" in capsys.readouterr().err


def test_serve_offers_a_directorys_split_to_pick_and_to_evaluate(
    clone: Path, tmp_path: Path
) -> None:
    from workbench.session.live import LiveConfig, LiveSession
    from workbench.ui.app import WorkbenchApp

    live = LiveSession(LiveConfig(alfred=str(clone), alfred_split="valid_seen"))
    assert len(live.alfred_records) == 18 and live.alfred_error is None
    app = WorkbenchApp(live, host="127.0.0.1", port=0, runs_root=tmp_path / "runs")
    try:
        assert "18 records from alfred/valid\\_seen" in app.run_panel.alfred.summary.content
        assert app.evaluate.dataset.value == "ALFRED · alfred/valid_seen"
        argv = app.evaluate.command(tmp_path / "run")
        at = argv.index("--dataset")
        assert argv[at : at + 4] == ["--dataset", str(clone.resolve()), "--split", "valid_seen"]
    finally:
        live.close()
        app.close(stop_server=False)
        app.server.stop()
    unsplit = LiveSession(LiveConfig(alfred=str(clone)))
    assert unsplit.alfred_records == [] and "--split" in (unsplit.alfred_error or "")
