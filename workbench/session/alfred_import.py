"""ALFRED as its users have it: a download's trajectories read as ALFRED-format records.

An ALFRED directory is a clone of askforalfred/alfred with its data downloaded, its ``data/``
folder, or just ``data/json_2.1.0``::

    <root>/data/json_2.1.0/<split>/<task>/<trial>/traj_data.json   one demonstration
    <root>/data/splits/oct21.json                                   the split index
    <root>/gen/layouts/FloorPlanN-*.{json,npy}                      the floor plans' layout files

The split index lists, per split, each ``task/trial`` with an annotation's ``repeat_idx``; every
entry becomes one record (:func:`trajectory_records`), in the index's order. Without an index
the split's folders are walked and each trajectory gives one record per annotation.

A record has the fields of the shared ALFRED files (their README names them): the annotation's
``instruction`` and ``step_instructions``; the expert's interaction subgoals from
``plan.low_actions`` (navigation dropped, ``[action, object, receptacle or null]``), alone and
grouped by the high-level step they belong to; ``pddl_params``; the floor plan, its room type,
the movable objects of the scene (``scene_objects``, ``object_poses``), the receptacles the
expert's plan visits and where each thing it picks up is taken from (``receptacles``,
``sources``); where the agent starts, what is switched off and whether things start dirty; and
the length of the demonstration in low-level actions (ALFRED's path-length weight).

A trajectory that cannot be read, or lacks what a record needs (a test split has no expert
plan), is a :class:`Problem`, one line naming it; the trajectories around it are read all the
same.
"""

from __future__ import annotations

import json
import re
from collections import Counter
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from workbench.core.errors import ConfigError
from workbench.sim.goals import TASK_ALIASES
from workbench.sim.household.floorplan import room_type

DATA = "json_2.1.0"
"""ALFRED's data release, the folder its trajectories are in."""

INDEX = Path("splits") / "oct21.json"
"""The split index, beside ``json_2.1.0`` in ``data/``."""

TRAJECTORY = "traj_data.json"

ORIGIN = "askforalfred/alfred@f91f4c0c96"
"""Where a record's ``source`` says it comes from (the repository and version the shared
records cite: ``json_2.1.0`` is one download whatever the clone's version)."""

ACTIONS = {
    "PickupObject": "Pickup",
    "PutObject": "Put",
    "OpenObject": "Open",
    "CloseObject": "Close",
    "ToggleObjectOn": "ToggleOn",
    "ToggleObjectOff": "ToggleOff",
    "SliceObject": "Slice",
}
"""AI2-THOR's interaction actions -> the subgoal actions of a record (navigation is dropped)."""

_PIECE = re.compile(r"_\d+$")


class TrajectoryError(ValueError):
    """A trajectory that gives no record; ``str(e)`` says what it lacks."""


@dataclass(frozen=True)
class Problem:
    """A trajectory (or index entry) that was skipped, and why."""

    path: str
    """The trajectory's ``split/task/trial`` (or the file that could not be read)."""
    reason: str

    def __str__(self) -> str:
        return f"{self.path}: {self.reason}"


@dataclass(frozen=True)
class AlfredDir:
    """Where an ALFRED directory keeps its trajectories, split index and layout files."""

    root: Path
    """The directory as given."""
    data: Path
    """Its ``json_2.1.0`` folder."""
    index: Path | None
    """Its ``splits/oct21.json``, if it has one."""
    layouts: Path | None
    """Its ``gen/layouts`` (the floor plans' layout files), if it has them."""

    def splits(self) -> list[str]:
        """The splits it has trajectories of, sorted."""
        return sorted(p.name for p in self.data.iterdir() if p.is_dir())

    def split_dir(self, split: str) -> Path:
        """The folder of ``split``.

        Raises:
            ConfigError: the directory has no such split (naming the ones it has).
        """
        have = self.splits()
        if split not in have:
            raise ConfigError(
                f"ALFRED directory {self.root} has no split {split!r} "
                f"(it has: {', '.join(have) or 'none'})"
            )
        return self.data / split


