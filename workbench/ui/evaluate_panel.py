"""The Evaluate tab: run, watch, open and compare evaluations without leaving the browser.

A run started here is ``workbench eval alfred`` (or ``eval suite``) in a process of its own,
writing a run folder (:mod:`workbench.session.runs`) under the runs root; its episodes run in that
process's workers, so the live session of the Run tab goes on as it was. The command line is
built on the server from the controls (each value already checked against its control by
:mod:`workbench.ui.controls`): the dataset is the ``serve --alfred`` file or a registered
suite, the planner one the Planner menu offers, the backend the Run tab's (its endpoints are the
command line's), the prompts the ones the Prompts tab edits. Nothing typed is run.

While it runs, a watcher reads the run folder's ``episodes.jsonl`` twice a second: a progress
bar (n of N, SR and GC so far, rate, time left), a table of the episodes as they end (sorted and
filtered by the two menus above it), and an Episode menu that opens one in the session viewer
below (or as a 3D replay). Stop interrupts the run (its finished episodes stay); Resume finishes a stopped or
interrupted one. Past runs (those started in a terminal too) are listed; two of them compare as
``workbench eval compare`` does, and a record that flipped shows the two plans side by side.
"""

from __future__ import annotations

import contextlib
import logging
import os
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from workbench.core.errors import ConfigError, WorkbenchError
from workbench.session.alfred_records import ANY, rooms_of, task_types
from workbench.session.categories import CATEGORIES, category_counts
from workbench.session.live import LiveSession
from workbench.session.live_items import suite_ids
from workbench.session.runs import (
    EPISODES_FILE,
    RunFolder,
    default_runs_root,
    list_runs,
    new_run_id,
    sr_gc,
)
from workbench.ui.sessions_panel import SessionViewer
from workbench.ui.text import code, escape, shorten

logger = logging.getLogger(__name__)

Notify = Callable[[Any, str, str, str], None]
NONE = "(none)"
SORTS = ("as they ended", "failed first", "by category", "most steps", "most re-plans")
SHOWN_ROWS = 200
"""At most this many rows in the table (the filters narrow a longer run)."""


def _pct(x: float | None) -> str:
    return "—" if x is None else f"{100 * x:.1f}%"


def progress_line(rows: list[dict[str, Any]], planned: int, started: float | None) -> str:
    """``n of N · SR · GC · rate · time left`` for the rows so far."""
    n = len(rows)
    if not n:
        return f"0 of {planned} episodes"
    sr, gc = sr_gc(rows)
    line = f"{n} of {planned} episodes · SR {_pct(sr)} · GC {_pct(gc)}"
    if started is not None and n:
        elapsed = max(1e-6, time.time() - started)
        rate = n / elapsed
        left = max(0, planned - n) / rate if rate > 0 else 0.0
        line += f" · {60 * rate:.1f}/min · {left:.0f} s left"
    return line


def sort_rows(rows: list[dict[str, Any]], how: str) -> list[dict[str, Any]]:
    order = {name: i for i, (name, _) in enumerate(CATEGORIES)}
    if how == "failed first":
        return sorted(rows, key=lambda r: bool(r.get("success")))
    if how == "by category":
        return sorted(rows, key=lambda r: order.get(r.get("category") or "", -1))
    if how == "most steps":
        return sorted(rows, key=lambda r: -int(r.get("steps") or 0))
    if how == "most re-plans":
        return sorted(rows, key=lambda r: -int(r.get("replans") or 0))
    return list(rows)


def filter_rows(rows: list[dict[str, Any]], which: str) -> list[dict[str, Any]]:
    if which == "succeeded":
        return [r for r in rows if r.get("success")]
    if which == "failed":
        return [r for r in rows if not r.get("success")]
    if which != "all":
        return [r for r in rows if r.get("category") == which]
    return list(rows)


def rows_table(rows: list[dict[str, Any]]) -> str:
    """The episodes as a Markdown table (✓/✗, room, type, steps, re-plans, category)."""
    if not rows:
        return "_no episodes yet_"
    lines = [
        "| | room | type | steps | re-plans | category | instruction |",
        "|---|---|---|---:|---:|---|---|",
    ]
    for r in rows[:SHOWN_ROWS]:
        lines.append(
            f"| {'✓' if r.get('success') else '✗'} | {escape(str(r.get('room') or '—'))} | "
            f"{escape(str(r.get('task_type') or ''))} | {r.get('steps', 0)} | "
            f"{r.get('replans', 0)} | {escape(str(r.get('category') or ''))} | "
            f"{escape(shorten(str(r.get('instruction') or r.get('id')), 44))} |"
        )
    if len(rows) > SHOWN_ROWS:
        lines.append(f"\n<sub>the first {SHOWN_ROWS} of {len(rows)} shown</sub>")
    return "\n".join(lines)


