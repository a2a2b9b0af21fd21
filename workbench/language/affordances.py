"""What can be done with household types, as the readings and the offline reasoner ask it.

The facts are ALFRED's domain table (:data:`workbench.domain.ALFRED`, ``alfred.yaml``): what can
be picked up, opened, toggled, sliced, heated, cooled, cleaned, and which receptacle takes which
object. This module gives them the shapes the readings use, and the few derived groups they ask
about (single-purpose receptacles, the types that name a place, the fixtures never picked up).
General domain knowledge, the same facts a prompt's rules describe; never the state of a scene.
"""

from __future__ import annotations

from workbench.domain import ALFRED


def words(text: str) -> frozenset[str]:
    """The whitespace-separated words of ``text``."""
    return frozenset(text.split())


PICKUPABLE: frozenset[str] = ALFRED.pickupable
MOVABLE_RECEPTACLES: tuple[str, ...] = ALFRED.movable_receptacles
"""Receptacles that can themselves be carried (the Stack task's containers)."""
OPENABLE: frozenset[str] = ALFRED.openable
SLICEABLE: frozenset[str] = ALFRED.sliceable
CHANGEABLE: dict[str, frozenset[str]] = {
    task: frozenset(t for t in ALFRED.changeable(task) if not ALFRED.is_sliced_piece(t))
    for task in ALFRED.state_changes
}
"""What each state-change task can be applied to (whole types; their pieces too)."""
STATE_AFTER: dict[str, str] = {task: sc.state for task, sc in ALFRED.state_changes.items()}
"""The state each state-change task leaves its object in."""
LAMPS: tuple[str, ...] = ALFRED.lamps
"""Lamps, in order of preference when an instruction just says "lamp"."""
KNIVES: tuple[str, ...] = ALFRED.knives
SURFACES: tuple[str, ...] = ALFRED.surfaces
"""Open surfaces to set things down on, preferred first."""
TOGGLEABLE: frozenset[str] = ALFRED.toggleable
ACCEPTS: dict[str, frozenset[str]] = ALFRED.accepts
"""Receptacle → the object types it takes (ALFRED's ``VAL_RECEPTACLE_OBJECTS``)."""
RECEPTACLES: frozenset[str] = ALFRED.receptacles

SINGLE_PURPOSE: dict[str, frozenset[str]] = {
    r: objs for r, objs in ACCEPTS.items() if len(objs) <= 3
}
"""Receptacles that take only a few types (a coffee machine takes a mug, not a cup)."""

PLACE_TYPES: frozenset[str] = RECEPTACLES | {"Sink", "Bathtub", "Chair", "DeskLamp", "FloorLamp"}
"""Types that name where something is or goes."""

NOT_PICKUPABLE: frozenset[str] = (RECEPTACLES - frozenset(MOVABLE_RECEPTACLES)) | (
    TOGGLEABLE - PICKUPABLE
)
"""Furniture, fixtures and appliances: never picked up."""


def accepts(receptacle: str, obj: str) -> bool:
    """Whether ``obj`` can be put in or on ``receptacle`` (unknown receptacles take anything)."""
    if receptacle not in ACCEPTS:
        return True
    return obj in ACCEPTS[receptacle]


ALFRED_TYPES: tuple[str, ...] = tuple(sorted(ALFRED.all_types))
"""ALFRED's object vocabulary, the sliced pieces and the faucet: the vocabulary assumed when a
prompt lists no objects."""
