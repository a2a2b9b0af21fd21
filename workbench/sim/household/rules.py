"""ALFRED's affordances and receptacle compatibility, as the household simulator asks them.

The facts are the shared domain table (:data:`workbench.domain.ALFRED`, ``alfred.yaml``); this
module gives the controller its questions over it: whether a type can be picked up, opened,
toggled or sliced, and whether a receptacle type accepts an object type. Names are ALFRED's type
names exactly (including the ``Glassbottle`` spelling quirk).
"""

from __future__ import annotations

from workbench.domain import ALFRED

ALFRED_OBJECTS: frozenset[str] = ALFRED.objects
SCENE_TYPES: frozenset[str] = ALFRED.scene_types
"""Every whole-object type a scene file may name."""
SLICED_TYPES: dict[str, str] = ALFRED.sliced
"""Sliceable type -> the type of its pieces."""
SLICEABLE: frozenset[str] = ALFRED.sliceable
ALL_TYPES: frozenset[str] = ALFRED.all_types
"""Every type name a scene may use."""
PICKUPABLE: frozenset[str] = ALFRED.pickupable
MOVABLE_RECEPTACLES: frozenset[str] = frozenset(ALFRED.movable_receptacles)
OPENABLE: frozenset[str] = ALFRED.openable
TOGGLEABLE: frozenset[str] = ALFRED.toggleable
HEATABLE: frozenset[str] = ALFRED.changeable("Heat")
COOLABLE: frozenset[str] = ALFRED.changeable("Cool")
CLEANABLE: frozenset[str] = ALFRED.changeable("Clean")
KNIVES: frozenset[str] = frozenset(ALFRED.knives)
"""Slicing needs one of these in hand."""
RECEPTACLE_ACCEPTS: dict[str, frozenset[str]] = ALFRED.accepts
RECEPTACLES: frozenset[str] = ALFRED.receptacles
LAMPS: frozenset[str] = frozenset(ALFRED.lamps)


def accepts(receptacle_type: str, object_type: str) -> bool:
    """Whether ALFRED lets an object of ``object_type`` be put in/on ``receptacle_type``."""
    return ALFRED.accepts_type(receptacle_type, object_type)


def is_pickupable(t: str) -> bool:
    return t in PICKUPABLE


def is_openable(t: str) -> bool:
    return t in OPENABLE


def is_toggleable(t: str) -> bool:
    return t in TOGGLEABLE


def is_sliceable(t: str) -> bool:
    return t in SLICEABLE


def is_receptacle(t: str) -> bool:
    return t in RECEPTACLES


def is_sliced_piece(t: str) -> bool:
    return ALFRED.is_sliced_piece(t)


def source_of_sliced(t: str) -> str | None:
    """``AppleSliced`` -> ``Apple``; ``None`` for a type that is not a sliced piece."""
    return ALFRED.source_of_sliced(t)
