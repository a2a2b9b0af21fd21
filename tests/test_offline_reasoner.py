"""The offline reasoner: language understanding, plans, self-QA, vision calls, re-planning and
the chat-model protocol (streaming, cancel, determinism, usage)."""

from __future__ import annotations

import json
import re
import threading
from pathlib import Path

import pytest

from workbench.core.errors import CancelledError
from workbench.core.types import Detection, Subgoal
from workbench.language.affordances import ALFRED_TYPES
from workbench.llm.offline import (
    OfflineReasoner,
    build_plan,
    interpret,
    parse_plan,
    read_qa,
    write_cot,
    write_std,
)
from workbench.llm.protocol import ChatRequest, ImagePart, Message, TextPart

VOCAB = list(ALFRED_TYPES)
OBJECTS = ", ".join(VOCAB)
ACTIONS = "Pickup, Put, Open, Close, ToggleOn, ToggleOff, Slice"
DATA = Path(__file__).resolve().parents[2] / "shared" / "data" / "alfred" / "valid_seen.jsonl"


def request(
    template: str,
    purpose: str | None = None,
    images: list[list[Detection]] | None = None,
    **inputs: str,
) -> ChatRequest:
    content: list[TextPart | ImagePart] = [TextPart(text=f"{template}: {inputs}")]
    for dets in images or []:
        content.append(ImagePart(jpeg_b64="", detections=dets))
    return ChatRequest(
        purpose=purpose or template,
        template=template,
        template_hash="test",
        messages=[Message(role="user", content=content)],
        inputs=inputs,
        vision=bool(images),
    )


def det(type_: str, **attributes: bool) -> Detection:
    return Detection(
        type=type_, instance=f"{type_}_1", bbox=(0, 0, 20, 20), pixels=400, attributes=attributes
    )


def plan_for(reasoner: OfflineReasoner, instruction: str, objects: str = OBJECTS) -> list[Subgoal]:
    common = {"instruction": instruction, "actions": ACTIONS, "objects": objects, "rules": "(none)"}
    qa = reasoner.generate(request("std", **common)).text
    return parse_plan(reasoner.generate(request("tp", qa=qa, **common)).text)


@pytest.fixture(scope="module")
def reasoner() -> OfflineReasoner:
    return OfflineReasoner()


# -- language understanding -----------------------------------------------------------------
# (instruction, task type, target, sliced, container, destination or lamp) — sentences written
# for this test, not taken from the dataset.
READINGS = [
    (
        "Warm up a mug in the microwave and set it on the counter.",
        "Heat",
        "Mug",
        False,
        "",
        "CounterTop",
    ),
    (
        "Microwave the potato, then leave it on the kitchen table.",
        "Heat",
        "Potato",
        False,
        "",
        "DiningTable",
    ),
    ("Put a hot slice of bread on the countertop.", "Heat", "Bread", True, "", "CounterTop"),
    ("cook an egg and put it in the fridge", "Heat", "Egg", False, "", "Fridge"),
    (
        "Refrigerate a tomato, then place it on the dining table.",
        "Cool",
        "Tomato",
        False,
        "",
        "DiningTable",
    ),
    ("Set a chilled bottle on the shelf", "Cool", "WineBottle", False, "", "Shelf"),
    ("Chill the pan and return it to the stove.", "Cool", "Pan", False, "", "StoveBurner"),
    (
        "Put the egg in the fridge to cool it, then put it on the counter",
        "Cool",
        "Egg",
        False,
        "",
        "CounterTop",
    ),
    ("Rinse off a plate and put it in the cupboard.", "Clean", "Plate", False, "", "Cabinet"),
    ("After washing the pot, set it on the stove burner", "Clean", "Pot", False, "", "StoveBurner"),
    (
        "Wash a cup in the sink and put it in the coffee maker",
        "Clean",
        "Mug",
        False,
        "",
        "CoffeeMachine",
    ),
    (
        "Cut a loaf of bread and put a piece on the side table.",
        "Pick",
        "Bread",
        True,
        "",
        "SideTable",
    ),
    (
        "Look at the alarm clock under the desk lamp.",
        "Examine",
        "AlarmClock",
        False,
        "",
        "DeskLamp",
    ),
    ("Hold the book while switching on the floor lamp", "Examine", "Book", False, "", "FloorLamp"),
    ("Turn the light on while holding a cell phone", "Examine", "CellPhone", False, "", "DeskLamp"),
    ("Move both pencils to the desk.", "Pick Two", "Pencil", False, "", "Desk"),
    ("Put a pair of candles on the toilet tank", "Pick Two", "Candle", False, "", "Toilet"),
    ("Carry two remotes over to the armchair", "Pick Two", "RemoteControl", False, "", "ArmChair"),
    ("Put a pencil in a mug and the mug on the desk.", "Stack", "Pencil", False, "Mug", "Desk"),
    ("carry the spoon in the pot to the table", "Stack", "Spoon", False, "Pot", "DiningTable"),
    (
        "Place a bowl holding a key chain on the dresser",
        "Stack",
        "KeyChain",
        False,
        "Bowl",
        "Dresser",
    ),
    (
        "Set a plate with a slice of tomato on it on the counter",
        "Stack",
        "Tomato",
        True,
        "Plate",
        "CounterTop",
    ),
    ("Take the mug in the sink to the coffee maker.", "Pick", "Mug", False, "", "CoffeeMachine"),
    ("Bring the apple from the fridge to the counter.", "Pick", "Apple", False, "", "CounterTop"),
    ("Toss the newspaper into the trash", "Pick", "Newspaper", False, "", "GarbageCan"),
    ("Put the phone on the couch", "Pick", "CellPhone", False, "", "Sofa"),
    ("Drop the keys on the night stand", "Pick", "KeyChain", False, "", "SideTable"),
    ("Plcae the spatual in the drawr", "Pick", "Spatula", False, "", "Drawer"),
    ("Put a chiled tomatoe on the tabel", "Cool", "Tomato", False, "", "DiningTable"),
    # a glass takes a butter knife, not a large knife
    (
        "Set a glass with a knife in it on the dining table",
        "Stack",
        "ButterKnife",
        False,
        "Cup",
        "DiningTable",
    ),
    # a slice word between the carried object and "in it"
    (
        "Set a pan with a tomato slice in it on the stove",
        "Stack",
        "Tomato",
        True,
        "Pan",
        "StoveBurner",
    ),
    # a second state verb names where the object ends up
    ("Warm a mug and then chill it.", "Heat", "Mug", False, "", "Fridge"),
    ("Cool an egg and microwave it", "Cool", "Egg", False, "", "Microwave"),
    # the container carries the object into the appliance
    ("Microwave an egg in a bowl", "Stack", "Egg", False, "Bowl", "Microwave"),
    ("Cool an apple slice in a bowl", "Stack", "Apple", True, "Bowl", "Fridge"),
    ("Put a chilled potato in a pot in the fridge", "Stack", "Potato", False, "Pot", "Fridge"),
    # "it" is the container moved before
    ("Carry a bowl to the desk, then put the watch in it", "Stack", "Watch", False, "Bowl", "Desk"),
    # a large spoon is a ladle
    ("Put the big spoon in the sink", "Pick", "Ladle", False, "", "SinkBasin"),
    # misspelt "the" and "with"
    (
        "Set teh bowl wiht a key chain in it on the shelf",
        "Stack",
        "KeyChain",
        False,
        "Bowl",
        "Shelf",
    ),
    # "light" before a colour is a shade, not a lamp
    ("Put the light blue vase on the shelf", "Pick", "Vase", False, "", "Shelf"),
]


