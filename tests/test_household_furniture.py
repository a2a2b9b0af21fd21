"""Living room, bedroom and bathroom furniture: every model builds, loads as URDF, keeps its
regions on itself at heights the agent reaches, and a room holding one of each takes objects."""

from __future__ import annotations

import typing
from pathlib import Path

import numpy as np
import pytest
import yaml
from sim_support import sg

from workbench.sim import articulated, load_scene_file
from workbench.sim.bullet_scene import new_client
from workbench.sim.household import assets, furniture, furniture_home, rules
from workbench.sim.household.schema import DEFAULT_MODELS, FurnitureModel, FurnitureSpec
from workbench.sim.household.world import KitchenWorld

EXAMPLES: dict[str, tuple[str, tuple[float, float, float]]] = {
    "sofa": ("Sofa", (2.0, 0.9, 0.85)),
    "armchair": ("ArmChair", (0.85, 0.85, 0.85)),
    "ottoman": ("Ottoman", (0.7, 0.55, 0.42)),
    "bed": ("Bed", (1.6, 2.1, 1.1)),
    "dresser": ("Dresser", (1.1, 0.5, 0.85)),
    "tv_stand": ("TVStand", (1.4, 0.45, 0.5)),
    "television": ("Television", (1.0, 0.22, 0.65)),
    "toilet": ("Toilet", (0.4, 0.7, 0.78)),
    "bathtub": ("Bathtub", (1.7, 0.75, 0.56)),
    "cart": ("Cart", (0.6, 0.42, 0.9)),
    "towel_holder": ("HandTowelHolder", (0.35, 0.09, 0.08)),
    "paper_hanger": ("ToiletPaperHanger", (0.16, 0.11, 0.09)),
}
"""A type and a real-world size ``(width, depth, height)`` for each home model."""

NOMINAL: dict[str, tuple[float, float, float]] = {
    "HandTowel": (0.3, 0.04, 0.45),
    "Towel": (0.5, 0.05, 0.6),
    "ToiletPaper": (0.11, 0.11, 0.1),
    "ToiletPaperRoll": (0.11, 0.11, 0.1),
    "TissueBox": (0.24, 0.12, 0.1),
}
"""Sizes of accepted types that have no object model yet, to check a region's room for them."""


def _spec(model: str) -> FurnitureSpec:
    typ, size = EXAMPLES[model]
    return FurnitureSpec(type=typ, model=model, position=(0.0, 0.0, 0.0), size=size)


def test_examples_cover_every_home_model() -> None:
    assert set(EXAMPLES) == set(furniture_home.HOME_BUILDERS)
    assert set(typing.get_args(FurnitureModel)) == set(furniture.MODEL_BUILDERS)
    for model, (typ, _) in EXAMPLES.items():
        assert DEFAULT_MODELS[typ] == model


@pytest.mark.parametrize("model", sorted(furniture_home.HOME_BUILDERS))
def test_model_loads_in_pybullet(model: str, tmp_path: Path) -> None:
    built = furniture.build_furniture_model(_spec(model))
    path = tmp_path / f"{model}.urdf"
    path.write_text(articulated.urdf_text(built, model), encoding="utf-8")
    c = new_client()
    try:
        body = c.loadURDF(str(path), [0, 0, 0], [0, 0, 0, 1], useFixedBase=True)
        assert body >= 0
        assert c.getNumJoints(body) == len(built.joints)
        lo, hi = c.getAABB(body, -1)
        w, d, h = EXAMPLES[model][1]
        assert hi[2] > 0.5 * h and lo[2] >= -0.01
        assert hi[0] - lo[0] <= d + 0.05 and hi[1] - lo[1] <= w + 0.05
    finally:
        c.disconnect()


@pytest.mark.parametrize("model", sorted(furniture_home.HOME_BUILDERS))
def test_regions_lie_on_the_piece(model: str) -> None:
    spec = _spec(model)
    built = furniture.build_furniture_model(spec)
    w, d, h = spec.size
    receptacle = rules.is_receptacle(spec.type)
    assert bool(built.regions) == receptacle
    for r in built.regions:
        x, y, z = r.center
        assert abs(x) + r.size[0] / 2 <= d / 2 + 1e-6, r
        assert abs(y) + r.size[1] / 2 <= w / 2 + 1e-6, r
        assert 0 < z <= h + 1e-6, r
        assert r.link == "base" and not r.inside


