"""The household controller: chooses an instance, walks to face it, then acts under ALFRED's rules.

Each subgoal ``(action, object[, receptacle])`` runs in three phases:

1. *Type checks* that need no looking (the type exists in the scene, is pickupable / openable /
   toggleable / sliceable, the receptacle type accepts the object) fail at once.
2. *Instance choice and navigation* (:mod:`workbench.sim.household.queries`): for a Pickup or
   Slice, the instances not enclosed in a closed container first, then the nearest to the agent
   (right after a Put of the same type, a *different* instance than the one just put down, so
   "Pickup Spoon" twice fetches two spoons, even with a container opened or closed in between,
   while a Slice cuts the one just put down; right after putting something into a mug, that
   mug; right after opening a container, one inside it; right after a Put found no room on a
   receptacle, one lying there); for a Put, an open, accepting, roomy
   receptacle instance — the one this type went into before, if any — nearest to the agent;
   for Open the nearest instance (an Open while holding something of a kind put into one
   before: that one), for Close the nearest open one, for a ToggleOff the nearest one that is
   on, for a ToggleOn right after a Put the one serving where the object went (the faucet over
   that basin). The agent walks the floor to a standing pose facing the target from which the
   head camera shows it (see :mod:`workbench.sim.household.floor_grid`) and looks at it.
3. *State checks and the action*: hands full / nothing held / wrong object held / no knife,
   within reach (for a Put, the free spot nearest the agent), visible in the egocentric frame
   (enough segmentation pixels), open / closed / on / off, door open, already sliced, room on
   the receptacle. Then the action and its side effects: the microwave heats its contents when
   switched on, the fridge cools its contents when closed, a faucet cleans what is in the sink
   basin under it when switched on, slicing replaces the object by its three pieces in place.

Every violated precondition is an :class:`~workbench.core.types.Outcome` with ``success=False``
and a typed :class:`~workbench.core.types.FailureReason`. Failure injection reaches into phase 2
and 3 through :class:`Hooks`.
"""

from __future__ import annotations

import math

import numpy as np

from workbench.core.types import HOUSEHOLD_ACTIONS, FailureReason, Outcome, Subgoal
from workbench.core.world import MotionCallback
from workbench.sim.household import placement, rules
from workbench.sim.household.alfred_actions import walk_actions
from workbench.sim.household.camera import EgoCamera
from workbench.sim.household.floor_grid import FloorGrid
from workbench.sim.household.motion import Collision, Mover
from workbench.sim.household.navigation import GoalRequest, NavGrid
from workbench.sim.household.queries import SceneQueries
from workbench.sim.household.scene import KitchenScene
from workbench.sim.state import WorldState

R = FailureReason


class Hooks:
    """Points where a failure injector acts inside one execution. ``detail`` says what it did."""

    detail: str | None = None

    def after_select(self, ctl: Controller, subgoal: Subgoal, instance: str) -> None:
        """The target instance is chosen; the agent has not moved yet."""

    def mid_navigation(self, ctl: Controller, subgoal: Subgoal) -> None:
        """About half way along the path (or on arrival when there was no path to walk)."""

    def on_arrival(self, ctl: Controller, subgoal: Subgoal, instance: str) -> FailureReason | None:
        """The agent faces the target; returning a reason aborts the action with it."""
        return None


