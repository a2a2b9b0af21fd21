"""The tabletop's multimodal calls: validity and VSR feedback, answered from a frame's detections.

Only what the overview frame shows counts: the detections (type, colour, ``open`` for boxes and
the drawer, ``held`` for the object in the gripper) and what the robot believes it holds. The
feedback's corrective answer is written as canonical edits (``Insert ... before ...``, ``Skip``,
``Retry``) that :func:`workbench.llm.offline.replan.revise` applies. Opening a box or the drawer
needs an empty gripper here, so a closed target is fixed by setting the object down first; a
vanished object is looked for by opening every closed box and the drawer in view at once.
"""

from __future__ import annotations

from workbench.core.types import Detection
from workbench.llm.offline.canonical import parse_call
from workbench.llm.offline.tabletop_language import COLOUR_ORDER, is_container
from workbench.llm.offline.vision import Seen

_NOTHING = ("", "nothing", "none", "(nothing)", "empty", "(none)")


def _join(items: list[str]) -> str:
    if len(items) <= 1:
        return "".join(items)
    return ", ".join(items[:-1]) + " and " + items[-1]


def _a(word: str) -> str:
    return f"an {word}" if word[:1].lower() in "aeiou" else f"a {word}"


def _attr(dets: list[Detection], name: str) -> bool | None:
    vals = [d.attributes[name] for d in dets if name in d.attributes]
    return any(vals) if vals else None


def _closed_containers(seen: dict[str, list[Detection]], obj: str) -> list[str]:
    """Closed boxes and the drawer in view, the same-coloured box first."""
    closed = [t for t in seen if is_container(t) and _attr(seen[t], "open") is False]
    colour = next((c for c in COLOUR_ORDER if obj.startswith(c)), "")
    return sorted(closed, key=lambda t: (not (colour and t.startswith(colour)), t == "Drawer", t))


def look(subgoal_text: str, held_text: str, dets: list[Detection]) -> Seen:
    """Judge a failed tabletop subgoal against what the overview frame shows."""
    sg = parse_call(subgoal_text or "")
    if sg is None:
        return Seen(
            None,
            subgoal_text,
            False,
            False,
            f"I cannot read the step {subgoal_text!r}.",
            "unreadable",
        )
    seen: dict[str, list[Detection]] = {}
    for d in dets:
        seen.setdefault(d.type, []).append(d)
    held_seen = sorted({d.type for d in dets if d.attributes.get("held")})
    believed = "" if (held_text or "").strip().lower() in _NOTHING else held_text.strip()
    holding = held_seen if (held_seen or dets) else ([believed] if believed else [])
    base = {"held": holding, "surface": "Table"}
    o, act = sg.object, sg.action
    if act == "Put":
        r = sg.receptacle or ""
        if r not in seen:
            closed = _closed_containers(seen, r)
            if closed and not is_container(r):
                return Seen(
                    sg,
                    r,
                    False,
                    False,
                    f"No {r} is visible, but the {closed[0]} is closed; the {r} may be inside.",
                    "hidden",
                    container=closed[0],
                    **base,
                )
            return Seen(
                sg, r, False, False, f"I cannot see {_a(r)} on the table.", "not_visible", **base
            )
        if o not in holding:
            if holding:
                return Seen(
                    sg,
                    r,
                    True,
                    False,
                    f"The gripper holds the {holding[0]}, not the {o}.",
                    "wrong_held",
                    **base,
                )
            where = " It lies on the table." if o in seen else ""
            return Seen(
                sg,
                r,
                True,
                False,
                f"Nothing is in the gripper; the {o} is not held.{where}",
                "dropped",
                **{**base, "held": []},
            )
        if is_container(r) and _attr(seen[r], "open") is False:
            what = "drawer" if r == "Drawer" else "lid"
            return Seen(
                sg,
                r,
                True,
                False,
                f"The {r}'s {what} is closed, so nothing can go in.",
                "closed",
                **base,
            )
        return Seen(
            sg,
            r,
            True,
            True,
            f"The {o} is in the gripper and the {r} is visible and ready.",
            **base,
        )
    if o not in seen and not (act == "Pickup" and o in holding):
        closed = _closed_containers(seen, o)
        if closed and act in ("Pickup", "Push"):
            return Seen(
                sg,
                o,
                False,
                False,
                f"No {o} is visible, but the {closed[0]} is closed; the {o} may be inside.",
                "hidden",
                container=closed[0],
                **base,
            )
        return Seen(
            sg, o, False, False, f"I cannot see {_a(o)} on the table.", "not_visible", **base
        )
    if act == "Pickup":
        if o in holding:
            return Seen(
                sg, o, True, False, f"The gripper already holds the {o}.", "already_held", **base
            )
        if holding:
            return Seen(
                sg,
                o,
                True,
                False,
                f"The gripper is full: it holds the {holding[0]}.",
                "hands_full",
                **base,
            )
        if o in ("Table", "Plate", "Drawer") or o.endswith("Box"):
            return Seen(
                sg,
                o,
                True,
                False,
                f"The {o} is fixed to the table and cannot be picked up.",
                "not_pickupable",
                **base,
            )
        return Seen(sg, o, True, True, f"The {o} is visible and the gripper is empty.", **base)
    if act in ("Open", "Close"):
        want = act == "Open"
        if _attr(seen[o], "open") is want:
            return Seen(
                sg,
                o,
                True,
                False,
                f"The {o} is already {'open' if want else 'closed'}.",
                "already_open" if want else "already_closed",
                **base,
            )
        if holding:
            return Seen(
                sg,
                o,
                True,
                False,
                f"The gripper holds the {holding[0]}; opening and closing need it empty.",
                "hands_full",
                **base,
            )
        return Seen(
            sg, o, True, True, f"The {o} is visible and {'closed' if want else 'open'}.", **base
        )
    if act == "Push":
        if holding:
            return Seen(
                sg,
                o,
                True,
                False,
                f"The gripper holds the {holding[0]}; pushing needs it empty.",
                "hands_full",
                **base,
            )
        r = sg.receptacle
        if r and r not in seen:
            return Seen(
                sg,
                r,
                False,
                False,
                f"I cannot see {_a(r)} to push the {o} against.",
                "not_visible",
                **base,
            )
        return Seen(
            sg, o, True, True, f"The {o} is visible on the table and the gripper is empty.", **base
        )
    return Seen(sg, o, True, True, f"The {o} is visible.", **base)


