"""Plan-accuracy metrics on hand-made cases: exact, relaxed, each error category."""

from __future__ import annotations

import pytest

from workbench.evals.metrics import (
    difference,
    error_categories,
    exact_match,
    relax,
    relaxed_match,
    substitutions,
)

P = ("Pickup", "Apple", None)
PUT = ("Put", "Apple", "DiningTable")


def test_exact() -> None:
    assert exact_match([P, PUT], [P, PUT])
    assert not exact_match([P, PUT], [PUT, P])


def test_relaxed_drops_source_container_open_close() -> None:
    expert = [("Open", "Fridge", None), P, ("Close", "Fridge", None), PUT]
    assert relax(expert) == [P, PUT]
    assert relaxed_match([P, PUT], expert)
    assert not exact_match([P, PUT], expert)


def test_relaxed_keeps_destination_and_cooling_containers() -> None:
    cool = [
        P,
        ("Open", "Fridge", None),
        ("Put", "Apple", "Fridge"),
        ("Close", "Fridge", None),
        ("Open", "Fridge", None),
        P,
        ("Close", "Fridge", None),
        PUT,
    ]
    assert relax(cool) == cool
    heat = [
        ("Open", "Microwave", None),
        ("Put", "Apple", "Microwave"),
        ("Close", "Microwave", None),
        ("ToggleOn", "Microwave", None),
    ]
    assert relax(heat) == heat


def test_relaxed_laptop_and_tool() -> None:
    assert relax([("Close", "Laptop", None), ("Pickup", "Laptop", None)]) == [
        ("Pickup", "Laptop", None)
    ]
    a = [
        ("Pickup", "ButterKnife", None),
        ("Slice", "Apple", None),
        ("Put", "ButterKnife", "CounterTop"),
        ("Pickup", "AppleSliced", None),
    ]
    b = [
        ("Pickup", "Knife", None),
        ("Slice", "Apple", None),
        ("Open", "Microwave", None),
        ("Put", "Knife", "Microwave"),
        ("Close", "Microwave", None),
        ("Pickup", "AppleSliced", None),
    ]
    assert relaxed_match(a, b)
    assert not exact_match(a, b)
    # A knife that is the task's object (no slicing) keeps its destination.
    c = [("Pickup", "Knife", None), ("Put", "Knife", "Drawer")]
    assert relax(c) == [("Pickup", "Knife", None), ("Put", "Knife", "Drawer")]


E = [P, PUT, ("Pickup", "Mug", None), ("Put", "Mug", "CounterTop")]


@pytest.mark.parametrize(
    "pred, cats",
    [
        (E, []),
        (None, ["unparseable"]),
        ([], ["unparseable"]),
        ([("Pickup", "Mug", None), ("Put", "Mug", "CounterTop"), P, PUT], ["wrong_order"]),
        (
            [("Pickup", "Pear", None), PUT, ("Pickup", "Mug", None), ("Put", "Mug", "CounterTop")],
            ["hallucinated_object", "wrong_object"],
        ),
        (
            [
                P,
                ("Put", "Apple", "CounterTop"),
                ("Pickup", "Mug", None),
                ("Put", "Mug", "CounterTop"),
            ],
            ["wrong_receptacle"],
        ),
        ([P, PUT], ["missing_step"]),
        (E + [("Close", "Fridge", None)], ["extra_step"]),
        ([P, PUT, ("Pickup", "Cup", None)], ["missing_step", "extra_step"]),
    ],
)
def test_error_categories(pred, cats) -> None:
    vocab = {"Apple", "Mug", "DiningTable", "CounterTop", "Fridge", "Cup"}
    assert error_categories(pred, E, vocab) == cats


KNIFE, SLICE = ("Pickup", "Knife", None), ("Slice", "Apple", None)


def test_relaxed_drops_carrying_the_whole_object_to_where_it_is_cut() -> None:
    cut_there = [
        P,
        ("Put", "Apple", "DiningTable"),
        KNIFE,
        SLICE,
        ("Put", "Knife", "DiningTable"),
        ("Pickup", "AppleSliced", None),
        ("Put", "AppleSliced", "CounterTop"),
    ]
    cut_where_it_is = [c for c in cut_there if c not in (P, ("Put", "Apple", "DiningTable"))]
    assert relaxed_match(cut_where_it_is, cut_there)
    # into a container that keeps the pieces (Stack): the put is the task, not a relocation
    in_pot = [P, ("Put", "Apple", "Pot"), KNIFE, SLICE, ("Pickup", "AppleSliced", None)]
    assert relax(in_pot)[:2] == [P, ("Put", "Apple", "Pot")]
    # no piece is picked up afterwards: where it was cut is where it stays
    stays = [P, ("Put", "Apple", "DiningTable"), KNIFE, SLICE]
    assert relax(stays) == stays


