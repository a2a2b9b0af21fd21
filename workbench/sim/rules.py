"""ALFRED's object vocabulary, affordances and receptacle compatibility (``DOMAIN.md`` §4).

These tables are data, not behaviour: the controller asks them whether a type can be picked up,
opened, toggled or sliced, and whether a receptacle type accepts an object type. Names are
ALFRED's type names exactly (including the ``Glassbottle`` spelling quirk). ``X(Sliced)`` in
``DOMAIN.md`` means both ``X`` and ``XSliced``.
"""

from __future__ import annotations


def _expand(names: str) -> frozenset[str]:
    """Expand a whitespace-separated list; ``Apple(Sliced)`` yields Apple and AppleSliced."""
    out: set[str] = set()
    for name in names.split():
        if name.endswith("(Sliced)"):
            base = name[: -len("(Sliced)")]
            out.update({base, base + "Sliced"})
        else:
            out.add(name)
    return frozenset(out)


ALFRED_OBJECTS: frozenset[str] = _expand(
    """
    AlarmClock Apple ArmChair BaseballBat BasketBall Bathtub BathtubBasin Bed Blinds Book Boots
    Bowl Box Bread ButterKnife Cabinet Candle Cart CD CellPhone Chair Cloth CoffeeMachine
    CounterTop CreditCard Cup Curtains Desk DeskLamp DishSponge Drawer Dresser Egg FloorLamp
    Footstool Fork Fridge GarbageCan Glassbottle HandTowel HandTowelHolder HousePlant Kettle
    KeyChain Knife Ladle Laptop LaundryHamper LaundryHamperLid Lettuce LightSwitch Microwave
    Mirror Mug Newspaper Ottoman Painting Pan PaperTowel PaperTowelRoll Pen Pencil PepperShaker
    Pillow Plate Plunger Poster Pot Potato RemoteControl Safe SaltShaker ScrubBrush Shelf
    ShowerDoor ShowerGlass Sink SinkBasin SoapBar SoapBottle Sofa Spatula Spoon SprayBottle
    Statue StoveBurner StoveKnob DiningTable CoffeeTable SideTable TeddyBear Television
    TennisRacket TissueBox Toaster Toilet ToiletPaper ToiletPaperHanger ToiletPaperRoll Tomato
    Towel TowelHolder TVStand Vase Watch WateringCan Window WineBottle
    """
)
"""The 108 ALFRED object types (``gen/constants.py`` OBJECTS), without the sliced pieces."""

THOR_EXTRA: frozenset[str] = frozenset({"Faucet"})
"""AI2-THOR types outside that list that the expert still acts on (``ToggleOn Faucet``)."""

SCENE_TYPES: frozenset[str] = ALFRED_OBJECTS | THOR_EXTRA
"""Every whole-object type a scene file may name."""

SLICED_TYPES: dict[str, str] = {
    "Apple": "AppleSliced",
    "Bread": "BreadSliced",
    "Lettuce": "LettuceSliced",
    "Potato": "PotatoSliced",
    "Tomato": "TomatoSliced",
}
"""Sliceable type -> the type of its pieces."""

SLICEABLE: frozenset[str] = frozenset(SLICED_TYPES)
"""Types a held knife can slice (constants also list Egg; no egg is ever sliced in the data)."""

ALL_TYPES: frozenset[str] = SCENE_TYPES | frozenset(SLICED_TYPES.values())
"""Every type name a scene may use."""


PICKUPABLE: frozenset[str] = _expand(
    """
    AlarmClock Apple(Sliced) BaseballBat BasketBall Book Bowl Box Bread(Sliced) ButterKnife CD
    Candle CellPhone Cloth CreditCard Cup DishSponge Egg Fork Glassbottle HandTowel Kettle
    KeyChain Knife Ladle Laptop Lettuce(Sliced) Mug Newspaper Pan Pen Pencil PepperShaker Pillow
    Plate Plunger Pot Potato(Sliced) RemoteControl SaltShaker SoapBar SoapBottle Spatula Spoon
    SprayBottle Statue TennisRacket TissueBox ToiletPaper Tomato(Sliced) Vase Watch WateringCan
    WineBottle
    """
)
"""The 58 types the ALFRED expert actually picks up."""

MOVABLE_RECEPTACLES: frozenset[str] = frozenset(
    {"Bowl", "Box", "Cup", "Mug", "Plate", "Pan", "Pot"}
)
"""Receptacles that can themselves be picked up; their contents move with them."""