# (instruction, task type, target): how many of the object are wanted, read from the words alone
COUNTS = [
    # colours joined by "and" describe one thing when its noun is singular, several when plural
    ("Put the red and white mug on the shelf", "Pick", "Mug"),
    ("Put the green and black pen in the drawer", "Pick", "Pen"),
    ("Put the red and white mugs on the shelf", "Pick Two", "Mug"),
    ("Put two red apples in the fridge", "Pick Two", "Apple"),
    ("Place both keys on the table", "Pick Two", "KeyChain"),
    ("Put a pair of pencils on the desk", "Pick Two", "Pencil"),
    ("Set a fork and another fork in the drawer", "Pick Two", "Fork"),
    ("Put all the pencils in the drawer", "Pick Two", "Pencil"),
    ("Put the apples in the bowl one at a time", "Pick Two", "Apple"),
    ("Place one vase on the table", "Pick", "Vase"),
    # "the other" names the second of a pair once one has been named
    ("Put a pen in the drawer and the other pen on the desk", "Pick Two", "Pen"),
    ("Carry one candle to the shelf, then the other one", "Pick Two", "Candle"),
    ("Set the bowl on the table and then the second bowl", "Pick Two", "Bowl"),
    ("Put one candle on the shelf, then a second one", "Pick Two", "Candle"),
    ("Grab the other pen and put it in the drawer", "Pick", "Pen"),
    ("Set the candle next to the other one", "Pick", "Candle"),
    ("Put the candle on the second one of the shelves", "Pick", "Candle"),
    ("Put the pen in the drawer next to the other pen", "Pick", "Pen"),
    ("Set the bowl on the second shelf", "Pick", "Bowl"),
]


@pytest.mark.parametrize(("text", "task", "target"), COUNTS, ids=[c[0][:40] for c in COUNTS])
def test_how_many_are_wanted(text: str, task: str, target: str) -> None:
    a = interpret(text, VOCAB)
    assert (a.task_type, a.object_target) == (task, target), a.cues


def test_lamp_words_name_a_kind_only_with_a_word_of_their_own() -> None:
    # "lamp light" says "lamp" twice: where the lamp stands decides, as for a plain "lamp"
    by_sofa = interpret("Look at the pillow by the lamp light next to the sofa", VOCAB)
    assert by_sofa.toggle_target == "FloorLamp", by_sofa.cues
    on_desk = interpret("Hold the pen up to the lamp light on the desk", VOCAB)
    assert on_desk.toggle_target == "DeskLamp", on_desk.cues
    # a word that is not a lamp word names the kind, whatever stands around it
    named = interpret("Look at the pillow by the floor lamp next to the desk", VOCAB)
    assert named.toggle_target == "FloorLamp", named.cues


@pytest.mark.parametrize(
    ("text", "task", "target", "sliced", "mrecep", "place"),
    READINGS,
    ids=[r[0][:40] for r in READINGS],
)
def test_interpret_reads_paraphrases(
    text: str, task: str, target: str, sliced: bool, mrecep: str, place: str
) -> None:
    a = interpret(text, VOCAB)
    assert (a.task_type, a.object_target, a.object_sliced, a.mrecep_target) == (
        task,
        target,
        sliced,
        mrecep,
    ), a.cues
    assert (a.toggle_target if task == "Examine" else a.parent_target) == place, a.cues


def test_cutting_inside_a_container_joined_by_as_well_as() -> None:
    a = interpret("Put a tomato in a bowl on the counter as well as slice it.", VOCAB)
    assert (a.task_type, a.object_target, a.mrecep_target, a.cut_in_container) == (
        "Stack",
        "Tomato",
        "Bowl",
        True,
    ), a.cues
    assert [str(s) for s in build_plan(a, VOCAB)] == [
        "Pickup(Bowl)",
        "Put(Bowl, CounterTop)",
        "Pickup(Tomato)",
        "Put(Tomato, Bowl)",
        "Pickup(Knife)",
        "Slice(Tomato)",
    ]


def test_a_container_carried_into_an_appliance_is_planned_as_a_stack() -> None:
    a = interpret("Microwave an egg in a bowl", VOCAB)
    assert [str(s) for s in build_plan(a, VOCAB)] == [
        "Pickup(Egg)",
        "Put(Egg, Bowl)",
        "Pickup(Bowl)",
        "Open(Microwave)",
        "Put(Bowl, Microwave)",
        "Close(Microwave)",
    ]


def test_grounding_follows_the_scene_vocabulary() -> None:
    only_floor = ["Pillow", "FloorLamp", "Sofa"]
    assert interpret("look at the pillow under the lamp", only_floor).toggle_target == "FloorLamp"
    butter = ["ButterKnife", "Apple", "CounterTop", "Drawer", "Faucet", "SinkBasin"]
    a = interpret("rinse the knife and put it in the drawer", butter)
    assert (a.task_type, a.object_target, a.parent_target) == ("Clean", "ButterKnife", "Drawer")
    side = ["Book", "SideTable", "Bed"]
    assert interpret("put the book on the table", side).parent_target == "SideTable"
    # a type the scene lacks is kept as the best guess (the planner flags it)
    assert interpret("put the vase on the shelf", ["Shelf"]).object_target == "Vase"


def test_interpret_records_its_evidence() -> None:
    a = interpret("Put the mug in the sink on the counter", VOCAB)
    assert a.parent_target == "CounterTop"
    assert any("names where it is now" in c for c in a.cues)
    assert {m.type for m in a.mentions} >= {"Mug", "SinkBasin", "CounterTop"}


