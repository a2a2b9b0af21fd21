"""The Sessions panel: Export, 3D replay, the recent sessions, and a read-only viewer with a
timeline.

The viewer reads a session's ``events.jsonl`` and frames from disk; it never touches the live
session, so a past session can be scrubbed while another one runs. One 3D replay is written at
a time: a press while one is being written is refused (viser runs callbacks in a thread pool,
so the button's disabled state alone does not stop a second one).
"""

from __future__ import annotations

import contextlib
import io
import json
import threading
import zipfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

from workbench.core.errors import WorkbenchError
from workbench.session.export import build_export, read_events, render_transcript
from workbench.ui.camera import draw_detections, load_frame
from workbench.ui.text import code, escape, shorten

Notify = Callable[[Any, str, str, str], None]
RECENT_LIMIT = 20


def export_zip(session_dir: Path) -> tuple[str, bytes]:
    """``session.json``, ``transcript.md`` and the frames of a session, zipped in memory."""
    session_dir = Path(session_dir)
    export = build_export(session_dir)
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("session.json", export.to_json())
        z.writestr("transcript.md", render_transcript(export))
        frames = session_dir / "frames"
        if frames.is_dir():
            for f in sorted(frames.glob("*.jpg")):
                z.write(f, f"frames/{f.name}", compress_type=zipfile.ZIP_STORED)
    return f"session-{export.session_id}.zip", buf.getvalue()


def session_summary(session_dir: Path) -> dict[str, Any]:
    """Instruction and outcome of a session, read cheaply from its ``events.jsonl``."""
    out: dict[str, Any] = {"id": session_dir.name, "instruction": "", "result": "unfinished"}
    try:
        lines = (session_dir / "events.jsonl").read_text(encoding="utf-8").splitlines()
    except OSError:
        return out
    for line in lines[:4]:
        if '"kind":"instruction"' in line:
            with contextlib.suppress(json.JSONDecodeError):
                out["instruction"] = json.loads(line).get("text", "")
    if lines and '"kind":"episode_finished"' in lines[-1]:
        with contextlib.suppress(json.JSONDecodeError):
            out["result"] = "succeeded" if json.loads(lines[-1]).get("success") else "failed"
    return out


def recorded_planner(session_dir: Path) -> str | None:
    """The planner a session's ``session_started`` names (read from its first lines)."""
    try:
        with (Path(session_dir) / "events.jsonl").open(encoding="utf-8") as f:
            for _, line in zip(range(4), f, strict=False):
                if '"kind":"session_started"' in line:
                    variant = json.loads(line).get("config", {}).get("variant")
                    return variant if isinstance(variant, str) else None
    except (OSError, json.JSONDecodeError):
        return None
    return None


def recent_sessions(root: Path, limit: int = RECENT_LIMIT) -> list[Path]:
    if not root.is_dir():
        return []
    dirs = [p for p in root.iterdir() if p.is_dir() and (p / "events.jsonl").is_file()]
    return sorted(dirs, key=lambda p: p.name, reverse=True)[:limit]


def _subgoal_started(e: Any) -> str:
    again = f" (attempt {e.attempt})" if e.attempt > 1 else ""
    return f"▶ step {e.index + 1}: {code(str(e.subgoal))}{again}"


def _subgoal_finished(e: Any) -> str:
    if e.success:
        return f"✅ step {e.index + 1}: {code(str(e.subgoal))} done"
    return (
        f"❌ step {e.index + 1}: {code(str(e.subgoal))} failed (simulator: {escape(str(e.reason))})"
    )


_DESCRIBE: dict[str, Callable[[Any], str]] = {
    "session_started": lambda e: f"session {code(e.session_id)} started",
    "instruction": lambda e: f"instruction: {escape(e.text)}",
    "goal": lambda e: (
        f"goal ({escape(e.source)}): {escape(', '.join(f'{a}={b}' for a, b in e.goal.items() if b))}"
    ),
    "llm_request": lambda e: (
        f"LLM request · {escape(e.purpose)} · template {code(e.template)} {code(e.template_hash)}"
    ),
    "llm_response": lambda e: (
        f"LLM response · {escape(e.purpose)} · {e.prompt_tokens + e.completion_tokens} tokens: {escape(shorten(e.text, 160))}"
    ),
    "llm_error": lambda e: f"⚠️ LLM call failed ({escape(e.purpose)}): {escape(e.error)}",
    "qa": lambda e: (
        f"self-QA ({escape(e.source)}): "
        + " · ".join(f"Q: {escape(p.question)} A: {escape(p.answer)}" for p in e.pairs[:3])
    ),
    "plan": lambda e: (
        f"plan v{e.plan.version} ({escape(e.plan.reason)}): "
        + ", ".join(code(str(s)) for s in e.plan.subgoals)
    ),
    "subgoal_started": _subgoal_started,
    "subgoal_finished": _subgoal_finished,
    "failure_injected": lambda e: f"⚡ injected {code(e.failure.kind)}: {escape(e.failure.detail)}",
    "failure_armed": lambda e: f"armed {code(e.failure_kind)}",
    "validity": lambda e: f"validity: {'valid' if e.valid else 'invalid'} — {escape(e.reason)}",
    "redo": lambda e: f"redo {code(str(e.subgoal))} (attempt {e.attempt})",
    "feedback": lambda e: "feedback: " + " · ".join(escape(p.answer) for p in e.pairs[:3]),
    "revision": lambda e: (
        f"revision v{e.from_version} → v{e.to_version}: {escape('; '.join(e.changes))}"
    ),
    "notice": lambda e: f"{escape(e.level)}: {escape(e.message)}",
    "episode_finished": lambda e: (
        f"{ {True: '✅ succeeded', False: '❌ failed'}.get(e.success, '❔ not confirmed') }: "
        f"{escape(e.stop_reason)}"
    ),
}
"""One formatter per persisted event kind."""


