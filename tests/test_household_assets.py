"""Object models: every pickupable type has one, and each one is a body a scene can use.

Every model builds at a plausible size; the models of the living rooms, bedrooms and bathrooms
also stand on a flat bottom, come to rest where they are dropped in a real pybullet client, and
show in the camera's 320x240 frame. A scene with some of them builds, draws each in its colours,
carries their accents along when picked up, and a box takes things in.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from pathlib import Path

import cv2
import numpy as np
import pytest
import yaml

from workbench.core.types import Subgoal
from workbench.sim import load_scene_file, meshes, scenes_dir
from workbench.sim._pybullet import p
from workbench.sim.bullet_scene import new_client, quat_yaw, yaw_of
from workbench.sim.household import assets, assets_bath, assets_home, rules
from workbench.sim.household.asset_types import ObjectAsset
from workbench.sim.household.camera import FAR, FOV_DEG, NEAR
from workbench.sim.household.scene import OBJECT_DYNAMICS, object_body
from workbench.sim.household.world import KitchenWorld

ALL_TYPES = sorted(assets.OBJECT_BUILDERS)
HOME_TYPES = sorted({**assets_home.HOME_BUILDERS, **assets_bath.BATH_BUILDERS})
"""The types of living rooms, bedrooms and bathrooms."""


def test_every_pickupable_type_has_a_model() -> None:
    wholes = {t for t in rules.PICKUPABLE if not rules.is_sliced_piece(t)}
    assert wholes - set(assets.OBJECT_BUILDERS) == assets.NO_MODEL
    assert set(assets.OBJECT_BUILDERS) <= wholes


def test_each_type_is_built_by_one_module() -> None:
    home, bath = assets_home.HOME_BUILDERS, assets_bath.BATH_BUILDERS
    assert not set(home) & set(bath)
    for t, build in {**home, **bath}.items():
        assert assets.OBJECT_BUILDERS[t] is build


@pytest.mark.parametrize("type_", ALL_TYPES)
def test_a_model_builds_at_a_plausible_size(type_: str) -> None:
    a = assets.build_object_asset(type_)
    assert a.type == type_ and a.mass > 0 and len(a.mesh.faces) > 0
    assert 0.02 <= 2 * a.half_extents.max() <= 1.2
    assert np.allclose(a.shape.bounds.mean(axis=0), 0.0, atol=1e-6)
    for mesh, rgba in a.accents:
        assert len(mesh.faces) > 0 and len(rgba) == 4
    assert len({rgba for _, rgba in a.accents}) == len(a.accents)
    if a.container is not None:
        assert abs(a.container.center[0]) < a.half_extents[0]
        assert -a.half_extents[2] <= a.container.center[2] < a.half_extents[2]


@pytest.mark.parametrize("type_", HOME_TYPES)
def test_a_home_model_stands_on_a_flat_bottom(type_: str) -> None:
    """The hull's lowest vertices span a footprint with the centre of mass well inside, and the
    model is cheap to draw (it is drawn on the CPU every frame)."""
    a = assets.build_object_asset(type_)
    v = np.asarray(a.shape.vertices)
    low = v[v[:, 2] < v[:, 2].min() + 0.001][:, :2]
    hull = cv2.convexHull(np.asarray(low * 1e4, dtype=np.float32))
    inside_m = cv2.pointPolygonTest(hull, (0.0, 0.0), True) / 1e4
    assert inside_m >= 0.0015, f"centre of mass {inside_m * 1000:.1f} mm inside the footprint"
    assert len(a.shape.faces) <= 800


@pytest.fixture(scope="module")
def floor_client() -> Iterator:
    c = new_client()
    half = [2.0, 2.0, 0.05]
    c.createMultiBody(
        0.0,
        c.createCollisionShape(p.GEOM_BOX, halfExtents=half),
        c.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=[0.8, 0.76, 0.7, 1]),
        basePosition=[0, 0, -0.05],
    )
    yield c
    c.disconnect()


def _body(c, a: ObjectAsset, position) -> int:
    """The object's body as the scene builds it."""

    def visual(mesh, rgba) -> int:
        v, idx, nrm = meshes.render_arrays(mesh, a.smooth)
        return c.createVisualShape(
            p.GEOM_MESH, vertices=v, indices=idx, normals=nrm, rgbaColor=rgba
        )

    col = c.createCollisionShape(p.GEOM_MESH, vertices=meshes.hull_points(a.shape))
    accents = [visual(m, rgba) for m, rgba in a.accents]
    body = object_body(c, col, visual(a.mesh, a.rgba), accents, position)
    c.changeDynamics(body, -1, **OBJECT_DYNAMICS)
    return body


