"""What the kitchen and the tabletop scenes build the same way in their pybullet clients.

A private ``DIRECT`` client with the shared physics settings, yaw quaternions, the link and joint
indices of a URDF body generated from a :class:`~workbench.sim.household.furniture.FurnitureModel`, and the
lookup table from body ids to instance indices that turns a segmentation buffer into instances.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import math

import numpy as np

from workbench.sim._pybullet import BulletClient, native_stdout_silenced, p

DT = 1.0 / 240.0


def quat_yaw(yaw: float) -> tuple[float, float, float, float]:
    return (0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))


def yaw_of(quat) -> float:
    x, y, z, w = quat
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def new_client() -> BulletClient:
    """A quiet ``DIRECT`` client with gravity, the 240 Hz step and deterministic contacts."""
    with native_stdout_silenced():
        client = BulletClient(connection_mode=p.DIRECT)
    client.setGravity(0, 0, -9.81)
    client.setTimeStep(DT)
    client.setPhysicsEngineParameter(numSolverIterations=20, deterministicOverlappingPairs=1)
    return client


def _libc_trim():
    name = ctypes.util.find_library("c")
    if name is None:
        return None
    try:
        return ctypes.CDLL(name).malloc_trim
    except (OSError, AttributeError):  # not glibc
        return None


_TRIM = _libc_trim()


def release_freed_memory() -> None:
    """Hand the memory a closed client freed back to the system (glibc keeps freed blocks in
    its heap, where a long evaluation's many rooms would fragment it); nothing elsewhere."""
    if _TRIM is not None:
        _TRIM(0)


def urdf_links(
    client: BulletClient, body: int, articulation: str | None
) -> tuple[dict[str, int], int | None]:
    """Link name -> link index (``base``: -1) of a loaded body, and the index of the joint named
    ``articulation`` (``None`` without one)."""
    links = {"base": -1}
    joint = None
    for j in range(client.getNumJoints(body)):
        info = client.getJointInfo(body, j)
        links[info[12].decode()] = j
        if articulation and info[1].decode() == articulation:
            joint = j
    return links, joint


def instance_lut(body_instance: dict[int, str], size: int) -> tuple[list[str], np.ndarray]:
    """The sorted instance ids, and per body id (``size`` entries) the index of its instance
    among them (``-1`` for a body of no instance)."""
    instance_ids = sorted(set(body_instance.values()))
    index = {iid: k for k, iid in enumerate(instance_ids)}
    lut = np.full(size, -1, dtype=np.int64)
    for body, iid in body_instance.items():
        lut[body] = index[iid]
    return instance_ids, lut


__all__ = [
    "DT",
    "instance_lut",
    "new_client",
    "quat_yaw",
    "release_freed_memory",
    "urdf_links",
    "yaw_of",
]
