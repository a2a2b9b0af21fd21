"""What every registered scene owes the workbench, checked for each scene of the registry.

A scene registered tomorrow gets these tests the day it is registered: its kind describes its
worlds truthfully; the same seed gives the same scene; a snapshot restores exactly; a reset
starts over; detections come only from pixels the frame shows; and every failure kind the scene
lists can be made to fire there, on a step that would otherwise succeed, found by a search over
situations built from the scene's own vocabulary (no per-scene script).
"""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from workbench.core.types import Subgoal
from workbench.core.world import World
from workbench.sim import FAILURES, SCENES, kind_of, load_world


@pytest.fixture(scope="module", params=SCENES.keys())
def world(request) -> Iterator:
    w = load_world(request.param)
    yield w
    w.close()


def sg(action: str, obj: str, rec: str | None = None) -> Subgoal:
    return Subgoal(action=action, object=obj, receptacle=rec)


def test_the_kind_describes_its_worlds(world) -> None:
    kind = kind_of(world.scene_id)
    vocab = world.vocabulary()
    assert isinstance(world, World)
    assert vocab.kind == world.kind == kind.name
    assert vocab.actions == list(kind.actions)
    assert world.camera_names() == kind.cameras
    assert bool(world.robots()) is kind.robot
    implemented = {f.name for f in kind.failures}
    assert set(world.failure_kinds()) <= implemented
    assert set(FAILURES.of(kind.name).keys()) == implemented
    assert world.meshes() and all(p.mesh.vertices.size for p in world.meshes())


def test_same_seed_same_scene_and_frame(world) -> None:
    world.reset(5)
    first, states = world.observe().rgb.tobytes(), world.object_states()
    pick = world.vocabulary().pickupable_types[0]
    world.execute(sg("Pickup", pick))
    world.reset(5)
    assert world.observe().rgb.tobytes() == first
    assert world.object_states() == states
    world.reset(6)
    assert world.observe().rgb.tobytes() != first


def test_snapshot_restore_is_exact(world) -> None:
    world.reset(2)
    snap = world.snapshot()
    obs, states = world.observe(), world.object_states()
    for t in world.vocabulary().pickupable_types[:4]:
        if world.execute(sg("Pickup", t)).success:
            break
    assert world.object_states() != states or world.observe().rgb.tobytes() != obs.rgb.tobytes()
    world.restore(snap)
    again = world.observe()
    assert again.rgb.tobytes() == obs.rgb.tobytes()
    assert again.detections == obs.detections
    assert world.object_states() == states


def test_reset_starts_over(world) -> None:
    world.reset(3)
    world.arm_failure(world.failure_kinds()[0])
    world.execute(sg("Pickup", world.vocabulary().pickupable_types[0]))
    world.reset(3)
    assert world.armed_failures() == []
    assert world.object_states(touched_only=True) == []
    assert world.state.step == 0


@pytest.mark.parametrize("seed", [0, 1])
def test_detections_come_from_visible_pixels(world, seed: int) -> None:
    world.reset(seed)
    obs = world.observe()
    camera, seg = world.segmentation()
    assert obs.detections
    seen = set()
    for d in obs.detections:
        assert camera.pixels_of(seg, d.instance) == d.pixels >= camera.min_pixels
        x0, y0, x1, y1 = d.bbox
        assert 0 <= x0 < x1 <= world.width and 0 <= y0 < y1 <= world.height
        seen.add(d.instance)
    for iid in camera.scene.instance_ids:
        if iid not in seen:
            assert camera.pixels_of(seg, iid) < camera.min_pixels


def _situations(world) -> Iterator[tuple[list[Subgoal], list[Subgoal]]]:
    """(steps that set a situation up, subgoals to try a failure kind on in it), from the
    scene's vocabulary: picking things up, opening things, and putting what is held somewhere
    (an opened container first)."""
    v = world.vocabulary()
    picks, opens = v.pickupable_types, v.openable_types
    yield [], [sg("Pickup", t) for t in picks[:6]] + [sg("Open", r) for r in opens]
    for r in opens:
        for t in picks:
            yield [sg("Open", r), sg("Pickup", t)], [sg("Put", t, r)]
    for t in picks[:6]:
        yield [sg("Pickup", t)], [sg("Put", t, r) for r in v.receptacle_types[:4]]


def _would_succeed(world, subgoal: Subgoal) -> bool:
    snap = world.snapshot()
    try:
        return world.execute(subgoal).success
    finally:
        world.restore(snap)


def test_every_failure_kind_the_scene_lists_fires_there(world) -> None:
    impls = FAILURES.of(world.kind)
    found: dict[str, tuple[list[Subgoal], Subgoal]] = {}
    for setup, tries in _situations(world):
        todo = [k for k in world.failure_kinds() if k not in found]
        if not todo:
            break
        world.reset(0)
        if not all(world.execute(s).success for s in setup):
            continue
        feasible = [c for c in tries if _would_succeed(world, c)]
        for name in todo:
            hit = next((c for c in feasible if impls.get(name).applies(world, c)), None)
            if hit is not None:
                found[name] = (setup, hit)
    assert sorted(found) == world.failure_kinds()
    for name, (setup, hit) in found.items():
        world.reset(0)
        for s in setup:
            assert world.execute(s).success
        world.arm_failure(name)
        out = world.execute(hit)
        assert out.injected is not None and out.injected.kind == name, (name, hit)
        assert world.armed_failures() == []