def aligned_plans(a: dict[str, Any], b: dict[str, Any]) -> str:
    """The two episodes' final plans side by side, the first step where they differ marked."""
    pa, pb = a.get("plan") or [], b.get("plan") or []

    def step(s: Any) -> str:
        return code(" ".join(str(x) for x in s if x)) if s else ""

    first = next(
        (i for i in range(max(len(pa), len(pb))) if i >= len(pa) or i >= len(pb) or pa[i] != pb[i]),
        None,
    )
    lines = ["| # | A | B |", "|---:|---|---|"]
    for i in range(max(len(pa), len(pb))):
        mark = " ← they diverge" if i == first else ""
        sa = step(pa[i]) if i < len(pa) else ""
        sb = step(pb[i]) if i < len(pb) else ""
        lines.append(f"| {i + 1}{mark} | {sa} | {sb} |")
    if first is None:
        lines.append("\nThe final plans are the same: what differs is how their steps went.")
    for side, row in (("A", a), ("B", b)):
        ok = "✓ succeeded" if row.get("success") else f"✗ {escape(str(row.get('category')))}"
        lines.append(
            f"\n**{side}**: {ok} — {escape(str(row.get('stop_reason', '')))} "
            f"({row.get('steps', 0)} steps, {row.get('replans', 0)} re-plans)"
        )
    return "\n".join(lines)