@pytest.mark.parametrize("type_", HOME_TYPES)
@pytest.mark.parametrize(("drop", "yaw"), [(0.01, 0.4), (0.01, 1.3), (0.04, 2.2)])
def test_a_dropped_home_model_comes_to_rest_where_it_fell(
    floor_client, type_: str, drop: float, yaw: float
) -> None:
    """Dropped from a little above its rest height, a model is still within 1 s, upright, close
    to where it fell."""
    c = floor_client
    a = assets.build_object_asset(type_)
    start = np.array([0.0, 0.0, a.rest_height + drop])
    body = _body(c, a, start.tolist())
    try:
        c.resetBasePositionAndOrientation(body, start.tolist(), quat_yaw(yaw))
        c.changeDynamics(body, -1, mass=a.mass)
        for _ in range(240):
            c.stepSimulation()
        pos, quat = c.getBasePositionAndOrientation(body)
        lin, ang = c.getBaseVelocity(body)
        up = np.asarray(c.getMatrixFromQuaternion(quat)).reshape(3, 3)[:, 2]
        tilt = math.degrees(math.acos(min(1.0, float(up[2]))))
        assert np.linalg.norm(lin) < 0.01 and np.linalg.norm(ang) < 0.05, (lin, ang)
        assert np.linalg.norm(np.asarray(pos[:2]) - start[:2]) < 0.01
        assert tilt < 2.0 and abs(pos[2] - a.rest_height) < 0.003, (tilt, pos)
        assert abs(math.remainder(yaw_of(quat) - yaw, 2 * math.pi)) < math.radians(3)
    finally:
        c.removeBody(body)


@pytest.mark.parametrize("type_", HOME_TYPES)
def test_the_camera_sees_a_home_model(floor_client, type_: str) -> None:
    """From 1 m away, a model covers a few dozen pixels of a 320x240 frame.

    Seen from its side or half-way round: long things are set down along a counter's long side,
    which the agent faces when it looks at them.
    """
    c = floor_client
    a = assets.build_object_asset(type_)
    target = np.array([0.0, 0.0, a.rest_height])
    body = _body(c, a, target.tolist())
    w, h = 320, 240
    proj = c.computeProjectionMatrixFOV(FOV_DEG, w / h, NEAR, FAR)
    try:
        for az in (0.5 * math.pi, 0.25 * math.pi, 0.75 * math.pi):
            el = math.radians(35)
            eye = target + np.array(
                [math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)]
            )
            view = c.computeViewMatrix(eye.tolist(), target.tolist(), [0, 0, 1])
            seg = c.getCameraImage(w, h, view, proj, renderer=p.ER_TINY_RENDERER, shadow=0)[4]
            pixels = int(np.count_nonzero(np.asarray(seg).reshape(h, w) == body))
            assert pixels >= 36, (az, pixels)
    finally:
        c.removeBody(body)


# ----------------------------------------------------------------------------- in a scene

EXTRA = [
    {"type": "RemoteControl", "id": "RemoteControl_1", "candidates": ["SideTable_1"]},
    {"type": "Box", "id": "Box_1", "candidates": ["DiningTable_1"]},
    {"type": "KeyChain", "id": "KeyChain_1", "candidates": ["DiningTable_1"]},
    {"type": "Vase", "id": "Vase_1", "candidates": ["Shelf_1"]},
]


@pytest.fixture(scope="module")
def home_world(tmp_path_factory) -> Iterator[KitchenWorld]:
    data = yaml.safe_load((scenes_dir() / "kitchen-v1.yaml").read_text(encoding="utf-8"))
    data["id"] = "kitchen-with-home-things"
    data["objects"] = EXTRA + data["objects"]
    path: Path = tmp_path_factory.mktemp("scene") / "kitchen-with-home-things.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    world = KitchenWorld(load_scene_file(path))
    world.reset(0)
    yield world
    world.close()


def sg(action: str, obj: str, rec: str | None = None) -> Subgoal:
    return Subgoal(action=action, object=obj, receptacle=rec)


def test_a_scene_draws_each_model_in_its_colours(home_world: KitchenWorld) -> None:
    parts = [m for m in home_world.meshes() if m.instance == "RemoteControl_1"]
    asset = assets.build_object_asset("RemoteControl")
    assert len(parts) == 1 + len(asset.accents)
    assert {m.rgba for m in parts[1:]} == {rgba for _, rgba in asset.accents}
    info = home_world.scene.objects["RemoteControl_1"]
    assert home_world.scene.client.getNumJoints(info.body) == len(asset.accents)
    assert np.allclose(2 * info.half, 2 * asset.half_extents)


def test_accents_move_with_their_object(home_world: KitchenWorld) -> None:
    world = home_world
    assert world.execute(sg("Pickup", "RemoteControl")).success
    c, body = world.scene.client, world.scene.objects["RemoteControl_1"].body
    pos, quat = c.getBasePositionAndOrientation(body)
    for link in range(c.getNumJoints(body)):
        lpos, lquat = c.getLinkState(body, link, computeForwardKinematics=True)[4:6]
        assert np.allclose(lpos, pos, atol=1e-6) and np.allclose(lquat, quat, atol=1e-6)


def test_a_box_takes_things_in(home_world: KitchenWorld) -> None:
    world = home_world
    world.reset(1)
    assert world.execute(sg("Pickup", "KeyChain")).success
    assert world.execute(sg("Put", "KeyChain", "Box")).success
    key = world.state.objects["KeyChain_1"]
    assert key.parent == "Box_1"
    lo, hi = world.scene.aabb(world.scene.objects["Box_1"].body)
    kpos, _ = world.scene.pose("KeyChain_1")
    assert lo[0] < kpos[0] < hi[0] and lo[1] < kpos[1] < hi[1] and kpos[2] < hi[2]
