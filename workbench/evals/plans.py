"""Plan accuracy without simulation: static plans for ALFRED records against the expert's.

Each record's instruction goes through the variant's decomposer and Task Planner (no world, no
execution); the parsed subgoals are compared with ``expert_subgoals`` by the metrics in
:mod:`workbench.evals.metrics`. Records are independent, so they can run in worker processes;
results are gathered in record order, so the report is the same whatever the worker count.
"""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass
from typing import Any

from workbench.core.errors import LLMConfigError, LLMError, PlanParseError
from workbench.core.events import LLMResponse
from workbench.core.redact import redact_urls
from workbench.core.types import Subgoal, Vocabulary
from workbench.evals.alfred import TASK_TYPES, alfred_vocabulary
from workbench.evals.fewshot import (
    ExampleRetriever,
    FewShotConfig,
    check_fewshot,
    needs_examples,
)
from workbench.evals.metrics import (
    as_triples,
    difference,
    error_categories,
    exact_match,
    relaxed_match,
    substitutions,
)
from workbench.llm.pricing import sum_costs
from workbench.planner.context import PlannerContext
from workbench.planner.protocol import ExamplesProvider, StepView
from workbench.planner.registry import PLANNERS
from workbench.prompts import PromptLibrary
from workbench.session.alfred_records import AlfredRecord


class _VocabularyOnly:
    """A planner environment with a vocabulary and no world (static planning only)."""

    def __init__(self, vocab: Vocabulary) -> None:
        self._vocab = vocab

    def vocabulary(self) -> Vocabulary:
        return self._vocab

    def execute(self, subgoal: Subgoal, index: int, attempt: int, plan_version: int) -> StepView:
        raise RuntimeError("plan-accuracy evaluation does not execute plans")


@dataclass(frozen=True)
class PlanEvalConfig:
    variant: str = "socratic"
    model: dict[str, Any] | None = None
    """``ModelConfig`` fields; offline when omitted."""
    prompts_dir: str | None = None
    fewshot: FewShotConfig | None = None
    """For variants that show examples (``llm-planner``); the defaults when omitted."""


def make_examples(variant: str, fewshot: FewShotConfig | None) -> ExamplesProvider | None:
    """The examples provider a variant needs (``None`` for the zero-shot variants)."""
    if not needs_examples(variant):
        return None
    return ExampleRetriever.from_config(fewshot or FewShotConfig()).render


def _make_model(cfg: PlanEvalConfig) -> Any:
    from workbench.session.runner import ModelConfig, build_model

    return build_model(ModelConfig(**(cfg.model or {})))


_WORKER: dict[str, Any] = {}


def _worker_init(cfg: PlanEvalConfig) -> None:
    _WORKER["cfg"] = cfg
    _WORKER["model"] = _make_model(cfg)
    _WORKER["examples"] = make_examples(cfg.variant, cfg.fewshot)


def evaluate_record(
    record: AlfredRecord,
    cfg: PlanEvalConfig,
    model: Any,
    vocab: Vocabulary,
    examples: ExamplesProvider | None = None,
) -> dict[str, Any]:
    responses: list[LLMResponse] = []

    def emit(e: Any) -> None:
        if isinstance(e, LLMResponse):
            responses.append(e)

    planner = PLANNERS.build(
        cfg.variant,
        PlannerContext(
            model, PromptLibrary(cfg.prompts_dir), _VocabularyOnly(vocab), emit, examples=examples
        ),
    )
    expert = as_triples(record.expert_subgoals)
    pred: list[tuple[str, str, str | None]] | None
    error = None
    try:
        plan = planner.plan(record.instruction)
        pred = [sg.as_triple() for sg in plan.subgoals]
    except PlanParseError as e:
        pred, error = None, str(e)
    except LLMConfigError:
        raise  # no record can succeed as configured: stop the evaluation
    except LLMError as e:
        pred, error = None, f"llm: {e}"
    return {
        "id": record.id,
        "task_type": record.task_type,
        "instruction": record.instruction,
        "predicted": [list(t) for t in pred] if pred is not None else None,
        "expert": [list(t) for t in expert],
        "exact": pred is not None and exact_match(pred, expert),
        "relaxed": pred is not None and relaxed_match(pred, expert, record.instruction),
        "errors": error_categories(pred, expert, set(vocab.object_types)),
        "difference": list(difference(pred, expert)),
        "error": error,
        "llm_calls": len(responses),
        "tokens": sum(r.prompt_tokens + r.completion_tokens for r in responses),
        "cost_usd": sum_costs(r.cost_usd for r in responses),
        "cached_calls": sum(1 for r in responses if r.cached),
    }


