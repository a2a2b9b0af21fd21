"""The package's shape: no import cycles, and layers that import one way (DESIGN.md §2).

Every module under ``workbench/`` is parsed with ``ast`` (the package itself is never imported),
and every import is collected, including those inside functions, methods and
``if TYPE_CHECKING:`` blocks, because a lazy or type-only import still ties two modules together.
A module may import lower layers and its own package; siblings on one layer may not import each
other; ``planner`` and ``ui`` never reach ``sim``. Scene kinds (``workbench/sim/<kind>/``) are
plug-ins over a shared base: they do not import each other, and the base reaches them only through
``workbench.sim.registry``. A new top-level module fails until it is placed on a layer below, so
the map and the code cannot drift apart. Each test lists every violation at once.
"""

from __future__ import annotations

import ast
import textwrap
from collections import deque
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = "workbench"

LAYERS: dict[str, int] = {
    name: level
    for level, names in enumerate(
        (
            "core",
            "domain",
            "language",
            "sim llm prompts",
            "planner",
            "session",
            "evals ui",
            "cli __main__",
        )
    )
    for name in names.split()
}
"""Top-level modules and packages, lowest layer first: DESIGN.md §2, with the domain's facts
(``domain``: ALFRED's table) and its language (``language``: the readings of instructions) below
the simulator and the models, which both read them."""

PLACED: dict[str, int] = {"console": 0, "gym": 6}
"""Top-level modules DESIGN.md does not name, with their layer: ``console`` (progress lines,
one-line messages, stdout kept clean; the standard library only) sits with core; ``gym`` (the
scenes as Gymnasium environments, over the worlds and the session's goal reading) sits with
``evals`` and ``ui``, another way in from outside."""

TOP = max(LAYERS.values())
FORBIDDEN: dict[tuple[str, str], str] = {
    ("planner", "sim"): "the planner reaches the world only through the protocol in core",
    ("ui", "sim"): "ui never touches pybullet; it talks to the session runner",
}
SIM_REGISTRY = f"{PACKAGE}.sim.registry"


def module_names(root: Path) -> dict[str, Path]:
    """Every module under ``root/workbench`` by dotted name; a package is named by its __init__."""
    found = {}
    for path in sorted((root / PACKAGE).rglob("*.py")):
        parts = list(path.relative_to(root).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        found[".".join(parts)] = path
    return found


def _resolve(name: str, modules: dict[str, Path]) -> str | None:
    """The longest prefix of a dotted name that is a module of the package, if any."""
    parts = name.split(".")
    while parts:
        if (candidate := ".".join(parts)) in modules:
            return candidate
        parts.pop()
    return None


def _from_targets(
    node: ast.ImportFrom, importer: str, modules: dict[str, Path]
) -> list[str | None]:
    """``from X import a, b``: ``X.a`` where that is a module, else ``X`` itself."""
    if node.level:
        base = importer.split(".")
        if modules[importer].name != "__init__.py":
            base.pop()
        base = base[: len(base) - node.level + 1]
        stem = ".".join([*base, node.module] if node.module else base)
    else:
        stem = node.module or ""
    return [
        sub if (sub := f"{stem}.{alias.name}") in modules else _resolve(stem, modules)
        for alias in node.names
    ]


def import_graph(root: Path) -> dict[str, set[str]]:
    """Each module's imports of other modules of the package, wherever in the file they sit."""
    modules = module_names(root)
    graph: dict[str, set[str]] = {}
    for name, path in modules.items():
        edges: set[str] = set()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), filename=str(path))):
            if isinstance(node, ast.Import):
                edges.update(_resolve(alias.name, modules) for alias in node.names)
            elif isinstance(node, ast.ImportFrom):
                edges.update(_from_targets(node, name, modules))
        graph[name] = edges - {None, name}
    return graph


def _reach(start: str, graph: dict[str, set[str]]) -> set[str]:
    seen: set[str] = set()
    todo = [start]
    while todo:
        for nxt in graph[todo.pop()] - seen:
            seen.add(nxt)
            todo.append(nxt)
    return seen


def _path(src: str, dst: str, graph: dict[str, set[str]]) -> list[str]:
    """A shortest import path from ``src`` to ``dst`` (breadth first, so chains stay short)."""
    parent = {src: src}
    queue = deque([src])
    while dst not in parent:
        node = queue.popleft()
        for nxt in sorted(graph[node] - parent.keys()):
            parent[nxt] = node
            queue.append(nxt)
    path = [dst]
    while path[-1] != src:
        path.append(parent[path[-1]])
    return path[::-1]


