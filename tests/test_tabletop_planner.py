"""The Socratic loop on the UR5e tabletop: the offline reasoner's reading, the suite, VSR."""

from __future__ import annotations

import statistics

import pytest

from workbench.core.types import Detection, Subgoal
from workbench.evals.suites import suite_tasks
from workbench.language.tabletop_language import goal_conditions, plan_ops, read_instruction
from workbench.llm.offline.canonical import parse_plan
from workbench.llm.offline.tabletop import answer, read_sequence
from workbench.sim.tabletop.suite import seed_ok

SCENE = "tabletop-ur5e-v1"
TYPES = [
    "Ball",
    "BlueBlock",
    "BlueBox",
    "BlueCup",
    "Drawer",
    "GreenBlock",
    "GreenBox",
    "GreenCup",
    "Plate",
    "RedBlock",
    "RedBox",
    "RedCup",
    "Table",
    "YellowBlock",
    "YellowCup",
]
INPUTS = {"objects": ", ".join(TYPES), "actions": "Pickup, Put, Open, Close, Push"}
DONE = "Put the red block in the red box and the blue block in the blue box"


def plan(text: str) -> list[str]:
    return [str(s) for s in plan_ops(read_instruction(text, TYPES).ops)]


@pytest.mark.parametrize(
    "text, expected",
    [
        (
            "Arrange the red and blue blocks in their corresponding boxes, then stack the cups in "
            "reverse colour order.",
            "Open(RedBox) Pickup(RedBlock) Put(RedBlock, RedBox) Open(BlueBox) Pickup(BlueBlock) "
            "Put(BlueBlock, BlueBox) Pickup(GreenCup) Put(GreenCup, YellowCup) Pickup(BlueCup) "
            "Put(BlueCup, GreenCup) Pickup(RedCup) Put(RedCup, BlueCup)",
        ),
        (
            "Put each block in the box of the same colour.",
            "Open(RedBox) Pickup(RedBlock) Put(RedBlock, RedBox) Open(BlueBox) Pickup(BlueBlock) "
            "Put(BlueBlock, BlueBox) Open(GreenBox) Pickup(GreenBlock) Put(GreenBlock, GreenBox)",
        ),
        (
            "Stack all the cups on the plate with the green one at the bottom.",
            "Pickup(GreenCup) Put(GreenCup, Plate) Pickup(RedCup) Put(RedCup, GreenCup) "
            "Pickup(BlueCup) Put(BlueCup, RedCup) Pickup(YellowCup) Put(YellowCup, BlueCup)",
        ),
        (
            "First put the ball in the drawer. After that, close it. Finally push the yellow "
            "block against the plate.",
            "Open(Drawer) Pickup(Ball) Put(Ball, Drawer) Close(Drawer) Push(YellowBlock, Plate)",
        ),
        (
            "Put the yellow block on the plate and the red block and the green block in the drawer.",
            "Pickup(YellowBlock) Put(YellowBlock, Plate) Open(Drawer) Pickup(RedBlock) "
            "Put(RedBlock, Drawer) Pickup(GreenBlock) Put(GreenBlock, Drawer)",
        ),
        (
            "Put the cups on the plate in reverse colour order.",
            "Pickup(YellowCup) Put(YellowCup, Plate) Pickup(GreenCup) Put(GreenCup, YellowCup) "
            "Pickup(BlueCup) Put(BlueCup, GreenCup) Pickup(RedCup) Put(RedCup, BlueCup)",
        ),
        (
            "Put the blocks in the drawer in reverse order.",
            "Open(Drawer) Pickup(RedBlock) Put(RedBlock, Drawer) Pickup(BlueBlock) "
            "Put(BlueBlock, Drawer) Pickup(GreenBlock) Put(GreenBlock, Drawer) "
            "Pickup(YellowBlock) Put(YellowBlock, Drawer)",
        ),
        (
            "Put all cups except the green one on the table.",
            "Pickup(RedCup) Put(RedCup, Table) Pickup(BlueCup) Put(BlueCup, Table) "
            "Pickup(YellowCup) Put(YellowCup, Table)",
        ),
    ],
)
def test_the_reasoner_reads_colours_plurals_order_and_sequences(text: str, expected: str) -> None:
    assert " ".join(plan(text)).replace(", ", ",").split() == expected.replace(", ", ",").split()


def test_no_corresponding_box_is_noted_not_invented() -> None:
    reading = read_instruction("Put every block in its matching box.", TYPES)
    assert not any(op.target == "YellowBox" for op in reading.ops)
    assert any("YellowBox" in n for n in reading.notes)