class Controller(SceneQueries):
    """Executes household subgoals on one scene. ``state`` is replaced on reset and restore."""

    def __init__(
        self, scene: KitchenScene, camera: EgoCamera, grid: NavGrid, floor: FloorGrid | None = None
    ) -> None:
        super().__init__(scene, camera, WorldState())
        self.grid = grid
        self.floor = floor
        """The floor's cells, when the scene walks on a grid of them (floor plans)."""
        self._pairs: set[tuple[int, int, int]] = set()
        self._ghosts: set[str] = set()
        self._on_motion: MotionCallback | None = None
        self._missed: str | None = None

    def mover_for(self, target: str | None) -> Mover:
        """A :class:`Mover` reporting to the current execution's motion callback."""
        return Mover(self.scene, self.state, self._on_motion, target)

    # ------------------------------------------------------------------ physical config

    def sync_physics(self) -> None:
        """Make collision filters agree with the logical state (idempotent).

        A held object and its contents collide with nothing; contents of a movable receptacle do
        not collide with it, nor drawer contents with the drawer they ride in.
        """
        st, sc = self.state, self.scene
        ghosts: set[str] = set()
        if st.held is not None:
            ghosts = {st.held, *st.descendants(st.held)}
        for oid in sorted(ghosts ^ self._ghosts):
            sc.set_collisions(oid, oid not in ghosts)
        self._ghosts = ghosts
        pairs: set[tuple[int, int, int]] = set()
        for oid, o in st.objects.items():
            if not o.active or o.parent is None:
                continue
            body = sc.objects[oid].body
            if o.parent in sc.objects:
                pairs.add((body, sc.objects[o.parent].body, -1))
            else:
                fur = sc.furniture[o.parent]
                reg = self.region(o.parent, o.region)
                if reg is not None and reg.link != -1:
                    pairs.add((body, fur.body, reg.link))
        for a, b, link in sorted(pairs - self._pairs):
            sc.client.setCollisionFilterPair(a, b, -1, link, 0)
        for a, b, link in sorted(self._pairs - pairs):
            sc.client.setCollisionFilterPair(a, b, -1, link, 1)
        self._pairs = pairs

    def reset_physics_config(self) -> None:
        """After a pybullet state restore: re-apply everything not in pybullet's saved state."""
        sc, st = self.scene, self.state
        for oid in sc.objects:
            sc.set_dynamic(oid, False)
            sc.set_color(oid, sc.display_rgba(oid, st.objects[oid].dirty))
        for fid in sc.furniture:
            fs = st.furniture[fid]
            sc.set_indicator(fid, fs.on)
            if sc.furniture[fid].joint is not None:
                sc.hold_joint(fid, sc.furniture[fid].open_position if fs.open else 0.0)
        x, y, yaw = st.agent
        sc.set_agent(x, y, yaw)
        self.sync_physics()

    # ------------------------------------------------------------------ navigation

    def approach(
        self,
        mover: Mover,
        point: np.ndarray,
        front: np.ndarray | None,
        forbid: str | None,
        hooks: Hooks | None,
        subgoal: Subgoal,
        view: tuple[float, float] = (0.0, math.inf),
        stand: tuple[float, float] | None = None,
        target: str | None = None,
    ) -> FailureReason | None:
        req = GoalRequest(
            np.asarray(point[:2], dtype=float),
            float(point[2]),
            front,
            forbid,
            self.scene.spec.agent.reach,
            view[0],
            view[1],
        )
        if self.floor is not None:
            wps = self._route_on_floor(req, point, stand, target)
        else:
            wps = self._route_on_free_floor(req)
        if wps is None:
            return R.NAVIGATION_FAILED
        start = self.state.agent
        fired = [False]

        def midway() -> None:
            fired[0] = True
            if hooks is not None:
                hooks.mid_navigation(self, subgoal)

        try:
            mover.walk(wps, midway=midway)
        except Collision:
            return R.NAVIGATION_FAILED
        if not fired[0]:
            midway()
        mover.look_at(np.asarray(point, dtype=float))
        n, self.state.horizon = walk_actions(
            start, wps, point, self.state.horizon, self.scene.spec.agent.camera_height
        )
        self.state.path_length += n
        self.state.walked.extend((float(w[0]), float(w[1])) for w in wps)
        return None

    def _route_on_floor(
        self,
        req: GoalRequest,
        point: np.ndarray,
        stand: tuple[float, float] | None,
        target: str | None,
    ) -> list[np.ndarray] | None:
        """Waypoints over the floor's cells to where ``req`` is best met (see
        :mod:`~workbench.sim.household.floor_grid`)."""
        floor = self.floor
        assert floor is not None
        here = self.agent_xy()
        start = floor.nearest(here)
        if start is None:
            return None
        cam_h = self.scene.spec.agent.camera_height
        known = target in self.scene.objects or target in self.scene.furniture
        goal = floor.choose(
            start, req, cam_h, stand, self._sees_from(target, point) if known else None
        )
        if goal is None:
            return None
        cells = floor.route(start, self.state.agent[2], goal)
        if cells is None:
            return None
        wps = floor.waypoints(cells)
        if np.linalg.norm(floor.points[start] - here) > 1e-3:
            wps.insert(0, floor.points[start].copy())  # onto the grid first
        return wps

    def _sees_from(self, target: str, point: np.ndarray):
        """Whether the head camera, standing on a cell and looking at ``point``, would show
        enough of ``target`` (the same pixel test an action makes on arrival)."""
        st = self.state
        goal = tuple(float(v) for v in point)

        def sees(cell: np.ndarray) -> bool:
            saved = st.agent, st.gaze
            x, y = float(cell[0]), float(cell[1])
            st.agent = (x, y, math.atan2(goal[1] - y, goal[0] - x))
            st.gaze = goal
            try:
                return self.camera.target_pixels(st, target) >= self.camera.min_pixels
            finally:
                st.agent, st.gaze = saved

        return sees

    def _route_on_free_floor(self, req: GoalRequest) -> list[np.ndarray] | None:
        """Waypoints over the occupancy grid to where ``req`` is best met."""
        grid = self.grid
        free, _ = grid.free()
        start = grid.cell(self.agent_xy())
        if not free[start[1], start[0]]:
            near = grid.nearest_free(self.agent_xy(), free)
            if near is None:
                return None
            start = near
        goal = grid.choose_goal(start, req, self.scene.spec.agent.camera_height)
        if goal is None:
            return None
        path = grid.astar(start, goal)
        if path is None:
            return None
        return grid.waypoints(path, self.agent_xy())

    # ------------------------------------------------------------------ execute

    def execute(
        self, subgoal: Subgoal, on_motion: MotionCallback | None = None, hooks: Hooks | None = None
    ) -> Outcome:
        act = subgoal.action
        if act not in HOUSEHOLD_ACTIONS:
            return self._fail(
                subgoal, R.UNKNOWN_ACTION, f"{act!r} is not one of {', '.join(HOUSEHOLD_ACTIONS)}"
            )
        if subgoal.object not in self.types:
            return self._fail(
                subgoal, R.UNKNOWN_OBJECT, f"there is no {subgoal.object} in this scene"
            )
        self._on_motion = on_motion
        self._missed, self.state.missed = self.state.missed, None
        self.state.path_length += 1  # the interaction itself
        handler = {
            "Pickup": self._pickup,
            "Put": self._put,
            "Open": self._open_close,
            "Close": self._open_close,
            "ToggleOn": self._toggle,
            "ToggleOff": self._toggle,
            "Slice": self._slice,
        }[act]
        try:
            out = handler(subgoal, on_motion, hooks)
        finally:
            self._on_motion = None
        if out.success:
            if act == "Put" and out.instance:
                self.state.last_put = (subgoal.object, out.instance)
                self.state.put_into[subgoal.object] = out.instance
            elif act != "Pickup" and not (
                act == "Close"
                or (
                    act == "Open"
                    and self.state.last_put is not None
                    and out.instance != self.state.last_put[1]
                )
            ):
                # closing a container, or opening another, keeps it (Pick Two); opening the one
                # it went into, to take it out again (Cool, Heat), does not
                self.state.last_put = None
            self.state.just_opened = out.instance if act == "Open" else None
        return out

    def _fail(
        self, sg: Subgoal, reason: FailureReason, message: str, instance: str | None = None
    ) -> Outcome:
        return Outcome(subgoal=sg, success=False, reason=reason, message=message, instance=instance)

    def _ok(self, sg: Subgoal, message: str, instance: str) -> Outcome:
        return Outcome(subgoal=sg, success=True, message=message, instance=instance)

    def _arrive(
        self,
        sg: Subgoal,
        inst: str,
        point: np.ndarray,
        front,
        forbid,
        on_motion,
        hooks,
        view: tuple[float, float] = (0.0, math.inf),
    ) -> tuple[Mover, Outcome | None]:
        self.state.target = inst
        mover = self.mover_for(inst)
        mover.emit(force=True)
        stand = self.scene.furniture[inst].spec.stand if inst in self.scene.furniture else None
        why = self.approach(mover, point, front, forbid, hooks, sg, view, stand, inst)
        if why is not None:
            return mover, self._fail(sg, why, f"could not find a way to {inst}", inst)
        if hooks is not None:
            abort = hooks.on_arrival(self, sg, inst)
            if abort is not None:
                return mover, self._fail(sg, abort, f"{sg.action} on {inst} did not happen", inst)
        return mover, None

    def _arrive_in_view(
        self,
        sg: Subgoal,
        inst: str,
        point: np.ndarray,
        fid: str | None,
        reg: str | None,
        on_motion,
        hooks,
    ) -> tuple[Mover, Outcome | None]:
        """Walk to face ``point`` of ``inst`` (in region ``reg`` of furniture ``fid``) from
        where it can be seen."""
        view = self.view_range(point, fid, reg)
        return self._arrive(sg, inst, point, self.front_of(fid), None, on_motion, hooks, view)

    def _arrive_at_object(
        self, sg: Subgoal, inst: str, on_motion, hooks
    ) -> tuple[Mover, Outcome | None]:
        """Tell the hooks a Pickup or Slice chose ``inst``, then walk to face it."""
        if hooks is not None:
            hooks.after_select(self, sg, inst)
        fid, reg = self.root_region(inst)
        return self._arrive_in_view(sg, inst, self.object_point(inst), fid, reg, on_motion, hooks)

    def _arrive_at_furniture(
        self, sg: Subgoal, on_motion, hooks, *, clear_of_door: bool
    ) -> tuple[str, Mover, Outcome | None]:
        """Walk to face the nearest instance of the subgoal's furniture type and check it is at
        hand (``clear_of_door``: stand outside its door's sweep).

        Open, Close and Toggle act on the nearest instance, except that a Close takes the
        nearest *open* one, if any is; an Open the nearest *closed* one, if any is (holding
        something, one with room for it, if any has; right after a step that came to an object
        and could not see it, the one the robot is looking into); and an Open while holding
        something of a kind put into one of them before, that one. A ToggleOff takes the
        nearest one that is *on*, a ToggleOn the nearest one that is off, and right after a Put
        the one serving where the object went (the faucet over that basin, that microwave).
        """
        cands = self.furniture_of(sg.object)
        if sg.action == "Close":
            cands = [f for f in cands if self.state.furniture[f].open] or cands
        if sg.action in ("ToggleOn", "ToggleOff"):
            want_on = sg.action == "ToggleOff"
            cands = [f for f in cands if self.state.furniture[f].on == want_on] or cands
            lp = self.state.last_put
            if sg.action == "ToggleOn" and lp is not None:
                where = lp[1] if lp[1] in self.scene.furniture else self.root_furniture(lp[1])
                cands = [f for f in cands if self.serves(f) == where] or cands
        if sg.action == "Open":
            # open one that is closed; holding something, one with room for it if any has
            shut = [f for f in cands if not self.state.furniture[f].open]
            held = self.state.held
            roomy = [f for f in shut if self.has_room(f, held)] if held is not None else []
            cands = roomy or shut or cands
            if self._missed is not None:
                # the one the robot is looking into: it came to see something there and could not
                cands = self._looked_into(cands) or cands
        before = self.went_into_before(self.state.held)
        if sg.action == "Open" and before in cands and not self.state.furniture[before].open:
            cands = [before]  # the one the held object's kind went into before (Pick Two)
        inst = self.nearest(cands, lambda f: self.scene.furniture[f].interact_point)
        assert inst is not None
        fur = self.scene.furniture[inst]
        forbid = inst if clear_of_door else None
        mover, fail = self._arrive(
            sg, inst, fur.interact_point, self.front_of(inst), forbid, on_motion, hooks
        )
        if fail is None:
            fail = self._check_at_hand(sg, inst, fur.interact_point)
        return inst, mover, fail

    def serves(self, fid: str) -> str | None:
        """The receptacle appliance ``fid`` acts on: a faucet's nearest sink basin (the water
        falls there), any other appliance itself."""
        fur = self.scene.furniture[fid]
        if fur.type != "Faucet":
            return fid
        here = np.asarray(fur.interact_point[:2], dtype=float)
        basins = self.furniture_of("SinkBasin")
        if not basins:
            return None
        return min(
            basins,
            key=lambda b: (
                round(float(np.linalg.norm(self.scene.furniture[b].interact_point[:2] - here)), 6),
                b,
            ),
        )

    def _looked_into(self, cands: list[str]) -> list[str]:
        """Those of ``cands`` whose bounds hold the point the robot's gaze rests on (to within
        5 cm); those that hold it inside first (drawers stacked close)."""
        gaze = np.asarray(self.state.gaze, dtype=float)
        off = {}
        for f in cands:
            lo, hi = self.scene.furniture_aabb(f)
            out_by = float(np.max(np.maximum(np.asarray(lo) - gaze, gaze - np.asarray(hi))))
            if out_by <= 0.05:
                off[f] = max(out_by, 0.0)
        if not off:
            return []
        least = min(off.values())
        return [f for f in cands if f in off and off[f] <= least + 1e-9]

    def _check_at_hand(self, sg: Subgoal, inst: str, point: np.ndarray) -> Outcome | None:
        """The failure when ``inst`` (at ``point``) is out of reach or not visible, else None."""
        if self.horizontal_distance(point) > self.scene.spec.agent.reach:
            return self._fail(sg, R.OUT_OF_REACH, f"{inst} is out of reach", inst)
        if not self.visible(inst):
            return self._fail(sg, R.NOT_VISIBLE, f"{inst} is not visible from here", inst)
        return None

    def _check_object_at_hand(self, sg: Subgoal, inst: str) -> Outcome | None:
        """Like :meth:`_check_at_hand` for an object, which must still be in play; one the
        agent came to and could not see is remembered (the next try takes another)."""
        if not self.state.objects[inst].active:
            return self._fail(sg, R.NOT_VISIBLE, f"{inst} is not there", inst)
        fail = self._check_at_hand(sg, inst, self.object_point(inst))
        if fail is not None and fail.reason == R.OUT_OF_REACH:
            self.state.unreached.add(inst)
        else:
            self.state.unreached.discard(inst)
        if fail is not None and fail.reason == R.NOT_VISIBLE:
            self.state.unseen.add(inst)
            if not self.enclosed(inst):
                self.state.hidden.add(inst)
            self.state.missed = inst
        else:
            self.state.unseen.discard(inst)
            self.state.hidden.discard(inst)
        return fail

    def _pickup(self, sg: Subgoal, on_motion, hooks) -> Outcome:
        typ = sg.object
        if not rules.is_pickupable(typ):
            return self._fail(sg, R.NOT_PICKUPABLE, f"a {typ} cannot be picked up")
        inst = self.select_object(typ)
        if inst is None:
            return self._fail(sg, R.NOT_VISIBLE, f"no {typ} is left to pick up")
        mover, fail = self._arrive_at_object(sg, inst, on_motion, hooks)
        if fail:
            return fail
        st = self.state
        if st.held is not None:
            return self._fail(sg, R.HANDS_FULL, f"already holding {st.held}", inst)
        fail = self._check_object_at_hand(sg, inst)
        if fail:
            return fail
        o = st.objects[inst]
        rels = mover.riders(inst)
        if st.crowded is not None and o.parent == st.crowded:
            st.crowded = None  # room made
        o.parent, o.region, o.held = None, None, True
        st.held = inst
        st.touched.add(inst)
        self.sync_physics()
        mover.carry(rels)
        mover.emit(force=True)
        return self._ok(sg, f"picked up {inst}", inst)

    def _put(self, sg: Subgoal, on_motion, hooks) -> Outcome:
        rtype = sg.receptacle
        if not rtype:
            return self._fail(sg, R.NOT_A_RECEPTACLE, "Put needs a receptacle")
        if rtype not in self.types:
            return self._fail(sg, R.UNKNOWN_OBJECT, f"there is no {rtype} in this scene")
        if not rules.is_receptacle(rtype):
            return self._fail(sg, R.NOT_A_RECEPTACLE, f"a {rtype} is not a receptacle")
        if not rules.accepts(rtype, sg.object):
            return self._fail(sg, R.DOES_NOT_FIT, f"a {sg.object} does not go in/on a {rtype}")
        st = self.state
        held = st.held
        inst = self.select_receptacle(rtype, held)
        if inst is None:
            if held is None:
                return self._fail(sg, R.NOTHING_HELD, "not holding anything")
            if st.objects[held].type != sg.object:
                return self._fail(sg, R.WRONG_OBJECT_HELD, f"holding {held}, not a {sg.object}")
            return self._fail(sg, R.NOT_VISIBLE, f"no {rtype} to put it in")
        is_obj = inst in self.scene.objects
        point, reg = self.receptacle_point(inst, held)
        fid, reg = self.root_region(inst) if is_obj else (inst, reg)
        mover, fail = self._arrive_in_view(sg, inst, point, fid, reg, on_motion, hooks)
        if fail:
            return fail
        held = st.held
        if held is None:
            return self._fail(sg, R.NOTHING_HELD, "not holding anything", inst)
        if st.objects[held].type != sg.object:
            return self._fail(sg, R.WRONG_OBJECT_HELD, f"holding {held}, not a {sg.object}", inst)
        if self.horizontal_distance(self._put_point(inst, held)) > self.scene.spec.agent.reach:
            st.unreached.add(inst)
            return self._fail(sg, R.OUT_OF_REACH, f"{inst} is out of reach", inst)
        st.unreached.discard(inst)
        if not is_obj and rules.is_openable(rtype) and not st.furniture[inst].open:
            return self._fail(sg, R.RECEPTACLE_CLOSED, f"{inst} is closed", inst)
        if (is_obj and self.enclosed(inst)) or not self.visible(inst):
            return self._fail(sg, R.NOT_VISIBLE, f"{inst} is not visible from here", inst)
        if not self.fits_somewhere(inst, held):
            return self._fail(sg, R.DOES_NOT_FIT, f"{held} does not fit in {inst}", inst)
        spot = self.find_spot(inst, held)
        if spot is None:
            st.crowded = inst
            return self._fail(sg, R.NO_ROOM, f"no room for {held} in {inst}", inst)
        if st.crowded == inst:
            st.crowded = None
        self.place(mover, held, spot, inst)
        return self._ok(sg, f"put {held} in/on {inst}", inst)

    def _put_point(self, inst: str, held: str) -> np.ndarray:
        """Where ``held`` would go on ``inst``: the free spot nearest the agent (on a large
        table the near edge, not the middle), else the point the agent looks at."""
        spot = self.find_spot(inst, held)
        if spot is not None:
            return np.asarray(spot.position, dtype=float)
        return self.receptacle_point(inst, held)[0]

    def place(self, mover: Mover, oid: str, spot: placement.Spot, owner: str) -> None:
        """Release ``oid`` (held or not) at ``spot`` of ``owner`` and let it settle."""
        st = self.state
        rels = mover.riders(oid)
        self.scene.set_pose(oid, spot.position, spot.orientation)
        mover.follow(oid, rels)
        o = st.objects[oid]
        o.parent, o.region = owner, spot.region.name
        if o.held:
            o.held = False
            st.held = None
        st.touched.add(oid)
        self.sync_physics()
        if owner in self.scene.objects:
            mover.emit(force=True)
        else:
            mover.settle(oid)

    def _open_close(self, sg: Subgoal, on_motion, hooks) -> Outcome:
        typ, opening = sg.object, sg.action == "Open"
        if rules.is_openable(typ) and rules.is_pickupable(typ):
            return self._open_close_object(sg, on_motion, hooks)
        if not rules.is_openable(typ) or not self.furniture_of(typ):
            return self._fail(sg, R.NOT_OPENABLE, f"a {typ} cannot be opened or closed")
        inst, mover, fail = self._arrive_at_furniture(sg, on_motion, hooks, clear_of_door=True)
        if fail:
            return fail
        fs = self.state.furniture[inst]
        if opening and fs.open:
            return self._fail(sg, R.ALREADY_OPEN, f"{inst} is already open", inst)
        if not opening and not fs.open:
            return self._fail(sg, R.ALREADY_CLOSED, f"{inst} is already closed", inst)
        self.swing(mover, inst, opening)
        self.state.touched.add(inst)
        if not opening and typ == "Fridge":
            for oid in self.state.descendants(inst):
                o = self.state.objects[oid]
                if rules.is_sliced_piece(o.type) or o.type in rules.COOLABLE:
                    o.cold, o.hot = True, False
                    self.state.cooled.add(oid)
                    self.state.touched.add(oid)
        return self._ok(sg, f"{'opened' if opening else 'closed'} {inst}", inst)

    def _open_close_object(self, sg: Subgoal, on_motion, hooks) -> Outcome:
        """Open or close a laptop or a box: the one in hand, else the nearest one (its lid is
        a state of the object, not a joint)."""
        typ, opening = sg.object, sg.action == "Open"
        st = self.state
        held = st.held if st.held is not None and st.objects[st.held].type == typ else None
        inst = held
        if inst is None:
            inst = self.nearest(self.active_objects(typ), self.object_point)
            if inst is None:
                return self._fail(sg, R.NOT_VISIBLE, f"no {typ} is here to {sg.action.lower()}")
            _, fail = self._arrive_at_object(sg, inst, on_motion, hooks)
            if fail is None:
                fail = self._check_object_at_hand(sg, inst)
            if fail:
                return fail
        o = st.objects[inst]
        if opening and o.open:
            return self._fail(sg, R.ALREADY_OPEN, f"{inst} is already open", inst)
        if not opening and not o.open:
            return self._fail(sg, R.ALREADY_CLOSED, f"{inst} is already closed", inst)
        o.open = opening
        st.touched.add(inst)
        return self._ok(sg, f"{'opened' if opening else 'closed'} {inst}", inst)

    def swing(self, mover: Mover, fid: str, opening: bool) -> None:
        """Drive a door/drawer open or shut (no rule side effects)."""
        fur = self.scene.furniture[fid]
        c = self.scene.client
        links = [i for n, i in fur.links.items() if n in ("door", "drawer")]
        for link in links:
            c.setCollisionFilterPair(self.scene.agent_body, fur.body, -1, link, 0)
        mover.drive_joint(fid, fur.open_position if opening else 0.0)
        for link in links:
            c.setCollisionFilterPair(self.scene.agent_body, fur.body, -1, link, 1)
        self.state.furniture[fid].open = opening

    def _toggle(self, sg: Subgoal, on_motion, hooks) -> Outcome:
        typ, turning_on = sg.object, sg.action == "ToggleOn"
        if not rules.is_toggleable(typ) or not self.furniture_of(typ):
            return self._fail(sg, R.NOT_TOGGLEABLE, f"a {typ} cannot be switched on or off")
        inst, mover, fail = self._arrive_at_furniture(sg, on_motion, hooks, clear_of_door=False)
        if fail:
            return fail
        st = self.state
        fs = st.furniture[inst]
        if turning_on and fs.on:
            return self._fail(sg, R.ALREADY_ON, f"{inst} is already on", inst)
        if not turning_on and not fs.on:
            return self._fail(sg, R.ALREADY_OFF, f"{inst} is already off", inst)
        if turning_on and rules.is_openable(typ) and fs.open:
            return self._fail(sg, R.DOOR_OPEN, f"{inst} cannot run with its door open", inst)
        fs.on = turning_on
        self.scene.set_indicator(inst, turning_on)
        st.touched.add(inst)
        if turning_on and typ == "Microwave":
            for oid in st.descendants(inst):
                o = st.objects[oid]
                if rules.is_sliced_piece(o.type) or o.type in rules.HEATABLE:
                    o.hot, o.cold = True, False
                    st.heated.add(oid)
                    st.touched.add(oid)
        if turning_on and typ == "Faucet":
            basin = self.serves(inst)
            for oid in st.descendants(basin) if basin else []:
                o = st.objects[oid]
                o.dirty = False
                self.scene.set_color(oid, self.scene.display_rgba(oid, False))
                if o.type in rules.CLEANABLE:
                    st.cleaned.add(oid)
                st.touched.add(oid)
        mover.emit(force=True)
        return self._ok(sg, f"switched {inst} {'on' if turning_on else 'off'}", inst)

    def _slice(self, sg: Subgoal, on_motion, hooks) -> Outcome:
        typ = sg.object
        if rules.is_sliced_piece(typ):
            return self._fail(sg, R.ALREADY_SLICED, f"a {typ} is already sliced")
        if not rules.is_sliceable(typ):
            return self._fail(sg, R.NOT_SLICEABLE, f"a {typ} cannot be sliced")
        inst = self.select_object(typ, slicing=True)
        if inst is None:
            if any(o.sliced for o in self.state.objects.values() if o.type == typ):
                return self._fail(sg, R.ALREADY_SLICED, f"every {typ} is already sliced")
            return self._fail(sg, R.NOT_VISIBLE, f"no {typ} is left to slice")
        mover, fail = self._arrive_at_object(sg, inst, on_motion, hooks)
        if fail:
            return fail
        st = self.state
        if st.held is None or st.objects[st.held].type not in rules.KNIVES:
            return self._fail(sg, R.NO_KNIFE, "slicing needs a Knife or ButterKnife in hand", inst)
        fail = self._check_object_at_hand(sg, inst)
        if fail:
            return fail
        if st.objects[inst].sliced:
            return self._fail(sg, R.ALREADY_SLICED, f"{inst} is already sliced", inst)
        self.slice_in_place(mover, inst)
        return self._ok(sg, f"sliced {inst}", inst)

    def slice_in_place(self, mover: Mover, inst: str) -> None:
        st, sc, c = self.state, self.scene, self.scene.client
        src = st.objects[inst]
        pos, quat = c.getBasePositionAndOrientation(sc.objects[inst].body)
        pieces = sorted(pid for pid, info in sc.objects.items() if info.source == inst)
        for pid in pieces:
            info = sc.objects[pid]
            ppos, pquat = c.multiplyTransforms(pos, quat, info.piece_offset.tolist(), [0, 0, 0, 1])
            sc.set_pose(pid, ppos, pquat)
            p = st.objects[pid]
            p.active, p.parent, p.region = True, src.parent, src.region
            p.dirty, p.hot, p.cold = src.dirty, src.hot, src.cold
            sc.set_color(pid, sc.display_rgba(pid, p.dirty))
            st.touched.add(pid)
        src.active, src.sliced, src.parent, src.region = False, True, None, None
        sc.park(inst)
        st.touched.add(inst)
        self.sync_physics()
        if pieces and st.objects[pieces[0]].parent in sc.furniture:
            rels = {pid: mover.riders(pid) for pid in pieces}
            for pid in pieces:
                sc.set_dynamic(pid, True)
            for _ in range(12):
                sc.step(1)
                mover.advance(1.0 / 240.0)
            for pid in pieces:
                sc.set_dynamic(pid, False)
                sc.client.resetBaseVelocity(sc.objects[pid].body, [0, 0, 0], [0, 0, 0])
                mover.follow(pid, rels[pid])
        mover.emit(force=True)
