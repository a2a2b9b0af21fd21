"""A re-plan must not repeat a step that just failed for a reason that still holds."""

from __future__ import annotations

from workbench.core.types import Subgoal
from workbench.planner.repeats import bears_on, blocked_repeat, refused_repeat


def sg(action: str, obj: str, rec: str | None = None) -> Subgoal:
    return Subgoal(action=action, object=obj, receptacle=rec)


PUT = sg("Put", "Vase", "SideTable")


def test_a_step_bears_on_a_failed_one_through_its_arguments_the_hand_or_what_is_open() -> None:
    assert bears_on(sg("Pickup", "Statue"), PUT)  # the hand changes
    assert bears_on(sg("Open", "Drawer"), sg("Pickup", "Pen"))  # what is in sight changes
    assert bears_on(sg("ToggleOff", "SideTable"), PUT)  # acts on its receptacle
    assert not bears_on(sg("ToggleOn", "DeskLamp"), PUT)
    assert not bears_on(sg("Slice", "Bread"), sg("Pickup", "Pen"))


def test_an_unchanged_repeat_is_found_wherever_it_comes_first() -> None:
    assert blocked_repeat(PUT, [PUT, sg("Pickup", "Box")]) == 0
    assert blocked_repeat(PUT, [sg("ToggleOn", "FloorLamp"), PUT]) == 1
    assert blocked_repeat(PUT, [sg("Put", "Vase", "Sofa"), sg("Pickup", "Vase"), PUT]) is None
    assert blocked_repeat(PUT, [sg("Put", "Vase", "CoffeeTable")]) is None  # changed


def test_a_reason_seen_in_the_frame_refuses_the_first_unchanged_repeat() -> None:
    assert refused_repeat(PUT, [PUT], target_visible=True, unchanged_before=0) == 0


def test_out_of_sight_allows_one_look_elsewhere_then_refuses() -> None:
    pick = sg("Pickup", "Pen")
    assert refused_repeat(pick, [pick], target_visible=False, unchanged_before=0) is None
    assert refused_repeat(pick, [pick], target_visible=False, unchanged_before=1) == 0
    opened = [sg("Open", "Drawer"), pick, sg("Close", "Drawer")]
    assert refused_repeat(pick, opened, target_visible=False, unchanged_before=5) is None


def test_a_re_planner_that_repeats_a_blocked_step_is_refused(kitchen, offline_model, tmp_path):
    """The fridge is shut as the apple goes in; a re-plan that just retries the Put is refused
    instead of failing the same way until the failure budget runs out."""
    from workbench.llm.offline import OfflineReasoner
    from workbench.session.runner import EpisodeConfig, EpisodeRunner

    class Retrying(OfflineReasoner):
        def answer(self, request):
            if request.template == "replan":
                return "1. " + str(request.inputs["subgoal"])
            return super().answer(request)

    cfg = EpisodeConfig(
        instruction="Put a chilled apple slice on the dining table", inject=["door_closed"]
    )
    runner = EpisodeRunner(cfg, world=kitchen, model=Retrying(), session_dir=tmp_path / "s")
    result = runner.run()
    assert result["success"] is False
    assert result["stop_reason"].startswith("re-plan repeats Put(")
    notices = [e.message for e in runner.log.events if e.kind == "notice"]
    assert any("the revision is refused" in m for m in notices)
    failed = [s for s in result["steps"] if not s["success"]]
    assert len(failed) == 1  # one failure, not ten


def test_the_offline_re_planner_never_repeats_a_blocked_step(run_episode) -> None:
    result, runner = run_episode(
        "Put a chilled apple slice on the dining table", inject=["door_closed"]
    )
    assert result["success"], result["stop_reason"]
    assert not any(e.kind == "notice" and "refused" in e.message for e in runner.log.events)


def test_the_offline_re_planner_looks_inside_when_a_seen_thing_is_out_of_sight() -> None:
    """A retry of a pickup whose target is out of sight would fail the same way: the offline
    re-planner opens a container it has seen and not opened yet, even when the thing itself was
    seen before (it may have been put away since)."""
    from workbench.llm.offline.replan import revise

    feedback = "Q1: What went wrong?\nA1: No Pen is visible.\nQ2: What should change?\nA2: Retry Pickup(Pen)."
    plan = "1. Pickup(Pen)\n2. Put(Pen, Desk)"
    out_of_sight = "Target visible: no\nAction feasible: no\nVerdict: invalid\nReason: no pen"
    revised = revise(plan, "1", feedback, "Pen, Drawer, Desk", "Pickup(Pen)", "", out_of_sight)
    assert revised[:3] == [sg("Open", "Drawer"), sg("Pickup", "Pen"), sg("Close", "Drawer")]
    in_view = "Target visible: yes\nAction feasible: yes\nVerdict: valid\nReason: in view"
    assert revise(plan, "1", feedback, "Pen, Drawer, Desk", "Pickup(Pen)", "", in_view)[0] == sg(
        "Pickup", "Pen"
    )
