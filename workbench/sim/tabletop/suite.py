"""The UR5e tabletop suite: 60 long-horizon instructions in the spirit of the paper's robot study.

Each task is an instruction, the steps it asks for in a small notation, a seed, and what follows
from the steps: explicit goal conditions (where each object ends up, what is pushed against
what, which lids end closed) and the expert subgoal sequence (a box or the drawer is opened,
with an empty gripper, right before the first object that goes into it is picked up; a stack is
built bottom-up from the object that stays in place). The expert and the goals come from this
module's own expansion of the notation, not from the offline reasoner's reading of the text.

Notation (one string per step)::

    place RedBlock RedBox          # put RedBlock in/on RedBox (opening RedBox first if needed)
    stack YellowCup GreenCup ...   # bottom to top; "stack A B C on Plate" puts A on the plate
    push Ball RedBox               # push Ball against RedBox ("push Ball" pushes it forward)
    open Drawer / close RedBox     # asked for by the instruction (the goal records the state)

Seeds: every box or drawer a task opens starts closed at the task's seed (so the expert plan,
which opens it, is executable as written), and a pushed object starts within reach of a short,
straight push to its target. ``tests/test_tabletop_planner.py`` checks both against the world
(:func:`seed_ok`).
"""

from __future__ import annotations

from workbench.core.tasks import Task
from workbench.core.types import Goal

SCENE = "tabletop-ur5e-v1"

