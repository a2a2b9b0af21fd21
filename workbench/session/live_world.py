"""The world and the chat model of a live session, as its runner thread holds them.

:class:`WorldHost` builds a scene (the world once per scene, reset by seed) or the room of an
ALFRED record (reset by the record's seed), shows it (the 3D
parts, the camera frame and the wrist view as a :class:`WorldShown`), and builds, paces and
replaces the chat model. It is used only from the runner thread (:mod:`.live_driver`), apart
from :meth:`WorldHost.apply_chunk_delay`, which only sets a number on the model.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from typing import Any

from workbench.core.errors import WorkbenchError
from workbench.core.tasks import Task
from workbench.session.alfred_records import record_world
from workbench.session.live_commands import Controls
from workbench.session.live_fanout import Fanout
from workbench.session.live_items import (
    LiveConfig,
    SceneLoaded,
    Status,
    WorldShown,
    current_parts,
    scene_geometry,
    wrist_frame,
)
from workbench.session.runner import ModelConfig, build_model

logger = logging.getLogger(__name__)

WorldFactory = Callable[[str, LiveConfig], Any]
Notify = Callable[[str, str], None]
"""``notify(message, level)``: a notice where the person sees it (the open episode's log)."""


def default_world_factory(scene: str, config: LiveConfig) -> Any:
    """``workbench.sim.load_world`` at the session's frame size and seed."""
    from workbench.sim import load_world

    return load_world(scene, width=config.width, height=config.height, seed=config.seed)


class WorldHost:
    """The current world and chat model, and what the browser last saw of the world.

    Args:
        config: The session's configuration (seed, frame size, first scene and model).
        world_factory: Builds a world for a scene id.
        controls: Read for the speed, which paces the model's streamed chunks.
        fanout: Where the scene, the world's views and the loading status go.
        notify: How a scene or backend that cannot be used is reported.
    """

    def __init__(
        self,
        config: LiveConfig,
        world_factory: WorldFactory,
        controls: Controls,
        fanout: Fanout,
        notify: Notify,
    ) -> None:
        self.config = config
        self._world_factory = world_factory
        self._controls = controls
        self._fanout = fanout
        self._notify = notify
        self.world: Any = None
        self.model: Any = None
        self.scene = config.scene
        self.task: Task | None = None
        """The ALFRED record's task whose room the world is, if one was picked."""
        self.model_config = config.model
        self.failures: tuple[str, ...] = ()
        """The failure kinds of the current scene (set when its world is built)."""
        self.geometry: Any = None
        """The current world's geometry (set when the scene is loaded)."""
        self.last_world: WorldShown | None = None

    @property
    def seed(self) -> int:
        """The seed the world is reset with: the record's when a record's room is loaded."""
        return self.task.seed if self.task is not None else self.config.seed

    def load_scene(self, scene: str) -> bool:
        """Build ``scene``, reset it by seed and show it; on failure the old world stays."""
        return self._load(scene, None, lambda: self._world_factory(scene, self.config))

    def load_record(self, task: Task) -> bool:
        """Build the room of an ALFRED record's task, reset it with the task's seed, show it."""
        cfg = self.config
        return self._load(
            task.scene, task, lambda: record_world(task, width=cfg.width, height=cfg.height)
        )

    def _load(self, scene: str, task: Task | None, build: Callable[[], Any]) -> bool:
        what = f"record {task.id}" if task is not None else f"scene {scene}"
        self._fanout.set_status(Status.IDLE, f"loading {what}")
        old = self.world
        try:
            world = build()
        except WorkbenchError as e:
            self._notify(f"cannot load {what}: {e}", "error")
            self._fanout.set_status(
                Status.IDLE, "no scene loaded" if old is None else f"still on {self.scene}"
            )
            return False
        if old is not None:
            old.close()
        self.world = world
        self.scene = scene
        self.task = task
        world.reset(self.seed)
        self.geometry = scene_geometry(world)
        self.failures = tuple(world.failure_kinds())
        record = task.id if task is not None else None
        self._fanout.publish(SceneLoaded(scene, self.geometry, self.failures, record))
        self.show(reset=True)
        done = f"the record's room loaded ({scene})" if task is not None else f"{what} loaded"
        self._fanout.set_status(Status.IDLE, done)
        return True

    def show(self, reset: bool = True, frame: bool = True) -> None:
        """Publish the world as it is now (without a camera frame when ``frame`` is false)."""
        world = self.world
        if world is None:
            return
        try:
            parts = current_parts(world)
        except Exception:  # noqa: BLE001 - the 3D view is nice to have, not essential
            logger.exception("reading the world's meshes failed")
            parts = None
        rgb, detections = None, []
        if frame:
            try:
                obs = world.observe()
                rgb, detections = obs.rgb, list(obs.detections)
            except Exception:  # noqa: BLE001
                logger.exception("observe failed")
        try:
            wrist = wrist_frame(world)
        except Exception:  # noqa: BLE001 - the wrist view is nice to have, not essential
            logger.exception("the wrist camera failed")
            wrist = None
        shown = WorldShown(parts, rgb, detections, reset=reset, wrist=wrist)
        if frame:
            self.last_world = shown
        self._fanout.publish(shown)

    def build_model(self, cfg: ModelConfig) -> bool:
        """Build the chat model ``cfg`` describes and use it; on failure the old one stays."""
        if cfg.provider == "offline":
            cfg = cfg.model_copy(update={"chunk_delay_s": self._controls.chunk_delay()})
        try:
            model = build_model(cfg, send_key=self.config.trusts(cfg.base_url))
        except WorkbenchError as e:
            self._notify(f"cannot use backend {cfg.provider}: {e}", "error")
            return False
        if self.model is not None:
            try:
                self.model.close()
            except Exception:  # noqa: BLE001
                logger.exception("closing the model failed")
        self.model = model
        self.model_config = cfg
        return True

    def apply_chunk_delay(self) -> None:
        """Pace the model's streamed chunks to the current speed (any thread may call it)."""
        model = self.model
        if model is not None and hasattr(model, "chunk_delay_s"):
            model.chunk_delay_s = self._controls.chunk_delay()

    def close(self) -> None:
        """Close the world and the model (errors are logged: this runs at shutdown)."""
        if self.world is not None:
            try:
                self.world.close()
            except Exception:  # noqa: BLE001
                logger.exception("closing the world failed")
            self.world = None
        if self.model is not None:
            try:
                self.model.close()
            except Exception:  # noqa: BLE001
                logger.exception("closing the model failed")
