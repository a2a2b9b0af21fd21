"""What the offline reasoner knows about household types: what can be picked up, opened,
sliced, heated, cooled, cleaned, and which receptacle takes which object.

General ALFRED domain knowledge (``DOMAIN.md`` §4, from ALFRED's ``gen/constants.py``), the same
facts a prompt's rules describe; never the state of a particular scene.
"""

from __future__ import annotations


def words(text: str) -> frozenset[str]:
    """The whitespace-separated words of ``text``."""
    return frozenset(text.split())


def _expand(text: str) -> frozenset[str]:
    """``Apple(Sliced)`` stands for both ``Apple`` and ``AppleSliced``."""
    out: set[str] = set()
    for name in text.split():
        if name.endswith("(Sliced)"):
            base = name[: -len("(Sliced)")]
            out |= {base, base + "Sliced"}
        else:
            out.add(name)
    return frozenset(out)


PICKUPABLE: frozenset[str] = _expand(
    """AlarmClock Apple(Sliced) BaseballBat BasketBall Book Bowl Box Bread(Sliced) ButterKnife CD
    Candle CellPhone Cloth CreditCard Cup DishSponge Egg Fork Glassbottle HandTowel Kettle KeyChain
    Knife Ladle Laptop Lettuce(Sliced) Mug Newspaper Pan PaperTowel PaperTowelRoll Pen Pencil
    PepperShaker Pillow Plate Plunger Pot Potato(Sliced) RemoteControl SaltShaker ScrubBrush SoapBar
    SoapBottle Spatula Spoon SprayBottle Statue TeddyBear TennisRacket TissueBox ToiletPaper
    ToiletPaperRoll Tomato(Sliced) Towel Vase Watch WateringCan WineBottle Boots"""
)
"""Types a robot can pick up (the expert's picked-up types plus a few obvious small things)."""

MOVABLE_RECEPTACLES: tuple[str, ...] = ("Bowl", "Box", "Cup", "Mug", "Plate", "Pan", "Pot")
"""Receptacles that can themselves be carried (the Stack task's containers)."""

OPENABLE: frozenset[str] = words("Fridge Microwave Cabinet Drawer Safe Box")
"""Receptacles that must be opened before something goes in (and are closed again after)."""

SLICEABLE: frozenset[str] = words("Apple Bread Lettuce Potato Tomato")
"""Types that a knife turns into ``<Type>Sliced`` pieces."""

HEATABLE: frozenset[str] = words("Apple Bread Cup Egg Mug Plate Potato Tomato")
"""What the microwave can heat (sliced pieces of these too)."""

COOLABLE: frozenset[str] = words(
    "Apple Bowl Bread Cup Egg Lettuce Mug Pan Plate Pot Potato Tomato WineBottle"
)
"""What the fridge can cool."""

CLEANABLE: frozenset[str] = words(
    """Apple Bowl ButterKnife Cloth Cup DishSponge Egg Fork Kettle Knife Ladle Lettuce Mug Pan
    Plate Pot Potato SoapBar Spatula Spoon Tomato"""
)
CHANGEABLE: dict[str, frozenset[str]] = {"Heat": HEATABLE, "Cool": COOLABLE, "Clean": CLEANABLE}
"""What each state-change task can be applied to."""
STATE_AFTER: dict[str, str] = {"Heat": "hot", "Cool": "cold", "Clean": "clean"}
"""The state each state-change task leaves its object in."""
"""What rinsing in the sink can clean."""

LAMPS: tuple[str, ...] = ("DeskLamp", "FloorLamp")
"""Lamps, in order of preference when an instruction just says "lamp" (desk lamps are the
more common kind in ALFRED's rooms)."""

KNIVES: tuple[str, ...] = ("Knife", "ButterKnife")
"""Tools that can slice."""

TOGGLEABLE: frozenset[str] = words(
    "DeskLamp FloorLamp Microwave Faucet CoffeeMachine Toaster StoveKnob LightSwitch Television Laptop"
)
"""Things that switch on and off."""

