"""The browser workbench driven from Python, without a browser: a real viser server, the real
kitchen and the offline reasoner; clicks are ``button.value = True`` (viser then runs the
callbacks in the calling thread)."""

from __future__ import annotations

import io
import shutil
import zipfile
from collections.abc import Iterator
from pathlib import Path

import pytest
import viser
from ui_support import wait_for

from workbench.prompts import REQUIRED_TEMPLATES, PromptLibrary, default_prompts_dir, parse_template
from workbench.session.export import load_export
from workbench.session.live import LiveConfig, LiveSession, Status
from workbench.ui.app import WorkbenchApp
from workbench.ui.prompts_panel import default_template_names, default_template_text
from workbench.ui.run_panel import endpoint_label
from workbench.ui.text import escape

INSTRUCTION = "Put a chilled apple slice on the dining table"
DEAD_ENDPOINT = "http://127.0.0.1:9/v1"


@pytest.fixture
def app(tmp_path: Path) -> Iterator[WorkbenchApp]:
    prompts = tmp_path / "prompts"
    shutil.copytree(default_prompts_dir(), prompts)
    live = LiveSession(
        LiveConfig(
            sessions_root=tmp_path / "sessions",
            prompts_dir=str(prompts),
            speed=10.0,
            endpoints=(("nothing", DEAD_ENDPOINT),),
        )
    )
    server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    wb = WorkbenchApp(live, server=server)
    live.start()
    assert live.wait_ready(120)
    yield wb
    live.close()
    wb.close()


def status(app: WorkbenchApp) -> str:
    return app.run_panel.status.value


def click(button) -> None:
    button.value = True


def plan(app: WorkbenchApp, text: str = INSTRUCTION) -> None:
    app.run_panel.instruction.value = text
    click(app.run_panel.plan_button)
    wait_for(lambda: status(app) == "ready", what="status ready")
    app.wait_idle()


def test_the_goal_header_lists_every_object_named(app: WorkbenchApp) -> None:
    plan(app, "Put the salt shaker and the pepper shaker in the cabinet")
    header = app.reasoning.header.content
    assert "Pick SaltShaker → Cabinet; PepperShaker in/on Cabinet" in header, header


def test_plan_then_run_succeeds(app: WorkbenchApp) -> None:
    assert status(app) == "idle"
    plan(app)
    rows = app.reasoning.rows
    assert rows and all(s == "pending" for _, s in rows)
    assert app.counts["llm_chunk"] > 0, "the self-QA streamed in chunks"
    click(app.run_panel.run_button)
    wait_for(lambda: status(app) in ("succeeded", "failed"), what="the run to end")
    app.wait_idle()
    assert status(app) == "succeeded", app.run_panel.detail.content
    assert all(s == "done" for _, s in app.reasoning.rows)
    assert "succeeded" in app.reasoning.header.content
    assert app.camera.frames_shown >= len(rows)
    assert app.scene_view.pose_updates > 0
    session = app.live.session_dir
    assert session is not None and (session / "session.json").is_file()


def test_the_goal_read_is_shown_before_run_and_an_edit_judges_the_episode(
    app: WorkbenchApp,
) -> None:
    panel = app.run_panel
    plan(app, "Put the thing you use to flip pancakes in a drawer.")
    wait_for(lambda: panel.goal_field.value == "Spatula in Drawer", what="the goal shown")
    assert "goal from the planner's reading" in panel.goal_note.content
    # the person disagrees: the spatula belongs in the sink; Run confirms their goal
    panel.goal_field.value = "Spatula in SinkBasin"
    click(panel.run_button)
    wait_for(lambda: status(app) in ("succeeded", "failed", "not confirmed"), what="the end")
    app.wait_idle()
    assert status(app) == "failed", panel.detail.content
    assert "goal from you" in panel.goal_note.content
    events = [e for e in load_export(app.live.session_dir / "session.json").events]
    assert [e.source for e in events if e.kind == "goal"] == ["planner", "user"]
    end = next(e for e in events if e.kind == "episode_finished")
    assert (end.success, end.goal_source) == (False, "user")
    # a malformed goal is refused with the grammar, and nothing runs
    plan(app, "Put the thing you use to flip pancakes in a drawer.")
    panel.goal_field.value = "Spatula sparkling"
    click(panel.run_button)
    assert any("bad goal condition" in body for _, body, _ in app.notices)
    assert status(app) == "ready"