def find_cycles(graph: dict[str, set[str]]) -> list[str]:
    """For every import that closes a cycle, the shortest such cycle, as ``a -> b -> a``.

    An import ``a -> b`` is on a cycle when ``b`` reaches ``a`` back (both lie in one strongly
    connected component). Listing a cycle per import, not per component, shows every edge to cut.
    """
    reach = {node: _reach(node, graph) for node in graph}
    chains = set()
    for importer, imports in graph.items():
        for imported in (i for i in imports if importer in reach[i]):
            cycle = [importer, *_path(imported, importer, graph)[:-1]]
            first = cycle.index(min(cycle))
            cycle = cycle[first:] + cycle[:first]
            chains.add(" -> ".join([*cycle, cycle[0]]))
    return sorted(chains)


def _top(name: str) -> str | None:
    """The top-level module or package a module belongs to; None for the root package."""
    parts = name.split(".")
    return parts[1] if len(parts) > 1 else None


def unplaced(graph: dict[str, set[str]]) -> list[str]:
    return sorted({_top(name) for name in graph} - {None} - LAYERS.keys() - PLACED.keys())


def _layer_reason(importer: str, imported: str) -> str | None:
    levels = {**LAYERS, **PLACED}
    a, b = _top(importer), _top(imported)
    if b is None or a == b or b not in levels or (a is not None and a not in levels):
        return None
    if a is None and levels[b] > 0:
        return "every module imports the root package, so it may use core only"
    if a is None:
        return None
    if (a, b) in FORBIDDEN:
        return FORBIDDEN[a, b]
    if levels[a] == TOP or levels[b] < levels[a]:
        return None
    if levels[b] == levels[a]:
        return f"{a} and {b} are siblings on layer {levels[a]}"
    return f"{a} (layer {levels[a]}) imports {b} (layer {levels[b]}) above it"


def _kind_reason(importer: str, imported: str, kinds: set[str]) -> str | None:
    def kind(name: str) -> str | None:
        return next((k for k in kinds if name == k or name.startswith(f"{k}.")), None)

    if _top(importer) != "sim" or kind(imported) in (None, kind(importer)):
        return None
    if kind(importer) is not None:
        return "scene kinds are plug-ins and do not import each other"
    if importer != SIM_REGISTRY:
        return f"the shared sim base reaches a scene kind only through {SIM_REGISTRY}"
    return None


def layer_violations(root: Path) -> list[str]:
    """Every import that breaks the layers or the scene-kind rule, as ``a -> b (reason)``."""
    modules = module_names(root)
    kinds = {
        name
        for name, path in modules.items()
        if name.rpartition(".")[0] == f"{PACKAGE}.sim" and path.name == "__init__.py"
    } - {SIM_REGISTRY}
    found = []
    for importer, imports in import_graph(root).items():
        for imported in imports:
            reason = _layer_reason(importer, imported) or _kind_reason(importer, imported, kinds)
            if reason:
                found.append(f"{importer} -> {imported} ({reason})")
    return sorted(found)


def test_every_top_level_module_is_placed_on_a_layer() -> None:
    missing = unplaced(import_graph(ROOT))
    assert not missing, (
        f"top-level modules on no layer: {', '.join(missing)}; add each to PLACED in "
        "tests/test_architecture.py with the layer it belongs to (DESIGN.md §2)"
    )


def test_no_import_cycles() -> None:
    cycles = find_cycles(import_graph(ROOT))
    assert not cycles, "import cycles:\n" + "\n".join(cycles)


def test_layers_import_one_way() -> None:
    violations = layer_violations(ROOT)
    assert not violations, "imports that break DESIGN.md §2:\n" + "\n".join(violations)


def _tree(root: Path, files: dict[str, str]) -> Path:
    """Writes a synthetic ``workbench`` package; every folder on the way gets an __init__."""
    for rel, text in {"__init__.py": "", **files}.items():
        path = root / PACKAGE / rel
        for folder in [path.parent, *path.parent.parents]:
            if folder == root:
                break
            folder.mkdir(parents=True, exist_ok=True)
            (folder / "__init__.py").touch()
        path.write_text(textwrap.dedent(text), encoding="utf-8")
    return root


