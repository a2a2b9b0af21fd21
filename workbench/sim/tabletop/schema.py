"""The tabletop scene file format (``kind: tabletop``): a table, a UR5e, fixed pieces, objects.

A tabletop scene file names its table, the robot's base pose, the two cameras, the fixed pieces
on the table (lidded boxes, a drawer unit, a plate: ``furniture``), the graspable objects
(blocks, cups, a ball: ``objects``) and what a seed randomises. Loading goes through
:func:`workbench.sim.household.schema.load_scene_file`, which hands files with ``kind: tabletop`` to
:func:`validate`; unknown keys and bad values are :class:`SceneFileError` naming the field.

World frame: the robot's base stands at ``robot.position`` on the table top, facing +y; the
workspace is the ring sector in front of it where objects are placed.
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, PrivateAttr, ValidationError

from workbench.core.errors import SceneFileError

Positive = Annotated[float, Field(gt=0)]
Unit = Annotated[float, Field(ge=0, le=1)]
RGB = tuple[Unit, Unit, Unit]

COLOURS: dict[str, tuple[float, float, float]] = {
    "Red": (0.86, 0.14, 0.12),
    "Blue": (0.14, 0.32, 0.86),
    "Green": (0.14, 0.64, 0.22),
    "Yellow": (0.96, 0.8, 0.1),
}
"""The colour words of the type names and their RGB."""

FURNITURE_MODELS = ("box", "drawer", "plate")
OBJECT_MODELS = ("block", "cup", "ball")
MODEL_OF: dict[str, str] = {
    **{f"{c}Block": "block" for c in COLOURS},
    **{f"{c}Cup": "cup" for c in COLOURS},
    **{f"{c}Box": "box" for c in COLOURS},
    "Drawer": "drawer",
    "Plate": "plate",
    "Ball": "ball",
}
"""Every tabletop type and the model it is built as."""


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class TableSpec(_Strict):
    size: tuple[Positive, Positive] = (1.5, 1.05)
    """Top extent ``(x, y)``."""
    center: tuple[float, float] = (0.0, 0.33)
    """Centre of the top in world xy."""
    height: Positive = 0.75
    """World z of the top surface."""
    color: RGB = (0.74, 0.62, 0.47)


class RobotSpec(_Strict):
    position: tuple[float, float] = (0.0, -0.08)
    """Base position on the table top (world xy)."""
    yaw_deg: float = 90.0
    """World yaw of the URDF root (the arm's zero pan direction); 90 faces the workspace (+y)."""
    rest_tcp: tuple[float, float, float] = (0.0, 0.2, 0.42)
    """Where the tool waits between subgoals, relative to the base, pointing down."""


class CameraSpec(_Strict):
    eye: tuple[float, float, float] = (0.0, 0.86, 2.1)
    target: tuple[float, float, float] = (0.0, 0.3, 0.75)
    fov_deg: Positive = 50.0


class WristCameraSpec(_Strict):
    fov_deg: Positive = 75.0


class CamerasSpec(_Strict):
    overview: CameraSpec = Field(default_factory=CameraSpec)
    wrist: WristCameraSpec = Field(default_factory=WristCameraSpec)


class PieceSpec(_Strict):
    """A fixed piece: a lidded box, the drawer unit or the plate."""

    type: str
    id: str | None = None
    color: RGB | None = None
    """Override of the type's colour."""


class ObjectSpec(_Strict):
    """A graspable object: a block, a cup or the ball."""

    type: str
    id: str | None = None
    color: RGB | None = None


class RandomisationSpec(_Strict):
    workspace_radius: tuple[Positive, Positive] = (0.34, 0.7)
    """Distances from the robot base that object centres are drawn from."""
    workspace_angle_deg: Positive = 62.0
    """Half-angle of the workspace sector either side of +y."""
    open_probability: Unit = 0.5
    """Chance each lid (and the drawer) starts open."""
    yaw_jitter_deg: float = Field(20.0, ge=0, le=180)
    """Objects' yaw jitter; fixed pieces face the robot and jitter by a third of it."""
    gap: Positive = 0.03
    """Minimum free distance between footprints."""


class TabletopSceneSpec(_Strict):
    """A whole tabletop scene file."""

    kind: Literal["tabletop"]
    id: str
    description: str
    rules: list[str] = Field(min_length=1)
    table: TableSpec = Field(default_factory=TableSpec)
    robot: RobotSpec = Field(default_factory=RobotSpec)
    cameras: CamerasSpec = Field(default_factory=CamerasSpec)
    furniture: list[PieceSpec] = Field(min_length=1)
    objects: list[ObjectSpec] = Field(min_length=1)
    randomisation: RandomisationSpec = Field(default_factory=RandomisationSpec)

    _path: Path | None = PrivateAttr(default=None)

    @property
    def path(self) -> Path | None:
        return self._path

    def rules_text(self) -> str:
        return "\n".join(f"- {r}" for r in self.rules)

    @property
    def workspace_half_angle(self) -> float:
        return math.radians(self.randomisation.workspace_angle_deg)


def colour_of(type_name: str) -> str | None:
    """``RedBlock`` → ``Red``; ``None`` for uncoloured types."""
    return next((c for c in COLOURS if type_name.startswith(c)), None)


def _loc(loc: tuple[Any, ...]) -> str:
    out = ""
    for part in loc:
        out += f"[{part}]" if isinstance(part, int) else ("." if out else "") + str(part)
    return out or "(top level)"


def validate(data: dict[str, Any], path: Path) -> TabletopSceneSpec:
    """Validate a parsed tabletop scene file; a problem is a :class:`SceneFileError`."""
    try:
        spec = TabletopSceneSpec.model_validate(data)
    except ValidationError as e:
        parts = []
        for err in e.errors()[:4]:
            where = _loc(tuple(err["loc"]))
            if err["type"] == "extra_forbidden":
                parts.append(f"field '{where}': unknown field")
            elif err["type"] == "missing":
                parts.append(f"field '{where}': required field is missing")
            else:
                parts.append(f"field '{where}': {err['msg']} (got {err.get('input')!r})")
        raise SceneFileError(f"{path}: {'; '.join(parts)}") from None
    spec._path = path
    seen: dict[str, str] = {}
    for group, items, allowed in (
        ("furniture", spec.furniture, FURNITURE_MODELS),
        ("objects", spec.objects, OBJECT_MODELS),
    ):
        for i, item in enumerate(items):
            where = f"{group}[{i}]"
            model = MODEL_OF.get(item.type)
            if model is None or model not in allowed:
                known = ", ".join(t for t, m in MODEL_OF.items() if m in allowed)
                raise SceneFileError(
                    f"{path}: field '{where}.type': {item.type!r} is not a tabletop "
                    f"{group} type (known: {known})"
                )
            if item.id is None:
                n = 1
                while f"{item.type}_{n}" in seen:
                    n += 1
                item.id = f"{item.type}_{n}"
            if not re.match(r"^[A-Za-z][A-Za-z0-9]*_[0-9]+$", item.id):
                raise SceneFileError(
                    f"{path}: field '{where}.id': {item.id!r} is not of the form <Type>_<n>"
                )
            if item.id in seen:
                raise SceneFileError(
                    f"{path}: field '{where}.id': duplicate id {item.id!r} (also {seen[item.id]})"
                )
            seen[item.id] = where
    lo, hi = spec.randomisation.workspace_radius
    if lo >= hi:
        raise SceneFileError(
            f"{path}: field 'randomisation.workspace_radius': [{lo}, {hi}] has its low end "
            "not below its high end"
        )
    return spec


__all__ = ["COLOURS", "MODEL_OF", "TabletopSceneSpec", "colour_of", "validate"]
