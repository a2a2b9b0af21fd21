"""Camera and detections: derived only from the visible pixels of the egocentric frame."""

from __future__ import annotations

import numpy as np
import pytest
from sim_support import sg

from workbench.sim import load_world
from workbench.sim.household.world import KitchenWorld


@pytest.fixture(scope="module")
def world() -> KitchenWorld:
    w = load_world("kitchen-v1", seed=0)
    yield w
    w.close()


def by_instance(obs) -> dict:
    return {d.instance: d for d in obs.detections}


def test_detections_match_the_segmentation_buffer(world: KitchenWorld) -> None:
    world.reset(1)
    obs = world.observe()
    _, seg = world.camera.render(world.state)
    assert obs.detections
    for d in obs.detections:
        px = world.camera.pixels_of(seg, d.instance)
        assert px == d.pixels >= world.camera.min_pixels
        x0, y0, x1, y1 = d.bbox
        assert 0 <= x0 < x1 <= world.width and 0 <= y0 < y1 <= world.height
    seen = {d.instance for d in obs.detections}
    for iid in world.scene.instance_ids:
        if iid not in seen:
            assert world.camera.pixels_of(seg, iid) < world.camera.min_pixels


def test_apple_in_the_closed_fridge_is_not_detected_until_opened(world: KitchenWorld) -> None:
    world.reset(0)
    world.place_object("Apple_1", "Fridge_1")
    world.place_object("Apple_2", "Fridge_1")
    out = world.execute(sg("Pickup", "Apple"))
    assert not out.success
    obs = world.observe()
    assert "Apple" not in obs.visible_types
    assert by_instance(obs)["Fridge_1"].attributes == {"open": False}
    assert world.execute(sg("Open", "Fridge")).success
    assert "Apple" in world.observe().visible_types
    out = world.execute(sg("Pickup", "Apple"))
    assert out.success
    obs = world.observe()
    assert by_instance(obs)[out.instance].attributes["held"] is True
    assert by_instance(obs)["Fridge_1"].attributes == {"open": True}


def test_nothing_outside_the_frame_is_detected(world: KitchenWorld) -> None:
    world.reset(0)
    world.execute(sg("ToggleOn", "DeskLamp"))
    seen = world.observe().visible_types
    assert "DeskLamp" in seen and "Fridge" not in seen and "Faucet" not in seen


def test_lamp_looks_different_when_on(world: KitchenWorld) -> None:
    world.reset(0)
    world.execute(sg("Pickup", "Book"))
    before = world.observe()
    world.execute(sg("ToggleOn", "DeskLamp"))
    after = world.observe()
    lamp = by_instance(after)["DeskLamp_1"]
    assert lamp.attributes == {"on": True}
    _, seg = world.camera.render(world.state)
    idx = world.scene.instance_ids.index("DeskLamp_1")
    mask = world.camera.instance_map(seg) == idx
    assert after.rgb[mask].mean(axis=0)[2] < after.rgb[mask].mean(axis=0)[0] - 40
    assert before.rgb.tobytes() != after.rgb.tobytes()
    world.execute(sg("ToggleOff", "DeskLamp"))
    assert by_instance(world.observe())["DeskLamp_1"].attributes == {"on": False}


def test_microwave_indicator_and_faucet_stream_show_on(world: KitchenWorld) -> None:
    world.reset(0)
    world.execute(sg("ToggleOn", "Microwave"))
    on = world.observe().rgb
    world.execute(sg("ToggleOff", "Microwave"))
    off = world.observe().rgb
    assert np.count_nonzero((on != off).any(axis=2)) > 5
    world.execute(sg("ToggleOn", "Faucet"))
    faucet_on = by_instance(world.observe())["Faucet_1"].pixels
    world.execute(sg("ToggleOff", "Faucet"))
    assert by_instance(world.observe())["Faucet_1"].pixels < faucet_on


def test_held_object_is_in_view(world: KitchenWorld) -> None:
    world.reset(2)
    for typ in ("Apple", "Pan", "Knife"):
        out = world.execute(sg("Pickup", typ))
        if not out.success:
            continue
        d = by_instance(world.observe()).get(out.instance)
        assert d is not None and d.attributes["held"] is True, typ
        world.execute(sg("Put", typ, "DiningTable"))


def test_a_wide_held_object_leaves_the_receptacle_in_view(world: KitchenWorld) -> None:
    """A pan carried to the sink does not hide the sponge lying in the basin."""
    world.reset(3007)  # the sponge lies at the front of the basin, where the pan is carried
    assert world.execute(sg("Pickup", "Pan")).success
    out = world.execute(sg("Put", "Pan", "SinkBasin"))
    assert not out.success, "the sponge leaves no room for the pan"
    seen = by_instance(world.observe())
    assert seen["Pan_1"].attributes["held"] is True
    assert "DishSponge_1" in seen, "the sponge in the basin is visible"


def test_a_box_is_seen_open_or_closed() -> None:
    """A box's flaps (a laptop's lid) are a state of the object, and plain to see."""
    w = load_world("livingroom-v1", seed=0)
    try:
        box = w.controller.execute(sg("Pickup", "Box"))
        assert box.success, box.message
        seen = by_instance(w.observe())[box.instance]
        assert seen.attributes["open"] is True
        assert w.controller.execute(sg("Close", "Box")).success
        assert by_instance(w.observe())[box.instance].attributes["open"] is False
    finally:
        w.close()