_TABLE_TOP = (PICKUPABLE - {"Pillow", "Plunger", "ScrubBrush", "TeddyBear", "Towel", "Boots"}) | {
    "PaperTowel",
    "ToiletPaperRoll",
}
_BOWL_PLATE = _expand(
    """Apple(Sliced) ButterKnife CD Candle CellPhone Cloth CreditCard DishSponge Egg Fork KeyChain
    Knife Ladle Lettuce(Sliced) Mug PaperTowel Pen Pencil Potato(Sliced) Spatula Spoon
    Tomato(Sliced) Watch"""
)
_PAN_POT = _expand(
    "Apple(Sliced) ButterKnife DishSponge Egg Fork Knife Ladle Lettuce(Sliced) Potato(Sliced) Spatula Spoon Tomato(Sliced)"
)
_SEATS = words(
    "BasketBall Book Box CellPhone Cloth CreditCard KeyChain Laptop Newspaper Pillow RemoteControl"
)
_TOILET = words(
    "Candle Cloth DishSponge HandTowel Newspaper PaperTowel SoapBar SoapBottle SprayBottle TissueBox ToiletPaper ToiletPaperRoll"
)
_DESK = words(
    """AlarmClock BasketBall Book Bowl Box CD Candle CellPhone Cloth CreditCard Cup Glassbottle
    KeyChain Laptop Mug Newspaper Pen Pencil Plate RemoteControl SprayBottle Statue TennisRacket
    TissueBox ToiletPaper ToiletPaperRoll Vase Watch WateringCan WineBottle"""
)

ACCEPTS: dict[str, frozenset[str]] = {
    "CounterTop": _TABLE_TOP,
    "DiningTable": _TABLE_TOP,
    "CoffeeTable": _TABLE_TOP,
    "SideTable": _TABLE_TOP,
    "Shelf": words(
        """AlarmClock Book Bowl Box CD Candle CellPhone Cloth CreditCard Cup DishSponge Glassbottle
        HandTowel Kettle KeyChain Mug Newspaper PaperTowel Pen Pencil PepperShaker Plate Pot
        RemoteControl SaltShaker SoapBar SoapBottle SprayBottle Statue TissueBox ToiletPaper
        ToiletPaperRoll Vase Watch WateringCan WineBottle"""
    ),
    "Desk": _DESK | {"SoapBottle"},
    "Dresser": _DESK,
    "Cabinet": words(
        """Book Bowl Box CD Candle Cloth Cup DishSponge Glassbottle HandTowel Kettle Ladle Mug
        Newspaper Pan PepperShaker Plate Plunger Pot SaltShaker SoapBar SoapBottle SprayBottle
        TissueBox ToiletPaper ToiletPaperRoll Vase WateringCan WineBottle"""
    ),
    "Drawer": words(
        """Book ButterKnife CD Candle CellPhone Cloth CreditCard DishSponge Fork HandTowel KeyChain
        Knife Ladle Newspaper Pen Pencil PepperShaker RemoteControl SaltShaker SoapBar SoapBottle
        Spatula Spoon SprayBottle TissueBox ToiletPaper ToiletPaperRoll Watch WateringCan"""
    ),
    "SinkBasin": _expand(
        """Apple(Sliced) Bowl ButterKnife Cloth Cup DishSponge Egg Fork Glassbottle HandTowel Kettle
        Knife Ladle Lettuce(Sliced) Mug Pan Plate Pot Potato(Sliced) SoapBar Spatula Spoon
        Tomato(Sliced)"""
    ),
    "BathtubBasin": words("Cloth DishSponge HandTowel SoapBar"),
    "GarbageCan": _expand(
        """Apple(Sliced) Bread(Sliced) CD Cloth DishSponge Egg HandTowel Lettuce(Sliced) Newspaper
        PaperTowel Pen Pencil Potato(Sliced) SoapBar SoapBottle SprayBottle TissueBox ToiletPaper
        ToiletPaperRoll Tomato(Sliced) WineBottle"""
    ),
    "Fridge": _expand(
        "Apple(Sliced) Bowl Bread(Sliced) Cup Egg Glassbottle Lettuce(Sliced) Mug Pan Plate Pot Potato(Sliced) Tomato(Sliced) WineBottle"
    ),
    "Microwave": _expand(
        "Apple(Sliced) Bowl Bread(Sliced) Cup Egg Glassbottle Mug Plate Potato(Sliced) Tomato(Sliced)"
    ),
    "Box": words(
        "AlarmClock Book CD Candle CellPhone Cloth CreditCard DishSponge Glassbottle KeyChain Mug PaperTowel Pen Pencil RemoteControl Statue TissueBox Vase Watch"
    ),
    "Bowl": _BOWL_PLATE | {"RemoteControl"},
    "Plate": _BOWL_PLATE | {"AlarmClock", "Book", "Glassbottle", "TissueBox"},
    "Pan": _PAN_POT,
    "Pot": _PAN_POT,
    "Mug": words("ButterKnife Fork KeyChain Knife Pen Pencil Spoon Watch"),
    "Cup": words("ButterKnife Fork Spoon"),
    "ArmChair": _SEATS,
    "Sofa": _SEATS,
    "Ottoman": _SEATS,
    "Bed": words("BaseballBat BasketBall Book CellPhone Laptop Newspaper Pillow TennisRacket"),
    "Toilet": _TOILET,
    "Cart": (_TOILET - {"Newspaper"}) | {"Mug", "Plunger", "Statue", "Vase"},
    "Safe": words("CD CellPhone CreditCard KeyChain Statue Vase Watch"),
    "CoffeeMachine": words("Mug"),
    "StoveBurner": words("Kettle Pan Pot"),
    "Toaster": words("BreadSliced"),
    "ToiletPaperHanger": words("ToiletPaper ToiletPaperRoll"),
    "HandTowelHolder": words("HandTowel"),
    "TowelHolder": words("Towel"),
    "LaundryHamper": words("Cloth"),
    "TVStand": words("TissueBox"),
}
"""Receptacle → the object types it takes (ALFRED's ``VAL_RECEPTACLE_OBJECTS``)."""

