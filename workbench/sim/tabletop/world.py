"""``TabletopWorld``: the UR5e tabletop behind the core :class:`~workbench.core.world.World` protocol.

Mental model: the world is *built once* from ``scenes/tabletop-ur5e-v1.yaml`` (the table, the
UR5e from a URDF generated into a cache directory, three lidded boxes, a drawer unit, a plate,
four blocks, four cups and a ball, in one private ``DIRECT`` client) and *reset by seed*: the
seed draws the layout and whether each lid and the drawer start open; the same seed gives the
same scene and a byte-identical first frame. ``execute`` runs one subgoal as a motion of the real
arm (:mod:`workbench.sim.tabletop.control`), ``observe`` renders the overview camera (or the
wrist camera) and derives detections from its pixels, ``snapshot``/``restore`` are exact.

Use::

    world = load_world("tabletop-ur5e-v1", seed=3)
    world.execute(Subgoal(action="Pickup", object="RedBlock"))
    world.execute(Subgoal(action="Put", object="RedBlock", receptacle="RedBox"))

Goal conditions are explicit dicts (see :mod:`workbench.sim.goals`), plus ``near``: the object's
footprint within 3 cm of an instance of that type (what Push achieves).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from workbench.core.errors import ConfigError
from workbench.core.types import (
    TABLETOP_ACTIONS,
    Goal,
    GoalReport,
    ObjectState,
    Observation,
    Vocabulary,
)
from workbench.sim.bullet_world import BulletWorld, Snapshot
from workbench.sim.goals import View, evaluate_goal
from workbench.sim.state import FurnState, ObjState
from workbench.sim.tabletop import view as tabletop_view
from workbench.sim.tabletop.camera import CAMERAS, TabletopCameras
from workbench.sim.tabletop.control import NEAR, TabletopController, TabletopState
from workbench.sim.tabletop.layout import gap, place_all
from workbench.sim.tabletop.motion import Motion
from workbench.sim.tabletop.robot import FINGER_TRAVEL
from workbench.sim.tabletop.scene import TABLE_ID, TabletopScene
from workbench.sim.tabletop.schema import TabletopSceneSpec
from workbench.sim.viewer import RobotView

SETTLE_S = 0.25

TabletopSnapshot = Snapshot
"""The tabletop's snapshots are the shared :class:`~workbench.sim.bullet_world.Snapshot`."""


