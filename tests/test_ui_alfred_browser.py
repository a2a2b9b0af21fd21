"""The ALFRED picker in real headless Chromium (Playwright): ``serve --alfred`` as a person uses it.

A server on the shared ALFRED file (the offline reasoner): filter the records by room, pick the
living-room vase record, see its instruction filled in and its room built, run it, and read the
goal's conditions, met, in the Run panel. Screenshots go to ``artifacts/screenshots/``.
"""

from __future__ import annotations

import re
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
    wait_status,
)

from workbench.session.live import LiveConfig
from workbench.ui.app import WorkbenchApp

require_browser()
pytestmark = pytest.mark.browser

DATA = Path(__file__).resolve().parents[2] / "shared" / "data" / "alfred" / "valid_seen.jsonl"
SHOTS = Path(__file__).resolve().parents[1] / "artifacts" / "screenshots"
VASE = "Place a vase on a coffee table"
"""Record 3 of the file: a living-room Pick that the offline planner solves."""


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[WorkbenchApp]:
    if not DATA.is_file():
        pytest.skip(f"the shared ALFRED file {DATA} is not here")
    root = tmp_path_factory.mktemp("alfred-browser")
    with served(LiveConfig(sessions_root=root / "sessions", speed=10.0, alfred=str(DATA))) as app:
        yield app


@pytest.fixture(scope="module")
def page(server: WorkbenchApp) -> Iterator[object]:
    with chromium_context() as ctx:
        yield open_workbench(ctx, server.url)


def test_pick_a_living_room_record_then_run_it_and_see_its_goal_met(
    server: WorkbenchApp, page
) -> None:
    page.get_by_role("tab", name="Run", exact=True).click()
    page.get_by_text("820 records from valid_seen.jsonl", exact=False).wait_for(timeout=10_000)
    choose(page, "Room", "living_room")
    page.get_by_text("; 129 match", exact=False).wait_for(timeout=10_000)
    page.get_by_label("Record", exact=True).click()
    option = page.get_by_role("option", name=re.compile(r"^3 · Pick · living_room · Place a vase"))
    option.wait_for(timeout=10_000)
    SHOTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(SHOTS / "06-alfred-records.png"))
    option.click()
    page.get_by_text("loaded: record 3 (living_room)", exact=False).wait_for(timeout=60_000)
    assert text_input(page, "Instruction").input_value() == VASE
    assert server.live.scene == "FloorPlan207"
    assert text_input(page, "Scene").input_value() == "FloorPlan207"
    page.screenshot(path=str(SHOTS / "07-alfred-picked.png"))
    button(page, "Plan").click()
    wait_status(page, ("ready",), 60)
    button(page, "Run").click()
    assert wait_status(page, ("succeeded", "failed"), 120) == "succeeded"
    page.get_by_text("1/1 met", exact=False).wait_for(timeout=10_000)
    assert page.get_by_text("✓ a Vase is in a CoffeeTable", exact=False).count() == 1
    page.screenshot(path=str(SHOTS / "08-alfred-goal-met.png"))


def _trail_points(server: WorkbenchApp) -> int:
    return len(server.scene_view.trail)


@pytest.mark.parametrize(
    "index, room, plan, shot",
    [
        (307, "bedroom", "FloorPlan318", "10-floorplan-bedroom.png"),
        (225, "bathroom", "FloorPlan413", "11-floorplan-bathroom.png"),
    ],
)
def test_a_picked_record_walks_its_own_floor_plan(
    server: WorkbenchApp, page, index: int, room: str, plan: str, shot: str
) -> None:
    page.get_by_role("tab", name="Run", exact=True).click()
    choose(page, "Room", room)
    page.get_by_label("Record", exact=True).click()
    option = page.get_by_role("option", name=re.compile(rf"^{index} · "))
    option.wait_for(timeout=10_000)
    option.click()
    page.get_by_text(f"loaded: record {index} ({room})", exact=False).wait_for(timeout=60_000)
    assert server.live.scene == plan and text_input(page, "Scene").input_value() == plan
    button(page, "Plan").click()
    wait_status(page, ("ready",), 60)
    button(page, "Run").click()
    wait_status(page, ("succeeded", "failed"), 120)
    server.wait_idle()  # the render thread has drawn what the runner published
    wait_for(lambda: _trail_points(server) >= 3, 20, "the walked path drawn on the floor")
    page.screenshot(path=str(SHOTS / shot))


def test_a_floor_plan_from_the_scene_menu_with_a_typed_instruction(
    server: WorkbenchApp, page
) -> None:
    page.get_by_role("tab", name="Run", exact=True).click()
    choose(page, "Scene", "FloorPlan12")
    page.get_by_text("scene FloorPlan12 loaded", exact=False).wait_for(timeout=60_000)
    text_input(page, "Instruction").fill("Put an apple in the fridge")
    button(page, "Plan").click()
    wait_status(page, ("ready",), 60)
    button(page, "Run").click()
    assert wait_status(page, ("succeeded", "failed"), 120) == "succeeded"
    server.wait_idle()
    wait_for(lambda: _trail_points(server) >= 3, 20, "the walked path drawn on the floor")
    page.screenshot(path=str(SHOTS / "09-floorplan-kitchen.png"))