class EvaluatePanel:
    """Builds the Evaluate tab in the current GUI container.

    Args:
        gui: viser's shared GUI.
        live: the live session (its ALFRED file, planners, prompts directory).
        notify: how a refused command is shown.
        model: the Run tab's backend (its endpoint is one the command line gave, or with
            ``--allow-browser-endpoints`` any; a run's process gets the key from the
            environment only for the command line's endpoints).
        runs_root: where runs are written and listed (the default root when ``None``).
        replay3d: writes and offers the 3D replay of a session (the Sessions tab's).
    """

    def __init__(
        self,
        gui: Any,
        live: LiveSession,
        notify: Notify,
        model: Callable[[], Any],
        runs_root: Path | None = None,
        replay3d: Callable[[Any, Path], None] | None = None,
    ) -> None:
        self.live = live
        self.notify = notify
        self.model = model
        self._replay3d = replay3d
        self.runs_root = Path(runs_root) if runs_root else default_runs_root()
        records = live.alfred_records
        self._datasets: dict[str, tuple[str, str]] = {}
        """Label → (``alfred`` or ``suite``, file or suite id)."""
        if records and live.config.alfred:
            split = live.config.alfred_split
            name = Path(live.config.alfred).name + (f"/{split}" if split else "")
            self._datasets[f"ALFRED · {name}"] = ("alfred", str(Path(live.config.alfred).resolve()))
        for suite in suite_ids():
            self._datasets[f"suite · {suite}"] = ("suite", suite)
        self.dataset = gui.add_dropdown(
            "Dataset", options=list(self._datasets), initial_value=next(iter(self._datasets))
        )
        self.task_type = gui.add_dropdown(
            "Of type", options=[ANY, *task_types(records)], initial_value=ANY
        )
        self.room = gui.add_dropdown(
            "In room", options=[ANY, *rooms_of(records)], initial_value=ANY
        )
        self.sample = gui.add_number(
            "Sample N", 10, min=0, max=100_000, step=1, hint="records spread over the set; 0 = all"
        )
        self.planner = gui.add_dropdown(
            "Evaluate planner",
            options=live.config.offered_planners(),
            initial_value=live.config.variant,
        )
        self.inject = gui.add_slider("Inject rate", min=0.0, max=1.0, step=0.05, initial_value=0.0)
        self.workers = gui.add_number("Workers", 2, min=1, max=max(1, os.cpu_count() or 1), step=1)
        self.backend_note = gui.add_markdown("")
        self.start_button = gui.add_button("Start", hint="run it in a process of its own")
        self.stop_button = gui.add_button(
            "Stop", hint="interrupt the run (its episodes stay)", disabled=True
        )
        self.progress = gui.add_progress_bar(0.0, animated=False)
        self.status = gui.add_markdown("<sub>no run yet</sub>")
        self.sort = gui.add_dropdown("Sort", options=list(SORTS), initial_value=SORTS[0])
        self.filter = gui.add_dropdown(
            "Show",
            options=["all", "failed", "succeeded", *(n for n, _ in CATEGORIES)],
            initial_value="all",
        )
        self.table = gui.add_markdown("_no episodes yet_")
        self.episode = gui.add_dropdown("Episode", options=[NONE], initial_value=NONE)
        self.open_button = gui.add_button("Open episode", hint="in the session viewer below")
        self.replay_button = gui.add_button(
            "Episode in 3D", hint="the chosen episode as a 3D replay (a zip to open in a browser)"
        )
        self.viewer = SessionViewer(gui)
        with gui.add_folder("Past runs"):
            self.runs = gui.add_dropdown("Past run", options=[NONE], initial_value=NONE)
            self.load_button = gui.add_button("Show run", hint="its episodes in the table above")
            self.resume_button = gui.add_button(
                "Resume", hint="finish a stopped or interrupted run"
            )
            self.run_a = gui.add_dropdown("Run A", options=[NONE], initial_value=NONE)
            self.run_b = gui.add_dropdown("Run B", options=[NONE], initial_value=NONE)
            self.compare_button = gui.add_button(
                "Compare", hint="record by record, as eval compare"
            )
            self.comparison = gui.add_markdown("")
            self.flipped = gui.add_dropdown("Flipped record", options=[NONE], initial_value=NONE)
            self.side_by_side = gui.add_markdown("")
        self._lock = threading.Lock()
        self._proc: subprocess.Popen[bytes] | None = None
        self._run: RunFolder | None = None
        """The run shown in the table (the one running, or one picked)."""
        self._started: float | None = None
        self._rows: list[dict[str, Any]] = []
        self._seen_size = -1
        """The size of the shown run's ``episodes.jsonl`` when it was last read."""
        self._episodes: dict[str, dict[str, Any]] = {}
        self._run_paths: dict[str, Path] = {}
        self._compared: tuple[dict[str, dict[str, Any]], dict[str, dict[str, Any]]] | None = None
        self._stop = threading.Event()
        self._update_filters()
        self.show_backend()
        self.refresh_runs()
        self.dataset.on_update(lambda _: self._update_filters())
        self.start_button.on_click(self._on_start)
        self.stop_button.on_click(self._on_stop)
        self.sort.on_update(lambda _: self._show_rows())
        self.filter.on_update(lambda _: self._show_rows())
        self.open_button.on_click(self._on_open)
        self.replay_button.on_click(self._on_replay)
        self.load_button.on_click(self._on_load)
        self.resume_button.on_click(self._on_resume)
        self.compare_button.on_click(self._on_compare)
        self.flipped.on_update(lambda _: self._show_flipped())
        self._watcher = threading.Thread(target=self._watch, name="workbench-eval", daemon=True)
        self._watcher.start()

    # -- the command line of a run -----------------------------------------------------------
    def command(self, run_dir: Path) -> list[str]:
        """``workbench eval ...`` for the controls as they are, writing into ``run_dir``."""
        kind, what = self._datasets[self.dataset.value]
        argv = [sys.executable, "-m", "workbench.cli", "eval", kind]
        if kind == "alfred":
            argv += ["--dataset", what]
            if self.live.config.alfred_split:
                argv += ["--split", self.live.config.alfred_split]
            if self.task_type.value != ANY:
                argv += ["--task-type", self.task_type.value]
            if self.room.value != ANY:
                argv += ["--room", self.room.value]
            if int(self.sample.value) > 0:
                argv += ["--sample", str(int(self.sample.value))]
        else:
            argv += ["--suite", what]
            if int(self.sample.value) > 0:
                argv += ["--limit", str(int(self.sample.value))]
        argv += ["--planner", self.planner.value, "--inject-rate", f"{float(self.inject.value):g}"]
        argv += ["--workers", str(int(self.workers.value)), "--run", str(run_dir)]
        if self.live.config.prompts_dir:
            argv += ["--prompts-dir", str(self.live.config.prompts_dir)]
        model = self.model()
        argv += ["--backend", model.provider]
        if model.base_url:
            argv += ["--base-url", model.base_url]
        if model.model:
            argv += ["--model", model.model]
        return argv

    def _env(self) -> dict[str, str]:
        """The run's environment: the key only when the backend's URL is the command line's."""
        from workbench.llm.openai_transport import API_KEY_ENV_VARS

        env = {**os.environ, "PYTHONUNBUFFERED": "1"}
        model = self.model()
        if model.provider != "openai" or not self.live.config.trusts(model.base_url):
            for name in API_KEY_ENV_VARS:
                env.pop(name, None)
        return env

    def show_backend(self) -> None:
        """Say which backend a run would use (the Run tab's)."""
        model = self.model()
        where = f" · {model.model or '?'}" if model.provider != "offline" else ""
        self.backend_note.content = (
            f"<sub>backend: {escape(model.provider)}{escape(where)} (the Run tab's); prompts: "
            "as saved in the Prompts tab</sub>"
        )

    def _update_filters(self) -> None:
        alfred = self._datasets[self.dataset.value][0] == "alfred"
        self.task_type.visible = alfred
        self.room.visible = alfred

    # -- callbacks (viser's thread pool) ----------------------------------------------------
    def _busy(self) -> bool:
        return self._proc is not None and self._proc.poll() is None

    def _on_start(self, event: Any) -> None:
        with self._lock:
            if self._busy():
                self.notify(event.client, "A run is going", "stop it first", "warning")
                return
            kind, _ = self._datasets[self.dataset.value]
            run_dir = self.runs_root / new_run_id(kind, self.planner.value)
            self._launch(self.command(run_dir), run_dir)

    def _on_resume(self, event: Any) -> None:
        path = self._run_paths.get(self.runs.value)
        with self._lock:
            if self._busy():
                self.notify(event.client, "A run is going", "stop it first", "warning")
                return
            if path is None:
                self.notify(event.client, "No run chosen", "pick one under Past runs", "warning")
                return
            try:
                meta = RunFolder.open(path).meta()
            except ConfigError as e:
                self.notify(event.client, "Cannot resume", str(e), "error")
                return
            if meta.get("state") not in ("stopped", "interrupted"):
                self.notify(
                    event.client, "Nothing to resume", f"the run is {meta.get('state')}", "warning"
                )
                return
            argv = [sys.executable, "-m", "workbench.cli", "eval", str(meta.get("kind"))]
            self._launch([*argv, "--resume", str(path)], path)

    def _launch(self, argv: list[str], run_dir: Path) -> None:
        run_dir.parent.mkdir(parents=True, exist_ok=True)
        log = (run_dir.parent / f".{run_dir.name}.log").open("wb")
        env = self._env()
        self._proc = subprocess.Popen(
            argv, stdin=subprocess.DEVNULL, stdout=log, stderr=log, env=env, start_new_session=True
        )
        log.close()
        self._run = RunFolder(run_dir)
        self._started = time.time()
        self._rows, self._seen_size = [], -1
        self.start_button.disabled = True
        self.resume_button.disabled = True
        self.stop_button.disabled = False
        self.status.content = f"<sub>starting {code(run_dir.name)}…</sub>"

    def _on_stop(self, event: Any) -> None:
        with self._lock:
            proc = self._proc
            if proc is None or proc.poll() is not None:
                self.notify(event.client, "Nothing is running", "start a run first", "warning")
                return
            with contextlib.suppress(ProcessLookupError):
                os.kill(proc.pid, signal.SIGINT)
        self.status.content = "<sub>stopping after the episodes under way…</sub>"

    def _on_open(self, event: Any) -> None:
        session = self._chosen_session(event)
        if session is None:
            return
        try:
            self.viewer.open(session)
        except WorkbenchError as e:
            self.notify(event.client, "Cannot open the episode", str(e), "error")

    def _chosen_session(self, event: Any) -> Path | None:
        row = self._episodes.get(self.episode.value)
        session = Path(str(row.get("session"))) if row and row.get("session") else None
        if session is None or not (session / "events.jsonl").is_file():
            self.notify(event.client, "No session", "pick an episode that kept one", "warning")
            return None
        return session

    def _on_replay(self, event: Any) -> None:
        session = self._chosen_session(event)
        if session is not None and self._replay3d is not None:
            self._replay3d(event, session)

    def _on_load(self, event: Any) -> None:
        path = self._run_paths.get(self.runs.value)
        if path is None:
            self.notify(event.client, "No run chosen", "pick one under Past runs", "warning")
            return
        if self._busy():
            self.notify(event.client, "A run is going", "stop it first", "warning")
            return
        self._run, self._started = RunFolder(path), None
        self._refresh_rows(force=True)

    def _on_compare(self, event: Any) -> None:
        from workbench.session.compare import compare_runs, comparison_markdown, load_rows

        a, b = self._run_paths.get(self.run_a.value), self._run_paths.get(self.run_b.value)
        if a is None or b is None:
            self.notify(event.client, "Pick two runs", "Run A and Run B", "warning")
            return
        try:
            result = compare_runs(a, b)
            rows_a, rows_b = load_rows(a)[1], load_rows(b)[1]
        except ConfigError as e:
            self.notify(event.client, "Cannot compare", str(e), "error")
            return
        self._compared = ({str(r["id"]): r for r in rows_a}, {str(r["id"]): r for r in rows_b})
        self.comparison.content = escape_headings(comparison_markdown(result, max_listed=5))
        flips = [f"gained · {i}" for i in result["gained"]] + [
            f"lost · {i}" for i in result["lost"]
        ]
        self.flipped.options = [NONE, *flips]
        self.flipped.value = flips[0] if flips else NONE
        self._show_flipped()

    def _show_flipped(self) -> None:
        if self._compared is None or self.flipped.value == NONE:
            self.side_by_side.content = ""
            return
        rid = self.flipped.value.split(" · ", 1)[1]
        a, b = self._compared
        if rid in a and rid in b:
            self.side_by_side.content = f"**{escape(rid)}**\n\n" + aligned_plans(a[rid], b[rid])

    # -- the watcher --------------------------------------------------------------------------
    def _watch(self) -> None:
        while not self._stop.wait(0.5):
            try:
                self._tick()
            except Exception:  # noqa: BLE001 - the watcher must outlive a bad line or folder
                logger.exception("watching the run failed")

    def _tick(self) -> None:
        proc = self._proc
        if proc is None:
            return
        self._refresh_rows()
        if proc.poll() is not None:
            with self._lock:
                if self._proc is proc:
                    self._proc = None
                    self._refresh_rows(force=True, ended=proc.returncode)
                    self.start_button.disabled = False
                    self.resume_button.disabled = False
                    self.stop_button.disabled = True
                    self.refresh_runs()

    def _refresh_rows(self, force: bool = False, ended: int | None = None) -> None:
        run = self._run
        if run is None:
            return
        try:
            size = (run.path / EPISODES_FILE).stat().st_size
        except OSError:
            size = -1
        if not force and size == self._seen_size:
            return  # nothing appended since the last look: no need to read the rows again
        self._seen_size = size
        rows = run.rows()
        self._rows = rows
        try:
            meta = run.meta()
        except ConfigError:
            meta = {}
        planned = len(meta.get("task_ids") or []) or len(rows)
        self.progress.value = 100.0 * len(rows) / planned if planned else 0.0
        state = meta.get("state", "starting")
        if ended is not None and state == "running":
            state = f"ended (exit {ended})"
        cats = category_counts(rows)
        why = " · ".join(f"{escape(k)} {v}" for k, v in cats.items())
        self.status.content = (
            f"<sub>{code(run.path.name)} · {escape(str(state))} · "
            f"{escape(progress_line(rows, planned, self._started))}</sub>"
            + (f"  \n<sub>failed: {why}</sub>" if why else "")
        )
        self._show_rows()

    def _show_rows(self) -> None:
        shown = sort_rows(filter_rows(self._rows, self.filter.value), self.sort.value)
        self.table.content = rows_table(shown)
        self._episodes = {
            f"{'✓' if r.get('success') else '✗'} {shorten(str(r.get('instruction') or ''), 40)} "
            f"· {str(r.get('id')).rsplit('/', 1)[-1]}": r
            for r in shown[:SHOWN_ROWS]
        }
        options = [NONE, *self._episodes]
        if tuple(self.episode.options) != tuple(options):
            self.episode.options = options
            if self.episode.value not in options:
                self.episode.value = NONE

    def refresh_runs(self) -> None:
        """Re-read the past runs under the runs root."""
        runs = list_runs(self.runs_root)
        self._run_paths = {
            f"{r['id']} · {r['what']} · n {r['n']} · SR {_pct(r['sr'])} · {r['state']}": Path(
                r["path"]
            )
            for r in runs
        }
        options = [NONE, *self._run_paths]
        for menu in (self.runs, self.run_a, self.run_b):
            value = menu.value
            menu.options = options
            menu.value = value if value in options else NONE

    def close(self) -> None:
        """Stop watching (a run that goes on keeps writing its folder)."""
        self._stop.set()
        self._watcher.join(2)


def escape_headings(markdown: str) -> str:
    """A report's ``#`` heading as bold text (the panel is narrow)."""
    return "\n".join(
        f"**{line.lstrip('# ').strip()}**" if line.startswith("#") else line
        for line in markdown.splitlines()
    )
