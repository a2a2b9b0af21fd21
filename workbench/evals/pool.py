"""Worker processes that outlive each other: one that dies costs its item, not the run.

A :class:`concurrent.futures.ProcessPoolExecutor` whose worker dies (killed, out of memory, a
segfault in a native library) breaks as a whole: every pending future fails with
``BrokenProcessPool`` and the items not yet run are lost with the one that was. :func:`run_pool`
gives each process one item at a time over its own pipe, so it knows which item a dead process
held: that item comes back as :class:`Lost` with the reason, a new process takes the dead one's
place, and the other items run as before.
"""

from __future__ import annotations

import contextlib
import multiprocessing as mp
import signal
from collections import Counter
from collections.abc import Callable, Hashable, Iterator, Sequence
from dataclasses import dataclass
from multiprocessing.connection import Connection, wait
from typing import Any


@dataclass(frozen=True)
class Lost:
    """An item whose process died while running it."""

    reason: str
    """How it died (``was killed by SIGKILL``, ``exited with code 3``)."""


def exit_reason(exitcode: int | None) -> str:
    """What a process's exit code says about how it ended."""
    if exitcode is None:
        return "ended without an exit code"
    if exitcode < 0:
        try:
            name = signal.Signals(-exitcode).name
        except ValueError:
            name = f"signal {-exitcode}"
        hint = " (out of memory, or killed)" if -exitcode == signal.SIGKILL else ""
        return f"was killed by {name}{hint}"
    return f"exited with code {exitcode}"


def _serve(conn: Connection, fn: Callable[[Any], Any], initializer: Callable[[], None] | None):
    if initializer is not None:
        initializer()
    while True:
        try:
            msg = conn.recv()
        except (EOFError, OSError):
            return
        if msg is None:
            return
        index, arg = msg
        try:
            out: tuple[str, Any] = ("ok", fn(arg))
        except BaseException as e:  # noqa: BLE001 - handed to the caller, who decides
            out = ("raised", e)
        try:
            conn.send((index, *out))
        except Exception as e:  # noqa: BLE001 - an unpicklable result or error
            conn.send((index, "raised", RuntimeError(f"{type(e).__name__}: {e}")))


class _Slot:
    def __init__(self, ctx: Any, fn: Callable[[Any], Any], init: Callable[[], None] | None):
        self.conn, child = ctx.Pipe()
        self.proc = ctx.Process(target=_serve, args=(child, fn, init), daemon=True)
        self.proc.start()
        child.close()
        self.index: int | None = None
        self.group: Hashable = None
        """The group of the last item given (see ``run_pool``'s ``group``)."""

    def give(self, index: int, arg: Any) -> bool:
        try:
            self.conn.send((index, arg))
        except (BrokenPipeError, EOFError, OSError):
            return False
        self.index = index
        return True

    def close(self, wait_s: float = 5.0) -> None:
        if self.proc.is_alive() and self.index is None:
            with contextlib.suppress(OSError):
                self.conn.send(None)
            self.proc.join(wait_s)
        if self.proc.is_alive():
            self.proc.kill()
        self.proc.join()
        self.conn.close()


def choose(pending: Sequence[Hashable], mine: Hashable, others: set[Hashable]) -> int:
    """Which of the ``pending`` items (given by their groups, in order) a process takes next:
    the first of its own group ``mine``, else the first of a group no other process is on, else
    the first (a process with nothing of its own left helps with the others' groups)."""
    if mine is not None:
        hit = next((n for n, g in enumerate(pending) if g == mine), None)
        if hit is not None:
            return hit
    return next((n for n, g in enumerate(pending) if g is None or g not in others), 0)


def run_pool(
    fn: Callable[[Any], Any],
    args: Sequence[Any],
    workers: int,
    *,
    initializer: Callable[[], None] | None = None,
    stopped: Callable[[], bool] | None = None,
    group: Callable[[Any], Hashable] | None = None,
) -> Iterator[tuple[int, Any]]:
    """``fn(arg)`` for each of ``args`` in ``workers`` processes, as ``(index, result)`` pairs in
    the order they end; an item whose process died comes back as ``(index, Lost(reason))``.

    An exception ``fn`` raises is raised here (the processes are ended first). Once
    ``stopped()`` is true no item starts; those under way finish and come back. ``fn`` and each
    arg are pickled to the processes, each built with ``initializer`` first.

    ``group(arg)``, where given, keeps the items of one group (not ``None``) on one process while
    it has them to run: a process takes the next item of its last item's group, else the first
    item of a group no other process is on (items of one ALFRED trial share a world, which a
    process keeps between them). Items still start in their order within a group.
    """
    ctx = mp.get_context()
    todo = list(enumerate(args))
    groups = [group(a) for a in args] if group is not None else [None] * len(args)
    left = Counter(groups)
    slots = [_Slot(ctx, fn, initializer) for _ in range(min(workers, len(args)))]

    def pick(k: int) -> int:
        mine = slots[k].group
        others = {s.group for j, s in enumerate(slots) if j != k}
        return choose([groups[i] for i, _ in todo], mine if left[mine] else None, others)

    def feed(k: int) -> None:
        while todo and not (stopped is not None and stopped()):
            n = pick(k)
            index, arg = todo[n]
            if slots[k].give(index, arg):
                del todo[n]
                slots[k].group = groups[index]
                left[groups[index]] -= 1
                return
            slots[k].close()  # died while idle: nothing of it is lost
            slots[k] = _Slot(ctx, fn, initializer)

    try:
        for k in range(len(slots)):
            feed(k)
        while True:
            busy = [k for k, s in enumerate(slots) if s.index is not None]
            if not busy:
                return
            ready = set(
                wait([slots[k].conn for k in busy] + [slots[k].proc.sentinel for k in busy])
            )
            for k in busy:
                slot = slots[k]
                index = slot.index
                assert index is not None
                if slot.conn in ready:
                    try:
                        _, status, value = slot.conn.recv()
                    except (EOFError, OSError):
                        pass
                    else:
                        slot.index = None
                        feed(k)  # the next item starts before this one's result is handled
                        if status == "raised":
                            raise value
                        yield index, value
                        continue
                elif slot.proc.sentinel not in ready:
                    continue
                slot.proc.join()
                reason = exit_reason(slot.proc.exitcode)
                slot.index = None
                slot.close()
                slots[k] = _Slot(ctx, fn, initializer)
                feed(k)
                yield index, Lost(reason)
    finally:
        for slot in slots:
            if slot.index is not None:
                slot.proc.kill()
            slot.close()


__all__ = ["Lost", "choose", "exit_reason", "run_pool"]
