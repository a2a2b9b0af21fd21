"""``KitchenWorld``: the household scene behind the core :class:`~workbench.core.world.World` protocol.

Mental model: a world is *built once* from a scene file (pybullet bodies for every furniture
piece, object, pre-cut slice and the agent, all in one private ``DIRECT`` client) and *reset by
seed*: the seed draws each object's receptacle from its candidates, its spot and yaw, and the
agent's start pose; the same seed gives the same placements and a byte-identical first frame.
``execute`` runs one subgoal through the controller (navigation + ALFRED preconditions + rule
side effects), ``observe`` renders the head camera and derives detections from its pixels,
``snapshot``/``restore`` are exact (pybullet state plus the logical state).

Use::

    world = load_world("kitchen-v1", seed=3)
    world.execute(Subgoal(action="Pickup", object="Apple"))
    obs = world.observe()

Several worlds can live in one process; each owns its client. A world is not thread-safe: one
runner thread should own it.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from workbench.core.errors import ConfigError, SceneFileError
from workbench.core.types import (
    HOUSEHOLD_ACTIONS,
    Goal,
    GoalReport,
    ObjectState,
    Observation,
    Vocabulary,
)
from workbench.sim import articulated, meshes
from workbench.sim.bullet_world import BulletWorld, Snapshot
from workbench.sim.goals import View, evaluate_goal
from workbench.sim.household import placement, rules
from workbench.sim.household.camera import EgoCamera
from workbench.sim.household.controller import Controller
from workbench.sim.household.floor_grid import FloorGrid
from workbench.sim.household.motion import Mover
from workbench.sim.household.navigation import NavGrid
from workbench.sim.household.scene import KitchenScene, quat_yaw
from workbench.sim.household.schema import SceneSpec
from workbench.sim.state import FurnState, ObjState, WorldState
from workbench.sim.viewer import JointInfo, MeshPart

AT_SPOT = 0.1
"""How near its recorded ``at`` a free spot must be for an object to take it in the first pass
of a reset (see :meth:`KitchenWorld.reset`)."""

RESETS_KEPT = 4
"""How many resets (by seed) a world keeps to restore."""

LAYOUT_TRIES = 8
"""How many layouts a reset draws, in turn, before it gives up on one that leaves no room for an
object (a hand-made room's pillows drawn onto the seats in a crowding order)."""


class KitchenWorld(BulletWorld):
    """A household world built from a scene spec (see the module docstring)."""

    spec: SceneSpec
    scene: KitchenScene
    controller: Controller
    kind = "household"
    floor_plan: Any = None
    """The :class:`~workbench.sim.household.floorplan.BuiltRoom` a floor plan world was built
    from (``None`` for a hand-made scene)."""

    def __init__(self, spec: SceneSpec, *, width: int = 320, height: int = 240) -> None:
        super().__init__(spec, width, height)
        self.scene = KitchenScene(spec)
        self.camera = EgoCamera(self.scene, width, height)
        self.grid = NavGrid(self.scene)
        self.floor_grid = FloorGrid(self.scene) if spec.floor is not None else None
        self.controller = Controller(self.scene, self.camera, self.grid, self.floor_grid)
        self._resets: dict[int, tuple[int, WorldState]] = {}
        """Seed -> the pybullet state and world state a reset with it left (the last few)."""

    # ------------------------------------------------------------------ protocol

    @property
    def state(self) -> WorldState:
        return self.controller.state

    def vocabulary(self) -> Vocabulary:
        sc = self.scene
        present = {f.type for f in sc.furniture.values()} | {o.type for o in sc.objects.values()}
        return Vocabulary(
            scene=self.scene_id,
            actions=list(HOUSEHOLD_ACTIONS),
            object_types=sorted(present),
            receptacle_types=sorted(t for t in present if rules.is_receptacle(t)),
            openable_types=sorted(t for t in present if rules.is_openable(t)),
            toggleable_types=sorted(t for t in present if rules.is_toggleable(t)),
            sliceable_types=sorted(t for t in present if rules.is_sliceable(t)),
            pickupable_types=sorted(t for t in present if rules.is_pickupable(t)),
            rules=self.spec.rules_text(),
            kind=self.kind,
        )

    def reset(self, seed: int) -> None:
        """Re-initialise by seed: placements, dirt, agent start pose; clears armed failures.

        A reset is a function of the seed, so the last few are kept and a seed reset again
        (the annotations of one ALFRED trial) is restored, not laid out anew."""
        sc = self.scene
        kept = self._resets.get(int(seed))
        if kept is not None:
            sc.client.restoreState(kept[0])
            self.controller.state = kept[1].copy()
            self.controller.reset_physics_config()
            return
        for attempt in range(LAYOUT_TRIES):
            # a drawn layout that leaves no room for an object is drawn again, from a stream
            # of its own (the first is the seed's own stream)
            rng = np.random.default_rng(int(seed) if attempt == 0 else [int(seed), attempt])
            try:
                self._lay_out(int(seed), rng)
                break
            except SceneFileError:
                if attempt == LAYOUT_TRIES - 1:
                    raise
        if len(self._resets) >= RESETS_KEPT:
            old_state, _ = self._resets.pop(next(iter(self._resets)))
            sc.client.removeState(old_state)
        self._resets[int(seed)] = (sc.client.saveState(), self.state.copy())

    def _lay_out(self, seed: int, rng: np.random.Generator) -> None:
        """Objects, dirt and the agent laid out afresh from ``rng`` (raises
        :class:`SceneFileError` when an object finds no room)."""
        sc = self.scene
        sc.client.restoreState(sc.pristine)
        rnd = self.spec.randomisation
        st = WorldState(seed=seed)
        for oid, info in sc.objects.items():
            dirty = False
            if info.spec is not None and info.type in rules.CLEANABLE:
                dirty = info.spec.dirty or bool(rng.random() < rnd.dirty_probability)
            st.objects[oid] = ObjState(oid, info.type, active=info.source is None, dirty=dirty)
        for f in self.spec.furniture:
            st.furniture[f.id or ""] = FurnState(open=f.initial.open, on=f.initial.on)
        self.controller.state = st
        self.controller.reset_physics_config()
        for fid, fs in st.furniture.items():
            fur = sc.furniture[fid]
            sc.set_joint(fid, fur.open_position if fs.open else 0.0)
        # a recorded start whose spot is free is taken first, before an object that finds its
        # own spot taken is put beside it (and onto another's)
        placed = {
            oid
            for oid, info in sc.objects.items()
            if info.spec is not None
            and info.spec.at is not None
            and self._place_at(oid, placement.base_yaw(sc, oid), within=AT_SPOT)
        }
        for oid, info in sc.objects.items():
            if info.spec is not None and oid not in placed:
                self._place_initial(oid, rng)
        self._place_agent(rng)
        st.walked = [st.agent[:2]]
        self.controller.sync_physics()

    def _candidates(self, oid: str) -> tuple[list[str], list[float]]:
        spec = self.scene.objects[oid].spec
        assert spec is not None
        ids: list[str] = []
        weights: list[float] = []
        for k, c in enumerate(spec.candidates):
            w = spec.weights[k] if spec.weights else 1.0
            insts = [c] if c in self.scene.furniture else self.controller.furniture_of(c)
            for i in insts:
                ids.append(i)
                weights.append(w / len(insts))
        return ids, weights

    def _place_at(self, oid: str, yaw: float, within: float | None = None) -> bool:
        """A recorded start: the free spot nearest ``at`` on the first candidate (only on it,
        and only a spot within ``within`` of ``at``, when that is given)."""
        sc, st = self.scene, self.state
        spec = sc.objects[oid].spec
        assert spec is not None and spec.at is not None
        ids, _ = self._candidates(oid)
        at = np.asarray(spec.at, dtype=float)
        for owner in ids[:1] if within is not None else ids:
            regs = list(placement.regions_of(sc, owner))
            base = sc.furniture[owner].origin[2] if owner in sc.furniture else 0.0
            regs.sort(key=lambda r: (round(abs(base + r.center[2] - at[2]), 3), r.name))
            for r in regs:
                spot = placement.find_spot(sc, st, r, oid, yaw, prefer_xy=at[:2])
                if spot is not None and (
                    within is None or math.dist(spot.position[:2], at[:2]) <= within
                ):
                    sc.set_pose(oid, spot.position, spot.orientation)
                    st.objects[oid].parent, st.objects[oid].region = owner, r.name
                    return True
        return False

    def _place_initial(self, oid: str, rng: np.random.Generator) -> None:
        sc, st = self.scene, self.state
        spec = sc.objects[oid].spec
        if spec is not None and spec.at is not None:
            if self._place_at(oid, placement.base_yaw(sc, oid)):
                return
            if spec.optional:
                st.objects[oid].active = False
                sc.park(oid)
                return
            raise SceneFileError(f"{self.spec.path}: no room for {oid} where it starts")
        ids, weights = self._candidates(oid)
        w = np.asarray(weights, dtype=float) / sum(weights)
        order = [int(k) for k in rng.choice(len(ids), size=len(ids), replace=False, p=w)]
        lo, hi = self.spec.randomisation.object_yaw_deg
        jitter = math.radians(float(rng.uniform(lo, hi)))
        yaw = placement.base_yaw(sc, oid) + jitter
        for k in order:
            regs = list(placement.regions_of(sc, ids[k]))
            if not regs:
                continue
            start = int(rng.integers(len(regs)))
            for r in regs[start:] + regs[:start]:
                # in a bin, at the middle of its bottom: where it shows over any of its walls
                spot = placement.find_spot(sc, st, r, oid, yaw, rng=None if r.walled else rng)
                if spot is not None:
                    sc.set_pose(oid, spot.position, spot.orientation)
                    st.objects[oid].parent, st.objects[oid].region = ids[k], r.name
                    return
        if self.scene.objects[oid].spec.optional:  # type: ignore[union-attr]
            st.objects[oid].active = False
            sc.park(oid)
            return
        raise SceneFileError(f"{self.spec.path}: no room for {oid} in any of its candidates {ids}")

    def _place_agent(self, rng: np.random.Generator) -> None:
        rs = self.spec.randomisation.agent_start
        free, _ = self.grid.free()
        xy = None
        if self.floor_grid is not None:  # on the cell nearest the start the spec gives
            k = self.floor_grid.start_cell(np.array([np.mean(rs.x), np.mean(rs.y)]))
            if k is not None:
                xy = self.floor_grid.points[k].copy()
        for _ in range(0 if xy is not None else 200):
            cand = np.array([rng.uniform(*rs.x), rng.uniform(*rs.y)])
            i, j = self.grid.cell(cand)
            if free[j, i]:
                xy = cand
                break
        if xy is None:
            near = self.grid.nearest_free(np.array([np.mean(rs.x), np.mean(rs.y)]), free)
            if near is None:
                raise SceneFileError(f"{self.spec.path}: no free floor for the agent to start on")
            xy = self.grid.center(near)
        yaw = math.radians(float(rng.uniform(*rs.yaw_deg)))
        st = self.state
        st.agent = (float(xy[0]), float(xy[1]), yaw)
        self.scene.set_agent(*st.agent)
        h = self.spec.agent.camera_height
        eye = np.array([xy[0] + 0.22 * math.cos(yaw), xy[1] + 0.22 * math.sin(yaw), h])
        st.gaze = tuple((eye + 2.0 * np.array([math.cos(yaw), math.sin(yaw), -0.35])).tolist())

    def path_length(self) -> int | None:
        """ALFRED low-level actions so far (:mod:`workbench.sim.household.alfred_actions`)."""
        return self.state.path_length

    def segmentation(self, camera: str | None = None) -> tuple[EgoCamera, np.ndarray]:
        _, seg = self.camera.render(self.state)
        return self.camera, seg

    def observe(self) -> Observation:
        rgb, seg = self.camera.render(self.state)
        return Observation(
            step=self.state.step, rgb=rgb.copy(), detections=self.camera.detections(seg, self.state)
        )

    def object_states(self, touched_only: bool = False) -> list[ObjectState]:
        st, sc = self.state, self.scene
        out = []
        for fid in sorted(sc.furniture):
            if touched_only and fid not in st.touched:
                continue
            typ = sc.furniture[fid].type
            fs = st.furniture[fid]
            out.append(
                ObjectState(
                    id=fid,
                    type=typ,
                    open=fs.open if rules.is_openable(typ) else None,
                    on=fs.on if rules.is_toggleable(typ) else None,
                )
            )
        for oid in sorted(st.objects):
            o = st.objects[oid]
            if not o.active or (touched_only and oid not in st.touched):
                continue
            piece = rules.is_sliced_piece(o.type)
            out.append(
                ObjectState(
                    id=oid,
                    type=o.type,
                    parent=self.controller.type_of(o.parent) if o.parent else None,
                    sliced=True if piece else (o.sliced if rules.is_sliceable(o.type) else None),
                    hot=o.hot if o.type in rules.HEATABLE else None,
                    cold=o.cold if o.type in rules.COOLABLE else None,
                    clean=(not o.dirty) if o.type in rules.CLEANABLE else None,
                    held=o.held,
                    open=o.open if rules.is_openable(o.type) else None,
                )
            )
        return out

    def evaluate(self, goal: Goal) -> GoalReport:
        sc = self.scene
        types = {fid: f.type for fid, f in sc.furniture.items()} | {
            oid: o.type for oid, o in sc.objects.items()
        }
        xy = {fid: (float(f.origin[0]), float(f.origin[1])) for fid, f in sc.furniture.items()}
        return evaluate_goal(View(self.state, types, xy), goal)

    def _restore(self, snap: Snapshot) -> None:
        self.scene.client.restoreState(snap.state_id)
        self.controller.state = snap.state.copy()
        self.controller.reset_physics_config()

    # ------------------------------------------------------------------ scenario set-up

    def place_object(self, instance: str, receptacle: str) -> None:
        """Move an object instantly into/onto a receptacle instance (scenario set-up and tests).

        Raises:
            ConfigError: unknown ids, a receptacle that does not accept the type, or no room.
        """
        sc, st = self.scene, self.state
        if instance not in st.objects or not st.objects[instance].active:
            raise ConfigError(f"no object {instance!r} in play")
        if receptacle not in sc.furniture and receptacle not in sc.objects:
            raise ConfigError(f"no receptacle {receptacle!r}")
        rtype = self.controller.type_of(receptacle)
        if not rules.accepts(rtype, st.objects[instance].type):
            raise ConfigError(f"a {rtype} does not accept a {st.objects[instance].type}")
        if st.held == instance:
            raise ConfigError(f"{instance} is held")
        spot = self.controller.find_spot(receptacle, instance)
        if spot is None:
            raise ConfigError(f"no room for {instance} in {receptacle}")
        self.controller.place(Mover(sc, st, None, None), instance, spot, receptacle)

    def set_open(self, furniture: str, open_: bool) -> None:
        """Open or close a door/drawer instantly, without rule side effects (set-up and tests)."""
        if furniture not in self.scene.furniture or self.scene.furniture[furniture].joint is None:
            raise ConfigError(f"{furniture!r} has no door or drawer")
        fur = self.scene.furniture[furniture]
        mover = Mover(self.scene, self.state, None, None)
        self.state.furniture[furniture].open = open_
        mover.drive_joint(furniture, fur.open_position if open_ else 0.0)

    # ------------------------------------------------------------------ for viewers

    def meshes(self) -> list[MeshPart]:
        """Every mesh with its current pose and colour (objects, one part per colour; furniture
        links; the agent; the room).

        The trimesh objects are built once and shared between calls: copy one before changing it.
        Poses of objects and the agent then follow ``MotionFrame.bodies``; furniture links follow
        ``MotionFrame.joints`` through :meth:`articulations`.
        """
        sc, st, c = self.scene, self.state, self.scene.client
        out: list[MeshPart] = []
        for fid in sorted(sc.furniture):
            fur = sc.furniture[fid]
            fs = st.furniture[fid]
            for link in fur.model.links:
                pos, quat = sc.link_pose(fur.body, fur.links[link.name])
                ind = fur.model.indicator
                key = (fid, link.name)
                if key not in self._link_meshes:
                    self._link_meshes[key] = articulated.link_meshes(link)
                for mesh, rgba in self._link_meshes[key]:
                    if ind is not None and ind[0] == link.name:
                        rgba = ind[1] if fs.on else ind[2]
                    out.append(
                        MeshPart(fid, fur.type, link.name, mesh, rgba, tuple(pos), tuple(quat))
                    )
        for oid in sorted(sc.objects):
            info = sc.objects[oid]
            pos, quat = c.getBasePositionAndOrientation(info.body)
            colours = [(info.mesh, sc.display_rgba(oid, st.objects[oid].dirty)), *info.accents]
            for mesh, rgba in colours:
                out.append(
                    MeshPart(
                        oid,
                        info.type,
                        "base",
                        mesh,
                        rgba,
                        tuple(pos),
                        tuple(quat),
                        visible=st.objects[oid].active,
                    )
                )
        pos, quat = c.getBasePositionAndOrientation(sc.agent_body)
        out.append(
            MeshPart(
                "agent", "Agent", "base", sc.agent_mesh, sc.agent_rgba, tuple(pos), tuple(quat)
            )
        )
        room = self.spec.room
        for body in sc.static_bodies:
            (lo, hi) = c.getAABB(body)
            size = np.asarray(hi) - np.asarray(lo)
            centre = (np.asarray(hi) + np.asarray(lo)) / 2
            rgb = room.floor_color if body == sc.floor else room.wall_color
            out.append(
                MeshPart(
                    "room",
                    "Floor" if body == sc.floor else "Wall",
                    "base",
                    meshes.box(tuple(size)),
                    meshes.rgba(rgb),
                    tuple(centre.tolist()),
                    quat_yaw(0.0),
                )
            )
        return out

    def articulations(self) -> list[JointInfo]:
        out = []
        for fid in sorted(self.scene.furniture):
            for j in self.scene.furniture[fid].model.joints:
                out.append(
                    JointInfo(
                        fid, j.name, j.kind, j.parent, j.child, j.origin, j.axis, j.lower, j.upper
                    )
                )
        return out
