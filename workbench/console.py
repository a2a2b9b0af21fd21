"""How the command-line front ends talk to a person: exit codes, stderr lines, progress.

Shared by ``workbench`` (:mod:`workbench.cli`) and the sub-commands defined next to the code
they drive (``eval``, ``replay``, ``serve``). It sits below all of them and imports only the
standard library (and tqdm, for the progress bar, when one is drawn), so a library module that
needs one of these (the suite runner keeps pybullet's C-level output off stdout) never reaches
up into a CLI module.
"""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Iterator
from typing import Any

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2


@contextlib.contextmanager
def stdout_to_stderr() -> Iterator[None]:
    """Send fd 1 to stderr while the simulator runs: pybullet writes C warnings to stdout."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        os.dup2(2, 1)
        yield
    finally:
        sys.stdout.flush()
        with contextlib.suppress(Exception):  # C-level buffers (pybullet's banner) go to stderr too
            import ctypes

            ctypes.CDLL(None).fflush(None)
        os.dup2(saved, 1)
        os.close(saved)


def say(text: str) -> None:
    """One line for the person, on stderr (stdout is kept for ``--json``)."""
    print(text, file=sys.stderr, flush=True)


class ProgressBar:
    """A progress bar on stderr (tqdm's: rate and time left) when it is a terminal; silent
    otherwise. Called with (done, total) as results come back."""

    def __init__(self, label: str, unit: str = "ep") -> None:
        self.label = label
        self.unit = unit
        self.tty = sys.stderr.isatty()
        self._bar: Any = None

    def __call__(self, done: int, total: int) -> None:
        if not self.tty:
            return
        if self._bar is None:
            from tqdm import tqdm

            self._bar = tqdm(
                total=total, desc=self.label, unit=self.unit, file=sys.stderr, leave=True
            )
        self._bar.update(done - self._bar.n)
        if done >= total:
            self._bar.close()
            self._bar = None


class EpisodeProgress:
    """Prints the loop's progress on stderr as events arrive (a session log subscriber).

    An error that stops the episode (a rejected key, an unreachable endpoint) is left to the
    command's own last line, which names the session log too: it is said once, not three times.
    """

    def __init__(self) -> None:
        self.stopped_by_error = False

    def __call__(self, e: Any) -> None:
        k = e.kind
        if k == "qa" and e.source == "std":
            say("Self-QA:")
            for i, p in enumerate(e.pairs, 1):
                say(f"  Q{i}: {p.question}\n  A{i}: {p.answer}")
        elif k == "plan":
            head = (
                "Plan"
                if e.plan.version == 1
                else f"Revised plan v{e.plan.version} (resume at step {e.start_index + 1})"
            )
            say(f"{head}:")
            for i, sg in enumerate(e.plan.subgoals, 1):
                say(f"  {i:2d}. {sg}")
            for w in e.warnings:
                say(f"  ! {w}")
        elif k == "failure_injected":
            say(f"  ⚡ injected {e.failure.kind}: {e.failure.detail}")
        elif k == "subgoal_finished":
            mark = "ok  " if e.success else "FAIL"
            extra = "" if e.success else f"  [{e.reason}: {e.message}]"
            say(f"  {mark} step {e.index + 1}: {e.subgoal}{extra}")
        elif k == "validity":
            say(f"  VSR validity: {'valid' if e.valid else 'invalid'} — {e.reason}")
        elif k == "redo":
            say(f"  VSR: redo {e.subgoal} (attempt {e.attempt})")
        elif k == "feedback":
            for p in e.pairs:
                say(f"  VSR feedback: {p.answer}")
        elif k == "notice" and e.level == "error":
            self.stopped_by_error = True
        elif k == "notice" and e.level != "info":
            say(f"  {e.level}: {e.message}")
        elif k == "episode_finished" and self.stopped_by_error and not e.success:
            return
        elif k == "episode_finished":
            goal = f", goal {e.goal.satisfied}/{e.goal.total}" if e.goal else ""
            source = f" ({e.goal_source} goal)" if e.goal_source else ""
            verdict = {True: "SUCCEEDED", False: "FAILED", None: "NOT CONFIRMED"}[e.success]
            say(
                f"{verdict}: {e.stop_reason}; {e.steps} steps, "
                f"{e.replans} re-plans, {e.redos} redos, {e.llm_calls} LLM calls{goal}{source}"
            )
            if e.unconfirmed:
                say(f"  {e.unconfirmed}")
