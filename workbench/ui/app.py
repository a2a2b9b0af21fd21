"""The browser workbench: a viser app over one :class:`~workbench.session.live.LiveSession`.

The mental model:

- the GUI lives in ``server.gui``, which every browser tab shares: all tabs see the same live
  session and any of them may command it; closing a tab changes nothing on the server;
- only the workbench's own page, holding its token, may connect (:mod:`workbench.ui.access`), and
  every value it sends is checked against the control it names before any callback sees it
  (:mod:`workbench.ui.controls`);
- widget callbacks (viser's thread pool) only call the live session's command methods, which
  enqueue and return at once; a refused command is a notification to whoever clicked;
- the live session's events arrive on the runner thread and are handed to this app's render
  thread, which updates the panels and the 3D view. Streamed text and motion are coalesced per
  render pass, so a burst of chunks or poses never backs up the runner.

Panels (their labels are part of the interface): **Run**, **Evaluate**, **Prompts** and
**Sessions** in the main panel on the left, **Camera** and **Reasoning** on the right.
"""

from __future__ import annotations

import collections
import logging
import queue
import threading
import time
from pathlib import Path
from typing import Any

import viser

from workbench.session.live import ENDED, LiveSession, Status, failure_kinds, scene_ids
from workbench.ui.access import Access, guarded_server
from workbench.ui.camera import CameraPanel, load_frame
from workbench.ui.controls import ControlGuard
from workbench.ui.evaluate_panel import EvaluatePanel
from workbench.ui.prompts_panel import PromptsPanel
from workbench.ui.reasoning import ReasoningPanel
from workbench.ui.run_panel import RunPanel
from workbench.ui.scene3d import SceneView
from workbench.ui.sessions_panel import SessionsPanel

logger = logging.getLogger(__name__)

_STOP = object()
MOTION_HZ = 25.0
"""At most this many 3D pose batches a second: enough to look smooth, and it leaves a software
renderer time to show the panels' updates promptly."""
_COLOURS = {"error": "red", "warning": "yellow", "info": "blue"}