@pytest.mark.parametrize("model", sorted(furniture_home.HOME_BUILDERS))
def test_regions_are_large_enough_for_what_they_accept(model: str) -> None:
    spec = _spec(model)
    accepted = rules.RECEPTACLE_ACCEPTS.get(spec.type, frozenset())
    sizes = {}
    for t in accepted:
        if t in assets.OBJECT_BUILDERS:
            half = assets.build_object_asset(t).half_extents
            sizes[t] = tuple(2 * half)
        elif t in NOMINAL:
            sizes[t] = NOMINAL[t]
    regions = furniture.build_furniture_model(spec).regions
    for t, (sx, sy, sz) in sizes.items():
        fits = [
            r
            for r in regions
            if (r.clearance is None or sz <= r.clearance)
            and (
                r.overhang
                or (sx <= r.size[0] and sy <= r.size[1])
                or (sy <= r.size[0] and sx <= r.size[1])
            )
        ]
        assert fits, f"{spec.type} has no region for a {t} of {sx:.2f} x {sy:.2f} x {sz:.2f}"


def test_bathtub_opening_is_inside_the_rim() -> None:
    w, d, _ = EXAMPLES["bathtub"][1]
    off, ow, od = furniture_home.bathtub_opening((w, d, 0.56))
    assert 0 < ow < w and 0 < od < d and abs(off) + od / 2 < d / 2


def room_data() -> dict:
    """A room with one of each home piece: a bedroom and a living area along the north wall and
    in the east half, a bathroom corner along the south wall."""
    tub = (1.05, 0.39, 0.0)
    tub_size = EXAMPLES["bathtub"][1]
    off, ow, od = furniture_home.bathtub_opening(tub_size)
    depth = 0.42

    def piece(typ: str, pos, facing: float, size, color, **extra) -> dict:
        return {
            "type": typ,
            "position": list(pos),
            "facing_deg": facing,
            "size": list(size),
            "color": list(color),
            **extra,
        }

    white = (0.95, 0.95, 0.94)
    chrome = (0.75, 0.76, 0.8)
    return {
        "id": "home-test-v1",
        "description": "One of each living room, bedroom and bathroom piece.",
        "rules": ["You can hold only one object at a time."],
        "room": {"width": 7.0, "depth": 6.0},
        "randomisation": {"agent_start": {"x": [2.6, 3.8], "y": [2.0, 2.6]}},
        "furniture": [
            piece("Bed", (1.3, 4.95, 0), -90, EXAMPLES["bed"][1], (0.3, 0.42, 0.62)),
            piece("Dresser", (3.3, 5.74, 0), -90, EXAMPLES["dresser"][1], (0.62, 0.46, 0.3)),
            piece("TVStand", (5.3, 5.76, 0), -90, EXAMPLES["tv_stand"][1], (0.3, 0.22, 0.16)),
            piece(
                "Television", (5.3, 5.86, 0.5), -90, EXAMPLES["television"][1], (0.05, 0.05, 0.06)
            ),
            piece("Ottoman", (5.3, 4.6, 0), 90, EXAMPLES["ottoman"][1], (0.55, 0.33, 0.22)),
            piece("Sofa", (5.3, 3.2, 0), 90, EXAMPLES["sofa"][1], (0.35, 0.4, 0.5)),
            piece("ArmChair", (6.5, 1.8, 0), 180, EXAMPLES["armchair"][1], (0.58, 0.28, 0.22)),
            piece("Bathtub", tub, 90, tub_size, white),
            piece(
                "BathtubBasin",
                (tub[0], tub[1] + off, tub_size[2] - depth),
                90,
                (ow, od, depth),
                white,
            ),
            piece("Toilet", (2.45, 0.36, 0), 90, EXAMPLES["toilet"][1], white),
            piece("ToiletPaperHanger", (2.9, 0.055, 0.7), 90, EXAMPLES["paper_hanger"][1], chrome),
            piece("HandTowelHolder", (3.7, 0.045, 0.95), 90, EXAMPLES["towel_holder"][1], chrome),
            piece("TowelHolder", (0.05, 1.8, 1.1), 0, (0.6, 0.1, 0.08), chrome),
            piece("Cart", (4.5, 0.25, 0), 90, EXAMPLES["cart"][1], (0.9, 0.9, 0.9)),
        ],
        "objects": [
            {"type": "Book", "candidates": ["Dresser"]},
            {"type": "CellPhone", "candidates": ["Bed"]},
            {"type": "DishSponge", "candidates": ["Cart"]},
            {"type": "Mug", "candidates": ["Cart"]},
            {"type": "TissueBox", "candidates": ["TVStand"]},
            {"type": "HandTowel", "candidates": ["HandTowelHolder"]},
            {"type": "Towel", "candidates": ["TowelHolder"]},
            {"type": "ToiletPaper", "candidates": ["ToiletPaperHanger"]},
        ],
    }


