"""The planner registry: every planner the workbench can run, by id or by where its code is.

A planner is named in one of three ways, and every command takes any of them
(``--planner``, ``--variant``, the browser's menu):

- a registered id: the built-in variants (``socratic``, ``static``, ``no-std``, ``cot``,
  ``llm-planner``), registered here in code, and every entry point of the group
  ``workbench.planners`` of an installed distribution (``name = "package.module:Factory"``);
- ``package.module:Factory``: an importable module and an attribute of it;
- ``path/to/file.py:Factory``: a Python file, loaded by path (it need not be installed).

A *factory* is what :class:`~workbench.planner.context.PlannerFactory` describes: a planner
class taking a :class:`~workbench.planner.context.PlannerContext`, or any callable that builds
a planner from one. Specs are strings, so a worker process (an evaluation's pool, a Ray task,
a replay) loads the same planner from the config it is given; a file spec is recorded with its
absolute path (:meth:`PlannerRegistry.spec`). Nothing is imported before a planner is asked
for: listing the ids reads the entry points' names only.

A recorded session is data, and reading it runs no code: a replay or a 3D export rebuilds the
recorded planner only when it is a registered id (:meth:`PlannerRegistry.is_registered`); a
session that names a spec is replayed only with a planner the person passes on the command
line.
"""

from __future__ import annotations

import functools
import hashlib
import importlib
import importlib.metadata
import importlib.util
import logging
import sys
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Any

from workbench.core.errors import ConfigError
from workbench.planner.context import PlannerContext, PlannerFactory
from workbench.planner.loop import SocraticLoop
from workbench.planner.protocol import LoopState, Planner
from workbench.planner.variants import VARIANTS, Variant

logger = logging.getLogger(__name__)

ENTRY_POINT_GROUP = "workbench.planners"
"""The entry-point group a distribution declares its planners in."""
SPEC_FORMS = "an id, package.module:Factory or path/to/file.py:Factory"


@dataclass(frozen=True)
class VariantPlanner:
    """A built-in planner: the Socratic loop with one variant's prompts (:data:`VARIANTS`)."""

    variant_id: str

    @property
    def variant(self) -> Variant:
        return VARIANTS.get(self.variant_id)

    @property
    def description(self) -> str:
        return self.variant.description

    @property
    def needs_examples(self) -> bool:
        return self.variant.examples

    def __call__(self, context: PlannerContext) -> SocraticLoop:
        return SocraticLoop.from_context(context, self.variant)


SOCRATIC = VariantPlanner("socratic")
STATIC = VariantPlanner("static")
NO_STD = VariantPlanner("no-std")
COT = VariantPlanner("cot")
LLM_PLANNER = VariantPlanner("llm-planner")


class PlannerRegistry:
    """Planners by id (in code and from entry points) and by spec, each loaded once."""

    def __init__(self, group: str = ENTRY_POINT_GROUP) -> None:
        self.group = group
        self._registered: dict[str, PlannerFactory] = {}
        self._loaded: dict[str, PlannerFactory] = {}

    def register(self, key: str, factory: PlannerFactory) -> PlannerFactory:
        """Register ``factory`` under ``key`` (an id registered twice is an error)."""
        if ":" in key or not key.strip():
            raise ValueError(f"bad planner id {key!r} (an id has no ':' in it)")
        if key in self._registered:
            raise ValueError(f"planner {key!r} is registered twice")
        _check_factory(factory, key)
        self._registered[key] = factory
        return factory

    def _entry_points(self) -> dict[str, importlib.metadata.EntryPoint]:
        found: dict[str, importlib.metadata.EntryPoint] = {}
        for ep in importlib.metadata.entry_points(group=self.group):
            if ep.name in self._registered:
                continue  # the code's registration wins (the built-ins declare both)
            found.setdefault(ep.name, ep)
        return found

    def ids(self) -> list[str]:
        """Every registered id: the code's and the installed entry points' (none is loaded)."""
        return sorted({*self._registered, *self._entry_points()})

    def is_registered(self, name: str) -> bool:
        """Whether ``name`` is a registered id (the code's or an installed entry point's).

        A spec (``package.module:Factory``, ``path/to/file.py:Factory``) never is, however
        often it was loaded: what a recording names is checked with this before anything of
        it is imported (nothing is loaded here either).
        """
        name = name.strip()
        if not name or ":" in name:
            return False
        return name in self._registered or name in self._entry_points()

    def __contains__(self, name: object) -> bool:
        return isinstance(name, str) and (name in self._registered or name in self._loaded)

    def get(self, name: str) -> PlannerFactory:
        """The factory an id or a spec names.

        Raises:
            ConfigError: no such id, module, file or attribute, or what it names is no planner
                (one line, naming what was asked for).
        """
        name = name.strip()
        if name in self._registered:
            return self._registered[name]
        if name in self._loaded:
            return self._loaded[name]
        if ":" in name:
            factory = _load_spec(name)
        else:
            ep = self._entry_points().get(name)
            if ep is None:
                raise ConfigError(
                    f"unknown planner variant {name!r} (known: {', '.join(self.ids())}; "
                    "a planner of your own: --planner package.module:Factory or "
                    "path/to/file.py:Factory)"
                )
            factory = _load_entry_point(ep)
        self._loaded[name] = factory
        return factory

    def spec(self, name: str) -> str:
        """``name`` checked and as it is recorded: a file spec with the file's absolute path."""
        name = name.strip()
        self.get(name)
        target, sep, attr = name.rpartition(":")
        if sep and _is_file(target):
            return f"{Path(target).expanduser().resolve()}:{attr}"
        return name

    def describe(self, name: str) -> str:
        """One line about the planner: its ``description``, or its docstring's first line."""
        factory = self.get(name)
        text = getattr(factory, "description", None) or (factory.__doc__ or "")
        return str(text).strip().splitlines()[0] if str(text).strip() else ""

    def needs_examples(self, name: str) -> bool:
        """Whether the planner reads retrieved examples (``context.examples``)."""
        return bool(getattr(self.get(name), "needs_examples", False))

    def build(self, name: str, context: PlannerContext) -> Planner:
        """The planner ``name`` names, built for one episode.

        Raises:
            ConfigError: what the factory built is not a planner.
        """
        planner = self.get(name)(context)
        missing = [m for m in ("plan", "step") if not callable(getattr(planner, m, None))]
        if missing or not isinstance(getattr(planner, "state", None), LoopState):
            raise ConfigError(
                f"planner {name!r} built a {type(planner).__name__}, which is not a planner "
                "(it needs plan(instruction), step() and a LoopState `state`)"
            )
        return planner


