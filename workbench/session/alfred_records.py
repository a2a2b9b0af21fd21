"""ALFRED-format records as tasks: read a file, pick a record, build the world of its room.

A record is one JSON object per line with at least ``id``, ``task_type``, ``instruction`` and
``expert_subgoals`` (``[action, object, receptacle or null]`` triples); the shared ALFRED files
and any file in the same format load here.

Each record becomes a :class:`~workbench.core.tasks.Task`: its instruction, its goal from
``pddl_params`` (scored by the simulator's ALFRED goal conditions, :mod:`workbench.sim.goals`),
and its room (the floor plan ``scene``, ``object_poses``, ``init_action``, ``object_toggles``,
``dirty_and_empty``) as the task's layout, from which the household kind builds the floor plan
the record was recorded in (:mod:`workbench.sim.household.alfred_room`). The
planner is given the instruction and the world's vocabulary, never these fields.

``workbench run --alfred``, ``eval plans``, ``eval alfred`` and the browser's ALFRED picker all
read records through this module, from a JSONL file or from an ALFRED directory's split.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from workbench.core.errors import ConfigError
from workbench.core.tasks import Task
from workbench.core.types import Goal
from workbench.sim import ROOMS, kind_of

ANY = "any"
"""The filter value that matches every task type or room."""

LAYOUT_FIELDS = (
    "id",
    "room",
    "task_type",
    "pddl_params",
    "object_poses",
    "init_action",
    "object_toggles",
    "dirty_and_empty",
    "expert_path_length",
    "layouts",
)
"""What the world is built from (the environment; the planner sees none of it)."""


class AlfredRecord(BaseModel):
    """One ALFRED annotation; fields beyond these (``room``, ``scene_objects``, ...) are kept."""

    model_config = ConfigDict(extra="allow")
    id: str
    task_type: str
    instruction: str
    expert_subgoals: list[list[Any]] = Field(default_factory=list)
    pddl_params: dict[str, Any] = Field(default_factory=dict)

    @property
    def room(self) -> str | None:
        """ALFRED's room type (``kitchen``, ``living_room``, ...), if the record names one."""
        room = (self.model_extra or {}).get("room")
        return room if isinstance(room, str) else None


def load_records(
    path: Path | str,
    limit: int | None = None,
    split: str | None = None,
    skipped: list[str] | None = None,
) -> list[AlfredRecord]:
    """Read ALFRED-format records: a JSONL file (a bad line is an error naming its number), or
    the split ``split`` of an ALFRED directory (a clone with its data, its ``data/``, or its
    ``json_2.1.0/``; :mod:`workbench.session.alfred_import`), read in the split index's order.

    Args:
        path: the file or directory.
        limit: the first ``limit`` records only.
        split: which split of a directory (``valid_unseen``); a file takes none.
        skipped: a directory's trajectories that give no record are appended here, one line
            each (they are skipped, the rest is read).

    Raises:
        ConfigError: no such file or directory, a directory without ``split`` (naming the
            splits it has), a split given with a file, a bad line, or no records at all.
    """
    path = Path(path).expanduser()
    if path.is_dir():
        return _directory_records(path, split, limit, skipped)
    if split is not None:
        raise ConfigError(
            f"{path} is a records file; a split ({split!r}) is read from an ALFRED directory only"
        )
    if not path.is_file():
        raise ConfigError(f"dataset not found: {path}")
    out: list[AlfredRecord] = []
    try:
        with path.open(encoding="utf-8") as f:
            for n, line in enumerate(f, 1):
                if not line.strip():
                    continue
                try:
                    out.append(AlfredRecord.model_validate(json.loads(line)))
                except (json.JSONDecodeError, ValidationError) as e:
                    raise ConfigError(
                        f"{path}: line {n} is not an ALFRED record ({e.__class__.__name__})"
                    ) from None
                if limit is not None and len(out) >= limit:
                    break
    except (OSError, UnicodeDecodeError) as e:
        raise ConfigError(f"{path}: cannot be read ({e.__class__.__name__})") from None
    if not out:
        raise ConfigError(f"{path}: no records")
    return out


