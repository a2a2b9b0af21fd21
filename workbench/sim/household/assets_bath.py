"""Models of the movable things of ALFRED's bathrooms, and the kitchen's glass bottle.

Towels and cloths, soap, bottles, paper rolls, a plunger, a toilet brush and a candle, built as
:mod:`workbench.sim.household.assets_home` describes: real-world sizes, the usual colours, the
telling parts (a roll's cardboard core, a pump, a trigger head) as accents in their own colour,
and a flat bottom to rest on.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import trimesh

from workbench.sim.household.asset_types import (
    BLACK,
    BRASS,
    RGB,
    SILVER,
    WHITE,
    Accents,
    ObjectAsset,
    finish,
)
from workbench.sim.meshes import (
    box,
    concat,
    cylinder,
    extrude_xz,
    flatten_below,
    lay_level,
    revolve,
    ring,
    rotated,
    superellipsoid,
)

CARDBOARD_CORE: RGB = (0.68, 0.52, 0.34)
HOLE: RGB = (0.18, 0.14, 0.1)
Y_AXIS = (0.0, 1.0, 0.0)

# ----------------------------------------------------------------------------- parts


def _arc(cx: float, cz: float, r: float, a0: float, a1: float, n: int) -> list[tuple[float, float]]:
    return [(cx + r * math.cos(a), cz + r * math.sin(a)) for a in np.linspace(a0, a1, n)]


def _folded(length: float, width: float, thickness: float) -> trimesh.Trimesh:
    """A folded cloth: a slab along x with the fold rounded at +x."""
    r = thickness / 2
    pts = [(-length / 2, 0.0)]
    pts += _arc(length / 2 - r, r, r, -math.pi / 2, math.pi / 2, 7)
    pts.append((-length / 2, thickness))
    return extrude_xz(pts, -width / 2, width / 2)


def _cloth(
    type_: str, size: tuple[float, float, float], rgb: RGB, band: RGB, layers: int, mass: float
) -> ObjectAsset:
    """A folded textile: bands across it near the open end, and its layers seen at that end."""
    length, width, thick = size
    accents: Accents = []
    for x in (-0.36 * length, -0.28 * length):
        accents.append(
            (box((0.05 * length, width + 0.002, thick + 0.001), (x, 0, (thick + 0.001) / 2)), band)
        )
    edge = tuple(c * 0.75 for c in rgb)
    for k in range(1, layers):
        z = thick * k / layers
        accents.append((box((0.002, width * 0.98, 0.0025), (-length / 2 - 0.0005, 0, z)), edge))
    return finish(type_, _folded(length, width, thick), rgb, mass=mass, accents=accents)


def _roll(type_: str, radius: float, height: float, core: float, mass: float) -> ObjectAsset:
    """A paper roll standing on end: the cardboard core at the top, a loose sheet down its side."""
    paper = cylinder(radius, height, (0, 0, height / 2), sections=20)
    accents: Accents = [
        (cylinder(core, 0.002, (0, 0, height + 0.0005), sections=14), CARDBOARD_CORE),
        (cylinder(core * 0.8, 0.002, (0, 0, height + 0.001), sections=14), HOLE),
        (
            box((0.002, 0.7 * radius, 0.55 * height), (radius + 0.0006, 0, 0.35 * height)),
            (0.86, 0.86, 0.83),
        ),
    ]
    return finish(type_, paper, (0.97, 0.97, 0.95), mass=mass, accents=accents)


# ----------------------------------------------------------------------------- bathroom


def _candle() -> ObjectAsset:
    """A white taper candle in a brass candlestick."""
    holder = revolve(
        [
            (0, 0),
            (0.045, 0),
            (0.045, 0.006),
            (0.018, 0.014),
            (0.011, 0.04),
            (0.022, 0.048),
            (0.024, 0.056),
            (0, 0.056),
        ],
        16,
    )
    wax = cylinder(0.011, 0.17, (0, 0, 0.056 + 0.085), sections=12)
    wick = box((0.002, 0.002, 0.012), (0, 0, 0.056 + 0.17 + 0.005))
    return finish(
        "Candle", wax, (0.97, 0.95, 0.88), mass=0.3, accents=[(holder, BRASS), (wick, BLACK)]
    )


def _glass_bottle() -> ObjectAsset:
    prof = [
        (0, 0), (0.036, 0), (0.037, 0.006), (0.037, 0.15), (0.03, 0.18), (0.014, 0.205),
        (0.012, 0.232), (0.0135, 0.238), (0, 0.238),
    ]  # fmt: skip
    accents: Accents = [
        (cylinder(0.0105, 0.02, (0, 0, 0.245), sections=10), (0.66, 0.48, 0.3)),
        (ring(0.0362, 0.0385, 0.06, (0, 0, 0.085), sections=16), (0.93, 0.9, 0.8)),
    ]
    return finish("Glassbottle", revolve(prof, 16), (0.55, 0.78, 0.72), mass=0.5, accents=accents)


def _plunger() -> ObjectAsset:
    cup = revolve(
        [
            (0, 0),
            (0.068, 0),
            (0.066, 0.02),
            (0.055, 0.045),
            (0.03, 0.062),
            (0.014, 0.068),
            (0, 0.068),
        ],
        16,
    )
    handle = cylinder(0.011, 0.4, (0, 0, 0.26), sections=10)
    return finish(
        "Plunger", cup, (0.72, 0.1, 0.08), mass=0.4, accents=[(handle, (0.72, 0.54, 0.34))]
    )


def _scrub_brush() -> ObjectAsset:
    """A toilet brush lying down: a bristle head at the end of a long plastic handle."""
    head = revolve([(0, 0), (0.03, 0), (0.04, 0.015), (0.04, 0.075), (0.03, 0.09), (0, 0.09)], 10)
    handle = revolve([(0, 0.11), (0.011, 0.11), (0.011, 0.37), (0.009, 0.38), (0, 0.38)], 10)
    stem = revolve([(0, 0.085), (0.005, 0.085), (0.005, 0.115), (0, 0.115)], 10)
    lay_level([handle, head, stem], 10)
    accents: Accents = [(head, (0.93, 0.93, 0.9)), (stem, SILVER)]
    return finish("ScrubBrush", handle, (0.2, 0.42, 0.78), mass=0.2, accents=accents)


def _soap_bar() -> ObjectAsset:
    m = flatten_below(superellipsoid((0.045, 0.03, 0.016), 0.6, 0.6), -0.011)
    return finish("SoapBar", m, (0.94, 0.74, 0.8), smooth=True, mass=0.1)


def _soap_bottle() -> ObjectAsset:
    """A pump bottle of liquid soap: an oval body with a label, a white pump."""
    body = revolve(
        [(0, 0), (0.036, 0), (0.038, 0.01), (0.038, 0.12), (0.03, 0.14), (0.014, 0.15), (0, 0.15)],
        16,
    )
    body.apply_scale((1, 0.72, 1))
    label = ring(0.0375, 0.0395, 0.06, (0, 0, 0.07), sections=16)
    label.apply_scale((1, 0.72, 1))
    pump = [
        cylinder(0.015, 0.014, (0, 0, 0.156), sections=12),
        cylinder(0.005, 0.03, (0, 0, 0.176), sections=8),
        box((0.024, 0.014, 0.012), (0.004, 0, 0.195)),
        box((0.03, 0.007, 0.006), (0.028, 0, 0.197)),
    ]
    accents: Accents = [(label, (0.95, 0.95, 0.9)), (concat(pump), WHITE)]
    return finish("SoapBottle", body, (0.38, 0.72, 0.48), mass=0.35, accents=accents)


def _spray_bottle() -> ObjectAsset:
    """A spray bottle of cleaner: an oval blue body, a white trigger head with its nozzle."""
    body = revolve(
        [(0, 0), (0.042, 0), (0.044, 0.01), (0.044, 0.15), (0.03, 0.175), (0.016, 0.19), (0, 0.19)],
        18,
    )
    body.apply_scale((1, 0.72, 1))
    head_xz = [
        (-0.025, 0.205),
        (0.02, 0.205),
        (0.06, 0.232),
        (0.06, 0.252),
        (-0.02, 0.262),
        (-0.03, 0.248),
    ]
    head = [
        cylinder(0.018, 0.02, (0, 0, 0.2), sections=12),
        extrude_xz(head_xz, -0.013, 0.013),
        rotated(box((0.009, 0.016, 0.048), (0.035, 0, 0.205)), 0.25, Y_AXIS, (0.035, 0, 0.23)),
    ]
    nozzle = box((0.008, 0.014, 0.014), (0.063, 0, 0.242))
    accents: Accents = [(concat(head), WHITE), (nozzle, (0.15, 0.15, 0.17))]
    return finish("SprayBottle", body, (0.45, 0.72, 0.92), mass=0.5, accents=accents)


BATH_BUILDERS: dict[str, Callable[[], ObjectAsset]] = {
    "Candle": _candle,
    "Cloth": lambda: _cloth(
        "Cloth", (0.16, 0.14, 0.01), (0.88, 0.42, 0.5), (0.7, 0.26, 0.34), 2, 0.05
    ),
    "Glassbottle": _glass_bottle,
    "HandTowel": lambda: _cloth(
        "HandTowel", (0.22, 0.15, 0.026), (0.28, 0.6, 0.64), WHITE, 2, 0.15
    ),
    "PaperTowelRoll": lambda: _roll("PaperTowelRoll", 0.058, 0.27, 0.022, 0.2),
    "Plunger": _plunger,
    "ScrubBrush": _scrub_brush,
    "SoapBar": _soap_bar,
    "SoapBottle": _soap_bottle,
    "SprayBottle": _spray_bottle,
    "ToiletPaper": lambda: _roll("ToiletPaper", 0.055, 0.1, 0.022, 0.1),
    "Towel": lambda: _cloth(
        "Towel", (0.32, 0.22, 0.06), (0.93, 0.91, 0.85), (0.3, 0.45, 0.7), 3, 0.5
    ),
}
"""The pickupable types of bathrooms that the kitchen does not have, and the glass bottle."""
