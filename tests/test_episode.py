"""The whole loop on the real kitchen with the offline reasoner: success, VSR, sessions."""

from __future__ import annotations

import json

import pytest

from workbench.core.events import parse_event
from workbench.evals.suites import suite_tasks
from workbench.session.export import build_export, load_export, write_exports

CHILLED = "Put a chilled apple slice on the dining table"


def _state(result, type_name):
    return [o for o in result["final_state"] if o["type"] == type_name]


def test_chilled_apple_slice(run_episode) -> None:
    result, runner = run_episode(CHILLED)
    assert result["success"], result["stop_reason"]
    assert len(result["qa"]) >= 3
    plan = [(s["action"], s["object"], s["receptacle"]) for s in result["plan"]]
    assert plan[0][0] == "Pickup" and "Knife" in plan[0][1]
    assert ("Slice", "Apple", None) in plan
    assert ("Put", "AppleSliced", "Fridge") in plan
    assert plan[-1] == ("Put", "AppleSliced", "DiningTable")
    slices = [o for o in _state(result, "AppleSliced") if o["parent"] == "DiningTable"]
    assert any(o["cold"] is True for o in slices)
    assert result["replans"] == 0
    # The session log is complete and parses line by line.
    lines = (runner.session_dir / "events.jsonl").read_text().splitlines()
    kinds = [parse_event(json.loads(line)).kind for line in lines]
    assert kinds[0] == "session_started" and kinds[-1] == "episode_finished"
    assert (runner.session_dir / "transcript.md").is_file()


def test_door_closed_is_recovered_by_vsr(run_episode) -> None:
    result, runner = run_episode(CHILLED, inject=["door_closed"])
    assert result["success"], result["stop_reason"]
    assert result["replans"] >= 1
    assert any(not s["success"] for s in result["steps"])
    kinds = {e.kind for e in runner.log.events}
    assert {"failure_injected", "validity", "feedback", "revision"} <= kinds
    transcript = (runner.session_dir / "transcript.md").read_text()
    assert "Vision-based re-planning" in transcript and "Revised plan" in transcript


def test_controller_glitch_is_redone_without_replanning(run_episode) -> None:
    result, runner = run_episode(CHILLED, inject=["controller_glitch@3"])
    assert result["success"]
    assert result["replans"] == 0 and result["redos"] == 1
    assert any(e.kind == "redo" for e in runner.log.events)


def _kinds():
    from workbench.sim import load_world

    world = load_world("kitchen-v1")
    try:
        return [k for k in world.failure_kinds() if k != "controller_glitch"]
    finally:
        world.close()


@pytest.mark.parametrize("kind", _kinds())
def test_each_failure_kind_is_recovered(run_episode, kind) -> None:
    instruction = {
        "door_closed": "Put a chilled apple slice on the dining table",
        "grasp_slip": "Put a mug on the dining table",
        "object_moved": "Put a mug on the dining table",
        "object_removed": "Put an apple on the dining table",
    }.get(kind, "Put a mug on the dining table")
    result, runner = run_episode(instruction, inject=[kind])
    assert any(e.kind == "failure_injected" for e in runner.log.events), "the failure never fired"
    assert result["success"], result["stop_reason"]
    # Recovered through VSR: a re-plan, or a redo when another instance is in view.
    assert result["replans"] + result["redos"] >= 1


SUITE = suite_tasks("kitchen-v1")
SAMPLE = [t for i, t in enumerate(SUITE) if i % 20 < 3]


@pytest.mark.parametrize("task", SAMPLE, ids=[t.id for t in SAMPLE])
def test_offline_reasoner_completes_suite_tasks(run_episode, task) -> None:
    result, _ = run_episode(task.instruction, goal=task.goal, seed=task.seed, task_id=task.id)
    assert result["success"], (
        f"{task.instruction}: {result['stop_reason']} {result['goal_conditions']}"
    )


def test_export_load_export_is_identical(run_episode, tmp_path) -> None:
    _, runner = run_episode(CHILLED, inject=["door_closed"])
    first = (runner.session_dir / "session.json").read_text()
    loaded = load_export(runner.session_dir / "session.json")
    assert loaded.to_json() == first
    again = tmp_path / "again.json"
    again.write_text(loaded.to_json())
    assert load_export(again).to_json() == first
    assert build_export(runner.session_dir).to_json() == first
    write_exports(runner.session_dir)
    assert (runner.session_dir / "session.json").read_text() == first


def test_static_variant_does_not_replan(run_episode) -> None:
    result, _ = run_episode(CHILLED, inject=["door_closed"], variant="static")
    assert result["replans"] == 0
    assert not result["success"]


def test_a_subscriber_of_persisted_events_only_gets_no_motion_frames(
    kitchen, offline_model, tmp_path, monkeypatch
) -> None:
    """A console's progress has no use for motion frames: the world computes none for it."""
    from workbench.session.runner import EpisodeConfig, EpisodeRunner

    runner = EpisodeRunner(
        EpisodeConfig(instruction="Put the apple in the fridge"),
        world=kitchen,
        model=offline_model,
        session_dir=tmp_path / "quiet",
    )
    quiet: list[str] = []
    runner.log.subscribe(lambda e: quiet.append(e.kind), live=False)
    assert runner.log.has_subscribers and not runner.log.wants_live
    real_execute = kitchen.execute
    given: list[object] = []

    def execute(subgoal, on_motion=None):
        given.append(on_motion)
        return real_execute(subgoal, on_motion=on_motion)

    monkeypatch.setattr(kitchen, "execute", execute)
    result = runner.run()
    assert result["steps"] and "subgoal_finished" in quiet and "motion" not in quiet
    assert given and all(m is None for m in given), "no motion callback for nobody"
    seen: list[str] = []
    runner.log.subscribe(seen.append)
    assert runner.log.wants_live
