"""Exports of a session: ``session.json`` (a versioned schema) and ``transcript.md``.

``events.jsonl`` is the session's record (append-only, flushed per event); the exports are
derived from it and written whole, through a temporary file and :func:`os.replace`, so a reader
sees the old file or the new one, never half of one. A ``session.json`` that is torn or invalid
anyway (a crash of an older version, a bad copy) is not fatal where its ``events.jsonl`` is
there: :func:`read_session` reads the session from its events, with a one-line note.
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import secrets
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from workbench.core.errors import ConfigError
from workbench.core.events import (
    SCHEMA_VERSION,
    EpisodeFinished,
    Event,
    FailureInjected,
    Feedback,
    GoalSet,
    InstructionGiven,
    LLMFailed,
    LLMResponse,
    Notice,
    PlanEvent,
    QAEvent,
    Redo,
    SessionStarted,
    SubgoalFinished,
    ValidityVerdict,
    parse_event,
)
from workbench.llm.pricing import sum_costs

logger = logging.getLogger(__name__)

EXPORT_FILE = "session.json"
EVENTS_FILE = "events.jsonl"


class SessionExport(BaseModel):
    """Everything a session recorded, in one file that loads back to the same bytes."""

    model_config = ConfigDict(extra="forbid")
    schema_version: int = SCHEMA_VERSION
    session_id: str
    config: dict[str, Any] = Field(default_factory=dict)
    events: list[Event] = Field(default_factory=list)
    summary: dict[str, Any] = Field(default_factory=dict)

    def to_json(self) -> str:
        return self.model_dump_json(indent=2) + "\n"


def read_events(session_dir: Path) -> list[Event]:
    """Load ``events.jsonl``; a torn last line (a crash mid-write) is skipped, not fatal."""
    path = Path(session_dir) / EVENTS_FILE
    if not path.is_file():
        raise ConfigError(f"no events.jsonl in {session_dir}")
    events: list[Event] = []
    lines = path.read_text(encoding="utf-8").splitlines()
    for i, line in enumerate(lines):
        if not line.strip():
            continue
        try:
            events.append(parse_event(line))
        except (ValidationError, ValueError):
            if i == len(lines) - 1:
                break
            raise ConfigError(f"{path}: line {i + 1} is not a valid event") from None
    return events


def summarize(events: list[Event]) -> dict[str, Any]:
    """The headline numbers of a session, derived from its events."""
    end = next((e for e in reversed(events) if isinstance(e, EpisodeFinished)), None)
    calls = [e for e in events if isinstance(e, LLMResponse)]
    plans = [e for e in events if isinstance(e, PlanEvent)]
    out: dict[str, Any] = {
        "llm_calls": len(calls),
        "tokens": sum(e.prompt_tokens + e.completion_tokens for e in calls),
        "cost_usd": sum_costs(e.cost_usd for e in calls),
        "llm_latency_s": round(sum(e.latency_s for e in calls), 4),
        "cached_calls": sum(1 for e in calls if e.cached),
        "plan_versions": len(plans),
        "steps": sum(1 for e in events if isinstance(e, SubgoalFinished)),
    }
    if end is not None:
        out.update(
            success=end.success,
            goal_source=end.goal_source or None,
            unconfirmed=end.unconfirmed or None,
            plan_completed=end.plan_completed,
            replans=end.replans,
            redos=end.redos,
            stop_reason=end.stop_reason,
            goal_conditions=f"{end.goal.satisfied}/{end.goal.total}" if end.goal else None,
        )
    return out


def build_export(session_dir: Path) -> SessionExport:
    events = read_events(session_dir)
    start = next((e for e in events if isinstance(e, SessionStarted)), None)
    session_id = start.session_id if start else Path(session_dir).name
    return SessionExport(
        session_id=session_id,
        config=start.config if start else {},
        events=events,
        summary=summarize(events),
    )


def _load_file(path: Path) -> SessionExport:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise ConfigError(f"cannot read session {path}: {e.__class__.__name__}") from None
    if not isinstance(data, dict) or data.get("schema_version") != SCHEMA_VERSION:
        raise ConfigError(f"{path}: not a session file of schema version {SCHEMA_VERSION}")
    try:
        return SessionExport.model_validate(data)
    except ValidationError as e:
        err = e.errors()[0]
        raise ConfigError(
            f"{path}: invalid session ({'.'.join(map(str, err['loc']))}: {err['msg']})"
        ) from None


def _fallback(file: Path) -> tuple[Path, str] | None:
    """``events.jsonl`` beside an unreadable ``session.json``, and the note that says so."""
    events = file.parent / EVENTS_FILE
    if file.name != EXPORT_FILE or not events.is_file():
        return None
    return events, f"{file} is torn or invalid, so the session is read from its {EVENTS_FILE}"


def read_session(path: Path) -> tuple[SessionExport, str | None]:
    """A session (its directory or its ``session.json``) and a note when it was read from its
    events because its ``session.json`` is torn or invalid.

    Raises:
        ConfigError: neither file holds a readable session.
    """
    path = Path(path)
    file = path / EXPORT_FILE if path.is_dir() else path
    if path.is_dir() and not file.is_file():
        return build_export(path), None
    try:
        return _load_file(file), None
    except ConfigError:
        fallback = _fallback(file)
        if fallback is None:
            raise
        return build_export(file.parent), fallback[1]


def load_export(path: Path) -> SessionExport:
    """Load a ``session.json`` (or a session directory, from its events).

    A torn or invalid ``session.json`` beside its ``events.jsonl`` is read from the events
    (the note is logged; :func:`read_session` returns it).
    """
    export, note = read_session(path)
    if note is not None:
        logger.warning(note)
    return export


def recording_source(path: Path) -> tuple[Path, str | None]:
    """The file a replay of the session at ``path`` answers from: ``path`` itself, or its
    ``events.jsonl`` (with a note) when its ``session.json`` is torn or invalid."""
    path = Path(path)
    file = path / EXPORT_FILE if path.is_dir() else path
    if file.name != EXPORT_FILE or not file.is_file():
        return path, None
    try:
        _load_file(file)
    except ConfigError:
        fallback = _fallback(file)
        if fallback is not None:
            return fallback
    return path, None


def write_atomic(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` whole: into a temporary file beside it, then renamed over it."""
    tmp = path.with_name(f".{path.name}.{secrets.token_hex(4)}.tmp")
    try:
        with open(tmp, "x", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise


def write_exports(session_dir: Path) -> tuple[Path, Path]:
    """Write ``session.json`` and ``transcript.md`` into the session directory (each whole)."""
    session_dir = Path(session_dir)
    export = build_export(session_dir)
    sj = session_dir / EXPORT_FILE
    write_atomic(sj, export.to_json())
    tm = session_dir / "transcript.md"
    write_atomic(tm, render_transcript(export))
    return sj, tm


def _md(text: str) -> str:
    """Escape text from a model for Markdown/HTML display."""
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;").replace("|", "\\|")


def render_transcript(export: SessionExport) -> str:
    """A readable account of the session: QA, each plan version, each step with its frame, VSR."""
    ev = export.events
    cfg = export.config
    lines: list[str] = [f"# Session {export.session_id}", ""]
    instr = next((e for e in ev if isinstance(e, InstructionGiven)), None)
    if instr:
        lines += [f"**Instruction:** {_md(instr.text)}", ""]
    meta = [
        ("Scene", cfg.get("scene")),
        ("Seed", cfg.get("seed")),
        (
            "Backend",
            cfg.get("model", {}).get("provider")
            if isinstance(cfg.get("model"), dict)
            else cfg.get("backend"),
        ),
        (
            "Model",
            cfg.get("model", {}).get("model") if isinstance(cfg.get("model"), dict) else None,
        ),
        ("Variant", cfg.get("variant")),
        ("Task", cfg.get("task_id")),
        ("Injected failures", ", ".join(cfg.get("inject", [])) or None),
    ]
    lines += [f"- {k}: {v}" for k, v in meta if v not in (None, "")]
    lines.append("")
    s = export.summary
    if "success" in s:
        verdict = {True: "succeeded", False: "failed"}.get(s["success"], "not confirmed")
        lines += [
            f"**Result:** {verdict} — {s.get('stop_reason', '')}; "
            f"{s.get('steps', 0)} steps, {s.get('replans', 0)} re-plans, {s.get('redos', 0)} redos, "
            f"{s.get('llm_calls', 0)} LLM calls, {s.get('tokens', 0)} tokens"
            + (f", ${s['cost_usd']:.4f}" if s.get("cost_usd") is not None else "")
            + (f", goal conditions {s['goal_conditions']}" if s.get("goal_conditions") else ""),
            "",
        ]
    goal = next((e for e in ev if isinstance(e, GoalSet)), None)
    if goal:
        g = goal.goal
        desc = ", ".join(f"{k}={v}" for k, v in g.items() if v not in ("", None, False, []))
        lines += [f"Goal ({goal.source}): {desc}", ""]

    for e in ev:
        if isinstance(e, QAEvent) and e.source == "std":
            lines += ["## Self-questioning (Socratic Task Decomposer)", ""]
            if e.pairs:
                for i, p in enumerate(e.pairs, 1):
                    lines += [f"**Q{i}.** {_md(p.question)}  ", f"**A{i}.** {_md(p.answer)}", ""]
            else:
                lines += ["```text", e.raw.strip(), "```", ""]
        elif isinstance(e, PlanEvent):
            title = (
                "Initial plan"
                if e.plan.version == 1
                else f"Revised plan (version {e.plan.version})"
            )
            lines += [f"## {title}", ""]
            if e.plan.version > 1:
                lines += [f"_{_md(e.plan.reason)}; resumes at step {e.start_index + 1}._", ""]
            for i, sg in enumerate(e.plan.subgoals, 1):
                mark = " ←" if e.plan.version > 1 and i == e.start_index + 1 else ""
                lines.append(f"{i}. `{sg}`{mark}")
            lines.append("")
            if e.plan.version > 1 and e.changes:
                lines += ["Changes: " + "; ".join(_md(c) for c in e.changes), ""]
            for w in e.warnings:
                lines.append(f"> warning: {_md(w)}")
            if e.warnings:
                lines.append("")
            lines += ["## Execution", ""] if e.plan.version == 1 else []
        elif isinstance(e, FailureInjected):
            lines += [f"- ⚡ injected `{e.failure.kind}`: {_md(e.failure.detail)}"]
        elif isinstance(e, SubgoalFinished):
            mark = "✅" if e.success else "❌"
            att = f" (attempt {e.attempt})" if e.attempt > 1 else ""
            line = f"- {mark} step {e.index + 1}: `{e.subgoal}`{att}"
            if e.instance:
                line += f" → {e.instance}"
            if not e.success:
                line += (
                    f" — failed (simulator, hidden from the planner: {e.reason}; {_md(e.message)})"
                )
            lines.append(line)
            if e.observation and e.observation.frame_path:
                seen = (
                    ", ".join(sorted({d.type for d in e.observation.detections}))
                    or "nothing recognisable"
                )
                lines.append(
                    f"  <br>![step {e.index + 1}]({e.observation.frame_path}) sees: {seen}"
                )
        elif isinstance(e, ValidityVerdict):
            lines += [
                "",
                f"### Vision-based re-planning at step {e.index + 1}",
                "",
                f"**Validity:** {'valid' if e.valid else 'invalid'} — target visible: "
                f"{_yn(e.target_visible)}, action feasible: {_yn(e.feasible)}, "
                f"object observed before: {_yn(e.object_observed)}  ",
                f"_{_md(e.reason)}_",
                "",
            ]
        elif isinstance(e, Redo):
            lines += [
                f"**Decision:** redo `{e.subgoal}` (attempt {e.attempt}) — treated as a controller hiccup",
                "",
            ]
        elif isinstance(e, Feedback):
            lines += ["**Feedback:**", ""]
            if e.pairs:
                for i, p in enumerate(e.pairs, 1):
                    lines += [f"- Q{i}. {_md(p.question)}", f"  A{i}. {_md(p.answer)}"]
            else:
                lines.append(_md(e.raw.strip()))
            lines.append("")
        elif isinstance(e, LLMFailed):
            lines += [f"> LLM call ({e.purpose}) failed: {_md(e.error)}", ""]
        elif isinstance(e, Notice) and e.level != "info":
            lines += [f"> {e.level}: {_md(e.message)}", ""]
        elif isinstance(e, EpisodeFinished):
            lines += ["", "## Outcome", ""]
            verdict = {True: "Succeeded", False: "Failed"}.get(e.success, "Not confirmed")
            lines.append(f"{verdict}: {_md(e.stop_reason)}.")
            if e.unconfirmed:
                lines.append(f"{_md(e.unconfirmed)}.")
            lines.append("")
            if e.goal and e.goal.conditions:
                lines += ["| goal condition | holds |", "|---|---|"]
                lines += [f"| {_md(c)} | {'yes' if ok else 'no'} |" for c, ok in e.goal.conditions]
                lines.append("")
            if e.final_state:
                lines += ["| object | type | parent | state |", "|---|---|---|---|"]
                for o in e.final_state:
                    flags = [
                        k
                        for k in ("open", "on", "sliced", "hot", "cold", "clean", "held")
                        if getattr(o, k)
                    ]
                    lines.append(
                        f"| {o.id} | {o.type} | {o.parent or '—'} | {', '.join(flags) or '—'} |"
                    )
                lines.append("")
    calls = [e for e in ev if isinstance(e, LLMResponse)]
    if calls:
        lines += [
            "## LLM calls",
            "",
            "| # | purpose | model | tokens | latency |",
            "|---|---|---|---|---|",
        ]
        for c in calls:
            tok = c.prompt_tokens + c.completion_tokens
            est = " (est.)" if c.tokens_estimated else ""
            cached = " cached" if c.cached else ""
            lines.append(
                f"| {c.call_id} | {c.purpose} | {c.model} | {tok}{est} | {c.latency_s * 1000:.0f} ms{cached} |"
            )
        lines.append("")
    return "\n".join(lines).rstrip() + "\n"


def _yn(v: bool | None) -> str:
    return "unknown" if v is None else "yes" if v else "no"
