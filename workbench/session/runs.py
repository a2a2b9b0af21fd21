"""Runs that last: every evaluation is a folder that says what was run and what came of it.

A run folder (``./runs/<id>/`` by default, ``$WORKBENCH_RUNS_DIR`` for another root, ``--run
DIR`` for one run) holds:

- ``run.json``: what was run (the kind, the dataset or suite and its filters, the planner, the
  backend and model with credentials stripped, the prompt templates' hashes, seed, inject rate,
  workers, the workbench's version, the task ids in order), its state (``running``,
  ``finished``, ``stopped``; a ``running`` run whose process is gone reads as ``interrupted``)
  and, once finished, its headline figures. Rewritten whole (temp file and ``os.replace``).
- ``episodes.jsonl``: one line per episode, appended (and flushed to disk) as each one ends,
  with its report row, its ``category`` (:mod:`workbench.session.categories`) and its session
  folder. A torn last line (a process killed mid-write) is skipped when read.
- ``sessions/<task id>/``: each episode's session (events, frames, transcript).
- ``report.json``, ``report.md`` and the PNG, when it ends.

``--resume DIR`` runs what ``episodes.jsonl`` does not hold yet, with ``run.json``'s settings,
so no episode runs twice; :func:`list_runs` reads every run under a root.
"""

from __future__ import annotations

import contextlib
import json
import os
import secrets
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from workbench.core.errors import ConfigError
from workbench.core.paths import working_dir
from workbench.core.redact import redact_urls

RUNS_DIR_ENV = "WORKBENCH_RUNS_DIR"
RUN_FILE = "run.json"
EPISODES_FILE = "episodes.jsonl"
STATES = ("running", "finished", "stopped", "interrupted")


def default_runs_root() -> Path:
    """``$WORKBENCH_RUNS_DIR``, else ``runs/`` in the current directory."""
    return working_dir(RUNS_DIR_ENV, "runs")


def new_run_id(kind: str, variant: str) -> str:
    """``<UTC time>-<kind>-<planner>-<4 hex>``: sortable by time, unique, safe as a folder name."""
    stamp = time.strftime("%Y%m%d-%H%M%S", time.gmtime())
    name = "".join(c if c.isalnum() or c in "-_." else "-" for c in variant.split(":")[-1])[:24]
    return f"{stamp}-{kind}-{name or 'planner'}-{secrets.token_hex(2)}"


def _write_json(path: Path, data: dict[str, Any]) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
    os.replace(tmp, path)


def _alive(pid: Any) -> bool:
    if not isinstance(pid, int) or pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