# (instruction, destination, source): where things go and come from when a place is named by
# its position or by a part of it — sentences written for this test
PLACES = [
    ("Leave the book on the second shelf from the bottom.", "Shelf", ""),
    ("Take the pen from the bottom drawer and put it on the bed.", "Bed", "Drawer"),
    ("Move the watch from the top shelf to the dresser.", "Dresser", ""),
    # a shelf of a closed container is inside it
    ("Put the egg on the lowest shelf of the fridge.", "Fridge", ""),
    ("Set the lettuce in the refrigerator on the middle shelf.", "Fridge", ""),
    ("Put the egg in the fridge on the second from the bottom shelf.", "Fridge", ""),
    ("Put the bowl on a shelf inside the cupboard.", "Cabinet", ""),
    (
        "Get the tomato from the top shelf of the fridge and set it on the table.",
        "DiningTable",
        "Fridge",
    ),
    ("Put the wine bottle in the door of the fridge.", "Fridge", ""),
    # a shelf that only stands near a container is a shelf
    ("Put the vase on the shelf beside the fridge.", "Shelf", ""),
    ("Put the cd on the top shelf of the bookcase.", "Shelf", ""),
    ("Put the pencil in the top drawer of the desk.", "Drawer", ""),
    # things go inside or under a counter in its cupboard
    ("Put the pot under the kitchen counter.", "Cabinet", ""),
    ("Store the pan inside the counter.", "Cabinet", ""),
    ("Stow the bowl in the lower inside of the island.", "Cabinet", ""),
    ("Set the mug down on the counter.", "CounterTop", ""),
    ("Drop the peel in the bin under the counter.", "GarbageCan", ""),
    ("Fetch the sponge from under the sink and set it on the counter.", "CounterTop", "Cabinet"),
    ("Take the shoe box from under the bed and put it on the desk.", "Desk", ""),
    # the seat or arm of a piece of furniture is that furniture
    ("Leave the phone on the seat of the armchair.", "ArmChair", ""),
    ("Put the remote on the arm of the couch.", "Sofa", ""),
]


@pytest.mark.parametrize(("text", "place", "source"), PLACES, ids=[p[0][:40] for p in PLACES])
def test_places_named_by_position_or_part(text: str, place: str, source: str) -> None:
    a = interpret(text, VOCAB)
    assert (a.parent_target, a.source) == (place, source), a.cues


# (instruction, task type, destination, source): a clause between commas that only says where
# the thing is now is neither where it goes nor a place it passes through
WHERE_CLAUSES = [
    ("Move the potato, which is in the fridge, to the counter.", "Pick", "CounterTop", "Fridge"),
    ("Set the cup, sitting in the sink, on the shelf.", "Pick", "Shelf", ""),
    ("Bring the spoon, which was lying in the bowl, to the drawer.", "Pick", "Drawer", ""),
    (
        "Take the mug, which is in the microwave, and put it on the desk.",
        "Pick",
        "Desk",
        "Microwave",
    ),
    # a comma before a second place the object really visits still reads a state change
    ("Put the egg in the fridge, then on the table.", "Cool", "DiningTable", ""),
    (
        "Put the apple in the microwave, which warms it, then on the counter.",
        "Heat",
        "CounterTop",
        "",
    ),
]


@pytest.mark.parametrize(
    ("text", "task", "place", "source"), WHERE_CLAUSES, ids=[w[0][:40] for w in WHERE_CLAUSES]
)
def test_a_clause_of_place_between_commas(text: str, task: str, place: str, source: str) -> None:
    a = interpret(text, VOCAB)
    assert (a.task_type, a.parent_target, a.source) == (task, place, source), a.cues


# (instruction, task type): running water rinses; a run that is not of water does nothing
RUNNING_WATER = [
    ("Run the ladle under the tap and hang it back in the drawer.", "Clean"),
    ("Run some water over the plate, then put it in the cabinet.", "Clean"),
    ("Hold the mug under running water and set it on the counter.", "Clean"),
    ("Run over to the fridge and put the egg in it.", "Pick"),
    ("Put the cup next to the water.", "Pick"),
]


@pytest.mark.parametrize(("text", "task"), RUNNING_WATER, ids=[r[0][:40] for r in RUNNING_WATER])
def test_running_water_rinses(text: str, task: str) -> None:
    assert interpret(text, VOCAB).task_type == task


# (instruction, task type, target, sliced): a state change named by a relative clause of the
# thing ("the tomato that you sliced") or by a verb for warming food again
DONE_STATES = [
    ("Set the potato that you microwaved on the plate.", "Heat", "Potato", False),
    ("Put the cup you have just washed on the shelf.", "Clean", "Cup", False),
    ("Leave the lettuce that you diced in the fridge.", "Pick", "Lettuce", True),
    ("Put the bread you chilled on the counter.", "Cool", "Bread", False),
    ("Reheat the egg, then put it on the counter.", "Heat", "Egg", False),
    ("Boil an egg and set it on the table.", "Heat", "Egg", False),
    ("Thaw the bread and leave it on the plate.", "Heat", "Bread", False),
    # a clause that says what was done with the thing, not to it, is no state change
    ("Put the knife you cut the bread with in the sink.", "Pick", "Knife", False),
    ("Put the mug that you used on the desk.", "Pick", "Mug", False),
]


@pytest.mark.parametrize(
    ("text", "task", "target", "sliced"), DONE_STATES, ids=[d[0][:40] for d in DONE_STATES]
)
def test_a_state_change_done_to_the_thing(text: str, task: str, target: str, sliced: bool) -> None:
    a = interpret(text, VOCAB)
    assert (a.task_type, a.object_target, a.object_sliced) == (task, target, sliced), a.cues


# (instruction, task type, target, container, destination): a thing put into an appliance and
# set down elsewhere afterwards only visits it; one left there ends there
VISITS = [
    ("Put the mug in the fridge, remove it, and set it on the desk.", "Cool", "Mug", "", "Desk"),
    ("Leave the potato in the fridge.", "Pick", "Potato", "", "Fridge"),
    ("Put the apple in the fridge and take the egg out.", "Pick", "Apple", "", "Fridge"),
    ("Take the egg out of the fridge and put it in the sink.", "Pick", "Egg", "", "SinkBasin"),
    ("Carry the box to the armchair.", "Pick", "Box", "", "ArmChair"),
    ("Put the plate on the shelf.", "Pick", "Plate", "", "Shelf"),
]


@pytest.mark.parametrize(
    ("text", "task", "target", "container", "place"),
    VISITS,
    ids=[v[0][:40] for v in VISITS],
)
def test_visits_and_destinations(
    text: str, task: str, target: str, container: str, place: str
) -> None:
    a = interpret(text, VOCAB)
    assert (a.task_type, a.object_target, a.mrecep_target, a.parent_target) == (
        task,
        target,
        container,
        place,
    ), a.cues


