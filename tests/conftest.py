"""Shared fixtures: one built kitchen per test session (worlds reset by seed), offline model."""

from __future__ import annotations

import os

import pytest


@pytest.fixture(scope="session", autouse=True)
def _runs_in_a_temporary_folder(tmp_path_factory: pytest.TempPathFactory) -> None:
    """Evaluations the tests start write their run folders here, not into the checkout."""
    os.environ.setdefault("WORKBENCH_RUNS_DIR", str(tmp_path_factory.mktemp("runs")))


@pytest.fixture(scope="session")
def kitchen():
    from workbench.sim import load_world

    world = load_world("kitchen-v1")
    yield world
    world.close()


@pytest.fixture(scope="session")
def offline_model():
    from workbench.llm.registry import make_model

    return make_model("offline")


@pytest.fixture
def run_episode(kitchen, offline_model, tmp_path):
    """Run one episode on the shared kitchen; returns (result, runner)."""
    from workbench.session.runner import EpisodeConfig, EpisodeRunner

    def go(instruction: str, **kw):
        cfg = EpisodeConfig(instruction=instruction, **kw)
        runner = EpisodeRunner(
            cfg,
            world=kitchen,
            model=offline_model,
            session_dir=tmp_path / f"s{len(list(tmp_path.iterdir()))}",
        )
        return runner.run(), runner

    return go
