"""Evaluation reports: JSON, Markdown tables in the paper's layout, PNG charts; comparison and
the regression gate."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from workbench.core.errors import ConfigError
from workbench.core.redact import redact_urls
from workbench.evals.alfred import PAPER_TABLE2

HEADLINE = {
    "plans": ("subgoal_acc", "relaxed_acc"),
    "suite": ("sr", "gc", "subgoal_acc"),
    "alfred": ("sr", "gc", "plw_sr", "plw_gc"),
}
"""The metrics the regression gate watches, per report kind."""


def summary(report: dict[str, Any]) -> dict[str, Any]:
    """The report without its per-episode rows (what ``--json`` prints), URLs redacted."""
    return redact_urls({k: v for k, v in report.items() if k != "episodes"})


def _pct(x: float | None) -> str:
    return "—" if x is None else f"{100 * x:.2f}"


def markdown(report: dict[str, Any]) -> str:
    kind = report.get("kind")
    lines = []
    if kind == "plans":
        lines += [
            f"# Subgoal planning accuracy — variant `{report['variant']}`, "
            f"model `{report['model'].get('provider')}/{report['model'].get('model') or 'default'}`",
            "",
            f"{report['n']} episodes; Subgoal ACC {_pct(report['subgoal_acc'])}%, relaxed {_pct(report['relaxed_acc'])}%; "
            f"{report['llm_calls']} LLM calls, {report['tokens']} tokens, {report['wall_s']} s.",
            "",
            "| Task type | n | Subgoal ACC | Relaxed ACC | paper: LLM-Planner | paper: Socratic Planner |",
            "|---|---:|---:|---:|---:|---:|",
        ]
        for t, row in report["by_task_type"].items():
            llmp, soc = PAPER_TABLE2.get(t, (None, None))
            lines.append(
                f"| {t} | {row['n']} | {_pct(row['subgoal_acc'])} | {_pct(row['relaxed_acc'])} | "
                f"{llmp if llmp is not None else '—'} | {soc if soc is not None else '—'} |"
            )
        lines += ["", "Paper figures: Table 2 (valid unseen, GPT-4o, static planning).", ""]
        if report.get("errors"):
            lines += ["| error category | episodes |", "|---|---:|"]
            lines += [f"| {k} | {v} |" for k, v in report["errors"].items()]
            lines.append("")
        lines += _differences(report)
    elif kind == "suite":
        lines += [
            f"# Closed-loop suite `{report['suite']}` — variant `{report['variant']}`, inject rate {report.get('inject_rate', 0)}",
            "",
            f"{report['n']} episodes; SR {_pct(report['sr'])}%, GC {_pct(report['gc'])}%"
            + (
                f", Subgoal ACC {_pct(report['subgoal_acc'])}%"
                if report.get("subgoal_acc") is not None
                else ""
            )
            + f"; {report['replans']} re-plans, {report['llm_calls']} LLM calls, {report['tokens']} tokens, {report['wall_s']} s.",
            "",
            "| Task type | n | SR | GC | Subgoal ACC | steps | re-plans |",
            "|---|---:|---:|---:|---:|---:|---:|",
        ]
        for t, row in report["by_task_type"].items():
            lines.append(
                f"| {t} | {row['n']} | {_pct(row['sr'])} | {_pct(row['gc'])} | {_pct(row.get('subgoal_acc'))} | "
                f"{row['steps']} | {row['replans']} |"
            )
        lines.append("")
        lines += _categories(report)
    elif kind == "alfred":
        lines += _alfred_markdown(report)
    else:
        lines.append("```json\n" + json.dumps(summary(report), indent=2) + "\n```")
    return "\n".join(lines)


def _alfred_markdown(report: dict[str, Any]) -> list[str]:
    from workbench.evals.alfred_loop import table1

    head = (
        f"# ALFRED closed loop — variant `{report['variant']}`, inject rate "
        f"{report.get('inject_rate', 0)}"
    )
    lines = [
        head,
        "",
        f"{report['n']} records ({report.get('declined', 0)} declined"
        + (
            f", interrupted after {report['n']} of {report['interrupted']}"
            if report.get("interrupted")
            else ""
        )
        + f"); SR {_pct(report['sr'])}%, GC {_pct(report['gc'])}%, PLWSR "
        f"{_pct(report.get('plw_sr'))}%, PLWGC {_pct(report.get('plw_gc'))}%; {report['steps']} steps, {report['replans']} re-plans, "
        f"{report.get('injected', 0)} failures injected, {report['llm_calls']} LLM calls, "
        f"{report['tokens']} tokens, {report['wall_s']} s.",
        "",
        "Table 1 layout (ALFRED valid seen; the paper's rows are GPT-4o in AI2-THOR):",
        "",
        *table1(report),
        "",
        "| Room | n | SR | GC | PLWSR | PLWGC | steps | re-plans |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r, row in report.get("by_room", {}).items():
        lines.append(
            f"| {r} | {row['n']} | {_pct(row['sr'])} | {_pct(row['gc'])} | "
            f"{_pct(row.get('plw_sr'))} | {_pct(row.get('plw_gc'))} | {row['steps']} | "
            f"{row['replans']} |"
        )
    lines += [
        "",
        "| Task type | n | SR | GC | PLWSR | PLWGC | steps | re-plans |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for t, row in report["by_task_type"].items():
        lines.append(
            f"| {t} | {row['n']} | {_pct(row['sr'])} | {_pct(row['gc'])} | "
            f"{_pct(row.get('plw_sr'))} | {_pct(row.get('plw_gc'))} | {row['steps']} | "
            f"{row['replans']} |"
        )
    lines.append("")
    return lines + _categories(report)


def _categories(report: dict[str, Any]) -> list[str]:
    """Why the unsuccessful episodes failed (``workbench/session/categories.py``)."""
    cats = report.get("categories")
    if not cats:
        return []
    lines = ["| why it failed | episodes |", "|---|---:|"]
    lines += [f"| {k} | {v} |" for k, v in cats.items()]
    return [*lines, ""]


_DIFF_COLUMNS = (
    ("knife_rest", "knife rest only"),
    ("open_close", "Open/Close only"),
    ("names", "names only"),
)


def _differences(report: dict[str, Any]) -> list[str]:
    """The exact misses by what they come down to (``metrics.difference``)."""
    diffs = report.get("differences")
    if not diffs or not any(diffs.get("by_task_type", {}).values()):
        return []
    lines = [
        "What the exact misses come down to (the plans agree once the named difference is "
        "ignored; see `workbench/evals/metrics.py`):",
        "",
        "| Task type | misses | "
        + " | ".join(h for _, h in _DIFF_COLUMNS)
        + " | combinations of these | other |",
        "|---|---:|" + "---:|" * (len(_DIFF_COLUMNS) + 2),
    ]
    for t, kinds in diffs["by_task_type"].items():
        single = [kinds.get(k, 0) for k, _ in _DIFF_COLUMNS]
        other = kinds.get("other", 0)
        combos = sum(kinds.values()) - sum(single) - other
        lines.append(
            f"| {t} | {sum(kinds.values())} | "
            + " | ".join(str(n) for n in single)
            + f" | {combos} | {other} |"
        )
    if diffs.get("substitutions"):
        lines += [
            "",
            "Most common name substitutions in names-only misses (predicted → expert): "
            + ", ".join(f"{p} → {e} ({n})" for p, e, n in diffs["substitutions"])
            + ".",
        ]
    return [*lines, ""]


def chart(report: dict[str, Any], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    types = list(report["by_task_type"])
    rows = report["by_task_type"]
    if report.get("kind") == "plans":
        series = [("Subgoal ACC", [rows[t]["subgoal_acc"] * 100 for t in types])]
        series.append(("Relaxed ACC", [rows[t]["relaxed_acc"] * 100 for t in types]))
        series.append(("paper: Socratic (GPT-4o)", [PAPER_TABLE2.get(t, (0, 0))[1] for t in types]))
        title = f"Plan accuracy by task type ({report['variant']})"
    elif report.get("kind") == "alfred":
        rooms = report.get("by_room", {})
        types = types + list(rooms)
        rows = {**rows, **rooms}
        series = [
            ("SR", [rows[t]["sr"] * 100 for t in types]),
            ("GC", [rows[t]["gc"] * 100 for t in types]),
        ]
        title = f"ALFRED closed loop by task type and room ({report['variant']})"
    else:
        series = [
            ("SR", [rows[t]["sr"] * 100 for t in types]),
            ("GC", [rows[t]["gc"] * 100 for t in types]),
        ]
        title = f"Suite {report.get('suite')} by task type ({report['variant']})"
    fig, ax = plt.subplots(figsize=(9 if len(types) < 9 else 12, 4.2), dpi=110)
    width = 0.8 / len(series)
    for k, (label, vals) in enumerate(series):
        xs = [i + (k - (len(series) - 1) / 2) * width for i in range(len(types))]
        bars = ax.bar(xs, vals, width, label=label)
        ax.bar_label(bars, fmt="%.0f", fontsize=7, padding=1)
    ax.set_xticks(range(len(types)), types)
    if report.get("kind") == "alfred" and report.get("by_room"):
        split = len(report["by_task_type"]) - 0.5  # task types on the left, rooms on the right
        ax.axvline(split, color="grey", linewidth=0.8, linestyle="--")
    ax.set_ylim(0, 110)
    ax.set_ylabel("%")
    ax.set_title(title)
    ax.legend(fontsize=8, loc="upper right", ncols=len(series))
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def write_report(report: dict[str, Any], directory: Path) -> list[Path]:
    """``report.json`` (all rows), ``report.md`` and ``by_task_type.png`` in ``directory``."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    paths = [directory / "report.json", directory / "report.md", directory / "by_task_type.png"]
    report = redact_urls(report)
    paths[0].write_text(json.dumps(report, indent=2) + "\n", encoding="utf-8")
    paths[1].write_text(markdown(report) + "\n", encoding="utf-8")
    chart(report, paths[2])
    return paths


