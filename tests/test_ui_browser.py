"""End to end in real headless Chromium (Playwright): the workbench as a person uses it.

One server (the real kitchen, the offline reasoner) and one browser serve every test in this
file, in order. Screenshots go to ``artifacts/screenshots/``.
"""

from __future__ import annotations

import io
import shutil
import time
import zipfile
from collections.abc import Iterator
from pathlib import Path

import pytest
from ui_support import (
    button,
    chromium_context,
    open_workbench,
    require_browser,
    served,
    text_input,
    wait_status,
)

from workbench.prompts import PromptLibrary, default_prompts_dir
from workbench.session.export import load_export
from workbench.session.live import LiveConfig
from workbench.ui.app import WorkbenchApp

require_browser()
pytestmark = pytest.mark.browser

INSTRUCTION = "Put a chilled apple slice on the dining table"
SHOTS = Path(__file__).resolve().parents[1] / "artifacts" / "screenshots"
# Counts text changes in the Reasoning panel, from inside the page (not by polling from Python).
OBSERVER_JS = """
() => {
  window.__mutations = 0;
  window.__texts = [];
  const obs = new MutationObserver(() => {
    window.__mutations += 1;
    const t = document.body.innerText;
    if (window.__texts.length < 400) window.__texts.push(t.length);
  });
  obs.observe(document.body, {subtree: true, childList: true, characterData: true});
}
"""


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[WorkbenchApp]:
    root = tmp_path_factory.mktemp("browser")
    prompts = root / "prompts"
    shutil.copytree(default_prompts_dir(), prompts)
    config = LiveConfig(sessions_root=root / "sessions", prompts_dir=str(prompts), speed=2.0)
    with served(config) as app:
        yield app


@pytest.fixture(scope="module")
def browser_context(server: WorkbenchApp) -> Iterator[object]:
    with chromium_context() as ctx:
        yield ctx


@pytest.fixture(scope="module")
def page(server: WorkbenchApp, browser_context) -> object:
    pg = open_workbench(browser_context, server.url)
    pg.evaluate(OBSERVER_JS)
    return pg


def shot(page, name: str) -> None:
    SHOTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(SHOTS / f"{name}.png"))


def set_speed(page, value: float) -> None:
    box = text_input(page, "Speed")
    box.fill(str(value))
    box.press("Enter")


def test_plan_streams_qa_then_run_succeeds(server: WorkbenchApp, page) -> None:
    page.get_by_role("tab", name="Run", exact=True).click()
    text_input(page, "Instruction").fill(INSTRUCTION)
    before = page.evaluate("window.__mutations")
    button(page, "Plan").click()
    wait_status(page, ("planning",), 20)
    page.get_by_text("Socratic Task Decomposer", exact=False).first.wait_for(timeout=20_000)
    page.get_by_text("Q1", exact=False).first.wait_for(timeout=20_000)
    shot(page, "01-planning")
    wait_status(page, ("ready",), 60)
    streamed = page.evaluate("window.__mutations") - before
    assert streamed > 10, f"the self-QA should stream in ({streamed} page updates)"
    page.get_by_text("pending", exact=False).first.wait_for(timeout=10_000)
    assert page.get_by_text("Task Planner", exact=False).count() >= 1
    set_speed(page, 10)
    button(page, "Run").click()
    assert wait_status(page, ("succeeded", "failed"), 120) == "succeeded"
    page.get_by_text("succeeded —", exact=False).first.wait_for(timeout=10_000)
    assert page.locator("img[src^='blob:']").count() >= 1, "the camera frame is shown"
    shot(page, "03-finished-run")


def test_inject_door_closed_shows_a_vsr_card_and_a_revised_plan(
    server: WorkbenchApp, browser_context, page
) -> None:
    other = browser_context.new_page()  # a second tab on the same live session
    other.goto(server.url)
    set_speed(page, 2)
    page.get_by_label("Inject failure").click()
    page.get_by_role("option", name="door_closed", exact=True).click()
    button(page, "Inject").click()
    text_input(page, "Instruction").fill(INSTRUCTION)
    button(page, "Plan").click()
    wait_status(page, ("ready",), 60)
    button(page, "Run").click()
    page.get_by_text("VSR · step", exact=False).first.wait_for(timeout=90_000)
    other.close()  # closing a tab mid-run does not stop the run
    page.get_by_text("Revision:", exact=False).first.wait_for(timeout=60_000)
    page.get_by_text("VSR · step", exact=False).first.evaluate(
        "e => e.scrollIntoView({block: 'start'})"
    )
    time.sleep(0.3)
    shot(page, "02-failed-step-vsr")
    set_speed(page, 10)
    assert wait_status(page, ("succeeded", "failed"), 120) == "succeeded"
    page.get_by_text("↺ revised", exact=False).first.wait_for(timeout=10_000)
    assert page.get_by_text("v2", exact=False).count() >= 1


def test_edited_prompt_is_recorded_by_the_next_plan(server: WorkbenchApp, page) -> None:
    page.get_by_role("tab", name="Prompts", exact=True).click()
    page.get_by_role("tab", name="tp", exact=True).click()
    editor = text_input(page, "tp.md")
    editor.fill(editor.input_value().rstrip("\n") + "\nKeep the plan short.\n")
    button(page, "Save").click()
    page.get_by_text("tp saved", exact=False).first.wait_for(timeout=10_000)
    shot(page, "04-prompts")
    new_hash = PromptLibrary(server.live.config.prompts_dir).get("tp").hash
    page.get_by_role("tab", name="Run", exact=True).click()
    text_input(page, "Instruction").fill(INSTRUCTION)
    button(page, "Plan").click()
    wait_status(page, ("ready",), 60)
    hashes = {
        e.template: e.template_hash
        for e in load_export(server.live.session_dir).events
        if e.kind == "llm_request"
    }
    assert hashes["tp"] == new_hash


def test_export_downloads_a_session_that_loads_back(
    server: WorkbenchApp, page, tmp_path: Path
) -> None:
    page.get_by_role("tab", name="Sessions", exact=True).click()
    with page.expect_download(timeout=20_000) as info:
        button(page, "Export").click()
    path = tmp_path / info.value.suggested_filename
    info.value.save_as(path)
    with zipfile.ZipFile(io.BytesIO(path.read_bytes())) as z:
        assert {"session.json", "transcript.md"} <= set(z.namelist())
        (tmp_path / "session.json").write_bytes(z.read("session.json"))
    export = load_export(tmp_path / "session.json")
    assert export.session_id == server.live.session_dir.name
    button(page, "Refresh").click()
    button(page, "Open").click()
    page.get_by_text("(read-only)", exact=False).first.wait_for(timeout=10_000)
    shot(page, "05-session-viewer")
    button(page, "Close viewer").click()
    page.get_by_role("tab", name="Run", exact=True).click()


def test_empty_instruction_gives_a_notification_and_nothing_breaks(
    server: WorkbenchApp, page
) -> None:
    button(page, "Reset").click()
    wait_status(page, ("idle",), 30)
    text_input(page, "Instruction").fill("")
    button(page, "Plan").click()
    page.get_by_text("the instruction is empty", exact=False).first.wait_for(timeout=10_000)
    assert text_input(page, "Status").input_value() == "idle"
    text_input(page, "Instruction").fill(INSTRUCTION)
    button(page, "Plan").click()
    wait_status(page, ("ready",), 60)
