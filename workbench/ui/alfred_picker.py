"""The Run panel's ALFRED picker (``workbench serve --alfred FILE``): pick a record to try.

Two filters (``Task type``, ``Room``; ``any`` matches all) narrow the ``Record`` dropdown, whose
options are short labels (index, task type, room, the start of the instruction). Picking one asks
the live session to build that record's room (on its runner thread) and fills the instruction
box with the record's instruction; the planner gets only that instruction, as if typed. The
record's goal scores the run, and the panel lists its conditions when the episode ends.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from workbench.core.errors import WorkbenchError
from workbench.session.alfred_records import ANY, matching, record_label, rooms_of, task_types
from workbench.session.live import LiveSession
from workbench.ui.text import escape

PICK = "(pick a record)"
"""The Record dropdown's first option: nothing picked (so filtering never loads a room)."""
MAX_LISTED = 300
"""At most this many records in the Record dropdown; the filters narrow longer lists."""

Notify = Callable[[Any, str, str, str], None]


class AlfredPicker:
    """Builds the picker in the current GUI container (a folder of the Run panel).

    Args:
        gui: viser's shared GUI.
        live: the session whose ``alfred_records`` are offered.
        notify: how a refused pick is shown to the person who picked.
        fill: puts a picked record's instruction in the instruction box.
    """

    def __init__(
        self, gui: Any, live: LiveSession, notify: Notify, fill: Callable[[str], None]
    ) -> None:
        self.live = live
        self.notify = notify
        self.fill = fill
        self.records = live.alfred_records
        self.folder = gui.add_folder("ALFRED records")
        with self.folder:
            self.summary = gui.add_markdown(self._summary(None))
            self.task_type = gui.add_dropdown(
                "Task type", options=[ANY, *task_types(self.records)], initial_value=ANY
            )
            self.room = gui.add_dropdown(
                "Room", options=[ANY, *rooms_of(self.records)], initial_value=ANY
            )
            self.record = gui.add_dropdown("Record", options=[PICK], initial_value=PICK)
            self.loaded = gui.add_markdown("")
        self._index: dict[str, int] = {}
        self._refilter()
        enabled = bool(self.records)
        for h in (self.task_type, self.room, self.record):
            h.disabled = not enabled
        self.task_type.on_update(lambda _: self._refilter())
        self.room.on_update(lambda _: self._refilter())
        self.record.on_update(self._on_pick)

    def _summary(self, found: int | None) -> str:
        error = self.live.alfred_error
        if error is not None:
            return f"⚠ {escape(error)}"
        name = Path(self.live.config.alfred or "").name
        if self.live.config.alfred_split:
            name += f"/{self.live.config.alfred_split}"
        line = f"{len(self.records)} records from {escape(name)}"
        if found is not None:
            listed = f" (the first {MAX_LISTED} listed)" if found > MAX_LISTED else ""
            line += f"; {found} match{listed}"
        return f"<sub>{line}</sub>"

    @property
    def listed(self) -> list[int]:
        """The indices of the records the Record dropdown lists now."""
        return list(self._index.values())

    # -- callbacks (viser's thread pool) ------------------------------------------------------
    def _refilter(self) -> None:
        found = matching(self.records, self.task_type.value, self.room.value)
        shown = found[:MAX_LISTED]
        self._index = {record_label(i, self.records[i]): i for i in shown}
        self.record.options = [PICK, *self._index]
        self.record.value = PICK
        self.summary.content = self._summary(len(found))

    def _on_pick(self, event: Any) -> None:
        index = self._index.get(self.record.value)
        if index is None:
            return
        try:
            self.live.pick_record(index)
        except WorkbenchError as err:
            self.notify(getattr(event, "client", None), "Record not loaded", str(err), "warning")
            self.record.value = PICK
            return
        self.fill(self.records[index].instruction)

    # -- render thread ---------------------------------------------------------------------
    def show_loaded(self, record: str | None) -> None:
        """Say whose room the 3D view shows (nothing for a scene from the Scene menu)."""
        if record is None:
            self.loaded.content = ""
            if self.record.value != PICK:
                self.record.value = PICK
            return
        index = next((i for i, r in enumerate(self.records) if r.id == record), None)
        room = self.records[index].room if index is not None else None
        self.loaded.content = (
            f"<sub>loaded: record {index} ({escape(room or '?')}) · {escape(record)}</sub>"
        )
