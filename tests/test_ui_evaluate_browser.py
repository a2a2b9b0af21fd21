"""The Evaluate tab in real Chromium: start a run (five Heat records), watch its rows fill, open an episode, stop it,
resume it; compare a socratic and a static run and see the records that flipped."""

from __future__ import annotations

import os
import re
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from ui_support import (
    button,
    choose,
    chromium_context,
    open_workbench,
    require_browser,
    served,
    text_input,
    wait_for,
)

from workbench.session.live import LiveConfig
from workbench.session.runs import RunFolder, list_runs
from workbench.ui.app import WorkbenchApp

require_browser()

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT.parent / "shared" / "data" / "alfred" / "valid_seen.jsonl"
SHOTS = ROOT / "artifacts" / "screenshots"


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[WorkbenchApp]:
    if not DATA.is_file():
        pytest.skip(f"the shared ALFRED file {DATA} is not here")
    root = tmp_path_factory.mktemp("evaluate")
    config = LiveConfig(sessions_root=root / "sessions", speed=10.0, alfred=str(DATA))
    with served(config, runs_root=root / "runs") as app:
        yield app


@pytest.fixture(scope="module")
def page(server: WorkbenchApp) -> Iterator[object]:
    with chromium_context() as ctx:
        pg = open_workbench(ctx, server.url)
        pg.get_by_role("tab", name="Evaluate", exact=True).click()
        yield pg


def fill(page, label: str, value: str) -> None:
    box = text_input(page, label)
    box.fill(value)
    box.press("Enter")


def shot(page, name: str) -> None:
    SHOTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(SHOTS / f"{name}.png"), full_page=True)


def table_rows(page) -> int:
    """Episode rows in the Evaluate table (each begins with ✓ or ✗)."""
    return page.evaluate(
        "Array.from(document.querySelectorAll('tr')).filter("
        "r => /^[✓✗]/.test((r.cells[0] || {}).innerText || '')).length"
    )


def test_start_watch_open_stop_and_resume_a_run(server: WorkbenchApp, page) -> None:
    ev = server.evaluate
    choose(page, "Of type", "Heat")  # long enough for Stop to land mid-run
    fill(page, "Sample N", "5")
    fill(page, "Workers", "1")
    wait_for(
        lambda: (
            int(ev.sample.value) == 5
            and int(ev.workers.value) == 1
            and ev.task_type.value == "Heat"
        ),
        10,
        "the settings",
    )
    button(page, "Start").click()
    wait_for(lambda: table_rows(page) >= 2, 240, "two rows in the table")
    button(page, "Stop").click()
    shot(page, "10-evaluate-running")
    wait_for(lambda: ev._proc is None, 120, "the run to stop")
    run = ev._run
    assert run is not None
    meta = RunFolder.open(run.path).meta()
    done = len(run.rows())
    assert meta["state"] == "stopped" and 2 <= done < 5
    page.get_by_text("stopped", exact=False).first.wait_for(timeout=10_000)

    # One of its episodes, in the session viewer.
    page.get_by_label("Episode", exact=True).click()
    page.get_by_role("option").nth(1).click()
    button(page, "Open episode").click()
    page.get_by_text("(read-only)", exact=False).first.wait_for(timeout=20_000)
    button(page, "Episode in 3D").click()
    wait_for(lambda: server.sessions.last_replay is not None, 120, "its 3D replay")
    assert server.sessions.last_replay.session_id in str(ev._episodes[ev.episode.value]["session"])

    # Resume it from Past runs: the rest runs, nothing twice.
    label = next(k for k, p in ev._run_paths.items() if p == run.path)
    choose(page, "Past run", label)
    button(page, "Resume").click()
    wait_for(
        lambda: ev._proc is None and RunFolder.open(run.path).meta()["state"] == "finished",
        300,
        "the resumed run to finish",
    )
    rows = run.rows()
    assert len(rows) == 5 and len({r["id"] for r in rows}) == 5
    wait_for(lambda: table_rows(page) == 5, 30, "every row")
    shot(page, "11-evaluate-resumed")


def test_compare_two_runs_and_see_what_flipped(server: WorkbenchApp, page) -> None:
    runs = server.evaluate.runs_root
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    for name, extra in (("socratic", []), ("static", ["--variant", "static"])):
        p = subprocess.run(
            [
                sys.executable, "-m", "workbench.cli", "eval", "alfred", "--dataset", str(DATA),
                "--task-type", "Pick", "--sample", "10", "--inject-rate", "0.3", "--workers", "2",
                "--run", str(runs / f"z-{name}"), *extra,
            ],
            capture_output=True, text=True, timeout=600, env=env,
        )  # fmt: skip
        assert p.returncode in (0, 1), p.stderr[-2000:]
    assert {"z-socratic", "z-static"} <= {r["id"] for r in list_runs(runs)}
    server.evaluate.refresh_runs()
    time.sleep(0.5)
    labels = server.evaluate._run_paths
    choose(page, "Run A", next(k for k in labels if k.startswith("z-socratic")))
    choose(page, "Run B", next(k for k in labels if k.startswith("z-static")))
    button(page, "Compare").click()
    page.get_by_text("McNemar", exact=False).first.wait_for(timeout=30_000)
    page.get_by_text("10 records both ran", exact=False).first.wait_for(timeout=10_000)
    flips = server.evaluate.flipped.options
    assert len(flips) > 1, "socratic and static at inject 0.3 differ on some of ten records"
    aligned = page.get_by_text(re.compile("they diverge|The final plans are the same"))
    aligned.first.wait_for(timeout=10_000)
    shot(page, "12-evaluate-compare")
