"""Closed-loop task suites: instructions with ALFRED goal conditions, generated from templates.

Each task is (id, task type, instruction, goal, seed). Instructions are written from varied
paraphrase templates over different objects and receptacles, so a planner tuned to one wording
does not pass the suite. Suites are registered by scene id.
"""

from __future__ import annotations

import re

from workbench.core.tasks import Task
from workbench.core.types import Goal


def natural(type_name: str) -> str:
    """``SaltShaker`` → ``salt shaker``; receptacles get their everyday names."""
    special = {
        "CounterTop": "counter",
        "SinkBasin": "sink",
        "StoveBurner": "stove",
        "CoffeeMachine": "coffee maker",
        "GarbageCan": "trash can",
        "Fridge": "fridge",
        "DeskLamp": "desk lamp",
    }
    if type_name in special:
        return special[type_name]
    if type_name.endswith("Sliced"):
        return natural(type_name[: -len("Sliced")]) + " slice"
    return re.sub(r"(?<!^)([A-Z])", r" \1", type_name).lower()


# (object, destination, sliced) per task type; the kitchen holds every type named here.
_PICK = [
    ("Apple", "DiningTable", False),
    ("Mug", "CounterTop", False),
    ("Book", "DiningTable", False),
    ("CellPhone", "CounterTop", False),
    ("Potato", "Fridge", False),
    ("Bowl", "DiningTable", False),
    ("Spoon", "Drawer", False),
    ("Tomato", "SinkBasin", False),
    ("Egg", "Fridge", False),
    ("Plate", "CounterTop", False),
    ("SaltShaker", "DiningTable", False),
    ("Pan", "StoveBurner", False),
    ("Bread", "GarbageCan", True),
    ("Kettle", "StoveBurner", False),
    ("Fork", "SinkBasin", False),
    ("Lettuce", "DiningTable", True),
    ("PepperShaker", "Cabinet", False),
    ("Cup", "Cabinet", False),
    ("DishSponge", "GarbageCan", False),
    ("Mug", "CoffeeMachine", False),
]
_EXAMINE = [
    ("Book", False),
    ("CellPhone", False),
    ("Mug", False),
    ("Bowl", False),
    ("Plate", False),
    ("Book", False),
    ("CellPhone", False),
    ("Mug", False),
    ("Bowl", False),
    ("Plate", False),
    ("Book", False),
    ("CellPhone", False),
    ("Mug", False),
    ("Bowl", False),
    ("Plate", False),
    ("Book", False),
    ("CellPhone", False),
    ("Mug", False),
    ("Bowl", False),
    ("Plate", False),
]
_CLEAN = [
    ("Mug", "CoffeeMachine", False),
    ("Plate", "DiningTable", False),
    ("Bowl", "CounterTop", False),
    ("Fork", "DiningTable", False),
    ("Spoon", "Drawer", False),
    ("Knife", "CounterTop", False),
    ("Cup", "Cabinet", False),
    ("Pan", "StoveBurner", False),
    ("Pot", "StoveBurner", False),
    ("DishSponge", "CounterTop", False),
    ("Egg", "Fridge", False),
    ("Lettuce", "DiningTable", False),
    ("Apple", "CounterTop", True),
    ("Tomato", "DiningTable", True),
    ("ButterKnife", "Drawer", False),
    ("Ladle", "CounterTop", False),
    ("Spatula", "DiningTable", False),
    ("Mug", "Cabinet", False),
    ("Potato", "Fridge", True),
    ("Plate", "Cabinet", False),
]
_HEAT = [
    ("Potato", "DiningTable", False),
    ("Apple", "CounterTop", False),
    ("Mug", "CoffeeMachine", False),
    ("Bread", "DiningTable", True),
    ("Egg", "CounterTop", False),
    ("Tomato", "SinkBasin", True),
    ("Cup", "DiningTable", False),
    ("Plate", "CounterTop", False),
    ("Potato", "GarbageCan", True),
    ("Apple", "Fridge", True),
    ("Mug", "DiningTable", False),
    ("Egg", "SinkBasin", False),
    ("Bread", "CounterTop", True),
    ("Tomato", "DiningTable", False),
    ("Potato", "CounterTop", False),
    ("Apple", "DiningTable", True),
    ("Cup", "CounterTop", False),
    ("Mug", "CounterTop", False),
    ("Potato", "Fridge", False),
    ("Egg", "DiningTable", False),
]
_COOL = [
    ("Apple", "DiningTable", True),
    ("Lettuce", "CounterTop", False),
    ("Tomato", "DiningTable", False),
    ("Potato", "CounterTop", True),
    ("Mug", "CoffeeMachine", False),
    ("Bread", "DiningTable", True),
    ("Bowl", "CounterTop", False),
    ("Cup", "DiningTable", False),
    ("Egg", "CounterTop", False),
    ("Pan", "StoveBurner", False),
    ("Pot", "DiningTable", False),
    ("Plate", "CounterTop", False),
    ("WineBottle", "DiningTable", False),
    ("Apple", "Microwave", False),
    ("Tomato", "CounterTop", True),
    ("Lettuce", "DiningTable", True),
    ("Potato", "SinkBasin", False),
    ("Mug", "DiningTable", False),
    ("Egg", "GarbageCan", False),
    ("Apple", "CounterTop", False),
]
_PICK_TWO = [
    ("Apple", "DiningTable"),
    ("Potato", "CounterTop"),
    ("Mug", "DiningTable"),
    ("Fork", "Drawer"),
    ("Spoon", "DiningTable"),
    ("SaltShaker", "CounterTop"),
    ("Apple", "Fridge"),
    ("Potato", "SinkBasin"),
    ("Mug", "CounterTop"),
    ("Fork", "CounterTop"),
    ("Spoon", "SinkBasin"),
    ("SaltShaker", "DiningTable"),
    ("Apple", "CounterTop"),
    ("Potato", "DiningTable"),
    ("Mug", "SinkBasin"),
    ("Fork", "DiningTable"),
    ("Spoon", "CounterTop"),
    ("SaltShaker", "Cabinet"),
    ("Apple", "GarbageCan"),
    ("Potato", "Fridge"),
]
_STACK = [
    ("Apple", "Bowl", "DiningTable", False),
    ("Fork", "Mug", "CounterTop", False),
    ("Spoon", "Cup", "DiningTable", False),
    ("Potato", "Pot", "StoveBurner", False),
    ("Egg", "Pan", "StoveBurner", False),
    ("Tomato", "Plate", "DiningTable", False),
    ("Apple", "Plate", "CounterTop", True),
    ("Knife", "Plate", "DiningTable", False),
    ("Spoon", "Bowl", "CounterTop", False),
    ("Egg", "Bowl", "DiningTable", False),
    ("Potato", "Pan", "DiningTable", True),
    ("Fork", "Plate", "DiningTable", False),
    ("Tomato", "Bowl", "CounterTop", True),
    ("ButterKnife", "Mug", "DiningTable", False),
    ("Apple", "Pot", "CounterTop", False),
    ("Lettuce", "Plate", "CounterTop", True),
    ("Spoon", "Mug", "CounterTop", False),
    ("Egg", "Plate", "CounterTop", False),
    ("Potato", "Bowl", "Fridge", False),
    ("Fork", "Cup", "CounterTop", False),
]

