"""Installed like any Python package: the wheel carries its scenes, prompts and ALFRED's floor
plans, and runs anywhere.

The module builds the project as a person's ``pip install`` would, without the network: a source
distribution of a copy of the checkout (so the build writes nothing into the repository), then a
wheel from that sdist (what ``python -m build`` does; ``--no-build-isolation`` uses this
interpreter's setuptools). The wheel goes into a fresh virtual environment made without pip
(``pip --python`` installs into it). That environment reaches the dependencies through one
``.pth`` line naming this interpreter's site-packages: Python adds that folder to ``sys.path``
after the environment's own, and does not process the ``.pth`` files inside it, so an editable
install of the checkout there stays invisible, and ``import workbench`` finds the wheel's copy.

Every command runs from a temporary directory (never the repository) with ``PYTHONPATH`` and the
``WORKBENCH_*`` variables removed.
"""

from __future__ import annotations

import importlib.metadata
import importlib.util
import json
import os
import shutil
import signal
import subprocess
import sys
import sysconfig
import tarfile
import zipfile
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import httpx
import pytest
import yaml

from workbench.prompts import REQUIRED_TEMPLATES
from workbench.sim import SCENES, scenes_dir
from workbench.sim.household.floorplan import LAYOUT_SUFFIXES, floor_plans

pytestmark = pytest.mark.install

ROOT = Path(__file__).resolve().parents[1]
CHILLED = "Put a chilled apple slice on the dining table"
REMOTE = "Put the remote control on the sofa"
NOT_SOURCE = (".git", ".venv", "sessions", ".cache", "__pycache__", "*.egg-info", "build", "dist")
NOT_SOURCE += (".pytest_cache", ".ruff_cache", "artifacts", "reports")


def _cannot_build() -> str | None:
    """Why a wheel cannot be built here without the network, or ``None``."""
    try:
        version = importlib.metadata.version("setuptools")
    except importlib.metadata.PackageNotFoundError:
        return "setuptools is not installed"
    major, minor = (int(p) for p in version.split(".")[:2])
    if (major, minor) < (70, 1) and importlib.util.find_spec("wheel") is None:
        return f"setuptools {version} builds wheels only with the wheel package"
    if importlib.util.find_spec("venv") is None or importlib.util.find_spec("pip") is None:
        return "venv or pip is not available"
    if not (ROOT / "pyproject.toml").is_file():
        return "not running from a checkout"
    return None


@dataclass(frozen=True)
class Installed:
    """The built wheel and a fresh environment it is installed in."""

    wheel: Path
    bin: Path
    env: dict[str, str]
    src: Path
    """The copy of the checkout the wheel was built from."""

    def python(self, code: str, cwd: Path) -> subprocess.CompletedProcess:
        """``python -c CODE`` of the environment, in ``cwd``."""
        return subprocess.run(
            [str(self.bin / "python"), "-c", code],
            capture_output=True,
            text=True,
            env=self.env,
            cwd=cwd,
        )

    def run(self, *args: str, cwd: Path, timeout: float = 180) -> subprocess.CompletedProcess:
        return subprocess.run(
            [str(self.bin / "workbench"), *args],
            capture_output=True,
            text=True,
            timeout=timeout,
            env=self.env,
            cwd=cwd,
        )


def _check(cmd: list[str], cwd: Path) -> None:
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, f"{' '.join(cmd)}\n{p.stdout[-2000:]}\n{p.stderr[-2000:]}"


@pytest.fixture(scope="module")
def installed(tmp_path_factory: pytest.TempPathFactory) -> Installed:
    reason = _cannot_build()
    if reason is not None:
        pytest.skip(f"cannot build the wheel here: {reason}")
    top = tmp_path_factory.mktemp("install")
    src = top / "src"
    shutil.copytree(ROOT, src, ignore=shutil.ignore_patterns(*NOT_SOURCE))
    py = sys.executable
    _check([py, "-c", "from setuptools import build_meta as b; b.build_sdist('../sdist')"], src)
    (sdist,) = (top / "sdist").glob("*.tar.gz")
    with tarfile.open(sdist) as tar:
        tar.extractall(top / "unpacked", filter="data")
    (unpacked,) = (top / "unpacked").iterdir()
    _check(
        [py, "-m", "pip", "wheel", str(unpacked), "--no-deps", "--no-build-isolation"]
        + ["--no-index", "-q", "-w", str(top / "dist")],
        top,
    )
    (wheel,) = (top / "dist").glob("workbench-*.whl")
    venv = top / "venv"
    vpy = fresh_venv(venv)
    _check([py, "-m", "pip", "--python", str(vpy), "install", *PIP_OFFLINE, str(wheel)], top)
    return Installed(wheel=wheel, bin=venv / "bin", env=clean_env(), src=src)


