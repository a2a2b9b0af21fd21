"""The ``--scene`` option of ``run`` and ``serve``: a scene id, or a scene file of one's own."""

from __future__ import annotations

import argparse

SCENE_HELP = (
    "a scene id (see `workbench scenes`) or a scene file of your own (path/to/room.yaml; "
    "every field is described in the shipped scenes/_template.yaml)"
)


def add_scene_arg(parser: argparse.ArgumentParser, default: str = "kitchen-v1") -> None:
    """Add ``--scene ID|FILE.yaml``."""
    parser.add_argument("--scene", default=default, metavar="ID|FILE.yaml", help=SCENE_HELP)


def scene_from_args(scene: str) -> str:
    """The scene id ``--scene`` means; a file is validated and registered under its ``id``.

    Raises:
        ConfigError: an unknown id. SceneFileError: a file that does not load or validate (its
        one-line message names the file and the field).
    """
    from workbench.sim import use_scene

    return use_scene(scene)


__all__ = ["SCENE_HELP", "add_scene_arg", "scene_from_args"]