_PHRASES: dict[str, list[str]] = {
    "Pick": [
        "Put {a} {o} on the {r}.",
        "Move {a} {o} to the {r}.",
        "Place {a} {o} in the {r}.",
        "Take {a} {o} and set it on the {r}.",
        "Pick up {a} {o}, then put it in the {r}.",
    ],
    "Examine": [
        "Look at the {o} under the lamp.",
        "Examine {a} {o} by the light of the desk lamp.",
        "Pick up the {o} and turn on the lamp.",
        "Hold the {o} and switch on the desk lamp to inspect it.",
        "Study the {o} in the lamp light.",
    ],
    "Clean": [
        "Clean {a} {o} and put it on the {r}.",
        "Rinse off {a} {o} and place it in the {r}.",
        "Wash the {o}, then put it on the {r}.",
        "Put a clean {o} in the {r}.",
        "Rinse {a} {o} in the sink and set it on the {r}.",
    ],
    "Heat": [
        "Put a heated {o} on the {r}.",
        "Warm up {a} {o} in the microwave, then place it on the {r}.",
        "Microwave the {o} and put it in the {r}.",
        "Cook {a} {o} and set it on the {r}.",
        "Place a hot {o} in the {r}.",
    ],
    "Cool": [
        "Put a chilled {o} on the {r}.",
        "Cool {a} {o} in the fridge and put it on the {r}.",
        "Place a cold {o} in the {r}.",
        "Chill the {o}, then set it on the {r}.",
        "Refrigerate {a} {o} and then move it to the {r}.",
    ],
    "Pick Two": [
        "Put two {os} on the {r}.",
        "Place both {os} in the {r}.",
        "Move two {os} to the {r}.",
        "Put a pair of {os} on the {r}.",
        "Take two {os} and put them in the {r}.",
    ],
    "Stack": [
        "Put {a} {o} in a {m} and put the {m} on the {r}.",
        "Place the {m} with {a} {o} in it on the {r}.",
        "Carry {a} {o} in a {m} to the {r}.",
        "Put {a} {o} into the {m}, then move the {m} to the {r}.",
        "Set a {m} holding {a} {o} on the {r}.",
    ],
}

