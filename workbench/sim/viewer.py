"""What a world shows a viewer that never touches pybullet: meshes, joints, robots.

Every scene kind describes itself with these: :class:`MeshPart` for each mesh with its current
pose and colour, :class:`JointInfo` for each door, drawer or lid joint (a viewer poses links from
``MotionFrame.joints``), and :class:`RobotView` for a robot drawn from its URDF. :class:`Viewable`
is the protocol the live session reads them through.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol

import trimesh


@dataclass
class MeshPart:
    """One mesh of the scene for a viewer that does not touch pybullet."""

    instance: str
    """Instance id (``Apple_1``, ``Fridge_1``), ``agent``, or ``room``."""
    type: str
    link: str
    """Link name for furniture (``base``, ``door``, ``drawer``, ``indicator`` ...), else ``base``."""
    mesh: trimesh.Trimesh
    """Geometry in the link (or body) frame."""
    rgba: tuple[float, float, float, float]
    """Current colour (dirt tint, indicator on/off; alpha 0 means hidden)."""
    position: tuple[float, float, float]
    orientation: tuple[float, float, float, float]
    """Current world pose of the link/body frame (quaternion xyzw)."""
    visible: bool = True
    """False for parked bodies (pieces not yet sliced, sliced-away wholes, removed objects)."""


@dataclass(frozen=True)
class JointInfo:
    """A door or drawer joint, so a viewer can pose links from ``MotionFrame.joints``."""

    instance: str
    name: str
    kind: str
    parent_link: str
    child_link: str
    origin: tuple[float, float, float]
    """Joint origin in the parent link frame (no rotation)."""
    axis: tuple[float, float, float]
    lower: float
    upper: float


@dataclass
class RobotView:
    """A robot for a viewer: its URDF and where it stands, and its joint angles now."""

    instance: str
    """The key of its joint angles in ``MotionFrame.joints`` (``"ur5e"``)."""
    urdf: Path
    """The generated URDF; its mesh paths are relative to its directory."""
    position: tuple[float, float, float]
    orientation: tuple[float, float, float, float]
    """The URDF root's world pose (quaternion xyzw); Menagerie's 180° base yaw is included."""
    joints: dict[str, float] = field(default_factory=dict)
    """Joint name (as in the URDF) -> position."""
    joint_names: tuple[str, ...] = ()


class Viewable(Protocol):
    """A world that describes itself for viewers (every registered scene kind's world does)."""

    scene_id: str

    def meshes(self) -> list[MeshPart]:
        """Every mesh part with its current pose, colour and visibility."""
        ...

    def articulations(self) -> list[JointInfo]:
        """The door, drawer and lid joints."""
        ...

    def robots(self) -> list[RobotView]:
        """The robots drawn from a URDF (none for a scene with an agent body)."""
        ...

    def camera_names(self) -> tuple[str, ...]:
        """The cameras the world can render, the planner's first."""
        ...


__all__ = ["JointInfo", "MeshPart", "RobotView", "Viewable"]
