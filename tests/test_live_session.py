"""The live session on its own (no viser): commands, statuses, refusals, shutdown mid-run."""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest

from workbench.session.export import load_export
from workbench.session.live import (
    CommandRefused,
    LiveConfig,
    LiveSession,
    SceneLoaded,
    Status,
    StatusChanged,
    WorldShown,
)

INSTRUCTION = "Put a chilled apple slice on the dining table"


def wait_for(pred: Callable[[], bool], timeout: float = 90.0) -> None:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if pred():
            return
        time.sleep(0.02)
    raise AssertionError("timed out")


@pytest.fixture
def live(tmp_path: Path) -> Iterator[tuple[LiveSession, list]]:
    items: list = []
    session = LiveSession(LiveConfig(sessions_root=tmp_path, speed=10.0))
    session.subscribe(items.append)
    session.start()
    assert session.wait_ready(120)
    yield session, items
    session.close()


def test_scene_geometry_and_a_first_frame_are_published(live) -> None:
    session, items = live
    scene = next(i for i in items if isinstance(i, SceneLoaded))
    assert scene.scene == "kitchen-v1" and scene.geometry.parts and scene.geometry.joints
    shown = next(i for i in items if isinstance(i, WorldShown))
    assert shown.rgb is not None and shown.parts
    assert session.status == Status.IDLE


def test_statuses_of_a_planned_and_run_episode(live) -> None:
    session, items = live
    session.plan(INSTRUCTION)
    wait_for(lambda: session.status == Status.READY)
    session.run()
    wait_for(lambda: session.status in (Status.SUCCEEDED, Status.FAILED))
    seen = [i.status for i in items if isinstance(i, StatusChanged)]
    assert Status.PLANNING in seen and Status.READY in seen and Status.RUNNING in seen
    assert session.status == Status.SUCCEEDED
    kinds = {getattr(i, "kind", "") for i in items}
    assert {"llm_chunk", "motion", "subgoal_finished", "episode_finished"} <= kinds


def test_refusals_are_immediate_and_change_nothing(live) -> None:
    session, _ = live
    with pytest.raises(CommandRefused, match="empty"):
        session.plan("  ")
    with pytest.raises(CommandRefused, match="Plan"):
        session.run()
    with pytest.raises(CommandRefused, match="unknown failure"):
        session.inject("meteor_strike")
    with pytest.raises(CommandRefused, match="nothing is running"):
        session.pause()
    session.plan(INSTRUCTION)
    with pytest.raises(CommandRefused, match="already planning"):
        session.plan(INSTRUCTION)
    wait_for(lambda: session.status == Status.READY)


def test_commands_never_block_the_caller(live) -> None:
    """A command returns at once: the run it starts, at half speed, takes many seconds."""
    session, _ = live
    session.set_speed(0.5)
    t0 = time.perf_counter()
    session.plan(INSTRUCTION)
    assert time.perf_counter() - t0 < 1.0
    wait_for(lambda: session.status == Status.READY)
    t0 = time.perf_counter()
    session.run()
    session.pause()
    assert time.perf_counter() - t0 < 2.0
    wait_for(lambda: session.status == Status.PAUSED)


def test_closing_mid_run_finishes_the_episode_with_its_log_intact(tmp_path: Path) -> None:
    session = LiveSession(LiveConfig(sessions_root=tmp_path, speed=1.0)).start()
    assert session.wait_ready(120)
    session.plan(INSTRUCTION)
    wait_for(lambda: session.status == Status.READY)
    session.run()
    started = threading.Event()
    session.subscribe(
        lambda e: started.set() if getattr(e, "kind", "") == "subgoal_finished" else None
    )
    assert started.wait(60)
    session.close()
    export = load_export(session.session_dir)
    assert export.events[-1].kind == "episode_finished"
    assert export.events[-1].stop_reason == "the server stopped"
    assert (session.session_dir / "transcript.md").is_file()
