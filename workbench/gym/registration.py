"""Gymnasium ids for the registered scenes: ``kitchen-v1`` is ``workbench/Kitchen-v1``."""

from __future__ import annotations

import gymnasium

from workbench.sim import SCENES

NAMESPACE = "workbench"
ENTRY_POINT = "workbench.gym.env:WorkbenchEnv"
_WORDS = {"ur5e": "UR5e"}
"""Words of scene ids that are not capitalised by their first letter alone."""


def env_id(scene_id: str) -> str:
    """The Gymnasium id of a scene id: its words capitalised, its version kept.

    ``tabletop-ur5e-v1`` -> ``workbench/TabletopUR5e-v1``.
    """
    stem, _, version = scene_id.rpartition("-v")
    if not stem or not version.isdigit():
        stem, version = scene_id, "0"
    name = "".join(_WORDS.get(w, w[:1].upper() + w[1:]) for w in stem.split("-") if w)
    return f"{NAMESPACE}/{name}-v{version}"


def env_ids() -> dict[str, str]:
    """Every registered scene's Gymnasium id -> its scene id."""
    return {env_id(scene): scene for scene in SCENES.keys()}


def register_envs() -> list[str]:
    """Register an environment for every scene of :data:`workbench.sim.SCENES` not yet known to
    Gymnasium (so calling it again after a new scene is registered adds just that one).

    Returns:
        The Gymnasium ids of every scene.
    """
    for gym_id, scene in env_ids().items():
        if gym_id not in gymnasium.registry:
            gymnasium.register(
                id=gym_id,
                entry_point=ENTRY_POINT,
                kwargs={"scene": scene},
                nondeterministic=False,
            )
    return list(env_ids())


__all__ = ["ENTRY_POINT", "NAMESPACE", "env_id", "env_ids", "register_envs"]
