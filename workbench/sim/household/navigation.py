"""Free-floor navigation: a 2-D occupancy grid, a standing-pose chooser and A*.

The grid rasterises every colliding furniture part at its current pose (so an open door or an
extended drawer is an obstacle) and inflates it by the agent's radius plus a clearance; the walls
are obstacles too. Door and drawer *sweeps* (the floor a door passes through) are kept separately:
before an Open or Close the agent must stand outside the sweep of that door, so the door never
swings into it.

A standing pose is chosen among the free cells connected to the agent: close to a preferred
viewing distance that depends on the target's height (low cabinets are looked into from further
back), in front of the furniture when the target is enclosed, within reach, and not far from
where the agent already is. The path is A* (8-connected, no corner cutting), shortened by
line-of-sight.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass

import cv2
import numpy as np

from workbench.sim.household.scene import KitchenScene

SQRT2 = math.sqrt(2.0)
HEAD_OFFSET = 0.22
"""The head camera sits this far ahead of the body axis."""


@dataclass(frozen=True)
class GoalRequest:
    target_xy: np.ndarray
    target_z: float
    front: np.ndarray | None = None
    """Unit vector out of the front face, when the agent should stand in front of it."""
    forbid: str | None = None
    """A furniture id whose door sweep the agent must stay out of."""
    reach: float = 1.5
    view_min: float = 0.0
    """Least horizontal camera-to-target distance from which the target shows under the lip of
    the shelf or top above it (0 when nothing hangs over it)."""
    view_max: float = math.inf
    """Largest such distance from which it shows over a rim in front of it (a drawer's front)."""


def articulation_key(scene: KitchenScene) -> tuple:
    """Every door's and drawer's position (to cache what depends on them)."""
    return tuple(
        round(scene.joint_position(fid), 2)
        for fid, f in sorted(scene.furniture.items())
        if f.joint is not None
    )


def standing_cost(
    points: np.ndarray, req: GoalRequest, camera_h: float, here: np.ndarray
) -> np.ndarray:
    """How badly each of ``points`` (n, 2) serves as where to stand for ``req``: off the
    viewing distance the target's height asks for (or outside its ``view_min``..``view_max``),
    not in front of an enclosing piece, out of reach, far from ``here``."""
    dx, dy = points[:, 0] - req.target_xy[0], points[:, 1] - req.target_xy[1]
    dist = np.hypot(dx, dy)
    cam = dist - HEAD_OFFSET
    want = float(np.clip(0.7 * (camera_h - req.target_z), 0.35, 1.0))
    if req.view_min > 0:
        want = max(want, req.view_min + 0.08)
    if req.view_max < math.inf:
        want = max(0.3, min(want, req.view_max - 0.08))
    cost = np.abs(cam - want) + 1.0 * (cam < req.view_min) + 1.0 * (cam > req.view_max)
    if req.front is not None:
        cosang = (dx * req.front[0] + dy * req.front[1]) / np.maximum(dist, 1e-6)
        cost += (1.2 if req.view_min > 0 else 0.6) * (1.0 - cosang)
    cost += 3.0 * (dist > req.reach - 0.05)
    cost += 0.03 * np.linalg.norm(points - np.asarray(here, dtype=float), axis=1)
    return np.round(cost, 6)


class NavGrid:
    """Occupancy grid of one scene; cached per articulation state."""

    def __init__(self, scene: KitchenScene) -> None:
        self.scene = scene
        a = scene.spec.agent
        room = scene.spec.room
        self.res = a.grid
        self.nx = int(math.ceil(room.width / self.res))
        self.ny = int(math.ceil(room.depth / self.res))
        self.inflate = a.radius + a.clearance
        k = int(math.ceil(self.inflate / self.res))
        self.kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * k + 1, 2 * k + 1))
        ii, jj = np.meshgrid(np.arange(self.nx), np.arange(self.ny))
        self.cx = (ii + 0.5) * self.res
        self.cy = (jj + 0.5) * self.res
        self.border = (
            (self.cx < self.inflate)
            | (self.cy < self.inflate)
            | (self.cx > room.width - self.inflate)
            | (self.cy > room.depth - self.inflate)
        )
        self._cache: dict[tuple, tuple[np.ndarray, np.ndarray]] = {}
        self.sweeps = {
            fid: self._inflate(self._raster(f.sweeps))
            for fid, f in scene.furniture.items()
            if f.sweeps
        }

    def _raster(self, polys: list[np.ndarray]) -> np.ndarray:
        mask = np.zeros((self.ny, self.nx), dtype=np.uint8)
        for poly in polys:
            pts = np.round((np.asarray(poly) / self.res - 0.5) * 16).astype(np.int32)
            cv2.fillConvexPoly(mask, pts.reshape(-1, 1, 2), 1, lineType=cv2.LINE_8, shift=4)
        return mask

    def _inflate(self, mask: np.ndarray) -> np.ndarray:
        return cv2.dilate(mask, self.kernel) > 0

    def free(self) -> tuple[np.ndarray, np.ndarray]:
        """(free mask, connected-component labels) for the current door/drawer positions."""
        key = articulation_key(self.scene)
        hit = self._cache.get(key)
        if hit is None:
            polys = []
            for fid in self.scene.furniture:
                polys.extend(corners for corners, _, _ in self.scene.part_boxes(fid))
            occ = self._inflate(self._raster(polys)) | self.border
            free = ~occ
            _, labels = cv2.connectedComponents(free.astype(np.uint8), connectivity=8)
            hit = (free, labels)
            if len(self._cache) > 64:
                self._cache.clear()
            self._cache[key] = hit
        return hit

    def cell(self, xy) -> tuple[int, int]:
        i = min(max(int(xy[0] / self.res), 0), self.nx - 1)
        j = min(max(int(xy[1] / self.res), 0), self.ny - 1)
        return i, j

    def center(self, cell: tuple[int, int]) -> np.ndarray:
        return np.array([(cell[0] + 0.5) * self.res, (cell[1] + 0.5) * self.res])

    def nearest_free(self, xy, free: np.ndarray) -> tuple[int, int] | None:
        fi, fj = np.nonzero(free.T)
        if len(fi) == 0:
            return None
        d = (self.cx[fj, fi] - xy[0]) ** 2 + (self.cy[fj, fi] - xy[1]) ** 2
        k = int(np.argmin(d))
        return int(fi[k]), int(fj[k])

    def choose_goal(
        self, start: tuple[int, int], req: GoalRequest, camera_h: float
    ) -> tuple[int, int] | None:
        free, labels = self.free()
        allowed = free & (labels == labels[start[1], start[0]])
        if req.forbid is not None and req.forbid in self.sweeps:
            allowed &= ~self.sweeps[req.forbid]
        jj, ii = np.nonzero(allowed)
        if len(ii) == 0:
            return None
        points = np.stack([self.cx[jj, ii], self.cy[jj, ii]], axis=1)
        cost = standing_cost(points, req, camera_h, self.center(start))
        k = int(np.lexsort((ii, jj, cost))[0])
        return int(ii[k]), int(jj[k])

    def astar(self, start: tuple[int, int], goal: tuple[int, int]) -> list[tuple[int, int]] | None:
        free, _ = self.free()
        nx = self.nx
        if start == goal:
            return [start]
        gi, gj = goal
        g = {start: 0.0}
        came: dict[tuple[int, int], tuple[int, int]] = {}
        heap = [(0.0, 0, start)]
        tick = 0
        closed = set()
        moves = [
            (1, 0, 1.0),
            (-1, 0, 1.0),
            (0, 1, 1.0),
            (0, -1, 1.0),
            (1, 1, SQRT2),
            (1, -1, SQRT2),
            (-1, 1, SQRT2),
            (-1, -1, SQRT2),
        ]
        while heap:
            _, _, cur = heapq.heappop(heap)
            if cur == goal:
                path = [cur]
                while cur in came:
                    cur = came[cur]
                    path.append(cur)
                return path[::-1]
            if cur in closed:
                continue
            closed.add(cur)
            ci, cj = cur
            gc = g[cur]
            for di, dj, w in moves:
                ni, nj = ci + di, cj + dj
                if not (0 <= ni < nx and 0 <= nj < self.ny) or not free[nj, ni]:
                    continue
                if di and dj and not (free[cj, ni] and free[nj, ci]):
                    continue
                nb = (ni, nj)
                ng = gc + w
                if ng < g.get(nb, math.inf) - 1e-12:
                    g[nb] = ng
                    came[nb] = cur
                    ax, ay = abs(ni - gi), abs(nj - gj)
                    h = max(ax, ay) + (SQRT2 - 1.0) * min(ax, ay)
                    tick += 1
                    heapq.heappush(heap, (ng + h, tick, nb))
        return None

    def line_free(self, a: np.ndarray, b: np.ndarray) -> bool:
        free, _ = self.free()
        n = max(2, int(np.linalg.norm(b - a) / (self.res * 0.5)) + 1)
        for t in np.linspace(0.0, 1.0, n):
            i, j = self.cell(a + (b - a) * t)
            if not free[j, i]:
                return False
        return True

    def waypoints(self, path: list[tuple[int, int]], start_xy: np.ndarray) -> list[np.ndarray]:
        """Shorten a cell path by line of sight; returns world xy points after the start."""
        pts = [self.center(c) for c in path]
        if not pts:
            return []
        out: list[np.ndarray] = []
        cur = np.asarray(start_xy, dtype=float)
        k = 0
        while k < len(pts) - 1:
            far = k + 1
            for m in range(len(pts) - 1, k, -1):
                if self.line_free(cur, pts[m]):
                    far = m
                    break
            out.append(pts[far])
            cur = pts[far]
            k = far
        if not out:
            out.append(pts[-1])
        return out
