"""Prompt templates as data: Markdown files with a small front matter and named placeholders.

A template file looks like::

    ---
    name: tp
    purpose: tp
    description: Task Planner ...
    placeholders: [instruction, qa, actions, objects, rules]
    ---
    Instruction: {instruction}
    ...

Placeholders are ``{name}`` (lower-case letters, digits and underscores); ``{{`` and ``}}`` are
literal braces. Rendering substitutes strings and nothing else: no attribute access, no format
specs, no code. A template whose body uses a placeholder it does not declare, or declares one
it never uses, does not load; rendering with a missing or an unknown variable is an error.
"""

from __future__ import annotations

import functools
import hashlib
import os
import re
from dataclasses import dataclass
from pathlib import Path

import yaml
from pydantic import BaseModel, ConfigDict, ValidationError

from workbench.core.errors import PromptError
from workbench.core.paths import is_installed_data, shipped_dir

_PLACEHOLDER = re.compile(r"\{\{|\}\}|\{([a-z][a-z0-9_]*)\}|\{|\}")
_FRONT = re.compile(r"\A---\n(.*?)\n---\n?(.*)\Z", re.S)

REQUIRED_TEMPLATES = ("std", "tp", "tp_nostd", "cot", "validity", "feedback", "replan")
"""The templates the planner variants use; a prompt directory must hold all of them."""


def default_prompts_dir() -> Path:
    """``$WORKBENCH_PROMPTS_DIR``, else the templates that ship with the workbench
    (:func:`~workbench.core.paths.shipped_dir`)."""
    env = os.environ.get("WORKBENCH_PROMPTS_DIR")
    return Path(env) if env else shipped_dir("prompts")


class _Front(BaseModel):
    model_config = ConfigDict(extra="forbid")
    name: str
    purpose: str
    description: str = ""
    placeholders: list[str]


@dataclass(frozen=True)
class PromptTemplate:
    """One loaded, validated template."""

    name: str
    purpose: str
    description: str
    placeholders: tuple[str, ...]
    body: str
    source: str
    """The whole file text; its hash identifies the template in sessions."""
    path: Path | None = None

    @property
    def hash(self) -> str:
        return hashlib.sha256(self.source.encode("utf-8")).hexdigest()[:16]

    def render(self, variables: dict[str, str]) -> str:
        """Substitute every placeholder; missing or unknown variables are errors."""
        missing = [p for p in self.placeholders if p not in variables]
        unknown = sorted(set(variables) - set(self.placeholders))
        if missing:
            raise PromptError(f"prompt {self.name!r}: missing value for {', '.join(missing)}")
        if unknown:
            raise PromptError(f"prompt {self.name!r}: unknown placeholder {', '.join(unknown)}")

        def sub(m: re.Match[str]) -> str:
            tok = m.group(0)
            if tok == "{{":
                return "{"
            if tok == "}}":
                return "}"
            return str(variables[m.group(1)])

        return _PLACEHOLDER.sub(sub, self.body)


def parse_template(text: str, origin: str = "<text>", path: Path | None = None) -> PromptTemplate:
    """Parse and validate template text; ``origin`` names it in errors.

    Templates are immutable, so the same text is parsed once per process (an evaluation's
    episodes each load the library)."""
    return _parse(text, origin, path)


