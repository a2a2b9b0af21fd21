"""The household's failure kinds: registered, documented, seeded kinds that make a step fail for real.

The world's rules stay intact: an injected failure changes the world (a door swings shut, an
object moves, slips or vanishes) and the controller then fails on its own, with the reason the
changed world gives. Only ``controller_glitch`` fails a step that would have succeeded without
changing anything but the agent's position. Arming, firing once and the seeded random stream are
shared by every scene kind (:mod:`workbench.sim.failures`).
"""

from __future__ import annotations

import numpy as np

from workbench.core.types import FailureReason, Subgoal
from workbench.sim.bullet_world import BulletWorld
from workbench.sim.failures import FailureKind
from workbench.sim.household import placement, rules
from workbench.sim.household.controller import Controller, Hooks
from workbench.sim.household.scene import quat_yaw, rot2


class ControllerGlitch(FailureKind):
    """``controller_glitch``: a valid step fails once, reason CONTROLLER_GLITCH.

    Applies to any step that would succeed (checked by a silent dry run that is rolled back).
    The agent walks to the target as usual, then the action does not happen: nothing but the
    agent's pose changes. Redoing the step succeeds.
    """

    name = "controller_glitch"

    def applies(self, world: BulletWorld, subgoal: Subgoal) -> bool:
        snap = world.snapshot()
        try:
            return world.controller.execute(subgoal, None).success
        finally:
            world.restore(snap)

    def hooks(self, world: BulletWorld, rng: np.random.Generator) -> Hooks:
        return _Glitch()


class _Glitch(Hooks):
    def on_arrival(self, ctl: Controller, subgoal: Subgoal, instance: str) -> FailureReason | None:
        self.detail = f"the controller glitched while doing {subgoal} on {instance}"
        return FailureReason.CONTROLLER_GLITCH


class DoorClosed(FailureKind):
    """``door_closed``: the receptacle's door swings shut just before a Put into it.

    Applies to a Put into an openable receptacle type (Fridge, Microwave, Cabinet, Drawer) when
    the object is held and an instance of that type is open. As the agent arrives, the chosen
    receptacle closes (door driven by its motor, without the fridge's cooling side effect), so the
    Put fails RECEPTACLE_CLOSED.
    """

    name = "door_closed"

    def available(self, world: BulletWorld) -> bool:
        return any(
            rules.is_openable(f.type) and f.joint is not None
            for f in world.scene.furniture.values()
        )

    def applies(self, world: BulletWorld, subgoal: Subgoal) -> bool:
        ctl, st = world.controller, world.state
        rtype = subgoal.receptacle
        if subgoal.action != "Put" or not rtype or not rules.is_openable(rtype):
            return False
        if (
            st.held is None
            or st.objects[st.held].type != subgoal.object
            or not rules.accepts(rtype, subgoal.object)
        ):
            return False
        return any(st.furniture[f].open for f in ctl.furniture_of(rtype))

    def hooks(self, world: BulletWorld, rng: np.random.Generator) -> Hooks:
        return _DoorClosed()


class _DoorClosed(Hooks):
    def on_arrival(self, ctl: Controller, subgoal: Subgoal, instance: str) -> FailureReason | None:
        if instance in ctl.scene.furniture and ctl.state.furniture[instance].open:
            ctl.swing(ctl.mover_for(instance), instance, False)
            ctl.state.touched.add(instance)
            self.detail = f"{instance} swung shut just before the Put"
        return None


class ObjectMoved(FailureKind):
    """``object_moved``: before the controller arrives, the Pickup target is hidden elsewhere.

    Applies to a Pickup whose chosen instance could go into some openable container (a cabinet,
    drawer, fridge or microwave that accepts the type and has room) other than the one it is in.
    The instance is moved into one of them (seeded choice), which is closed if it was open; the
    controller, still committed to that instance, walks there and fails NOT_VISIBLE because it is
    enclosed.
    """

    name = "object_moved"

    def available(self, world: BulletWorld) -> bool:
        return DoorClosed().available(world)

    def applies(self, world: BulletWorld, subgoal: Subgoal) -> bool:
        if subgoal.action != "Pickup" or not rules.is_pickupable(subgoal.object):
            return False
        ctl = world.controller
        if subgoal.object not in ctl.types:
            return False
        inst = ctl.select_object(subgoal.object)
        return inst is not None and bool(_hiding_places(ctl, inst))

    def hooks(self, world: BulletWorld, rng: np.random.Generator) -> Hooks:
        return _Moved(rng)


def _hiding_places(ctl: Controller, inst: str) -> list[tuple[str, placement.Spot]]:
    typ = ctl.state.objects[inst].type
    here = ctl.root_furniture(inst)
    out = []
    for fid in sorted(ctl.scene.furniture):
        fur = ctl.scene.furniture[fid]
        if fid == here or not rules.is_openable(fur.type) or not rules.accepts(fur.type, typ):
            continue
        for reg in fur.regions:
            if not reg.inside:
                continue
            spot = placement.find_spot(
                ctl.scene,
                ctl.state,
                reg,
                inst,
                placement.base_yaw(ctl.scene, inst),
                exclude=set(ctl.state.descendants(inst)),
            )
            if spot is not None:
                out.append((fid, spot))
                break
    return out


