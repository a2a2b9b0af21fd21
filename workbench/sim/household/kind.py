"""The household scene kind, as registered (:class:`~workbench.sim.kind.SceneKind`)."""

from __future__ import annotations

from workbench.core.types import HOUSEHOLD_ACTIONS
from workbench.sim.household import failures, goal_reading, schema
from workbench.sim.household.alfred_room import RoomWorlds
from workbench.sim.household.suite import kitchen_suite
from workbench.sim.household.world import KitchenWorld
from workbench.sim.kind import SceneKind

KIND = SceneKind(
    name="household",
    validate=schema.validate,
    build=KitchenWorld,
    actions=HOUSEHOLD_ACTIONS,
    failures=failures.KINDS,
    read_goal=goal_reading.read_goal,
    suites={"kitchen-v1": kitchen_suite},
    cameras=("ego",),
    robot=False,
    rooms=RoomWorlds,
)
"""ALFRED's household: an agent that walks to what it acts on, under ALFRED's rules."""