@functools.lru_cache(maxsize=256)
def _parse(text: str, origin: str, path: Path | None) -> PromptTemplate:
    m = _FRONT.match(text.replace("\r\n", "\n"))
    if not m:
        raise PromptError(
            f"{origin}: missing front matter (a '---' block with name and placeholders)"
        )
    try:
        meta = yaml.safe_load(m.group(1)) or {}
    except yaml.YAMLError as e:
        raise PromptError(
            f"{origin}: front matter is not valid YAML ({e.__class__.__name__})"
        ) from None
    if not isinstance(meta, dict):
        raise PromptError(f"{origin}: front matter must be a mapping")
    try:
        front = _Front.model_validate(meta)
    except ValidationError as e:
        err = e.errors()[0]
        field = ".".join(str(x) for x in err["loc"]) or "front matter"
        raise PromptError(f"{origin}: front matter field {field!r}: {err['msg']}") from None
    body = m.group(2)
    used: list[str] = []
    for tok in _PLACEHOLDER.finditer(body):
        if tok.group(0) in ("{", "}"):
            line = body.count("\n", 0, tok.start()) + 1
            raise PromptError(
                f"{origin}: stray '{tok.group(0)}' on body line {line} "
                "(placeholders are {name}; write {{ or }} for a literal brace)"
            )
        if tok.group(1):
            used.append(tok.group(1))
    declared = list(front.placeholders)
    undeclared = sorted(set(used) - set(declared))
    unused = [p for p in declared if p not in used]
    if undeclared:
        raise PromptError(f"{origin}: placeholder {{{undeclared[0]}}} is used but not declared")
    if unused:
        raise PromptError(f"{origin}: placeholder {unused[0]!r} is declared but never used")
    return PromptTemplate(
        name=front.name,
        purpose=front.purpose,
        description=front.description,
        placeholders=tuple(declared),
        body=body,
        source=text,
        path=path,
    )


class PromptLibrary:
    """The templates of one directory, read fresh from disk on each :meth:`get`.

    Reading on every call is cheap (a few KB) and means an edited file takes effect at the next
    Plan without restarting anything.
    """

    def __init__(self, directory: Path | str | None = None) -> None:
        self.directory = Path(directory) if directory else default_prompts_dir()

    def path(self, name: str) -> Path:
        if not re.fullmatch(r"[a-z][a-z0-9_]*", name):
            raise PromptError(f"invalid template name {name!r}")
        return self.directory / f"{name}.md"

    def names(self) -> list[str]:
        if not self.directory.is_dir():
            return []
        return sorted(p.stem for p in self.directory.glob("*.md"))

    def get(self, name: str) -> PromptTemplate:
        path = self.path(name)
        try:
            text = path.read_text(encoding="utf-8")
        except FileNotFoundError:
            raise PromptError(f"prompt template {name!r} not found in {self.directory}") from None
        except (OSError, UnicodeDecodeError) as e:
            raise PromptError(f"cannot read prompt {path}: {e.__class__.__name__}") from None
        tpl = parse_template(text, origin=str(path), path=path)
        if tpl.name != name:
            raise PromptError(
                f"{path}: front matter name {tpl.name!r} does not match the file name"
            )
        return tpl

    def copy_to(self, directory: Path | str) -> list[Path]:
        """Copy every template into ``directory`` (created) to edit there; nothing is overwritten.

        Raises:
            PromptError: a template of the same name is already there.
        """
        target = Path(directory)
        names = self.names()
        taken = [n for n in names if (target / f"{n}.md").exists()]
        if taken:
            raise PromptError(f"{target}: already holds {', '.join(f'{n}.md' for n in taken)}")
        target.mkdir(parents=True, exist_ok=True)
        copied = []
        for name in names:
            path = target / f"{name}.md"
            path.write_text(self.path(name).read_text(encoding="utf-8"), encoding="utf-8")
            copied.append(path)
        return copied

    def validate_all(self) -> list[PromptTemplate]:
        """Load every required template (raising the first error)."""
        return [self.get(n) for n in REQUIRED_TEMPLATES]

    def save(self, name: str, text: str) -> PromptTemplate:
        """Validate ``text`` and write it; an invalid template is refused and the file untouched.

        The templates installed inside the package are never written: edit a copy
        (:meth:`copy_to`) given as the prompts directory.
        """
        if is_installed_data(self.directory):
            raise PromptError(
                f"the templates installed with the workbench ({self.directory}) are not edited "
                "in place: copy them (`workbench prompts --copy-to DIR`) and use --prompts-dir DIR"
            )
        tpl = parse_template(text, origin=f"edited {name}")
        if tpl.name != name:
            raise PromptError(f"edited {name}: front matter name must stay {name!r}")
        old = self.get(name) if self.path(name).exists() else None
        if old is not None and set(old.placeholders) != set(tpl.placeholders):
            raise PromptError(
                f"edited {name}: placeholders must stay {', '.join(old.placeholders)}"
            )
        path = self.path(name)
        tmp = path.with_suffix(".md.tmp")
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, path)
        return self.get(name)