# (instruction, task type, target, container, destination): what a container to be moved holds,
# said by a relative clause or by a "with" phrase set off by commas
CARRIED = [
    ("Carry the mug that has a pen in it to the desk.", "Stack", "Pen", "Mug", "Desk"),
    ("Set the bowl which holds an egg in the fridge.", "Stack", "Egg", "Bowl", "Fridge"),
    ("Put the pan, with a spatula in it, on the stove.", "Stack", "Spatula", "Pan", "StoveBurner"),
    # after a place the clause only says which one it is
    ("Drop the pencil in the mug that holds the pen.", "Pick", "Pencil", "", "Mug"),
    ("Put the spoon on the plate, with the fork.", "Pick", "Spoon", "", "Plate"),
]


@pytest.mark.parametrize(
    ("text", "task", "target", "container", "place"), CARRIED, ids=[c[0][:40] for c in CARRIED]
)
def test_what_a_moved_container_holds(
    text: str, task: str, target: str, container: str, place: str
) -> None:
    a = interpret(text, VOCAB)
    assert (a.task_type, a.object_target, a.mrecep_target, a.parent_target) == (
        task,
        target,
        container,
        place,
    ), a.cues


# (instruction, target, destination): names a dictionary gives for the domain's types
DICTIONARY_NAMES = [
    ("Set the wok on the stove.", "Pan", "StoveBurner"),
    ("Put the dutch oven on the burner.", "Pot", "StoveBurner"),
    ("Warm the potato in the oven and leave it on the counter.", "Potato", "CounterTop"),
    ("Put the journal on the desk.", "Book", "Desk"),
    ("Hang the washrag in the tub.", "Cloth", "BathtubBasin"),
    ("Stand the water bottle on the shelf.", "Glassbottle", "Shelf"),
    ("Leave the body wash on the vanity.", "SoapBottle", "CounterTop"),
    ("Put the loo roll on the back of the toilet.", "ToiletPaper", "Toilet"),
    ("Drop the iphone on the futon.", "CellPhone", "Sofa"),
    ("Put the cleaver in the drawer.", "Knife", "Drawer"),
]


@pytest.mark.parametrize(
    ("text", "target", "place"), DICTIONARY_NAMES, ids=[d[0][:40] for d in DICTIONARY_NAMES]
)
def test_dictionary_names_of_things(text: str, target: str, place: str) -> None:
    a = interpret(text, VOCAB)
    assert (a.object_target, a.parent_target) == (target, place), a.cues


# (instruction, task type, target, container): "a bottle with a pump" is a pump bottle; a
# "with" phrase that makes no compound name with its noun says what goes with what
WITH_A_PART = [
    ("Put the bottle with a black pump on the toilet.", "Pick", "SoapBottle", ""),
    ("Set two bottles with pumps on the shelf.", "Pick Two", "SoapBottle", ""),
    ("Stand the bottle with wine in it on the table.", "Pick", "WineBottle", ""),
    ("Carry the box with the pencils in it to the desk.", "Stack", "Pencil", "Box"),
    ("Set the bowl with the apple on the counter.", "Stack", "Apple", "Bowl"),
]


@pytest.mark.parametrize(
    ("text", "task", "target", "container"), WITH_A_PART, ids=[w[0][:40] for w in WITH_A_PART]
)
def test_a_part_named_with_with(text: str, task: str, target: str, container: str) -> None:
    a = interpret(text, VOCAB)
    assert (a.task_type, a.object_target, a.mrecep_target) == (task, target, container), a.cues


def test_furniture_words_name_the_piece_a_dictionary_gives() -> None:
    bedroom = ["Watch", "CellPhone", "Dresser", "Bed", "Desk", "Drawer", "SideTable"]
    assert interpret("Set the watch on the bedside table", bedroom).parent_target == "SideTable"
    assert interpret("Put the phone on the end table", bedroom).parent_target == "SideTable"
    kitchen = ["Egg", "Mug", "CounterTop", "Fridge", "Microwave", "Cabinet", "DiningTable"]
    assert interpret("Leave the mug on the dining table", kitchen).parent_target == "DiningTable"
    assert interpret("Put the mug in the cupboard", kitchen).parent_target == "Cabinet"
    assert interpret("Put the pen on the writing table", VOCAB).parent_target == "Desk"


# -- self-QA and plans ------------------------------------------------------------------------
def test_std_gives_numbered_question_answer_pairs(reasoner: OfflineReasoner) -> None:
    text = reasoner.generate(
        request(
            "std",
            instruction="Put a chilled apple slice on the dining table",
            actions=ACTIONS,
            objects=OBJECTS,
            rules="",
        )
    ).text
    qs = re.findall(r"^Q(\d+): .+$", text, re.M)
    ans = re.findall(r"^A(\d+): .+$", text, re.M)
    assert len(qs) >= 3 and qs == ans
    assert "Knife" in text and "Fridge" in text and "DiningTable" in text


