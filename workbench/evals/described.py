"""Instructions that describe things instead of naming them, run closed loop with their goal.

A described set is a YAML list of ``{scene, say, goal, tests}``: the instruction as a person
would say it, the goal a person would check (in the grammar of ``run --goal``,
:func:`workbench.session.goals.parse_goal`) and which kind of description it tests (use, look,
material, place, relative or purpose clause, similar objects, plural, negation). Each runs with
its goal given (source ``user``), so its verdict does not depend on the planner's reading; the
report counts SR and the runs whose ``success`` is true while the final state misses the goal
(there must be none).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ConfigDict

from workbench.core.errors import ConfigError
from workbench.domain import ALFRED
from workbench.session.goals import parse_goal


class Described(BaseModel):
    """One instruction of a described set."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    scene: str
    say: str
    goal: str
    tests: str


def load_described(path: str | Path) -> list[Described]:
    """The set in ``path``; every goal parsed and fit for the domain.

    Raises:
        ConfigError: a malformed entry, or a goal that puts a thing where it cannot go.
    """
    try:
        raw = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
        items = [Described.model_validate(x) for x in raw]
    except (OSError, yaml.YAMLError, TypeError, ValueError) as e:
        raise ConfigError(f"{path}: not a described set ({e.__class__.__name__})") from None
    for it in items:
        goal = parse_goal(it.goal)
        for c in goal.conditions:
            parent = c.get("parent")
            if parent and not ALFRED.accepts_type(str(parent), str(c["object"])):
                raise ConfigError(f"{path}: {it.say!r}: a {parent} does not take a {c['object']}")
    return items


@dataclass(frozen=True)
class DescribedRun:
    item: Described
    success: bool | None
    goal_holds: bool
    plan: list[str]
    readings: list[str]
    """What the planner's self-QA said each described phrase is."""


def run_described(item: Described, world: Any, model: Any, session_dir: Path) -> DescribedRun:
    """One closed-loop episode of ``item`` in ``world`` (reset by the runner), goal given."""
    from workbench.session.runner import EpisodeConfig, EpisodeRunner

    cfg = EpisodeConfig(
        scene=item.scene,
        instruction=item.say,
        goal=parse_goal(item.goal),
        goal_source="user",
    )
    runner = EpisodeRunner(cfg, world=world, model=model, session_dir=session_dir)
    result = runner.run()
    gc = result["goal_conditions"] or {"satisfied": 0, "total": 1}
    return DescribedRun(
        item=item,
        success=result["success"],
        goal_holds=gc["total"] > 0 and gc["satisfied"] == gc["total"],
        plan=[
            f"{s['action']}({s['object']}{', ' + s['receptacle'] if s.get('receptacle') else ''})"
            for s in result["plan"]
        ],
        readings=[
            f"{p['question']} {p['answer']}"
            for p in result["qa"]
            if p["question"].startswith("What is '")
        ],
    )


def summarise(runs: Iterable[DescribedRun]) -> dict[str, Any]:
    """SR overall and by kind of description, and the runs that claimed a success they lack."""
    runs = list(runs)
    by: dict[str, list[DescribedRun]] = {}
    for r in runs:
        by.setdefault(r.item.tests, []).append(r)
    return {
        "n": len(runs),
        "sr": round(sum(1 for r in runs if r.success) / len(runs), 4) if runs else 0.0,
        "by_kind": {
            k: {"n": len(v), "sr": round(sum(1 for r in v if r.success) / len(v), 4)}
            for k, v in sorted(by.items())
        },
        "false_success": [r.item.say for r in runs if r.success and not r.goal_holds],
        "failed": [(r.item.say, r.plan) for r in runs if not r.success],
    }
