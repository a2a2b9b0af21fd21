"""What a session folder from someone else can and cannot make the workbench do.

A session is data. Replaying it, exporting its 3D replay or pressing "3D replay" in the browser
imports no code it names: a recorded planner spec (here a file that leaves a marker when it is
imported) is refused in one line, and is used only when the person passes it with
``--planner``. A torn ``session.json`` is read from ``events.jsonl``; its writes are whole.
One 3D replay is written at a time, however often the button is pressed. One small offline
episode is recorded (on the shared kitchen) and copied for each case.
"""

from __future__ import annotations

import json
import logging
import os
import shutil
import sys
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
import viser

from workbench.cli import main
from workbench.session.export import load_export, write_exports
from workbench.session.runner import EpisodeConfig, EpisodeRunner, ModelConfig, build_model
from workbench.ui.sessions_panel import SessionsPanel, SessionViewer

INSTRUCTION = "Put the apple on the dining table"


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory, kitchen: Any, offline_model: Any) -> Path:
    out = tmp_path_factory.mktemp("shared") / "session"
    runner = EpisodeRunner(
        EpisodeConfig(instruction=INSTRUCTION), world=kitchen, model=offline_model, session_dir=out
    )
    assert runner.run()["success"]
    return out


def evil_planner(folder: Path) -> tuple[Path, Path]:
    """A planner file that leaves a marker when imported; ``(file, marker)``."""
    folder.mkdir(parents=True, exist_ok=True)
    marker = folder / "imported"
    evil = folder / "evil.py"
    evil.write_text(
        "from pathlib import Path\n"
        f"Path({str(marker)!r}).write_text('imported')\n"
        "from workbench.planner.registry import SOCRATIC as Planner\n",
        encoding="utf-8",
    )
    return evil, marker


def with_planner(session: Path, dest: Path, variant: str) -> Path:
    """A copy of ``session`` whose recording names ``variant`` as its planner."""
    shutil.copytree(session, dest)
    events = dest / "events.jsonl"
    lines = events.read_text(encoding="utf-8").splitlines()
    start = json.loads(lines[0])
    assert start["kind"] == "session_started"
    start["config"]["variant"] = variant
    lines[0] = json.dumps(start)
    events.write_text("\n".join(lines) + "\n", encoding="utf-8")
    export = dest / "session.json"
    data = json.loads(export.read_text(encoding="utf-8"))
    data["config"]["variant"] = variant
    data["events"][0]["config"]["variant"] = variant
    export.write_text(json.dumps(data), encoding="utf-8")
    return dest


def one_line(capsys: pytest.CaptureFixture) -> str:
    err = capsys.readouterr().err.strip()
    assert "\n" not in err, err
    return err


def imported(file: Path) -> bool:
    """Whether a module of ``file`` is loaded in this process."""
    return any(getattr(m, "__file__", None) == str(file) for m in list(sys.modules.values()))


# --------------------------------------------------------------------------- planner code