def _directory_records(
    path: Path, split: str | None, limit: int | None, skipped: list[str] | None
) -> list[AlfredRecord]:
    """The records of an ALFRED directory's split; each carries the directory's ``gen/layouts``
    (``layouts``), which its room is built from."""
    from workbench.session.alfred_import import open_alfred_dir, read_split

    alfred = open_alfred_dir(path)
    if split is None:
        have = ", ".join(alfred.splits()) or "none"
        raise ConfigError(
            f"{path} is an ALFRED directory: name a split with --split (it has: {have})"
        )
    read = read_split(alfred, split, limit=limit)
    if skipped is not None:
        skipped.extend(str(p) for p in read.problems)
    if not read.records:
        first = f"; the first: {read.problems[0]}" if read.problems else ""
        raise ConfigError(
            f"{path}: split {split!r} gives no records ({len(read.problems)} skipped{first})"
        )
    extra = {"layouts": str(alfred.layouts)} if alfred.layouts is not None else {}
    return [AlfredRecord.model_validate(r | extra) for r in read.records]


def record_task(rec: AlfredRecord) -> Task:
    """The closed-loop task of one record (declined with a one-line reason if it has no room)."""
    room = rec.room
    if room not in ROOMS:
        raise ConfigError(
            f"record {rec.id}: no room type (field 'room' is {room!r}; "
            f"one of {', '.join(ROOMS)} is needed)"
        )
    scene = ROOMS[room]
    p = rec.pddl_params
    goal = Goal(
        task_type=rec.task_type,
        object_target=str(p.get("object_target") or ""),
        parent_target=str(p.get("parent_target") or ""),
        mrecep_target=str(p.get("mrecep_target") or ""),
        toggle_target=str(p.get("toggle_target") or ""),
        object_sliced=bool(p.get("object_sliced")),
    )
    data = rec.model_dump()
    plan = data.get("scene")
    if not isinstance(plan, str) or not plan:
        raise ConfigError(f"record {rec.id}: no floor plan (field 'scene', e.g. FloorPlan12)")
    layout = {k: data[k] for k in LAYOUT_FIELDS if k in data} | {
        "scene": plan,
        "floor_plan": plan,
    }
    rooms = kind_of(scene).rooms
    seed = rooms.seed(layout, 0) if rooms is not None else 0
    return Task(
        id=rec.id,
        task_type=rec.task_type,
        instruction=rec.instruction,
        goal=goal,
        seed=seed,
        scene=plan,
        expert=tuple(tuple(x) for x in rec.expert_subgoals),
        layout=layout,
    )


def record_world(task: Task, width: int = 320, height: int = 240) -> Any:
    """A new world of a record task's room (not yet reset: reset it with ``task.seed``)."""
    rooms = kind_of(task.scene).rooms
    if rooms is None or task.layout is None:
        raise ConfigError(f"task {task.id}: scene {task.scene} builds no rooms from records")
    return rooms(width=width, height=height).get(task.layout)


def find_record(records: Sequence[AlfredRecord], key: str) -> AlfredRecord:
    """A record by its id or its 0-based index in the file."""
    if key.strip().lstrip("-").isdigit():
        i = int(key)
        if not 0 <= i < len(records):
            raise ConfigError(f"record index {i} is out of range (the file has {len(records)})")
        return records[i]
    for r in records:
        if r.id == key:
            return r
    raise ConfigError(f"no record {key!r} (give an id or a 0-based index)")


def task_types(records: Sequence[AlfredRecord]) -> list[str]:
    """The task types the records have, sorted."""
    return sorted({r.task_type for r in records})


def rooms_of(records: Sequence[AlfredRecord]) -> list[str]:
    """The room types the records have, in :data:`workbench.sim.ROOMS` order (unknown ones last)."""
    found = {r.room for r in records if r.room}
    return [r for r in ROOMS if r in found] + sorted(found - ROOMS.keys())


def matching(records: Sequence[AlfredRecord], task_type: str = ANY, room: str = ANY) -> list[int]:
    """The indices of the records of ``task_type`` in ``room`` (:data:`ANY` matches all)."""
    return [
        i
        for i, r in enumerate(records)
        if task_type in (ANY, r.task_type) and room in (ANY, r.room)
    ]


def record_label(index: int, rec: AlfredRecord, width: int = 48) -> str:
    """A short label for a picker: index, task type, room and the start of the instruction."""
    text = " ".join(rec.instruction.split())
    if len(text) > width:
        text = text[: width - 1].rstrip() + "…"
    return f"{index} · {rec.task_type} · {rec.room or 'no room'} · {text}"


__all__ = [
    "ANY",
    "LAYOUT_FIELDS",
    "AlfredRecord",
    "find_record",
    "load_records",
    "matching",
    "record_label",
    "record_task",
    "record_world",
    "rooms_of",
    "task_types",
]
