"""Models of the movable things of ALFRED's living rooms and bedrooms.

ALFRED's rooms other than the kitchen hold 33 pickupable types the kitchen does not; this module
builds the living room's and bedroom's (remotes, laptops, pillows, boxes, bats ...) and
:mod:`workbench.sim.household.assets_bath` the bathroom's. Each is built like the kitchen's
objects in :mod:`workbench.sim.household.assets`: trimesh primitives at real-world sizes in
metres, in a body frame centred on the bounding box. A person should tell each apart in the
agent's 320x240 frame, so each has the colours such a thing usually has, and the parts that tell
it apart (a remote's buttons, a laptop's lighter lid, a box's open flaps) are accents in their
own colour.

Collision is the convex hull of the whole object and its centre of mass is the body origin, so
every model rests on a flat bottom in its rest pose: round things are cut flat, and things that
lie on their side (a bat, a pencil) have flat facets and are tilted to lie level on them.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import trimesh

from workbench.sim.household.asset_types import (
    BLACK,
    BRASS,
    SILVER,
    Accents,
    ContainerRegion,
    ObjectAsset,
    finish,
)
from workbench.sim.meshes import (
    box,
    concat,
    cylinder,
    ellipsoid,
    extrude_xz,
    faces_above,
    flat_bar,
    flatten_below,
    lay_level,
    lying_rod,
    prism,
    revolve,
    ring,
    rod,
    rotated,
    superellipsoid,
)

Y_AXIS = (0.0, 1.0, 0.0)

# ----------------------------------------------------------------------------- parts


def _hands(x: float, z: float, r: float, sign: float) -> list[trimesh.Trimesh]:
    """Clock hands at ten past ten on a face at height ``z`` facing ``sign * x``."""
    t = 0.0015
    return [
        rotated(
            box((t, 0.07 * r, 0.8 * r), (x + sign * t, 0, z + 0.35 * r)), 0.35, (1, 0, 0), (x, 0, z)
        ),
        rotated(
            box((t, 0.07 * r, 0.6 * r), (x + sign * t, 0, z + 0.26 * r)), -1.9, (1, 0, 0), (x, 0, z)
        ),
    ]


def _key(angle: float, length: float) -> list[trimesh.Trimesh]:
    """A key lying flat, its head at the ring and its blade pointing away at ``angle``."""
    t = 0.0028
    parts = [
        cylinder(0.011, t, (0.026, 0, t / 2), sections=12),
        box((length, 0.007, t), (0.035 + length / 2, 0, t / 2)),
    ]
    for k in range(3):
        parts.append(box((0.004, 0.004, t), (0.045 + k * 0.009, -0.005, t / 2)))
    for m in parts:
        rotated(m, angle, (0, 0, 1))
    return parts


# ----------------------------------------------------------------------------- living room


def _alarm_clock() -> ObjectAsset:
    r, depth, cz = 0.05, 0.045, 0.066
    body = rotated(cylinder(r, depth, (0, 0, 0), sections=20), math.pi / 2, Y_AXIS)
    body.apply_translation((0, 0, cz))
    bell = [(0, 0), (0.025, 0), (0.023, 0.012), (0.016, 0.021), (0, 0.025)]
    accents: Accents = []
    for s in (-1, 1):
        b = revolve(bell, sections=10)
        b.apply_translation((0, 0, -0.004))
        rotated(b, -s * 0.45, (1, 0, 0))
        b.apply_translation((0, s * 0.032, cz + 0.043))
        accents.append((b, SILVER))
        accents.append((box((0.045, 0.012, 0.018), (0, s * 0.03, 0.009)), SILVER))
        face = rotated(cylinder(0.042, 0.004, sections=20), math.pi / 2, Y_AXIS)
        face.apply_translation((s * depth / 2, 0, cz))
        accents.append((face, (0.97, 0.95, 0.88)))
        accents.extend((h, BLACK) for h in _hands(s * (depth / 2 + 0.002), cz, 0.042, s))
    accents.append((box((0.008, 0.008, 0.022), (0, 0, cz + r + 0.008)), SILVER))
    return finish("AlarmClock", body, (0.8, 0.12, 0.1), mass=0.3, accents=accents)


def _box() -> ObjectAsset:
    """An open cardboard box, its four flaps folded out."""
    length, width, height, t = 0.34, 0.25, 0.2, 0.006
    walls = [
        box((length, width, t), (0, 0, t / 2)),
        box((t, width, height), (length / 2 - t / 2, 0, height / 2)),
        box((t, width, height), (-length / 2 + t / 2, 0, height / 2)),
        box((length - 2 * t, t, height), (0, width / 2 - t / 2, height / 2)),
        box((length - 2 * t, t, height), (0, -width / 2 + t / 2, height / 2)),
    ]
    flap, tilt = 0.1, math.radians(40)
    flaps = []
    for s in (-1, 1):
        f = box((length - 0.004, t, flap), (0, s * (width / 2 - t / 2), height + flap / 2))
        flaps.append(rotated(f, -s * tilt, (1, 0, 0), (0, s * width / 2, height)))
        f = box((t, width - 0.004, flap), (s * (length / 2 - t / 2), 0, height + flap / 2))
        flaps.append(rotated(f, s * tilt, Y_AXIS, (s * length / 2, 0, height)))
    inside = box((length - 2 * t - 0.002, width - 2 * t - 0.002, 0.002), (0, 0, t + 0.001))
    region = ContainerRegion(
        (0, 0, t + 0.002), (length - 2 * t - 0.03, width - 2 * t - 0.03), None, 4, overhang=False
    )
    accents: Accents = [(f, (0.82, 0.66, 0.45)) for f in flaps] + [(inside, (0.55, 0.4, 0.25))]
    return finish(
        "Box", concat(walls), (0.72, 0.54, 0.34), mass=0.4, container=region, accents=accents
    )


def _credit_card() -> ObjectAsset:
    t = 0.002
    accents: Accents = [
        (box((0.012, 0.009, 0.0008), (-0.026, 0.006, t + 0.0002)), (0.88, 0.74, 0.36)),
        (box((0.05, 0.004, 0.0006), (-0.008, -0.012, t + 0.0001)), (0.85, 0.87, 0.9)),
        (cylinder(0.0075, 0.0008, (0.024, -0.014, t + 0.0002), sections=12), (0.9, 0.15, 0.1)),
        (cylinder(0.0075, 0.0008, (0.033, -0.014, t + 0.0004), sections=12), (0.98, 0.65, 0.1)),
    ]
    card = box((0.0856, 0.054, t), (0, 0, t / 2))
    return finish("CreditCard", card, (0.12, 0.3, 0.62), mass=0.01, accents=accents)


def _key_chain() -> ObjectAsset:
    keys = _key(-0.35, 0.04) + _key(0.4, 0.034)
    fob = rotated(box((0.036, 0.022, 0.006), (-0.032, 0, 0.003)), 0.2, (0, 0, 1))
    accents: Accents = [
        (ring(0.011, 0.0145, 0.003, (0, 0, 0.0015)), SILVER),
        (fob, (0.72, 0.14, 0.14)),
    ]
    return finish("KeyChain", concat(keys), BRASS, mass=0.05, accents=accents)


def _laptop() -> ObjectAsset:
    """A closed laptop: the silver lid over a dark base, a logo, the hinge at the back."""
    length, width = 0.33, 0.23
    lid = box((length - 0.008, width - 0.006, 0.007), (0.002, 0, 0.0155))
    accents: Accents = [
        (box((length, width, 0.012), (0, 0, 0.006)), (0.2, 0.2, 0.23)),
        (cylinder(0.016, 0.001, (0.002, 0, 0.0193), sections=16), (0.95, 0.95, 0.97)),
        (
            rod((-length / 2, -0.09, 0.013), (-length / 2, 0.09, 0.013), 0.0065, 8),
            (0.12, 0.12, 0.14),
        ),
    ]
    return finish("Laptop", lid, (0.74, 0.76, 0.8), mass=1.4, accents=accents)


def _newspaper() -> ObjectAsset:
    """A folded newspaper: masthead, a headline, a photo and columns of text on top."""
    t = 0.008
    sheet = box((0.3, 0.21, t), (0, 0, t / 2))
    z = t + 0.0002
    grey = (0.55, 0.55, 0.55)
    accents: Accents = [
        (box((0.03, 0.19, 0.0008), (0.125, 0, z)), (0.08, 0.08, 0.09)),
        (box((0.012, 0.17, 0.0008), (0.092, 0, z)), (0.3, 0.3, 0.32)),
        (box((0.08, 0.08, 0.0008), (0.035, -0.052, z)), (0.42, 0.5, 0.58)),
        (box((0.09, 0.085, 0.0006), (0.03, 0.05, z)), grey),
        (box((0.1, 0.085, 0.0006), (-0.09, 0.05, z)), grey),
        (box((0.1, 0.085, 0.0006), (-0.09, -0.05, z)), grey),
    ]
    return finish("Newspaper", sheet, (0.9, 0.89, 0.84), mass=0.2, accents=accents)


def _pillow() -> ObjectAsset:
    half = (0.22, 0.2, 0.07)
    m = flatten_below(superellipsoid(half, 0.4, 0.9, (8, 16)), -0.035)
    m.apply_translation((0, 0, 0.035))
    button = cylinder(0.012, 0.004, (0, 0, half[2] + 0.0355), sections=10)
    return finish(
        "Pillow",
        m,
        (0.45, 0.56, 0.78),
        smooth=True,
        mass=0.5,
        accents=[(button, (0.3, 0.38, 0.58))],
    )


def _remote() -> ObjectAsset:
    """A TV remote: a dark slab with a red power button, a colour row, arrows and a number pad."""
    h = 0.018
    z = h + 0.0008
    accents: Accents = [
        (cylinder(0.0055, 0.003, (0.072, 0.012, z), sections=12), (0.85, 0.15, 0.12))
    ]
    for k, rgb in enumerate(
        [(0.85, 0.15, 0.12), (0.2, 0.7, 0.25), (0.95, 0.8, 0.15), (0.2, 0.4, 0.9)]
    ):
        accents.append((box((0.006, 0.008, 0.003), (0.053, -0.0165 + k * 0.011, z)), rgb))
    accents.append((cylinder(0.0135, 0.0025, (0.027, 0, z), sections=16), (0.5, 0.52, 0.56)))
    accents.append(
        (cylinder(0.0055, 0.0028, (0.027, 0, z + 0.0006), sections=10), (0.78, 0.8, 0.84))
    )
    for i in range(4):
        for j in range(3):
            pad = box((0.009, 0.009, 0.003), (-0.006 - i * 0.015, -0.013 + j * 0.013, z))
            accents.append((pad, (0.6, 0.62, 0.66)))
    slab = box((0.18, 0.048, h), (0, 0, h / 2))
    return finish("RemoteControl", slab, (0.1, 0.1, 0.12), mass=0.12, accents=accents)


def _statue() -> ObjectAsset:
    """A white bust on a dark plinth: broad shoulders, a neck, a head with a nose."""
    plinth = box((0.1, 0.1, 0.035), (0, 0, 0.0175))
    socle = cylinder(0.03, 0.02, (0, 0, 0.043), sections=14)
    shoulders = flatten_below(ellipsoid(1.0, (0.04, 0.078, 0.05), (0, 0, 0.085)), 0.05)
    neck = cylinder(0.016, 0.04, (0.002, 0, 0.14), sections=12)
    head = ellipsoid(1.0, (0.03, 0.026, 0.036), (0.006, 0, 0.183))
    nose = box((0.012, 0.007, 0.014), (0.034, 0, 0.18))
    bust = concat([socle, shoulders, neck, head, nose])
    return finish(
        "Statue",
        bust,
        (0.9, 0.88, 0.84),
        smooth=True,
        mass=0.8,
        accents=[(plinth, (0.14, 0.13, 0.14))],
    )


def _tissue_box() -> ObjectAsset:
    length, width, height = 0.23, 0.12, 0.09
    carton = box((length, width, height), (0, 0, height / 2))
    slot = cylinder(1.0, 0.001, (0, 0, height + 0.0005), sections=16)
    slot.apply_scale((0.065, 0.02, 1.0))
    tissue = prism(
        np.array(
            [(-0.028, height), (0.028, height), (0.006, height + 0.04), (-0.01, height + 0.036)]
        ),
        -0.035,
        0.035,
    )
    stripe = box((length + 0.002, width + 0.002, 0.012), (0, 0, 0.02))
    accents: Accents = [
        (slot, (0.25, 0.3, 0.36)),
        (tissue, (0.99, 0.99, 0.99)),
        (stripe, (0.95, 0.95, 0.92)),
    ]
    return finish("TissueBox", carton, (0.4, 0.62, 0.82), mass=0.15, accents=accents)


def _vase() -> ObjectAsset:
    prof = [
        (0, 0), (0.045, 0), (0.05, 0.012), (0.074, 0.06), (0.078, 0.1), (0.062, 0.165),
        (0.036, 0.215), (0.031, 0.24), (0.045, 0.268), (0.046, 0.275), (0, 0.275),
    ]  # fmt: skip
    band = ring(0.0765, 0.0795, 0.016, (0, 0, 0.09), sections=18)
    mouth = cylinder(0.036, 0.002, (0, 0, 0.2755), sections=18)
    accents: Accents = [(band, (0.95, 0.93, 0.86)), (mouth, (0.05, 0.06, 0.12))]
    return finish("Vase", revolve(prof, 18), (0.17, 0.3, 0.66), mass=0.7, accents=accents)


def _watch() -> ObjectAsset:
    """A wristwatch lying flat: a round case with a white face and hands, a leather strap."""
    case = cylinder(0.02, 0.011, (0, 0, 0.0055), sections=18)
    strap = [box((0.062, 0.02, 0.004), (s * 0.049, 0, 0.002)) for s in (-1, 1)]
    z = 0.0115
    accents: Accents = [
        (concat(strap), (0.36, 0.2, 0.1)),
        (cylinder(0.0165, 0.001, (0, 0, z), sections=18), (0.97, 0.97, 0.94)),
        (box((0.0018, 0.013, 0.0008), (0, 0.0055, z + 0.0008)), BLACK),
        (box((0.01, 0.0018, 0.0008), (0.004, 0, z + 0.0008)), BLACK),
        (box((0.004, 0.003, 0.003), (0, 0.0215, 0.0065)), SILVER),
        (box((0.006, 0.022, 0.005), (-0.079, 0, 0.0025)), SILVER),
    ]
    return finish("Watch", case, SILVER, mass=0.08, accents=accents)


def _watering_can() -> ObjectAsset:
    """A body with a long spout ending in a rose, and a handle arching from its back over its top."""
    body = revolve([(0, 0), (0.085, 0), (0.088, 0.01), (0.088, 0.17), (0.08, 0.18), (0, 0.18)], 18)
    body.apply_scale((1.2, 1.0, 1.0))
    spout = rod((0.08, 0, 0.04), (0.22, 0, 0.2), 0.012)
    tip = np.array([0.22, 0, 0.2])
    axis = np.array([0.14, 0, 0.16]) / np.hypot(0.14, 0.16)
    rose = rod(tuple(tip - 0.006 * axis), tuple(tip + 0.014 * axis), 0.024, 12)
    green = (0.18, 0.46, 0.24)
    handle = [
        box((0.016, 0.02, 0.212), (-0.142, 0, 0.156)),
        box((0.16, 0.02, 0.016), (-0.07, 0, 0.254)),
        box((0.016, 0.02, 0.09), (0.005, 0, 0.216)),
        box((0.05, 0.02, 0.016), (-0.12, 0, 0.058)),
    ]
    accents: Accents = [
        (rose, (0.75, 0.76, 0.78)),
        (concat(handle), green),
        (cylinder(0.028, 0.002, (0.05, 0, 0.1805), sections=14), (0.1, 0.22, 0.12)),
    ]
    return finish(
        "WateringCan", concat([body, spout]), (0.26, 0.62, 0.34), mass=0.6, accents=accents
    )


# ----------------------------------------------------------------------------- bedroom


def _baseball_bat() -> ObjectAsset:
    prof = [
        (0, 0), (0.021, 0), (0.021, 0.012), (0.012, 0.026), (0.012, 0.3), (0.019, 0.45),
        (0.029, 0.6), (0.033, 0.7), (0.033, 0.82), (0.026, 0.84), (0, 0.84),
    ]  # fmt: skip
    wood = revolve(prof, 8)
    grip = revolve([(0, 0.03), (0.0132, 0.03), (0.0132, 0.22), (0, 0.22)], 8)
    lay_level([wood, grip], 8)
    return finish("BaseballBat", wood, (0.78, 0.6, 0.4), mass=0.9, accents=[(grip, BLACK)])


def _basketball() -> ObjectAsset:
    r = 0.12
    ball = flatten_below(trimesh.creation.icosphere(subdivisions=2, radius=r), -0.9 * r)
    seams = [ring(r - 0.006, r + 0.0022, 0.006, sections=18)]
    for a in (0.0, math.pi / 2):
        m = rotated(ring(r - 0.006, r + 0.0022, 0.006, sections=18), math.pi / 2, (1, 0, 0))
        seams.append(faces_above(rotated(m, a, (0, 0, 1)), -0.86 * r))
    return finish(
        "BasketBall",
        ball,
        (0.86, 0.4, 0.1),
        smooth=True,
        mass=0.6,
        accents=[(concat(seams), BLACK)],
    )


def _boots() -> ObjectAsset:
    """A pair of ankle boots side by side, toes to +x."""
    leather, parts, accents = (0.42, 0.26, 0.13), [], []
    toe = [(-0.13, 0.0), (0.11, 0.0), (0.145, 0.025), (0.14, 0.055), (0.1, 0.08), (-0.13, 0.08)]
    for y in (-0.062, 0.062):
        parts.append(extrude_xz(toe, y - 0.045, y + 0.045))
        parts.append(box((0.12, 0.088, 0.2), (-0.07, y, 0.16)))
        accents.append((box((0.285, 0.096, 0.014), (0.006, y, 0.007)), (0.12, 0.1, 0.08)))
        accents.append((box((0.1, 0.07, 0.004), (-0.07, y, 0.2605)), (0.16, 0.1, 0.06)))
    return finish("Boots", concat(parts), leather, mass=1.2, accents=accents)


def _cd() -> ObjectAsset:
    t = 0.0018
    disc = cylinder(0.06, t, (0, 0, t / 2), sections=24)
    accents: Accents = [
        (cylinder(0.057, 0.0006, (0, 0, t + 0.0002), sections=24), (0.34, 0.5, 0.86)),
        (cylinder(0.019, 0.0006, (0, 0, t + 0.0005), sections=16), SILVER),
        (cylinder(0.0075, 0.0006, (0, 0, t + 0.0008), sections=12), BLACK),
    ]
    return finish("CD", disc, (0.8, 0.82, 0.87), mass=0.02, accents=accents)


def _pen() -> ObjectAsset:
    barrel = revolve([(0, 0.016), (0.0055, 0.016), (0.0055, 0.145), (0, 0.145)], 8)
    tip = revolve([(0, 0), (0.0012, 0), (0.0055, 0.016), (0, 0.016)], 8)
    lay_level([barrel, tip], 8)
    top = float(barrel.bounds[1][2])
    clip = box((0.045, 0.003, 0.0025), (0.112, 0, top + 0.001))
    return finish(
        "Pen", barrel, (0.1, 0.2, 0.6), mass=0.01, accents=[(tip, SILVER), (clip, SILVER)]
    )


def _pencil() -> ObjectAsset:
    r = 0.0045
    wood_body = revolve([(0, 0.017), (r, 0.017), (r, 0.16), (0, 0.16)], 6)
    point = revolve([(0, 0), (0.0011, 0), (0.0011, 0.004), (0, 0.004)], 6)
    cone = revolve([(0, 0.004), (0.0011, 0.004), (r, 0.017), (0, 0.017)], 6)
    ferrule = revolve([(0, 0.16), (r, 0.16), (r, 0.171), (0, 0.171)], 6)
    eraser = revolve([(0, 0.171), (r, 0.171), (r, 0.183), (0, 0.183)], 6)
    lay_level([wood_body, point, cone, ferrule, eraser], 6)
    accents: Accents = [
        (point, (0.2, 0.2, 0.22)),
        (cone, (0.9, 0.74, 0.52)),
        (ferrule, SILVER),
        (eraser, (0.94, 0.55, 0.6)),
    ]
    return finish("Pencil", wood_body, (0.97, 0.78, 0.12), mass=0.01, accents=accents)


def _teddy_bear() -> ObjectAsset:
    """A sitting teddy bear facing +x: body, head, ears, arms and legs, a light muzzle."""
    floor = 0.01
    fur = [
        ellipsoid(1.0, (0.065, 0.07, 0.085), (0, 0, 0.075)),
        ellipsoid(1.0, (0.046, 0.03, 0.028), (0.048, 0.042, 0.026)),
        ellipsoid(1.0, (0.046, 0.03, 0.028), (0.048, -0.042, 0.026)),
        ellipsoid(1.0, (0.026, 0.022, 0.05), (0.018, 0.075, 0.09)),
        ellipsoid(1.0, (0.026, 0.022, 0.05), (0.018, -0.075, 0.09)),
        ellipsoid(0.06, (1, 1, 1), (0.004, 0, 0.195)),
        ellipsoid(0.022, (0.8, 1, 1), (-0.004, 0.046, 0.246), subdivisions=0),
        ellipsoid(0.022, (0.8, 1, 1), (-0.004, -0.046, 0.246), subdivisions=0),
    ]
    tan, eye = (0.86, 0.7, 0.5), BLACK
    accents: Accents = [
        (ellipsoid(1.0, (0.022, 0.03, 0.022), (0.054, 0, 0.182)), tan),
        (ellipsoid(1.0, (0.007, 0.04, 0.05), (0.06, 0, 0.075)), tan),
        (ellipsoid(1.0, (0.006, 0.02, 0.02), (0.091, 0.042, 0.028), subdivisions=0), tan),
        (ellipsoid(1.0, (0.006, 0.02, 0.02), (0.091, -0.042, 0.028), subdivisions=0), tan),
        (ellipsoid(1.0, (0.008, 0.012, 0.008), (0.076, 0, 0.19), subdivisions=0), eye),
        (ellipsoid(0.0075, (1, 1, 1), (0.051, 0.022, 0.212), subdivisions=0), eye),
        (ellipsoid(0.0075, (1, 1, 1), (0.051, -0.022, 0.212), subdivisions=0), eye),
    ]
    body = concat([flatten_below(m, floor) for m in fur])
    accents = [(flatten_below(m, floor), c) for m, c in accents]
    return finish("TeddyBear", body, (0.62, 0.42, 0.24), smooth=True, mass=0.3, accents=accents)


def _tennis_racket() -> ObjectAsset:
    """Lying flat: an elliptic frame strung with a grid, a throat, and a gripped handle."""
    cx, sx = 0.16, 1.3
    frame = ring(0.094, 0.105, 0.02, (0, 0, 0.01), sections=24)
    frame.apply_scale((sx, 1, 1))
    frame.apply_translation((cx, 0, 0))
    throat = [flat_bar((-0.075, s * 0.008), (0.072, s * 0.07), 0.012, 0.018) for s in (-1, 1)]
    shaft = lying_rod(-0.2, -0.06, 0.0135, 8)
    grip = lying_rod(-0.385, -0.2, 0.0155, 8)
    strings = []
    a, b = 0.094 * sx, 0.094
    for y in np.linspace(-0.075, 0.075, 6):
        half = a * math.sqrt(1 - (y / b) ** 2)
        strings.append(box((2 * half, 0.003, 0.002), (cx, y, 0.01)))
    for x in np.linspace(-0.1, 0.1, 7):
        half = b * math.sqrt(1 - (x / a) ** 2)
        strings.append(box((0.003, 2 * half, 0.002), (cx + x, 0, 0.01)))
    accents: Accents = [(concat(strings), (0.94, 0.94, 0.84)), (grip, BLACK)]
    return finish(
        "TennisRacket",
        concat([frame, *throat, shaft]),
        (0.8, 0.14, 0.12),
        mass=0.3,
        accents=accents,
    )


HOME_BUILDERS: dict[str, Callable[[], ObjectAsset]] = {
    "AlarmClock": _alarm_clock,
    "BaseballBat": _baseball_bat,
    "BasketBall": _basketball,
    "Boots": _boots,
    "Box": _box,
    "CD": _cd,
    "CreditCard": _credit_card,
    "KeyChain": _key_chain,
    "Laptop": _laptop,
    "Newspaper": _newspaper,
    "Pen": _pen,
    "Pencil": _pencil,
    "Pillow": _pillow,
    "RemoteControl": _remote,
    "Statue": _statue,
    "TeddyBear": _teddy_bear,
    "TennisRacket": _tennis_racket,
    "TissueBox": _tissue_box,
    "Vase": _vase,
    "Watch": _watch,
    "WateringCan": _watering_can,
}
"""The pickupable types of living rooms and bedrooms that the kitchen does not have."""
