"""The tabletop scene kind, as registered (:class:`~workbench.sim.kind.SceneKind`)."""

from __future__ import annotations

from workbench.core.types import TABLETOP_ACTIONS
from workbench.sim.kind import SceneKind
from workbench.sim.tabletop import failures, goal_reading, schema
from workbench.sim.tabletop.camera import CAMERAS
from workbench.sim.tabletop.suite import tabletop_suite
from workbench.sim.tabletop.world import build

KIND = SceneKind(
    name="tabletop",
    validate=schema.validate,
    build=build,
    actions=TABLETOP_ACTIONS,
    failures=failures.KINDS,
    read_goal=goal_reading.read_goal,
    suites={"tabletop-ur5e-v1": tabletop_suite},
    cameras=CAMERAS,
    robot=True,
    fresh_per_episode=True,
)
"""The UR5e tabletop of the paper's robot study. Evaluations build a new world for every
episode: a reused pybullet client can carry contact and solver state from one episode into the
next, and then which episodes a worker ran before would change a result."""