def test_chilled_apple_slice_plan(reasoner: OfflineReasoner) -> None:
    plan = [str(s) for s in plan_for(reasoner, "Put a chilled apple slice on the dining table")]
    assert plan[:2] == ["Pickup(Knife)", "Slice(Apple)"]
    knife_down = next(i for i, s in enumerate(plan) if s.startswith("Put(Knife"))
    cool = plan.index("Pickup(AppleSliced)", knife_down) + 1
    assert plan[cool : cool + 6] == [
        "Open(Fridge)",
        "Put(AppleSliced, Fridge)",
        "Close(Fridge)",
        "Open(Fridge)",
        "Pickup(AppleSliced)",
        "Close(Fridge)",
    ]
    assert plan[-1] == "Put(AppleSliced, DiningTable)"


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        (
            "Heat an egg and put it on the counter",
            "Pickup(Egg) Open(Microwave) Put(Egg, Microwave) Close(Microwave) ToggleOn(Microwave) ToggleOff(Microwave) Open(Microwave) Pickup(Egg) Close(Microwave) Put(Egg, CounterTop)",
        ),
        (
            "Put a rinsed spatula in the drawer",
            "Pickup(Spatula) Put(Spatula, SinkBasin) ToggleOn(Faucet) ToggleOff(Faucet) Pickup(Spatula) Open(Drawer) Put(Spatula, Drawer) Close(Drawer)",
        ),
        (
            "Examine the remote control by the light of the floor lamp",
            "Pickup(RemoteControl) ToggleOn(FloorLamp)",
        ),
        (
            "Put a watch in a bowl and the bowl on the shelf",
            "Pickup(Watch) Put(Watch, Bowl) Pickup(Bowl) Put(Bowl, Shelf)",
        ),
        (
            "Put two spray bottles in the cabinet",
            "Pickup(SprayBottle) Open(Cabinet) Put(SprayBottle, Cabinet) Close(Cabinet) Pickup(SprayBottle) Open(Cabinet) Put(SprayBottle, Cabinet) Close(Cabinet)",
        ),
        (
            "move the rag from the cupboard to the tub",
            "Open(Cabinet) Pickup(Cloth) Close(Cabinet) Put(Cloth, BathtubBasin)",
        ),
        (
            "Take the mug out of the microwave, chill it and put it on the table",
            "Open(Microwave) Pickup(Mug) Close(Microwave) Open(Fridge) Put(Mug, Fridge) Close(Fridge) Open(Fridge) Pickup(Mug) Close(Fridge) Put(Mug, DiningTable)",
        ),
        (
            "Bring both pens from the drawer to the desk",
            "Open(Drawer) Pickup(Pen) Close(Drawer) Put(Pen, Desk) Open(Drawer) Pickup(Pen) Close(Drawer) Put(Pen, Desk)",
        ),
        (
            "Take the apple in the fridge and put it on the counter",
            "Open(Fridge) Pickup(Apple) Close(Fridge) Put(Apple, CounterTop)",
        ),
        (
            "take a dish to the table to put the tissue box on it",
            "Pickup(Plate) Put(Plate, DiningTable) Pickup(TissueBox) Put(TissueBox, Plate)",
        ),
        (
            "Pick up the mug, put the pencil in it and put it on the desk",
            "Pickup(Pencil) Put(Pencil, Mug) Pickup(Mug) Put(Mug, Desk)",
        ),
        (
            "Pick up the laptop and turn on the lamp",
            "Close(Laptop) Pickup(Laptop) ToggleOn(DeskLamp)",
        ),
        (
            "Put the mug from the table in the microwave",
            "Pickup(Mug) Open(Microwave) Put(Mug, Microwave) Close(Microwave)",
        ),
    ],
)
def test_plans_follow_the_expert_skeletons(
    reasoner: OfflineReasoner, text: str, expected: str
) -> None:
    assert " ".join(str(s) for s in plan_for(reasoner, text)) == expected


def test_tp_follows_the_self_qa(reasoner: OfflineReasoner) -> None:
    instruction = "Put a mug on the desk"
    a = interpret(instruction, VOCAB)
    qa = write_std(a, VOCAB).replace("On the Desk.", "On the Shelf.")
    assert read_qa(qa, instruction, VOCAB).parent_target == "Shelf"
    plan = parse_plan(
        reasoner.generate(
            request(
                "tp", instruction=instruction, qa=qa, actions=ACTIONS, objects=OBJECTS, rules=""
            )
        ).text
    )
    assert str(plan[-1]) == "Put(Mug, Shelf)"


def test_the_container_an_object_comes_from_is_in_the_self_qa() -> None:
    instruction = "Take the cup out of the cabinet and put it in the sink"
    a = interpret(instruction, VOCAB)
    assert a.source == "Cabinet"
    qa = write_std(a, VOCAB)
    assert "The Cabinet holds the Cup, so it is opened before the pickup" in qa
    assert read_qa(qa, instruction, VOCAB).source == "Cabinet"
    edited = qa.replace("The Cabinet holds the Cup", "The Cabinet was mentioned with the Cup")
    assert read_qa(edited, instruction, VOCAB).source == "Cabinet"  # the order answer says it too
    edited = edited.replace("take the Cup out of the Cabinet: open it, pick up", "pick up")
    assert read_qa(edited, instruction, VOCAB).source == ""
    cot = write_cot(a, VOCAB)
    assert read_qa(cot, instruction, VOCAB).source == "Cabinet"
    # a sliced piece is cut where the whole lies; only a whole object is taken out
    assert interpret("Take the apple from the fridge and slice it", VOCAB).source == ""


def test_a_container_moved_first_is_in_the_self_qa() -> None:
    instruction = "Move the bowl to the counter, then put a spoon in the bowl"
    a = interpret(instruction, VOCAB)
    assert (a.task_type, a.mrecep_target, a.container_first) == ("Stack", "Bowl", True)
    qa = write_std(a, VOCAB)
    assert "pick up the Bowl and put it on the CounterTop first" in qa
    back = read_qa(qa, instruction, VOCAB)
    assert back.container_first and back.mrecep_target == "Bowl"
    plan = build_plan(back, VOCAB)
    assert [str(s) for s in plan][:2] == ["Pickup(Bowl)", "Put(Bowl, CounterTop)"]
    edited = qa.replace("on the CounterTop first", "on the CounterTop")
    assert not read_qa(edited, instruction, VOCAB).container_first


def test_objects_named_beside_the_target_go_there_as_well(reasoner: OfflineReasoner) -> None:
    instruction = "Rinse the fork and the spoon, then put them in the drawer"
    a = interpret(instruction, VOCAB)
    assert (a.task_type, a.target, a.also, a.parent_target) == (
        "Clean",
        "Fork",
        ("Spoon",),
        "Drawer",
    )
    qa = write_std(a, VOCAB)
    assert "pick up the Spoon, rinse it the same way and put it in the Drawer as well" in qa
    assert read_qa(qa, instruction, VOCAB).also == ("Spoon",)
    plan = [str(s) for s in plan_for(reasoner, instruction)]
    assert plan[8:] == [
        "Pickup(Spoon)",
        "Put(Spoon, SinkBasin)",
        "ToggleOn(Faucet)",
        "ToggleOff(Faucet)",
        "Pickup(Spoon)",
        "Open(Drawer)",
        "Put(Spoon, Drawer)",
        "Close(Drawer)",
    ]
    three = interpret("Throw the egg, the apple and the bread in the trash", VOCAB)
    assert three.also == ("Apple", "Bread")
    assert interpret("Put the fork and the knife in the drawer", VOCAB).also == ("Knife",)
    # "the mug" again is the same mug, not a second one; a knife is the slicing tool
    assert interpret("Pick up the mug, then put the mug in the sink", VOCAB).task_type == "Pick"
    cut = interpret("Take the knife, cut the bread, and leave the knife in the sink", VOCAB)
    assert (cut.task_type, cut.target, cut.also) == ("Pick", "BreadSliced", ())


