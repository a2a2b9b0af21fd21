"""Task suites by id, as the scene kinds register them (:data:`workbench.sim.SUITES`).

Each scene kind's package holds its suites (the kitchen's in :mod:`workbench.sim.household.suite`,
the tabletop's in :mod:`workbench.sim.tabletop.suite`); evaluations reach them here by id.
"""

from __future__ import annotations

from workbench.core.tasks import Task
from workbench.sim import SUITES


def suite_tasks(suite: str) -> list[Task]:
    return SUITES.get(suite)(suite)


def find_task(task_id: str, scene: str = "kitchen-v1") -> Task:
    """A task by id (``cool-03`` or ``kitchen-v1/cool-03``)."""
    from workbench.core.errors import ConfigError

    suite, _, tid = task_id.rpartition("/")
    tasks = suite_tasks(suite or scene)
    for t in tasks:
        if t.id == tid:
            return t
    raise ConfigError(
        f"unknown task {task_id!r} (e.g. {', '.join(t.id for t in tasks[:: len(tasks) // 7][:7])})"
    )


__all__ = ["SUITES", "Task", "find_task", "suite_tasks"]
