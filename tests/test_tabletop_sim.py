"""The UR5e tabletop world: the generated robot, IK, grasps, each action, lids, drawer, seeds."""

from __future__ import annotations

import math

import numpy as np
import pytest

from workbench.core.types import TABLETOP_ACTIONS, Subgoal
from workbench.core.types import FailureReason as R
from workbench.sim import FAILURES, load_world
from workbench.sim.tabletop.robot import ARM_JOINTS, FINGER_JOINTS, HOME, cache_root, ur5e_urdf
from workbench.sim.tabletop.world import TabletopWorld

SCENE = "tabletop-ur5e-v1"


def sg(action: str, obj: str, receptacle: str | None = None) -> Subgoal:
    return Subgoal(action=action, object=obj, receptacle=receptacle)


@pytest.fixture(scope="module")
def world() -> TabletopWorld:
    w = load_world(SCENE, seed=0)
    yield w
    w.close()


def opened(w: TabletopWorld, pid: str) -> bool:
    return w.state.furniture[pid].open


def ensure(w: TabletopWorld, pid: str, want_open: bool) -> None:
    if opened(w, pid) != want_open:
        out = w.execute(sg("Open" if want_open else "Close", pid.split("_")[0]))
        assert out.success, out


def test_scene_and_vocabulary(world: TabletopWorld) -> None:
    v = world.vocabulary()
    assert v.actions == list(TABLETOP_ACTIONS)
    expected = {f"{c}{k}" for c in ("Red", "Blue", "Green", "Yellow") for k in ("Block", "Cup")} | {
        "RedBox",
        "BlueBox",
        "GreenBox",
        "Drawer",
        "Plate",
        "Ball",
    }
    assert expected <= set(v.object_types) and "Table" in v.object_types
    assert len(world.scene.objects) + len(world.scene.pieces) == 14
    assert set(v.openable_types) == {"RedBox", "BlueBox", "GreenBox", "Drawer"}
    assert "colour order" in v.rules and "Push" in v.rules
    assert {"grasp_slip", "object_moved", "lid_closed", "controller_glitch"} <= set(
        world.failure_kinds()
    )
    assert set(world.failure_kinds()) <= set(FAILURES.keys())


def test_urdf_is_generated_into_the_cache() -> None:
    files = ur5e_urdf()
    assert files.urdf.is_file() and cache_root() in files.urdf.parents
    text = files.urdf.read_text()
    for name in (*ARM_JOINTS, *FINGER_JOINTS, "tcp_joint", "wrist_camera_joint"):
        assert f'name="{name}"' in text
    assert "meshes/upperarm_3.obj" in text


def test_ik_reaches_the_workspace_accurately(world: TabletopWorld) -> None:
    arm = world.scene.arm
    base = arm.base_pos
    z0 = world.scene.table_z
    errors = []
    for r in (0.35, 0.5, 0.65):
        for a in np.radians([-75, -40, 0, 40, 75]):
            for dz in (0.03, 0.2):
                target = base + np.array([r * math.sin(a), r * math.cos(a), 0.0])
                target[2] = z0 + dz
                q, err = arm.ik(target, 0.3, HOME)
                pos, quat = arm.fk(q)
                errors.append(float(np.linalg.norm(pos - target)))
                down = np.asarray(world.scene.client.getMatrixFromQuaternion(quat)).reshape(3, 3)
                assert down[2, 2] < -0.999
    assert max(errors) < 1e-3, max(errors)
    _, err = arm.ik(base + np.array([0.0, 1.4, 0.0]), 0.0, HOME)
    assert err > 0.1


def test_seeded_reset_is_deterministic(world: TabletopWorld) -> None:
    def look(seed: int):
        world.reset(seed)
        poses = {o: world.scene.pose(o)[0].round(5).tolist() for o in world.scene.objects}
        opens = {p: f.open for p, f in world.state.furniture.items()}
        return poses, opens, world.observe().rgb.tobytes()

    a, b, c = look(11), look(11), look(12)
    assert a == b
    assert a[0] != c[0]


