"""The 3D replay in real headless Chromium, served by a plain static file server and opened
from disk, with no workbench (and no viser) server running: it loads, plays, and the scene
moves between two playback times."""

from __future__ import annotations

import functools
import http.server
import io
import json
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from ui_support import chromium_context, require_browser

from workbench.cli import main

require_browser()

INSTRUCTION = "Put the apple on the dining table"
CANVAS = "canvas[data-engine^='three.js']"
TIME_INPUT = "input.mantine-NumberInput-input"


@pytest.fixture(scope="module")
def replay(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("replay3d-browser")
    run = ["run", "--scene", "kitchen-v1", "--instruction", INSTRUCTION, "--quiet"]
    assert main([*run, "--out", str(root / "session")]) == 0
    assert main(["export", str(root / "session"), "--3d", str(root / "replay")]) == 0
    return root / "replay"


class _Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format: str, *args: Any) -> None:
        pass


@pytest.fixture(scope="module")
def static_url(replay: Path) -> Iterator[str]:
    """The replay folder on Python's plain static file server, on a free port."""
    handler = functools.partial(_Quiet, directory=str(replay))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}"
    finally:
        server.shutdown()
        server.server_close()
        thread.join(5)


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    with chromium_context() as ctx:
        yield ctx


def _open(browser: Any, url: str) -> tuple[Any, list[str]]:
    page = browser.new_page()
    logs: list[str] = []
    page.on("console", lambda m: logs.append(m.text))
    page.goto(url)
    page.wait_for_function(f'document.querySelector("{CANVAS}") !== null', timeout=30_000)
    page.locator(TIME_INPUT).wait_for(timeout=30_000)
    return page, logs


def _seek(page: Any, t: float) -> np.ndarray:
    """Pause at playback time ``t`` and return the 3D view's pixels once it has rendered: two
    screenshots a moment apart that agree (a busy machine renders late)."""
    from PIL import Image

    def shot() -> np.ndarray:
        png = page.locator(CANVAS).screenshot()
        return np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(np.int16)

    page.locator(TIME_INPUT).fill(f"{t:.1f}")
    time.sleep(1.5)
    last = shot()
    end = time.monotonic() + 20
    while time.monotonic() < end:
        time.sleep(0.7)
        now = shot()
        if _changed(last, now) < 200:
            return now
        last = now
    return last


def _changed(a: np.ndarray, b: np.ndarray) -> int:
    return int((np.abs(a - b).sum(axis=-1) > 40).sum())


def _blank(pixels: np.ndarray) -> bool:
    """A canvas that has drawn nothing (or lost its WebGL context) is one colour."""
    return int(pixels.std(axis=(0, 1)).max()) < 3


def _start_and_end(page: Any, duration: float) -> tuple[np.ndarray, np.ndarray]:
    """The 3D view near the start and near the end of playback, each seek confirmed in the
    time box and rendered (not blank)."""
    frames = []
    for t in (0.3, duration - 0.5):
        pixels = _seek(page, t)
        assert abs(float(page.locator(TIME_INPUT).input_value()) - t) < 0.6, (
            f"the time box did not take {t:.1f}"
        )
        frames.append(pixels)
    return frames[0], frames[1]


def test_served_replay_plays_and_the_scene_moves(browser: Any, static_url: str, replay: Path):
    duration = json.loads((replay / "replay.json").read_text())["duration_s"]
    moved_each: list[int] = []
    # a machine loaded by the rest of the suite sometimes leaves software WebGL a frame behind
    # (both seeks show the same picture); a fresh page is tried, up to three in all
    for _attempt in range(3):
        page, logs = _open(browser, f"{static_url}/index.html")
        try:
            seen = set()
            end = time.monotonic() + 30
            while len(seen) < 3 and time.monotonic() < end:
                seen.add(page.locator(TIME_INPUT).input_value())
                time.sleep(0.3)
            assert len(seen) >= 3, f"the playback time did not advance: {seen}"
            assert any("Embedded data loaded" in line for line in logs), logs
            # viser's notifications (the "software WebGL" warning) sit over the canvas
            page.add_style_tag(
                content=".mantine-Notifications-root, .mantine-Notification-root "
                "{ display: none !important; }"
            )
            start, finish = _start_and_end(page, duration)
            page.screenshot(path=str(replay.parent / "replay-end.png"))
        finally:
            page.close()
        if _blank(start) or _blank(finish):
            moved_each.append(-1)
            continue
        # the scene at its end (the apple on the table, the agent beside it) is not its start;
        # the recorded poses themselves are checked in tests/test_replay3d.py
        moved_each.append(_changed(start, finish))
        if moved_each[-1] > 1000:
            break
    assert moved_each[-1] > 1000, f"pixels changed between start and end, per page: {moved_each}"


def test_the_replay_opens_from_disk(browser: Any, replay: Path) -> None:
    page, logs = _open(browser, (replay / "index.html").as_uri())
    try:
        page.wait_for_function(
            f'document.querySelector("{TIME_INPUT}").value !== "0.0"', timeout=30_000
        )
        assert any("Embedded data loaded" in line for line in logs), logs
    finally:
        page.close()


def test_viser_client_plays_the_recording_file(browser: Any, static_url: str) -> None:
    page, logs = _open(browser, f"{static_url}/viewer.html?playbackPath=replay.viser")
    try:
        assert any("File loaded" in line for line in logs), logs
    finally:
        page.close()