def feedback_text(seen: Seen, dets: list[Detection] | None = None) -> str:
    sg = seen.subgoal
    if sg is None:
        return (
            "Q1: What went wrong?\nA1: The failed step could not be read.\n"
            "Q2: What should the robot do instead?\nA2: Keep the plan."
        )
    s, o, p = str(sg), sg.object, seen.problem
    if p == "hidden" and sg.action == "Put":
        c, r = seen.container, seen.target
        what = f"The {r} is not in view; the closed {c} may hold it."
        todo = f"Insert Put({o}, Table), Open({c}), Pickup({o}) before {s}. Set the {o} down, open the {c}, then pick the {o} up again."
    elif p == "hidden":
        by_type: dict[str, list[Detection]] = {}
        for d in dets or []:
            by_type.setdefault(d.type, []).append(d)
        closed = _closed_containers(by_type, o) or [seen.container]
        opens = ", ".join(f"Open({c})" for c in closed)
        what = (
            f"The {o} is not in view; it may be inside one of the closed containers in view "
            f"({_join(closed)})."
        )
        todo = f"Insert {opens} before {s}. Look inside them, then try again."
    elif p == "closed":
        r = seen.target
        what = f"The {r} is closed, so the {o} cannot go in, and opening it needs an empty gripper."
        todo = f"Insert Put({o}, Table), Open({r}), Pickup({o}) before {s}. Set the {o} down, open the {r}, pick the {o} up again."
    elif p == "dropped":
        what = f"The {o} slipped out of the gripper; it is not held any more."
        todo = f"Insert Pickup({o}) before {s}."
    elif p == "wrong_held":
        h = seen.held[0]
        what = f"The gripper holds the {h}, not the {o}."
        todo = f"Insert Put({h}, Table) before {s}. Insert Pickup({o}) before {s}."
    elif p == "hands_full" and sg.action in ("Open", "Close", "Push"):
        h = seen.held[0]
        what = f"The gripper holds the {h}; {sg.action} needs it empty."
        todo = f"Insert Put({h}, Table) before {s}. Insert Pickup({h}) after {s}."
    elif p == "hands_full":
        h = seen.held[0]
        what = f"The gripper already holds the {h}, and it holds one thing at a time."
        todo = f"Insert Put({h}, Table) before {s}."
    elif p in ("already_open", "already_closed", "already_held"):
        state = p.removeprefix("already_").replace("held", "in the gripper")
        what = f"The {o} is already {state}, so {s} has nothing to do."
        todo = f"Skip {s}."
    elif p == "not_pickupable":
        what = f"The {o} is fixed to the table."
        todo = f"Skip {s}."
    elif p == "not_visible":
        what = f"No {seen.target} is in view, and nothing in view could hide one."
        todo = f"Retry {s}."
    else:
        what = f"Everything {s} needs is in view; the arm probably missed."
        todo = f"Retry {s}."
    return f"Q1: What went wrong?\nA1: {what}\nQ2: What should the robot do instead?\nA2: {todo}"


__all__ = ["feedback_text", "look"]