def test_feedback_does_not_clear_out_what_the_instruction_puts_there(
    reasoner: OfflineReasoner,
) -> None:
    dets = [
        Detection(type="GarbageCan", instance="GarbageCan_1", bbox=(0, 0, 40, 40), pixels=900),
        Detection(type="Apple", instance="Apple_1", bbox=(10, 10, 20, 20), pixels=80),
        det("Bread", held=True),
        det("CounterTop"),
    ]

    def feedback(instruction: str) -> str:
        common = {"instruction": instruction, "subgoal": "Put(Bread, GarbageCan)", "held": "Bread"}
        v = reasoner.generate(request("validity", images=[dets], **common)).text
        return reasoner.generate(
            request("feedback", images=[dets], validity=v, actions=ACTIONS, **common)
        ).text

    full = feedback("Throw the egg, the apple and the bread in the trash")
    assert "The GarbageCan is full" in full
    assert "Replace Put(Bread, GarbageCan) with Put(Bread, CounterTop)." in full
    clear = feedback("Throw the bread in the trash")
    assert "Clear the Apple out of the GarbageCan first." in clear


def test_what_rides_in_the_held_box_is_not_what_fills_the_place(reasoner: OfflineReasoner) -> None:
    """The remote lies in the box the robot carries (its centre inside the held box in the
    frame); the card on the armchair is what leaves no room there."""
    dets = [
        Detection(type="ArmChair", instance="ArmChair_1", bbox=(0, 20, 120, 100), pixels=5000),
        Detection(
            type="Box",
            instance="Box_1",
            bbox=(30, 40, 90, 110),
            pixels=2500,
            attributes={"held": True},
        ),
        Detection(
            type="RemoteControl", instance="RemoteControl_1", bbox=(50, 60, 70, 70), pixels=90
        ),
        Detection(type="CreditCard", instance="CreditCard_1", bbox=(5, 25, 15, 30), pixels=40),
        det("SideTable"),
    ]
    common = {
        "instruction": "Put a remote in a box, then put the box on an armchair",
        "subgoal": "Put(Box, ArmChair)",
        "held": "Box",
    }
    v = reasoner.generate(request("validity", images=[dets], **common)).text
    fb = reasoner.generate(
        request("feedback", images=[dets], validity=v, actions=ACTIONS, **common)
    ).text
    assert "Clear the CreditCard out of the ArmChair first." in fb, fb
    assert "Pickup(CreditCard)" in fb and "RemoteControl" not in fb


@pytest.mark.parametrize("template", ["tp", "tp_nostd", "cot"])
def test_a_prohibition_is_not_a_task(reasoner: OfflineReasoner, template: str) -> None:
    common = {
        "instruction": "Please don't put the mug in the sink",
        "actions": ACTIONS,
        "objects": OBJECTS,
        "rules": "",
    }
    a = interpret(common["instruction"], VOCAB)
    assert a.declined and not a.object_target
    if template == "cot":
        text = reasoner.generate(request("cot", **common)).text
        assert "asks the robot not to act" in text
        return
    qa = reasoner.generate(request("std", **common)).text
    assert "A1: None: the instruction asks the robot not to act" in qa
    text = reasoner.generate(request(template, qa=qa, **common)).text
    assert text == (
        "I cannot make a plan: the instruction asks the robot not to act "
        '("Please don\'t put the mug in the sink"), so there is nothing to do.'
    )
    assert interpret("Stop the microwave", VOCAB).declined == ""


@pytest.mark.parametrize("template", ["tp", "tp_nostd"])
def test_a_plan_needing_what_the_scene_lacks_is_declined(
    reasoner: OfflineReasoner, template: str
) -> None:
    objects = "Apple, Mug, Fridge, CounterTop, DiningTable, SinkBasin, Faucet"
    common = {
        "instruction": "Could you bring the remote control to the sofa?",
        "actions": ACTIONS,
        "objects": objects,
        "rules": "",
    }
    qa = reasoner.generate(request("std", **common)).text
    text = reasoner.generate(request(template, qa=qa, **common)).text
    assert text == "I cannot make a plan: there is no remote control and no sofa in this scene."
    assert parse_plan(text) == []
    common["instruction"] = "Put the mug on the dining table"
    qa = reasoner.generate(request("std", **common)).text
    assert parse_plan(reasoner.generate(request(template, qa=qa, **common)).text)


def test_cot_and_no_std_variants(reasoner: OfflineReasoner) -> None:
    common = {
        "instruction": "Place a cooked potato slice in the sink",
        "actions": ACTIONS,
        "objects": OBJECTS,
        "rules": "",
    }
    cot = reasoner.generate(request("cot", purpose="std", **common)).text
    assert "step by step" in cot and not re.search(r"^Q\d+:", cot, re.M)
    with_cot = parse_plan(reasoner.generate(request("tp", qa=cot, **common)).text)
    no_std = parse_plan(reasoner.generate(request("tp_nostd", purpose="tp", **common)).text)
    assert with_cot == no_std and str(no_std[-1]) == "Put(PotatoSliced, SinkBasin)"


# -- validity ---------------------------------------------------------------------------------
def validity(
    reasoner: OfflineReasoner, subgoal: str, held: str, dets: list[Detection]
) -> dict[str, str]:
    text = reasoner.generate(
        request("validity", images=[dets], instruction="x", subgoal=subgoal, held=held)
    ).text
    lines = text.splitlines()
    assert [ln.split(":")[0] for ln in lines] == [
        "Target visible",
        "Action feasible",
        "Verdict",
        "Reason",
    ]
    return {k.strip(): v.strip() for k, v in (ln.split(":", 1) for ln in lines)}