@dataclass
class RunFolder:
    """One run's folder (see the module docstring)."""

    path: Path

    def __post_init__(self) -> None:
        self.path = Path(self.path)
        self._lock = threading.Lock()

    # -- making and opening ------------------------------------------------------------------
    @classmethod
    def create(cls, path: str | Path, spec: dict[str, Any]) -> RunFolder:
        """A new run at ``path`` (a missing or empty folder) that will run ``spec``.

        Raises:
            ConfigError: ``path`` holds something already (``--resume`` finishes a run).
        """
        folder = Path(path)
        if folder.exists() and (not folder.is_dir() or any(folder.iterdir())):
            raise ConfigError(
                f"{folder} is not empty: give a new folder, or --resume {folder} to finish that run"
            )
        folder.mkdir(parents=True, exist_ok=True)
        run = cls(folder)
        meta = {
            "id": folder.name,
            "created": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
            "state": "running",
            "pid": os.getpid(),
            **redact_urls(spec),
        }
        _write_json(folder / RUN_FILE, meta)
        (folder / EPISODES_FILE).touch()
        return run

    @classmethod
    def open(cls, path: str | Path) -> RunFolder:
        """An existing run.

        Raises:
            ConfigError: there is no readable ``run.json`` at ``path``.
        """
        run = cls(Path(path))
        run.meta()
        return run

    def meta(self) -> dict[str, Any]:
        """``run.json``, with ``state`` read as ``interrupted`` when its process is gone."""
        try:
            meta = json.loads((self.path / RUN_FILE).read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise ConfigError(f"{self.path} is not a run folder (no {RUN_FILE})") from None
        except (OSError, json.JSONDecodeError) as e:
            raise ConfigError(f"{self.path / RUN_FILE}: not readable ({e})") from None
        if not isinstance(meta, dict):
            raise ConfigError(f"{self.path / RUN_FILE}: not a run description")
        if meta.get("state") == "running" and not _alive(meta.get("pid")):
            meta["state"] = "interrupted"
        return meta

    def update(self, **fields: Any) -> None:
        """Rewrite ``run.json`` with ``fields`` changed."""
        with self._lock:
            meta = json.loads((self.path / RUN_FILE).read_text(encoding="utf-8"))
            meta.update(redact_urls(fields))
            _write_json(self.path / RUN_FILE, meta)

    # -- episodes ----------------------------------------------------------------------------
    @property
    def sessions_dir(self) -> Path:
        return self.path / "sessions"

    def append(self, row: dict[str, Any]) -> None:
        """Add one finished episode's row (flushed to disk before this returns)."""
        line = json.dumps(redact_urls(row), separators=(",", ":"), default=str) + "\n"
        with self._lock, (self.path / EPISODES_FILE).open("a", encoding="utf-8") as f:
            f.write(line)
            f.flush()
            os.fsync(f.fileno())

    def rows(self) -> list[dict[str, Any]]:
        """Every episode written so far (a torn or foreign line is skipped); the last row of an
        id wins."""
        out: dict[str, dict[str, Any]] = {}
        try:
            text = (self.path / EPISODES_FILE).read_text(encoding="utf-8")
        except OSError:
            return []
        for line in text.splitlines():
            with contextlib.suppress(json.JSONDecodeError):
                row = json.loads(line)
                if isinstance(row, dict) and "id" in row:
                    out[str(row["id"])] = row
        return list(out.values())

    def done_ids(self) -> set[str]:
        return {str(r["id"]) for r in self.rows()}

    # -- the end -----------------------------------------------------------------------------
    def finish(self, report: dict[str, Any], state: str = "finished") -> None:
        """Mark the run ``state`` with the headline figures of its ``report`` (whose files the
        evaluation writes beside this one)."""
        self.update(
            state=state,
            ended=time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
            n=report.get("n"),
            sr=report.get("sr"),
            gc=report.get("gc"),
            plw_sr=report.get("plw_sr"),
            plw_gc=report.get("plw_gc"),
            categories=report.get("categories"),
        )


def sr_gc(rows: list[dict[str, Any]]) -> tuple[float, float]:
    """SR and GC of ``rows`` (GC micro-averaged, as ALFRED does), to four places."""
    if not rows:
        return 0.0, 0.0
    total = sum(int(r.get("gc_total") or 0) for r in rows)
    met = sum(int(r.get("gc_satisfied") or 0) for r in rows)
    sr = sum(bool(r.get("success")) for r in rows) / len(rows)
    return round(sr, 4), round(met / total, 4) if total else 0.0


def summarise(run: RunFolder) -> dict[str, Any]:
    """One line of ``workbench runs``: id, when, what, n, SR, GC, state (from the rows when the
    run has not finished)."""
    meta = run.meta()
    rows = run.rows()
    n = len(rows)
    sr = meta.get("sr") if meta.get("state") == "finished" else None
    gc = meta.get("gc") if meta.get("state") == "finished" else None
    if sr is None and n:
        sr, gc = sr_gc(rows)
    what = meta.get("dataset") or meta.get("suite") or "?"
    what = Path(str(what)).name + (f"/{meta['split']}" if meta.get("split") else "")
    return {
        "id": meta.get("id", run.path.name),
        "path": str(run.path),
        "created": meta.get("created"),
        "kind": meta.get("kind"),
        "what": f"{what} · {meta.get('variant', '?')}"
        + (f" · inject {meta['inject_rate']}" if meta.get("inject_rate") else ""),
        "variant": meta.get("variant"),
        "planned": len(meta.get("task_ids") or []),
        "n": n,
        "sr": sr,
        "gc": gc,
        "state": meta.get("state"),
    }


def list_runs(root: str | Path | None = None) -> list[dict[str, Any]]:
    """Every run under ``root`` (the default root when ``None``), newest first; a folder that is
    not a run is skipped."""
    base = Path(root) if root is not None else default_runs_root()
    if not base.is_dir():
        return []
    out = []
    for p in sorted(base.iterdir(), key=lambda p: p.name, reverse=True):
        if p.is_dir() and (p / RUN_FILE).is_file():
            with contextlib.suppress(ConfigError):
                out.append(summarise(RunFolder(p)))
    return out


def runs_table(runs: list[dict[str, Any]]) -> str:
    """``workbench runs`` as Markdown."""

    def pct(x: Any) -> str:
        return "—" if x is None else f"{100 * float(x):.1f}"

    lines = ["| id | when | what | n | SR | GC | state |", "|---|---|---|---:|---:|---:|---|"]
    for r in runs:
        n = f"{r['n']}/{r['planned']}" if r["planned"] and r["planned"] != r["n"] else str(r["n"])
        lines.append(
            f"| {r['id']} | {r['created'] or '?'} | {r['what']} | {n} | {pct(r['sr'])} | "
            f"{pct(r['gc'])} | {r['state']} |"
        )
    return "\n".join(lines)
