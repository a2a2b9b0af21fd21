"""ALFRED-format records and ALFRED's object vocabulary, for plan-accuracy evaluation.

A record is one JSON object per line with at least ``id``, ``task_type``, ``instruction`` and
``expert_subgoals`` (``[action, object, receptacle or null]`` triples); the shared ALFRED files
and any file in the same format load here.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from workbench.core.errors import ConfigError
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


class AlfredRecord(BaseModel):
    model_config = ConfigDict(extra="allow")
    id: str
    task_type: str
    instruction: str
    expert_subgoals: list[list[Any]] = Field(default_factory=list)
    pddl_params: dict[str, Any] = Field(default_factory=dict)


def load_records(path: Path | str, limit: int | None = None) -> list[AlfredRecord]:
    """Read a JSONL file of ALFRED-format records; a bad line is an error naming its number."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"dataset not found: {path}")
    out: list[AlfredRecord] = []
    with path.open(encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            if not line.strip():
                continue
            try:
                out.append(AlfredRecord.model_validate(json.loads(line)))
            except (json.JSONDecodeError, ValidationError) as e:
                raise ConfigError(
                    f"{path}: line {n} is not an ALFRED record ({e.__class__.__name__})"
                ) from None
            if limit is not None and len(out) >= limit:
                break
    if not out:
        raise ConfigError(f"{path}: no records")
    return out


def alfred_vocabulary() -> Vocabulary:
    """The vocabulary the planner gets for ALFRED records: every ALFRED type."""
    return Vocabulary(
        scene="alfred",
        actions=list(HOUSEHOLD_ACTIONS),
        object_types=sorted(ALFRED_OBJECTS),
        rules=ALFRED_RULES,
    )
