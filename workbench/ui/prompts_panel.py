"""The Prompts panel: one editor per template with Save, Revert and Reset to default.

Save goes through :meth:`workbench.prompts.PromptLibrary.save`, which validates the text and
leaves the file untouched when it is refused. Other files in the prompts directory (a
``README.md``, notes) get no editor; a note under the directory's name lists them. The next Plan reads the saved file, and its
``llm_request`` events record the new template hash. The pristine defaults are the templates
packaged with the workbench (``workbench/ui/default_prompts/``), so Reset works after any edit.
"""

from __future__ import annotations

from collections.abc import Callable
from importlib import resources
from pathlib import Path
from typing import Any

from workbench.core.errors import WorkbenchError
from workbench.prompts import PromptLibrary, parse_template
from workbench.ui.text import code, escape

Notify = Callable[[Any, str, str, str], None]


def default_template_text(name: str) -> str | None:
    """The packaged default of template ``name`` (``None`` if there is none)."""
    res = resources.files("workbench.ui").joinpath("default_prompts", f"{name}.md")
    return res.read_text(encoding="utf-8") if res.is_file() else None


def default_template_names() -> list[str]:
    root = resources.files("workbench.ui").joinpath("default_prompts")
    return sorted(p.name[:-3] for p in root.iterdir() if p.name.endswith(".md"))


class _Editor:
    def __init__(
        self,
        gui: Any,
        lib: PromptLibrary,
        name: str,
        notify: Notify,
        on_saved: Callable[[str, str], None],
    ) -> None:
        self.lib = lib
        self.name = name
        self.notify = notify
        self.on_saved = on_saved
        try:
            tpl = lib.get(name)
            text, info = tpl.source, self._info(tpl.description, tpl.hash, tpl.placeholders)
        except WorkbenchError as e:
            text = self._read_raw()
            info = f"⚠️ {escape(str(e))}"
        self.info = gui.add_markdown(info)
        self.text = gui.add_text(f"{name}.md", text, multiline=True)
        self.save = gui.add_button(
            "Save", hint="validate and write the template; the next Plan uses it"
        )
        self.revert = gui.add_button("Revert", hint="discard unsaved edits")
        self.reset = gui.add_button(
            "Reset to default", hint="restore the template shipped with the workbench"
        )
        self.save.on_click(self._on_save)
        self.revert.on_click(self._on_revert)
        self.reset.on_click(self._on_reset)

    @staticmethod
    def _info(description: str, digest: str, placeholders: tuple[str, ...]) -> str:
        ph = ", ".join("{" + p + "}" for p in placeholders)
        return f"{escape(description)}  \n<sub>hash `{digest}` · placeholders {escape(ph)}</sub>"

    def _read_raw(self) -> str:
        return self.lib.read_raw(self.name)

    def _write(self, client: Any, text: str, what: str) -> bool:
        try:
            tpl = self.lib.save(self.name, text)
        except WorkbenchError as e:
            self.notify(client, f"{self.name} not saved", str(e), "error")
            return False
        self.info.content = self._info(tpl.description, tpl.hash, tpl.placeholders)
        if self.text.value != tpl.source:
            self.text.value = tpl.source
        self.notify(
            client, f"{self.name} {what}", f"hash {tpl.hash}: the next Plan uses it", "info"
        )
        self.on_saved(self.name, tpl.hash)
        return True

    def _on_save(self, event: Any) -> None:
        self._write(event.client, self.text.value, "saved")

    def _on_revert(self, event: Any) -> None:
        self.text.value = self._read_raw()
        self.notify(event.client, f"{self.name} reverted", "back to the saved file", "info")

    def _on_reset(self, event: Any) -> None:
        default = default_template_text(self.name)
        if default is None:
            self.notify(
                event.client,
                f"{self.name} has no default",
                "no packaged copy of this template",
                "warning",
            )
            return
        self._write(event.client, default, "reset to default")


class PromptsPanel:
    """Builds a tab per template in the current GUI container."""

    def __init__(self, gui: Any, prompts_dir: str | Path | None, notify: Notify) -> None:
        self.lib = PromptLibrary(prompts_dir)
        self.saved: list[tuple[str, str]] = []
        """``(template, hash)`` of every save, newest last."""
        gui.add_markdown(f"<sub>Templates in {code(str(self.lib.directory))}</sub>")
        scan = self.lib.scan()
        self.skipped: tuple[str, ...] = scan.skipped
        """One line per file of the directory that is not a template (shown, not edited)."""
        if scan.skipped:
            notes = "  \n".join(escape(note) for note in scan.skipped)
            gui.add_markdown(f"<sub>ℹ️ Not templates, skipped:  \n{notes}</sub>")
        self.editors: dict[str, _Editor] = {}
        names = list(scan.names) or default_template_names()
        tabs = gui.add_tab_group()
        for name in names:
            with tabs.add_tab(name):
                self.editors[name] = _Editor(gui, self.lib, name, notify, self._saved)

    def _saved(self, name: str, digest: str) -> None:
        self.saved.append((name, digest))


def check_defaults_load() -> list[str]:
    """Every packaged default parses (used by the tests)."""
    out = []
    for name in default_template_names():
        text = default_template_text(name)
        assert text is not None
        out.append(parse_template(text, origin=f"default {name}").name)
    return out
