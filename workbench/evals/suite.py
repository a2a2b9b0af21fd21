"""Closed-loop evaluation: every task of a scene's suite through the full loop; SR and GC.

SR is the fraction of episodes whose goal conditions all hold at the end; GC is micro-averaged
as ALFRED does (satisfied conditions over all episodes divided by all conditions). Episodes are
independent and seeded (placements, injected failures), so the report is the same whatever the
executor or worker count. Worker processes each build their own world once and reset it per task,
or build a new one per task where the scene's kind asks for it (``fresh_per_episode``).

Where the episodes run is the caller's choice: :func:`evaluate_suite` takes an
:class:`Executor` (the Ray one is :class:`workbench.evals.ray_executor.RayExecutor`) and runs
them in this process or a local process pool when it is given none.
"""

from __future__ import annotations

import contextlib
import logging
import signal
import tempfile
import threading
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Protocol

from workbench.console import stdout_to_stderr
from workbench.core.errors import ConfigError, LLMConfigError, WorkbenchError
from workbench.core.redact import redact_urls
from workbench.evals.fewshot import FewShotConfig
from workbench.evals.metrics import exact_match
from workbench.evals.pool import Lost, run_pool
from workbench.evals.suites import Task, suite_tasks
from workbench.llm.pricing import sum_costs
from workbench.session.categories import category, category_counts
from workbench.sim import kind_of, load_world

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class SuiteEvalConfig:
    suite: str = "kitchen-v1"
    variant: str = "socratic"
    model: dict[str, Any] | None = None
    seed: int = 0
    """Added to each task's own seed."""
    inject_rate: float = 0.0
    prompts_dir: str | None = None
    sessions_dir: str | None = None
    """Keep each episode's session here; temporary (and discarded) when omitted."""
    fewshot: FewShotConfig | None = None
    """For variants that show examples (``llm-planner``); the defaults when omitted."""


Progress = Callable[[int, int], None]
"""Called with (episodes done, episodes in all) as rows come back."""
OnRow = Callable[[dict[str, Any]], None]
"""Called with each episode's row as soon as it ends (a run folder appends it)."""


class Executor(Protocol):
    """Runs each task's episode (:func:`run_task`) somewhere; the rows in ``tasks`` order."""

    def __call__(
        self, tasks: Sequence[Task], cfg: SuiteEvalConfig, progress: Progress | None = None
    ) -> list[dict[str, Any]]: ...


_WORKER: dict[str, Any] = {}


def _warm_meaning() -> None:
    """Load the offline reasoner's sentence-embedding model, and embed the type descriptions,
    in the background as the worker starts, so that its one step in memory (about 200 MB)
    comes before the first episodes, not whenever a record first describes a thing; a failure
    to load is left to the reading that needs it, which says why."""
    from workbench.language import embedding, meaning

    def load() -> None:
        with contextlib.suppress(Exception):
            meaning.warm_up()

    if embedding.runtime() is not None:
        # not a daemon: a process that ends while the runtime is loading waits for it, since
        # native code torn down mid-load aborts the process
        threading.Thread(target=load, name="meaning-warm-up").start()


def _setup(cfg: SuiteEvalConfig, scene: str) -> dict[str, Any]:
    from workbench.session.runner import ModelConfig, build_model

    if "model" not in _WORKER:
        model_cfg = ModelConfig(**(cfg.model or {}))
        _WORKER["model"] = build_model(model_cfg)
        if model_cfg.provider == "offline":
            _warm_meaning()
    if "examples" not in _WORKER:
        from workbench.evals.plans import make_examples

        _WORKER["examples"] = make_examples(cfg.variant, cfg.fewshot)
    return _WORKER


def _world(env: dict[str, Any], task: Task) -> Any:
    """The worker's world for ``task``: the scene's own (reset per task, or built afresh where
    the kind asks), or a world of the room the task brings (kept while the room is the same)."""
    kind = kind_of(task.scene)
    if task.layout is not None:
        if kind.rooms is None:
            raise ConfigError(f"scene {task.scene!r} builds no rooms from records")
        if "rooms" not in env:
            env["rooms"] = kind.rooms()
        return env["rooms"].get(task.layout)
    key = f"world:{task.scene}"
    if key in env and kind.fresh_per_episode:
        env[key].close()
        del env[key]
    if key not in env:
        env[key] = load_world(task.scene)
    return env[key]