@pytest.mark.parametrize(
    "text, reason",
    [
        (
            "Put the purple block in the red box.",
            "no purple block on this table; the blocks are red",
        ),
        ("Put the orange cups on the plate.", "no orange cup on this table"),
        ("Put the yellow block in the yellow box.", "no yellow box on this table; the boxes are"),
        ("Stack the boxes on the plate.", "the plate stay where they are"),
        ("Make me a sandwich.", "names nothing on this table"),
    ],
)
def test_nothing_to_do_says_why(text: str, reason: str) -> None:
    assert plan(text) == []
    inputs = {**INPUTS, "instruction": text}
    std = answer("std", inputs, [])
    assert reason in std
    tp = answer("tp_nostd", inputs, [])
    assert tp.startswith("I cannot make a plan.") and reason in tp


def test_goal_conditions_follow_the_last_place_and_the_asked_states() -> None:
    conds = goal_conditions(
        read_instruction(
            "Put the ball in the red cup, then put it in the drawer and close it.", TYPES
        ).ops
    )
    assert {"object": "Ball", "parent": "Drawer"} in conds
    assert {"object": "Drawer", "state": "closed"} in conds
    assert {"object": "Ball", "parent": "RedCup"} not in conds


def test_the_plan_follows_the_self_qa() -> None:
    qa = answer("std", {**INPUTS, "instruction": DONE}, [])
    assert "whole sequence" in qa and "open RedBox" in qa
    edited = qa.replace("move BlueBlock into BlueBox", "move BlueBlock onto Plate")
    steps = parse_plan(answer("tp", {**INPUTS, "instruction": DONE, "qa": edited}, []))
    assert Subgoal(action="Put", object="BlueBlock", receptacle="Plate") in steps
    assert read_sequence("no sequence here", TYPES) is None


def test_the_reasoner_reads_a_prompt_as_its_domain_reads() -> None:
    from workbench.llm.offline import OfflineReasoner
    from workbench.llm.protocol import ChatRequest, Message, TextPart

    def ask(domain: str, inputs: dict) -> str:
        msg = Message(role="user", content=[TextPart(text="plan")])
        req = ChatRequest(
            purpose="tp",
            template="tp_nostd",
            template_hash="x",
            messages=[msg],
            inputs=inputs,
            domain=domain,
        )
        return OfflineReasoner().answer(req)

    inputs = {**INPUTS, "instruction": "Put the red block in the red box."}
    tabletop = parse_plan(ask("tabletop", inputs))
    assert Subgoal(action="Put", object="RedBlock", receptacle="RedBox") in tabletop
    kitchen = {"objects": "Apple, Fridge, Plate, CounterTop", "actions": "Pickup, Put, Open, Close"}
    plan = parse_plan(ask("household", {**kitchen, "instruction": "Put an apple on the plate."}))
    assert Subgoal(action="Put", object="Apple", receptacle="Plate") in plan
    assert "reads household and tabletop scenes, not 'orbital'" in ask("orbital", inputs)


def test_validity_and_feedback_read_the_frame() -> None:
    box = Detection(
        type="RedBox", instance="RedBox_1", bbox=(0, 0, 9, 9), pixels=80, attributes={"open": False}
    )
    held = Detection(
        type="RedBlock",
        instance="RedBlock_1",
        bbox=(0, 0, 3, 3),
        pixels=20,
        attributes={"held": True},
    )
    inputs = {"subgoal": "Put(RedBlock, RedBox)", "held": "RedBlock", "instruction": DONE}
    assert "Verdict: invalid" in answer("validity", inputs, [box, held])
    fb = answer("feedback", inputs, [box, held])
    assert "Insert Put(RedBlock, Table), Open(RedBox), Pickup(RedBlock) before" in fb
    dropped = held.model_copy(update={"attributes": {"held": False}})
    assert "Insert Pickup(RedBlock) before" in answer("feedback", inputs, [box, dropped])


def test_a_put_that_keeps_failing_on_a_full_plate_goes_to_the_table() -> None:
    def det(t: str, bbox: tuple[int, int, int, int], **attributes: bool) -> Detection:
        return Detection(type=t, instance=f"{t}_1", bbox=bbox, pixels=90, attributes=attributes)

    plate = det("Plate", (100, 100, 160, 140))
    held = det("GreenCup", (120, 20, 140, 50), held=True)
    on = [det("RedCup", (105, 90, 125, 120)), det("BlueCup", (130, 95, 150, 125))]
    beside = det("YellowCup", (200, 90, 220, 120))
    inputs = {"subgoal": "Put(GreenCup, Plate)", "held": "GreenCup", "instruction": "x"}
    fb = answer("feedback", inputs, [plate, held, *on, beside])
    assert "the RedCup and BlueCup already stand on it" in fb
    assert "Replace Put(GreenCup, Plate) with Put(GreenCup, Table)" in fb
    # nothing on the plate in the frame: no reason to give up on it
    assert "Retry Put(GreenCup, Plate)" in answer("feedback", inputs, [plate, held, beside])


