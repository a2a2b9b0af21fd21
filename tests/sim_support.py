"""Helpers for the sim tests: a reactive scripted expert that may read the world's hidden state.

The expert runs ALFRED's subgoal skeletons (``DOMAIN.md`` §3). Like ALFRED's expert it knows
where things are: when a Pickup or Slice fails because the target is shut in a cabinet, drawer or
fridge, it opens that container, retries and closes it again; when a Put fails because the
receptacle is closed, it opens it first and closes it afterwards.
"""

from __future__ import annotations

from workbench.core.types import FailureReason, Goal, GoalReport, Outcome, Subgoal
from workbench.sim.household.world import KitchenWorld


def sg(action: str, obj: str, rec: str | None = None) -> Subgoal:
    return Subgoal(action=action, object=obj, receptacle=rec)


class Expert:
    def __init__(self, world: KitchenWorld) -> None:
        self.world = world
        self.log: list[Outcome] = []

    def run(self, action: str, obj: str, rec: str | None = None) -> Outcome:
        out = self.world.execute(sg(action, obj, rec))
        self.log.append(out)
        return out

    def do(self, action: str, obj: str, rec: str | None = None) -> Outcome:
        w = self.world
        out = self.run(action, obj, rec)
        if out.success:
            return out
        if (
            out.reason == FailureReason.NOT_VISIBLE
            and action in ("Pickup", "Slice")
            and out.instance
        ):
            if out.instance in w.state.objects and w.controller.enclosed(out.instance):
                fid = w.controller.root_furniture(out.instance)
                assert fid is not None
                ctype = w.scene.furniture[fid].type
                opened = self.run("Open", ctype)
                assert opened.success and opened.instance == fid, (opened, fid)
                out = self.run(action, obj, rec)
                if action == "Pickup" and out.success:
                    self.run("Close", ctype)
        elif (
            out.reason == FailureReason.NOT_VISIBLE
            and action == "Put"
            and out.instance
            and out.instance in w.state.objects
            and w.controller.enclosed(out.instance)
        ):
            fid = w.controller.root_furniture(out.instance)
            assert fid is not None
            ctype = w.scene.furniture[fid].type
            assert self.run("Open", ctype).success
            out = self.run(action, obj, rec)
            if out.success:
                self.run("Close", ctype)
        elif out.reason == FailureReason.RECEPTACLE_CLOSED and rec:
            opened = self.run("Open", rec)
            assert opened.success, opened
            out = self.run(action, obj, rec)
            if out.success:
                self.run("Close", rec)
        return out

    def must(self, action: str, obj: str, rec: str | None = None) -> Outcome:
        out = self.do(action, obj, rec)
        assert out.success, (out, [str(o.subgoal) + ":" + str(o.reason) for o in self.log])
        return out


def get_target(ex: Expert, obj: str, sliced: bool) -> str:
    """Pick up the target (slicing it first with a knife when ``sliced``); returns its type."""
    if not sliced:
        ex.must("Pickup", obj)
        return obj
    ex.must("Pickup", "Knife")
    ex.must("Slice", obj)
    ex.must("Put", "Knife", "CounterTop")
    piece = obj + "Sliced"
    ex.must("Pickup", piece)
    return piece


def run_task(world: KitchenWorld, goal: Goal) -> tuple[GoalReport, Expert]:
    """Execute the expert skeleton for ``goal``; returns the goal report and the expert."""
    ex = Expert(world)
    t, o, r = goal.task_type, goal.object_target, goal.parent_target
    if t == "Pick":
        held = get_target(ex, o, goal.object_sliced)
        ex.must("Put", held, r)
    elif t == "Examine":
        get_target(ex, o, goal.object_sliced)
        ex.must("ToggleOn", goal.toggle_target)
    elif t == "Clean":
        held = get_target(ex, o, goal.object_sliced)
        ex.must("Put", held, "SinkBasin")
        ex.must("ToggleOn", "Faucet")
        ex.must("ToggleOff", "Faucet")
        ex.must("Pickup", held)
        ex.must("Put", held, r)
    elif t == "Heat":
        held = get_target(ex, o, goal.object_sliced)
        ex.must("Open", "Microwave")
        ex.must("Put", held, "Microwave")
        ex.must("Close", "Microwave")
        ex.must("ToggleOn", "Microwave")
        ex.must("ToggleOff", "Microwave")
        ex.must("Open", "Microwave")
        ex.must("Pickup", held)
        ex.must("Close", "Microwave")
        ex.must("Put", held, r)
    elif t == "Cool":
        held = get_target(ex, o, goal.object_sliced)
        ex.must("Open", "Fridge")
        ex.must("Put", held, "Fridge")
        ex.must("Close", "Fridge")
        ex.must("Open", "Fridge")
        ex.must("Pickup", held)
        ex.must("Close", "Fridge")
        ex.must("Put", held, r)
    elif t == "Pick Two":
        held = get_target(ex, o, goal.object_sliced)
        ex.must("Put", held, r)
        ex.must("Pickup", held)
        ex.must("Put", held, r)
    elif t == "Stack":
        held = get_target(ex, o, goal.object_sliced)
        ex.must("Put", held, goal.mrecep_target)
        ex.must("Pickup", goal.mrecep_target)
        ex.must("Put", goal.mrecep_target, r)
    else:
        raise AssertionError(t)
    return world.evaluate(goal), ex
