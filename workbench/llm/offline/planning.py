"""From a :class:`TaskAnalysis` to subgoals, following the ALFRED expert's skeletons.

The skeletons are ``DOMAIN.md`` §3: heat in the microwave (open, put, close, on, off, open,
take, close), cool in the fridge (open, put, close, open, take, close), clean in the sink basin
(put, faucet on, faucet off, take), slice with a knife (take the knife, slice, put the knife
down, take a slice), examine under a lamp (take, lamp on), stack (object into the container,
container onto the place; an object cut inside its container goes in whole and is sliced
there; a container moved before the object goes in goes first), pick two (the place routine
twice). Openable destinations are opened before and closed after the put, as the expert does;
so is a closed container the instruction says the object is taken out of.
"""

from __future__ import annotations

from workbench.core.types import Subgoal
from workbench.language import affordances as af
from workbench.language.interpret import TaskAnalysis
from workbench.language.mentions import Grounder

KNIFE_HABITS: tuple[str, ...] = ("feasible", "expert")
"""Where the knife is put down after slicing: ``feasible`` (the default everywhere) follows the
words and only where ALFRED's receptacle rules (and the workbench's simulator) accept a knife;
``expert`` (opt-in, for plan-accuracy studies) as the ALFRED expert's demonstrations most often
do, which includes the fridge before cooling and closed cupboards that the rules refuse."""

_EXPERT_RESTS = (
    af.words("CounterTop DiningTable SideTable CoffeeTable Desk SinkBasin GarbageCan Shelf Dresser")
    | af.OPENABLE
)


def knife_rest(a: TaskAnalysis, g: Grounder, habit: str = "feasible") -> str:
    """Where the knife goes after slicing.

    ``feasible``: where the instruction says ("put the knife in the bowl"), if that place takes a
    knife; otherwise where the target will end up, when that takes a knife (the expert's most
    common habit after the appliance it is about to open); otherwise on the counter.
    ``expert``: the instruction's place; else before cooling into the fridge; else where the
    target ends up; else on the counter (ALFRED train pool and valid data).
    """
    if habit not in KNIFE_HABITS:
        raise ValueError(f"unknown knife habit {habit!r} (known: {', '.join(KNIFE_HABITS)})")
    counter = g.best("CounterTop", "DiningTable", "SideTable", "Desk")
    if habit == "expert":
        if a.knife_place:
            return a.knife_place
        if a.task_type == "Cool":
            return g.best("Fridge")
        return a.parent_target if a.parent_target in _EXPERT_RESTS else counter
    knife = a.knife or g.best(*af.KNIVES)
    for place in (a.knife_place, a.parent_target):
        if place and place in af.ACCEPTS and af.accepts(place, knife):
            return place
    return counter


def put(obj: str, receptacle: str) -> list[Subgoal]:
    """Put, wrapped in Open/Close when the receptacle has a door or lid."""
    sg = Subgoal(action="Put", object=obj, receptacle=receptacle)
    if receptacle in af.OPENABLE:
        return [
            Subgoal(action="Open", object=receptacle),
            sg,
            Subgoal(action="Close", object=receptacle),
        ]
    return [sg]


def take(obj: str, source: str = "") -> list[Subgoal]:
    """Pickup, wrapped in Open/Close when the object is taken out of a closed container; a
    laptop is shut before it is carried (ALFRED closes one when it is picked up)."""
    sg = Subgoal(action="Pickup", object=obj)
    if obj == "Laptop":
        return [Subgoal(action="Close", object=obj), sg]
    if source in af.OPENABLE:
        return [Subgoal(action="Open", object=source), sg, Subgoal(action="Close", object=source)]
    return [sg]


def heat(obj: str, g: Grounder) -> list[Subgoal]:
    mw = g.best("Microwave")
    return [
        Subgoal(action="Open", object=mw),
        Subgoal(action="Put", object=obj, receptacle=mw),
        Subgoal(action="Close", object=mw),
        Subgoal(action="ToggleOn", object=mw),
        Subgoal(action="ToggleOff", object=mw),
        Subgoal(action="Open", object=mw),
        Subgoal(action="Pickup", object=obj),
        Subgoal(action="Close", object=mw),
    ]


def cool(obj: str, g: Grounder) -> list[Subgoal]:
    fr = g.best("Fridge")
    return [
        Subgoal(action="Open", object=fr),
        Subgoal(action="Put", object=obj, receptacle=fr),
        Subgoal(action="Close", object=fr),
        Subgoal(action="Open", object=fr),
        Subgoal(action="Pickup", object=obj),
        Subgoal(action="Close", object=fr),
    ]