def load_report(path: Path | str) -> dict[str, Any]:
    path = Path(path)
    if path.is_dir():
        path = path / "report.json"
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as e:
        raise ConfigError(f"cannot read report {path}: {e.__class__.__name__}") from None
    if not isinstance(data, dict) or "n" not in data or "by_task_type" not in data:
        raise ConfigError(f"{path}: not an evaluation report")
    return data


def compare(
    a: dict[str, Any], b: dict[str, Any]
) -> list[tuple[str, str, float | None, float | None]]:
    """Rows ``(scope, metric, a, b)`` for every headline metric, overall and by task type."""
    kind = a.get("kind", "plans")
    metrics = [m for m in HEADLINE.get(kind, ()) if m in a or m in b]
    rows: list[tuple[str, str, float | None, float | None]] = [
        ("all", m, a.get(m), b.get(m)) for m in metrics
    ]
    types = list(dict.fromkeys(list(a["by_task_type"]) + list(b["by_task_type"])))
    for t in types:
        ra, rb = a["by_task_type"].get(t, {}), b["by_task_type"].get(t, {})
        rows += [(t, m, ra.get(m), rb.get(m)) for m in metrics if m in ra or m in rb]
    return rows


def compare_table(a: dict[str, Any], b: dict[str, Any], names: tuple[str, str] = ("A", "B")) -> str:
    lines = [f"| scope | metric | {names[0]} | {names[1]} | Δ |", "|---|---|---:|---:|---:|"]
    for scope, m, x, y in compare(a, b):
        d = f"{100 * (y - x):+.2f}" if x is not None and y is not None else "—"
        lines.append(f"| {scope} | {m} | {_pct(x)} | {_pct(y)} | {d} |")
    return "\n".join(lines)


def regressions(baseline: dict[str, Any], current: dict[str, Any], tolerance: float) -> list[str]:
    """Headline metrics (overall) that dropped by more than ``tolerance``."""
    out = []
    for scope, m, base, cur in compare(baseline, current):
        if scope != "all" or base is None or cur is None:
            continue
        if cur < base - tolerance:
            out.append(
                f"{m} dropped from {_pct(base)}% to {_pct(cur)}% (tolerance {100 * tolerance:.1f} points)"
            )
    return out