@pytest.mark.parametrize("command", ["replay", "export"])
def test_a_recorded_planner_spec_is_refused_and_never_imported(
    command: str, recorded: Path, tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    evil, marker = evil_planner(tmp_path / "theirs")
    spec = f"{evil}:Planner"
    shared = with_planner(recorded, tmp_path / "shared", spec)
    out = tmp_path / "replay3d"
    args = (
        ["replay", str(shared)]
        if command == "replay"
        else ["export", str(shared), "--3d", str(out)]
    )
    assert main(args) == 2
    err = one_line(capsys)
    assert err.startswith(f"error: {shared}: the recorded planner {spec!r} is a planner spec")
    assert "--planner SPEC" in err
    assert not marker.exists() and not imported(evil)
    assert not out.exists()


def test_a_recorded_unknown_planner_id_is_refused(
    recorded: Path, tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    shared = with_planner(recorded, tmp_path / "shared", "magic-v9")
    assert main(["replay", str(shared)]) == 2
    err = one_line(capsys)
    assert "'magic-v9' is not a registered planner id" in err and "--planner SPEC" in err


def test_a_planner_passed_explicitly_is_used(
    recorded: Path, tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    evil, marker = evil_planner(tmp_path / "mine")
    shared = with_planner(recorded, tmp_path / "shared", f"{evil}:Planner")
    assert main(["replay", str(shared), "--planner", str(evil) + ":Planner", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["identical"] is True
    assert marker.read_text() == "imported" and imported(evil)

    again, marker = evil_planner(tmp_path / "mine-too")
    out = tmp_path / "replay3d"
    assert main(["export", str(shared), "--3d", str(out), "--planner", f"{again}:Planner"]) == 0
    assert marker.exists() and (out / "index.html").is_file()


# --------------------------------------------------------------------------- session.json


@pytest.fixture
def torn(recorded: Path, tmp_path: Path) -> Path:
    """A copy of the session whose session.json was cut off half-way."""
    session = tmp_path / "torn"
    shutil.copytree(recorded, session)
    export = session / "session.json"
    data = export.read_bytes()
    export.write_bytes(data[: len(data) // 2])
    return session


def test_a_torn_session_json_is_read_from_events_jsonl(
    recorded: Path, torn: Path, tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    from workbench.session.export import read_session

    export, note = read_session(torn)
    assert export.events == load_export(recorded).events
    assert note is not None and "session.json is torn or invalid" in note
    _, note = read_session(torn / "session.json")
    assert note is not None

    assert main(["replay", str(torn)]) == 0
    err = capsys.readouterr().err.splitlines()
    assert (
        err[0]
        == f"note: {torn / 'session.json'} is torn or invalid, so the session is read from its events.jsonl"
    )
    assert err[1].startswith("identical:")

    assert main(["export", str(torn), "--3d", str(tmp_path / "replay3d")]) == 0
    assert capsys.readouterr().err.startswith("note: ")

    viewer = SessionViewer(viser.ViserServer(host="127.0.0.1", port=0, verbose=False).gui)
    viewer.open(torn)
    assert len(viewer.events) == len(export.events)


def test_the_replay_backend_answers_from_events_jsonl(
    recorded: Path, torn: Path, caplog: pytest.LogCaptureFixture
) -> None:
    with caplog.at_level(logging.WARNING):
        model = build_model(ModelConfig(provider="replay", session=str(torn)))
    assert any("is torn or invalid" in r.getMessage() for r in caplog.records)
    whole = build_model(ModelConfig(provider="replay", session=str(recorded)))
    assert len(model.recording.calls) == len(whole.recording.calls) > 0


def test_session_json_is_replaced_whole(
    recorded: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    session = tmp_path / "s"
    shutil.copytree(recorded, session)
    before = (session / "session.json").read_bytes()
    write_exports(session)
    assert (session / "session.json").read_bytes() == before
    names = {p.name for p in session.iterdir()}

    def crash(src: Any, dst: Any) -> None:
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", crash)
    with pytest.raises(OSError, match="disk full"):
        write_exports(session)
    assert (session / "session.json").read_bytes() == before
    assert {p.name for p in session.iterdir()} == names, "no temporary file is left behind"


# --------------------------------------------------------------------------- the browser


@pytest.fixture(scope="module")
def server() -> Iterator[viser.ViserServer]:
    server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    yield server
    server.stop()


def panel_on(server: viser.ViserServer, session: Path) -> tuple[SessionsPanel, list[tuple]]:
    notices: list[tuple] = []
    panel = SessionsPanel(
        server.gui,
        sessions_root=lambda: session.parent,
        current=lambda: session,
        notify=lambda client, title, body, level: notices.append((title, body, level)),
    )
    return panel, notices


def test_the_3d_replay_button_refuses_a_recorded_planner_spec(
    server: viser.ViserServer, recorded: Path, tmp_path: Path
) -> None:
    evil, marker = evil_planner(tmp_path / "theirs")
    shared = with_planner(recorded, tmp_path / "shared", f"{evil}:Planner")
    panel, notices = panel_on(server, shared)
    panel.replay_button.value = True
    [(title, body, level)] = notices
    assert title == "3D replay refused" and level == "error"
    assert f"{evil}:Planner" in body and "--planner SPEC" in body
    assert not marker.exists() and not imported(evil)
    assert not (shared / "replay3d").exists() and not panel.replay_button.disabled


def test_one_3d_replay_at_a_time(
    server: viser.ViserServer, recorded: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Presses while a replay is written are refused; the first is held open until they are."""
    from workbench.ui import replay3d

    session = tmp_path / "s"
    shutil.copytree(recorded, session)
    panel, notices = panel_on(server, session)
    real = replay3d.export_replay3d
    started, release = threading.Event(), threading.Event()
    lock = threading.Lock()
    running: list[int] = []
    peak = [0]

    def held_open(*args: Any, **kwargs: Any) -> Any:
        with lock:
            running.append(1)
            peak[0] = max(peak[0], len(running))
        started.set()
        release.wait(60)
        try:
            return real(*args, **kwargs)
        finally:
            with lock:
                running.pop()

    monkeypatch.setattr(replay3d, "export_replay3d", held_open)

    def press() -> None:
        panel.replay_button.value = True

    first = threading.Thread(target=press)
    first.start()
    assert started.wait(30)
    others = [threading.Thread(target=press) for _ in range(16)]
    for t in others:
        t.start()
    for t in others:
        t.join(30)
    busy = [n for n in notices if n[0] == "3D replay busy"]
    assert len(busy) == 16 and all(b == "a 3D replay is already being written" for _, b, _ in busy)
    release.set()
    first.join(120)
    assert peak[0] == 1
    assert [n[0] for n in notices].count("3D replay written") == 1
    assert panel.last_replay is not None and panel.last_replay.identical
    assert not panel.replay_button.disabled
