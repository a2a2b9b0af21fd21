"""Helpers shared by the tests that drive the workbench's viser app from Python."""

from __future__ import annotations

import os
import shutil
import tempfile
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

from workbench.session.live import LiveConfig, LiveSession
from workbench.ui.app import WorkbenchApp

CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


def wait_for(pred: Callable[[], bool], timeout: float = 90.0, what: str = "condition") -> None:
    """Poll ``pred`` until it holds; fail naming ``what`` after ``timeout`` seconds."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if pred():
            return
        time.sleep(0.02)
    raise AssertionError(f"timed out waiting for {what}")


def require_browser() -> None:
    """Skip the calling test module unless Chromium and Playwright are installed."""
    import pytest

    if not os.path.exists(CHROMIUM):
        pytest.skip(
            f"{CHROMIUM} not found: install Debian's chromium to run the browser tests",
            allow_module_level=True,
        )
    pytest.importorskip("playwright.sync_api", reason="playwright (PyPI) is not installed")


@contextmanager
def served(config: LiveConfig, **app_options: Any) -> Iterator[WorkbenchApp]:
    """The workbench on a live session of ``config``, on a free port; everything closed after."""
    live = LiveSession(config)
    app = WorkbenchApp(live, host="127.0.0.1", port=0, **app_options)  # open ``app.url``
    live.start()
    assert live.wait_ready(120)
    try:
        yield app
    finally:
        live.close()
        app.close(stop_server=False)
        app.server.stop()


@contextmanager
def chromium_context() -> Iterator[Any]:
    """Headless Chromium with a fresh profile (Playwright's persistent context), closed after."""
    from playwright import sync_api

    profile = tempfile.mkdtemp(prefix="wb-chromium-")
    try:
        with sync_api.sync_playwright() as p:
            ctx = p.chromium.launch_persistent_context(
                profile,
                executable_path=CHROMIUM,
                headless=True,
                args=CHROMIUM_ARGS,
                viewport={"width": 1600, "height": 1000},
                accept_downloads=True,
            )
            yield ctx
            ctx.close()
    finally:
        shutil.rmtree(profile, ignore_errors=True)


def open_workbench(context: Any, url: str) -> Any:
    """A new tab on the workbench at ``url``, once its GUI and 3D view have settled."""
    page = context.new_page()
    page.goto(url)
    page.get_by_role("button", name="Plan", exact=True).wait_for(timeout=30_000)
    # With meshes in the scene the page stalls a few seconds while SwiftShader compiles shaders.
    page.wait_for_function(
        "document.querySelector(\"canvas[data-engine^='three.js']\") !== null", timeout=30_000
    )
    time.sleep(3.5)
    close = page.locator("button.mantine-Notification-closeButton")
    if close.count():  # viser's "software WebGL" warning covers part of the screenshots
        close.first.click()
    return page


def text_input(page: Any, label: str) -> Any:
    """The input inside the innermost viser row whose label is ``label``."""
    row = page.locator("div.mantine-Flex-root").filter(has=page.get_by_text(label, exact=True)).last
    return row.locator("input:not([type=hidden]), textarea").first


def wait_status(page: Any, wanted: tuple[str, ...], timeout: float = 90.0) -> str:
    """Wait until the Run panel's Status reads one of ``wanted``; fail naming what it read."""
    end = time.monotonic() + timeout
    value = ""
    while time.monotonic() < end:
        value = text_input(page, "Status").input_value()
        if value in wanted:
            return value
        time.sleep(0.1)
    raise AssertionError(f"status stayed {value!r}, wanted one of {wanted}")


def choose(page: Any, label: str, option: str) -> None:
    """Pick ``option`` in the dropdown labelled ``label``."""
    page.get_by_label(label, exact=True).click()
    page.get_by_role("option", name=option, exact=True).click()


def button(page: Any, name: str) -> Any:
    return page.get_by_role("button", name=name, exact=True)
