"""Walking on a floor of cells, as ALFRED's agent does: stand on a cell, move to a neighbour,
turn in quarter turns.

A floor plan's spec lists the cells of ALFRED's reachable grid (``floor``, 0.25 m apart). A
cell is usable while the agent's body fits there: no colliding part below its head comes nearer
than its radius (an open door or a pulled-out drawer takes cells away until it is closed again).
Two neighbours are joined when the body also fits half way between them. A route is the
fewest ALFRED actions (a move is one, a quarter turn one) from where the agent stands and faces;
the place to go is the interaction pose ALFRED gives for a receptacle (``stand``) when it is
usable, out of the door's way and the target shows from it, else the usable cell that views
the target best (the occupancy grid's preferences: a distance for the target's height, in front
of an enclosing piece, within reach, not far) from which the target shows in the head camera,
trying only cells within reach.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Callable

import numpy as np

from workbench.sim.household.navigation import GoalRequest, articulation_key, standing_cost
from workbench.sim.household.scene import KitchenScene

MARGIN = 0.005
"""How much more than its radius the body keeps from any part (metres)."""

DIRS = ((1, 0), (0, 1), (-1, 0), (0, -1))
"""The four headings, counter-clockwise from world +x."""

SEEN_TRIES = 16
"""How many of the best-placed cells within reach are tried, in order, for one the target
shows from."""


def polygon_distance(points: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Distance from each of ``points`` (n, 2) to the convex polygon ``poly`` (k, 2); 0 inside."""
    d = np.full(len(points), np.inf)
    inside = np.ones(len(points), dtype=bool)
    centre = poly.mean(axis=0)
    for k in range(len(poly)):
        a, b = poly[k], poly[(k + 1) % len(poly)]
        ab = b - a
        t = np.clip(((points - a) @ ab) / max(float(ab @ ab), 1e-12), 0.0, 1.0)
        d = np.minimum(d, np.linalg.norm(points - (a + t[:, None] * ab), axis=1))
        normal = np.array([ab[1], -ab[0]])
        side = np.sign((centre - a) @ normal)
        inside &= ((points - a) @ normal) * side >= -1e-9
    d[inside] = 0.0
    return d


