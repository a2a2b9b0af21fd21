"""Negation: what a person excludes, forbids or asks for by denying its opposite.

Every sentence here was written for these tests. The finder needs no vocabulary; the planner's
reading and plan use the kitchen's types.
"""

from __future__ import annotations

import pytest

from workbench.language.interpret import interpret
from workbench.language.negation import read_negation
from workbench.llm.offline.planning import build_plan
from workbench.llm.offline.reasoner import _plan_answer


@pytest.fixture(scope="module")
def kitchen_types(kitchen) -> tuple[str, ...]:
    """The shared kitchen's vocabulary."""
    return tuple(kitchen.vocabulary().object_types)


@pytest.mark.parametrize(
    ("text", "kind", "phrase", "left"),
    [
        ("Hand me the fork, not the spoon.", "exclude", "spoon", "Hand me the fork."),
        (
            "Put the ladle, not the spatula, in the pot.",
            "exclude",
            "spatula",
            "Put the ladle in the pot.",
        ),
        (
            "Put any knife but the butter knife in the drawer.",
            "exclude",
            "butter knife",
            "Put any knife in the drawer.",
        ),
        (
            "Move every cup except the mug to the shelf.",
            "exclude",
            "mug",
            "Move every cup to the shelf.",
        ),
        (
            "Set a plate other than the bowl on the table.",
            "exclude",
            "bowl",
            "Set a plate on the table.",
        ),
        (
            "Put the eggs somewhere cold, not in the fridge.",
            "exclude",
            "fridge",
            "Put the eggs somewhere cold.",
        ),
        ("Warm the bread but don't use the microwave.", "forbid", "microwave", "Warm the bread."),
        ("Rinse the plate without using the sink.", "forbid", "sink", "Rinse the plate."),
        (
            "Put the pan on the stove and do not open the fridge.",
            "forbid",
            "fridge",
            "Put the pan on the stove.",
        ),
    ],
)
def test_excluded_and_forbidden_things_are_cut_out_and_kept(text, kind, phrase, left) -> None:
    n = read_negation(text)
    assert [(d.kind, d.phrase) for d in n.denials] == [(kind, phrase)]
    assert n.text == left


def test_a_place_named_in_a_negation_is_a_place() -> None:
    (d,) = read_negation("Leave the lettuce out, but not on the counter.").denials
    assert d.place and d.phrase == "counter"


@pytest.mark.parametrize(
    ("text", "state"),
    [
        ("Put the mug that isn't dirty on the shelf.", "clean"),
        ("Bring me a plate that is not clean.", "dirty"),
        ("Use the bowl which hasn't been washed.", "dirty"),
    ],
)
def test_a_denied_state_asks_for_its_opposite(text, state) -> None:
    assert read_negation(text).state() == state


@pytest.mark.parametrize(
    "text",
    [
        "Put the apple in the bowl, not the green one.",
        "Take the mug that isn't on the table to the sink.",
        "Put the cup that is not chipped on the counter.",
    ],
)
def test_a_negation_the_workbench_cannot_honour_is_kept_as_unsure(text) -> None:
    n = read_negation(text)
    assert n.unsure(), n
    assert "cannot be honoured" in n.unsure()[0]


@pytest.mark.parametrize(
    "text",
    [
        "Put the apple in the fridge.",
        "Don't put the mug in the sink.",  # a prohibition of the whole task: interpret declines it
        "Take the knife and put it on the table, then rinse the bowl.",
        "Put the bread on the plate but leave the knife.",
    ],
)
def test_sentences_without_a_negated_thing_are_left_alone(text) -> None:
    n = read_negation(text)
    assert n.denials == () and n.text == text


def test_the_planner_grounds_around_an_excluded_type(kitchen_types) -> None:
    a = interpret("Put any knife but the butter knife in the sink.", kitchen_types)
    assert (a.object_target, a.parent_target) == ("Knife", "SinkBasin")
    assert a.forbidden == ("ButterKnife",)
    a = interpret("Put the spatula, not the ladle, in the drawer.", kitchen_types)
    assert (a.object_target, a.parent_target, a.forbidden) == ("Spatula", "Drawer", ("Ladle",))


def test_a_plan_that_needs_a_forbidden_thing_is_declined_and_says_why(kitchen_types) -> None:
    a = interpret("Heat the potato, but don't use the microwave.", kitchen_types)
    answer = _plan_answer(build_plan(a, kitchen_types), a, kitchen_types)
    assert answer.startswith("I cannot make a plan: the instruction rules out the Microwave")
    a = interpret("Put the spoon in the drawer and don't open the fridge.", kitchen_types)
    answer = _plan_answer(build_plan(a, kitchen_types), a, kitchen_types)
    assert "Put(Spoon, Drawer)" in answer and "Fridge" not in answer


def test_the_planner_keeps_a_denied_state_and_an_unsure_negation(kitchen_types) -> None:
    a = interpret("Put the cup that isn't dirty in the cabinet.", kitchen_types)
    assert (a.object_target, a.parent_target, a.wanted_state) == ("Cup", "Cabinet", "clean")
    a = interpret("Put the tomato in the bowl, not the green one.", kitchen_types)
    assert a.object_target == "Tomato" and a.unsure
    assert any("cannot be honoured" in c for c in a.cues)
