"""Reading plans, QA and verdicts in the formats real models produce; grounding names."""

from __future__ import annotations

import pytest

from workbench.core.errors import PlanParseError
from workbench.core.types import HOUSEHOLD_ACTIONS, Subgoal
from workbench.planner.grounding import Grounder
from workbench.planner.loop import describe_changes
from workbench.planner.parsing import parse_plan, parse_qa, parse_verdict

TYPES = [
    "Apple",
    "AppleSliced",
    "Knife",
    "ButterKnife",
    "DiningTable",
    "Fridge",
    "CounterTop",
    "CoffeeMachine",
    "Mug",
    "SinkBasin",
    "Faucet",
    "Microwave",
    "DeskLamp",
    "Potato",
    "Cabinet",
]
G = Grounder(TYPES)


def plan(text: str) -> list[str]:
    return [str(s) for s in parse_plan(text, HOUSEHOLD_ACTIONS, G).subgoals]


@pytest.mark.parametrize(
    "text",
    [
        "1. Pickup(Knife)\n2. Put(Knife, CounterTop)",
        "1) (Pickup, Knife)\n2) (Put, Knife, CounterTop)",
        "Step 1: pick up the knife\nStep 2: put the knife on the counter",
        "- PickupObject: Knife\n- PutObject: Knife, CounterTop",
        "**1.** `Pickup(knife)`\n**2.** `Put(knife, countertop)`",
        '[["Pickup", "Knife", null], ["Put", "Knife", "CounterTop"]]',
        '[{"action": "Pickup", "object": "Knife"}, {"action": "Put", "object": "Knife", "receptacle": "CounterTop"}]',
        "Here is the plan:\n1. Pickup(Knife) - to cut with\n2. Put(Knife, CounterTop)\nThis plan uses the knife.",
        "1. PICKUP(KNIFE)\n2. put(Knife,CounterTop)",
        "1. Navigate(CounterTop)\n2. Pickup(Knife)\n3. Put(Knife, CounterTop)",
    ],
)
def test_plan_formats(text: str) -> None:
    assert plan(text) == ["Pickup(Knife)", "Put(Knife, CounterTop)"]


def test_trailing_commentary_ends_the_plan() -> None:
    assert plan("1. Pickup(Apple)\nNote: be careful.\n5. Pickup(Mug)") == ["Pickup(Apple)"]


def test_grounding_free_text_names() -> None:
    assert plan(
        "1. Put(Mug, coffee maker)\n2. Open(refrigerator)\n3. Put(apple slice, the table)"
    ) == [
        "Put(Mug, CoffeeMachine)",
        "Open(Fridge)",
        "Put(AppleSliced, DiningTable)",
    ]
    assert G.ground("appel").type == "Apple"
    assert G.ground("sliced apple").type == "AppleSliced"
    assert G.ground("the sink").type == "SinkBasin"
    assert G.ground("lamp").type == "DeskLamp"
    assert G.ground("spaceship").type is None


def test_hallucinated_object_is_a_warning_not_a_crash() -> None:
    parsed = parse_plan("1. Pickup(Laptop)\n2. Fly(Apple)\n3. Put(Apple)", HOUSEHOLD_ACTIONS, G)
    assert [str(s) for s in parsed.subgoals] == ["Pickup(Laptop)"]
    assert any("not in the scene" in w for w in parsed.warnings)
    assert any("unknown action" in w for w in parsed.warnings)
    assert any("without a receptacle" in w for w in parsed.warnings)


@pytest.mark.parametrize(
    "text, message",
    [
        ("", "no subgoal .* was empty"),
        ("Sure! Let me think...", "no subgoal .* began: 'Sure! Let me think...'"),
        ("I cannot help with that.", "the planner made no plan: I cannot help with that.$"),
        (
            "I can't plan this:\nthere is no purple block.",
            "made no plan: I can't plan this: there is no purple block.$",
        ),
        (
            "I cannot make a plan: there is no sofa in this scene.",
            "the planner made no plan: There is no sofa in this scene.$",
        ),
        ("I cannot make a plan.", "the planner made no plan: I cannot make a plan.$"),
    ],
)
def test_no_plan_is_a_clear_error(text: str, message: str) -> None:
    with pytest.raises(PlanParseError, match=message):
        parse_plan(text, HOUSEHOLD_ACTIONS, G)


def test_qa_pairs() -> None:
    pairs = parse_qa(
        "Q1: What first?\nA1: The knife.\n**Q2:** Then?\n**A2:** Slice\nthe apple.\nQuestion 3: x\nAnswer 3: y"
    )
    assert [(p.question, p.answer) for p in pairs] == [
        ("What first?", "The knife."),
        ("Then?", "Slice the apple."),
        ("x", "y"),
    ]


@pytest.mark.parametrize(
    "text, valid, visible",
    [
        ("Target visible: yes\nAction feasible: yes\nVerdict: valid\nReason: fine", True, True),
        ("Target visible: yes\nAction feasible: no\nVerdict: invalid\nReason: closed", False, True),
        ("**Target visible:** no\n**Verdict:** Invalid", False, False),
        ("Target visible: yes\nAction feasible: yes", True, True),
        ("The step is not valid because the fridge is closed.", False, None),
        ("gibberish", False, None),
    ],
)
def test_verdicts(text: str, valid: bool, visible: bool | None) -> None:
    v = parse_verdict(text)
    assert v.valid is valid
    assert v.target_visible is visible


def test_describe_changes() -> None:
    a = [
        Subgoal(action="Put", object="Apple", receptacle="Fridge"),
        Subgoal(action="Close", object="Fridge"),
    ]
    b = [Subgoal(action="Open", object="Fridge"), *a]
    assert describe_changes(a, b, offset=4) == ["inserted Open(Fridge) as step 5"]
    assert describe_changes(a, a) == ["no change"]
