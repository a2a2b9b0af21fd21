"""What the controller asks of the world before it acts: which instance, where, seen from where.

Instance choice (ALFRED types to instance ids), containment (is an object shut in a closed
cabinet?), free spots on receptacles, the camera distances from which something inside a cabinet
or drawer can be seen, and whether the target shows in the head camera's frame.
"""

from __future__ import annotations

import math

import numpy as np

from workbench.sim.household import placement, rules
from workbench.sim.household.camera import EgoCamera
from workbench.sim.household.scene import KitchenScene, Region
from workbench.sim.state import WorldState

FRONTLESS_MODELS = ("table", "bin", "ottoman", "bed")
"""Furniture one may approach from any side."""


class SceneQueries:
    """Read-only questions about one scene in its current logical state."""

    def __init__(self, scene: KitchenScene, camera: EgoCamera, state: WorldState) -> None:
        self.scene = scene
        self.camera = camera
        self.state = state
        self.types: set[str] = {f.type for f in scene.furniture.values()} | {
            o.type for o in scene.objects.values()
        }

    def region(self, owner: str, name: str | None) -> Region | None:
        for reg in placement.regions_of(self.scene, owner):
            if reg.name == name:
                return reg
        return None

    def type_of(self, iid: str) -> str:
        if iid in self.scene.furniture:
            return self.scene.furniture[iid].type
        return self.scene.objects[iid].type

    def agent_xy(self) -> np.ndarray:
        return np.array(self.state.agent[:2])

    def object_point(self, oid: str) -> np.ndarray:
        return np.asarray(
            self.scene.client.getBasePositionAndOrientation(self.scene.objects[oid].body)[0]
        )

    def horizontal_distance(self, point: np.ndarray) -> float:
        return float(np.hypot(*(np.asarray(point[:2]) - self.agent_xy())))

    def enclosed(self, oid: str) -> bool:
        """Inside a closed openable container (directly or via a movable receptacle)."""
        cur = oid
        for _ in range(8):
            o = self.state.objects[cur]
            if o.parent is None:
                return False
            if o.parent in self.scene.furniture:
                reg = self.region(o.parent, o.region)
                fur = self.scene.furniture[o.parent]
                return bool(
                    reg is not None
                    and reg.inside
                    and rules.is_openable(fur.type)
                    and not self.state.furniture[o.parent].open
                )
            cur = o.parent
        return False

    def root_furniture(self, oid: str) -> str | None:
        return self.root_region(oid)[0]

    def root_region(self, oid: str) -> tuple[str | None, str | None]:
        """The furniture (and its region) that ultimately holds an object."""
        cur = oid
        for _ in range(8):
            o = self.state.objects[cur]
            if o.parent is None:
                return None, None
            if o.parent in self.scene.furniture:
                return o.parent, o.region
            cur = o.parent
        return None, None

    def view_range(
        self, point: np.ndarray, fid: str | None, region: str | None
    ) -> tuple[float, float]:
        """Camera distances (horizontal) from which ``point`` in ``fid`` can be seen.

        Inside a cabinet or fridge the line of sight must pass under the shelf or top above the
        opening (a minimum distance); in a drawer it must pass over the drawer's front panel
        (a maximum distance).
        """
        reg = self.region(fid, region) if fid else None
        if reg is None or not (reg.inside or reg.walled):
            return 0.0, math.inf
        fur = self.scene.furniture[fid]
        cam_h = self.scene.spec.agent.camera_height
        local_x = float(np.dot(np.asarray(point[:2]) - fur.origin[:2], fur.forward))
        z = float(point[2])
        if reg.link != -1 or reg.walled:
            top = float(self.scene.client.getAABB(fur.body, reg.link)[1][2])
            e = fur.spec.size[1] / 2 + self.scene.joint_position(fid) - local_x
            if top <= z or e <= 0:
                return 0.0, math.inf
            return 0.0, e * (cam_h - z) / (top - z)
        if reg.clearance is None:
            return 0.0, math.inf
        origin, _ = self.scene.region_frame(reg)
        z_open = float(origin[2]) + reg.clearance + 0.01
        if z >= z_open - 0.02 or z_open >= cam_h:
            return 0.0, math.inf
        # the line of sight from the eye to the point passes under the lip at the front: the
        # eye is at least delta * (eye - z) / (lip - z) away from the point, horizontally
        delta = max(0.0, fur.spec.size[1] / 2 - local_x)
        return delta * (cam_h - z) / (z_open - z), math.inf

    def front_of(self, fid: str | None) -> np.ndarray | None:
        if fid is None:
            return None
        fur = self.scene.furniture[fid]
        return None if fur.spec.model in FRONTLESS_MODELS else fur.forward

    def active_objects(self, typ: str) -> list[str]:
        return sorted(oid for oid, o in self.state.objects.items() if o.active and o.type == typ)

    def furniture_of(self, typ: str) -> list[str]:
        return sorted(fid for fid, f in self.scene.furniture.items() if f.type == typ)

    def nearest(self, ids: list[str], point_of) -> str | None:
        if not ids:
            return None
        return min(ids, key=lambda i: (round(self.horizontal_distance(point_of(i)), 6), i))

    def select_object(self, typ: str, slicing: bool = False) -> str | None:
        """Choose the instance a Pickup or Slice of ``typ`` acts on.

        Order: not the instance of this type that was just put down (Pick Two picks a second
        one; a Slice takes that very one: it was put there to be cut), for a Pickup one lying
        on the receptacle a Put just found no room on (clearing it), not one the agent came
        to and could not see with nothing shut around it, not enclosed in a closed container,
        the receptacle something was just put into (Stack picks up that mug), inside the
        container just opened ("open the fridge, take the apple"), in the receptacle an object
        of this type was last put into ("rinse the soap, then pick it up"), not one the agent
        went to and could not see or reach, nearest.
        """
        cands = [o for o in self.active_objects(typ) if not self.state.objects[o].held]
        if not cands:
            return None
        lp = self.state.last_put
        just_put = lp[1] if lp is not None and lp[0] == typ else None
        filled = lp[1] if lp is not None else None
        opened = self.state.just_opened
        crowded = None if slicing else self.state.crowded
        went = self.state.put_into.get(typ)

        def key(o: str):
            put_there = just_put is not None and self.state.objects[o].parent == just_put
            return (
                put_there != slicing,
                crowded is not None and self.state.objects[o].parent != crowded,
                o in self.state.hidden,
                self.enclosed(o),
                o != filled,
                opened is not None and self.root_furniture(o) != opened,
                went is not None
                and went not in (self.state.objects[o].parent, self.root_furniture(o)),
                o in self.state.unseen or o in self.state.unreached,
                round(self.horizontal_distance(self.object_point(o)), 6),
                o,
            )

        return min(cands, key=key)

    def has_room(self, owner: str, oid: str) -> bool:
        return self.find_spot(owner, oid) is not None

    def fits_somewhere(self, owner: str, oid: str) -> bool:
        for reg in placement.regions_of(self.scene, owner):
            for yaw in self._yaws(oid):
                hx, hy, h = placement.footprint(self.scene, oid, yaw)
                if placement.fits(reg, hx, hy, h):
                    return True
        return False

    def _yaws(self, oid: str) -> list[float]:
        y0 = placement.base_yaw(self.scene, oid)
        return [y0, y0 + math.pi / 2]

    def find_spot(self, owner: str, oid: str) -> placement.Spot | None:
        eye_z = self.scene.spec.agent.camera_height
        for reg in placement.ordered_regions(self.scene, owner, eye_z):
            prefer = self.scene.region_frame(reg)[0][:2] if reg.walled else self.agent_xy()
            for yaw in self._yaws(oid):
                spot = placement.find_spot(
                    self.scene,
                    self.state,
                    reg,
                    oid,
                    yaw,
                    prefer_xy=prefer,
                    exclude=set(self.state.descendants(oid)),
                )
                if spot is not None:
                    return spot
        return None

    def receptacle_point(self, owner: str, oid: str | None) -> tuple[np.ndarray, str | None]:
        """Where to look when putting ``oid`` into ``owner``, and the region that is."""
        if owner in self.scene.objects:
            return self.object_point(owner), None
        fur = self.scene.furniture[owner]
        regs = placement.ordered_regions(self.scene, owner, self.scene.spec.agent.camera_height)
        if not regs:
            return fur.interact_point, None
        reg = regs[0]
        if oid is not None:
            spot = self.find_spot(owner, oid)
            if spot is not None:
                reg = spot.region
            else:
                for r in regs:
                    if any(
                        placement.fits(r, *placement.footprint(self.scene, oid, y))
                        for y in self._yaws(oid)
                    ):
                        reg = r
                        break
        origin, _ = self.scene.region_frame(reg)
        return origin, reg.name

    def went_into_before(self, held: str | None) -> str | None:
        """The receptacle instance an object of ``held``'s type was last put into, if any."""
        return self.state.put_into.get(self.state.objects[held].type) if held else None

    def select_receptacle(self, rtype: str, held: str | None) -> str | None:
        exclude = {held, *self.state.descendants(held)} if held else set()
        cands = [f for f in self.furniture_of(rtype)]
        cands += [o for o in self.active_objects(rtype) if o not in exclude]
        if not cands:
            return None

        before = self.went_into_before(held)

        def key(r: str):
            is_obj = r in self.scene.objects
            closed = (not is_obj) and rules.is_openable(rtype) and not self.state.furniture[r].open
            room = held is not None and self.has_room(r, held) if not closed else False
            point = self.object_point(r) if is_obj else self.receptacle_point(r, held)[0]
            return (
                is_obj and self.enclosed(r),
                closed,
                not room,
                r != before,
                r in self.state.unreached,
                round(self.horizontal_distance(point), 6),
                r,
            )

        return min(cands, key=key)

    def visible(self, instance: str) -> bool:
        """Enough pixels of the instance in the head camera's view of it (segmentation buffer)."""
        return self.camera.target_pixels(self.state, instance) >= self.camera.min_pixels