_TABLE = """
# Sort: blocks into the boxes of their colour
Sort | 0 | Put the red block in the red box and the blue block in the blue box, then close both boxes.
    place RedBlock RedBox; place BlueBlock BlueBox; close RedBox; close BlueBox
Sort | 105 | Sort the red, blue and green blocks into the boxes of the same colour.
    place RedBlock RedBox; place BlueBlock BlueBox; place GreenBlock GreenBox
Sort | 200 | Place every block in its matching box; the yellow block has no box, so put it on the plate.
    place RedBlock RedBox; place BlueBlock BlueBox; place GreenBlock GreenBox; place YellowBlock Plate
Sort | 301 | Put the green block in the green box and close it. After that, put the red block in the red box and close it too.
    place GreenBlock GreenBox; close GreenBox; place RedBlock RedBox; close RedBox
Sort | 409 | Move the blue block into the blue box, the green block into the green box and the red block into the red box, then close all the lids.
    place BlueBlock BlueBox; place GreenBlock GreenBox; place RedBlock RedBox; close RedBox; close BlueBox; close GreenBox
Sort | 503 | Drop the red block and the yellow block into the red box, then put the blue block in the blue box and shut both lids.
    place RedBlock RedBox; place YellowBlock RedBox; place BlueBlock BlueBox; close RedBox; close BlueBox
Sort | 600 | Pack the green and yellow blocks into the green box and close it, then put the red cup on the plate.
    place GreenBlock GreenBox; place YellowBlock GreenBox; close GreenBox; place RedCup Plate
Sort | 703 | Put each block into the box that matches its colour, and then close every box.
    place RedBlock RedBox; place BlueBlock BlueBox; place GreenBlock GreenBox; close RedBox; close BlueBox; close GreenBox
Sort | 801 | Store the blue block in the blue box and the red block in the red box. Finally, put the green block on top of the yellow block.
    place BlueBlock BlueBox; place RedBlock RedBox; place GreenBlock YellowBlock
Sort | 903 | Put the red, blue and green blocks in their own boxes, then push the ball against the drawer.
    place RedBlock RedBox; place BlueBlock BlueBox; place GreenBlock GreenBox; push Ball Drawer
# Stack: towers of cups and blocks in a given order
Stack | 1000 | Stack the cups in colour order, then put the green block on the plate.
    stack RedCup BlueCup GreenCup YellowCup; place GreenBlock Plate
Stack | 1100 | Stack the cups in reverse colour order on the plate.
    stack YellowCup GreenCup BlueCup RedCup on Plate
Stack | 1204 | Stack all four cups with the green cup at the bottom, then put the red block in the red box.
    stack GreenCup RedCup BlueCup YellowCup; place RedBlock RedBox
Stack | 1300 | Build a tower of the cups from yellow to red, and afterwards put the blue block on the plate.
    stack YellowCup GreenCup BlueCup RedCup; place BlueBlock Plate
Stack | 1400 | Stack the blocks in colour order, then stack the blue cup on the red cup.
    stack RedBlock BlueBlock GreenBlock YellowBlock; place BlueCup RedCup
Stack | 1500 | Stack the red, green and blue cups in that order on the plate, then put the ball in the yellow cup.
    stack RedCup GreenCup BlueCup on Plate; place Ball YellowCup
Stack | 1600 | Put the yellow cup on the plate, stack the other cups on it in reverse colour order, and drop the ball into the top cup.
    stack YellowCup GreenCup BlueCup RedCup on Plate; place Ball RedCup
Stack | 1700 | Stack the blocks with the yellow one at the bottom and the red one on top, then put the ball in the green cup.
    stack YellowBlock BlueBlock GreenBlock RedBlock; place Ball GreenCup
Stack | 1801 | Stack the cups so that the blue one is at the bottom, then put the green block in the green box.
    stack BlueCup RedCup GreenCup YellowCup; place GreenBlock GreenBox
Stack | 1900 | Stack the blocks in reverse colour order on the plate.
    stack YellowBlock GreenBlock BlueBlock RedBlock on Plate
Stack | 2000 | Put the blue cup on the yellow cup and the red cup on the blue cup. Then put the green cup in the green box and close it.
    place BlueCup YellowCup; place RedCup BlueCup; place GreenCup GreenBox; close GreenBox
Stack | 2101 | Make two towers: the red cup on the blue cup, and the green block on the yellow block. Then push the ball against the red box and put the yellow cup on the plate.
    place RedCup BlueCup; place GreenBlock YellowBlock; push Ball RedBox; place YellowCup Plate
# Store: the drawer
Store | 2200 | Put the ball and the red block in the drawer and close it, then put the blue cup on the plate.
    place Ball Drawer; place RedBlock Drawer; close Drawer; place BlueCup Plate
Store | 2300 | Open the drawer, put the yellow block inside, close it, and then put the blue block in the blue box.
    open Drawer; place YellowBlock Drawer; close Drawer; place BlueBlock BlueBox
Store | 2400 | Store the green cup in the drawer and close the drawer, then stack the blue cup on the red cup.
    place GreenCup Drawer; close Drawer; place BlueCup RedCup
Store | 2504 | Put the blue block and the green block into the drawer, close it, and finally put the red block in the red box.
    place BlueBlock Drawer; place GreenBlock Drawer; close Drawer; place RedBlock RedBox
Store | 2602 | Tidy up: the ball goes into the drawer, the red block into the red box and the yellow cup onto the plate. Close the drawer at the end.
    place Ball Drawer; place RedBlock RedBox; place YellowCup Plate; close Drawer
Store | 2702 | Put the yellow block in the drawer, close the drawer, and stack the cups in colour order.
    place YellowBlock Drawer; close Drawer; stack RedCup BlueCup GreenCup YellowCup
Store | 2815 | Move the red block into the drawer and the blue block into the blue box, then close both.
    place RedBlock Drawer; place BlueBlock BlueBox; close Drawer; close BlueBox
Store | 2900 | Put the ball in the drawer. Next, put the green block in the green box. Lastly, close the drawer and the green box.
    place Ball Drawer; place GreenBlock GreenBox; close Drawer; close GreenBox
Store | 3002 | Open the drawer and put the red block and the green block inside it, then put the yellow block on the plate.
    open Drawer; place RedBlock Drawer; place GreenBlock Drawer; place YellowBlock Plate
Store | 3104 | Put the blue cup in the drawer and close it; then put the yellow block in the green box.
    place BlueCup Drawer; close Drawer; place YellowBlock GreenBox
# Serve: the plate, and cups as holders
Serve | 3200 | Put the red block, the blue block and the yellow block on the plate, then put the ball in the green cup.
    place RedBlock Plate; place BlueBlock Plate; place YellowBlock Plate; place Ball GreenCup
Serve | 3303 | Set the yellow cup on the plate and put the green block into it, then put the red block in the red box.
    place YellowCup Plate; place GreenBlock YellowCup; place RedBlock RedBox
Serve | 3400 | Put a block into each cup of the same colour.
    place RedBlock RedCup; place BlueBlock BlueCup; place GreenBlock GreenCup; place YellowBlock YellowCup
Serve | 3500 | Put the red cup on the plate, the blue block in the red cup, and the ball in the yellow cup.
    place RedCup Plate; place BlueBlock RedCup; place Ball YellowCup
Serve | 3600 | Put the green block and the yellow block on the plate, then stack the blue cup on the red cup and the green cup on the blue cup.
    place GreenBlock Plate; place YellowBlock Plate; place BlueCup RedCup; place GreenCup BlueCup
Serve | 3700 | Place the blue cup on the plate and drop the red block into it. After that, put the yellow block in the drawer and close it.
    place BlueCup Plate; place RedBlock BlueCup; place YellowBlock Drawer; close Drawer
Serve | 3800 | Put the yellow block into the red cup and the green block into the blue cup, then put the red block on the plate.
    place YellowBlock RedCup; place GreenBlock BlueCup; place RedBlock Plate
Serve | 3901 | Put the ball into the blue cup, then put the blue block, the green block and the red block in the blue box and close it.
    place Ball BlueCup; place BlueBlock BlueBox; place GreenBlock BlueBox; place RedBlock BlueBox; close BlueBox
# Push
Push | 4001 | Push the ball against the green box, then put the red block and the blue block in their corresponding boxes.
    push Ball GreenBox; place RedBlock RedBox; place BlueBlock BlueBox
Push | 4103 | Slide the yellow block towards the plate until it touches it, then stack the cups in colour order.
    push YellowBlock Plate; stack RedCup BlueCup GreenCup YellowCup
Push | 4203 | Push the red cup against the drawer, put the green block in the green box, and put the ball in the blue cup.
    push RedCup Drawer; place GreenBlock GreenBox; place Ball BlueCup
Push | 4301 | Push the ball forward, then put the yellow block on the plate and the red block and the green block in the drawer.
    push Ball; place YellowBlock Plate; place RedBlock Drawer; place GreenBlock Drawer
Push | 4401 | Push the green cup against the blue box, then put the blue block in the blue box and close it, and put the red block on the plate.
    push GreenCup BlueBox; place BlueBlock BlueBox; close BlueBox; place RedBlock Plate
Push | 4507 | Slide the blue block against the red box. Then stack the yellow cup on the green cup and the red cup on the yellow cup, and put the green block on the plate.
    push BlueBlock RedBox; place YellowCup GreenCup; place RedCup YellowCup; place GreenBlock Plate
Push | 4616 | Put the green block in the drawer and close it, then push the ball against the blue box and put the yellow block in the red box.
    place GreenBlock Drawer; close Drawer; push Ball BlueBox; place YellowBlock RedBox
Push | 4743 | Push the yellow cup against the green box, then sort the red and green blocks into their corresponding boxes.
    push YellowCup GreenBox; place RedBlock RedBox; place GreenBlock GreenBox
# Mixed: long tidy-ups
Mixed | 4801 | Arrange the red and blue blocks in their corresponding boxes, then stack the cups in reverse colour order.
    place RedBlock RedBox; place BlueBlock BlueBox; stack YellowCup GreenCup BlueCup RedCup
Mixed | 4902 | Put the green block in the green box, the ball in the drawer, close both, and then stack the red cup on the yellow cup.
    place GreenBlock GreenBox; place Ball Drawer; close GreenBox; close Drawer; place RedCup YellowCup
Mixed | 5000 | First put the blue cup on the plate. Then put the red block and the yellow block into the red box and close it. Finally, put the green block on the blue block.
    place BlueCup Plate; place RedBlock RedBox; place YellowBlock RedBox; close RedBox; place GreenBlock BlueBlock
Mixed | 5100 | Stack the cups in colour order on the plate, then put the ball in the drawer and close it.
    stack RedCup BlueCup GreenCup YellowCup on Plate; place Ball Drawer; close Drawer
Mixed | 5215 | Put each coloured block in the box of the same colour, close the lids, and put the yellow block on the plate.
    place RedBlock RedBox; place BlueBlock BlueBox; place GreenBlock GreenBox; close RedBox; close BlueBox; close GreenBox; place YellowBlock Plate
Mixed | 5301 | Put the yellow cup in the green box and close it, then stack the blue cup on the red cup and put the ball in the blue cup.
    place YellowCup GreenBox; close GreenBox; place BlueCup RedCup; place Ball BlueCup
Mixed | 5405 | Clear the table: the red block goes in the red box, the blue block in the blue box, the green block in the drawer, and the ball in the yellow cup.
    place RedBlock RedBox; place BlueBlock BlueBox; place GreenBlock Drawer; place Ball YellowCup
Mixed | 5503 | Put the red cup on the plate and stack the green cup on it. After that, put the blue block in the blue box, close it, and push the ball against the drawer.
    place RedCup Plate; place GreenCup RedCup; place BlueBlock BlueBox; close BlueBox; push Ball Drawer
Mixed | 5611 | Put the red and blue blocks in the drawer and close it, then put the green block in the green box and the yellow block on the plate.
    place RedBlock Drawer; place BlueBlock Drawer; close Drawer; place GreenBlock GreenBox; place YellowBlock Plate
Mixed | 5700 | Stack the blocks in reverse colour order, then put the yellow cup in the drawer and close it.
    stack YellowBlock GreenBlock BlueBlock RedBlock; place YellowCup Drawer; close Drawer
Mixed | 5800 | Put the green cup on the plate, the yellow block into the green cup, the red block into the red box and the blue block into the blue box; then close the red box and the blue box.
    place GreenCup Plate; place YellowBlock GreenCup; place RedBlock RedBox; place BlueBlock BlueBox; close RedBox; close BlueBox
Mixed | 5900 | Put the ball in the red cup, stack the red cup on the blue cup, and then put the green and yellow blocks in the green box and close it.
    place Ball RedCup; place RedCup BlueCup; place GreenBlock GreenBox; place YellowBlock GreenBox; close GreenBox
"""
"""The tasks: ``type | seed | instruction`` and, indented below, the steps (``;``-separated).

The seeds are the first from ``100 * index`` that satisfy :func:`seed_ok` (``python -m
workbench.sim.tabletop.suite`` prints them again after a change to the layout code)."""