def find_alfred_dir(path: Path | str) -> AlfredDir | None:
    """The ALFRED directory at ``path`` (a clone, its ``data/``, or its ``json_2.1.0``), or
    ``None`` when ``path`` is not one."""
    root = Path(path).expanduser()
    for data, top in (
        (root / "data" / DATA, root),
        (root / DATA, root.parent),
        (root, root.parent.parent),
    ):
        if data.name == DATA and data.is_dir():
            index = data.parent / INDEX
            layouts = top / "gen" / "layouts"
            return AlfredDir(
                root=root,
                data=data,
                index=index if index.is_file() else None,
                layouts=layouts if layouts.is_dir() else None,
            )
    return None


def open_alfred_dir(path: Path | str) -> AlfredDir:
    """The ALFRED directory at ``path``.

    Raises:
        ConfigError: ``path`` is no ALFRED directory (it has no ``data/json_2.1.0``).
    """
    found = find_alfred_dir(path)
    if found is None:
        raise ConfigError(
            f"{path} is not an ALFRED directory (no data/{DATA}/ in it: give a clone with its "
            "data downloaded, its data/ folder, or its json_2.1.0/ folder)"
        )
    return found


# --------------------------------------------------------------------------- one trajectory


def thor_type(object_id: str) -> str:
    """The type an AI2-THOR object id names: ``Potato|x|y|z|PotatoSliced_1`` is a
    ``PotatoSliced``, ``Sink|x|y|z|SinkBasin`` a ``SinkBasin``, ``Fridge|x|y|z`` a ``Fridge``."""
    parts = object_id.split("|")
    if len(parts) > 4 and parts[4]:
        return _PIECE.sub("", parts[4])
    return parts[0]


def _subgoal(api: Mapping[str, Any]) -> list[Any] | None:
    action = ACTIONS.get(str(api.get("action")))
    if action is None:
        return None
    obj = thor_type(str(api["objectId"]))
    recep = api.get("receptacleObjectId")
    return [action, obj, thor_type(str(recep)) if action == "Put" and recep else None]


def _rounded(xyz: Mapping[str, Any], digits: int) -> dict[str, float]:
    return {k: round(float(xyz[k]), digits) for k in ("x", "y", "z")}


def _scene_fields(scene: Mapping[str, Any]) -> dict[str, Any]:
    plan = str(scene["floor_plan"])
    room = room_type(plan)
    if room is None:
        raise TrajectoryError(f"floor plan {plan!r} is none of ALFRED's 120")
    poses = [
        {
            "type": str(p["objectName"]).split("_")[0],
            "name": str(p["objectName"]),
            "position": _rounded(p["position"], 4),
            "rotation": _rounded(p["rotation"], 2),
        }
        for p in scene["object_poses"]
    ]
    init = scene["init_action"]
    return {
        "scene": plan,
        "room": room,
        "scene_objects": dict(sorted(Counter(p["type"] for p in poses).items())),
        "init_action": {k: init[k] for k in ("x", "y", "z", "rotation", "horizon")},
        "object_poses": poses,
        "object_toggles": list(scene.get("object_toggles") or []),
        "dirty_and_empty": bool(scene.get("dirty_and_empty")),
    }


def _plan_fields(plan: Mapping[str, Any]) -> dict[str, Any]:
    steps = [h for h in plan["high_pddl"] if h["discrete_action"]["action"] != "NoOp"]
    low = plan["low_actions"]
    if not steps or not low:
        raise TrajectoryError("its expert plan is empty")
    by_step: list[list[list[Any]]] = [[] for _ in steps]
    for a in low:
        sg = _subgoal(a["api_action"])
        if sg is None:
            continue
        i = int(a["high_idx"])
        if not 0 <= i < len(by_step):
            raise TrajectoryError(f"a low-level action of high-level step {i}, which it lacks")
        by_step[i].append(sg)
    receptacles: set[str] = set()
    sources: list[list[Any]] = []
    for h in steps:
        pa = h["planner_action"]
        coord = pa.get("coordinateReceptacleObjectId")
        recep = str(coord[0]) if coord else None
        if recep:
            receptacles.add(recep)
        if pa.get("action") == "PickupObject":
            sources.append([thor_type(str(pa["objectId"])), recep])
    return {
        "expert_subgoals": [sg for group in by_step for sg in group],
        "expert_subgoals_by_step": by_step,
        "receptacles": sorted(receptacles),
        "sources": sources,
        "expert_path_length": len(low),
    }


