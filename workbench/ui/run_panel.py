"""The Run panel: scene, backend and planner, the instruction, the loop's buttons, speed,
injection, status.

The Planner menu lists every registered planner (the built-in variants, installed plug-ins, and
a ``serve --planner`` spec); the next Plan uses the one chosen. The ``openai`` backend's endpoint
is chosen among those the command line gave (``Endpoint``: ``serve --base-url`` as ``default``
and every ``--endpoint NAME=URL``); only ``serve --allow-browser-endpoints`` makes it a free
``Base URL`` field, and such a URL never gets the key.

With ``serve --alfred FILE`` it also holds the ALFRED picker (:mod:`workbench.ui.alfred_picker`),
and after an episode with a goal it lists the goal's conditions, each met or not.

After Plan, the Goal field shows the goal the episode will be judged by, as conditions in the
grammar of ``run --goal`` ("Knife in SinkBasin"), with its source and, for the planner's own
reading, any doubt about it. The person may edit or clear it; Step or Run then confirms it (the
goal becomes theirs, source ``user``).

Its callbacks only turn a click into a :class:`~workbench.session.live.LiveSession` command; a
refused command becomes a notification for the person who clicked.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import Any
from urllib.parse import urlsplit

from workbench.core.errors import WorkbenchError
from workbench.core.redact import redact_url
from workbench.core.types import Goal
from workbench.session.goals import describe_goal
from workbench.session.live import (
    BUSY,
    MAX_SPEED,
    MIN_SPEED,
    LiveSession,
    Status,
    describe_planner,
)
from workbench.session.runner import ModelConfig
from workbench.ui.alfred_picker import AlfredPicker
from workbench.ui.text import escape

DEFAULT_INSTRUCTION = "Put a chilled apple slice on the dining table"
BACKENDS = ("offline", "openai")
NO_ENDPOINT = "(none given)"
KEY_ENV_VARS = ("WORKBENCH_API_KEY", "OPENAI_API_KEY")

Notify = Callable[[Any, str, str, str], None]


class RunPanel:
    """Builds the Run controls in the current GUI container."""

    def __init__(
        self, gui: Any, live: LiveSession, notify: Notify, scenes: list[str], failures: list[str]
    ) -> None:
        self.gui = gui
        self.live = live
        self.notify = notify
        cfg = live.model_config
        self.scene = gui.add_dropdown(
            "Scene", options=scenes or [live.scene], initial_value=live.scene
        )
        self.any_endpoint = live.config.allow_browser_endpoints
        """``serve --allow-browser-endpoints``: a free Base URL field instead of the menu."""
        self.endpoints = {
            endpoint_label(name, url): url for name, url in live.config.offered_endpoints().items()
        }
        """The Endpoint menu's labels → the base URLs the command line gave."""
        backends = [b for b in BACKENDS if b == "offline" or self.endpoints or self.any_endpoint]
        self.backend = gui.add_dropdown(
            "Backend",
            options=backends,
            initial_value=cfg.provider if cfg.provider in backends else "offline",
            hint=None
            if len(backends) > 1
            else "openai is offered once `workbench serve` is given an endpoint "
            "(--backend openai --base-url URL --model M, or --endpoint NAME=URL)",
        )
        self.endpoint = gui.add_dropdown(
            "Endpoint",
            options=list(self.endpoints) or [NO_ENDPOINT],
            initial_value=next(
                (k for k, u in self.endpoints.items() if u == cfg.base_url),
                next(iter(self.endpoints), NO_ENDPOINT),
            ),
            hint="the endpoints `workbench serve` was given (--base-url, --endpoint NAME=URL)",
        )
        self.base_url = gui.add_text(
            "Base URL",
            redact_url(cfg.base_url or ""),
            hint="an OpenAI-compatible endpoint, e.g. http://127.0.0.1:8000/v1 "
            "(the key goes only to the command line's endpoints)",
        )
        self.model = gui.add_text("Model", cfg.model or "", hint="the model name at that endpoint")
        self.key_note = gui.add_markdown(self._key_note())
        chosen = live.config.variant
        self.planner = gui.add_dropdown(
            "Planner", options=live.config.offered_planners(), initial_value=chosen
        )
        self.planner_note = gui.add_markdown(self._planner_note())
        self.alfred: AlfredPicker | None = None
        """The ALFRED picker, when the session was given a records file."""
        if live.config.alfred:
            self.alfred = AlfredPicker(gui, live, notify, self._fill_instruction)
        self.instruction = gui.add_text(
            "Instruction", DEFAULT_INSTRUCTION, hint="what the robot should do, in plain English"
        )
        self.goal_field = gui.add_text(
            "Goal",
            "",
            hint="the goal the episode is judged by, shown after Plan; edit or clear it, and "
            "Step or Run confirms it ('Knife in SinkBasin; Mug heated')",
        )
        self.goal_note = gui.add_markdown("", visible=False)
        self._goal_shown = ""
        """The Goal field's text as last shown (an edit differs from it)."""
        self.plan_button = gui.add_button("Plan", hint="self-questioning, then a subgoal plan")
        self.step_button = gui.add_button("Step", hint="execute the next subgoal")
        self.run_button = gui.add_button("Run", hint="execute subgoals until the end")
        self.pause_button = gui.add_button("Pause", hint="stop after the current subgoal")
        self.reset_button = gui.add_button("Reset", hint="end the episode and reset the scene")
        self.status = gui.add_text("Status", live.status.value, disabled=True)
        self.progress = gui.add_progress_bar(0.0, animated=False)
        self.detail = gui.add_markdown(escape(live.detail))
        self.goal = gui.add_markdown("", visible=False)
        """The goal conditions of the last finished episode that had a goal."""
        self.speed = gui.add_slider(
            "Speed",
            min=MIN_SPEED,
            max=MAX_SPEED,
            step=0.25,
            initial_value=live.speed,
            hint="× normal pace; 10 = no pauses",
        )
        self.failure = gui.add_dropdown(
            "Inject failure",
            options=failures or ["(none registered)"],
            initial_value=(failures or ["(none registered)"])[0],
        )
        self.inject_button = gui.add_button(
            "Inject", hint="arm it: it fires at the next subgoal where it applies"
        )
        self.follow = gui.add_checkbox(
            "Follow camera", True, hint="keep the 3D view behind the agent"
        )
        self._update_backend_fields()

        self.backend.on_update(lambda _: self._update_backend_fields())
        self.planner.on_update(lambda _: self._show_planner_note())
        self.scene.on_update(self._on_scene)
        self.plan_button.on_click(self._on_plan)
        self.step_button.on_click(lambda e: self._command(e, self._confirmed(self.live.step)))
        self.run_button.on_click(
            lambda e: self._command(
                e,
                self._confirmed(
                    lambda: self.live.run(self.instruction.value, model=self.model_config())
                ),
            )
        )
        self.pause_button.on_click(lambda e: self._command(e, self.live.pause))
        self.reset_button.on_click(lambda e: self._command(e, self.live.reset))
        self.speed.on_update(
            lambda e: self._command(e, lambda: self.live.set_speed(self.speed.value))
        )
        self.inject_button.on_click(
            lambda e: self._command(e, lambda: self.live.inject(self.failure.value))
        )
        self._steps_total = 0

    # -- callbacks (viser's thread pool) ------------------------------------------------------
    def _command(self, event: Any, fn: Callable[[], None]) -> None:
        try:
            fn()
        except WorkbenchError as err:
            self.notify(getattr(event, "client", None), "Not now", str(err), "warning")

    def _confirmed(self, fn: Callable[[], None]) -> Callable[[], None]:
        """``fn``, after handing an edited Goal field to the episode."""

        def go() -> None:
            typed = self.goal_field.value
            if " ".join(typed.split()) != " ".join(self._goal_shown.split()):
                self.live.set_goal(typed)
                self._goal_shown = typed
            fn()

        return go

    def model_config(self) -> ModelConfig:
        """The backend the fields describe (the key is never part of it)."""
        base = self.live.model_config
        if self.backend.value == "offline":
            return ModelConfig(provider="offline", chunk_delay_s=base.chunk_delay_s)
        if self.any_endpoint:
            typed = self.base_url.value.strip()
            # The field shows a command-line URL without its credentials; typed back, it is that URL.
            shown = {redact_url(u): u for u in self.endpoints.values()}
            url = shown.get(typed, typed) or None
        else:
            url = self.endpoints.get(self.endpoint.value)
        return ModelConfig(
            provider=self.backend.value,
            base_url=url,
            model=self.model.value.strip() or None,
        )

    def _fill_instruction(self, text: str) -> None:
        self.instruction.value = text

    def _on_plan(self, event: Any) -> None:
        text = self.instruction.value
        planner = self.planner.value
        self._command(
            event, lambda: self.live.plan(text, model=self.model_config(), planner=planner)
        )

    def _on_scene(self, event: Any) -> None:
        wanted = self.scene.value
        if wanted == self.live.scene:
            return
        try:
            self.live.set_scene(wanted)
        except WorkbenchError as err:
            self.notify(getattr(event, "client", None), "Scene not changed", str(err), "warning")
            self.scene.value = self.live.scene

    def _key_note(self) -> str:
        found = next((v for v in KEY_ENV_VARS if os.environ.get(v)), None)
        where = (
            "sent only to the endpoints the command line gave"
            if self.any_endpoint
            else "sent only to these endpoints"
        )
        if found:
            return f"<sub>API key: from ${found} (never stored; {where})</sub>"
        return "<sub>API key: none set (export WORKBENCH_API_KEY or OPENAI_API_KEY before `workbench serve`; local servers need none)</sub>"

    def _planner_note(self) -> str:
        about = describe_planner(self.planner.value)
        return f"<sub>{escape(about)}</sub>" if about else ""

    def _show_planner_note(self) -> None:
        self.planner_note.content = self._planner_note()

    def _update_backend_fields(self) -> None:
        remote = self.backend.value != "offline"
        self.endpoint.visible = remote and not self.any_endpoint
        self.base_url.visible = remote and self.any_endpoint
        self.model.visible = remote
        self.key_note.visible = remote

    # -- render thread ---------------------------------------------------------------------
    def show_status(self, status: Status, detail: str) -> None:
        self.status.value = status.value
        self.detail.content = escape(detail) if detail else ""
        self.progress.animated = status in BUSY
        if status == Status.IDLE:
            self.progress.value = 0.0
        elif status == Status.SUCCEEDED:
            self.progress.value = 100.0

    def handle(self, e: Any) -> None:
        if e.kind == "plan":
            self._steps_total = len(e.plan.subgoals)
            self.progress.value = 100.0 * e.start_index / max(1, self._steps_total)
        elif e.kind == "subgoal_finished" and e.success and self._steps_total:
            self.progress.value = min(100.0, 100.0 * (e.index + 1) / self._steps_total)
        elif e.kind == "episode":
            self.goal.visible = False
            self._show_goal("", "")
        elif e.kind == "goal":
            self._show_goal(describe_goal(Goal.model_validate(e.goal)), e.source, e.doubt)
        elif e.kind == "episode_finished" and e.goal is not None:
            self.goal.content = goal_lines(e.goal.conditions)
            self.goal.visible = True
        elif e.kind == "scene":
            self.goal.visible = False
            if self.alfred is not None:
                self.alfred.show_loaded(getattr(e, "record", None))
            if e.scene != self.scene.value and e.scene in self.scene.options:
                self.scene.value = e.scene
            if e.failures and tuple(self.failure.options) != tuple(e.failures):
                self.failure.options = list(e.failures)
                self.failure.value = e.failures[0]

    def _show_goal(self, text: str, source: str, doubt: str = "") -> None:
        self._goal_shown = text
        self.goal_field.value = text
        note = f"goal from {_SOURCE_WORDS.get(source, 'the ' + source)}" if source else ""
        if doubt:
            note += f": not confirmed ({doubt}); edit it to judge by your own goal"
        self.goal_note.content = f"<sub>{escape(note)}</sub>" if note else ""
        self.goal_note.visible = bool(note)


_SOURCE_WORDS = {
    "task": "the suite task",
    "alfred": "the ALFRED record",
    "user": "you",
    "planner": "the planner's reading",
}
"""How a goal's source (:data:`workbench.core.types.GOAL_SOURCES`) is said under the goal."""


def goal_lines(conditions: list[tuple[str, bool]]) -> str:
    """Markdown: the goal's conditions, each marked met (✓) or not (✗)."""
    met = sum(1 for _, ok in conditions if ok)
    rows = [f"- {'✓' if ok else '✗'} {escape(desc)}" for desc, ok in conditions]
    return "\n".join([f"**Goal conditions:** {met}/{len(conditions)} met", "", *rows])


def endpoint_label(name: str, url: str) -> str:
    """``name · host:port/path`` for the Endpoint menu (never a URL's user or password)."""
    parts = urlsplit(url)
    where = (parts.hostname or "") + (f":{parts.port}" if parts.port else "") + parts.path
    return f"{name} · {where or url.split('@')[-1]}"
