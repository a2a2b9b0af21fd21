"""pybullet, imported once and quietly (no build banner); and silencing what its C code prints on
stdout.

pybullet writes to file descriptor 1 from C, bypassing ``sys.stdout``; a CLI that prints JSON on
stdout would be corrupted. The context manager points fd 1 at ``/dev/null`` for the duration,
flushing C's stdio buffers before restoring it. If fd 1 cannot be duplicated it does nothing.
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import sys
from collections.abc import Iterator


def _flush_c_stdio() -> None:
    with contextlib.suppress(OSError, AttributeError):
        ctypes.CDLL(None).fflush(None)


@contextlib.contextmanager
def native_stdout_silenced(fd: int = 1) -> Iterator[None]:
    """Point file descriptor ``fd`` (stdout; 2 for stderr) at ``/dev/null`` for the block."""
    with contextlib.suppress(AttributeError, ValueError, OSError):
        (sys.stdout if fd == 1 else sys.stderr).flush()
    try:
        saved = os.dup(fd)
    except OSError:
        yield
        return
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        try:
            os.dup2(devnull, fd)
        finally:
            os.close(devnull)
        yield
    finally:
        _flush_c_stdio()
        os.dup2(saved, fd)
        os.close(saved)


# its build banner ("pybullet build time: ...") goes to stderr or stdout, by build
with native_stdout_silenced(1), native_stdout_silenced(2):
    import pybullet as p
    from pybullet_utils.bullet_client import BulletClient

__all__ = ["BulletClient", "native_stdout_silenced", "p"]