def _parse_table(text: str) -> list[tuple[str, int, str, list[str]]]:
    out: list[tuple[str, int, str, list[str]]] = []
    for line in text.splitlines():
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        if line.startswith(" "):
            kind, seed, instruction, _ = out[-1]
            out[-1] = (kind, seed, instruction, [s.strip() for s in line.split(";") if s.strip()])
        else:
            kind, seed, instruction = (x.strip() for x in line.split("|", 2))
            out.append((kind, int(seed), instruction, []))
    return out


_TASKS = _parse_table(_TABLE)


def _containers(steps: list[str]) -> list[str]:
    out = []
    for s in steps:
        w = s.split()
        targets = [w[2]] if w[0] == "place" else ([w[1]] if w[0] == "open" else [])
        for t in targets:
            if (t.endswith("Box") or t == "Drawer") and t not in out:
                out.append(t)
    return out


def expand(steps: list[str]) -> tuple[list[tuple[str, str, str | None]], list[dict]]:
    """The expert subgoals and the goal conditions of a task's steps."""
    plan: list[tuple[str, str, str | None]] = []
    opened: set[str] = set()
    parent: dict[str, str] = {}
    near: dict[str, str] = {}
    state: dict[str, str] = {}

    def place(obj: str, target: str) -> None:
        if (target.endswith("Box") or target == "Drawer") and target not in opened:
            plan.append(("Open", target, None))
            opened.add(target)
        plan.append(("Pickup", obj, None))
        plan.append(("Put", obj, target))
        parent[obj] = target
        near.pop(obj, None)

    for step in steps:
        w = step.split()
        if w[0] == "place":
            place(w[1], w[2])
        elif w[0] == "stack":
            items = w[1:]
            base = None
            if "on" in items:
                k = items.index("on")
                items, base = items[:k], items[k + 1]
            if base:
                place(items[0], base)
            for below, above in zip(items, items[1:], strict=False):
                place(above, below)
        elif w[0] == "push":
            plan.append(("Push", w[1], w[2] if len(w) > 2 else None))
            parent.pop(w[1], None)
            if len(w) > 2:
                near[w[1]] = w[2]
        elif w[0] == "open":
            if w[1] not in opened:
                plan.append(("Open", w[1], None))
                opened.add(w[1])
            state[w[1]] = "open"
        elif w[0] == "close":
            plan.append(("Close", w[1], None))
            opened.discard(w[1])
            state[w[1]] = "closed"
        else:  # pragma: no cover - a typo in the table above
            raise ValueError(f"unknown step {step!r}")
    conds: list[dict] = [{"object": o, "parent": r} for o, r in parent.items()]
    conds += [{"object": o, "near": t} for o, t in near.items()]
    conds += [{"object": c, "state": s} for c, s in state.items()]
    return plan, conds