class _Moved(Hooks):
    def __init__(self, rng: np.random.Generator) -> None:
        self.rng = rng

    def after_select(self, ctl: Controller, subgoal: Subgoal, instance: str) -> None:
        places = _hiding_places(ctl, instance)
        if not places:
            return
        fid, spot = places[int(self.rng.integers(len(places)))]
        mover = ctl.mover_for(instance)
        if ctl.state.furniture[fid].open:
            ctl.swing(mover, fid, False)
        if ctl.scene.furniture[fid].joint is not None:
            ctl.scene.set_joint(fid, 0.0)
        ctl.place(mover, instance, spot, fid)
        self.detail = f"{instance} was moved into {fid} (closed)"


class GraspSlip(FailureKind):
    """``grasp_slip``: the held object slips out of the hand on the way.

    Applies to a Put or a Slice executed while something is held. About half way along the path
    (or on arrival if there is no path), the held object drops straight down onto whatever is
    below it (usually the floor) and settles there. The Put then fails NOTHING_HELD (a Slice fails
    NO_KNIFE). The dropped object can be picked up again.
    """

    name = "grasp_slip"

    def applies(self, world: BulletWorld, subgoal: Subgoal) -> bool:
        return subgoal.action in ("Put", "Slice") and world.state.held is not None

    def hooks(self, world: BulletWorld, rng: np.random.Generator) -> Hooks:
        return _Slip(rng)


class _Slip(Hooks):
    def __init__(self, rng: np.random.Generator) -> None:
        self.rng = rng

    def mid_navigation(self, ctl: Controller, subgoal: Subgoal) -> None:
        held = ctl.state.held
        if held is None:
            return
        where = drop(ctl, held, float(self.rng.uniform(-0.05, 0.05)))
        self.detail = f"{held} slipped from the hand and fell onto {where}"


def drop(ctl: Controller, oid: str, jitter: float) -> str:
    """Drop ``oid`` from where it is carried onto the surface below; returns what it landed on."""
    sc, st = ctl.scene, ctl.state
    pos = ctl.object_point(oid)
    x, y = float(pos[0]) + jitter, float(pos[1]) + jitter
    landed: tuple[str, placement.Spot] | None = None
    for fid in sorted(sc.furniture):
        for reg in sc.furniture[fid].regions:
            origin, yaw = sc.region_frame(reg)
            if reg.inside or origin[2] > pos[2]:
                continue
            local = rot2(yaw).T @ (np.array([x, y]) - origin[:2])
            if abs(local[0]) <= reg.size[0] / 2 and abs(local[1]) <= reg.size[1] / 2:
                spot = placement.find_spot(
                    sc,
                    st,
                    reg,
                    oid,
                    placement.base_yaw(sc, oid),
                    prefer_xy=np.array([x, y]),
                    exclude=set(st.descendants(oid)),
                )
                if spot is not None and (
                    landed is None or spot.position[2] > landed[1].position[2]
                ):
                    landed = (fid, spot)
    mover = ctl.mover_for(oid)
    if landed is not None:
        ctl.place(mover, oid, landed[1], landed[0])
        return landed[0]
    rels = mover.riders(oid)
    o = st.objects[oid]
    sc.set_pose(oid, (x, y, sc.objects[oid].rest + 0.0005), quat_yaw(st.agent[2]))
    mover.follow(oid, rels)
    o.parent, o.region, o.held = None, None, False
    st.held = None
    st.touched.add(oid)
    ctl.sync_physics()
    mover.settle(oid)
    return "the floor"


class ObjectRemoved(FailureKind):
    """``object_removed``: the Pickup target vanishes just as the agent arrives.

    Applies to a Pickup with a chosen instance when another instance of the type is in the
    scene (so a re-plan can still reach the goal: removing the only apple would end every
    planner's episode alike and measure nothing). On arrival that instance (with anything
    inside it) is taken out of the scene (parked out of sight, marked removed), so the Pickup
    fails NOT_VISIBLE. The other instances stay; a later Pickup of the type chooses one of them.
    """

    name = "object_removed"

    def applies(self, world: BulletWorld, subgoal: Subgoal) -> bool:
        ctl = world.controller
        return (
            subgoal.action == "Pickup"
            and subgoal.object in ctl.types
            and rules.is_pickupable(subgoal.object)
            and ctl.select_object(subgoal.object) is not None
            and sum(1 for o in ctl.active_objects(subgoal.object) if not ctl.state.objects[o].held)
            >= 2
        )

    def hooks(self, world: BulletWorld, rng: np.random.Generator) -> Hooks:
        return _Removed()


class _Removed(Hooks):
    def on_arrival(self, ctl: Controller, subgoal: Subgoal, instance: str) -> FailureReason | None:
        st = ctl.state
        if instance not in st.objects or not st.objects[instance].active:
            return None
        for oid in [instance, *st.descendants(instance)]:
            o = st.objects[oid]
            o.active, o.removed, o.parent, o.region = False, True, None, None
            ctl.scene.park(oid)
            st.touched.add(oid)
        ctl.sync_physics()
        self.detail = f"{instance} vanished from the scene"
        return None


KINDS: tuple[FailureKind, ...] = (
    ControllerGlitch(),
    DoorClosed(),
    ObjectMoved(),
    GraspSlip(),
    ObjectRemoved(),
)
"""The failure kinds household worlds implement."""
