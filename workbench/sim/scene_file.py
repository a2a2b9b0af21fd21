"""Scene files on disk: where they live and how their YAML is read, for every scene kind.

A scene file (``scenes/<id>.yaml``, or a file of one's own given by its path) is a mapping of fields; its ``kind`` (``household`` when
absent) names the scene kind whose schema validates the rest (:mod:`workbench.sim.registry`).
Reading problems are :class:`~workbench.core.errors.SceneFileError` naming the file.
"""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Any

import yaml

from workbench.core.errors import ConfigError, SceneFileError
from workbench.core.paths import shipped_dir

DEFAULT_KIND = "household"
"""The kind of a scene file that names none."""


class _YamlLoader(yaml.SafeLoader):
    """YAML 1.2 booleans: only true/false (so a key named ``on`` stays the string "on")."""


_YamlLoader.yaml_implicit_resolvers = {
    key: [(tag, rx) for tag, rx in resolvers if tag != "tag:yaml.org,2002:bool"]
    for key, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
_YamlLoader.add_implicit_resolver(
    "tag:yaml.org,2002:bool", re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"), list("tTfF")
)


def scenes_dir() -> Path:
    """Where the registered scenes' files live: ``$WORKBENCH_SCENES_DIR``, else the scenes that
    ship with the workbench (:func:`~workbench.core.paths.shipped_dir`)."""
    env = os.environ.get("WORKBENCH_SCENES_DIR")
    if env:
        return Path(env)
    return shipped_dir("scenes")


def scene_path(scene_id: str) -> Path:
    path = scenes_dir() / f"{scene_id}.yaml"
    if not path.is_file():
        raise ConfigError(f"scene file for {scene_id!r} not found at {path}")
    return path


def read_scene_data(path: Path) -> dict[str, Any]:
    """The scene file's fields, not yet validated.

    Raises:
        SceneFileError: unreadable, not YAML, or not a mapping.
    """
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as e:
        raise SceneFileError(f"{path}: cannot read scene file ({e.strerror})") from None
    try:
        data = yaml.load(text, Loader=_YamlLoader)  # noqa: S506 (a safe loader)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark is not None else ""
        raise SceneFileError(f"{path}: not valid YAML{where}") from None
    if not isinstance(data, dict):
        raise SceneFileError(f"{path}: a scene file must be a mapping of fields")
    return data


__all__ = ["DEFAULT_KIND", "read_scene_data", "scene_path", "scenes_dir"]
