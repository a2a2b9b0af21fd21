"""Where the workbench finds the data it ships, and where it puts what a person's runs write.

Scene files and prompt templates are data that ships with the workbench. The repository's
top-level ``scenes/`` and ``prompts/`` are their only copy; building a wheel copies them into the
package as ``workbench/_data/scenes`` and ``workbench/_data/prompts`` (``build_hooks.py``), where
:func:`shipped_dir` finds them through :mod:`importlib.resources`. Running from a checkout (an
editable install, or ``PYTHONPATH``), there is no such copy and the checkout's folders are read.

What runs write (sessions, the response cache) goes under the current directory unless an option
or an environment variable names another place: never into the installed package.
"""

from __future__ import annotations

import os
from importlib import resources
from pathlib import Path

from workbench.core.errors import ConfigError

SHIPPED = ("scenes", "prompts")
"""The data folders that ship with the workbench."""


def checkout_root() -> Path | None:
    """The repository the package is imported from, or ``None`` when it is installed."""
    root = Path(__file__).resolve().parents[2]
    if (root / "pyproject.toml").is_file() and all((root / n).is_dir() for n in SHIPPED):
        return root
    return None


def shipped_dir(name: str) -> Path:
    """The shipped data folder ``name`` (``scenes`` or ``prompts``): the package's copy in an
    installed wheel, else the checkout's top-level folder.

    Raises:
        ConfigError: neither exists (a broken installation).
    """
    if name not in SHIPPED:
        raise ValueError(f"no shipped data folder {name!r} (known: {', '.join(SHIPPED)})")
    packaged = resources.files("workbench").joinpath("_data", name)
    if isinstance(packaged, Path) and packaged.is_dir():
        return packaged
    root = checkout_root()
    if root is not None:
        return root / name
    raise ConfigError(
        f"the workbench's {name}/ are missing from its installation at {packaged} "
        "(reinstall the package)"
    )


def is_installed_data(path: Path) -> bool:
    """Whether ``path`` lies in the data installed inside the package (not to be written to)."""
    packaged = resources.files("workbench").joinpath("_data")
    if not (isinstance(packaged, Path) and packaged.is_dir()):
        return False
    return Path(path).resolve().is_relative_to(packaged.resolve())


def working_dir(env: str, name: str) -> Path:
    """A place runs write to: ``$env`` when set, else ``name`` under the current directory."""
    value = os.environ.get(env, "").strip()
    return Path(value).expanduser() if value else Path.cwd() / name


__all__ = ["SHIPPED", "checkout_root", "is_installed_data", "shipped_dir", "working_dir"]
