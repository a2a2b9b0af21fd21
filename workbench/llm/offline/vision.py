"""The multimodal calls: validity ("is the target visible, is the action feasible?") and VSR
feedback ("what went wrong, what should change?"), answered from a frame's detections.

Only what is visible counts: the detections attached to the request's images (type, instance and
visible attributes such as ``open``, ``on``, ``sliced``, ``held``) and what the robot believes
it holds. A held object shows up as a detection with ``held=True``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from workbench.core.types import Detection, Subgoal
from workbench.language import affordances as af
from workbench.llm.offline.canonical import parse_call

CONTAINERS: tuple[str, ...] = ("Fridge", "Cabinet", "Drawer", "Microwave", "Safe", "Box")
"""Closed things an object can hide in."""

_FOOD = af.words(
    "Apple Tomato Lettuce Potato Bread Egg WineBottle AppleSliced TomatoSliced LettuceSliced PotatoSliced BreadSliced"
)
_SMALL_TOOLS = af.words(
    "Fork Spoon Knife ButterKnife Ladle Spatula KeyChain CreditCard Pen Pencil CD Watch CellPhone"
)


@dataclass
class Seen:
    """What one look tells about a failed subgoal."""

    subgoal: Subgoal | None
    target: str
    """What has to be visible: the object, or the receptacle for ``Put``."""
    visible: bool
    feasible: bool
    reason: str
    problem: str = ""
    """A short code for the feedback: ``not_visible``, ``hidden``, ``closed``, ``dropped``,
    ``wrong_held``, ``does_not_fit``, ``hands_full``, ``no_knife``, ``lamp``, ``not_pickupable``, ``already_open``,
    ``already_closed``, ``already_on``, ``already_off``, ``door_open``, ``already_held``,
    ``already_sliced``, ``unreadable`` or empty when nothing is wrong."""
    held: list[str] = field(default_factory=list)
    container: str = ""
    surface: str = ""
    occupant: str = ""
    """Valid but failing Put: a loose object seen inside the receptacle (it may be full)."""
    maybe_in: str = ""
    """Valid but failing step: a closed container in view where another instance may be."""

    @property
    def valid(self) -> bool:
        return self.visible and self.feasible

    @classmethod
    def unreadable(cls, subgoal_text: str) -> Seen:
        """The failed step is not a canonical call."""
        return cls(
            None,
            subgoal_text,
            False,
            False,
            f"I cannot read the step {subgoal_text!r}.",
            "unreadable",
        )

    @classmethod
    def missing(cls, sg: Subgoal, target: str, reason: str, problem: str, **kw: Any) -> Seen:
        """The target is not in view."""
        return cls(sg, target, False, False, reason, problem, **kw)

    @classmethod
    def blocked(cls, sg: Subgoal, target: str, reason: str, problem: str, **kw: Any) -> Seen:
        """The target is in view, but what the frame shows keeps the step from working."""
        return cls(sg, target, True, False, reason, problem, **kw)

    @classmethod
    def fine(cls, sg: Subgoal, target: str, reason: str, **kw: Any) -> Seen:
        """The target is in view and nothing in view prevents the step."""
        return cls(sg, target, True, True, reason, **kw)


NOTHING = ("", "nothing", "none", "(nothing)", "empty", "(none)")
"""What the robot says it holds when it holds nothing."""


def by_type(dets: list[Detection]) -> dict[str, list[Detection]]:
    out: dict[str, list[Detection]] = {}
    for d in dets:
        out.setdefault(d.type, []).append(d)
    return out


def attribute(dets: list[Detection], name: str) -> bool | None:
    """Whether any of ``dets`` shows attribute ``name`` (``None``: none of them says)."""
    vals = [d.attributes[name] for d in dets if name in d.attributes]
    if not vals:
        return None
    return any(vals)


def article(word: str) -> str:
    return f"an {word}" if word[:1].lower() in "aeiou" else f"a {word}"


def read_hand(held_text: str, dets: list[Detection]) -> tuple[list[str], list[str], str]:
    """What the hand holds: ``(holding, held_seen, believed)``.

    ``held_seen`` are the types the frame shows held, ``believed`` what the robot believes it
    holds (``""`` for nothing). The camera carries the held object in view, so a frame showing
    the scene but nothing in hand means the hand is empty, whatever the robot believes (a grasp
    can slip unnoticed): ``holding`` is ``held_seen``, unless the frame shows nothing
    recognisable at all, when the belief stands in.
    """
    held_seen = sorted({d.type for d in dets if d.attributes.get("held")})
    believed = (held_text or "").strip()
    if believed.lower() in NOTHING:
        believed = ""
    holding = held_seen if (held_seen or dets) else ([believed] if believed else [])
    return holding, held_seen, believed


def look(subgoal_text: str, held_text: str, dets: list[Detection]) -> Seen:
    """Judge a failed subgoal against what is visible, with hints for when a step that looks
    possible keeps failing (something in the way, another instance out of sight)."""
    res = _judge(subgoal_text, held_text, dets)
    if res.valid and res.subgoal is not None:
        seen = by_type(dets)
        sg = res.subgoal
        if sg.action == "Put":
            res.occupant = _loose_inside(res.target, seen, exclude={sg.object})
            if res.occupant:
                # the object and the occupant are both set down while the place is cleared
                both = set_down_place(seen, sg.object, avoid=res.target, also=res.occupant)
                res.surface = both or res.surface
        elif sg.object in af.PICKUPABLE:
            res.maybe_in = _closed_container(sg.object, seen)
    return res


def _judge(subgoal_text: str, held_text: str, dets: list[Detection]) -> Seen:
    """Judge a failed subgoal against what is visible.

    What the hand holds comes from the frame: the held object is carried in view. Only an empty
    frame (nothing recognisable at all) falls back on the robot's belief.
    """
    sg = parse_call(subgoal_text or "")
    if sg is None:
        return Seen.unreadable(subgoal_text)
    seen = by_type(dets)
    holding, held_seen, believed = read_hand(held_text, dets)
    o, r, act = sg.object, sg.receptacle, sg.action
    # somewhere to set things down: never the receptacle the step was putting into, and only a
    # place that takes what would be set down there (the held thing, or the step's object)
    down = holding[0] if holding and act != "Put" else o
    surface = set_down_place(seen, down, avoid=r)
    base = {"held": holding, "surface": surface}
    if act == "Put":
        return _look_put(sg, o, r or o, seen, held_seen, believed, base)
    if o not in seen and not (act == "Pickup" and o in holding):
        return _not_in_view(sg, o, seen, base, f"I cannot see {article(o)} anywhere in this view.")
    dets_o = seen.get(o, [])
    if act == "Pickup":
        if o in af.LAMPS:
            return Seen.blocked(
                sg,
                o,
                f"The {o} is a lamp fixed in place; it is switched on, not picked up.",
                "lamp",
                **base,
            )
        if o in af.NOT_PICKUPABLE or (o not in af.PICKUPABLE and o in af.PLACE_TYPES):
            return Seen.blocked(
                sg,
                o,
                f"The {o} is furniture or an appliance and cannot be picked up.",
                "not_pickupable",
                **base,
            )
        if o in holding:
            return Seen.blocked(
                sg, o, f"The robot is already holding the {o}.", "already_held", **base
            )
        if holding:
            return Seen.blocked(
                sg,
                o,
                f"The robot's hand is full: it is holding {article(holding[0])}.",
                "hands_full",
                **base,
            )
        return Seen.fine(sg, o, f"The {o} is visible and the hand is free.", **base)
    if act == "Slice":
        if attribute(dets_o, "sliced") is True:
            return Seen.blocked(sg, o, f"The {o} is already sliced.", "already_sliced", **base)
        if not any(h in af.KNIVES for h in holding):
            what = f"it holds {article(holding[0])}" if holding else "its hand is empty"
            return Seen.blocked(
                sg,
                o,
                f"The {o} is visible, but no knife is in the robot's hand ({what}).",
                "no_knife",
                **base,
            )
        return Seen.fine(sg, o, f"The {o} is visible and a knife is in hand.", **base)
    state = {
        "Open": ("open", True, "already_open", "open", "closed"),
        "Close": ("open", False, "already_closed", "closed", "open"),
        "ToggleOn": ("on", True, "already_on", "on", "off"),
        "ToggleOff": ("on", False, "already_off", "off", "on"),
    }.get(act)
    if state:
        attr, done_value, problem, done_word, todo_word = state
        if attribute(dets_o, attr) is done_value:
            return Seen.blocked(sg, o, f"The {o} is already {done_word}.", problem, **base)
        if act == "ToggleOn" and o == "Microwave" and attribute(dets_o, "open") is True:
            return Seen.blocked(
                sg,
                o,
                "The Microwave door is open; it only runs with the door closed.",
                "door_open",
                **base,
            )
        return Seen.fine(sg, o, f"The {o} is visible and {todo_word}.", **base)
    return Seen.fine(sg, o, f"The {o} is visible and nothing in view prevents {act}.", **base)


def set_down_place(
    seen: dict[str, list[Detection]], obj: str, avoid: str | None = None, also: str = ""
) -> str:
    """A surface in view where ``obj`` (and ``also``, when given) can be set down: one that
    accepts it, never ``avoid``; ``""`` when none in view does."""
    for s in af.SURFACES:
        if s in seen and s != avoid and af.accepts(s, obj) and (not also or af.accepts(s, also)):
            return s
    return ""


def _any_surface_for(obj: str, also: str = "") -> str:
    """With no fit surface in view: the domain's first surface that takes ``obj`` (and
    ``also``)."""
    for s in af.SURFACES:
        if af.accepts(s, obj) and (not also or af.accepts(s, also)):
            return s
    return "CounterTop"


def _not_in_view(
    sg: Subgoal, target: str, seen: dict[str, list[Detection]], base: dict, reason: str
) -> Seen:
    """``target`` is not in view: perhaps hidden in a closed container in view (``hidden``),
    else simply not here (``not_visible``, with ``reason``)."""
    hidden_in = _closed_container(target, seen) if target in af.PICKUPABLE else ""
    if hidden_in:
        return Seen.missing(
            sg,
            target,
            f"No {target} is visible, but a closed {hidden_in} is in view; the {target} may be inside it.",
            "hidden",
            container=hidden_in,
            **base,
        )
    return Seen.missing(sg, target, reason, "not_visible", **base)


def _look_put(
    sg: Subgoal,
    o: str,
    target: str,
    seen: dict[str, list[Detection]],
    held: list[str],
    believed: str,
    base: dict,
) -> Seen:
    """Put: the receptacle must be in view, open and fit for the object, and the object held
    (a held object shows in the frame with ``held=True``)."""
    if target not in seen:
        return _not_in_view(sg, target, seen, base, f"I cannot see {article(target)} in this view.")
    if target in af.OPENABLE and attribute(seen[target], "open") is False:
        return Seen.blocked(
            sg, target, f"The {target} is closed, so nothing can be put into it.", "closed", **base
        )
    if not af.accepts(target, o) or target in af.NOT_PICKUPABLE - af.RECEPTACLES:
        alt = next((s for s in af.SURFACES if s in seen and af.accepts(s, o)), "") or next(
            (
                t
                for t in seen
                if t in af.RECEPTACLES and t != target and af.accepts(t, o) and t not in af.OPENABLE
            ),
            "",
        )
        return Seen.blocked(
            sg,
            target,
            f"The {target} does not take {article(o)}.",
            "does_not_fit",
            container=alt,
            **base,
        )
    occupant = _occupant(target, o, seen)
    if occupant:
        return Seen.blocked(
            sg,
            target,
            f"The {target} already holds {article(occupant)}, and it takes only one.",
            "occupied",
            container=occupant,
            **base,
        )
    if not held:
        lost = f", although the robot believes it holds the {believed}" if believed else ""
        return Seen.blocked(
            sg,
            target,
            f"Nothing is visible in the robot's hand{lost}; the {o} is not held.",
            "dropped",
            **{**base, "held": []},
        )
    if o not in held:
        return Seen.blocked(
            sg,
            target,
            f"The robot is holding {article(held[0])}, not the {o}.",
            "wrong_held",
            **{**base, "held": held},
        )
    return Seen.fine(
        sg, target, f"The {o} is in hand and the {target} is visible and open to it.", **base
    )


_ONE_SLOT = af.words("CoffeeMachine Toaster ToiletPaperHanger HandTowelHolder TowelHolder")
"""Receptacles with room for one thing."""


def _occupant(receptacle: str, obj: str, seen: dict[str, list[Detection]]) -> str:
    """A loose object of a kind the one-slot ``receptacle`` takes, seen inside its box."""
    if receptacle not in _ONE_SLOT:
        return ""
    for r in seen.get(receptacle, []):
        x0, y0, x1, y1 = r.bbox
        for t, dets in seen.items():
            if not af.accepts(receptacle, t):
                continue
            for d in dets:
                cx, cy = (d.bbox[0] + d.bbox[2]) / 2, (d.bbox[1] + d.bbox[3]) / 2
                if not d.attributes.get("held") and x0 <= cx <= x1 and y0 <= cy <= y1:
                    return t
    return ""


def _centre_in(d: Detection, box: tuple) -> bool:
    cx, cy = (d.bbox[0] + d.bbox[2]) / 2, (d.bbox[1] + d.bbox[3]) / 2
    return box[0] <= cx <= box[2] and box[1] <= cy <= box[3]


def _loose_inside(receptacle: str, seen: dict[str, list[Detection]], exclude: set[str]) -> str:
    """The largest loose object whose centre lies in the receptacle's box; not one held, nor
    one lying in a container the robot holds (a remote in the box it carries goes where the
    box goes)."""
    in_hand = [
        d.bbox
        for t, dets in seen.items()
        if t in af.MOVABLE_RECEPTACLES
        for d in dets
        if d.attributes.get("held")
    ]
    best: tuple[int, str] | None = None
    for r in seen.get(receptacle, []):
        for t, dets in seen.items():
            if t == receptacle or t in exclude or t not in af.PICKUPABLE:
                continue
            for d in dets:
                if (
                    not d.attributes.get("held")
                    and not any(_centre_in(d, box) for box in in_hand)
                    and _centre_in(d, r.bbox)
                    and (best is None or d.pixels > best[0])
                ):
                    best = (d.pixels, t)
    return best[1] if best else ""


def container_order(obj: str) -> tuple[str, ...]:
    """Where an object is most likely hidden: food in the fridge, cutlery in a drawer, the rest
    in a cabinet."""
    if obj in _FOOD:
        return ("Fridge", "Microwave", "Cabinet", "Drawer", "Box", "Safe")
    if obj in _SMALL_TOOLS:
        return ("Drawer", "Cabinet", "Safe", "Box", "Fridge", "Microwave")
    return ("Cabinet", "Drawer", "Safe", "Box", "Fridge", "Microwave")


def _closed_container(obj: str, seen: dict[str, list[Detection]]) -> str:
    """The closed container in view most likely to hold ``obj`` ("" when none is in view)."""
    closed = [c for c in CONTAINERS if c in seen and attribute(seen[c], "open") is False]
    return next((c for c in container_order(obj) if c in closed), "")


def validity_text(seen: Seen) -> str:
    """The exact four-line validity answer."""
    return (
        f"Target visible: {'yes' if seen.visible else 'no'}\n"
        f"Action feasible: {'yes' if seen.feasible else 'no'}\n"
        f"Verdict: {'valid' if seen.valid else 'invalid'}\n"
        f"Reason: {seen.reason}"
    )


def feedback_text(
    seen: Seen, knives_visible: list[str], meant_there: frozenset[str] = frozenset()
) -> str:
    """VSR feedback as numbered Q/A, the second answer made of canonical edits.

    ``meant_there``: the types the instruction wants in the failed Put's receptacle; an
    occupant among them is not cleared out (the receptacle is full), the object is set down."""
    sg = seen.subgoal
    if sg is None:
        return (
            "Q1: What went wrong?\nA1: The failed step could not be read.\n"
            "Q2: What should the robot do instead?\nA2: Keep the plan and re-plan from the instruction."
        )
    s = str(sg)
    o = sg.object
    p = seen.problem
    set_down = seen.surface or _any_surface_for(o)
    if p == "hidden" and sg.action == "Put":
        c, r = seen.container, seen.target
        what = f"The {r} is not visible. A closed {c} is in view, so the {r} is probably inside it."
        todo = f"Insert Open({c}) before {s}. Insert Close({c}) after Pickup({r}). Open the {c}, put the {o} {'in' if r in af.MOVABLE_RECEPTACLES else 'on'} the {r} there, and close the {c} once the {r} is taken out."
    elif p == "hidden":
        c = seen.container
        what = f"The {o} is not visible. A closed {c} is in view, so the {o} is probably inside it."
        verb = {"Pickup": "pick up", "ToggleOn": "switch on", "ToggleOff": "switch off"}.get(
            sg.action, sg.action.lower()
        )
        todo = f"Insert Open({c}) before {s}. Insert Close({c}) after {s}. Open the {c} first, then {verb} the {o}, then close the {c} again."
    elif p == "closed":
        what = f"The {seen.target} is closed, so the {o} cannot go in."
        todo = f"Insert Open({seen.target}) before {s}."
    elif p == "does_not_fit":
        place = seen.container or "CounterTop"
        what = f"The {seen.target} cannot hold {article(o)}; it needs another place."
        todo = f"Replace {s} with Put({o}, {place})."
    elif p == "occupied":
        what = f"The {seen.target} is taken: {article(seen.container)} is already in it, and there is room for one."
        aside = seen.surface or _any_surface_for(o, seen.container)
        todo = (
            f"Insert Put({o}, {aside}), Pickup({seen.container}), Put({seen.container}, {aside}), Pickup({o}) before {s}. "
            f"Set the {o} down, take the {seen.container} out of the {seen.target} and set it aside, then pick the {o} up again."
        )
    elif p == "dropped":
        what = f"The robot is not holding the {o}; it must have slipped out of its hand."
        todo = f"Insert Pickup({o}) before {s}."
    elif p == "wrong_held":
        h = seen.held[0]
        what = f"The robot is holding the {h}, not the {o}."
        todo = f"Insert Put({h}, {set_down}) before {s}. Insert Pickup({o}) before {s}."
    elif p == "hands_full":
        h = seen.held[0]
        what = f"The robot's hand is already full with the {h}, and it can hold only one thing."
        todo = f"Insert Put({h}, {set_down}) before {s}."
    elif p == "no_knife":
        knife = knives_visible[0] if knives_visible else "Knife"
        what = f"Slicing needs a knife in hand, and the robot holds {'the ' + seen.held[0] if seen.held else 'nothing'}."
        free = f"Insert Put({seen.held[0]}, {set_down}) before {s}. " if seen.held else ""
        todo = f"{free}Insert Pickup({knife}) before {s}."
    elif p == "lamp":
        what = f"The {o} cannot be picked up; a lamp is used by switching it on."
        todo = f"Replace {s} with ToggleOn({o})."
    elif p == "not_pickupable":
        what = f"The {o} is fixed furniture or an appliance; it cannot be carried."
        todo = f"Skip {s}."
    elif p in (
        "already_open",
        "already_closed",
        "already_on",
        "already_off",
        "already_held",
        "already_sliced",
    ):
        state = p.removeprefix("already_").replace("held", "held by the robot")
        what = f"The {o} is already {state}, so {s} has nothing to do."
        todo = f"Skip {s}."
    elif p == "door_open":
        what = "The Microwave door is open, and a microwave only runs with its door shut."
        todo = f"Insert Close({o}) before {s}."
    elif p == "not_visible":
        what = f"No {seen.target} is visible from here, and nothing in view hides one."
        todo = f"Retry {s}. Another {seen.target} may be elsewhere in the room."
    elif seen.occupant and seen.occupant in meant_there:
        x = seen.occupant
        what = f"The {seen.target} is full: the {x} that the instruction puts there leaves no room for the {o}."
        todo = f"Replace {s} with Put({o}, {set_down}). The {o} cannot join the {x}, so it is set down nearby."
    elif seen.occupant:
        x = seen.occupant
        what = f"The {seen.target} looks ready, but the {x} in it may leave no room for the {o}."
        todo = f"Insert Put({o}, {set_down}), Pickup({x}), Put({x}, {set_down}), Pickup({o}) before {s}. Clear the {x} out of the {seen.target} first."
    elif seen.maybe_in:
        c = seen.maybe_in
        what = f"The {o} in view could not be used; another {o} may be inside the closed {c}."
        todo = f"Insert Open({c}) before {s}. Insert Close({c}) after {s}."
    else:
        what = f"Everything {s} needs is in view; the controller probably slipped."
        todo = f"Retry {s}."
    return f"Q1: What went wrong?\nA1: {what}\nQ2: What should the robot do instead?\nA2: {todo}"