def clean(obj: str, g: Grounder) -> list[Subgoal]:
    basin = g.best("SinkBasin", "Sink", "BathtubBasin")
    tap = g.best("Faucet")
    return [
        Subgoal(action="Put", object=obj, receptacle=basin),
        Subgoal(action="ToggleOn", object=tap),
        Subgoal(action="ToggleOff", object=tap),
        Subgoal(action="Pickup", object=obj),
    ]


def slice_first(a: TaskAnalysis, g: Grounder, habit: str = "feasible") -> list[Subgoal]:
    knife = a.knife or g.best(*af.KNIVES)
    return [
        Subgoal(action="Pickup", object=knife),
        Subgoal(action="Slice", object=a.object_target),
        *put(knife, knife_rest(a, g, habit)),
        Subgoal(action="Pickup", object=a.target),
    ]


def _admissible(action: str, actions: list[str] | tuple[str, ...] | None) -> bool:
    """Whether the prompt offers ``action`` (every action is, when it lists none)."""
    return actions is None or action in actions


def build_plan(
    a: TaskAnalysis,
    object_types: list[str] | tuple[str, ...],
    actions: list[str] | tuple[str, ...] | None = None,
    knife_habit: str = "feasible",
) -> list[Subgoal]:
    """The expert-style subgoal sequence for ``a``.

    Args:
        a: The task.
        object_types: The scene's vocabulary (appliances are grounded to it).
        actions: The scene's admissible actions, when known; a push is planned only where
            ``Push`` exists.
        knife_habit: One of :data:`KNIFE_HABITS`.
    """
    g = Grounder.of(tuple(object_types))
    if a.push and a.object_target and _admissible("Push", actions):
        return [Subgoal(action="Push", object=a.target, receptacle=a.parent_target or None)]
    if not a.object_target:
        if a.task_type == "Examine" and a.toggle_target:
            return [Subgoal(action="ToggleOn", object=a.toggle_target)]
        return []
    obj = a.target
    if a.task_type == "Stack" and a.mrecep_target and a.cut_in_container:
        m, whole = a.mrecep_target, a.object_target
        return [
            Subgoal(action="Pickup", object=m),
            *put(m, a.parent_target or g.best("CounterTop", "DiningTable")),
            Subgoal(action="Pickup", object=whole),
            Subgoal(action="Put", object=whole, receptacle=m),
            Subgoal(action="Pickup", object=a.knife or g.best(*af.KNIVES)),
            Subgoal(action="Slice", object=whole),
        ]
    if a.task_type == "Stack" and a.mrecep_target and a.container_first and not a.object_sliced:
        m = a.mrecep_target
        return [
            Subgoal(action="Pickup", object=m),
            *put(m, a.parent_target or g.best("CounterTop", "DiningTable")),
            *take(obj, a.source),
            Subgoal(action="Put", object=obj, receptacle=m),
        ]
    steps: list[Subgoal] = (
        slice_first(a, g, knife_habit) if a.object_sliced else take(obj, a.source)
    )
    if a.task_type == "Examine":
        action = "ToggleOff" if a.lamp_off else "ToggleOn"
        return [*steps, Subgoal(action=action, object=a.toggle_target or g.best(*af.LAMPS))]
    steps += change_state(a.task_type, obj, g)
    dest = a.parent_target or g.best("CounterTop", "DiningTable", "Desk", "Shelf")
    if a.task_type == "Stack" and a.mrecep_target:
        m = a.mrecep_target
        return [
            *steps,
            Subgoal(action="Put", object=obj, receptacle=m),
            Subgoal(action="Pickup", object=m),
            *put(m, dest),
        ]
    steps += put(obj, dest)
    if a.task_type == "Pick Two":
        steps += [*take(obj, a.source), *put(obj, dest)]
    for other in a.also:
        steps += [*take(other), *change_state(a.task_type, other, g), *put(other, dest)]
    return steps


def change_state(task_type: str, obj: str, g: Grounder) -> list[Subgoal]:
    """The appliance routine a Heat, Cool or Clean task applies to the held ``obj``."""
    routine = {"Heat": heat, "Cool": cool, "Clean": clean}.get(task_type)
    return routine(obj, g) if routine else []
