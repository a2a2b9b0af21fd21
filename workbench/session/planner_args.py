"""The ``--planner`` / ``--variant`` options that ``run``, ``serve`` and every ``eval`` share.

``--variant ID`` names a registered planner (the built-in variants, or an installed entry
point of ``workbench.planners``); ``--planner`` takes an id too, or where a planner of one's own
lives: ``package.module:Factory`` or ``path/to/file.py:Factory``. What they name is checked
before anything is built, so a bad value is one line and exit 2, and it is recorded as the
episode's ``variant`` in the form a worker process or a replay loads again.
"""

from __future__ import annotations

import argparse

from workbench.core.errors import ConfigError

DEFAULT_PLANNER = "socratic"


def add_planner_args(p: argparse.ArgumentParser) -> None:
    """``--variant`` and ``--planner``."""
    p.add_argument(
        "--variant",
        help="a registered planner: socratic (default), static, no-std, cot, llm-planner, "
        "or an installed plug-in's name",
    )
    p.add_argument(
        "--planner",
        metavar="SPEC",
        help="a planner of your own: package.module:Factory or path/to/file.py:Factory "
        "(or any registered id)",
    )


def planner_from_args(args: argparse.Namespace) -> str:
    """The planner the options name, checked, as it is recorded.

    Raises:
        ConfigError: both options are given, or what they name is no planner.
    """
    from workbench.planner.registry import PLANNERS

    variant = getattr(args, "variant", None)
    planner = getattr(args, "planner", None)
    if variant and planner and variant != planner:
        raise ConfigError("give --variant or --planner, not both")
    return PLANNERS.spec(planner or variant or DEFAULT_PLANNER)
