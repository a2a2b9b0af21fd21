"""Shared fixtures: one built kitchen per test session (worlds reset by seed), offline model."""

from __future__ import annotations

import pytest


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