OPENABLE: frozenset[str] = frozenset(
    {"Fridge", "Cabinet", "Microwave", "Drawer", "Safe", "Box", "Laptop"}
)
"""``OPENABLE_CLASS_LIST`` plus Laptop."""

TOGGLEABLE: frozenset[str] = frozenset(
    {"DeskLamp", "FloorLamp", "Microwave", "Faucet", "CoffeeMachine"}
)
"""Lamps (Examine targets) and the appliances the expert switches (microwave, faucet)."""

HEATABLE: frozenset[str] = _expand(
    "Apple(Sliced) Bread(Sliced) Cup Egg Mug Plate Potato(Sliced) Tomato(Sliced)"
)
COOLABLE: frozenset[str] = _expand(
    "Apple(Sliced) Bowl Bread(Sliced) Cup Egg Lettuce(Sliced) Mug Pan Plate Pot Potato(Sliced) "
    "Tomato(Sliced) WineBottle"
)
CLEANABLE: frozenset[str] = _expand(
    "Apple(Sliced) Bowl ButterKnife Cloth Cup DishSponge Egg Fork Kettle Knife Ladle "
    "Lettuce(Sliced) Mug Pan Plate Pot Potato(Sliced) SoapBar Spatula Spoon Tomato(Sliced)"
)

KNIVES: frozenset[str] = frozenset({"Knife", "ButterKnife"})
"""Slicing needs one of these in hand (ALFRED: a held type whose name contains ``Knife``)."""

_TABLE_TOP = (PICKUPABLE - {"Pillow", "Plunger"}) | {"PaperTowel", "ToiletPaperRoll"}
_BOWL_PLATE = _expand(
    "Apple(Sliced) ButterKnife CD Candle CellPhone Cloth CreditCard DishSponge Egg Fork KeyChain "
    "Knife Ladle Lettuce(Sliced) Mug PaperTowel Pen Pencil Potato(Sliced) Spatula Spoon "
    "Tomato(Sliced) Watch"
)
_PAN_POT = _expand(
    "Apple(Sliced) ButterKnife DishSponge Egg Fork Knife Ladle Lettuce(Sliced) Potato(Sliced) "
    "Spatula Spoon Tomato(Sliced)"
)
_SEATS = _expand(
    "BasketBall Book Box CellPhone Cloth CreditCard KeyChain Laptop Newspaper Pillow RemoteControl"
)
_TOILET = _expand(
    "Candle Cloth DishSponge HandTowel Newspaper PaperTowel SoapBar SoapBottle SprayBottle "
    "TissueBox ToiletPaper ToiletPaperRoll"
)

