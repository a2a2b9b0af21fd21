"""Suite episodes as Ray tasks (``workbench eval suite --executor ray [--ray-address ADDR]``).

Each task of the suite becomes one Ray task running :func:`workbench.evals.suite.run_task`.
Ray reuses its worker processes, and ``run_task`` keeps the world and the chat model it built
in a per-process cache, so every worker builds each scene once and resets it by seed per task.
Rows stream back as tasks finish (the progress bar moves with them) and are put back in suite
order, so the report is the one the local executor writes.

Ray is an optional extra (``pip install 'workbench[ray]'``). Without ``--ray-address`` (and
without ``RAY_ADDRESS`` in the environment) a local Ray instance is started for the run and
shut down after it; with an address the run joins that cluster, whose nodes need the workbench
installed (and the scene and prompt files it reads). A Ray instance that is already initialised
in the calling process (as in the tests) is used as it is.

:class:`RayExecutor` is what the command line hands to
:func:`~workbench.evals.suite.evaluate_suite`; the suite runner never imports this module.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from workbench.core.errors import ConfigError
from workbench.evals.suite import Progress, SuiteEvalConfig, run_task
from workbench.evals.suites import Task


def _episode(task: Task, cfg: SuiteEvalConfig) -> dict[str, Any]:
    return run_task(task, cfg)


def _ray() -> Any:
    try:
        import ray
    except ImportError:
        raise ConfigError(
            "--executor ray needs the ray extra: pip install 'workbench[ray]'"
        ) from None
    return ray


def run_ray(
    tasks: Sequence[Task],
    cfg: SuiteEvalConfig,
    address: str | None = None,
    progress: Progress | None = None,
) -> list[dict[str, Any]]:
    """Run every task as a Ray task; the rows in the order of ``tasks``."""
    ray = _ray()
    started = False
    if not ray.is_initialized():
        try:
            ray.init(
                address=address,
                include_dashboard=False,
                log_to_driver=False,  # worker output must not reach the --json stdout
                configure_logging=False,
            )
        except ConnectionError as e:
            raise ConfigError(f"cannot reach the Ray cluster at {address}: {e}") from None
        started = True
    try:
        remote = ray.remote(num_cpus=1, max_retries=0)(_episode)
        cfg_ref = ray.put(cfg)
        refs = [remote.remote(t, cfg_ref) for t in tasks]
        where = {ref: i for i, ref in enumerate(refs)}
        rows: dict[int, dict[str, Any]] = {}
        pending = list(refs)
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            for ref in done:
                try:
                    rows[where[ref]] = ray.get(ref)
                except ray.exceptions.RayTaskError as e:
                    raise e.as_instanceof_cause() from None
                if progress:
                    progress(len(rows), len(refs))
        return [rows[i] for i in range(len(refs))]
    finally:
        if started:
            ray.shutdown()


@dataclass(frozen=True)
class RayExecutor:
    """An :class:`~workbench.evals.suite.Executor` that runs each episode as a Ray task."""

    address: str | None = None
    """The cluster to join; a local instance for the run when omitted (and no ``RAY_ADDRESS``)."""

    def __call__(
        self, tasks: Sequence[Task], cfg: SuiteEvalConfig, progress: Progress | None = None
    ) -> list[dict[str, Any]]:
        return run_ray(tasks, cfg, self.address, progress)
