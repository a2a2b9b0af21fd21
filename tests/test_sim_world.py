"""World-level behaviour: protocol, vocabulary, seeded determinism, snapshots, motion, meshes."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from sim_support import sg

from workbench.core.errors import ConfigError
from workbench.core.types import HOUSEHOLD_ACTIONS
from workbench.core.world import MotionFrame, World
from workbench.sim import load_world
from workbench.sim.household import rules
from workbench.sim.household.world import KitchenWorld


@pytest.fixture(scope="module")
def world() -> KitchenWorld:
    w = load_world("kitchen-v1", seed=0)
    yield w
    w.close()


def placements(w: KitchenWorld) -> list[tuple[str, str | None, tuple[float, ...]]]:
    out = []
    for oid, o in sorted(w.state.objects.items()):
        if o.active:
            out.append((oid, o.parent, tuple(round(v, 6) for v in w.controller.object_point(oid))))
    return out


def test_implements_the_world_protocol(world: KitchenWorld) -> None:
    assert isinstance(world, World)
    assert world.scene_id == "kitchen-v1"


def test_vocabulary(world: KitchenWorld) -> None:
    v = world.vocabulary()
    assert v.actions == list(HOUSEHOLD_ACTIONS)
    for t in (
        "Faucet",
        "Sink",
        "SinkBasin",
        "Fridge",
        "AppleSliced",
        "BreadSliced",
        "TomatoSliced",
        "LettuceSliced",
        "PotatoSliced",
        "Apple",
        "Knife",
        "StoveBurner",
        "DeskLamp",
    ):
        assert t in v.object_types, t
    assert v.object_types == sorted(v.object_types)
    assert "Fridge" in v.openable_types and "Drawer" in v.openable_types
    assert {"Microwave", "Faucet", "DeskLamp", "CoffeeMachine"} <= set(v.toggleable_types)
    assert set(v.sliceable_types) == {"Apple", "Bread", "Lettuce", "Potato", "Tomato"}
    assert "AppleSliced" in v.pickupable_types and "Fridge" not in v.pickupable_types
    assert {"Bowl", "Fridge", "SinkBasin", "StoveBurner"} <= set(v.receptacle_types)
    assert "Knife" in v.rules and "microwave" in v.rules


def test_same_seed_same_scene_and_identical_frame(world: KitchenWorld) -> None:
    world.reset(3)
    first, obs1 = placements(world), world.observe()
    world.reset(7)
    world.execute(sg("Pickup", "Apple"))
    world.reset(3)
    assert placements(world) == first
    obs2 = world.observe()
    assert obs1.rgb.tobytes() == obs2.rgb.tobytes()
    assert obs1.detections == obs2.detections
    assert obs1.rgb.shape == (240, 320, 3) and obs1.rgb.dtype == np.uint8


def test_episode_replays_identically_after_another_episode(world: KitchenWorld) -> None:
    plan = [
        ("Pickup", "Knife"),
        ("Slice", "Apple"),
        ("Put", "Knife", "CounterTop"),
        ("Open", "Fridge"),
    ]

    def run() -> list:
        world.reset(3)
        out = []
        for step in plan:
            res = world.execute(sg(*step))
            out.append((res, world.observe().rgb.tobytes(), world.state.agent))
        return out

    first = run()
    world.reset(8)
    world.execute(sg("Pickup", "Mug"))
    world.execute(sg("Open", "Microwave"))
    assert run() == first


def test_a_reset_restored_is_the_reset_laid_out_anew(world: KitchenWorld) -> None:
    """A seed reset again is restored from the reset kept (see ``KitchenWorld.reset``): after an
    episode that sliced, opened and carried things, it is the same world as laying it out anew."""

    def seen() -> tuple:
        st = world.state
        objs = sorted(
            (o.id, o.active, o.parent, o.held, o.sliced, o.dirty) for o in st.objects.values()
        )
        furn = sorted((f, s.open, s.on) for f, s in st.furniture.items())
        return placements(world), objs, furn, st.agent, world.observe().rgb.tobytes()

    world.reset(4)
    for step in [("Pickup", "Knife"), ("Slice", "Apple"), ("Open", "Fridge"), ("Pickup", "Mug")]:
        world.execute(sg(*step))
    world.reset(4)
    restored = seen()
    world._resets.clear()
    world.reset(4)
    assert seen() == restored


def test_different_seeds_differ(world: KitchenWorld) -> None:
    seen = set()
    frames = set()
    for seed in range(4):
        world.reset(seed)
        seen.add(tuple(placements(world)))
        frames.add(world.observe().rgb.tobytes())
    assert len(seen) == 4 and len(frames) == 4


def test_hidden_instances_occur_but_every_type_is_mostly_findable(world: KitchenWorld) -> None:
    types = sorted(
        {o.type for o in world.state.objects.values() if not rules.is_sliced_piece(o.type)}
    )
    hidden_seen = 0
    open_counts = dict.fromkeys(types, 0)
    seeds = range(30)
    for seed in seeds:
        world.reset(seed)
        for t in types:
            insts = [o for o, s in world.state.objects.items() if s.type == t and s.active]
            enclosed = [world.controller.enclosed(o) for o in insts]
            hidden_seen += sum(enclosed)
            open_counts[t] += not all(enclosed)
    assert hidden_seen > 0
    for t, n in open_counts.items():
        assert n >= 0.6 * len(seeds), (t, n)
    for t in ("Knife", "Apple", "Mug", "Potato", "Fork", "Spoon"):
        assert open_counts[t] >= len(seeds) - 1, t


def test_snapshot_restore_is_exact(world: KitchenWorld) -> None:
    world.reset(2)
    world.execute(sg("Pickup", "Apple"))
    world.execute(sg("Open", "Fridge"))
    snap = world.snapshot()
    obs = world.observe()
    states = world.object_states()
    world.execute(sg("Put", "Apple", "Fridge"))
    world.execute(sg("Close", "Fridge"))
    world.execute(sg("ToggleOn", "DeskLamp"))
    assert world.observe().rgb.tobytes() != obs.rgb.tobytes()
    world.restore(snap)
    again = world.observe()
    assert again.rgb.tobytes() == obs.rgb.tobytes()
    assert again.detections == obs.detections
    assert world.object_states() == states
    assert world.state.held is not None
    out = world.execute(sg("Put", "Apple", "Fridge"))
    assert out.success
    world.restore(snap)
    assert world.observe().rgb.tobytes() == obs.rgb.tobytes()


def test_restore_rejects_foreign_snapshots(world: KitchenWorld) -> None:
    with pytest.raises(ConfigError):
        world.restore("not a snapshot")


def test_two_worlds_live_in_one_process(world: KitchenWorld) -> None:
    world.reset(0)
    other = load_world("kitchen-v1", seed=0, width=160, height=120)
    try:
        assert other.observe().rgb.shape == (120, 160, 3)
        other.execute(sg("Pickup", "Apple"))
        assert world.state.held is None and other.state.held is not None
        assert placements(world) == placements(world)
    finally:
        other.close()


def test_steps_count_and_touched_objects(world: KitchenWorld) -> None:
    world.reset(0)
    assert world.object_states(touched_only=True) == []
    out = world.execute(sg("Pickup", "Apple"))
    world.execute(sg("Dance", "Apple"))
    assert world.state.step == 2 and world.observe().step == 2
    touched = world.object_states(touched_only=True)
    assert [s.id for s in touched] == [out.instance]
    assert touched[0].held is True and touched[0].parent is None
    every = {s.id: s for s in world.object_states()}
    assert every["Fridge_1"].open is False and every["Fridge_1"].on is None
    assert every["Faucet_1"].on is False
    assert "Apple_1_Slice_1" not in every


def test_motion_frames_at_about_30_hz(world: KitchenWorld) -> None:
    world.reset(4)
    frames: list[MotionFrame] = []
    out = world.execute(sg("Open", "Fridge"), on_motion=frames.append)
    assert out.success and len(frames) > 10
    ts = [f.t for f in frames]
    assert ts == sorted(ts)
    gaps = np.diff(ts)
    assert np.median(gaps) == pytest.approx(1 / 30, abs=0.012)
    f = frames[-1]
    assert f.target == "Fridge_1"
    assert "agent" in f.bodies and "Apple_1" in f.bodies
    assert f.joints["Fridge_1"]["door_hinge"] == pytest.approx(
        world.scene.furniture["Fridge_1"].open_position
    )
    moving = [fr.joints["Fridge_1"]["door_hinge"] for fr in frames]
    assert moving == sorted(moving) and moving[0] == pytest.approx(0.0, abs=1e-6)
    assert len({round(m, 3) for m in moving if 0.01 < m < moving[-1] - 0.01}) >= 3


def test_navigation_never_ends_inside_furniture(world: KitchenWorld) -> None:
    world.reset(5)
    plan = [
        ("Pickup", "Apple"),
        ("Open", "Fridge"),
        ("Close", "Fridge"),
        ("Open", "Drawer"),
        ("Put", "Apple", "DiningTable"),
        ("ToggleOn", "DeskLamp"),
        ("Pickup", "Book"),
        ("Put", "Book", "Shelf"),
        ("Open", "Cabinet"),
        ("ToggleOn", "Faucet"),
        ("Pickup", "Pan"),
    ]
    free, _ = world.grid.free()
    c = world.scene.client
    for step in plan:
        world.execute(sg(*step))
        assert world.scene.agent_collides() is None, step
        for fur in world.scene.furniture.values():
            for cp in c.getClosestPoints(world.scene.agent_body, fur.body, 0.0):
                assert cp[8] > -0.005, (step, fur.id, cp[8])
        x, y, _ = world.state.agent
        assert 0.2 < x < 5.8 and 0.2 < y < 4.8


def test_meshes_mirror_the_scene(world: KitchenWorld) -> None:
    world.reset(0)
    parts = world.meshes()
    ids = {p.instance for p in parts}
    assert set(world.scene.furniture) <= ids and set(world.scene.objects) <= ids and "agent" in ids
    for p in parts:
        assert isinstance(p.mesh, trimesh.Trimesh) and len(p.mesh.faces) > 0
        assert len(p.rgba) == 4 and len(p.position) == 3 and len(p.orientation) == 4
    piece = next(p for p in parts if p.instance == "Apple_1_Slice_1")
    assert piece.visible is False and piece.type == "AppleSliced"
    doors = {(j.instance, j.name) for j in world.articulations()}
    assert ("Fridge_1", "door_hinge") in doors and ("Drawer_1", "drawer_slide") in doors
    world.execute(sg("Open", "Fridge"))
    door = next(p for p in world.meshes() if p.instance == "Fridge_1" and p.link == "door")
    before = next(p for p in parts if p.instance == "Fridge_1" and p.link == "door")
    assert door.orientation != before.orientation


def test_every_seed_lays_out_a_crowded_room_and_always_the_same_way() -> None:
    """The living room's pillows go onto its seats in a random order, which now and then leaves
    no seat for the last one: that layout is drawn again, so every seed resets (here 200 of them,
    3.5% of which crowded the seats on their first draw), and a seed always gives the same room."""
    living = load_world("livingroom-v1")
    try:
        assert isinstance(living, KitchenWorld)
        for seed in range(200):
            living.reset(seed)
        for seed in (75, 97):  # crowded on the first draw
            living._resets.clear()
            living.reset(seed)
            first = placements(living)
            living._resets.clear()
            living.reset(seed)
            assert placements(living) == first
            assert all(
                living.state.objects[o].active for o in living.scene.objects if "Pillow" in o
            )
    finally:
        living.close()
