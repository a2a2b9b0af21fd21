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

A template is small: a file or an edited text over :data:`MAX_TEMPLATE_BYTES` is refused before
anything parses it, and the parsed templates kept for reuse are bounded in number and in bytes.
A prompts directory may hold other Markdown files (a ``README.md``, notes): a file whose name is
no template name, or that has no front matter and is not a template the planner needs, is not
a template; :meth:`PromptLibrary.scan` lists it as skipped, with the reason.
"""

from __future__ import annotations

import hashlib
import logging
import os
import re
import threading
from collections import OrderedDict
from dataclasses import dataclass, field
from pathlib import Path

import yaml
from pydantic import BaseModel, ConfigDict, ValidationError

from workbench.core.errors import PromptError
from workbench.core.paths import is_installed_data, shipped_dir

logger = logging.getLogger(__name__)

MAX_TEMPLATE_BYTES = 64 * 1024
"""Bytes of one template (a file or an edited text); a larger one is refused unparsed."""

PARSE_CACHE_ENTRIES = 64
"""Parsed templates kept for reuse, at most."""

PARSE_CACHE_BYTES = 1024 * 1024
"""Bytes of template text the parsed templates kept for reuse hold, at most."""

_NAME = re.compile(r"[a-z][a-z0-9_]*")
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

    Templates are immutable, so the same text is parsed once while it stays in a small cache
    (an evaluation's episodes each load the library).

    Raises:
        PromptError: the text is over :data:`MAX_TEMPLATE_BYTES` (checked before parsing), or
            it is not a valid template.
    """
    size = len(text.encode("utf-8"))
    if size > MAX_TEMPLATE_BYTES:
        raise _too_large(origin)
    key = (text, origin, path)
    hit = _PARSED.get(key)
    if hit is not None:
        return hit
    tpl = _parse(text, origin, path)
    _PARSED.put(key, tpl, size)
    return tpl


def _too_large(origin: str) -> PromptError:
    return PromptError(f"{origin}: over {MAX_TEMPLATE_BYTES} bytes, too large for a template")


@dataclass
class _ParseCache:
    """Parsed templates by ``(text, origin, path)``, least recently used out first, bounded by
    :data:`PARSE_CACHE_ENTRIES` and :data:`PARSE_CACHE_BYTES`."""

    max_entries: int
    max_bytes: int
    entries: OrderedDict[tuple[str, str, Path | None], tuple[PromptTemplate, int]] = field(
        default_factory=OrderedDict
    )
    held: int = 0
    """Bytes of text the entries hold."""
    lock: threading.Lock = field(default_factory=threading.Lock)

    def get(self, key: tuple[str, str, Path | None]) -> PromptTemplate | None:
        with self.lock:
            entry = self.entries.get(key)
            if entry is None:
                return None
            self.entries.move_to_end(key)
            return entry[0]

    def put(self, key: tuple[str, str, Path | None], tpl: PromptTemplate, size: int) -> None:
        with self.lock:
            if key in self.entries:
                return
            self.entries[key] = (tpl, size)
            self.held += size
            while len(self.entries) > self.max_entries or self.held > self.max_bytes:
                _, (_, dropped) = self.entries.popitem(last=False)
                self.held -= dropped

    def clear(self) -> None:
        with self.lock:
            self.entries.clear()
            self.held = 0


_PARSED = _ParseCache(PARSE_CACHE_ENTRIES, PARSE_CACHE_BYTES)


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


@dataclass(frozen=True)
class PromptScan:
    """What a prompts directory holds: its templates, and the other ``.md`` files skipped."""

    names: tuple[str, ...]
    skipped: tuple[str, ...]
    """One line per skipped file: its name and why it is not a template."""


class PromptLibrary:
    """The templates of one directory, read fresh from disk on each :meth:`get`.

    Reading on every call is cheap (a few KB) and means an edited file takes effect at the next
    Plan without restarting anything. Files in the directory that are not templates are
    skipped (:meth:`scan`), each logged once per library.
    """

    def __init__(self, directory: Path | str | None = None) -> None:
        self.directory = Path(directory) if directory else default_prompts_dir()
        self._noted: set[str] = set()

    def path(self, name: str) -> Path:
        if not isinstance(name, str) or not _NAME.fullmatch(name):
            raise PromptError(f"invalid template name {name!r}")
        return self.directory / f"{name}.md"

    def names(self) -> list[str]:
        return list(self.scan().names)

    def scan(self) -> PromptScan:
        """The templates of the directory, and the ``.md`` files in it that are not templates.

        A file is a template when its stem is a template name and it starts with front matter;
        a template the planner needs (:data:`REQUIRED_TEMPLATES`) is listed even when it does
        not, so that its error shows where it can be fixed.
        """
        if not self.directory.is_dir():
            return PromptScan((), ())
        names: list[str] = []
        skipped: list[str] = []
        for path in sorted(self.directory.glob("*.md")):
            why = _not_a_template(path)
            if why is None:
                names.append(path.stem)
                continue
            note = f"{path.name}: {why}; skipped"
            skipped.append(note)
            if note not in self._noted:
                self._noted.add(note)
                logger.info("prompts in %s: %s", self.directory, note)
        return PromptScan(tuple(names), tuple(skipped))

    def get(self, name: str) -> PromptTemplate:
        path = self.path(name)
        text = read_template_file(path, name, self.directory)
        tpl = parse_template(text, origin=str(path), path=path)
        if tpl.name != name:
            raise PromptError(
                f"{path}: front matter name {tpl.name!r} does not match the file name"
            )
        return tpl

    def read_raw(self, name: str) -> str:
        """The text of template ``name``'s file as it is, valid or not (``""`` when it cannot be
        read or is too large to be a template)."""
        try:
            return read_template_file(self.path(name), name, self.directory)
        except PromptError:
            return ""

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
            text = read_template_file(self.path(name), name, self.directory)
            path.write_text(text, encoding="utf-8")
            copied.append(path)
        return copied

    def validate_all(self) -> list[PromptTemplate]:
        """Load every required template (raising the first error)."""
        return [self.get(n) for n in REQUIRED_TEMPLATES]

    def save(self, name: str, text: str) -> PromptTemplate:
        """Validate ``text`` and write it; an invalid or oversized template is refused and the
        file untouched.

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


def read_template_file(path: Path, name: str, directory: Path) -> str:
    """The text of a template file, refused unread past :data:`MAX_TEMPLATE_BYTES`.

    Raises:
        PromptError: the file is absent, unreadable, not UTF-8 or too large.
    """
    try:
        with path.open("rb") as f:
            data = f.read(MAX_TEMPLATE_BYTES + 1)
    except FileNotFoundError:
        raise PromptError(f"prompt template {name!r} not found in {directory}") from None
    except OSError as e:
        raise PromptError(f"cannot read prompt {path}: {e.__class__.__name__}") from None
    if len(data) > MAX_TEMPLATE_BYTES:
        raise _too_large(str(path))
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise PromptError(f"cannot read prompt {path}: {e.__class__.__name__}") from None


def _not_a_template(path: Path) -> str | None:
    """Why the ``.md`` file ``path`` is not a template, or ``None`` when it is one."""
    if not _NAME.fullmatch(path.stem):
        return "not a template name (lower-case letters, digits and _)"
    if path.stem in REQUIRED_TEMPLATES:
        return None
    try:
        with path.open("rb") as f:
            head = f.read(8)
    except OSError as e:
        return f"unreadable ({e.__class__.__name__})"
    if not head.lstrip(b"\xef\xbb\xbf").startswith(b"---"):
        return "no front matter, not a template"
    return None
