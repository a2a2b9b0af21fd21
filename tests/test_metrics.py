"""Plan-accuracy metrics on hand-made cases: exact, relaxed, each error category."""

from __future__ import annotations

import pytest

from workbench.evals.metrics import error_categories, exact_match, relax, relaxed_match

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
