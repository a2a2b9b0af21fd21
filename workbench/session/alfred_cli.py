"""``workbench alfred import``, and the ``--split`` option of every command that reads records.

``workbench alfred import ALFRED_DIR [--splits a,b] [--out FILE.jsonl]`` writes an ALFRED
download's records in the workbench's JSON-lines format (:mod:`workbench.session.alfred_import`);
a trajectory that gives no record is one line of the summary, never a stop. ``run --alfred``,
``eval plans``, ``eval alfred`` and ``serve --alfred`` take an ALFRED directory where they take a
records file, with ``--split NAME`` (:func:`read_dataset`).
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path
from typing import Any

from workbench.console import EXIT_BAD_INPUT, EXIT_OK, ProgressBar, say
from workbench.core.errors import ConfigError

SPLIT_HELP = (
    "the split to read when the dataset is an ALFRED directory (a clone with its data "
    "downloaded): valid_seen, valid_unseen, train, ..."
)

NO_PLANS = "tests_"
"""Splits whose trajectories have no expert plan (ALFRED's test splits): not imported unless
named."""


def add_split_arg(p: argparse.ArgumentParser) -> None:
    """Add ``--split NAME``."""
    p.add_argument("--split", metavar="NAME", help=SPLIT_HELP)


def read_dataset(path: str, split: str | None, limit: int | None = None) -> list[Any]:
    """The records of a JSONL file or of an ALFRED directory's split; each trajectory skipped
    is said on stderr, one line each.

    Raises:
        ConfigError: see :func:`~workbench.session.alfred_records.load_records`.
    """
    from workbench.session.alfred_records import load_records

    skipped: list[str] = []
    try:
        return load_records(path, limit, split, skipped)
    finally:
        for line in skipped:
            say(f"skipped {line}")


def cmd_import(args: argparse.Namespace) -> int:
    from workbench.session.alfred_import import ORIGIN, iter_lines, open_alfred_dir, read_split

    alfred = open_alfred_dir(args.alfred_dir)
    have = alfred.splits()
    if args.splits:
        splits = [s.strip() for s in args.splits.split(",") if s.strip()]
        for s in splits:
            alfred.split_dir(s)  # an unknown split is said before anything is read
    else:
        splits = [s for s in have if not s.startswith(NO_PLANS)]
    if not splits:
        raise ConfigError(f"ALFRED directory {args.alfred_dir} has no split with expert plans")
    if args.out is None and sys.stdout.isatty():
        raise ConfigError("give --out FILE.jsonl (or send stdout to a file)")
    records: list[dict[str, Any]] = []
    problems: list[str] = []
    for split in splits:
        read = read_split(
            alfred, split, origin=args.origin or ORIGIN, progress=ProgressBar(split, "traj")
        )
        say(f"{split}: {len(read.records)} records from {read.trajectories} trajectories")
        records += read.records
        problems += [str(p) for p in read.problems]
    if problems:
        say(f"skipped {len(problems)} trajectories:")
        for line in problems:
            say(f"  {line}")
    if not records:
        say("error: no records to write")
        return EXIT_BAD_INPUT
    if args.out is None:
        sys.stdout.writelines(iter_lines(records))
        sys.stdout.flush()
    else:
        _write(Path(args.out), iter_lines(records))
        say(f"wrote {len(records)} records to {args.out}")
    return EXIT_OK


def _write(out: Path, lines: Any) -> None:
    """Write ``lines`` to ``out`` through a temporary file beside it (all or nothing)."""
    out = out.expanduser()
    if out.is_dir():
        raise ConfigError(f"--out {out} is a directory (give a file name, e.g. records.jsonl)")
    if not out.parent.is_dir():
        raise ConfigError(f"--out {out}: no folder {out.parent}")
    fd, tmp = tempfile.mkstemp(prefix=f".{out.name}.", dir=out.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.writelines(lines)
        os.replace(tmp, out)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def register(sub: Any) -> None:
    """Add ``workbench alfred import`` to the command line."""
    al = sub.add_parser("alfred", help="read an ALFRED download (import its records)")
    als = al.add_subparsers(dest="alfred_command", required=True)
    im = als.add_parser(
        "import",
        help="write an ALFRED directory's trajectories as a records file (JSONL)",
        description="Read ALFRED's own layout (data/json_2.1.0/<split>/<task>/<trial>/"
        "traj_data.json and data/splits/oct21.json; a clone with its data downloaded, its "
        "data/ folder, or just json_2.1.0/) and write one record per annotation, with every "
        "field of the shared records files. Trajectories that give no record are listed, one "
        "line each, and skipped. Exit 0 written, 2 bad input.",
    )
    im.add_argument("alfred_dir", metavar="ALFRED_DIR", help="the ALFRED clone or data folder")
    im.add_argument(
        "--splits",
        metavar="A,B",
        help="the splits to import, comma-separated (default: every split with expert plans, "
        "i.e. all but tests_*)",
    )
    im.add_argument("--out", metavar="FILE.jsonl", help="where to write them (default: stdout)")
    im.add_argument(
        "--origin",
        metavar="REPO@COMMIT",
        help="the repository and version each record's source names (default: the ALFRED "
        "version the shared records cite)",
    )
    im.set_defaults(func=cmd_import)


__all__ = ["NO_PLANS", "SPLIT_HELP", "add_split_arg", "read_dataset", "register"]
