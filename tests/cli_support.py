"""The one way the tests run the ``workbench`` command line: a real subprocess, no key."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
KEY_VARS = ("WORKBENCH_API_KEY", "OPENAI_API_KEY")


def wb(
    *args: str,
    cwd: Path | None = ROOT,
    timeout: float = 180,
    env: dict[str, str] | None = None,
    python_path: Path | None = None,
    keep_sessions_dir: bool = True,
) -> subprocess.CompletedProcess[str]:
    """``python -m workbench.cli ARGS`` in ``cwd``, without the API keys of this environment.

    Args:
        env: variables to set on top of this environment (less the keys).
        python_path: put in front of ``PYTHONPATH`` (a planner of one's own, say).
        keep_sessions_dir: ``False`` drops ``$WORKBENCH_SESSIONS_DIR`` (sessions go to ``cwd``).
    """
    run_env = {k: v for k, v in os.environ.items() if k not in KEY_VARS}
    if not keep_sessions_dir:
        run_env.pop("WORKBENCH_SESSIONS_DIR", None)
    if python_path is not None:
        run_env["PYTHONPATH"] = os.pathsep.join(
            p for p in (str(python_path), run_env.get("PYTHONPATH", "")) if p
        )
    run_env.update(env or {})
    return subprocess.run(
        [sys.executable, "-m", "workbench.cli", *args],
        capture_output=True,
        text=True,
        timeout=timeout,
        env=run_env,
        cwd=cwd,
    )