@pytest.mark.parametrize(
    ("subgoal", "held", "dets", "visible", "verdict"),
    [
        ("Pickup(Apple)", "nothing", [det("Apple"), det("CounterTop")], "yes", "valid"),
        ("Pickup(Apple)", "nothing", [det("CounterTop")], "no", "invalid"),
        (
            "Put(AppleSliced, Fridge)",
            "AppleSliced",
            [det("Fridge", open=False), det("AppleSliced", held=True)],
            "yes",
            "invalid",
        ),
        (
            "Put(AppleSliced, Fridge)",
            "AppleSliced",
            [det("Fridge", open=True), det("AppleSliced", held=True)],
            "yes",
            "valid",
        ),
        ("Put(AppleSliced, DiningTable)", "AppleSliced", [det("DiningTable")], "yes", "invalid"),
        ("Put(Mug, Desk)", "Mug", [det("Desk"), det("Pen", held=True)], "yes", "invalid"),
        ("Slice(Apple)", "nothing", [det("Apple"), det("Knife")], "yes", "invalid"),
        ("Slice(Apple)", "Knife", [det("Apple"), det("Knife", held=True)], "yes", "valid"),
        (
            "ToggleOn(DeskLamp)",
            "Book",
            [det("DeskLamp", on=True), det("Book", held=True)],
            "yes",
            "invalid",
        ),
        ("Open(Fridge)", "nothing", [det("Fridge", open=True)], "yes", "invalid"),
        ("Pickup(Apple)", "Mug", [det("Apple"), det("Mug", held=True)], "yes", "invalid"),
        ("Pickup(DeskLamp)", "nothing", [det("DeskLamp", on=False)], "yes", "invalid"),
        ("Pickup(SideTable)", "nothing", [det("SideTable")], "yes", "invalid"),
        (
            "ToggleOn(Microwave)",
            "nothing",
            [det("Microwave", open=True, on=False)],
            "yes",
            "invalid",
        ),
    ],
)
def test_validity_from_detections(
    reasoner: OfflineReasoner,
    subgoal: str,
    held: str,
    dets: list[Detection],
    visible: str,
    verdict: str,
) -> None:
    v = validity(reasoner, subgoal, held, dets)
    assert (v["Target visible"], v["Verdict"]) == (visible, verdict), v["Reason"]
    assert v["Action feasible"] == ("yes" if verdict == "valid" else v["Action feasible"])


# -- feedback and re-planning -----------------------------------------------------------------
FEEDBACK_CASES = [
    (
        "Pickup(Apple)",
        "nothing",
        [det("Fridge", open=False), det("CounterTop")],
        ["Insert Open(Fridge) before Pickup(Apple).", "Insert Close(Fridge) after Pickup(Apple)."],
    ),
    (
        "Put(AppleSliced, Fridge)",
        "AppleSliced",
        [det("Fridge", open=False), det("AppleSliced", held=True)],
        ["Insert Open(Fridge) before Put(AppleSliced, Fridge)."],
    ),
    (
        "Put(AppleSliced, DiningTable)",
        "AppleSliced",
        [det("DiningTable")],
        ["Insert Pickup(AppleSliced) before Put(AppleSliced, DiningTable)."],
    ),
    (
        "Pickup(Apple)",
        "Mug",
        [det("Apple"), det("Mug", held=True), det("CounterTop")],
        ["Insert Put(Mug, CounterTop) before Pickup(Apple)."],
    ),
    ("Slice(Apple)", "nothing", [det("Apple")], ["Insert Pickup(Knife) before Slice(Apple)."]),
    (
        "Pickup(DeskLamp)",
        "nothing",
        [det("DeskLamp", on=False)],
        ["Replace Pickup(DeskLamp) with ToggleOn(DeskLamp)."],
    ),
    ("Open(Fridge)", "nothing", [det("Fridge", open=True)], ["Skip Open(Fridge)."]),
    (
        "ToggleOn(Microwave)",
        "nothing",
        [det("Microwave", on=True, open=False)],
        ["Skip ToggleOn(Microwave)."],
    ),
    ("Pickup(Apple)", "nothing", [det("CounterTop")], ["Retry Pickup(Apple)."]),
    (
        "Put(Knife, Fridge)",
        "Knife",
        [det("Fridge", open=True), det("Knife", held=True), det("CounterTop")],
        ["Replace Put(Knife, Fridge) with Put(Knife, CounterTop)."],
    ),
    (
        "Put(Fork, Cup)",
        "Fork",
        [det("Cabinet", open=False), det("Fork", held=True)],
        ["Insert Open(Cabinet) before Put(Fork, Cup).", "Insert Close(Cabinet) after Pickup(Cup)."],
    ),
    (
        "Put(Mug, CoffeeMachine)",
        "Mug",
        [
            det("CoffeeMachine"),
            det("Mug", held=True),
            Detection(type="Mug", instance="Mug_2", bbox=(5, 5, 10, 10), pixels=25),
            det("CounterTop"),
        ],
        [
            "Insert Put(Mug, CounterTop), Pickup(Mug), Put(Mug, CounterTop), Pickup(Mug) before Put(Mug, CoffeeMachine)."
        ],
    ),
]


@pytest.mark.parametrize(
    ("subgoal", "held", "dets", "edits"),
    FEEDBACK_CASES,
    ids=[f"{c[0]}-{i}" for i, c in enumerate(FEEDBACK_CASES)],
)
def test_feedback_names_canonical_edits(
    reasoner: OfflineReasoner, subgoal: str, held: str, dets: list[Detection], edits: list[str]
) -> None:
    v = reasoner.generate(
        request("validity", images=[dets], instruction="x", subgoal=subgoal, held=held)
    ).text
    f = reasoner.generate(
        request(
            "feedback",
            images=[dets],
            instruction="x",
            subgoal=subgoal,
            held=held,
            validity=v,
            actions=ACTIONS,
        )
    ).text
    assert (
        f.startswith("Q1: What went wrong?\nA1: ")
        and "\nQ2: What should the robot do instead?\nA2: " in f
    )
    for e in edits:
        assert e in f


PLAN = "\n".join(
    f"{i}. {s}"
    for i, s in enumerate(
        [
            "Pickup(Knife)",
            "Slice(Apple)",
            "Put(Knife, CounterTop)",
            "Pickup(AppleSliced)",
            "Put(AppleSliced, Fridge)",
            "Close(Fridge)",
            "Put(AppleSliced, DiningTable)",
        ],
        start=1,
    )
)


def replan(
    reasoner: OfflineReasoner,
    failed_index: int,
    subgoal: str,
    feedback: str,
    observed: str = "Fridge, CounterTop",
) -> list[str]:
    text = reasoner.generate(
        request(
            "replan",
            instruction="x",
            plan=PLAN,
            completed="(none)",
            failed_index=str(failed_index),
            subgoal=subgoal,
            validity="",
            feedback=feedback,
            observed=observed,
            actions=ACTIONS,
            objects=OBJECTS,
            rules="",
        )
    ).text
    lines = text.splitlines()
    assert all(
        re.fullmatch(rf"{i}\. [A-Za-z]+\([A-Za-z]+(, [A-Za-z]+)?\)", ln)
        for i, ln in enumerate(lines, 1)
    ), text
    return [ln.split(". ", 1)[1] for ln in lines]


def fb(a2: str) -> str:
    return f"Q1: What went wrong?\nA1: Something.\nQ2: What should the robot do instead?\nA2: {a2}"


def test_replan_applies_insert_before(reasoner: OfflineReasoner) -> None:
    out = replan(
        reasoner,
        5,
        "Put(AppleSliced, Fridge)",
        fb("Insert Open(Fridge) before Put(AppleSliced, Fridge)."),
    )
    assert out == [
        "Open(Fridge)",
        "Put(AppleSliced, Fridge)",
        "Close(Fridge)",
        "Put(AppleSliced, DiningTable)",
    ]