def test_relaxed_container_first_equals_object_first() -> None:
    object_first = [
        ("Pickup", "Watch", None),
        ("Put", "Watch", "Bowl"),
        ("Pickup", "Bowl", None),
        ("Put", "Bowl", "Shelf"),
    ]
    container_first = [
        ("Pickup", "Bowl", None),
        ("Put", "Bowl", "Shelf"),
        ("Pickup", "Watch", None),
        ("Put", "Watch", "Bowl"),
    ]
    assert relaxed_match(container_first, object_first)
    assert not exact_match(container_first, object_first)
    # a different container or place is still wrong
    assert not relaxed_match(container_first, object_first[:3] + [("Put", "Bowl", "Desk")])


def test_relaxed_knives_unless_the_instruction_says_butter_knife() -> None:
    a = [("Pickup", "ButterKnife", None), ("Put", "ButterKnife", "Drawer")]
    b = [("Pickup", "Knife", None), ("Put", "Knife", "Drawer")]
    assert relaxed_match(a, b)
    assert relaxed_match(a, b, "Put a clean knife in a drawer.")
    assert not relaxed_match(a, b, "Put a clean butter knife in a drawer.")


@pytest.mark.parametrize(
    "instruction, same",
    [
        ("Examine the credit card by the light of the lamp.", True),
        ("pick up keys, turn on lamp", True),
        ("Look at the book under the floor lamp.", False),
        ("Turn on the lamp on the desk while holding a pen.", False),
        ("Pick up the book and turn on the tall lamp.", False),
        (None, False),
    ],
)
def test_relaxed_lamp_kind_only_when_the_instruction_names_none(instruction, same) -> None:
    desk = [("Pickup", "Book", None), ("ToggleOn", "DeskLamp", None)]
    floor = [("Pickup", "Book", None), ("ToggleOn", "FloorLamp", None)]
    assert relaxed_match(desk, floor, instruction) is same


@pytest.mark.parametrize(
    "instruction, same",
    [
        ("Put a watch on a table.", True),
        ("Put a watch on the dining table.", False),
        ("Put a watch on the small table.", False),
        ("Put a watch on the coffee table.", False),
        ("Put a watch on the dresser.", False),
        (None, False),
    ],
)
def test_relaxed_table_kind_only_when_the_instruction_names_none(instruction, same) -> None:
    dining = [("Pickup", "Watch", None), ("Put", "Watch", "DiningTable")]
    side = [("Pickup", "Watch", None), ("Put", "Watch", "SideTable")]
    assert relaxed_match(dining, side, instruction) is same
    desk = [("Pickup", "Watch", None), ("Put", "Watch", "Desk")]
    assert not relaxed_match(dining, desk, "Put a watch on a table.")


@pytest.mark.parametrize(
    "instruction, same",
    [
        ("Put a cup with a pen in it on the desk.", True),
        ("Put two cups with pens in them on the desk.", True),
        ("Put a mug with a pen in it on the desk.", False),
        ("Put the cup and the mug's pen on the desk.", False),
        ("Put a glass with a pen in it on the desk.", False),
        (None, False),
    ],
)
def test_relaxed_cup_names_a_cup_or_a_mug(instruction, same) -> None:
    def plan(container: str) -> list:
        return [
            ("Pickup", "Pen", None),
            ("Put", "Pen", container),
            ("Pickup", container, None),
            ("Put", container, "Desk"),
        ]

    assert relaxed_match(plan("Cup"), plan("Mug"), instruction) is same


def test_relaxed_pan_and_spoon_name_two_kinds_each() -> None:
    pan = [("Pickup", "Pan", None), ("Put", "Pan", "DiningTable")]
    pot = [("Pickup", "Pot", None), ("Put", "Pot", "DiningTable")]
    assert relaxed_match(pan, pot, "Move the pan to the dining table.")
    assert not relaxed_match(pan, pot, "Move the pot to the dining table.")
    assert not relaxed_match(pan, pot, "Move the pan next to the pot to the dining table.")
    spoon = [("Pickup", "Spoon", None), ("Put", "Spoon", "SinkBasin")]
    ladle = [("Pickup", "Ladle", None), ("Put", "Ladle", "SinkBasin")]
    assert relaxed_match(spoon, ladle, "Put a spoon in the sink.")
    assert not relaxed_match(spoon, ladle, "Put a ladle in the sink.")
    # only the named pair: a cup is never a pan
    assert not relaxed_match(
        pan, [("Pickup", "Cup", None), ("Put", "Cup", "DiningTable")], "cup pan"
    )


