"""Failure injection: every registered kind fires where it applies, is recorded, and is seeded."""

from __future__ import annotations

from collections.abc import Callable

import pytest
from sim_support import sg

from workbench.core.errors import ConfigError
from workbench.core.types import FailureReason as R
from workbench.core.types import Outcome
from workbench.sim import FAILURES, load_world
from workbench.sim.household.world import KitchenWorld


@pytest.fixture(scope="module")
def world() -> KitchenWorld:
    w = load_world("kitchen-v1", seed=0)
    yield w
    w.close()


def prepare(w: KitchenWorld, seed: int = 0) -> KitchenWorld:
    w.reset(seed)
    for oid in ("Apple_1", "Apple_2", "Knife_1"):
        w.place_object(oid, "DiningTable_1")
    return w


def _glitch(w: KitchenWorld) -> tuple[list, tuple, R, Callable[[KitchenWorld, Outcome], None]]:
    def check(w: KitchenWorld, out: Outcome) -> None:
        assert w.state.held is None and all(not o.held for o in w.state.objects.values())
        assert w.execute(sg("Pickup", "Apple")).success

    return [], ("Pickup", "Apple"), R.CONTROLLER_GLITCH, check


def _door(w: KitchenWorld):
    def check(w: KitchenWorld, out: Outcome) -> None:
        assert w.state.furniture["Fridge_1"].open is False
        assert "Fridge_1" in out.injected.detail

    return (
        [("Pickup", "Apple"), ("Open", "Fridge")],
        ("Put", "Apple", "Fridge"),
        R.RECEPTACLE_CLOSED,
        check,
    )


def _moved(w: KitchenWorld):
    def check(w: KitchenWorld, out: Outcome) -> None:
        knife = w.state.objects["Knife_1"]
        assert (
            knife.parent in w.scene.furniture and w.scene.furniture[knife.parent].type == "Drawer"
        )
        assert w.controller.enclosed("Knife_1")
        assert knife.parent in out.injected.detail

    return [], ("Pickup", "Knife"), R.NOT_VISIBLE, check


def _slip(w: KitchenWorld):
    def check(w: KitchenWorld, out: Outcome) -> None:
        apple = next(
            o for o in w.state.objects.values() if o.type == "Apple" and o.id in out.injected.detail
        )
        assert not apple.held and w.state.held is None
        assert w.execute(sg("Pickup", "Apple")).success

    return [("Pickup", "Apple")], ("Put", "Apple", "CounterTop"), R.NOTHING_HELD, check


def _removed(w: KitchenWorld):
    def check(w: KitchenWorld, out: Outcome) -> None:
        gone = w.state.objects[out.instance]
        assert gone.removed and not gone.active
        again = w.execute(sg("Pickup", "Apple"))
        assert again.success and again.instance != out.instance

    return [], ("Pickup", "Apple"), R.NOT_VISIBLE, check


SCENARIOS = {
    "controller_glitch": _glitch,
    "door_closed": _door,
    "object_moved": _moved,
    "grasp_slip": _slip,
    "object_removed": _removed,
}


def _kitchen_kinds() -> list[str]:
    w = load_world("kitchen-v1")
    try:
        return w.failure_kinds()
    finally:
        w.close()


KITCHEN_KINDS = _kitchen_kinds()
"""The registered kinds that apply in the kitchen (tabletop-only kinds are tested there)."""


def test_every_registered_kind_has_a_scenario_and_a_docstring() -> None:
    assert sorted(SCENARIOS) == sorted(KITCHEN_KINDS)
    for _, _, kind in FAILURES.implementations():
        doc = type(kind).__doc__ or ""
        assert "Applies" in doc and len(doc) > 100


@pytest.mark.parametrize("kind", KITCHEN_KINDS)
def test_kind_fires_once_and_is_recorded(world: KitchenWorld, kind: str) -> None:
    w = prepare(world)
    setup, step, reason, check = SCENARIOS[kind](w)
    w.arm_failure(kind)
    for s in setup:
        out = w.execute(sg(*s))
        assert out.success and out.injected is None, (s, out)
    at = w.state.step
    out = w.execute(sg(*step))
    assert not out.success and out.reason == reason, out
    assert out.injected is not None and out.injected.kind == kind and out.injected.step == at
    assert out.injected.detail
    assert w.armed_failures() == []
    check(w, out)


@pytest.mark.parametrize("kind", KITCHEN_KINDS)
def test_injection_is_deterministic(world: KitchenWorld, kind: str) -> None:
    results = []
    for _ in range(2):
        w = prepare(world, seed=3)
        setup, step, _, _ = SCENARIOS[kind](w)
        w.arm_failure(kind)
        for s in setup:
            w.execute(sg(*s))
        out = w.execute(sg(*step))
        results.append((out, w.observe().rgb.tobytes(), w.object_states()))
    assert results[0] == results[1]


def test_at_step_fires_at_that_execution(world: KitchenWorld) -> None:
    w = prepare(world)
    w.arm_failure("controller_glitch", at_step=2)
    outs = [
        w.execute(sg("Pickup", "Apple")),
        w.execute(sg("Put", "Apple", "CounterTop")),
        w.execute(sg("Pickup", "Apple")),
    ]
    assert outs[0].success and outs[1].success
    assert outs[2].reason == R.CONTROLLER_GLITCH and outs[2].injected.step == 2


def test_at_step_waits_for_the_next_step_it_applies_to(world: KitchenWorld) -> None:
    w = prepare(world)
    w.arm_failure("door_closed", at_step=0)
    assert w.execute(sg("Pickup", "Apple")).injected is None
    assert w.execute(sg("Open", "Fridge")).injected is None
    out = w.execute(sg("Put", "Apple", "Fridge"))
    assert out.reason == R.RECEPTACLE_CLOSED and out.injected.step == 2


def test_a_step_where_the_glitch_does_not_apply_fails_on_its_own(world: KitchenWorld) -> None:
    w = prepare(world)
    w.arm_failure("controller_glitch")
    out = w.execute(sg("Put", "Apple", "CounterTop"))
    assert out.reason == R.NOTHING_HELD and out.injected is None
    assert w.armed_failures() == [("controller_glitch", None)]


def test_unknown_kind_lists_the_known_ones(world: KitchenWorld) -> None:
    with pytest.raises(ConfigError) as err:
        world.arm_failure("meteor_strike")
    for k in FAILURES:
        assert k in str(err.value)


def test_failure_kinds_for_the_kitchen(world: KitchenWorld) -> None:
    assert world.failure_kinds() == sorted(SCENARIOS)
    assert "lid_closed" not in world.failure_kinds()


def test_reset_disarms(world: KitchenWorld) -> None:
    world.reset(0)
    world.arm_failure("grasp_slip")
    world.reset(0)
    assert world.armed_failures() == []
