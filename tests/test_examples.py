"""Every example runs offline and exits cleanly."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = sorted((Path(__file__).resolve().parents[1] / "examples").glob("[0-9][0-9]_*.py"))


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_example_runs(path: Path, tmp_path: Path) -> None:
    args = [sys.executable, str(path)]
    if "--out" in path.read_text():
        args += ["--out", str(tmp_path / "out")]
    p = subprocess.run(args, capture_output=True, text=True, timeout=180, cwd=tmp_path)
    assert p.returncode == 0, p.stderr[-2000:]
    first = path.read_text().split('"""')[1].splitlines()[0]
    assert first, "an example's docstring starts with its title"
