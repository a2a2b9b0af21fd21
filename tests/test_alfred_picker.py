"""The Run panel's ALFRED picker (``serve --alfred FILE``), driven from Python without a browser:
the filters, picking a record (its room, its instruction, its goal), and a file that cannot be
read. A real viser server, the real rooms and the offline reasoner, as in ``test_ui_gui.py``."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest
from ui_support import served, wait_for

from workbench.session.alfred_records import (
    ANY,
    AlfredRecord,
    load_records,
    matching,
    record_label,
    record_task,
    rooms_of,
    task_types,
)
from workbench.session.export import load_export
from workbench.session.live import LiveConfig, LiveSession
from workbench.ui.alfred_picker import PICK
from workbench.ui.app import WorkbenchApp

DATA = Path(__file__).resolve().parents[2] / "shared" / "data" / "alfred" / "valid_seen.jsonl"
VASE = 3
"""A living-room Pick, "Place a vase on a coffee table", which the offline planner solves."""
TYPED = "Put a chilled apple slice on the dining table"


def rec(i: int, task_type: str, room: str | None, text: str = "Do a thing") -> AlfredRecord:
    extra = {"room": room} if room else {}
    return AlfredRecord(id=f"r{i}", task_type=task_type, instruction=text, **extra)


def test_filters_match_by_task_type_and_room_and_any_matches_all() -> None:
    records = [
        rec(0, "Pick", "living_room"),
        rec(1, "Heat", "kitchen"),
        rec(2, "Pick", "kitchen"),
        rec(3, "Clean", "bathroom"),
        rec(4, "Pick", None),
    ]
    assert matching(records) == [0, 1, 2, 3, 4]
    assert matching(records, "Pick") == [0, 2, 4]
    assert matching(records, ANY, "kitchen") == [1, 2]
    assert matching(records, "Pick", "kitchen") == [2]
    assert matching(records, "Cool", ANY) == []
    assert task_types(records) == ["Clean", "Heat", "Pick"]
    assert rooms_of(records) == ["kitchen", "living_room", "bathroom"]  # ROOMS order


def test_labels_are_short_and_name_index_type_room_and_instruction() -> None:
    long = rec(
        7, "Pick Two", "bedroom", "Put  two pencils\nin the drawer of the desk by the bed, please"
    )
    label = record_label(7, long)
    assert label.startswith("7 · Pick Two · bedroom · Put two pencils in the drawer")
    assert label.endswith("…") and len(label) < 80
    assert record_label(0, rec(0, "Pick", None, "Take it")) == "0 · Pick · no room · Take it"


needs_data = pytest.mark.skipif(not DATA.is_file(), reason=f"the shared ALFRED file {DATA}")


@pytest.fixture
def app(tmp_path: Path, request: pytest.FixtureRequest) -> Iterator[WorkbenchApp]:
    alfred = getattr(request, "param", str(DATA))
    with served(LiveConfig(sessions_root=tmp_path / "sessions", speed=10.0, alfred=alfred)) as wb:
        assert wb.wait_idle()
        yield wb


def status(app: WorkbenchApp) -> str:
    return app.run_panel.status.value


def pick(app: WorkbenchApp, index: int) -> None:
    picker = app.run_panel.alfred
    assert picker is not None
    label = next(o for o in picker.record.options if o.startswith(f"{index} · "))
    picker.record.value = label
    record_id = app.live.alfred_records[index].id
    wait_for(lambda: app.live.record == record_id and "loaded" in app.live.detail, what="the room")
    app.wait_idle()


def plan_and_run(app: WorkbenchApp) -> None:
    app.run_panel.plan_button.value = True
    wait_for(lambda: status(app) == "ready", what="status ready")
    app.run_panel.run_button.value = True
    wait_for(lambda: status(app) in ("succeeded", "failed"), what="the run to end")
    app.wait_idle()


@needs_data
def test_the_picker_lists_what_the_filters_match(app: WorkbenchApp) -> None:
    picker = app.run_panel.alfred
    records = app.live.alfred_records
    assert picker is not None and not picker.record.disabled
    assert picker.task_type.options[0] == ANY and picker.room.options[0] == ANY
    assert set(picker.room.options[1:]) == {"kitchen", "living_room", "bedroom", "bathroom"}
    picker.room.value = "living_room"
    listed = picker.listed
    assert listed == matching(records, ANY, "living_room")[: len(listed)]
    assert VASE in listed and all(records[i].room == "living_room" for i in listed)
    assert picker.record.options[0] == PICK and picker.record.value == PICK
    picker.task_type.value = "Examine"
    assert picker.listed and all(
        (records[i].task_type, records[i].room) == ("Examine", "living_room") for i in picker.listed
    )
    assert app.live.record is None, "filtering loads no room"


@needs_data
def test_a_picked_record_loads_its_room_fills_the_instruction_and_its_goal_is_scored(
    app: WorkbenchApp,
) -> None:
    record = app.live.alfred_records[VASE]
    task = record_task(record)
    app.run_panel.alfred.room.value = "living_room"
    pick(app, VASE)
    assert app.run_panel.instruction.value == record.instruction
    assert app.live.scene == "FloorPlan207" and app.run_panel.scene.value == "FloorPlan207"
    assert "record 3" in app.run_panel.alfred.loaded.content
    plan_and_run(app)
    assert status(app) == "succeeded", app.run_panel.detail.content
    assert app.run_panel.goal.visible
    assert "✓ a Vase is in a CoffeeTable" in app.run_panel.goal.content
    assert "1/1 met" in app.run_panel.goal.content
    events = load_export(app.live.session_dir).events
    started = next(e for e in events if e.kind == "session_started")
    assert started.config["seed"] == task.seed and started.config["task_id"] == record.id
    goal = next(e for e in events if e.kind == "goal")
    assert goal.source == "alfred" and goal.goal["parent_target"] == "CoffeeTable"
    # The planner is given the instruction and the world's vocabulary, nothing of the record.
    asked = json.dumps([e.inputs for e in events if e.kind == "llm_request"])
    for hidden in (record.id, "pddl", "scene_objects", "trial_T", "living_room"):
        assert hidden not in asked, hidden


@needs_data
def test_an_edited_instruction_in_a_picked_room_is_read_as_typed(app: WorkbenchApp) -> None:
    pick(app, VASE)
    app.run_panel.instruction.value = "Place the vase on the sofa"
    plan_and_run(app)
    events = load_export(app.live.session_dir).events
    started = next(e for e in events if e.kind == "session_started")
    assert "task_id" not in started.config
    goals = [e for e in events if e.kind == "goal"]
    assert all(g.source == "planner" for g in goals)


@needs_data
def test_the_scene_menu_and_typed_instructions_still_work_after_a_record(
    app: WorkbenchApp,
) -> None:
    pick(app, VASE)
    app.run_panel.scene.value = "kitchen-v1"
    wait_for(lambda: app.live.detail == "scene kitchen-v1 loaded", what="the kitchen")
    app.wait_idle()
    assert app.run_panel.alfred.loaded.content == ""
    assert app.run_panel.alfred.record.value == PICK
    app.run_panel.instruction.value = TYPED
    plan_and_run(app)
    assert status(app) == "succeeded"


@pytest.mark.parametrize("app", ["/nonexistent/records.jsonl"], indirect=True)
def test_a_missing_file_is_one_line_and_the_workbench_still_works(app: WorkbenchApp) -> None:
    assert app.live.alfred_error == "dataset not found: /nonexistent/records.jsonl"
    picker = app.run_panel.alfred
    assert picker is not None and picker.record.disabled
    assert "dataset not found" in picker.summary.content
    with pytest.raises(Exception, match="dataset not found"):
        app.live.pick_record(0)
    app.run_panel.scene.value = "bathroom-v1"
    wait_for(lambda: app.live.detail == "scene bathroom-v1 loaded", what="the bathroom")
    app.wait_idle()
    app.run_panel.scene.value = "kitchen-v1"
    wait_for(lambda: app.live.detail == "scene kitchen-v1 loaded", what="the kitchen")
    app.run_panel.instruction.value = TYPED
    plan_and_run(app)
    assert status(app) == "succeeded"


def test_a_broken_file_names_its_line(tmp_path: Path) -> None:
    bad = tmp_path / "bad.jsonl"
    bad.write_text('{"id": "a", "task_type": "Pick", "instruction": "x"}\n{not json\n')
    with pytest.raises(Exception, match=r"line 2 is not an ALFRED record"):
        load_records(bad)
    live = LiveSession(LiveConfig(alfred=str(bad)))
    assert live.alfred_records == [] and "line 2" in (live.alfred_error or "")


def test_serve_with_a_missing_file_says_so_in_one_line_and_serves(tmp_path: Path) -> None:
    env = {k: v for k, v in os.environ.items() if k not in ("WORKBENCH_API_KEY", "OPENAI_API_KEY")}
    args = ["serve", "--port", "0", "--alfred", str(tmp_path / "nope.jsonl")]
    proc = subprocess.Popen(
        [sys.executable, "-m", "workbench.cli", *args, "--sessions-dir", str(tmp_path / "s")],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
    )
    try:
        url = proc.stdout.readline().strip()
        assert url.startswith("http://127.0.0.1:"), url
    finally:
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=60)
    lines = [line for line in err.splitlines() if "--alfred" in line]
    assert lines == [
        f"error: --alfred: dataset not found: {tmp_path / 'nope.jsonl'} "
        "(serving without the ALFRED picker)"
    ], err
    assert "Traceback" not in err
    assert proc.returncode == 0, "SIGTERM stops it cleanly"


@needs_data
def test_the_scene_menu_lists_the_floor_plans_by_room_type_and_runs_one_typed(
    app: WorkbenchApp,
) -> None:
    options = list(app.run_panel.scene.options)
    plans = [o for o in options if o.startswith("FloorPlan")]
    assert len(plans) == 120 and options.index("kitchen-v1") < options.index(plans[0])
    numbers = [int(p.removeprefix("FloorPlan")) for p in plans]
    assert numbers == sorted(numbers)  # kitchens, living rooms, bedrooms, bathrooms
    app.run_panel.scene.value = "FloorPlan12"
    wait_for(lambda: app.live.detail == "scene FloorPlan12 loaded", what="FloorPlan12")
    app.wait_idle()
    app.run_panel.instruction.value = "Put an apple in the fridge"
    plan_and_run(app)
    assert status(app) == "succeeded"
