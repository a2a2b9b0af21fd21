"""The world's logical state: what pybullet poses alone do not say.

Who holds what, which receptacle each object is in, door and switch states, hot/cold/dirty,
which instances are in play (sliced pieces before slicing, sliced-away wholes and removed objects
are parked out of sight), what was touched this episode, and the episode clock. A snapshot is a
deep copy of this plus a pybullet ``saveState``.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field


@dataclass
class ObjState:
    """A pickupable instance (whole object or sliced piece)."""

    id: str
    type: str
    active: bool = False
    """In play; ``False`` while parked (unsliced piece, sliced-away whole, removed object)."""
    parent: str | None = None
    """Instance id of the receptacle it is in/on; ``None`` when held or on the floor."""
    region: str | None = None
    """Name of the parent's placement region."""
    held: bool = False
    dirty: bool = False
    hot: bool = False
    cold: bool = False
    sliced: bool = False
    """For a sliceable whole: it has been cut (and is parked, replaced by its pieces)."""
    removed: bool = False
    """Taken out of the scene by the ``object_removed`` failure."""
    open: bool = True
    """For an openable object (a laptop's lid, a box's flaps): whether it is open."""


@dataclass
class FurnState:
    """A furniture instance's switchable state."""

    open: bool = False
    on: bool = False


@dataclass
class ArmedFailure:
    kind: str
    at_step: int | None


@dataclass
class WorldState:
    """Everything :meth:`KitchenWorld.snapshot` must carry besides pybullet's own state."""

    seed: int = 0
    objects: dict[str, ObjState] = field(default_factory=dict)
    furniture: dict[str, FurnState] = field(default_factory=dict)
    held: str | None = None
    agent: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """Agent ``(x, y, yaw)``."""
    gaze: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """World point the head camera looks at."""
    target: str | None = None
    step: int = 0
    clock: float = 0.0
    """Episode clock (s): nominal walking time plus simulated door/settle time."""
    touched: set[str] = field(default_factory=set)
    heated: set[str] = field(default_factory=set)
    cooled: set[str] = field(default_factory=set)
    cleaned: set[str] = field(default_factory=set)
    armed: list[ArmedFailure] = field(default_factory=list)
    last_put: tuple[str, str] | None = None
    """``(object type, receptacle id)`` of the latest Put, until another action intervenes
    (opening or closing another container does not): the next Pickup of that type prefers a
    different instance (Pick Two)."""
    just_opened: str | None = None
    """The container the latest action opened, until another action: a Pickup right after an
    Open takes an object from inside it ("open the fridge, take the apple")."""
    path_length: int = 0
    """The episode's ALFRED low-level actions so far (moves, turns, looks, interactions)."""
    horizon: int = 30
    """The camera's tilt below level in ALFRED's 15° steps (for counting looks)."""
    walked: list[tuple[float, float]] = field(default_factory=list)
    """Where the agent has walked this episode (world ``(x, y)`` points, for the browser)."""
    put_into: dict[str, str] = field(default_factory=dict)
    """Object type -> the receptacle instance an object of that type was last put into."""
    unseen: set[str] = field(default_factory=set)
    """Objects the agent walked to and could not see (hidden behind or under something): the
    next Pickup or Slice of their type tries another one first."""
    hidden: set[str] = field(default_factory=set)
    """Those of ``unseen`` that nothing closed shut in when the agent came to them (behind or
    under something from every place it could stand): a Pickup or Slice of their type takes
    one shut in a closed container before them."""
    unreached: set[str] = field(default_factory=set)
    """Objects and receptacles the agent walked to and could not reach from where it stood:
    the next Pickup or Put of their type takes another one first, if there is one."""
    crowded: str | None = None
    """The receptacle the latest Put found no room on, until something is taken off it or put
    on it: a Pickup takes an object lying there first (clearing room on it)."""
    missed: str | None = None
    """The object the last step walked to and could not see, if it did: an Open right after
    opens what the robot is looking into."""

    def copy(self) -> WorldState:
        return copy.deepcopy(self)

    def children(self, parent: str) -> list[str]:
        """Active objects directly in/on ``parent``, in id order."""
        return sorted(o.id for o in self.objects.values() if o.active and o.parent == parent)

    def descendants(self, parent: str) -> list[str]:
        out: list[str] = []
        stack = self.children(parent)
        while stack:
            c = stack.pop(0)
            out.append(c)
            stack.extend(self.children(c))
        return out

    def chain(self, obj: str) -> list[str]:
        """The receptacles above an object, innermost first."""
        out = []
        cur = self.objects[obj].parent if obj in self.objects else None
        while cur is not None and cur not in out:
            out.append(cur)
            cur = self.objects[cur].parent if cur in self.objects else None
        return out