def test_checker_finds_cycles_through_function_imports_and_package_inits(tmp_path: Path) -> None:
    files = {
        "core/a.py": "from workbench.core import b\n",
        "core/b.py": "def late():\n    from . import a\n",
        "core/c.py": "import workbench.core.a\n",
        "llm/__init__.py": "from .protocol import Chat\n",
        "llm/protocol.py": "from workbench.llm import cache\n",
        "llm/cache.py": "",
        "sim/__init__.py": "from .world import World\n",
        "sim/world.py": "from workbench.sim import VERSION\n",
    }
    assert find_cycles(import_graph(_tree(tmp_path, files))) == [
        "workbench.core.a -> workbench.core.b -> workbench.core.a",
        "workbench.sim -> workbench.sim.world -> workbench.sim",
    ]


def test_checker_resolves_relative_typing_and_method_imports(tmp_path: Path) -> None:
    root = _tree(
        tmp_path,
        {
            "core/types.py": "",
            "sim/world.py": "",
            "sim/__init__.py": "from .world import World\n",
            "planner/loop.py": """\
                from typing import TYPE_CHECKING
                from ..core import types
                from workbench.sim import world, World
                if TYPE_CHECKING:
                    import workbench.core
                class Loop:
                    def run(self):
                        from workbench.prompts import render
            """,
            "prompts.py": "",
        },
    )
    graph = import_graph(root)
    assert graph["workbench.sim"] == {"workbench.sim.world"}
    assert graph["workbench.planner.loop"] == {
        "workbench.core.types",
        "workbench.core",
        "workbench.sim.world",
        "workbench.sim",
        "workbench.prompts",
    }


def _broken(root: Path) -> list[str]:
    """The imports ``layer_violations`` reports, without their reasons."""
    return [line.split(" (")[0] for line in layer_violations(root)]


def test_checker_finds_upward_sibling_and_forbidden_imports(tmp_path: Path) -> None:
    files = {
        "core/types.py": "def f():\n    from workbench.planner import loop\n",
        "planner/loop.py": "from workbench.sim import world\n",
        "sim/world.py": "import workbench.llm.protocol\n",
        "llm/protocol.py": "",
        "ui/app.py": "from workbench.evals.report import x\nimport workbench.sim.world\n",
        "evals/report.py": "",
    }
    root = _tree(tmp_path, files)
    assert _broken(root) == [
        "workbench.core.types -> workbench.planner.loop",
        "workbench.planner.loop -> workbench.sim.world",
        "workbench.sim.world -> workbench.llm.protocol",
        "workbench.ui.app -> workbench.evals.report",
        "workbench.ui.app -> workbench.sim.world",
    ]
    assert "core (layer 0) imports planner (layer 4) above it" in layer_violations(root)[0]


def test_checker_keeps_scene_kinds_apart(tmp_path: Path) -> None:
    files = {
        "sim/__init__.py": "from . import registry\n",
        "sim/registry.py": "from . import household, tabletop\n",
        "sim/household/__init__.py": "from .rooms import Room\n",
        "sim/household/rooms.py": "from workbench.sim.tabletop import robot\n",
        "sim/tabletop/robot.py": "from ..bullet_world import BulletWorld\n",
        "sim/bullet_world.py": "from workbench.sim.household import rooms\n",
    }
    assert _broken(_tree(tmp_path, files)) == [
        "workbench.sim.bullet_world -> workbench.sim.household.rooms",
        "workbench.sim.household.rooms -> workbench.sim.tabletop.robot",
    ]


def test_checker_passes_a_clean_tree_and_flags_an_unplaced_module(tmp_path: Path) -> None:
    files = {
        "core/__init__.py": "from .types import Subgoal\n",
        "core/types.py": "import workbench\n",
        "sim/world.py": "from workbench.core.types import Subgoal\n",
        "planner/loop.py": "from workbench import prompts\nfrom workbench.llm import protocol\n",
        "llm/protocol.py": "from workbench.core import types\n",
        "prompts.py": "",
        "session/runner.py": "from workbench.sim import world\nfrom workbench.planner import loop\n",
        "ui/app.py": "from workbench.session import runner\n",
        "evals/suite.py": "from workbench.session.runner import Runner\n",
        "cli.py": "from workbench.ui import app\nfrom workbench.evals import suite\n",
        "__main__.py": "from workbench.cli import main\n",
    }
    root = _tree(tmp_path / "clean", files)
    graph = import_graph(root)
    assert (find_cycles(graph), layer_violations(root), unplaced(graph)) == ([], [], [])
    messy = _tree(tmp_path / "messy", {**files, "helpers.py": "", "tools/__init__.py": ""})
    assert unplaced(import_graph(messy)) == ["helpers", "tools"]
