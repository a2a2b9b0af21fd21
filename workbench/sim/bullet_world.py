"""What the kitchen and the tabletop worlds share behind the core ``World`` protocol.

Both build one scene in a private pybullet client and keep the logical state on their
controller; :class:`BulletWorld` holds the parts that do not depend on the scene: the frame size
check, the state accessors, armed failures (an armed kind that applies acts through its
controller hooks, seeded by the world's seed, the step and the kind, and is disarmed once it
injected), exact snapshots (a pybullet ``saveState`` plus a copy of the logical state, removed
from the client when the snapshot is dropped) and closing.
"""

from __future__ import annotations

import contextlib
import weakref
from dataclasses import dataclass
from typing import Any

import numpy as np

from workbench.core.errors import ConfigError
from workbench.core.types import InjectedFailure, Outcome, Subgoal
from workbench.core.world import MotionCallback
from workbench.sim.failures import FAILURES, FailureKind, rng_for
from workbench.sim.seg_camera import SegCamera
from workbench.sim.state import ArmedFailure


@dataclass
class Snapshot:
    """An exact world state; only valid for the world that made it."""

    world_id: int
    state_id: int
    state: Any
    """A copy of the world's logical state."""


def _remove_state(client_ref: weakref.ref, state_id: int) -> None:
    client = client_ref()
    if client is None:
        return
    with contextlib.suppress(Exception):
        client.removeState(state_id)


class BulletWorld:
    """The scene-independent half of a world; a subclass builds ``scene`` and ``controller``.

    A subclass names its scene kind (:attr:`kind`: the failure kinds it implements are those
    registered for that kind) and says what besides pybullet's state a restore re-applies
    (:meth:`_restore`); it describes itself for viewers (:class:`~workbench.sim.viewer.Viewable`).
    """

    kind: str = ""
    """The scene kind's name (``household``, ``tabletop``)."""

    scene: Any
    """The built scene: its ``client`` is the world's pybullet client."""
    controller: Any
    """Executes subgoals and owns the logical ``state``."""

    def __init__(self, spec: Any, width: int, height: int) -> None:
        if width < 16 or height < 16:
            raise ConfigError(f"frame size {width}x{height} is too small (at least 16x16)")
        self.scene_id = spec.id
        self.spec = spec
        self._width = width
        self._height = height
        self._closed = False
        self._link_meshes: dict[tuple[str, str], list] = {}

    # ------------------------------------------------------------------ protocol

    @property
    def state(self) -> Any:
        return self.controller.state

    @property
    def seed(self) -> int:
        return self.state.seed

    @property
    def width(self) -> int:
        return self._width

    @property
    def height(self) -> int:
        return self._height

    def segmentation(self, camera: str | None = None) -> tuple[SegCamera, np.ndarray]:
        """The named (else the planner's) camera and its segmentation buffer now: what the
        frame's detections are derived from, for checks that they come from visible pixels."""
        raise NotImplementedError

    def robots(self) -> list:
        """The robots drawn from a URDF (none unless the kind has one)."""
        return []

    def camera_names(self) -> tuple[str, ...]:
        """The cameras :meth:`observe` can render (the first is the planner's)."""
        return ("ego",)

    def execute(self, subgoal: Subgoal, on_motion: MotionCallback | None = None) -> Outcome:
        """Run one subgoal: with the first armed failure kind due now that applies to it acting
        in it, if any (disarmed once it injected), else plainly."""
        st = self.state
        step = st.step
        outcome: Outcome | None = None
        for armed in list(st.armed):
            if armed.at_step is not None and step < armed.at_step:
                continue
            kind = self._failure_kind(armed.kind)
            if not kind.applies(self, subgoal):
                continue
            outcome, injected = self._inject(kind, armed.kind, subgoal, on_motion, step)
            if injected is not None:
                self._disarm(armed)
                outcome = outcome.model_copy(update={"injected": injected})
            break
        if outcome is None:
            outcome = self.controller.execute(subgoal, on_motion)
        self.state.step = step + 1
        return outcome

    def _inject(
        self,
        kind: FailureKind,
        name: str,
        subgoal: Subgoal,
        on_motion: MotionCallback | None,
        step: int,
    ) -> tuple[Outcome, InjectedFailure | None]:
        """Execute the subgoal with failure kind ``name`` acting through its hooks; what it
        injected (``None`` if it did not fire after all)."""
        hooks = kind.hooks(self, rng_for(self, name, step))
        outcome = self.controller.execute(subgoal, on_motion, hooks)
        if hooks.detail is None:
            return outcome, None
        return outcome, InjectedFailure(kind=name, step=step, detail=hooks.detail)

    def _disarm(self, armed: ArmedFailure) -> None:
        for k, a in enumerate(self.state.armed):
            if a.kind == armed.kind and a.at_step == armed.at_step:
                del self.state.armed[k]
                return

    def _supports_failure(self, kind: str) -> bool:
        """Whether this world implements the failure kind ``kind`` (unknown kinds raise)."""
        FAILURES.check(kind)
        impls = FAILURES.of(self.kind)
        return kind in impls and impls.get(kind).available(self)

    def _failure_kind(self, name: str) -> FailureKind:
        """The failure kind ``name`` as this world's scene kind implements it."""
        return FAILURES.of(self.kind).get(name)

    def arm_failure(self, kind: str, at_step: int | None = None) -> None:
        """Arm a registered failure kind that this scene implements."""
        if not self._supports_failure(kind):
            raise ConfigError(f"failure kind {kind!r} does not apply to scene {self.scene_id!r}")
        if at_step is not None and at_step < 0:
            raise ConfigError(f"at_step must be >= 0, got {at_step}")
        self.state.armed.append(ArmedFailure(kind, at_step))

    def armed_failures(self) -> list[tuple[str, int | None]]:
        return [(a.kind, a.at_step) for a in self.state.armed]

    def failure_kinds(self) -> list[str]:
        """The registered failure kinds this scene supports."""
        return [k for k in FAILURES.of(self.kind).keys() if self._supports_failure(k)]

    def snapshot(self) -> Snapshot:
        state_id = self.scene.client.saveState()
        snap = Snapshot(id(self), state_id, self.state.copy())
        weakref.finalize(snap, _remove_state, weakref.ref(self.scene.client), state_id)
        return snap

    def restore(self, snap: Any) -> None:
        if not isinstance(snap, Snapshot) or snap.world_id != id(self):
            raise ConfigError("this snapshot was not made by this world")
        self._restore(snap)

    def _restore(self, snap: Snapshot) -> None:
        """Restore pybullet's state and the logical state of ``snap`` (made by this world)."""
        raise NotImplementedError

    def path_length(self) -> int | None:
        """The episode's length in ALFRED's low-level actions, where the kind counts them."""
        return None

    def close(self) -> None:
        if not self._closed:
            self._closed = True
            self.scene.close()


__all__ = ["BulletWorld", "Snapshot"]