@pytest.fixture(scope="module")
def world(tmp_path_factory: pytest.TempPathFactory) -> KitchenWorld:
    path = tmp_path_factory.mktemp("scenes") / "home-test-v1.yaml"
    path.write_text(yaml.safe_dump(room_data(), sort_keys=False), encoding="utf-8")
    w = KitchenWorld(load_scene_file(path))
    w.reset(0)
    yield w
    w.close()


def test_the_room_has_one_of_each_home_type(world: KitchenWorld) -> None:
    types = [f.type for f in world.spec.furniture]
    assert len(types) == len(set(types))
    home = {t for t, m in DEFAULT_MODELS.items() if m in furniture_home.HOME_BUILDERS}
    assert home <= set(types)
    assert {f.model for f in world.spec.furniture} >= set(furniture_home.HOME_BUILDERS)


def test_every_region_is_at_a_height_the_agent_reaches(world: KitchenWorld) -> None:
    sc = world.scene
    for fid, fur in sc.furniture.items():
        for reg in fur.regions:
            z = float(sc.region_frame(reg)[0][2])
            assert 0.05 <= z <= world.spec.agent.camera_height, (fid, reg.name, z)


def _receptacles(world: KitchenWorld) -> list[tuple[str, str | None]]:
    out = []
    objects = sorted(o.id for o in world.spec.objects)
    for f in world.spec.furniture:
        if not rules.is_receptacle(f.type):
            continue
        oid = next((o for o in objects if rules.accepts(f.type, world.state.objects[o].type)), None)
        out.append((f.id, oid))
    return out


def test_every_receptacle_takes_an_object_it_accepts(world: KitchenWorld) -> None:
    sc = world.scene
    without = set()
    for fid, oid in _receptacles(world):
        if oid is None:
            without.add(sc.furniture[fid].type)
            continue
        if world.state.objects[oid].parent != fid:  # a one-item holder may hold it from the start
            world.place_object(oid, fid)
        o = world.state.objects[oid]
        assert o.parent == fid, (oid, fid)
        reg = next(r for r in sc.furniture[fid].regions if r.name == o.region)
        origin, _ = sc.region_frame(reg)
        pos = world.controller.object_point(oid)
        assert abs(pos[2] - sc.objects[oid].rest - origin[2]) < 0.03, (oid, fid, pos, origin)
        assert 0.05 <= origin[2] <= world.spec.agent.camera_height
    assert without == set()


def test_the_television_blocks_only_part_of_the_stand(world: KitchenWorld) -> None:
    stand = world.scene.furniture["TVStand_1"]
    (top,) = stand.regions
    assert top.blockers
    hx, hy = 0.06, 0.12
    free = [
        (x, y)
        for x in np.arange(-top.size[0] / 2 + hx, top.size[0] / 2 - hx, 0.02)
        for y in np.arange(-top.size[1] / 2 + hy, top.size[1] / 2 - hy, 0.02)
        if not any(
            x - hx < b[2] and x + hx > b[0] and y - hy < b[3] and y + hy > b[1]
            for b in top.blockers
        )
    ]
    assert free, "no room for a tissue box beside the television"


def test_the_agent_puts_an_accepted_object_on_every_receptacle(world: KitchenWorld) -> None:
    world.reset(1)
    done = set()
    for fid, oid in _receptacles(world):
        if oid is None:
            continue
        typ, rtype = world.state.objects[oid].type, world.scene.furniture[fid].type
        out = world.execute(sg("Pickup", typ))
        assert out.success, out
        out = world.execute(sg("Put", typ, rtype))
        assert out.success and out.instance == fid, out
        assert world.state.objects[oid].parent == fid
        done.add(rtype)
    assert done == {f.type for f in world.spec.furniture if rules.is_receptacle(f.type)}
