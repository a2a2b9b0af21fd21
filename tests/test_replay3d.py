"""The 3D replay export: an episode rebuilt from its recording and written as viser's web
client with the recording inside (real kitchen, offline reasoner, real viser server)."""

from __future__ import annotations

import json
from collections import Counter
from pathlib import Path

import pytest

from workbench.cli import main
from workbench.core.errors import ConfigError
from workbench.session.episode_motion import Ended, Frame, StepFinished, StepStarted, record_motion
from workbench.session.runner import EpisodeConfig, EpisodeRunner
from workbench.ui.replay3d import FILES, decode_recording, write_replay3d, zip_replay3d

INSTRUCTION = "Put the apple on the dining table"


@pytest.fixture(scope="module")
def session(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("replay3d") / "session"
    runner = EpisodeRunner(EpisodeConfig(instruction=INSTRUCTION), session_dir=out)
    try:
        assert runner.run()["success"]
    finally:
        runner.world.close()
    return out


@pytest.fixture(scope="module")
def motion(session: Path):
    return record_motion(session)


def test_the_rebuilt_episode_is_the_recorded_one(motion) -> None:
    assert motion.identical, motion.divergence
    assert motion.scene == "kitchen-v1" and motion.instruction == INSTRUCTION
    kinds = [type(item) for item in motion.timeline if not isinstance(item, Frame)]
    assert kinds == [StepStarted, StepFinished, StepStarted, StepFinished, Ended]
    assert motion.frames > 30
    apple = [i.bodies["Apple_1"][0] for i in motion.timeline if isinstance(i, Frame)]
    assert apple[0] != apple[-1], "the apple moves"
    finished = [i for i in motion.timeline if isinstance(i, StepFinished)]
    assert all(step.success and step.parts for step in finished)


def test_the_folder_holds_the_client_and_a_recording_of_meshes_and_poses(
    motion, tmp_path: Path
) -> None:
    replay = write_replay3d(motion, tmp_path / "replay")
    folder = Path(replay.directory)
    assert sorted(p.name for p in folder.iterdir()) == sorted(FILES)
    page = (folder / "index.html").read_text(encoding="utf-8")
    assert "window.__VISER_EMBED_DATA__=" in page and INSTRUCTION in page
    assert "__VISER_EMBED_DATA__=" not in (folder / "viewer.html").read_text(encoding="utf-8")
    recording = decode_recording((folder / "replay.viser").read_bytes())
    assert recording["durationSeconds"] == pytest.approx(replay.duration_s, abs=1e-3)
    messages = recording["messages"]
    types = Counter(m["type"] for _, m in messages)
    assert types["MeshMessage"] > 10, "the scene's meshes are in the recording"
    moves = [
        (t, m["position"])
        for t, m in messages
        if m["type"] == "SetPositionMessage" and m["name"] == "/world/Apple_1/base"
    ]
    assert len(moves) > 10 and moves[0][1] != moves[-1][1], "the apple's poses are recorded"
    assert moves[-1][0] > moves[0][0] + 1.0, "over the episode's time"
    captions = [
        m["updates"]["text"]
        for _, m in messages
        if m["type"] == "SceneNodeUpdateMessage" and "text" in m.get("updates", {})
    ]
    assert any("Put(Apple, DiningTable)" in c for c in captions)
    assert "succeeded" in captions[-1]
    manifest = json.loads((folder / "replay.json").read_text(encoding="utf-8"))
    assert manifest["steps"] == 2 and manifest["identical"] is True
    name, data = zip_replay3d(folder, replay.session_id)
    assert name == f"replay-{replay.session_id}.zip" and data[:2] == b"PK"


def test_a_replay_folder_is_replaced_but_a_foreign_folder_is_refused(
    motion, tmp_path: Path
) -> None:
    write_replay3d(motion, tmp_path / "r")
    write_replay3d(motion, tmp_path / "r")
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "notes.txt").write_text("mine")
    with pytest.raises(ConfigError, match="already holds other files"):
        write_replay3d(motion, tmp_path / "other")


def test_cli_export_3d(session: Path, tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    assert main(["export", str(session), "--3d", str(tmp_path / "out"), "--json"]) == 0
    out, err = capsys.readouterr()
    summary = json.loads(out)
    assert summary["identical"] and summary["steps"] == 2
    assert (tmp_path / "out" / "index.html").is_file()
    assert "3D replay" in err


@pytest.mark.parametrize("case", ["missing", "empty", "garbage", "not-a-session-file"])
def test_bad_input_is_one_line_and_exit_2(
    case: str, tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    source = tmp_path / "s"
    if case == "empty":
        source.mkdir()
    elif case == "garbage":
        source.mkdir()
        (source / "events.jsonl").write_text("not json\n")
    elif case == "not-a-session-file":
        source = tmp_path / "session.json"
        source.write_text("{}")
    assert main(["export", str(source), "--3d", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("error: ") and "\n" not in err
    assert not (tmp_path / "out").exists()


def test_export_without_3d_rewrites_the_session_files(session: Path) -> None:
    (session / "transcript.md").unlink()
    assert main(["export", str(session)]) == 0
    assert (session / "transcript.md").is_file()