def test_pick_and_place_into_a_box_then_close_it(world: TabletopWorld) -> None:
    world.reset(0)
    ensure(world, "RedBox_1", True)
    frames = []
    assert world.execute(sg("Pickup", "RedBlock"), on_motion=frames.append).success
    assert world.state.held == "RedBlock_1"
    out = world.execute(sg("Put", "RedBlock", "RedBox"), on_motion=frames.append)
    assert out.success, out
    assert world.execute(sg("Close", "RedBox")).success
    states = {s.id: s for s in world.object_states()}
    assert states["RedBlock_1"].parent == "RedBox" and states["RedBox_1"].open is False
    # The frames carry every object's pose and the arm's joint angles by URDF joint name.
    assert len(frames) > 30
    f = frames[-1]
    assert set(f.joints["ur5e"]) == set(ARM_JOINTS + FINGER_JOINTS)
    assert "RedBlock_1" in f.bodies and "lid_hinge" in f.joints["RedBox_1"]
    dts = np.diff([fr.t for fr in frames])
    assert 0.02 < float(np.median(dts)) < 0.05
    # Closed, the block is hidden from the overview camera.
    seen = {d.instance for d in world.observe().detections}
    assert "RedBlock_1" not in seen and "RedBox_1" in seen


def test_grasp_holds_through_a_fast_transfer(world: TabletopWorld) -> None:
    world.reset(1)
    assert world.execute(sg("Pickup", "BlueBlock")).success
    sc, st = world.scene, world.state
    drift = []

    def watch(_frame) -> None:
        if st.held != "BlueBlock_1":
            return
        tpos, tquat = sc.arm.tcp_pose()
        want, _ = sc.client.multiplyTransforms(tpos.tolist(), tquat, st.grasp[0], st.grasp[1])
        drift.append(float(np.linalg.norm(np.asarray(want) - sc.pose("BlueBlock_1")[0])))

    assert world.execute(sg("Put", "BlueBlock", "Plate"), on_motion=watch).success
    assert len(drift) > 20 and max(drift) < 0.002, max(drift)
    assert {s.id: s for s in world.object_states()}["BlueBlock_1"].parent == "Plate"


def test_stacking_cups_and_a_block_in_a_cup(world: TabletopWorld) -> None:
    world.reset(2)
    for step in (
        sg("Pickup", "BlueCup"),
        sg("Put", "BlueCup", "RedCup"),
        sg("Pickup", "Ball"),
        sg("Put", "Ball", "BlueCup"),
    ):
        out = world.execute(step)
        assert out.success, (step, out)
    parents = {s.type: s.parent for s in world.object_states()}
    assert parents["BlueCup"] == "RedCup" and parents["Ball"] == "BlueCup"
    out = world.execute(sg("Pickup", "RedCup"))
    assert out.reason == R.TARGET_OCCUPIED


def test_drawer_opens_holds_and_hides(world: TabletopWorld) -> None:
    world.reset(3)
    ensure(world, "Drawer_1", True)
    assert world.scene.joint_position("Drawer_1") > 0.1
    assert world.execute(sg("Pickup", "GreenBlock")).success
    assert world.execute(sg("Put", "GreenBlock", "Drawer")).success
    assert world.execute(sg("Close", "Drawer")).success
    assert world.scene.joint_position("Drawer_1") < 0.01
    assert "GreenBlock_1" not in {d.instance for d in world.observe().detections}
    assert {s.id: s for s in world.object_states()}["GreenBlock_1"].parent == "Drawer"
    assert world.execute(sg("Open", "Drawer")).success
    dets = {d.instance: d for d in world.observe().detections}
    assert "GreenBlock_1" in dets and dets["Drawer_1"].attributes["open"] is True


def test_push_against_another_object() -> None:
    from workbench.evals.suites import suite_tasks

    task = next(t for t in suite_tasks(SCENE) if t.id == "push-01")
    w = load_world(SCENE, seed=task.seed)
    try:
        out = w.execute(sg("Push", "Ball", "GreenBox"))
        assert out.success, out
        report = w.evaluate(
            task.goal.model_copy(update={"conditions": [{"object": "Ball", "near": "GreenBox"}]})
        )
        assert report.success
        assert w.execute(sg("Push", "RedBox")).reason == R.NOT_PICKUPABLE
    finally:
        w.close()


def test_precondition_failures(world: TabletopWorld) -> None:
    world.reset(4)
    assert world.execute(sg("Put", "RedBlock", "Plate")).reason == R.NOTHING_HELD
    assert world.execute(sg("Pickup", "GreenBox")).reason == R.NOT_PICKUPABLE
    assert world.execute(sg("Slice", "RedBlock")).reason == R.UNKNOWN_ACTION
    assert world.execute(sg("Pickup", "Apple")).reason == R.UNKNOWN_OBJECT
    ensure(world, "BlueBox_1", False)
    assert world.execute(sg("Close", "BlueBox")).reason == R.ALREADY_CLOSED
    assert world.execute(sg("Pickup", "YellowBlock")).success
    assert world.execute(sg("Pickup", "RedBlock")).reason == R.HANDS_FULL
    assert world.execute(sg("Open", "BlueBox")).reason == R.HANDS_FULL
    assert world.execute(sg("Put", "RedBlock", "Plate")).reason == R.WRONG_OBJECT_HELD
    assert world.execute(sg("Put", "YellowBlock", "Ball")).reason == R.NOT_A_RECEPTACLE
    out = world.execute(sg("Put", "YellowBlock", "BlueBox"))
    assert out.reason == R.LID_CLOSED and world.state.held == "YellowBlock_1"