def _run_one(record: AlfredRecord) -> dict[str, Any]:
    return evaluate_record(
        record, _WORKER["cfg"], _WORKER["model"], alfred_vocabulary(), _WORKER["examples"]
    )


def evaluate_plans(
    records: list[AlfredRecord],
    cfg: PlanEvalConfig,
    workers: int = 1,
    progress: Callable[[int, int], None] | None = None,
) -> dict[str, Any]:
    """Evaluate every record; returns the report (headline figures, breakdowns, episodes)."""
    if needs_examples(cfg.variant):
        check_fewshot(cfg.fewshot or FewShotConfig())
    t0 = time.perf_counter()
    results: list[dict[str, Any]] = []
    if workers <= 1:
        model = _make_model(cfg)
        vocab = alfred_vocabulary()
        examples = make_examples(cfg.variant, cfg.fewshot)
        for i, r in enumerate(records):
            results.append(evaluate_record(r, cfg, model, vocab, examples))
            if progress:
                progress(i + 1, len(records))
    else:
        with ProcessPoolExecutor(
            max_workers=workers, initializer=_worker_init, initargs=(cfg,)
        ) as pool:
            for i, res in enumerate(pool.map(_run_one, records, chunksize=8)):
                results.append(res)
                if progress:
                    progress(i + 1, len(records))
    return build_report(results, cfg, time.perf_counter() - t0)


def _acc(rows: list[dict[str, Any]], key: str) -> float:
    return round(sum(1 for r in rows if r[key]) / len(rows), 4) if rows else 0.0


def build_report(
    results: list[dict[str, Any]], cfg: PlanEvalConfig, wall_s: float
) -> dict[str, Any]:
    by_type: dict[str, Any] = {}
    order = [t for t in TASK_TYPES if any(r["task_type"] == t for r in results)]
    order += sorted({r["task_type"] for r in results} - set(order))
    for t in order:
        rows = [r for r in results if r["task_type"] == t]
        by_type[t] = {
            "n": len(rows),
            "subgoal_acc": _acc(rows, "exact"),
            "relaxed_acc": _acc(rows, "relaxed"),
        }
    errors: dict[str, int] = {}
    for r in results:
        for c in r["errors"]:
            errors[c] = errors.get(c, 0) + 1
    differences: dict[str, dict[str, int]] = {}
    subs: Counter[tuple[str, str]] = Counter()
    for t in order:
        kinds: Counter[str] = Counter()
        for r in results:
            if r["task_type"] != t or r["exact"]:
                continue
            diff = r["difference"]
            kinds["+".join(diff)] += 1
            if list(diff) == ["names"]:
                subs.update(substitutions(as_triples(r["predicted"]), as_triples(r["expert"])))
        differences[t] = dict(kinds.most_common())
    report = {
        "kind": "plans",
        "variant": cfg.variant,
        "model": cfg.model or {"provider": "offline"},
        **(
            {"fewshot": asdict(cfg.fewshot or FewShotConfig())}
            if needs_examples(cfg.variant)
            else {}
        ),
        "n": len(results),
        "subgoal_acc": _acc(results, "exact"),
        "relaxed_acc": _acc(results, "relaxed"),
        "by_task_type": by_type,
        "errors": dict(sorted(errors.items())),
        "differences": {
            "by_task_type": differences,
            "substitutions": [[p, e, n] for (p, e), n in subs.most_common(12)],
        },
        "llm_calls": sum(r["llm_calls"] for r in results),
        "tokens": sum(r["tokens"] for r in results),
        "cost_usd": sum_costs(r.get("cost_usd") for r in results),
        "cached_calls": sum(r.get("cached_calls", 0) for r in results),
        "wall_s": round(wall_s, 2),
        "episodes": results,
    }
    return redact_urls(report)
