"""``eval alfred``: real ALFRED instructions through the whole loop, each in its own room.

Each record becomes a :class:`~workbench.core.tasks.Task`
(:func:`workbench.session.alfred_records.record_task`): its instruction, its goal from
``pddl_params`` and its room as the task's layout, from which the household kind builds the
world. The planner is given the instruction and the world's vocabulary, never these fields.

The report is a suite report (``kind: alfred``) with SR/GC by task type and by room, and every
episode's plan, goal conditions and final state; its Markdown is laid out as the paper's Table 1.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Any

from workbench.core.errors import ConfigError
from workbench.core.tasks import Task
from workbench.evals.suite import (
    Executor,
    OnRow,
    Progress,
    SuiteEvalConfig,
    block,
    build_suite_report,
    declined_row,
    run_rows,
)
from workbench.session.alfred_records import AlfredRecord, record_task
from workbench.sim import ROOMS

PAPER_TABLE1 = {
    "llm-planner": ("LLM-Planner (few-shot)", 13.53, 28.28),
    "static": ("Static planner", 13.41, 27.61),
    "socratic": ("Socratic Planner", 18.78, 32.20),
}
"""The paper's Table 1, ALFRED valid seen: variant -> (row name, SR %, GC %)."""


def alfred_tasks(records: Sequence[AlfredRecord]) -> list[Task | dict[str, Any]]:
    """Each record's task, or its ``declined`` row when it cannot become one."""
    out: list[Task | dict[str, Any]] = []
    for r in records:
        try:
            out.append(record_task(r))
        except ConfigError as e:
            out.append(declined_row(r.id, r.task_type, r.instruction, str(e), r.room))
    return out


def sample(records: Sequence[AlfredRecord], n: int | None) -> list[AlfredRecord]:
    """``n`` records spread evenly over the file (all of them when ``n`` is ``None``)."""
    if n is None or n >= len(records):
        return list(records)
    if n <= 0:
        raise ConfigError("--sample must be at least 1")
    return [records[(i * len(records)) // n] for i in range(n)]


def evaluate_alfred(
    records: Sequence[AlfredRecord],
    cfg: SuiteEvalConfig,
    workers: int = 1,
    progress: Progress | None = None,
    executor: Executor | None = None,
    on_row: OnRow | None = None,
) -> dict[str, Any]:
    """Run every record closed-loop in its room; the report with SR/GC by task type and room.

    ``on_row`` gets each episode's row as it ends (a run folder appends it)."""
    from workbench.evals.fewshot import FewShotConfig, check_fewshot, needs_examples

    if needs_examples(cfg.variant):
        check_fewshot(cfg.fewshot or FewShotConfig())
    items = alfred_tasks(records)
    tasks = [t for t in items if isinstance(t, Task)]
    t0 = time.perf_counter()
    for item in items:
        if isinstance(item, dict) and on_row:
            on_row(item)  # a record that could not become a task: its row is written at once
    ran = run_rows(tasks, cfg, workers, progress, executor, on_row)
    rows = _in_order(items, ran)
    return alfred_report(rows, cfg, time.perf_counter() - t0, planned=len(items))


def alfred_report(
    rows: list[dict[str, Any]], cfg: SuiteEvalConfig, wall_s: float, planned: int | None = None
) -> dict[str, Any]:
    """The ``kind: alfred`` report of ``rows``: SR/GC (and PLWSR/PLWGC) overall, by task type
    and by room; ``planned`` (the records there were) marks a run cut short."""
    report = build_suite_report(rows, cfg, wall_s, planned=planned)
    report["kind"] = "alfred"
    rooms = [r for r in ROOMS if any(x.get("room") == r for x in rows)]
    report["by_room"] = {r: block([x for x in rows if x.get("room") == r]) for r in rooms}
    report["declined"] = sum(1 for r in rows if str(r["stop_reason"]).startswith("declined"))
    return report


def _in_order(
    items: Sequence[Task | dict[str, Any]], ran: Sequence[dict[str, Any]]
) -> list[dict[str, Any]]:
    """Declined rows and the episodes' rows in the records' order (up to an interruption)."""
    rows: list[dict[str, Any]] = []
    it = iter(ran)
    for item in items:
        if isinstance(item, dict):
            rows.append(item)
            continue
        row = next(it, None)
        if row is None:  # interrupted: the rest never ran
            break
        rows.append(row)
    return rows


def _pct(x: float | None) -> str:
    return "—" if x is None else f"{100 * x:.2f}"


def table1(report: dict[str, Any]) -> list[str]:
    """Markdown lines: the paper's Table 1 rows and this report's row."""
    variant = report.get("variant", "socratic")
    model = report.get("model", {})
    ours = (
        f"| **this run**: `{variant}`, {model.get('provider', 'offline')}"
        f"{'/' + model['model'] if model.get('model') else ''}, inject rate "
        f"{report.get('inject_rate', 0)} | {report['n']} | {100 * report['sr']:.2f} | "
        f"{100 * report['gc']:.2f} | {_pct(report.get('plw_sr'))} | {_pct(report.get('plw_gc'))} |"
    )
    lines = [
        "| Method | episodes | SR | GC | PLWSR | PLWGC |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    for key, (name, sr, gc) in PAPER_TABLE1.items():
        mark = " ← same variant" if key == variant else ""
        lines.append(f"| paper: {name} (GPT-4o){mark} | 820 | {sr:.2f} | {gc:.2f} | — | — |")
    lines.append(ours)
    return lines


__all__ = [
    "PAPER_TABLE1",
    "alfred_tasks",
    "evaluate_alfred",
    "sample",
    "table1",
]
