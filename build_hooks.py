"""Build step: ship the repository's ``scenes/`` and ``prompts/`` inside the wheel.

The top-level folders stay the only copy in the repository (tests, docs and
``scenes/_template.yaml`` refer to them). Building a wheel copies their files into the package as
``workbench/_data/scenes`` and ``workbench/_data/prompts``, where
:func:`workbench.core.paths.shipped_dir` finds them with :mod:`importlib.resources`. An editable
install copies nothing: it imports the checkout, whose folders are read directly.
"""

from __future__ import annotations

from pathlib import Path

from setuptools.command.build_py import build_py

DATA = {"scenes": "*.yaml", "prompts": "*.md"}
"""Top-level folder -> the files of it that ship (as ``workbench/_data/<folder>/``)."""


class BuildPy(build_py):
    """``build_py`` that also copies the shipped data folders into the built package."""

    def run(self) -> None:
        super().run()
        if getattr(self, "editable_mode", False):
            return
        for folder, pattern in DATA.items():
            files = sorted(Path(folder).glob(pattern))
            if not files:
                raise FileNotFoundError(f"no {pattern} in {Path(folder).resolve()} to ship")
            target = Path(self.build_lib, "workbench", "_data", folder)
            self.mkpath(str(target))
            for path in files:
                self.copy_file(str(path), str(target / path.name))
