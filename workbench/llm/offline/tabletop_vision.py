"""The tabletop's multimodal calls: validity and VSR feedback, answered from a frame's detections.

Only what the overview frame shows counts: the detections (type, colour, ``open`` for boxes and
the drawer, ``held`` for the object in the gripper) and what the robot believes it holds. The
feedback's corrective answer is written as canonical edits (``Insert ... before ...``, ``Skip``,
``Retry``) that :func:`workbench.llm.offline.replan.revise` applies. Opening a box or the drawer
needs an empty gripper here, so a closed target is fixed by setting the object down first; a
vanished object is looked for by opening every closed box and the drawer in view at once.
"""

from __future__ import annotations

from workbench.core.types import Detection, Subgoal
from workbench.language.tabletop_language import COLOUR_ORDER, is_container
from workbench.llm.offline.canonical import parse_call
from workbench.llm.offline.vision import Seen, article, attribute, by_type, read_hand


def _join(items: list[str]) -> str:
    if len(items) <= 1:
        return "".join(items)
    return ", ".join(items[:-1]) + " and " + items[-1]


def _closed_containers(seen: dict[str, list[Detection]], obj: str) -> list[str]:
    """Closed boxes and the drawer in view, the same-coloured box first."""
    closed = [t for t in seen if is_container(t) and attribute(seen[t], "open") is False]
    colour = next((c for c in COLOUR_ORDER if obj.startswith(c)), "")
    return sorted(closed, key=lambda t: (not (colour and t.startswith(colour)), t == "Drawer", t))


def _not_in_view(
    sg: Subgoal, target: str, seen: dict[str, list[Detection]], base: dict, may_hide: bool
) -> Seen:
    """``target`` is not in view: perhaps inside a closed box or the drawer in view, when it
    ``may_hide`` there (``hidden``), else simply not on the table (``not_visible``)."""
    closed = _closed_containers(seen, target)
    if closed and may_hide:
        return Seen.missing(
            sg,
            target,
            f"No {target} is visible, but the {closed[0]} is closed; the {target} may be inside.",
            "hidden",
            container=closed[0],
            **base,
        )
    return Seen.missing(
        sg, target, f"I cannot see {article(target)} on the table.", "not_visible", **base
    )


def look(subgoal_text: str, held_text: str, dets: list[Detection]) -> Seen:
    """Judge a failed tabletop subgoal against what the overview frame shows."""
    sg = parse_call(subgoal_text or "")
    if sg is None:
        return Seen.unreadable(subgoal_text)
    seen = by_type(dets)
    holding, _, _ = read_hand(held_text, dets)
    base = {"held": holding, "surface": "Table"}
    o, act = sg.object, sg.action
    if act == "Put":
        return _look_put(sg, sg.receptacle or "", seen, holding, base)
    if o not in seen and not (act == "Pickup" and o in holding):
        return _not_in_view(sg, o, seen, base, may_hide=act in ("Pickup", "Push"))
    if act == "Pickup":
        if o in holding:
            return Seen.blocked(
                sg, o, f"The gripper already holds the {o}.", "already_held", **base
            )
        if holding:
            return Seen.blocked(
                sg, o, f"The gripper is full: it holds the {holding[0]}.", "hands_full", **base
            )
        if o in ("Table", "Plate", "Drawer") or o.endswith("Box"):
            return Seen.blocked(
                sg,
                o,
                f"The {o} is fixed to the table and cannot be picked up.",
                "not_pickupable",
                **base,
            )
        return Seen.fine(sg, o, f"The {o} is visible and the gripper is empty.", **base)
    if act in ("Open", "Close"):
        want = act == "Open"
        if attribute(seen[o], "open") is want:
            return Seen.blocked(
                sg,
                o,
                f"The {o} is already {'open' if want else 'closed'}.",
                "already_open" if want else "already_closed",
                **base,
            )
        if holding:
            return Seen.blocked(
                sg,
                o,
                f"The gripper holds the {holding[0]}; opening and closing need it empty.",
                "hands_full",
                **base,
            )
        return Seen.fine(sg, o, f"The {o} is visible and {'closed' if want else 'open'}.", **base)
    if act == "Push":
        if holding:
            return Seen.blocked(
                sg,
                o,
                f"The gripper holds the {holding[0]}; pushing needs it empty.",
                "hands_full",
                **base,
            )
        r = sg.receptacle
        if r and r not in seen:
            return Seen.missing(
                sg, r, f"I cannot see {article(r)} to push the {o} against.", "not_visible", **base
            )
        return Seen.fine(
            sg, o, f"The {o} is visible on the table and the gripper is empty.", **base
        )
    return Seen.fine(sg, o, f"The {o} is visible.", **base)