def tabletop_suite(scene: str = SCENE):
    """The 60 tasks (``Task`` objects with ``expert`` subgoals)."""
    tasks = []
    counters: dict[str, int] = {}
    for kind, seed, text, steps in _TASKS:
        plan, conds = expand(steps)
        counters[kind] = counters.get(kind, 0) + 1
        tasks.append(
            Task(
                id=f"{kind.lower()}-{counters[kind]:02d}",
                task_type=kind,
                instruction=text,
                goal=Goal(task_type=kind, object_target=conds[0]["object"], conditions=conds),
                seed=seed,
                scene=scene,
                expert=tuple(plan),
            )
        )
    return tasks


def seed_ok(world, steps: list[str], seed: int) -> bool:
    """Every container the task opens starts closed; each push is short and in reach."""
    import math

    import numpy as np

    from workbench.sim.tabletop.layout import gap
    from workbench.sim.tabletop.world import initial_open

    opened = initial_open(world.spec, seed)
    if any(opened.get(f"{c}_1", False) for c in _containers(steps)):
        return False
    pushes = [s.split() for s in steps if s.startswith("push")]
    if not pushes:
        return True
    world.reset(seed)
    ctl = world.controller
    base = world.scene.arm.base_pos[:2]
    for w in pushes:
        obj = f"{w[1]}_1"
        pos = world.scene.pose(obj)[0][:2]
        if len(w) < 3:
            if float(np.linalg.norm(pos - base)) > 0.55:
                return False
            continue
        tgt = f"{w[2]}_1"
        g = gap(ctl.footprint(obj), ctl.footprint(tgt))
        if not 0.05 <= g <= 0.3:
            return False
        tpos = world.scene.pose(tgt)[0][:2]
        for s in np.linspace(0.0, 1.0, 11):
            pt = pos + (tpos - pos) * s
            if float(np.linalg.norm(pt - base)) < 0.32:
                return False
        d = (tpos - pos) / float(np.linalg.norm(tpos - pos))
        for other in world.scene.objects:
            if other == obj:
                continue
            opos = world.scene.pose(other)[0][:2]
            along = float(np.dot(opos - pos, d))
            rel = opos - pos
            if 0.0 < along < g and abs(float(d[0] * rel[1] - d[1] * rel[0])) < 0.06:
                return False
        _ = math
    return True


def find_seeds(start: int = 0) -> list[int]:
    """A seed per task that satisfies :func:`seed_ok` (slow: builds the world)."""
    from workbench.sim.scene_file import read_scene_data, scene_path
    from workbench.sim.tabletop.schema import validate
    from workbench.sim.tabletop.world import TabletopWorld

    path = scene_path(SCENE)
    world = TabletopWorld(validate(read_scene_data(path), path))
    out = []
    for k, (_, _, _, steps) in enumerate(_TASKS):
        seed = start + 100 * k
        while not seed_ok(world, steps, seed):
            seed += 1
        out.append(seed)
    world.close()
    return out


if __name__ == "__main__":  # pragma: no cover - maintenance: the seeds for _TABLE
    print(find_seeds())