RECEPTACLES: frozenset[str] = frozenset(ACCEPTS)
"""Types that can hold other objects."""

SINGLE_PURPOSE: dict[str, frozenset[str]] = {
    r: objs for r, objs in ACCEPTS.items() if len(objs) <= 3
}
"""Receptacles that take only a few types (a coffee machine takes a mug, not a cup)."""

PLACE_TYPES: frozenset[str] = RECEPTACLES | {"Sink", "Bathtub", "Chair", "DeskLamp", "FloorLamp"}
"""Types that name where something is or goes."""

NOT_PICKUPABLE: frozenset[str] = (RECEPTACLES - frozenset(MOVABLE_RECEPTACLES)) | (
    TOGGLEABLE - {"Laptop"}
)
"""Furniture, fixtures and appliances: never picked up."""


def accepts(receptacle: str, obj: str) -> bool:
    """Whether ``obj`` can be put in or on ``receptacle`` (unknown receptacles take anything)."""
    if receptacle not in ACCEPTS:
        return True
    return obj in ACCEPTS[receptacle]


ALFRED_TYPES: tuple[str, ...] = tuple(
    sorted(
        words(
            """AlarmClock Apple ArmChair BaseballBat BasketBall Bathtub BathtubBasin Bed Blinds Book
            Boots Bowl Box Bread ButterKnife Cabinet Candle Cart CD CellPhone Chair Cloth
            CoffeeMachine CounterTop CreditCard Cup Curtains Desk DeskLamp DishSponge Drawer Dresser
            Egg FloorLamp Footstool Fork Fridge GarbageCan Glassbottle HandTowel HandTowelHolder
            HousePlant Kettle KeyChain Knife Ladle Laptop LaundryHamper LaundryHamperLid Lettuce
            LightSwitch Microwave Mirror Mug Newspaper Ottoman Painting Pan PaperTowel PaperTowelRoll
            Pen Pencil PepperShaker Pillow Plate Plunger Poster Pot Potato RemoteControl Safe
            SaltShaker ScrubBrush Shelf ShowerDoor ShowerGlass Sink SinkBasin SoapBar SoapBottle Sofa
            Spatula Spoon SprayBottle Statue StoveBurner StoveKnob DiningTable CoffeeTable SideTable
            TeddyBear Television TennisRacket TissueBox Toaster Toilet ToiletPaper ToiletPaperHanger
            ToiletPaperRoll Tomato Towel TowelHolder TVStand Vase Watch WateringCan Window WineBottle
            AppleSliced BreadSliced LettuceSliced PotatoSliced TomatoSliced Faucet"""
        )
    )
)
"""ALFRED's object vocabulary (``gen/constants.py``), the sliced pieces and the faucet: the
vocabulary assumed when a prompt lists no objects."""