def trajectory_records(
    traj: Mapping[str, Any],
    split: str,
    trial: str,
    repeats: Sequence[int] | None = None,
    origin: str = ORIGIN,
) -> list[dict[str, Any]]:
    """The records of one trajectory: one per annotation (``repeats``: those annotations only).

    Args:
        traj: the parsed ``traj_data.json``.
        split: its split (``valid_seen``).
        trial: its ``task/trial`` path in the split.
        repeats: the annotations to make records of (the split index's ``repeat_idx``); all when
            ``None``.
        origin: the repository (and version) ``source`` names.

    Raises:
        TrajectoryError: the trajectory lacks what a record needs (naming it).
    """
    try:
        alfred_type = str(traj["task_type"])
        task_type = TASK_ALIASES.get(alfred_type)
        if task_type is None:
            raise TrajectoryError(f"unknown task type {alfred_type!r}")
        if "plan" not in traj:
            raise TrajectoryError("no expert plan (a test split's trajectories have none)")
        anns = traj["turk_annotations"]["anns"]
        plan = _plan_fields(traj["plan"])
        scene = _scene_fields(traj["scene"])
        pddl = dict(traj["pddl_params"])
    except TrajectoryError:
        raise
    except (KeyError, IndexError, TypeError, ValueError, AttributeError) as e:
        raise TrajectoryError(f"malformed ({_what_is_missing(e)})") from None
    wanted = range(len(anns)) if repeats is None else repeats
    out = []
    for r in wanted:
        if not 0 <= r < len(anns):
            raise TrajectoryError(f"no annotation {r} (it has {len(anns)})")
        ann = anns[r]
        try:
            steps = [str(s).strip() for s in ann["high_descs"]]
            instruction = str(ann["task_desc"]).strip()
        except (KeyError, TypeError):
            raise TrajectoryError(f"annotation {r} has no task_desc and high_descs") from None
        n_high = len(plan["expert_subgoals_by_step"])
        notes = []
        if len(steps) != n_high:
            notes.append(
                f"step_instructions has {len(steps)} entries, expert plan has {n_high} "
                "high-level steps"
            )
        out.append(
            {
                "id": f"{split}/{trial}#{r}",
                "split": split,
                "task_type": task_type,
                "alfred_task_type": alfred_type,
                "repeat_idx": r,
                "instruction": instruction,
                "step_instructions": steps,
                "expert_subgoals": plan["expert_subgoals"],
                "expert_subgoals_by_step": plan["expert_subgoals_by_step"],
                "pddl_params": pddl,
                "scene": scene["scene"],
                "room": scene["room"],
                "scene_objects": scene["scene_objects"],
                "receptacles": plan["receptacles"],
                "sources": plan["sources"],
                "init_action": scene["init_action"],
                "object_poses": scene["object_poses"],
                "object_toggles": scene["object_toggles"],
                "dirty_and_empty": scene["dirty_and_empty"],
                "expert_path_length": plan["expert_path_length"],
                "notes": notes,
                "source": f"{origin}:data/{DATA}/{split}/{trial}/{TRAJECTORY}",
            }
        )
    return out


def _what_is_missing(e: Exception) -> str:
    if isinstance(e, KeyError):
        return f"no field {e.args[0]!r}"
    return f"{e.__class__.__name__}: {e}"


