"""Gymnasium environments over the registered scenes (``pip install 'workbench[gym]'``).

Public surface::

    import gymnasium
    import workbench.gym  # registers workbench/Kitchen-v1, ..., workbench/TabletopUR5e-v1

    env = gymnasium.make("workbench/Kitchen-v1", instruction="Put the apple on the dining table")
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step("Pickup(Apple)")

Gymnasium finds environments by registration, so importing this package registers one
environment per scene of :data:`workbench.sim.SCENES` (:func:`register_envs`, which may be
called again and adds only what is missing). Without the import, Gymnasium's ``module:id`` form
imports it on demand: ``gymnasium.make("workbench.gym:workbench/Kitchen-v1")`` (Gymnasium 1.x
loads no plugin entry points, so the package declares none). What an
environment observes, accepts and rewards is in :mod:`workbench.gym.env`.

This package sits with ``evals`` and ``ui`` above the session layer: like them it is a way in
for someone outside the workbench (here a learning agent), over the same worlds and goal readings.
"""

from __future__ import annotations

try:
    import gymnasium  # noqa: F401
except ModuleNotFoundError as e:  # pragma: no cover - depends on the installed extras
    raise ModuleNotFoundError(
        "workbench.gym needs gymnasium: pip install 'workbench[gym]'", name=e.name
    ) from e

from workbench.gym.actions import ActionError, action_space
from workbench.gym.env import DEFAULT_INSTRUCTIONS, DEFAULT_MAX_STEPS, WorkbenchEnv
from workbench.gym.registration import NAMESPACE, env_id, env_ids, register_envs

register_envs()

__all__ = [
    "DEFAULT_INSTRUCTIONS",
    "DEFAULT_MAX_STEPS",
    "NAMESPACE",
    "ActionError",
    "WorkbenchEnv",
    "action_space",
    "env_id",
    "env_ids",
    "register_envs",
]
