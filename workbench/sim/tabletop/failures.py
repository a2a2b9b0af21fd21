"""Failure injection on the tabletop: the registered kinds, done by the real arm and world.

The kinds have the names and meaning they have in every scene kind (:mod:`workbench.sim.failures`);
these are how the tabletop does each one. Arming, firing once, the ``at_step`` rule and seeding
are shared with the household: an injected failure
changes the world at the moment it matters (an object slips from the fingers, a lid shuts, an
object is hidden) and the controller then fails on its own, with the reason the changed world
gives. Only ``controller_glitch`` fails a step that would have succeeded without changing the
world.
"""

from __future__ import annotations

import numpy as np

from workbench.core.types import FailureReason, Subgoal
from workbench.sim.bullet_world import BulletWorld
from workbench.sim.failures import FailureKind
from workbench.sim.tabletop.control import Hooks, TabletopController
from workbench.sim.tabletop.layout import container_spot
from workbench.sim.tabletop.motion import Motion
from workbench.sim.tabletop.scene import quat_yaw


class ControllerGlitch(FailureKind):
    """``controller_glitch``: a step that would succeed fails once (CONTROLLER_GLITCH).

    Applies to any step that would succeed (a silent dry run, rolled back). The arm moves to the
    target, then returns to rest without acting; nothing else changes. Redoing the step works.
    """

    name = "controller_glitch"

    def applies(self, world: BulletWorld, sg: Subgoal) -> bool:
        snap = world.snapshot()
        try:
            return world.controller.execute(sg, None).success
        finally:
            world.restore(snap)

    def hooks(self, world: BulletWorld, rng: np.random.Generator) -> Hooks:
        return _Glitch()


class _Glitch(Hooks):
    def on_arrival(self, ctl: TabletopController, sg: Subgoal, instance: str):
        self.detail = f"the controller glitched while doing {sg} on {instance}"
        return FailureReason.CONTROLLER_GLITCH


class GraspSlip(FailureKind):
    """``grasp_slip``: the held object slips out of the fingers on the way to a Put.

    Applies to a Put while the gripper holds an object of the Put's type. From a seeded point
    between 15 % and 45 % of the transfer on, at the first moment the tool is over open table,
    the assist lets go and the fingers open; the object falls onto the table. The arm notices the
    empty gripper on arrival: OBJECT_SLIPPED. The object can be picked up again where it landed.
    (If the transfer never passes over open table, nothing slips and the kind stays armed.)
    """

    name = "grasp_slip"

    def applies(self, world: BulletWorld, sg: Subgoal) -> bool:
        held = world.state.held
        return sg.action == "Put" and held is not None and world.scene.types[held] == sg.object

    def hooks(self, world: BulletWorld, rng: np.random.Generator) -> Hooks:
        h = _Slip()
        h.slip_fraction = float(rng.uniform(0.15, 0.45))
        return h


class _Slip(Hooks):
    def mid_transfer(self, ctl: TabletopController, mo: Motion, fraction: float) -> None:
        held = ctl.state.held
        if held is None:
            return
        mo.release()
        mo.finger_cmd = 0.0425
        mo.finger_force = 40.0
        self.detail = f"{held} slipped from the gripper {round(100 * fraction)} % of the way"


class LidClosed(FailureKind):
    """``lid_closed``: a box lid (or the drawer) shuts just before a Put into it.

    Applies to a Put into a box or the drawer that is open, while the gripper holds the object.
    As the arm arrives above it, the lid swings shut (the drawer slides in), driven by its joint,
    so the Put fails LID_CLOSED. Opening it again (with the object set down first) recovers.
    """

    name = "lid_closed"

    def applies(self, world: BulletWorld, sg: Subgoal) -> bool:
        st, ctl = world.state, world.controller
        if sg.action != "Put" or not sg.receptacle or st.held is None:
            return False
        if world.scene.types[st.held] != sg.object:
            return False
        return any(
            world.scene.pieces[r].openable and ctl.is_open(r)
            for r in ctl.instances(sg.receptacle)
            if r in world.scene.pieces
        )

    def hooks(self, world: BulletWorld, rng: np.random.Generator) -> Hooks:
        return _Shut()


class _Shut(Hooks):
    def on_arrival(self, ctl: TabletopController, sg: Subgoal, instance: str):
        sc = ctl.scene
        if instance in sc.pieces and sc.pieces[instance].openable and ctl.is_open(instance):
            sc.hold_joint(instance, 0.0, force=60.0)
            mo = Motion(sc, ctl.state, None, instance)
            mo.wait(0.45)
            ctl.state.furniture[instance].open = False
            ctl.state.touched.add(instance)
            what = "lid of " if sc.pieces[instance].type.endswith("Box") else ""
            self.detail = f"the {what}{instance} shut just before the Put"
        return None


class ObjectMoved(FailureKind):
    """``object_moved``: the Pickup target is hidden in a box or the drawer, which is closed.

    Applies to a Pickup of an object on the table when some box or the drawer (other than where
    it is) has room for it. Before the arm moves, the object is put into one of them (seeded
    choice) and that box or drawer is closed; the arm arrives to find it gone: NOT_VISIBLE.
    """

    name = "object_moved"

    def applies(self, world: BulletWorld, sg: Subgoal) -> bool:
        if sg.action != "Pickup" or world.state.held is not None:
            return False
        ctl = world.controller
        ids = [i for i in ctl.instances(sg.object) if i in world.scene.objects]
        if not ids or not world.cameras.visible(ids[0]):
            return False
        return bool(_hiding_places(ctl, ids[0]))

    def hooks(self, world: BulletWorld, rng: np.random.Generator) -> Hooks:
        return _Moved(rng)


def _hiding_places(ctl: TabletopController, oid: str) -> list[tuple[str, np.ndarray, float]]:
    sc, st = ctl.scene, ctl.state
    out = []
    for pid in sorted(sc.pieces):
        if not sc.pieces[pid].openable or pid == st.objects[oid].parent:
            continue
        grip = sc.objects[oid].model.grip_width / 2
        spot = container_spot(sc, pid, oid, st.children(pid), grip)
        if spot is not None:
            out.append((pid, spot.position, spot.yaw))
    return out


class _Moved(Hooks):
    def __init__(self, rng: np.random.Generator) -> None:
        self.rng = rng

    def after_select(self, ctl: TabletopController, sg: Subgoal, instance: str) -> None:
        places = _hiding_places(ctl, instance)
        if not places:
            return
        pid, pos, yaw = places[int(self.rng.integers(len(places)))]
        sc, st = ctl.scene, ctl.state
        if ctl.is_open(pid):
            # Driven shut (not teleported), so that what is inside rides along.
            sc.hold_joint(pid, 0.0, force=60.0)
            Motion(sc, st, None, instance).wait(0.45)
            st.furniture[pid].open = False
            grip = sc.objects[instance].model.grip_width / 2
            spot = container_spot(sc, pid, instance, st.children(pid), grip)
            if spot is None:
                return
            pos, yaw = spot.position, spot.yaw
        z = float(pos[2]) + sc.objects[instance].model.half[2] + 0.001
        sc.set_pose(instance, (pos[0], pos[1], z), quat_yaw(yaw))
        st.objects[instance].parent = pid
        st.touched.update({instance, pid})
        self.detail = f"{instance} was moved into {pid} (closed)"


KINDS: tuple[FailureKind, ...] = (ControllerGlitch(), GraspSlip(), LidClosed(), ObjectMoved())
"""The failure kinds tabletop worlds implement."""