RECEPTACLE_ACCEPTS: dict[str, frozenset[str]] = {
    "CounterTop": _TABLE_TOP,
    "DiningTable": _TABLE_TOP,
    "CoffeeTable": _TABLE_TOP,
    "SideTable": _TABLE_TOP,
    "Shelf": _expand(
        "AlarmClock Book Bowl Box CD Candle CellPhone Cloth CreditCard Cup DishSponge Glassbottle "
        "HandTowel Kettle KeyChain Mug Newspaper PaperTowel Pen Pencil PepperShaker Plate Pot "
        "RemoteControl SaltShaker SoapBar SoapBottle SprayBottle Statue TissueBox ToiletPaper "
        "ToiletPaperRoll Vase Watch WateringCan WineBottle"
    ),
    "Desk": _expand(
        "AlarmClock BasketBall Book Bowl Box CD Candle CellPhone Cloth CreditCard Cup Glassbottle "
        "KeyChain Laptop Mug Newspaper Pen Pencil Plate RemoteControl SoapBottle SprayBottle Statue "
        "TennisRacket TissueBox ToiletPaper ToiletPaperRoll Vase Watch WateringCan WineBottle"
    ),
    "Dresser": _expand(
        "AlarmClock BasketBall Book Bowl Box CD Candle CellPhone Cloth CreditCard Cup Glassbottle "
        "KeyChain Laptop Mug Newspaper Pen Pencil Plate RemoteControl SprayBottle Statue "
        "TennisRacket TissueBox ToiletPaper ToiletPaperRoll Vase Watch WateringCan WineBottle"
    ),
    "Cabinet": _expand(
        "Book Bowl Box CD Candle Cloth Cup DishSponge Glassbottle HandTowel Kettle Ladle Mug "
        "Newspaper Pan PepperShaker Plate Plunger Pot SaltShaker SoapBar SoapBottle SprayBottle "
        "TissueBox ToiletPaper ToiletPaperRoll Vase WateringCan WineBottle"
    ),
    "Drawer": _expand(
        "Book ButterKnife CD Candle CellPhone Cloth CreditCard DishSponge Fork HandTowel KeyChain "
        "Knife Ladle Newspaper Pen Pencil PepperShaker RemoteControl SaltShaker SoapBar SoapBottle "
        "Spatula Spoon SprayBottle TissueBox ToiletPaper ToiletPaperRoll Watch WateringCan"
    ),
    "SinkBasin": _expand(
        "Apple(Sliced) Bowl ButterKnife Cloth Cup DishSponge Egg Fork Glassbottle HandTowel Kettle "
        "Knife Ladle Lettuce(Sliced) Mug Pan Plate Pot Potato(Sliced) SoapBar Spatula Spoon "
        "Tomato(Sliced)"
    ),
    "BathtubBasin": _expand("Cloth DishSponge HandTowel SoapBar"),
    "GarbageCan": _expand(
        "Apple(Sliced) Bread(Sliced) CD Cloth DishSponge Egg HandTowel Lettuce(Sliced) Newspaper "
        "PaperTowel Pen Pencil Potato(Sliced) SoapBar SoapBottle SprayBottle TissueBox ToiletPaper "
        "ToiletPaperRoll Tomato(Sliced) WineBottle"
    ),
    "Fridge": _expand(
        "Apple(Sliced) Bowl Bread(Sliced) Cup Egg Glassbottle Lettuce(Sliced) Mug Pan Plate Pot "
        "Potato(Sliced) Tomato(Sliced) WineBottle"
    ),
    "Microwave": _expand(
        "Apple(Sliced) Bowl Bread(Sliced) Cup Egg Glassbottle Mug Plate Potato(Sliced) Tomato(Sliced)"
    ),
    "Box": _expand(
        "AlarmClock Book CD Candle CellPhone Cloth CreditCard DishSponge Glassbottle KeyChain Mug "
        "PaperTowel Pen Pencil RemoteControl Statue TissueBox Vase Watch"
    ),
    "Bowl": _BOWL_PLATE | {"RemoteControl"},
    "Plate": _BOWL_PLATE | {"AlarmClock", "Book", "Glassbottle", "TissueBox"},
    "Pan": _PAN_POT,
    "Pot": _PAN_POT,
    "Mug": _expand("ButterKnife Fork KeyChain Knife Pen Pencil Spoon Watch"),
    "Cup": _expand("ButterKnife Fork Spoon"),
    "ArmChair": _SEATS,
    "Sofa": _SEATS,
    "Ottoman": _SEATS,
    "Bed": _expand("BaseballBat BasketBall Book CellPhone Laptop Newspaper Pillow TennisRacket"),
    "Toilet": _TOILET,
    "Cart": (_TOILET - {"Newspaper"}) | {"Mug", "Plunger", "Statue", "Vase"},
    "Safe": _expand("CD CellPhone CreditCard KeyChain Statue Vase Watch"),
    "CoffeeMachine": frozenset({"Mug"}),
    "StoveBurner": frozenset({"Kettle", "Pan", "Pot"}),
    "Toaster": frozenset({"BreadSliced"}),
    "ToiletPaperHanger": frozenset({"ToiletPaper", "ToiletPaperRoll"}),
    "HandTowelHolder": frozenset({"HandTowel"}),
    "TowelHolder": frozenset({"Towel"}),
    "LaundryHamper": frozenset({"Cloth"}),
    "TVStand": frozenset({"TissueBox"}),
}
"""``VAL_RECEPTACLE_OBJECTS``: receptacle type -> the object types it accepts."""

RECEPTACLES: frozenset[str] = frozenset(RECEPTACLE_ACCEPTS)

LAMPS: frozenset[str] = frozenset({"DeskLamp", "FloorLamp"})


def accepts(receptacle_type: str, object_type: str) -> bool:
    """Whether ALFRED lets an object of ``object_type`` be put in/on ``receptacle_type``."""
    return object_type in RECEPTACLE_ACCEPTS.get(receptacle_type, frozenset())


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
    return t in SLICED_TYPES.values()


def source_of_sliced(t: str) -> str | None:
    """``AppleSliced`` -> ``Apple``; ``None`` for a type that is not a sliced piece."""
    for src, piece in SLICED_TYPES.items():
        if piece == t:
            return src
    return None