def declined_row(
    task_id: str, task_type: str, instruction: str, reason: str, room: str | None = None
) -> dict[str, Any]:
    """The row of an episode that could not run: a failure whose reason names the task."""
    if task_id not in reason:
        reason = f"record {task_id}: {reason}"
    return {
        "id": task_id,
        "task_type": task_type,
        "instruction": instruction,
        **({"room": room} if room is not None else {}),
        "success": False,
        "gc_satisfied": 0,
        "gc_total": 1,
        "steps": 0,
        "replans": 0,
        "redos": 0,
        "llm_calls": 0,
        "tokens": 0,
        "cost_usd": None,
        "cached_calls": 0,
        "injected": 0,
        "stop_reason": f"declined: {reason}",
        "plan_exact": None,
        "category": "declined",
    }


def lost_row(task: Task, reason: str) -> dict[str, Any]:
    """The row of an episode whose worker process died while running it: an ``execution error``
    saying how (``was killed by SIGKILL``), so the run's other episodes stand."""
    why = f"the worker process running it {reason}"
    row = declined_row(task.id, task.task_type, task.instruction, why)
    row |= _layout_fields(task)
    row["stop_reason"] = f"stopped: {row['stop_reason'].removeprefix('declined: ')}"
    row["error"] = why
    row["category"] = category(row)
    return row


def _declined(task: Task, reason: str) -> dict[str, Any]:
    row = declined_row(task.id, task.task_type, task.instruction, reason)
    return row | _layout_fields(task)


def _layout_fields(task: Task) -> dict[str, Any]:
    if task.layout is None:
        return {}
    return {
        "room": task.layout.get("room"),
        "floor_plan": task.layout.get("floor_plan"),
        "expert_path_length": task.layout.get("expert_path_length"),
    }


def run_task(task: Task, cfg: SuiteEvalConfig) -> dict[str, Any]:
    """One episode; returns its row for the report.

    A task whose world cannot be built, or whose episode raises, is one ``declined`` row (a
    failure naming the task) and the evaluation goes on; only a model that no task can reach
    (:class:`LLMConfigError`) stops it.
    """
    env = _setup(cfg, task.scene)
    try:
        return _run_episode(env, task, cfg)
    except _Settings as e:
        raise e.error from None
    except LLMConfigError:
        raise
    except Exception as e:  # noqa: BLE001 - one bad record must not lose the others
        log.warning("task %s declined", task.id, exc_info=True)
        return _declined(task, str(e) or e.__class__.__name__)


class _Settings(Exception):
    """An error in the evaluation's own settings (prompts, failure kinds): stops it."""

    def __init__(self, error: WorkbenchError) -> None:
        super().__init__(str(error))
        self.error = error