PIP_OFFLINE = ("--no-deps", "--no-index", "--no-build-isolation", "-q")


def fresh_venv(venv: Path) -> Path:
    """A virtual environment without pip whose dependencies are this interpreter's (its python)."""
    _check([sys.executable, "-m", "venv", "--without-pip", str(venv)], venv.parent)
    vpy = venv / "bin" / "python"
    site = subprocess.run(
        [str(vpy), "-c", "import sysconfig; print(sysconfig.get_path('purelib'))"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()
    deps = dict.fromkeys(sysconfig.get_path(k) for k in ("purelib", "platlib"))
    (Path(site) / "_workbench_test_deps.pth").write_text("\n".join(deps) + "\n")
    return vpy


def clean_env() -> dict[str, str]:
    """This environment without ``PYTHONPATH``, the workbench's variables and API keys."""
    drop = ("PYTHONPATH", "OPENAI_API_KEY")
    env = {k: v for k, v in os.environ.items() if k not in drop and not k.startswith("WORKBENCH_")}
    return env | {"PYTHONUNBUFFERED": "1"}


@pytest.fixture
def cwd(tmp_path: Path) -> Path:
    work = tmp_path / "work"
    work.mkdir()
    return work


def shipped_scene_ids() -> list[str]:
    return [sid for sid, entry in SCENES.items() if entry.path is None]


def test_the_wheel_ships_the_scenes_and_prompts_inside_the_package(installed: Installed) -> None:
    names = set(zipfile.ZipFile(installed.wheel).namelist())
    for sid in shipped_scene_ids():
        assert f"workbench/_data/scenes/{SCENES.get(sid).file}.yaml" in names
    assert "workbench/_data/scenes/_template.yaml" in names
    for name in REQUIRED_TEMPLATES:
        assert f"workbench/_data/prompts/{name}.md" in names
    for plan in floor_plans():
        for suffix in LAYOUT_SUFFIXES[:3]:
            assert f"workbench/data/floorplans/{plan}{suffix}" in names, plan + suffix
    for beside in ("LICENSE", "ATTRIBUTION.md"):
        assert f"workbench/data/floorplans/{beside}" in names
    outside = sorted(n for n in names if not n.startswith(("workbench/", "workbench-")))
    assert not outside, outside


def test_the_installed_package_is_the_wheels(installed: Installed, cwd: Path) -> None:
    p = installed.python("import workbench; print(workbench.__file__)", cwd=cwd)
    assert p.returncode == 0, p.stderr
    assert Path(p.stdout.strip()).is_relative_to(installed.bin.parent), p.stdout


def test_run_from_anywhere_writes_its_session_to_the_current_directory(
    installed: Installed, cwd: Path
) -> None:
    p = installed.run("run", "--scene", "kitchen-v1", "--instruction", CHILLED, "--json", cwd=cwd)
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert out["success"] is True
    session = Path(out["session_dir"])
    assert session.parent == cwd / "sessions"
    assert (session / "transcript.md").is_file()
    assert not list(installed.bin.parent.rglob("events.jsonl")), "a session inside the install"


def test_a_floor_plan_builds_and_runs_with_no_alfred_data_installed(
    installed: Installed, cwd: Path
) -> None:
    p = installed.run(
        "run", "--scene", "FloorPlan201", "--instruction", REMOTE, "--json", "--quiet", cwd=cwd
    )
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert out["success"] is True and out["path_length"] > 0
    started = json.loads((Path(out["session_dir"]) / "events.jsonl").read_text().split("\n")[0])
    assert started["config"]["scene"] == "FloorPlan201"
    menu = "from workbench.session.live_items import scene_ids; print(*scene_ids())"
    p = installed.python(menu, cwd=cwd)
    assert p.returncode == 0, p.stderr
    assert [s for s in p.stdout.split() if s.startswith("FloorPlan")] == floor_plans()


def test_scenes_lists_every_shipped_scene(installed: Installed, cwd: Path) -> None:
    p = installed.run("scenes", "--json", cwd=cwd)
    assert p.returncode == 0, p.stderr
    assert [s["id"] for s in json.loads(p.stdout)] == shipped_scene_ids()


def test_a_scene_file_of_ones_own(installed: Installed, cwd: Path) -> None:
    data = yaml.safe_load((scenes_dir() / "kitchen-v1.yaml").read_text(encoding="utf-8"))
    room = cwd / "rooms" / "myroom.yaml"
    room.parent.mkdir()
    room.write_text(yaml.safe_dump({**data, "id": "myroom-v1"}), encoding="utf-8")
    p = installed.run("run", "--scene", str(room), "--instruction", CHILLED, "--json", cwd=cwd)
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert out["success"] is True
    started = json.loads((Path(out["session_dir"]) / "events.jsonl").read_text().split("\n")[0])
    assert started["config"]["scene"] == "myroom-v1"

    data["room"]["width"] = -2
    room.write_text(yaml.safe_dump({**data, "id": "myroom-v1"}), encoding="utf-8")
    p = installed.run("run", "--scene", "rooms/myroom.yaml", "--instruction", CHILLED, cwd=cwd)
    assert p.returncode == 2, p.stderr
    errors = [line for line in p.stderr.splitlines() if line.startswith("error:")]
    assert len(errors) == 1 and "myroom.yaml: field 'room.width'" in errors[0], p.stderr
    assert "Traceback" not in p.stderr


def test_the_shipped_prompts_are_read_and_copied_never_edited_in_place(
    installed: Installed, cwd: Path
) -> None:
    p = installed.run("prompts", "--json", cwd=cwd)
    assert p.returncode == 0, p.stderr
    listing = json.loads(p.stdout)
    assert Path(listing["directory"]).is_relative_to(installed.bin.parent)
    assert set(REQUIRED_TEMPLATES) <= {t["name"] for t in listing["templates"]}
    p = installed.run("prompts", "--copy-to", "mine", cwd=cwd)
    assert p.returncode == 0, p.stderr
    assert sorted(f.stem for f in (cwd / "mine").glob("*.md")) == [
        t["name"] for t in listing["templates"]
    ]
    refuse = (
        "from workbench.prompts import PromptLibrary\n"
        "lib = PromptLibrary()\n"
        "try:\n"
        "    lib.save('tp', lib.get('tp').source)\n"
        "except Exception as e:\n"
        "    print(type(e).__name__, e)\n"
    )
    p = installed.python(refuse, cwd=cwd)
    assert p.stdout.startswith("PromptError") and "--prompts-dir" in p.stdout, p.stdout + p.stderr


@pytest.fixture
def server(installed: Installed, cwd: Path) -> Iterator[subprocess.Popen]:
    proc = subprocess.Popen(
        [str(installed.bin / "workbench"), "serve", "--host", "127.0.0.1", "--port", "0"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=installed.env,
        cwd=cwd,
    )
    try:
        yield proc
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait(timeout=10)


def test_serve_starts_from_the_installed_package(server: subprocess.Popen) -> None:
    url = server.stdout.readline().strip()
    assert url.startswith("http://127.0.0.1:"), (url, server.stderr.read())
    assert httpx.get(url, timeout=10).status_code == 200
    server.send_signal(signal.SIGTERM)
    assert server.wait(timeout=30) == 0
    assert "stopping" in server.stderr.read()


def test_an_editable_install_reads_the_checkouts_folders(installed: Installed, cwd: Path) -> None:
    """What ``make`` does (``pip install -e .``): no copy of the data, the checkout's own."""
    vpy = fresh_venv(cwd.parent / "editable")
    _check(
        [sys.executable, "-m", "pip", "--python", str(vpy), "install", *PIP_OFFLINE]
        + ["-e", str(installed.src)],
        cwd,
    )
    show = "from workbench.core.paths import shipped_dir as d; print(d('scenes'), d('prompts'))"
    p = subprocess.run(
        [str(vpy), "-c", show], capture_output=True, text=True, env=clean_env(), cwd=cwd
    )
    assert p.returncode == 0, p.stderr
    assert p.stdout.split() == [str(installed.src / "scenes"), str(installed.src / "prompts")]
    assert not (installed.src / "workbench" / "_data").exists()
