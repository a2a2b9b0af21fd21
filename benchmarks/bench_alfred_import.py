"""ALFRED import benchmark: reading an ALFRED directory's trajectories into records.

Run ``python benchmarks/bench_alfred_import.py [--dir ALFRED_DIR] [--split valid_seen]``
(default: the six trajectories of ``../shared/data/alfred/raw/``). Prints the median time to
read the split into records, per trajectory and per MB of ``traj_data.json``, and the same
records loaded from the JSONL file they are written to, for comparison.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from _timing import timed

from workbench.session.alfred_import import iter_lines, open_alfred_dir, read_split
from workbench.session.alfred_records import load_records

RAW = Path(__file__).resolve().parents[2] / "shared" / "data" / "alfred" / "raw"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--dir", default=str(RAW))
    ap.add_argument("--split", default="valid_seen")
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    alfred = open_alfred_dir(args.dir)
    size = sum(p.stat().st_size for p in (alfred.data / args.split).glob("*/*/traj_data.json"))
    wall, read = timed(lambda: read_split(alfred, args.split), args.repeat)
    n = read.trajectories
    print(f"{args.split}: {len(read.records)} records from {n} trajectories ({size / 1e6:.1f} MB)")
    print(
        f"read the directory: {wall * 1000:.0f} ms, {wall / max(n, 1) * 1000:.1f} ms a trajectory,"
        f" {wall / max(size / 1e6, 1e-9) * 1000:.0f} ms a MB"
    )
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "records.jsonl"
        out.write_text("".join(iter_lines(read.records)), encoding="utf-8")
        file_wall, _ = timed(lambda: load_records(out), args.repeat)
        from_dir, _ = timed(lambda: load_records(args.dir, split=args.split), args.repeat)
    print(
        f"load_records: the imported file {file_wall * 1000:.0f} ms, "
        f"the directory {from_dir * 1000:.0f} ms"
    )


if __name__ == "__main__":
    main()