def _look_put(
    sg: Subgoal, r: str, seen: dict[str, list[Detection]], holding: list[str], base: dict
) -> Seen:
    """Put: the place must be in view (and open, for a box or the drawer), the object held."""
    o = sg.object
    if r not in seen:
        return _not_in_view(sg, r, seen, base, may_hide=not is_container(r))
    if o not in holding:
        if holding:
            return Seen.blocked(
                sg,
                r,
                f"The gripper holds the {holding[0]}, not the {o}.",
                "wrong_held",
                **base,
            )
        where = " It lies on the table." if o in seen else ""
        return Seen.blocked(
            sg,
            r,
            f"Nothing is in the gripper; the {o} is not held.{where}",
            "dropped",
            **{**base, "held": []},
        )
    if is_container(r) and attribute(seen[r], "open") is False:
        what = "drawer" if r == "Drawer" else "lid"
        return Seen.blocked(
            sg, r, f"The {r}'s {what} is closed, so nothing can go in.", "closed", **base
        )
    return Seen.fine(sg, r, f"The {o} is in the gripper and the {r} is visible and ready.", **base)


def _on_plate(dets: list[Detection], obj: str) -> list[str]:
    """The loose objects in the frame standing on the plate (the bottom middle of their box
    inside the plate's), other than ``obj`` and anything held."""
    plates = [d for d in dets if d.type == "Plate"]
    if not plates:
        return []
    x0, y0, x1, y1 = plates[0].bbox
    out: list[str] = []
    for d in dets:
        if (
            d.type == obj
            or d.attributes.get("held")
            or not d.type.endswith(("Cup", "Block", "Ball"))
        ):
            continue
        cx, bottom = (d.bbox[0] + d.bbox[2]) / 2, d.bbox[3]
        if x0 <= cx <= x1 and y0 <= bottom <= y1 + 2 and d.type not in out:
            out.append(d.type)
    return out


def feedback_text(seen: Seen, dets: list[Detection] | None = None) -> str:
    sg = seen.subgoal
    if sg is None:
        return (
            "Q1: What went wrong?\nA1: The failed step could not be read.\n"
            "Q2: What should the robot do instead?\nA2: Keep the plan."
        )
    s, o, p = str(sg), sg.object, seen.problem
    on_plate = _on_plate(dets or [], o) if (sg.action, sg.receptacle) == ("Put", "Plate") else []
    if p == "hidden" and sg.action == "Put":
        c, r = seen.container, seen.target
        what = f"The {r} is not in view; the closed {c} may hold it."
        todo = f"Insert Put({o}, Table), Open({c}), Pickup({o}) before {s}. Set the {o} down, open the {c}, then pick the {o} up again."
    elif p == "hidden":
        closed = _closed_containers(by_type(dets or []), o) or [seen.container]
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
    elif on_plate:
        # Reached only after the redo failed too: with things already standing on the plate,
        # the likely reason is that no room is left on it.
        what = f"The Plate looks full: the {_join(on_plate)} already {'stands' if len(on_plate) == 1 else 'stand'} on it."
        todo = f"Replace {s} with Put({o}, Table). Set the {o} down on the table beside it."
    else:
        what = f"Everything {s} needs is in view; the arm probably missed."
        todo = f"Retry {s}."
    return f"Q1: What went wrong?\nA1: {what}\nQ2: What should the robot do instead?\nA2: {todo}"


__all__ = ["feedback_text", "look"]
