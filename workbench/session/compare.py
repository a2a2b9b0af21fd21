"""Two closed-loop runs, episode by episode: what changed, and is it more than chance?

On the records both runs ran (paired by id): SR and GC of each, ``delta_sr`` (B − A), a paired
bootstrap 95% interval of that difference (``ci95``: records resampled with replacement, a fixed
seed, so the same two runs always give the same interval), McNemar's exact two-sided test on the
discordant pairs (``mcnemar_p``: under no difference, a record that flips is as likely to flip
either way, so the smaller of ``gained`` and ``lost`` is binomial with p = 1/2), the records that
flipped, and the failure categories of each side by side.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from workbench.core.errors import ConfigError
from workbench.session.categories import CATEGORIES, category_counts
from workbench.session.runs import RUN_FILE, RunFolder, sr_gc

BOOTSTRAP_RESAMPLES = 10_000
BOOTSTRAP_SEED = 0


def load_rows(source: str | Path) -> tuple[str, list[dict[str, Any]], dict[str, Any]]:
    """``(name, episode rows, head)`` of a run folder or a ``report.json`` with its episodes.

    Raises:
        ConfigError: ``source`` is neither, or holds no episodes.
    """
    path = Path(source)
    if path.is_dir() and (path / RUN_FILE).is_file():
        run = RunFolder.open(path)
        meta = run.meta()
        return meta.get("id", path.name), run.rows(), meta
    file = path / "report.json" if path.is_dir() else path
    try:
        report = json.loads(file.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ConfigError(f"{source}: no run folder or report.json there") from None
    except (OSError, json.JSONDecodeError) as e:
        raise ConfigError(f"{file}: not a readable report ({e})") from None
    rows = report.get("episodes") if isinstance(report, dict) else None
    if not isinstance(rows, list):
        raise ConfigError(f"{file}: a report without episodes cannot be compared record by record")
    return str(source), rows, {k: v for k, v in report.items() if k != "episodes"}


def mcnemar_exact(gained: int, lost: int) -> float:
    """McNemar's exact two-sided p for ``gained`` and ``lost`` discordant pairs."""
    n = gained + lost
    if n == 0:
        return 1.0
    k = min(gained, lost)
    tail = sum(math.comb(n, i) for i in range(k + 1)) / 2**n
    return min(1.0, 2 * tail)


def bootstrap_ci(a: list[bool], b: list[bool], resamples: int = BOOTSTRAP_RESAMPLES) -> list[float]:
    """The paired bootstrap 95% interval of ``mean(b) - mean(a)`` (records resampled together)."""
    import numpy as np

    n = len(a)
    if n == 0:
        return [0.0, 0.0]
    diffs = np.asarray(b, dtype=np.int8) - np.asarray(a, dtype=np.int8)
    rng = np.random.default_rng(BOOTSTRAP_SEED)
    means = np.concatenate(
        [
            diffs[rng.integers(0, n, size=(min(1000, resamples - i), n))].mean(axis=1)
            for i in range(0, resamples, 1000)
        ]
    )
    lo, hi = np.percentile(means, [2.5, 97.5])
    return [round(float(lo), 4), round(float(hi), 4)]


def compare_runs(a: str | Path, b: str | Path) -> dict[str, Any]:
    """The paired comparison of run (or report) ``a`` with ``b`` (see the module docstring).

    Raises:
        ConfigError: either cannot be read, or they share no record.
    """
    name_a, rows_a, head_a = load_rows(a)
    name_b, rows_b, head_b = load_rows(b)
    by_a = {str(r["id"]): r for r in rows_a if "id" in r}
    by_b = {str(r["id"]): r for r in rows_b if "id" in r}
    ids = [i for i in by_a if i in by_b]
    if not ids:
        raise ConfigError(f"{name_a} and {name_b} share no record: nothing to compare")
    ok_a = [bool(by_a[i].get("success")) for i in ids]
    ok_b = [bool(by_b[i].get("success")) for i in ids]
    gained = [i for i, x, y in zip(ids, ok_a, ok_b, strict=True) if y and not x]
    lost = [i for i, x, y in zip(ids, ok_a, ok_b, strict=True) if x and not y]
    n = len(ids)
    sr_a, sr_b = sum(ok_a) / n, sum(ok_b) / n
    cats_a = category_counts(by_a[i] for i in ids)
    cats_b = category_counts(by_b[i] for i in ids)
    return {
        "a": {"name": name_a, "variant": head_a.get("variant"), "n": len(rows_a)},
        "b": {"name": name_b, "variant": head_b.get("variant"), "n": len(rows_b)},
        "n": n,
        "sr_a": round(sr_a, 4),
        "sr_b": round(sr_b, 4),
        "gc_a": sr_gc([by_a[i] for i in ids])[1],
        "gc_b": sr_gc([by_b[i] for i in ids])[1],
        "delta_sr": round(sr_b - sr_a, 4),
        "ci95": bootstrap_ci(ok_a, ok_b),
        "mcnemar_p": float(f"{mcnemar_exact(len(gained), len(lost)):.6g}"),
        "gained": gained,
        "lost": lost,
        "categories": {
            name: {"a": cats_a.get(name, 0), "b": cats_b.get(name, 0)}
            for name, _ in CATEGORIES
            if cats_a.get(name) or cats_b.get(name)
        },
    }


def comparison_markdown(c: dict[str, Any], max_listed: int | None = None) -> str:
    """The comparison as Markdown tables (at most ``max_listed`` flipped records of each kind)."""

    def pct(x: float) -> str:
        return f"{100 * x:.2f}"

    lo, hi = c["ci95"]
    lines = [
        f"# {c['a']['name']} (A) vs {c['b']['name']} (B): {c['n']} records both ran",
        "",
        "| | A | B | B − A |",
        "|---|---:|---:|---:|",
        f"| SR | {pct(c['sr_a'])} | {pct(c['sr_b'])} | {pct(c['delta_sr'])} "
        f"(95% CI {pct(lo)} to {pct(hi)}) |",
        f"| GC | {pct(c['gc_a'])} | {pct(c['gc_b'])} | {pct(c['gc_b'] - c['gc_a'])} |",
        "",
        f"McNemar's exact p = {c['mcnemar_p']:.4g} ({len(c['gained'])} gained, "
        f"{len(c['lost'])} lost).",
        "",
    ]
    if c["categories"]:
        lines += ["| failure category | A | B |", "|---|---:|---:|"]
        lines += [f"| {k} | {v['a']} | {v['b']} |" for k, v in c["categories"].items()]
        lines.append("")
    for what in ("gained", "lost"):
        if c[what]:
            lines.append(f"{what.capitalize()} (failed in {'A' if what == 'gained' else 'B'}): ")
            shown = c[what] if max_listed is None else c[what][:max_listed]
            lines += [f"- {i}" for i in shown]
            if len(shown) < len(c[what]):
                lines.append(f"- … and {len(c[what]) - len(shown)} more")
            lines.append("")
    return "\n".join(lines)