_TYPE_PREFIX = {
    "Pick": "pick",
    "Examine": "examine",
    "Clean": "clean",
    "Heat": "heat",
    "Cool": "cool",
    "Pick Two": "picktwo",
    "Stack": "stack",
}


def _article(word: str) -> str:
    return "an" if word[:1] in "aeiou" else "a"


def _plural(word: str) -> str:
    if word.endswith(("sh", "ch", "s")) or word.endswith("to"):
        return word + "es"
    return word + "s"


def _obj_words(obj: str, sliced: bool) -> str:
    return f"{natural(obj)} slice" if sliced else natural(obj)


def kitchen_suite(scene: str = "kitchen-v1") -> list[Task]:
    """Twenty tasks for each of ALFRED's seven task types (140 in all)."""
    tasks: list[Task] = []

    def add(kind: str, i: int, text: str, goal: Goal) -> None:
        tasks.append(
            Task(
                id=f"{_TYPE_PREFIX[kind]}-{i + 1:02d}",
                task_type=kind,
                instruction=text,
                goal=goal,
                seed=1000 * (list(_PHRASES).index(kind) + 1) + i,
                scene=scene,
            )
        )

    for kind, rows in (("Pick", _PICK), ("Clean", _CLEAN), ("Heat", _HEAT), ("Cool", _COOL)):
        for i, (obj, dest, sliced) in enumerate(rows):
            o = _obj_words(obj, sliced)
            text = _PHRASES[kind][i % 5].format(a=_article(o), o=o, r=natural(dest))
            add(
                kind,
                i,
                text,
                Goal(task_type=kind, object_target=obj, parent_target=dest, object_sliced=sliced),
            )
    for i, (obj, sliced) in enumerate(_EXAMINE):
        o = _obj_words(obj, sliced)
        text = _PHRASES["Examine"][i % 5].format(a=_article(o), o=o)
        add(
            "Examine",
            i,
            text,
            Goal(task_type="Examine", object_target=obj, toggle_target="DeskLamp"),
        )
    for i, (obj, dest) in enumerate(_PICK_TWO):
        text = _PHRASES["Pick Two"][i % 5].format(os=_plural(natural(obj)), r=natural(dest))
        add("Pick Two", i, text, Goal(task_type="Pick Two", object_target=obj, parent_target=dest))
    for i, (obj, m, dest, sliced) in enumerate(_STACK):
        o = _obj_words(obj, sliced)
        text = _PHRASES["Stack"][i % 5].format(a=_article(o), o=o, m=natural(m), r=natural(dest))
        add(
            "Stack",
            i,
            text,
            Goal(
                task_type="Stack",
                object_target=obj,
                mrecep_target=m,
                parent_target=dest,
                object_sliced=sliced,
            ),
        )
    return tasks