def _run_episode(env: dict[str, Any], task: Task, cfg: SuiteEvalConfig) -> dict[str, Any]:
    from workbench.session.runner import EpisodeConfig, EpisodeRunner

    world = _world(env, task)
    ecfg = EpisodeConfig(
        scene=task.scene,
        seed=task.seed + cfg.seed,
        room=task.layout,
        instruction=task.instruction,
        task_id=task.id,
        goal=task.goal,
        goal_source="alfred" if task.layout is not None else "task",
        variant=cfg.variant,
        inject_rate=cfg.inject_rate,
        prompts_dir=cfg.prompts_dir,
        fewshot=asdict(cfg.fewshot or FewShotConfig()) if env["examples"] else None,
    )
    with tempfile.TemporaryDirectory() as tmp, stdout_to_stderr():
        root = Path(cfg.sessions_dir) if cfg.sessions_dir else Path(tmp)
        try:
            runner = EpisodeRunner(
                ecfg,
                world=world,
                model=env["model"],
                session_dir=root / task.id,
                examples=env["examples"],
            )
        except WorkbenchError as e:  # the evaluation's settings: the same for every task
            raise _Settings(e) from None
        result = runner.run()
    if isinstance(runner.error, LLMConfigError):
        raise runner.error  # no task can succeed as configured: stop the evaluation
    gc = result["goal_conditions"] or {"satisfied": 0, "total": 0}
    expert = getattr(task, "expert", None)
    predicted_v1 = next((e.plan.subgoals for e in runner.log.events if e.kind == "plan"), [])
    row = {
        "id": task.id,
        "task_type": task.task_type,
        "instruction": task.instruction,
        **_layout_fields(task),
        "success": bool(result["success"]),
        "gc_satisfied": gc["satisfied"],
        "gc_total": gc["total"],
        "steps": len(result["steps"]),
        "replans": result["replans"],
        "redos": result["redos"],
        "llm_calls": result["llm_calls"],
        "tokens": result["tokens"],
        "cost_usd": result.get("cost_usd"),
        "cached_calls": result.get("cached_calls", 0),
        "injected": sum(1 for e in runner.log.events if e.kind == "failure_injected"),
        "stop_reason": result["stop_reason"],
        **({"path_length": result["path_length"]} if task.layout is not None else {}),
        "plan_exact": (
            exact_match([s.as_triple() for s in predicted_v1], [tuple(x) for x in expert])
            if expert
            else None
        ),
    }
    # What a reader of one episode wants to see, and what its failure category is read from.
    row["goal"] = task.goal.model_dump(exclude_defaults=True)
    row["plan"] = [[s["action"], s["object"], s.get("receptacle")] for s in result["plan"]]
    row["goal_conditions"] = gc.get("conditions", [])
    if task.layout is not None:
        row["final_state"] = result["final_state"]
    if cfg.sessions_dir:
        row["session"] = str(Path(cfg.sessions_dir) / task.id)
    row["category"] = category(row)
    return row


def _run_in_worker(args: tuple[Task, SuiteEvalConfig]) -> dict[str, Any]:
    return run_task(*args)


def _world_group(args: tuple[Task, SuiteEvalConfig]) -> str | None:
    """The episodes that share a world, kept on one worker: the annotations of one ALFRED trial
    (``...#0``, ``...#1``) start in the same room."""
    task = args[0]
    if task.layout is None:
        return None
    return task.id.rpartition("#")[0] or None


