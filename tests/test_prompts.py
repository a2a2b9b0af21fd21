"""Prompt templates: every shipped one loads and renders; bad ones are refused clearly."""

from __future__ import annotations

import pytest

from workbench.core.errors import PromptError
from workbench.prompts import REQUIRED_TEMPLATES, PromptLibrary, parse_template

LIB = PromptLibrary()


@pytest.mark.parametrize("name", LIB.names())
def test_every_shipped_template_loads_and_renders(name: str) -> None:
    tpl = LIB.get(name)
    text = tpl.render({p: f"<{p}>" for p in tpl.placeholders})
    for p in tpl.placeholders:
        assert f"<{p}>" in text
    assert len(tpl.hash) == 16


def test_required_templates_are_present() -> None:
    assert set(REQUIRED_TEMPLATES) <= set(LIB.names())


def test_missing_and_unknown_variables_are_errors() -> None:
    tpl = parse_template("---\nname: x\npurpose: tp\nplaceholders: [a, b]\n---\n{a} and {b}\n")
    with pytest.raises(PromptError, match="missing value for b"):
        tpl.render({"a": "1"})
    with pytest.raises(PromptError, match="unknown placeholder c"):
        tpl.render({"a": "1", "b": "2", "c": "3"})
    assert tpl.render({"a": "1", "b": "{2}"}) == "1 and {2}\n"


def test_rendering_executes_nothing() -> None:
    tpl = parse_template("---\nname: x\npurpose: tp\nplaceholders: [a]\n---\n{a} {{literal}}\n")
    assert tpl.render({"a": "{a.__class__}"}) == "{a.__class__} {literal}\n"


@pytest.mark.parametrize(
    "text, match",
    [
        ("no front matter", "missing front matter"),
        ("---\nname: x\npurpose: tp\nplaceholders: [a]\n---\n{b}\n", "used but not declared"),
        ("---\nname: x\npurpose: tp\nplaceholders: [a, b]\n---\n{a}\n", "declared but never used"),
        ("---\nname: x\npurpose: tp\nplaceholders: []\n---\n{a.b}\n", "stray"),
        ("---\nname: x\nplaceholders: []\n---\nhi\n", "purpose"),
        ("---\nname: x\npurpose: tp\nplaceholders: []\nbogus: 1\n---\nhi\n", "bogus"),
        ("---\n: [\n---\nhi\n", "not valid YAML"),
    ],
)
def test_invalid_templates_are_refused(text: str, match: str) -> None:
    with pytest.raises(PromptError, match=match):
        parse_template(text)


def test_save_validates_and_leaves_file_untouched_on_error(tmp_path) -> None:
    for name in LIB.names():
        (tmp_path / f"{name}.md").write_text(LIB.get(name).source)
    lib = PromptLibrary(tmp_path)
    before = (tmp_path / "tp.md").read_text()
    with pytest.raises(PromptError):
        lib.save("tp", before.replace("{qa}", "{quack}"))
    assert (tmp_path / "tp.md").read_text() == before
    edited = before.replace("Nothing else.", "Nothing else, please.")
    new = lib.save("tp", edited)
    assert new.hash != LIB.get("tp").hash
    assert lib.get("tp").hash == new.hash