def test_unreachable_and_missed_grasps(world: TabletopWorld, monkeypatch) -> None:
    world.reset(5)
    sc = world.scene
    far = sc.arm.base_pos + np.array([0.0, 0.9, 0.0])
    sc.set_pose("RedCup_1", (far[0], far[1], sc.table_z + 0.036), (0, 0, 0, 1))
    world.execute(sg("Put", "RedCup", "Table"))  # lets the cup settle (fails: nothing held)
    assert world.cameras.visible("RedCup_1")
    out = world.execute(sg("Pickup", "RedCup"))
    assert out.reason == R.UNREACHABLE, out
    ctl = world.controller
    real = ctl.grasp_pose

    def beside(oid):
        pos, yaw = real(oid)
        return pos + np.array([0.0, 0.0, 0.0]) + np.array(
            [0.07 * math.cos(yaw + math.pi / 2), 0.07 * math.sin(yaw + math.pi / 2), 0.0]
        ), yaw

    monkeypatch.setattr(ctl, "grasp_pose", beside)
    assert world.execute(sg("Pickup", "RedBlock")).reason == R.GRASP_MISSED
    assert world.state.held is None


def test_snapshot_restore_is_exact_with_an_object_in_hand(world: TabletopWorld) -> None:
    world.reset(6)
    assert world.execute(sg("Pickup", "GreenCup")).success
    snap = world.snapshot()
    before = world.observe().rgb.tobytes()
    assert world.execute(sg("Put", "GreenCup", "Table")).success
    world.restore(snap)
    assert world.state.held == "GreenCup_1"
    assert world.observe().rgb.tobytes() == before
    assert world.execute(sg("Put", "GreenCup", "Plate")).success


def test_detections_carry_colour_and_open_state(world: TabletopWorld) -> None:
    world.reset(7)
    obs = world.observe()
    by_type = {d.type: d for d in obs.detections}
    for colour in ("red", "blue", "green", "yellow"):
        cap = colour.capitalize()
        assert by_type[f"{cap}Block"].attributes.get(colour) is True
        assert by_type[f"{cap}Cup"].attributes.get(colour) is True
    for box in ("RedBox", "BlueBox", "GreenBox", "Drawer"):
        pid = f"{box}_1"
        assert by_type[box].attributes["open"] is world.state.furniture[pid].open
    wrist = world.observe("wrist")
    assert wrist.camera == "wrist" and wrist.rgb.shape == obs.rgb.shape
    assert wrist.rgb.tobytes() != obs.rgb.tobytes()


def _slip(w):
    w.reset(9)
    w.execute(sg("Pickup", "BlueCup"))
    return sg("Put", "BlueCup", "Table"), R.OBJECT_SLIPPED


def _lid(w):
    ensure(w, "GreenBox_1", True)
    w.execute(sg("Pickup", "GreenBlock"))
    return sg("Put", "GreenBlock", "GreenBox"), R.LID_CLOSED


def _moved(w):
    return sg("Pickup", "YellowBlock"), R.NOT_VISIBLE


def _glitch(w):
    return sg("Pickup", "BlueBlock"), R.CONTROLLER_GLITCH


SCENARIOS = {
    "grasp_slip": _slip,
    "lid_closed": _lid,
    "object_moved": _moved,
    "controller_glitch": _glitch,
}


def test_every_tabletop_kind_has_a_scenario(world: TabletopWorld) -> None:
    assert sorted(SCENARIOS) == sorted(world.failure_kinds())


@pytest.mark.parametrize("kind", sorted(SCENARIOS))
def test_each_failure_kind_fires_once_and_is_recorded(world: TabletopWorld, kind: str) -> None:
    world.reset(8)
    step, reason = SCENARIOS[kind](world)
    world.arm_failure(kind)
    at = world.state.step
    out = world.execute(step)
    assert not out.success and out.reason == reason, out
    assert out.injected is not None and out.injected.kind == kind and out.injected.step == at
    assert world.armed_failures() == []