def describe_event(e: Any) -> str:
    """One line of Markdown for a persisted event."""
    describe = _DESCRIBE.get(e.kind)
    return describe(e) if describe is not None else escape(e.kind)


class SessionViewer:
    """A read-only view of one past session, scrubbed with a timeline slider."""

    def __init__(self, gui: Any) -> None:
        self.gui = gui
        self.folder = gui.add_folder("Session viewer", visible=False)
        with self.folder:
            self.title = gui.add_markdown("")
            self.timeline = gui.add_slider("Timeline", min=0, max=1, step=1, initial_value=0)
            self.current = gui.add_markdown("")
            self.image = gui.add_image(draw_detections(_blank(), []), format="jpeg", visible=False)
            self.context = gui.add_markdown("")
            self.close_button = gui.add_button("Close viewer")
        self.session_dir: Path | None = None
        self.events: list[Any] = []
        self.timeline.on_update(lambda _: self.show(int(self.timeline.value)))
        self.close_button.on_click(lambda _: self.close())

    def open(self, session_dir: Path) -> None:
        events = read_events(session_dir)
        if not events:
            raise WorkbenchError(f"{session_dir.name} has no events")
        self.session_dir = session_dir
        self.events = events
        s = session_summary(session_dir)
        self.title.content = (
            f"**{escape(s['id'])}** (read-only) · {escape(s['result'])}  \n{escape(s['instruction'])}  \n"
            f"<sub>{len(events)} events · drag the timeline to scrub</sub>"
        )
        last = len(events) - 1
        self.timeline.max = max(1, last)
        self.folder.visible = True
        if int(self.timeline.value) == last:
            self.show(last)
        else:
            self.timeline.value = last

    def show(self, i: int) -> None:
        if not self.events:
            return
        i = max(0, min(i, len(self.events) - 1))
        e = self.events[i]
        self.current.content = (
            f"**event {i + 1}/{len(self.events)}** · {code(e.kind)}  \n{describe_event(e)}"
        )
        frame_event = next(
            (
                x
                for x in reversed(self.events[: i + 1])
                if x.kind == "subgoal_finished" and x.observation and x.observation.frame_path
            ),
            None,
        )
        if frame_event is not None:
            rgb = load_frame(self.session_dir, frame_event.observation.frame_path)
            if rgb is not None:
                self.image.image = draw_detections(
                    rgb, frame_event.observation.detections, width=480
                )
                self.image.visible = True
        else:
            self.image.visible = False
        lo = max(0, i - 7)
        self.context.content = "  \n".join(
            ("**→** " if j == i else "") + f"<sub>{j + 1}</sub> " + describe_event(self.events[j])
            for j in range(lo, i + 1)
        )

    def close(self) -> None:
        self.folder.visible = False
        self.events = []
        self.session_dir = None


def _blank() -> Any:
    import numpy as np

    return np.full((240, 320, 3), 235, np.uint8)