def _ignore_sigint() -> None:
    """A worker leaves Ctrl-C to the evaluation's own process, which stops it in order."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def run_local(
    tasks: Sequence[Task],
    cfg: SuiteEvalConfig,
    progress: Progress | None = None,
    workers: int = 1,
    on_row: OnRow | None = None,
    stop: threading.Event | None = None,
) -> list[dict[str, Any]]:
    """The local executor: in this process, or in a pool of ``workers`` processes.

    ``on_row`` gets each row as its episode ends (in the order they end); the rows returned are
    in ``tasks`` order. Once ``stop`` is set, no episode starts: those under way finish and
    their rows come back with the others. A worker process that dies (killed, out of memory, a
    crash in a native library) costs the episode it was running, an ``execution error`` row
    naming how it died (:func:`lost_row`); a new process takes its place and the run goes on.
    The annotations of one ALFRED trial run on one worker, which keeps their room's world.
    """
    rows: list[dict[str, Any] | None] = [None] * len(tasks)

    def done(i: int, row: dict[str, Any], count: int) -> None:
        rows[i] = row
        if on_row:
            on_row(row)
        if progress:
            progress(count, len(tasks))

    if workers <= 1:
        for i, t in enumerate(tasks):
            if stop is not None and stop.is_set():
                break
            done(i, run_task(t, cfg), i + 1)
    else:
        results = run_pool(
            _run_in_worker,
            [(t, cfg) for t in tasks],
            workers,
            initializer=_ignore_sigint,
            stopped=None if stop is None else stop.is_set,
            group=_world_group,
        )
        for count, (i, out) in enumerate(results, 1):
            done(i, lost_row(tasks[i], out.reason) if isinstance(out, Lost) else out, count)
    return [r for r in rows if r is not None]


def evaluate_suite(
    cfg: SuiteEvalConfig,
    workers: int = 1,
    tasks: Iterable[Task] | None = None,
    progress: Progress | None = None,
    executor: Executor | None = None,
    on_row: OnRow | None = None,
) -> dict[str, Any]:
    """Run the suite (or ``tasks``) and build its report.

    Args:
        workers: Processes for the local executor (ignored when ``executor`` is given).
        executor: Where the episodes run; :func:`run_local` with ``workers`` when omitted.
        on_row: Gets each episode's row as it ends.
    """
    from workbench.evals.fewshot import check_fewshot, needs_examples

    if needs_examples(cfg.variant):
        check_fewshot(cfg.fewshot or FewShotConfig())
    todo = list(tasks) if tasks is not None else suite_tasks(cfg.suite)
    t0 = time.perf_counter()
    rows = run_rows(todo, cfg, workers, progress, executor, on_row)
    return build_suite_report(rows, cfg, time.perf_counter() - t0, planned=len(todo))


def path_weighted(rows: list[dict[str, Any]]) -> dict[str, float]:
    """ALFRED's PLWSR and PLWGC (``models/eval/eval_task.py``): each episode's success and its
    share of goal conditions, times ``min(1, L*/L)``, summed with weights ``L*`` (the expert's
    path length) over the sum of ``L*``; an episode that never ran counts as a failure."""
    weighted = [r for r in rows if r.get("expert_path_length")]
    total = sum(r["expert_path_length"] for r in weighted)
    if not weighted or not total:
        return {}
    sr = gc = 0.0
    for r in weighted:
        ls, length = r["expert_path_length"], r.get("path_length") or 0
        w = min(1.0, ls / length) if length else 0.0
        sr += float(r["success"]) * w * ls
        gc += (r["gc_satisfied"] / r["gc_total"] if r["gc_total"] else 0.0) * w * ls
    return {"plw_sr": round(sr / total, 4), "plw_gc": round(gc / total, 4)}


def run_rows(
    tasks: Sequence[Task],
    cfg: SuiteEvalConfig,
    workers: int = 1,
    progress: Progress | None = None,
    executor: Executor | None = None,
    on_row: OnRow | None = None,
    stop: threading.Event | None = None,
) -> list[dict[str, Any]]:
    """The rows of ``tasks`` from ``executor`` (or the local one); ``on_row`` gets each as it
    ends (as the executor returns them, for one that is not local); ``stop`` ends a local run
    after the episodes under way."""
    if executor is None:
        return run_local(tasks, cfg, progress, workers, on_row, stop)
    rows = executor(tasks, cfg, progress)
    for row in rows:
        if on_row:
            on_row(row)
    return rows


def block(rows: list[dict[str, Any]]) -> dict[str, Any]:
    total = sum(r["gc_total"] for r in rows)
    exact = [r["plan_exact"] for r in rows if r["plan_exact"] is not None]
    return {
        "n": len(rows),
        "sr": round(sum(r["success"] for r in rows) / len(rows), 4) if rows else 0.0,
        "gc": round(sum(r["gc_satisfied"] for r in rows) / total, 4) if total else 0.0,
        "subgoal_acc": round(sum(exact) / len(exact), 4) if exact else None,
        **path_weighted(rows),
        "steps": sum(r["steps"] for r in rows),
        "replans": sum(r["replans"] for r in rows),
    }


def build_suite_report(
    rows: list[dict[str, Any]], cfg: SuiteEvalConfig, wall_s: float, planned: int | None = None
) -> dict[str, Any]:
    """The report of ``rows``; ``planned`` (the tasks there were) marks a run cut short."""
    types = list(dict.fromkeys(r["task_type"] for r in rows))
    head = block(rows)
    report = {
        "kind": "suite",
        "suite": cfg.suite,
        "variant": cfg.variant,
        "model": cfg.model or {"provider": "offline"},
        "seed": cfg.seed,
        "inject_rate": cfg.inject_rate,
        **head,
        "by_task_type": {t: block([r for r in rows if r["task_type"] == t]) for t in types},
        "categories": category_counts(rows),
        "redos": sum(r["redos"] for r in rows),
        "injected": sum(r["injected"] for r in rows),
        "llm_calls": sum(r["llm_calls"] for r in rows),
        "tokens": sum(r["tokens"] for r in rows),
        "cost_usd": sum_costs(r.get("cost_usd") for r in rows),
        "cached_calls": sum(r.get("cached_calls", 0) for r in rows),
        "wall_s": round(wall_s, 2),
        **({"interrupted": planned} if planned is not None and planned > len(rows) else {}),
        "config": asdict(cfg),
        "episodes": rows,
    }
    return redact_urls(report)