def _is_file(target: str) -> bool:
    return target.endswith(".py") or "/" in target or "\\" in target


def _check_factory(obj: Any, where: str) -> PlannerFactory:
    if isinstance(obj, type):
        missing = [m for m in ("plan", "step") if not callable(getattr(obj, m, None))]
        if missing:
            raise ConfigError(
                f"{where} is the class {obj.__name__}, which is not a planner "
                f"(it has no {' and no '.join(m + '()' for m in missing)})"
            )
        return obj
    if callable(obj) and not isinstance(obj, ModuleType):
        return obj
    raise ConfigError(
        f"{where} is a {type(obj).__name__}, not a planner "
        "(a planner class, or a callable that builds one from a PlannerContext)"
    )


def _load_spec(spec: str) -> PlannerFactory:
    target, _, attr = spec.rpartition(":")
    if not target or not attr:
        raise ConfigError(f"bad planner {spec!r} (give {SPEC_FORMS})")
    module = _load_file(target) if _is_file(target) else _import(target, spec)
    try:
        obj = functools.reduce(getattr, attr.split("."), module)
    except AttributeError:
        raise ConfigError(f"planner {spec!r}: {target} has no {attr!r}") from None
    return _check_factory(obj, f"planner {spec!r}")


def _import(module: str, spec: str) -> ModuleType:
    try:
        return importlib.import_module(module)
    except ModuleNotFoundError as e:
        if e.name and (module == e.name or module.startswith(f"{e.name}.")):
            raise ConfigError(f"planner {spec!r}: no module named {module!r}") from None
        raise ConfigError(f"planner {spec!r}: importing {module} failed ({e})") from None
    except Exception as e:  # noqa: BLE001 - a planner's import error is one line
        raise ConfigError(
            f"planner {spec!r}: importing {module} failed ({e.__class__.__name__}: {e})"
        ) from None


def _load_file(target: str) -> ModuleType:
    """The file's module, executed once per process (however the path is spelled)."""
    path = Path(target).expanduser().resolve()
    if not path.is_file():
        raise ConfigError(f"planner file {target!r} not found")
    name = f"workbench_planner_{path.stem}_{hashlib.sha256(str(path).encode()).hexdigest()[:8]}"
    if name in sys.modules:
        return sys.modules[name]
    loader_spec = importlib.util.spec_from_file_location(name, path)
    if loader_spec is None or loader_spec.loader is None:
        raise ConfigError(f"planner file {target!r} is not a Python module")
    module = importlib.util.module_from_spec(loader_spec)
    sys.modules[name] = module  # dataclasses and pickling look the module up by name
    try:
        loader_spec.loader.exec_module(module)
    except Exception as e:  # noqa: BLE001 - a planner file's error is one line
        del sys.modules[name]
        raise ConfigError(
            f"planner file {target!r} does not load ({e.__class__.__name__}: {e})"
        ) from None
    return module


def _load_entry_point(ep: importlib.metadata.EntryPoint) -> PlannerFactory:
    dist = getattr(ep.dist, "name", None) or "an installed distribution"
    where = f"planner {ep.name!r} (entry point {ep.value!r} of {dist})"
    try:
        obj = ep.load()
    except Exception as e:  # noqa: BLE001 - a broken plug-in is one line
        raise ConfigError(f"{where} does not load ({e.__class__.__name__}: {e})") from None
    return _check_factory(obj, where)


PLANNERS = PlannerRegistry()
"""Every planner: the built-in variants registered here, the rest found on demand."""

for _factory in (SOCRATIC, STATIC, NO_STD, COT, LLM_PLANNER):
    PLANNERS.register(_factory.variant_id, _factory)