def test_replan_open_and_close_around_a_hidden_object(reasoner: OfflineReasoner) -> None:
    out = replan(
        reasoner,
        1,
        "Pickup(Knife)",
        fb("Insert Open(Drawer) before Pickup(Knife). Insert Close(Drawer) after Pickup(Knife)."),
    )
    assert out[:4] == ["Open(Drawer)", "Pickup(Knife)", "Close(Drawer)", "Slice(Apple)"]


def test_replan_replace_skip_retry_and_no_edit(reasoner: OfflineReasoner) -> None:
    assert (
        replan(reasoner, 6, "Close(Fridge)", fb("Skip Close(Fridge)."))[0]
        == "Put(AppleSliced, DiningTable)"
    )
    assert (
        replan(reasoner, 2, "Slice(Apple)", fb("Replace Slice(Apple) with Pickup(Apple)."))[0]
        == "Pickup(Apple)"
    )
    unchanged = ["Put(AppleSliced, Fridge)", "Close(Fridge)", "Put(AppleSliced, DiningTable)"]
    assert (
        replan(reasoner, 5, "Put(AppleSliced, Fridge)", fb("Retry Put(AppleSliced, Fridge)."))
        == unchanged
    )
    assert replan(reasoner, 5, "Put(AppleSliced, Fridge)", fb("I am not sure.")) == unchanged


def test_replan_looks_inside_an_observed_container_for_an_unseen_object(
    reasoner: OfflineReasoner,
) -> None:
    retry = fb("Retry Pickup(Knife). Another Knife may be elsewhere in the room.")
    assert replan(reasoner, 1, "Pickup(Knife)", retry, observed="CounterTop, Drawer, Cabinet")[
        :3
    ] == ["Open(Drawer)", "Pickup(Knife)", "Close(Drawer)"]
    assert (
        replan(reasoner, 1, "Pickup(Knife)", retry, observed="CounterTop, Knife")[0]
        == "Pickup(Knife)"
    )


def test_replan_prefers_observed_set_down_places(reasoner: OfflineReasoner) -> None:
    out = replan(
        reasoner,
        4,
        "Pickup(AppleSliced)",
        fb("Insert Put(Mug, CounterTop) before Pickup(AppleSliced)."),
        observed="DiningTable, Mug",
    )
    assert out[0] == "Put(Mug, DiningTable)"


def test_vision_loop_end_to_end(reasoner: OfflineReasoner) -> None:
    """validity → feedback → replan on one failure: the fridge door is shut."""
    dets = [det("Fridge", open=False), det("AppleSliced", held=True)]
    sg = "Put(AppleSliced, Fridge)"
    v = reasoner.generate(
        request("validity", images=[dets], instruction="x", subgoal=sg, held="AppleSliced")
    ).text
    f = reasoner.generate(
        request(
            "feedback",
            images=[dets],
            instruction="x",
            subgoal=sg,
            held="AppleSliced",
            validity=v,
            actions=ACTIONS,
        )
    ).text
    assert replan(reasoner, 5, sg, f)[:2] == ["Open(Fridge)", sg]


# -- the chat-model protocol --------------------------------------------------------------------
def test_streaming_determinism_and_usage() -> None:
    r = OfflineReasoner()
    req = request(
        "std",
        instruction="Put two spoons in the drawer",
        actions=ACTIONS,
        objects=OBJECTS,
        rules="",
    )
    pieces: list[str] = []
    c1 = r.generate(req, on_chunk=pieces.append)
    c2 = OfflineReasoner().generate(req)
    assert "".join(pieces) == c1.text == c2.text
    assert len(pieces) > 5 and all(len(p.split()) <= 3 for p in pieces)
    assert c1.usage.estimated and c1.usage.prompt_tokens > 0 and c1.usage.completion_tokens > 0
    assert c1.model == "offline/socratic-rules-v1" and c1.latency_s >= 0
    assert r.config()["provider"] == "offline"


def test_cancel_raises() -> None:
    r = OfflineReasoner()
    req = request(
        "std", instruction="Put a mug on the desk", actions=ACTIONS, objects=OBJECTS, rules=""
    )
    stop = threading.Event()
    stop.set()
    with pytest.raises(CancelledError):
        r.generate(req, cancel=stop)
    stop = threading.Event()
    with pytest.raises(CancelledError):
        r.generate(req, on_chunk=lambda _piece: stop.set(), cancel=stop)


def test_knife_habit_is_configurable() -> None:
    text = "Put a chilled apple slice on the dining table"
    feasible = [str(s) for s in plan_for(OfflineReasoner(), text)]
    expert = [str(s) for s in plan_for(OfflineReasoner(knife_habit="expert"), text)]
    assert "Put(Knife, DiningTable)" in feasible and "Put(Knife, Fridge)" in expert
    assert OfflineReasoner(knife_habit="expert").config()["knife_habit"] == "expert"
    with pytest.raises(ValueError):
        OfflineReasoner(knife_habit="anywhere")


def test_unknown_template_gets_a_clear_answer() -> None:
    text = OfflineReasoner().generate(request("haiku", purpose="poetry", topic="rain")).text
    assert text.startswith("I cannot answer this prompt")
    by_purpose = (
        OfflineReasoner()
        .generate(
            request("std_v2", purpose="std", instruction="Put a mug on the desk", objects=OBJECTS)
        )
        .text
    )
    assert by_purpose.startswith("Q1:")


# -- accuracy on real annotations ---------------------------------------------------------------
@pytest.mark.skipif(not DATA.exists(), reason=f"ALFRED annotations not found at {DATA}")
def test_valid_seen_slice_accuracy(reasoner: OfflineReasoner) -> None:
    """A fixed 60-record slice of valid_seen: static plans (std → tp) against the expert's.

    The full split measures 0.60 exact with the default knife habit; this slice 0.63 (38 of 60).
    """
    records = [json.loads(line) for line in DATA.read_text().splitlines() if line.strip()][::13][
        :60
    ]
    hits = 0
    for rec in records:
        plan = plan_for(reasoner, rec["instruction"])
        hits += [s.as_triple() for s in plan] == [tuple(x) for x in rec["expert_subgoals"]]
    assert hits / len(records) >= 0.5


def test_plan_helper_matches_build_plan() -> None:
    a = interpret("Put a heated apple on the table", VOCAB)
    assert build_plan(a, VOCAB)[-1] == Subgoal(
        action="Put", object="Apple", receptacle="DiningTable"
    )