class SessionsPanel:
    """Builds the Sessions controls in the current GUI container."""

    def __init__(
        self,
        gui: Any,
        sessions_root: Callable[[], Path],
        current: Callable[[], Path | None],
        notify: Notify,
        trusted_planner: str | None = None,
    ) -> None:
        self.gui = gui
        self.sessions_root = sessions_root
        self.current = current
        self.notify = notify
        self.trusted_planner = trusted_planner
        """The planner ``serve`` was started with (``--planner``): a session recorded with it
        is rebuilt with it, as the person chose it on the command line."""
        self.export_button = gui.add_button(
            "Export", hint="download session.json, transcript.md and the frames (zip)"
        )
        self.replay_button = gui.add_button(
            "3D replay",
            hint="rebuild the episode and download it as a 3D replay that opens in any browser "
            "(a zip; it is also written to the session's replay3d/ folder)",
        )
        self.recent = gui.add_dropdown(
            "Recent sessions", options=["(none yet)"], initial_value="(none yet)"
        )
        self.open_button = gui.add_button("Open", hint="view the chosen session read-only")
        self.refresh_button = gui.add_button("Refresh")
        self.listing = gui.add_markdown("")
        self.viewer = SessionViewer(gui)
        self._paths: dict[str, Path] = {}
        self.last_export: tuple[str, bytes] | None = None
        self.last_replay: Any = None
        """The last :class:`~workbench.ui.replay3d.Replay3D` written from this panel."""
        self._replaying = threading.Lock()
        self.export_button.on_click(self._on_export)
        self.replay_button.on_click(self._on_replay)
        self.open_button.on_click(self._on_open)
        self.refresh_button.on_click(lambda _: self.refresh())
        self.refresh()

    def refresh(self) -> None:
        """Re-read the list of recent sessions (called after every episode, too)."""
        paths = recent_sessions(self.sessions_root())
        self._paths = {}
        lines = []
        for p in paths:
            s = session_summary(p)
            label = f"{p.name} · {shorten(s['instruction'], 40)}"
            self._paths[label] = p
            lines.append(
                f"<sub>{escape(p.name)} · {escape(s['result'])} · {escape(shorten(s['instruction'], 60))}</sub>"
            )
        options = list(self._paths) or ["(none yet)"]
        self.recent.options = options
        if self.recent.value not in options:
            self.recent.value = options[0]
        self.listing.content = "  \n".join(lines) or "_no sessions yet_"

    def _on_export(self, event: Any) -> None:
        directory = self.current()
        if directory is None or not (directory / "events.jsonl").is_file():
            self.notify(event.client, "Nothing to export", "plan an instruction first", "warning")
            return
        try:
            name, data = export_zip(directory)
        except WorkbenchError as e:
            self.notify(event.client, "Export failed", str(e), "error")
            return
        self.last_export = (name, data)
        clients = [event.client] if event.client is not None else []
        for c in clients:
            c.send_file_download(name, data, save_immediately=True)

    def _on_replay(self, event: Any) -> None:
        """Write the current session's 3D replay into its ``replay3d/`` folder and offer it.

        The episode is rebuilt in a world of its own (not the live one), so this runs in
        viser's worker thread without touching the live session. Only a registered planner is
        rebuilt: a session naming planner code is refused (nothing of it is imported).
        """
        self.replay3d(event, self.current())

    def replay3d(self, event: Any, directory: Path | None) -> None:
        """Write the 3D replay of the session at ``directory`` and offer it to whoever asked
        (one at a time; the Evaluate tab's episodes use it too)."""
        if directory is None or not (directory / "events.jsonl").is_file():
            self.notify(event.client, "Nothing to replay", "plan an instruction first", "warning")
            return
        if not self._replaying.acquire(blocking=False):
            self.notify(
                event.client, "3D replay busy", "a 3D replay is already being written", "warning"
            )
            return
        try:
            self._write_replay(event, directory)
        finally:
            self._replaying.release()

    def _write_replay(self, event: Any, directory: Path) -> None:
        from workbench.session.replay import RecordedPlannerRefused
        from workbench.ui.replay3d import export_replay3d, zip_replay3d

        self.replay_button.disabled = True
        try:
            recorded = recorded_planner(directory)
            chosen = self.trusted_planner if recorded == self.trusted_planner else None
            replay = export_replay3d(directory, directory / "replay3d", planner=chosen)
            name, data = zip_replay3d(replay.directory, replay.session_id)
        except RecordedPlannerRefused as e:
            self.notify(event.client, "3D replay refused", str(e), "error")
            return
        except WorkbenchError as e:
            self.notify(event.client, "3D replay failed", str(e), "error")
            return
        finally:
            self.replay_button.disabled = False
        self.last_replay = replay
        note = "" if replay.identical else f" The rebuilt episode differs: {replay.divergence}."
        note += "".join(f" Note: {n}." for n in replay.notes)
        self.notify(
            event.client,
            "3D replay written",
            f"{replay.index} ({replay.duration_s:.1f} s, {replay.steps} steps); open index.html "
            f"in any browser.{note}",
            "info" if replay.identical else "warning",
        )
        if event.client is not None:
            event.client.send_file_download(name, data, save_immediately=True)

    def _on_open(self, event: Any) -> None:
        path = self._paths.get(self.recent.value)
        if path is None:
            self.notify(
                event.client, "No session chosen", "run an episode first, then Refresh", "warning"
            )
            return
        try:
            self.viewer.open(path)
        except WorkbenchError as e:
            self.notify(event.client, "Cannot open session", str(e), "error")