def test_the_suite_has_60_long_tasks_and_expert_plans_the_planner_matches() -> None:
    tasks = suite_tasks(SCENE)
    assert len(tasks) == 60 and len({t.id for t in tasks}) == 60
    assert statistics.mean(len(t.expert) for t in tasks) >= 8
    for t in tasks:
        assert t.goal.conditions and t.expert
        qa = answer("std", {**INPUTS, "instruction": t.instruction}, [])
        steps = parse_plan(answer("tp", {**INPUTS, "instruction": t.instruction, "qa": qa}, []))
        assert [s.as_triple() for s in steps] == list(t.expert), t.id


def test_the_suite_seeds_keep_their_promises(tabletop) -> None:
    from workbench.sim.tabletop.suite import _TASKS

    tasks = suite_tasks(SCENE)
    for task, (_, _, _, steps) in zip(tasks, _TASKS, strict=True):
        assert seed_ok(tabletop, steps, task.seed), task.id


@pytest.fixture(scope="module")
def tabletop():
    from workbench.sim import load_world

    world = load_world(SCENE)
    yield world
    world.close()


@pytest.fixture
def run(tabletop, tmp_path):
    from workbench.llm.registry import make_model
    from workbench.session.runner import EpisodeConfig, EpisodeRunner

    model = make_model("offline")

    def go(instruction: str, **kw):
        cfg = EpisodeConfig(scene=SCENE, instruction=instruction, **kw)
        runner = EpisodeRunner(
            cfg,
            world=tabletop,
            model=model,
            session_dir=tmp_path / f"s{len(list(tmp_path.iterdir()))}",
        )
        return runner.run(), runner

    return go


def test_the_done_means_instruction_succeeds(run) -> None:
    result, _ = run(DONE)
    assert result["success"], result["stop_reason"]
    parents = {o["type"]: o["parent"] for o in result["final_state"]}
    assert parents["RedBlock"] == "RedBox" and parents["BlueBlock"] == "BlueBox"
    assert result["goal"]["conditions"] == [
        {"object": "RedBlock", "parent": "RedBox"},
        {"object": "BlueBlock", "parent": "BlueBox"},
    ]


@pytest.mark.parametrize("task_id", ["sort-04", "stack-05", "store-01"])
def test_suite_tasks_complete_offline(run, task_id: str) -> None:
    task = next(t for t in suite_tasks(SCENE) if t.id == task_id)
    result, runner = run(task.instruction, seed=task.seed, goal=task.goal, task_id=task.id)
    assert result["success"], (task_id, result["stop_reason"])
    first = next(e for e in runner.log.events if e.kind == "plan")
    assert [s.as_triple() for s in first.plan.subgoals] == list(task.expert)


def test_an_injected_grasp_slip_is_recovered_through_vsr(run) -> None:
    result, runner = run(DONE, seed=9, inject=["grasp_slip@3"])
    kinds = [e.kind for e in runner.log.events]
    assert "failure_injected" in kinds, "the slip never happened"
    assert result["success"], result["stop_reason"]
    assert result["replans"] >= 1 and {"validity", "feedback", "revision"} <= set(kinds)
    static, _ = run(DONE, seed=9, inject=["grasp_slip@3"], variant="static")
    assert not static["success"]


def test_a_stack_in_colour_order_follows_the_order_the_rules_state() -> None:
    text = "Stack the four cups in colour order."
    assert plan_ops(read_instruction(text, TYPES).ops)[:2] == [
        Subgoal(action="Pickup", object="BlueCup"),
        Subgoal(action="Put", object="BlueCup", receptacle="RedCup"),
    ]
    rules = "- Cups stack.\n- The colour order is yellow, green, blue, red. A stack ..."
    steps = plan_ops(read_instruction(text, TYPES, rules).ops)
    assert steps[1] == Subgoal(action="Put", object="GreenCup", receptacle="YellowCup")
    assert steps[-1] == Subgoal(action="Put", object="RedCup", receptacle="BlueCup")