def test_empty_instruction_is_a_notice_and_nothing_changes(app: WorkbenchApp) -> None:
    app.run_panel.instruction.value = "   "
    click(app.run_panel.plan_button)
    assert any("empty" in body for _, body, _ in app.notices)
    assert status(app) == "idle"
    assert app.live.session_dir is None
    plan(app)  # and it still works afterwards


def test_second_plan_while_running_is_refused(app: WorkbenchApp) -> None:
    plan(app)
    app.run_panel.speed.value = 0.5  # slow enough to click while it runs
    click(app.run_panel.run_button)
    wait_for(lambda: status(app) == "running", what="running")
    first = app.live.session_dir
    click(app.run_panel.plan_button)
    assert any("already" in body for _, body, _ in app.notices)
    assert app.live.session_dir == first
    assert status(app) in ("running", "re-planning")
    click(app.run_panel.pause_button)
    wait_for(lambda: status(app) == "paused", what="paused")
    click(app.run_panel.reset_button)
    wait_for(lambda: status(app) == "idle", what="idle after reset")
    events = load_export(first).events
    assert events[-1].kind == "episode_finished"
    assert events[-1].stop_reason == "reset by the person"


def test_inject_door_closed_gives_a_vsr_card_and_a_revised_plan(app: WorkbenchApp) -> None:
    plan(app)
    app.run_panel.failure.value = "door_closed"
    click(app.run_panel.inject_button)
    click(app.run_panel.run_button)
    wait_for(lambda: status(app) in ("succeeded", "failed"), what="the run to end")
    app.wait_idle()
    assert app.reasoning.cards, "a VSR card"
    assert app.reasoning.plan_versions >= 2
    assert any(s == "revised" for _, s in app.reasoning.rows)
    assert status(app) == "succeeded"


def test_step_executes_one_subgoal(app: WorkbenchApp) -> None:
    plan(app)
    click(app.run_panel.step_button)
    wait_for(lambda: app.reasoning.rows[0][1] == "done", what="first step done")
    wait_for(lambda: status(app) == "ready", what="ready again")
    assert [s for _, s in app.reasoning.rows[1:]] == ["pending"] * (len(app.reasoning.rows) - 1)


def test_step_before_plan_is_refused_and_run_plans_what_is_typed(app: WorkbenchApp) -> None:
    click(app.run_panel.step_button)
    assert sum("Plan" in body for _, body, _ in app.notices) >= 1
    assert status(app) == "idle"
    typed = app.run_panel.instruction.value
    app.run_panel.instruction.value = "   "
    click(app.run_panel.run_button)  # nothing typed, nothing planned
    assert sum("Plan" in body for _, body, _ in app.notices) >= 2
    assert status(app) == "idle"
    app.run_panel.instruction.value = typed
    click(app.run_panel.run_button)  # an instruction typed and no plan yet: plan, then run
    wait_for(lambda: status(app) in ("succeeded", "failed"), what="the run to end")
    app.wait_idle()
    assert status(app) == "succeeded", app.run_panel.detail.content
    assert all(s == "done" for _, s in app.reasoning.rows)


def test_invalid_prompt_is_refused_and_the_file_left_as_it_was(app: WorkbenchApp) -> None:
    editor = app.prompts.editors["std"]
    path = editor.lib.path("std")
    before = path.read_bytes()
    editor.text.value = editor.text.value.replace("{instruction}", "{instructions}")
    click(editor.save)
    assert any(title == "std not saved" for title, _, _ in app.notices)
    assert path.read_bytes() == before
    click(editor.revert)
    assert editor.text.value == before.decode()


def test_saved_prompt_is_used_by_the_next_plan(app: WorkbenchApp) -> None:
    editor = app.prompts.editors["tp"]
    editor.text.value = editor.text.value.rstrip("\n") + "\nBe brief.\n"
    click(editor.save)
    new_hash = PromptLibrary(app.live.config.prompts_dir).get("tp").hash
    assert app.prompts.saved[-1] == ("tp", new_hash)
    plan(app)
    hashes = {
        e.template: e.template_hash
        for e in load_export(app.live.session_dir).events
        if e.kind == "llm_request"
    }
    assert hashes["tp"] == new_hash
    click(editor.reset)
    assert editor.text.value == default_template_text("tp")


def test_export_downloads_a_session_that_loads_back(app: WorkbenchApp, tmp_path: Path) -> None:
    plan(app)
    click(app.sessions.export_button)
    name, data = app.sessions.last_export
    assert name.endswith(".zip")
    with zipfile.ZipFile(io.BytesIO(data)) as z:
        assert {"session.json", "transcript.md"} <= set(z.namelist())
        (tmp_path / "session.json").write_bytes(z.read("session.json"))
    export = load_export(tmp_path / "session.json")
    assert export.session_id == app.live.session_dir.name
    assert any(e.kind == "plan" for e in export.events)