class FloorGrid:
    """The cells of one scene's ``floor``; usability cached per articulation state."""

    def __init__(self, scene: KitchenScene) -> None:
        floor = scene.spec.floor
        assert floor is not None
        self.scene = scene
        self.step = float(floor.step)
        self.points = np.array(floor.cells, dtype=float).reshape(-1, 2)
        base = self.points[0]
        keys = np.round((self.points - base) / self.step).astype(int)
        self._index = {(int(i), int(j)): k for k, (i, j) in enumerate(keys)}
        self.neighbours = np.full((len(self.points), 4), -1, dtype=int)
        for k, (i, j) in enumerate(keys):
            for d, (di, dj) in enumerate(DIRS):
                self.neighbours[k, d] = self._index.get((int(i) + di, int(j) + dj), -1)
        mids = []
        for k in range(len(self.points)):
            for d in range(4):
                n = self.neighbours[k, d]
                mids.append((self.points[k] + self.points[n]) / 2 if n >= 0 else self.points[k])
        self._mids = np.array(mids).reshape(-1, 2)
        self._cache: dict[tuple, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}
        self._sweeps: dict[str, np.ndarray] = {}
        self._pieces: dict[tuple[str, float | None], np.ndarray] = {}

    # ------------------------------------------------------------------ usability

    def _piece_blocks(self, fid: str, points: np.ndarray, r: float) -> np.ndarray:
        """Which of ``points`` come nearer than ``r`` to a colliding part of furniture ``fid``
        below the agent's head (cached per piece and its door's or drawer's position: a piece
        that did not move is not measured again)."""
        sc = self.scene
        joint = round(sc.joint_position(fid), 2) if sc.furniture[fid].joint is not None else None
        key = (fid, joint)
        hit = self._pieces.get(key)
        if hit is None:
            head = sc.spec.agent.height
            hit = np.zeros(len(points), dtype=bool)
            for corners, z0, _ in sc.part_boxes(fid):
                if z0 >= head:
                    continue
                lo, hi = corners.min(axis=0) - r, corners.max(axis=0) + r
                near = np.nonzero(np.all((points >= lo) & (points <= hi), axis=1))[0]
                if len(near):
                    hit[near] |= polygon_distance(points[near], corners) < r
            if joint is not None and sum(1 for k in self._pieces if k[0] == fid) > 8:
                for k in [k for k in self._pieces if k[0] == fid]:
                    del self._pieces[k]
            self._pieces[key] = hit
        return hit

    def usable(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(cell usable, edge usable (n, 4), component label or -1)`` for the current door
        and drawer positions."""
        key = articulation_key(self.scene)
        hit = self._cache.get(key)
        if hit is None:
            r = self.scene.spec.agent.radius + MARGIN
            n = len(self.points)
            points = np.concatenate([self.points, self._mids])
            clear = np.ones(len(points), dtype=bool)
            for fid in self.scene.furniture:
                clear &= ~self._piece_blocks(fid, points, r)
            ok, mid_ok = clear[:n], clear[n:].reshape(-1, 4)
            nb = self.neighbours
            edge = (nb >= 0) & mid_ok & ok[:, None] & ok[np.maximum(nb, 0)]
            labels = np.full(len(self.points), -1, dtype=int)
            for s in range(len(self.points)):
                if not ok[s] or labels[s] >= 0:
                    continue
                labels[s] = s
                todo = [s]
                while todo:
                    k = todo.pop()
                    for d in range(4):
                        n = int(nb[k, d])
                        if edge[k, d] and labels[n] < 0:
                            labels[n] = s
                            todo.append(n)
            hit = (ok, edge, labels)
            if len(self._cache) > 64:
                self._cache.clear()
            self._cache[key] = hit
        return hit

    def sweep_cells(self, fid: str) -> np.ndarray:
        """Cells the body would be hit on by furniture ``fid``'s doors or drawers as they move."""
        hit = self._sweeps.get(fid)
        if hit is None:
            r = self.scene.spec.agent.radius + MARGIN
            d = np.full(len(self.points), np.inf)
            for poly in self.scene.furniture[fid].sweeps:
                d = np.minimum(d, polygon_distance(self.points, np.asarray(poly, dtype=float)))
            hit = d < r
            self._sweeps[fid] = hit
        return hit

    def nearest(self, xy: np.ndarray, among: np.ndarray | None = None) -> int | None:
        """The usable cell nearest ``xy`` (of ``among``, a mask, if given)."""
        ok, _, _ = self.usable()
        mask = ok if among is None else ok & among
        idx = np.nonzero(mask)[0]
        if len(idx) == 0:
            return None
        d = np.linalg.norm(self.points[idx] - np.asarray(xy, dtype=float)[:2], axis=1)
        return int(idx[int(np.argmin(d))])

    def start_cell(self, xy: np.ndarray) -> int | None:
        """Where an agent put down at ``xy`` stands: the nearest usable cell of a part of the
        floor that leads somewhere (a quarter of the usable cells or more), not a cell that
        the built furniture cut off."""
        ok, _, labels = self.usable()
        if not ok.any():
            return None
        names, counts = np.unique(labels[ok], return_counts=True)
        big = names[counts >= 0.25 * ok.sum()]
        return self.nearest(xy, np.isin(labels, big))

    # ------------------------------------------------------------------ where to go

    def choose(
        self,
        start: int,
        req: GoalRequest,
        camera_h: float,
        stand: tuple[float, float] | None = None,
        sees: Callable[[np.ndarray], bool] | None = None,
    ) -> int | None:
        """The cell to walk to for ``req`` (see the module docstring)."""
        ok, _, labels = self.usable()
        allowed = ok & (labels == labels[start])
        if req.forbid is not None and req.forbid in self.scene.furniture:
            allowed &= ~self.sweep_cells(req.forbid)
        idx = np.nonzero(allowed)[0]
        if len(idx) == 0:
            return None
        posed = None
        if stand is not None:
            k = self.nearest(np.asarray(stand), allowed)
            if k is not None and np.linalg.norm(self.points[k] - np.asarray(stand)) < 0.13:
                dist = float(np.linalg.norm(self.points[k] - req.target_xy))
                if dist <= req.reach - 0.05:
                    posed = k
                    if sees is None or sees(self.points[k]):
                        return k
        cost = standing_cost(self.points[idx], req, camera_h, self.points[start])
        order = idx[np.lexsort((idx, cost))]
        if sees is not None:
            near = np.linalg.norm(self.points[order] - req.target_xy, axis=1) <= req.reach
            for k in order[near][:SEEN_TRIES]:
                if int(k) != posed and sees(self.points[int(k)]):
                    return int(k)
        return posed if posed is not None else int(order[0])

    # ------------------------------------------------------------------ how to get there

    def route(self, start: int, heading: float, goal: int) -> list[int] | None:
        """The cells from ``start`` (facing ``heading``, radians) to ``goal`` with the fewest
        moves and quarter turns; ``None`` if ``goal`` cannot be reached."""
        if start == goal:
            return [start]
        _, edge, _ = self.usable()
        d0 = int(round(heading / (math.pi / 2))) % 4
        best = {(start, d0): 0}
        came: dict[tuple[int, int], tuple[int, int]] = {}
        heap = [(0, start, d0)]
        while heap:
            cost, k, d = heapq.heappop(heap)
            if k == goal:
                path = [k]
                state = (k, d)
                while state in came:
                    state = came[state]
                    if state[0] != path[-1]:
                        path.append(state[0])
                return path[::-1]
            if cost > best.get((k, d), math.inf):
                continue
            steps = [((k, (d + 1) % 4), 1), ((k, (d + 3) % 4), 1)]
            if edge[k, d]:
                steps.append(((int(self.neighbours[k, d]), d), 1))
            for state, w in steps:
                if cost + w < best.get(state, math.inf):
                    best[state] = cost + w
                    came[state] = (k, d)
                    heapq.heappush(heap, (cost + w, state[0], state[1]))
        return None

    def waypoints(self, cells: list[int]) -> list[np.ndarray]:
        """Every cell of a route after the first (the path drawn follows the grid; between
        cells of one heading the agent walks on without turning)."""
        return [self.points[k].copy() for k in cells[1:]]


__all__ = ["SEEN_TRIES", "FloorGrid", "polygon_distance"]
