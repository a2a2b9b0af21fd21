"""What the offline reasoner knows about household words: synonyms, cue words, prepositions.

The tables are general ALFRED domain knowledge (``DOMAIN.md``) and everyday English, never
answers for particular instructions. Names are grounded against the scene's vocabulary at run
time (:func:`workbench.language.mentions.Grounder`), so a word maps to the first of its
candidate types that the scene actually has.
"""

from __future__ import annotations

import re

from workbench.domain import ALFRED
from workbench.language.affordances import words

SYNONYMS: dict[str, tuple[str, ...]] = ALFRED.synonyms
"""Phrase → candidate types (first preferred), from the domain table's natural names."""


NATURALLY_PLURAL: frozenset[str] = words(
    "keys tissues shelves drawers cabinets counters sinks microwaves boots scissors"
)
"""Words that end in -s without meaning "more than one"."""


def split_camel(name: str) -> str:
    """``CoffeeTable`` → ``coffee table``; ``CD`` stays ``cd``."""
    return " ".join(w.lower() for w in re.findall(r"[A-Z]+(?![a-z])|[A-Z]?[a-z]+|\d+", name))


# ---------------------------------------------------------------------------------------------
# Cue words
# ---------------------------------------------------------------------------------------------
HEAT_WORDS: frozenset[str] = (
    words("""heat heated heats heating hot warm warmed warming warms cook cooked cooking cooks
    microwaved microwaving nuke nuked bake baked roast roasted toasted toasty steaming reheat
    reheated reheating boil boiled defrost defrosted defrosting thaw thawed""")
)
COOL_WORDS: frozenset[str] = (
    words("""chill chilled chilling chills cold cool cooled cooling cools refrigerate refrigerated
    refrigerating freeze frozen freezing froze icy iced chilly colder""")
)
CLEAN_WORDS: frozenset[str] = (
    words("""clean cleaned cleaning cleans wash washed washing washes rinse rinsed rinsing rinses wet
    scrub scrubbed scrubbing soak soaked damp sanitize sanitized""")
)
SLICE_WORDS: frozenset[str] = (
    words("""slice sliced slices slicing piece pieces cut cutting chop chopped chopping dice diced
    wedge wedges chunk chunks half halves halved segment quarter quartered portion section""")
)
EXAMINE_WORDS: frozenset[str] = (
    words("""examine examining examines examined inspect inspecting inspects inspected look looking
    looks study studying view viewing observe observing check checking read reading see
    illuminate illuminating""")
)
TWO_WORDS: frozenset[str] = words(
    "two 2 both pair couple another second twice all each several multiple some"
)

TAKE_VERBS: frozenset[str] = (
    words("""pick grab take get fetch retrieve remove lift collect hold holding carry carrying
    grabbing taking picking getting obtain""")
)
PUT_VERBS: frozenset[str] = (
    words("""put place set move bring drop leave throw toss return deliver transfer relocate store
    stow keep stash hang position lay rest putting placing moving setting dropping throwing
    bringing returning relocating organize gather serve dump discard""")
)

DETERMINERS: frozenset[str] = (
    words("""a an the this that these those its it's their his her my your one some any each every
    another other same""")
)

COMMON_WORDS: frozenset[str] = (
    words("""a an the and or then after before while when with without from to in into inside on onto
    at of off out by near beside next under underneath beneath below above over behind front
    top bottom back side left right middle center centre edge end corner part up down away it
    them they both two one three four is are be been being was were this that these those there
    here its it's then so as also again back over first second third last other another same
    turn turning switch switching power use using used yellow blue red green black white grey
    gray brown pink purple orange gold silver silverware clear dark light wooden metal glass
    plastic small large big little tall short long round square empty full dirty new old
    kitchen bathroom bedroom room living wall floor door area spot surface lower upper far
    close closest nearest into onto before after through across against along around between
    is place put move take pick set slice cut heat cool chill wash rinse clean cook warm
    hold carry look examine inspect grab get bring drop leave throw toss return keep""")
)
"""Ordinary words that are never typo-corrected into object names."""

PREPOSITIONS: dict[str, str] = {
    "in": "in",
    "into": "in",
    "inside": "in",
    "within": "in",
    "in to": "in",
    "inside of": "in",
    "on": "on",
    "onto": "on",
    "upon": "on",
    "on to": "on",
    "on top of": "on",
    "atop": "on",
    "at": "at",
    "to": "to",
    "towards": "to",
    "toward": "to",
    "over to": "to",
    "up to": "to",
    "from": "from",
    "out from": "from",
    "away from": "from",
    "off": "from",
    "off of": "from",
    "out of": "from",
    "from under": "from",
    "from underneath": "from",
    "from beneath": "from",
    "from below": "from",
    "outside of": "from",
    "under": "under",
    "underneath": "under",
    "beneath": "under",
    "below": "under",
    "by": "near",
    "near": "near",
    "beside": "near",
    "next to": "near",
    "besides": "near",
    "behind": "near",
    "above": "near",
    "in front of": "near",
    "across from": "near",
    "close to": "near",
    "closest to": "near",
    "nearest to": "near",
    "nearest": "near",
    "closest": "near",
    "left of": "near",
    "right of": "near",
    "alongside": "near",
    "against": "near",
    "with": "with",
    "containing": "with",
    "holding": "with",
    "carrying": "with",
    "filled with": "with",
    "that has": "with",
    "which has": "with",
    "that holds": "with",
    "which holds": "with",
    "that contains": "with",
    "which contains": "with",
    "that carries": "with",
    "which carries": "with",
    "of": "of",
    "for": "for",
    "using": "using",
    "via": "using",
}
"""Preposition phrase → role: destination-like (in/on/at/to), source (from), landmark (near),
accompaniment (with), part-of (of)."""

LOCATIVE_NOUNS: frozenset[str] = (
    words("""back top bottom side edge end corner front middle center centre part inside surface lid
    shelf-top left right rear base half area spot section tier level door compartment interior seat
    arm armrest""")
)
"""Nouns that name a part of a place ("the back of the toilet") and are transparent."""
