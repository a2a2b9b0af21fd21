"""ALFRED-format records and ALFRED's object vocabulary, for plan-accuracy evaluation.

The records themselves are read by :mod:`workbench.session.alfred_records`.
"""

from __future__ import annotations

from workbench.core.types import HOUSEHOLD_ACTIONS, Vocabulary

ALFRED_OBJECTS: tuple[str, ...] = (
    "AlarmClock",
    "Apple",
    "AppleSliced",
    "ArmChair",
    "BaseballBat",
    "BasketBall",
    "Bathtub",
    "BathtubBasin",
    "Bed",
    "Blinds",
    "Book",
    "Boots",
    "Bowl",
    "Box",
    "Bread",
    "BreadSliced",
    "ButterKnife",
    "CD",
    "Cabinet",
    "Candle",
    "Cart",
    "CellPhone",
    "Chair",
    "Cloth",
    "CoffeeMachine",
    "CoffeeTable",
    "CounterTop",
    "CreditCard",
    "Cup",
    "Curtains",
    "Desk",
    "DeskLamp",
    "DiningTable",
    "DishSponge",
    "Drawer",
    "Dresser",
    "Egg",
    "Faucet",
    "FloorLamp",
    "Footstool",
    "Fork",
    "Fridge",
    "GarbageCan",
    "Glassbottle",
    "HandTowel",
    "HandTowelHolder",
    "HousePlant",
    "Kettle",
    "KeyChain",
    "Knife",
    "Ladle",
    "Laptop",
    "LaundryHamper",
    "LaundryHamperLid",
    "Lettuce",
    "LettuceSliced",
    "LightSwitch",
    "Microwave",
    "Mirror",
    "Mug",
    "Newspaper",
    "Ottoman",
    "Painting",
    "Pan",
    "PaperTowel",
    "PaperTowelRoll",
    "Pen",
    "Pencil",
    "PepperShaker",
    "Pillow",
    "Plate",
    "Plunger",
    "Poster",
    "Pot",
    "Potato",
    "PotatoSliced",
    "RemoteControl",
    "Safe",
    "SaltShaker",
    "ScrubBrush",
    "Shelf",
    "ShowerDoor",
    "ShowerGlass",
    "SideTable",
    "Sink",
    "SinkBasin",
    "SoapBar",
    "SoapBottle",
    "Sofa",
    "Spatula",
    "Spoon",
    "SprayBottle",
    "Statue",
    "StoveBurner",
    "StoveKnob",
    "TVStand",
    "TeddyBear",
    "Television",
    "TennisRacket",
    "TissueBox",
    "Toaster",
    "Toilet",
    "ToiletPaper",
    "ToiletPaperHanger",
    "ToiletPaperRoll",
    "Tomato",
    "TomatoSliced",
    "Towel",
    "TowelHolder",
    "Vase",
    "Watch",
    "WateringCan",
    "Window",
    "WineBottle",
)
"""ALFRED's 108 object types (``gen/constants.py``), the sliced pieces, and the sink's Faucet."""

TASK_TYPES = ("Heat", "Cool", "Clean", "Pick Two", "Stack", "Pick", "Examine")
"""In the paper's Table 2 order."""

PAPER_TABLE2 = {
    "Heat": (16.18, 39.71),
    "Cool": (10.09, 68.81),
    "Clean": (16.81, 78.76),
    "Pick Two": (12.35, 16.05),
    "Stack": (11.01, 11.01),
    "Pick": (16.00, 43.00),
    "Examine": (36.99, 40.46),
}
"""Subgoal ACC (%) by task type in the paper's Table 2: (LLM-Planner, Socratic Planner)."""

ALFRED_RULES = (
    "Only one object can be held at a time. "
    "To slice something, hold a knife or a butter knife; put the knife down before picking up a slice. "
    "The microwave heats what is inside it when it is switched on with its door closed. "
    "The fridge cools what is inside it when its door is closed. "
    "An object in the sink basin becomes clean when the faucet is switched on. "
    "Openable receptacles (fridge, microwave, cabinet, drawer, safe, box) must be open to put things "
    "in or take things out. "
    "To look at an object under a lamp, hold it and switch the lamp on."
)


def alfred_vocabulary() -> Vocabulary:
    """The vocabulary the planner gets for ALFRED records: every ALFRED type."""
    return Vocabulary(
        scene="alfred",
        actions=list(HOUSEHOLD_ACTIONS),
        object_types=sorted(ALFRED_OBJECTS),
        rules=ALFRED_RULES,
    )


__all__ = [
    "ALFRED_OBJECTS",
    "ALFRED_RULES",
    "PAPER_TABLE2",
    "TASK_TYPES",
    "alfred_vocabulary",
]