# --------------------------------------------------------------------------- a split


@dataclass
class SplitRead:
    """What reading a split gave: its records and the trajectories skipped."""

    split: str
    records: list[dict[str, Any]] = field(default_factory=list)
    problems: list[Problem] = field(default_factory=list)
    trajectories: int = 0
    """Trajectories read into records."""


def _entries(alfred: AlfredDir, split: str) -> list[tuple[str, list[int] | None]]:
    """``(task/trial, repeat_idx list or None for all)`` of a split, in the index's order."""
    folder = alfred.split_dir(split)
    if alfred.index is not None:
        try:
            index = json.loads(alfred.index.read_text(encoding="utf-8"))
            listed = index.get(split) if isinstance(index, dict) else None
        except (OSError, ValueError) as e:
            raise ConfigError(f"{alfred.index}: cannot be read ({e.__class__.__name__})") from None
        if listed is not None:
            grouped: dict[str, list[int]] = {}
            try:
                for entry in listed:
                    grouped.setdefault(str(entry["task"]), []).append(int(entry["repeat_idx"]))
            except (KeyError, TypeError, ValueError):
                raise ConfigError(
                    f"{alfred.index}: split {split!r} has an entry without task and repeat_idx"
                ) from None
            return list(grouped.items())
    return [(f"{t.parent.name}/{t.name}", None) for t in sorted(folder.glob("*/*")) if t.is_dir()]


def read_split(
    alfred: AlfredDir,
    split: str,
    *,
    limit: int | None = None,
    origin: str = ORIGIN,
    progress: Callable[[int, int], None] | None = None,
) -> SplitRead:
    """The records of ``split`` (the first ``limit`` of them), and the trajectories skipped.

    Raises:
        ConfigError: the directory has no such split, or its index cannot be read.
    """
    entries = _entries(alfred, split)
    out = SplitRead(split)
    for n, (trial, repeats) in enumerate(entries, 1):
        problem = _read_one(alfred, split, trial, repeats, origin, out)
        if problem is not None:
            out.problems.append(problem)
        if progress is not None:
            progress(n, len(entries))
        if limit is not None and len(out.records) >= limit:
            del out.records[limit:]
            break
    if progress is not None:
        progress(len(entries), len(entries))  # closes a bar a limit stopped early
    return out


def _read_one(
    alfred: AlfredDir,
    split: str,
    trial: str,
    repeats: Sequence[int] | None,
    origin: str,
    out: SplitRead,
) -> Problem | None:
    """Add one trajectory's records to ``out``; the problem, if it gives none."""
    path = alfred.data / split / trial / TRAJECTORY
    name = f"{split}/{trial}"
    try:
        traj = json.loads(path.read_text(encoding="utf-8"))
        if not isinstance(traj, dict):
            raise TrajectoryError(f"{TRAJECTORY} is not a JSON object")
        records = trajectory_records(traj, split, trial, repeats, origin)
    except FileNotFoundError:
        return Problem(name, f"no {TRAJECTORY}")
    except TrajectoryError as e:
        return Problem(name, str(e))
    except ValueError as e:  # JSON, or text that is not UTF-8
        return Problem(name, f"{TRAJECTORY} is not valid JSON ({e})")
    except OSError as e:
        return Problem(name, f"{TRAJECTORY} cannot be read ({e.strerror or e})")
    out.trajectories += 1
    out.records.extend(records)
    return None


def iter_lines(records: Sequence[Mapping[str, Any]]) -> Iterator[str]:
    """The records as the lines of a JSONL file (the shared files' format)."""
    for r in records:
        yield json.dumps(r) + "\n"


__all__ = [
    "ACTIONS",
    "DATA",
    "INDEX",
    "ORIGIN",
    "AlfredDir",
    "Problem",
    "SplitRead",
    "TrajectoryError",
    "find_alfred_dir",
    "iter_lines",
    "open_alfred_dir",
    "read_split",
    "thor_type",
    "trajectory_records",
]
