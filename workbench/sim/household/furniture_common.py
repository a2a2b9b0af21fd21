"""Region helpers the furniture builder modules share.

:mod:`workbench.sim.household.furniture` (kitchen pieces and appliances) includes the builders of
:mod:`workbench.sim.household.furniture_home` (living room, bedroom and bathroom pieces); both need
these, so they live here and neither module imports the other's private names.
"""

from __future__ import annotations

from workbench.sim.articulated import RegionModel
from workbench.sim.household.schema import FurnitureSpec, RegionSpec


def regions_from_spec(specs: list[RegionSpec]) -> list[RegionModel]:
    """The regions a scene file lists for a piece, as models."""
    return [
        RegionModel(
            r.name,
            r.link,
            r.center,
            r.size,
            r.clearance,
            r.inside,
            r.max_items,
            r.overhang,
            r.walled,
        )
        for r in specs
    ]


def top_region(spec: FurnitureSpec, z: float, margin: float) -> list[RegionModel]:
    """The scene file's regions, or one ``top`` region at height ``z`` inset by ``margin``."""
    if spec.regions is not None:
        return regions_from_spec(spec.regions)
    w, d, _ = spec.size
    return [
        RegionModel(
            "top", "base", (0.0, 0.0, z), (d - 2 * margin, w - 2 * margin), None, False, None, False
        )
    ]