class WorkbenchApp:
    """Builds the GUI on ``server`` and keeps it in step with ``live``.

    Args:
        live: the session to drive (started by the caller, before or after this app).
        runs_root: where the Evaluate tab writes and lists runs (``./runs/`` or
            ``$WORKBENCH_RUNS_DIR`` when omitted).
        server: the viser server to build on; a new one on ``host:port`` when omitted, whose
            handshakes ``access`` checks. (A server passed in is the caller's to protect; its
            control values are checked all the same.)
        access: who may connect to a new server: a fresh random token and the page's own
            origin by default (:meth:`Access.for_bind`).
    """

    def __init__(
        self,
        live: LiveSession,
        server: viser.ViserServer | None = None,
        host: str = "127.0.0.1",
        port: int = 8080,
        access: Access | None = None,
        runs_root: Path | None = None,
    ) -> None:
        self.live = live
        self._runs_root = runs_root
        self.access: Access | None = None
        """The rule the server's handshakes follow (``None`` for a server passed in)."""
        if server is None:
            self.access = access or Access.for_bind(host)
            server = guarded_server(
                self.access, host=host, port=port, label="Socratic Workbench", verbose=False
            )
        self.server = server
        self._host = host
        self.controls = ControlGuard(self.server)
        """Checks every control value a browser sends; ``controls.refused`` lists the dropped."""
        self.notices: collections.deque[tuple[str, str, str]] = collections.deque(maxlen=200)
        """Every notification shown, as ``(title, body, level)`` (newest last)."""
        self.counts: collections.Counter[str] = collections.Counter()
        """Items handled by the render thread, by kind."""
        self.handled_seq = 0
        """``seq`` of the newest episode event the render thread has applied."""
        self._inbox: queue.SimpleQueue[Any] = queue.SimpleQueue()
        self._build()
        self._unsubscribe = live.subscribe(self._inbox.put)
        if live.geometry is not None:
            item = _Replay("scene", live.scene, live.geometry)
            item.failures = live.failures
            item.record = live.record
            self._inbox.put(item)
        if live.last_world is not None:
            self._inbox.put(live.last_world)
        self._inbox.put(_Replay("status", live.status, live.detail))
        self._thread = threading.Thread(target=self._render_loop, name="workbench-ui", daemon=True)
        self._thread.start()

    # -- layout ----------------------------------------------------------------------------
    def _build(self) -> None:
        server, gui = self.server, self.server.gui
        gui.configure_theme(
            control_width="large",
            show_share_button=False,
            show_logo=False,
            brand_color=(52, 98, 170),
        )
        gui.main_panel.dock_left()
        tabs = gui.add_tab_group()
        try:
            scenes = scene_ids()
        except Exception:  # noqa: BLE001 - a scene list is a convenience
            scenes = [self.live.scene]
        try:
            failures = failure_kinds()
        except Exception:  # noqa: BLE001
            failures = []
        with tabs.add_tab("Run"):
            self.run_panel = RunPanel(gui, self.live, self.notify, scenes, failures)
        evaluate_tab = tabs.add_tab("Evaluate")
        with tabs.add_tab("Prompts"):
            self.prompts = PromptsPanel(gui, self.live.config.prompts_dir, self.notify)
        with tabs.add_tab("Sessions"):
            self.sessions = SessionsPanel(
                gui,
                lambda: self.live.sessions_root,
                lambda: self.live.session_dir,
                self.notify,
                trusted_planner=self.live.config.variant,
            )
        with evaluate_tab:
            self.evaluate = EvaluatePanel(
                gui,
                self.live,
                self.notify,
                lambda: self.run_panel.model_config(),
                runs_root=self._runs_root,
                replay3d=self.sessions.replay3d,
            )
        for control in (self.run_panel.backend, self.run_panel.endpoint, self.run_panel.model):
            control.on_update(lambda _: self.evaluate.show_backend())

        self.reasoning_panel = gui.add_panel()
        with self.reasoning_panel.add_tab("Reasoning"):
            self.reasoning = ReasoningPanel(gui)
        self.reasoning_panel.dock_right()
        self.reasoning_panel.set_width(440)

        self.camera_panel = gui.add_panel()
        with self.camera_panel.add_tab("Camera"):
            self.camera = CameraPanel(gui)
        self.camera_panel.dock_above(self.reasoning_panel)

        self.scene_view = SceneView(server)
        self.run_panel.follow.on_update(
            lambda _: self.scene_view.set_follow(self.run_panel.follow.value)
        )
        server.on_client_connect(self._on_connect)

    def _on_connect(self, client: Any) -> None:
        self.scene_view.home_camera(client)

    # -- notifications ---------------------------------------------------------------------
    def notify(self, client: Any, title: str, body: str, level: str = "info") -> None:
        """Show a notification to ``client`` (or every connected browser when ``None``)."""
        self.notices.append((title, body, level))
        targets = [client] if client is not None else list(self.server.get_clients().values())
        for c in targets:
            try:
                c.add_notification(
                    title,
                    body,
                    with_close_button=True,
                    auto_close_seconds=6.0 if level == "info" else 12.0,
                    color=_COLOURS.get(level, "blue"),
                )
            except Exception:  # noqa: BLE001 - a tab that just closed
                logger.debug("notification to a closed client failed", exc_info=True)

    # -- render thread ---------------------------------------------------------------------
    def _render_loop(self) -> None:
        pending: tuple[dict[str, Any], dict[str, Any], Any] | None = None
        last_motion = 0.0
        period = 1.0 / MOTION_HZ
        while True:
            wait = None if pending is None else last_motion + period - time.perf_counter()
            try:
                if wait is None:
                    first = self._inbox.get()
                elif wait > 0:
                    first = self._inbox.get(timeout=wait)
                else:
                    first = self._inbox.get_nowait()
                batch = [first]
            except queue.Empty:
                batch = []
            while batch and len(batch) < 2000:
                try:
                    batch.append(self._inbox.get_nowait())
                except queue.Empty:
                    break
            if any(it is _STOP for it in batch):
                return
            # One render pass reaches the browsers as one group: a line frozen out of the live
            # tail and the shortened tail never show apart.
            with self.server.atomic():
                for it in batch:
                    if getattr(it, "kind", None) == "motion":
                        if pending is None:
                            pending = ({}, {}, None)
                        pending[0].update(it.bodies)
                        pending[1].update(it.joints)
                        pending = (pending[0], pending[1], it.target)
                        self.counts["motion"] += 1
                        self.handled_seq = max(self.handled_seq, it.seq)
                        continue
                    try:
                        self._dispatch(it)
                    except Exception:  # noqa: BLE001 - one bad event must not freeze the page
                        logger.exception("rendering %s failed", getattr(it, "kind", it))
                try:
                    self.reasoning.flush()
                except Exception:  # noqa: BLE001
                    logger.exception("render pass failed")
            try:
                now = time.perf_counter()
                if pending is not None and now - last_motion >= period:
                    self.scene_view.apply(*pending)
                    pending, last_motion = None, now
            except Exception:  # noqa: BLE001
                logger.exception("render pass failed")

    def _dispatch(self, it: Any) -> None:
        kind = it.kind
        if kind == "barrier":
            it.event.set()
            return
        self.counts[kind] += 1
        if kind == "status":
            if it.status == Status.IDLE:  # reset: the next walk starts a new path
                self.scene_view.clear_trail()
            self.run_panel.show_status(it.status, it.detail)
            if it.status in ENDED or it.status == Status.IDLE:
                self.sessions.refresh()
            return
        if kind == "scene":
            self.scene_view.load(it.geometry)
            self.run_panel.handle(it)
            return
        if kind == "world":
            if it.parts:
                self.scene_view.show_parts(it.parts)
            if it.rgb is not None:
                self.camera.show(it.rgb, it.detections, "now")
            if getattr(it, "wrist", None) is not None:
                self.camera.show_wrist(it.wrist)
            self.reasoning.handle(it)
            return
        if kind == "episode":
            self.reasoning.handle(it)
            self.run_panel.handle(it)
            self.sessions.refresh()
            return
        seq = getattr(it, "seq", 0)
        if seq:
            self.handled_seq = max(self.handled_seq, seq)
        if kind == "notice":
            self.notify(
                None,
                {"error": "Error", "warning": "Warning"}.get(it.level, "Note"),
                it.message,
                it.level,
            )
        elif kind == "subgoal_finished" and it.observation is not None:
            rgb = load_frame(self.live.session_dir, it.observation.frame_path)
            label = f"step {it.index + 1} · {it.subgoal} · {'done' if it.success else 'failed'}"
            self.camera.show(rgb, it.observation.detections, label, highlight=it.instance)
        self.reasoning.handle(it)
        self.run_panel.handle(it)

    # -- lifecycle -------------------------------------------------------------------------
    @property
    def port(self) -> int:
        return self.server.get_port()

    @property
    def url(self) -> str:
        """The URL to open, with the token when there is one."""
        access = self.access or Access(None)
        return access.url(self._host, self.port)

    def wait_idle(self, timeout: float = 5.0) -> bool:
        """Wait until the render thread has caught up with everything published so far."""
        done = threading.Event()
        self._inbox.put(_Replay("barrier", done, None))
        return done.wait(timeout)

    def close(self, stop_server: bool = True) -> None:
        self._unsubscribe()
        self.evaluate.close()
        self._inbox.put(_STOP)
        self._thread.join(5.0)
        if stop_server:
            self.server.stop()


class _Replay:
    """Items the app puts on its own queue: the state it missed before subscribing, barriers."""

    def __init__(self, kind: str, a: Any, b: Any) -> None:
        self.kind = "barrier" if kind == "barrier" else kind
        self.failures: tuple[str, ...] = ()
        self.record: str | None = None
        if kind == "scene":
            self.scene, self.geometry = a, b
        elif kind == "status":
            self.status, self.detail = a, b
        else:
            self.event = a