SLICE_COOL = [
    ("Pickup", "Knife", None),
    ("Slice", "Apple", None),
    ("Put", "Knife", "CounterTop"),
    ("Pickup", "AppleSliced", None),
    ("Open", "Fridge", None),
    ("Put", "AppleSliced", "Fridge"),
    ("Close", "Fridge", None),
]


def _swap(steps, old, new):
    return [tuple(new if x == old else x for x in s) for s in steps]


@pytest.mark.parametrize(
    ("expert", "kind"),
    [
        (SLICE_COOL, ()),
        (_swap(SLICE_COOL, "Knife", "ButterKnife"), ("names",)),
        (
            [
                *SLICE_COOL[:2],
                ("Open", "Cabinet", None),
                ("Put", "Knife", "Cabinet"),
                ("Close", "Cabinet", None),
                *SLICE_COOL[3:],
            ],
            ("knife_rest",),
        ),
        (
            [("Open", "Drawer", None), *SLICE_COOL[:1], ("Close", "Drawer", None), *SLICE_COOL[1:]],
            ("open_close",),
        ),
        (
            [
                ("Open", "Drawer", None),
                ("Pickup", "ButterKnife", None),
                ("Close", "Drawer", None),
                *_swap(SLICE_COOL[1:], "Knife", "ButterKnife"),
            ],
            ("open_close", "names"),
        ),
        (
            [
                ("Pickup", "Apple", None),
                ("Open", "Fridge", None),
                ("Put", "Apple", "Fridge"),
                ("Close", "Fridge", None),
            ],
            ("other",),
        ),
    ],
)
def test_difference_names_what_a_miss_comes_down_to(expert, kind) -> None:
    assert difference(SLICE_COOL, expert) == kind
    assert difference(None, expert) == ("other",)


def test_substitutions_list_the_differing_names_once() -> None:
    expert = _swap(_swap(SLICE_COOL, "Knife", "ButterKnife"), "CounterTop", "DiningTable")
    assert substitutions(SLICE_COOL, expert) == [
        ("Knife", "ButterKnife"),
        ("CounterTop", "DiningTable"),
    ]


def _row(success: bool, sat: int, total: int, expert: int | None, length: int | None) -> dict:
    return {
        "success": success,
        "gc_satisfied": sat,
        "gc_total": total,
        "expert_path_length": expert,
        "path_length": length,
    }


def test_path_weighted_figures_as_alfred_computes_them() -> None:
    from workbench.evals.suite import path_weighted

    rows = [
        _row(True, 2, 2, 100, 50),  # shorter than the expert: full weight
        _row(True, 3, 3, 100, 200),  # twice as long: half
        _row(False, 1, 3, 200, 400),  # a third of its conditions, half weight
        _row(False, 0, 1, 100, None),  # declined: never ran
    ]
    out = path_weighted(rows)
    assert out["plw_sr"] == pytest.approx((100 * 1 + 100 * 0.5) / 500, abs=1e-4)
    assert out["plw_gc"] == pytest.approx(
        (100 * 1 + 100 * 0.5 + 200 * (1 / 3) * 0.5) / 500, abs=1e-4
    )
    assert path_weighted([_row(True, 1, 1, None, 10)]) == {}


def test_a_walk_counts_alfred_moves_turns_and_looks() -> None:
    import math

    import numpy as np

    from workbench.sim.household.alfred_actions import walk_actions

    # one metre east (4 moves), a quarter turn north, one metre (4 moves), then face the target
    # further north at the camera's height: no turn, and the camera comes up 30° to level (2 looks)
    n, tilt = walk_actions(
        (0.0, 0.0, 0.0), [np.array([1.0, 0.0]), np.array([1.0, 1.0])], (1.0, 3.0, 1.5), 30, 1.5
    )
    assert (n, tilt) == (4 + 1 + 4 + 2, 0)
    # standing still, turning round to a target behind, looking down at the floor below
    n, tilt = walk_actions((0.0, 0.0, math.pi / 2), [], (0.0, -1.0, 0.0), 0, 1.5)
    assert (n, tilt) == (2 + 4, 60)