def test_3d_replay_button_writes_the_replay_and_offers_a_zip(app: WorkbenchApp) -> None:
    plan(app, "Put the apple on the dining table")
    click(app.run_panel.run_button)
    wait_for(lambda: status(app) in ("succeeded", "failed"), what="the run to end")
    app.wait_idle()
    click(app.sessions.replay_button)
    replay = app.sessions.last_replay
    assert replay is not None and replay.identical and replay.steps >= 2
    assert replay.index == app.live.session_dir / "replay3d" / "index.html"
    assert replay.index.is_file()
    assert not app.sessions.replay_button.disabled
    assert any(title == "3D replay written" for title, _, _ in app.notices)


def test_past_session_opens_read_only_with_a_timeline(app: WorkbenchApp) -> None:
    plan(app)
    click(app.run_panel.reset_button)
    wait_for(lambda: status(app) == "idle", what="idle")
    app.wait_idle()
    sessions = app.sessions
    sessions.refresh()
    assert sessions.recent.options[0] != "(none yet)"
    click(sessions.open_button)
    viewer = sessions.viewer
    assert viewer.folder.visible and viewer.events
    viewer.timeline.value = 1
    assert "instruction" in viewer.current.content
    viewer.timeline.value = len(viewer.events) - 1
    assert "episode_finished" in viewer.current.content


def test_openai_backend_without_a_url_is_refused(app: WorkbenchApp) -> None:
    app.run_panel.backend.value = "openai"
    assert app.run_panel.endpoint.visible and not app.run_panel.base_url.visible
    app.run_panel.endpoint.options = [*app.run_panel.endpoint.options, "(unknown)"]
    app.run_panel.endpoint.value = "(unknown)"
    app.run_panel.instruction.value = INSTRUCTION
    click(app.run_panel.plan_button)
    assert any("base URL" in body for _, body, _ in app.notices)
    assert status(app) == "idle"


def test_unreachable_endpoint_is_a_notice_and_the_run_stops_cleanly(app: WorkbenchApp) -> None:
    rp = app.run_panel
    rp.backend.value = "openai"
    rp.endpoint.value = endpoint_label("nothing", DEAD_ENDPOINT)
    rp.model.value = "nothing-here"
    rp.instruction.value = INSTRUCTION
    click(rp.plan_button)
    wait_for(
        lambda: status(app) in ("failed", "idle") and app.live.status != Status.PLANNING,
        120,
        "failure",
    )
    app.wait_idle()
    assert any(level == "error" for _, _, level in app.notices)
    if app.live.session_dir is not None:
        assert load_export(app.live.session_dir).events[-1].kind == "episode_finished"


def test_model_text_is_escaped() -> None:
    assert "<" not in escape("<img src=x onerror=alert(1)>")
    assert escape("**bold**") == r"\*\*bold\*\*"


def test_packaged_default_prompts_load_and_cover_the_required_ones() -> None:
    names = default_template_names()
    assert set(REQUIRED_TEMPLATES) <= set(names)
    for name in names:
        assert parse_template(default_template_text(name) or "", origin=name).name == name


def test_serve_prints_the_url_and_stops_cleanly_on_ctrl_c(tmp_path: Path) -> None:
    import os
    import signal
    import subprocess
    import sys

    import httpx

    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "workbench.cli",
            "serve",
            "--port",
            "0",
            "--sessions-dir",
            str(tmp_path),
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )
    try:
        url = proc.stdout.readline().strip()
        assert url.startswith("http://127.0.0.1:"), url
        assert httpx.get(url, timeout=10).status_code == 200
        proc.send_signal(signal.SIGINT)
        assert proc.wait(timeout=30) == 0
        assert "stopping" in proc.stderr.read()
    finally:
        if proc.poll() is None:
            proc.kill()


def test_packaged_defaults_match_the_shipped_prompts() -> None:
    """``Reset to default`` restores what ships in ``prompts/``: the packaged copy must agree.

    If this fails after a deliberate prompt change, copy ``prompts/*.md`` to
    ``workbench/ui/default_prompts/``; after an edit in the browser, press ``Reset to default``.
    """
    shipped = PromptLibrary(default_prompts_dir())
    for name in shipped.names():
        assert default_template_text(name) == shipped.get(name).source, f"{name}.md differs"