class TabletopWorld(BulletWorld):
    """A UR5e tabletop world built from a tabletop scene spec (see the module docstring)."""

    spec: TabletopSceneSpec
    scene: TabletopScene
    controller: TabletopController
    kind = "tabletop"

    def __init__(self, spec: TabletopSceneSpec, *, width: int = 320, height: int = 240) -> None:
        super().__init__(spec, width, height)
        self.scene = TabletopScene(spec)
        self.cameras = TabletopCameras(self.scene, width, height)
        self.controller = TabletopController(self.scene, self.cameras)

    # ------------------------------------------------------------------ protocol
    @property
    def state(self) -> TabletopState:
        return self.controller.state

    def vocabulary(self) -> Vocabulary:
        sc = self.scene
        present = sorted(set(sc.types.values()))
        openable = sorted(sc.pieces[p].type for p in sc.pieces if sc.pieces[p].openable)
        pickup = sorted({o.type for o in sc.objects.values()})
        receptacles = sorted(
            {sc.pieces[p].type for p in sc.pieces}
            | {"Table"}
            | {o.type for o in sc.objects.values() if o.model.kind in ("cup", "block")}
        )
        return Vocabulary(
            scene=self.scene_id,
            actions=list(TABLETOP_ACTIONS),
            object_types=present,
            receptacle_types=receptacles,
            openable_types=openable,
            pickupable_types=pickup,
            rules=self.spec.rules_text(),
            kind=self.kind,
        )

    def reset(self, seed: int) -> None:
        """Re-initialise by seed: layout, lids and drawer open or closed, arm at rest."""
        sc, ctl = self.scene, self.controller
        Motion(sc, self.state, None, None).release()
        sc.client.restoreState(sc.pristine)
        # One step with every object parked apart drops the contact caches of the last layout,
        # so that the same seed settles the same way whatever ran before.
        sc.client.stepSimulation()
        sc.client.restoreState(sc.pristine)
        rng = np.random.default_rng(int(seed))
        place_all(sc, rng)
        st = TabletopState(seed=int(seed))
        opened = initial_open(self.spec, seed)
        for ps in self.spec.furniture:
            pid = ps.id or ""
            piece = sc.pieces[pid]
            is_open = opened.get(pid, False)
            st.furniture[pid] = FurnState(open=is_open)
            sc.set_joint(pid, piece.model.model.open_position if is_open else 0.0)
        for oid, o in sc.objects.items():
            st.objects[oid] = ObjState(oid, o.type, active=True, parent=TABLE_ID)
        ctl.state = st
        sc.arm.set_joints(ctl.q_rest, FINGER_TRAVEL)
        mo = Motion(sc, st, None, None)
        mo.wait(SETTLE_S)
        ctl.resolve_parents()
        st.touched.clear()
        st.clock = 0.0

    def segmentation(self, camera: str | None = None) -> tuple[TabletopCameras, np.ndarray]:
        _, seg = self.cameras.render(camera or CAMERAS[0])
        return self.cameras, seg

    def observe(self, camera: str = "overview") -> Observation:
        """The overview frame (the planner's view) or the ``wrist`` frame, with detections."""
        rgb, seg = self.cameras.render(camera)
        st = self.state
        dets = self.cameras.detections(
            rgb, seg, {pid: f.open for pid, f in st.furniture.items()}, st.held
        )
        return Observation(step=st.step, rgb=rgb.copy(), detections=dets, camera=camera)

    def object_states(self, touched_only: bool = False) -> list[ObjectState]:
        st, sc = self.state, self.scene
        out = []
        for pid in sorted(sc.pieces):
            if touched_only and pid not in st.touched:
                continue
            piece = sc.pieces[pid]
            out.append(
                ObjectState(
                    id=pid, type=piece.type, open=st.furniture[pid].open if piece.openable else None
                )
            )
        for oid in sorted(st.objects):
            o = st.objects[oid]
            if touched_only and oid not in st.touched:
                continue
            out.append(
                ObjectState(
                    id=oid,
                    type=o.type,
                    parent=sc.types.get(o.parent) if o.parent else None,
                    held=o.held,
                )
            )
        return out

    def evaluate(self, goal: Goal) -> GoalReport:
        state = self.state.copy()
        for o in state.objects.values():
            if o.region == "top":
                o.parent = None
        view = View(state, dict(self.scene.types), {})
        conds: list[tuple[str, bool]] = []
        for c in goal.conditions:
            if "near" in c:
                conds.append(self._near(c))
            else:
                plain = Goal(task_type="tabletop", object_target="", conditions=[c])
                conds.extend(evaluate_goal(view, plain).conditions)
        if not goal.conditions:
            raise ConfigError("a tabletop goal needs explicit conditions")
        return GoalReport(conditions=conds)

    def _near(self, c: dict[str, Any]) -> tuple[str, bool]:
        unknown = set(c) - {"object", "near"}
        if unknown:
            raise ConfigError(f"bad goal condition {c!r}: 'near' goes with 'object' only")
        ctl = self.controller
        objs = ctl.instances(str(c["object"]))
        others = ctl.instances(str(c["near"]))
        ok = any(
            gap(ctl.footprint(o), ctl.footprint(t)) <= NEAR
            for o in objs
            for t in others
            if o != t and not self.state.objects[o].held
        )
        return (f"{c['object']} against {c['near']}", ok)

    def _restore(self, snap: Snapshot) -> None:
        sc = self.scene
        mo = Motion(sc, self.state, None, None)
        mo.release()
        sc.client.restoreState(snap.state_id)
        st = snap.state.copy()
        st.constraint = None
        self.controller.state = st
        mo = Motion(sc, st, None, None)
        if st.held is not None and st.grasp is not None:
            mo.constrain(sc.objects[st.held].body, st.grasp[0], st.grasp[1])
        mo.hold()
        for pid in sc.pieces:
            sc.hold_joint(pid, sc.joint_position(pid))

    # ------------------------------------------------------------------ for viewers
    def meshes(self) -> list:
        """Every mesh part with its current pose (table, piece links, objects; not the robot)."""
        return tabletop_view.meshes(self)

    def articulations(self) -> list:
        """The lid and drawer joints, so a viewer can pose links from ``MotionFrame.joints``."""
        return tabletop_view.articulations(self)

    def robots(self) -> list[RobotView]:
        """The UR5e as a URDF, its base pose and joint angles (``MotionFrame.joints["ur5e"]``)."""
        return tabletop_view.robots(self)

    def camera_names(self) -> tuple[str, ...]:
        """The cameras :meth:`observe` can render (the first is the planner's)."""
        return CAMERAS


def initial_open(spec: TabletopSceneSpec, seed: int) -> dict[str, bool]:
    """Which lids and drawers a seed opens at reset (its own random stream, so it can be known
    without building the scene: task suites pick seeds by it)."""
    from workbench.sim.tabletop.schema import MODEL_OF

    rng = np.random.default_rng([int(seed), 1])
    p_open = spec.randomisation.open_probability
    out = {}
    for ps in spec.furniture:
        if MODEL_OF[ps.type] in ("box", "drawer"):
            out[ps.id or ""] = bool(rng.random() < p_open)
    return out


def build(spec: Any, *, width: int = 320, height: int = 240) -> TabletopWorld:
    if not isinstance(spec, TabletopSceneSpec):
        raise ConfigError(f"scene {getattr(spec, 'id', '?')!r} is not a tabletop scene file")
    return TabletopWorld(spec, width=width, height=height)


__all__ = ["TabletopSnapshot", "TabletopWorld", "build", "initial_open"]
