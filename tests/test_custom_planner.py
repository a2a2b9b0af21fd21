"""A planner of one's own, end to end: the example's StepwisePlanner loaded through an installed
distribution's entry point and through ``--planner file.py:Class``, run in the kitchen and on the
tabletop, replayed, evaluated (in worker processes), offered in the browser's Planner menu; and
what is not a planner is one line and exit 2."""

from __future__ import annotations

import json
import shutil
import textwrap
from pathlib import Path

import pytest
import viser
from cli_support import wb as run_cli

from workbench.core.errors import ConfigError
from workbench.planner.api import PLANNERS, LoopState, Planner, PlannerRegistry
from workbench.session.export import load_export

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "04_custom_planner.py"
SPEC = f"{EXAMPLE}:StepwisePlanner"
RELATIVE_SPEC = "examples/04_custom_planner.py:StepwisePlanner"
WASHED = "Put a washed apple in the fridge"
SORT = "Put the red block in the red box and the blue block in the blue box, then close both boxes."


def wb(*args: str, env_path: Path | None = None, cwd: Path = ROOT, timeout: float = 180):
    return run_cli(*args, python_path=env_path, cwd=cwd, timeout=timeout)


@pytest.fixture
def distribution(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """An installed distribution ``byo-planners`` declaring ``stepwise`` in the entry-point group
    (a ``.dist-info`` that ``importlib.metadata`` finds on ``sys.path``)."""
    site = tmp_path / "site"
    site.mkdir()
    shutil.copy(EXAMPLE, site / "byo_stepwise.py")
    info = site / "byo_planners-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: byo-planners\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text(
        "[workbench.planners]\nstepwise = byo_stepwise:StepwisePlanner\n"
    )
    monkeypatch.syspath_prepend(str(site))
    return site


def test_an_entry_point_is_listed_and_loaded(distribution: Path) -> None:
    assert "stepwise" in PLANNERS.ids()
    assert {"socratic", "static", "no-std", "cot", "llm-planner"} <= set(PLANNERS.ids())
    factory = PLANNERS.get("stepwise")
    assert factory.__name__ == "StepwisePlanner"
    assert "Step-wise" in PLANNERS.describe("stepwise")
    assert PLANNERS.spec("stepwise") == "stepwise"


def test_the_entry_point_runs_from_the_command_line(distribution: Path, tmp_path: Path) -> None:
    out = tmp_path / "s"
    p = wb(
        "run", "--planner", "stepwise", "--instruction", WASHED, "--json", "--quiet",
        "--out", str(out), env_path=distribution,
    )  # fmt: skip
    assert p.returncode == 0, p.stderr[-2000:]
    assert json.loads(p.stdout)["success"] is True
    session = load_export(out / "session.json")
    assert session.events[0].config["variant"] == "stepwise"


def test_a_file_planner_runs_in_the_kitchen_and_replays(tmp_path: Path) -> None:
    out = tmp_path / "s"
    p = wb("run", "--planner", RELATIVE_SPEC, "--instruction", WASHED, "--json", "--out", str(out))
    assert p.returncode == 0, p.stderr[-2000:]
    result = json.loads(p.stdout)
    assert result["success"] is True
    assert result["llm_calls"] == len(result["steps"]) + 1, "one question before every step"
    session = load_export(out / "session.json")
    assert session.events[0].config["variant"] == SPEC, "recorded with the file's absolute path"
    templates = {e.template for e in session.events if e.kind == "llm_request"}
    assert templates == {"stepwise_next"}
    transcript = (out / "transcript.md").read_text()
    assert SPEC in transcript and "Put(Apple, Fridge)" in transcript
    # The session names the file; a replay loads it only when the person passes it again.
    refused = wb("replay", str(out), cwd=tmp_path)
    assert refused.returncode == 2, refused.stderr[-2000:]
    assert f"the recorded planner {SPEC!r} is a planner spec" in refused.stderr
    assert "--planner SPEC" in refused.stderr
    replay = wb("replay", str(out), "--json", "--planner", SPEC, cwd=tmp_path)
    assert replay.returncode == 0, replay.stderr[-2000:]
    assert json.loads(replay.stdout)["identical"] is True


def test_a_file_planner_runs_on_the_tabletop(tmp_path: Path) -> None:
    p = wb(
        "run", "--planner", RELATIVE_SPEC, "--scene", "tabletop-ur5e-v1", "--instruction", SORT,
        "--json", "--quiet", "--out", str(tmp_path / "s"),
    )  # fmt: skip
    assert p.returncode == 0, p.stderr[-2000:]
    result = json.loads(p.stdout)
    assert result["success"] is True, result["stop_reason"]
    assert [s["subgoal"]["action"] for s in result["steps"]][-1] == "Close"


def test_a_file_planner_is_scored_by_the_suite_in_worker_processes() -> None:
    p = wb("eval", "suite", "--limit", "3", "--workers", "2", "--planner", RELATIVE_SPEC, "--json")
    assert p.returncode == 0, p.stderr[-2000:]
    report = json.loads(p.stdout)
    assert report["variant"] == SPEC and report["n"] == 3
    assert report["sr"] == 1.0 and report["llm_calls"] > 3


def test_a_file_planner_is_scored_for_plan_accuracy() -> None:
    from workbench.evals.fewshot import default_alfred_dir

    data = default_alfred_dir() / "valid_seen.jsonl"
    if not data.is_file():
        pytest.skip(f"the shared ALFRED data is not at {data} (set WORKBENCH_ALFRED_DIR)")
    args = ("eval", "plans", "--dataset", str(data), "--limit", "5", "--json")
    mine = wb(*args, "--workers", "2", "--planner", RELATIVE_SPEC)
    assert mine.returncode == 0, mine.stderr[-2000:]
    report = json.loads(mine.stdout)
    assert report["variant"] == SPEC and report["n"] == 5 and report["llm_calls"] == 5
    # Its first question is answered as the Task Planner's without self-QA is.
    no_std = json.loads(wb(*args, "--variant", "no-std").stdout)
    assert report["subgoal_acc"] == no_std["subgoal_acc"]


RUN = ["run", "--instruction", WASHED]
NO_MODULE = ("no_such_module:Planner", "no module named 'no_such_module'")


@pytest.mark.parametrize(
    "command, spec, message",
    [
        (RUN, *NO_MODULE),
        (RUN, "examples/04_custom_planner.py:NoSuchPlanner", "has no 'NoSuchPlanner'"),
        (RUN, "examples/no_such_file.py:Planner", "not found"),
        (RUN, "workbench.core.types:Plan", "not a planner"),
        (RUN, "workbench.prompts:REQUIRED_TEMPLATES", "not a planner"),
        (["eval", "suite", "--limit", "1"], *NO_MODULE),
        (["eval", "plans", "--dataset", "none.jsonl"], *NO_MODULE),
        (["eval", "alfred", "--dataset", "none.jsonl"], *NO_MODULE),
        (["serve", "--port", "0"], *NO_MODULE),
    ],
    ids=[
        "run-no-module", "run-no-class", "run-no-file", "run-a-class", "run-a-tuple",
        "eval-suite", "eval-plans", "eval-alfred", "serve",
    ],
)  # fmt: skip
def test_a_bad_planner_is_one_line_and_exit_2(command, spec, message) -> None:
    p = wb(*command, "--planner", spec, timeout=60)
    assert p.returncode == 2, (p.returncode, p.stderr[-2000:])
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], p.stderr
    assert "Traceback" not in p.stderr


def test_variant_and_planner_together_must_agree() -> None:
    p = wb("run", "--variant", "static", "--planner", "cot", "--instruction", WASHED)
    assert p.returncode == 2 and "not both" in p.stderr


def test_a_factory_that_builds_no_planner_is_refused(tmp_path: Path) -> None:
    registry = PlannerRegistry(group="workbench.planners.none")
    registry.register("broken", lambda context: object())
    with pytest.raises(ConfigError, match="not a planner"):
        registry.build("broken", None)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="registered twice"):
        registry.register("broken", lambda context: object())
    source = tmp_path / "planners.py"
    source.write_text(
        textwrap.dedent(
            """
            from workbench.planner.api import LoopState

            class Idle:
                def __init__(self, context):
                    self.state = LoopState(finished=True, completed=True)

                def plan(self, instruction):
                    raise NotImplementedError

                def step(self):
                    return False
            """
        )
    )
    built = registry.build(f"{source}:Idle", None)  # type: ignore[arg-type]
    assert isinstance(built, Planner) and isinstance(built.state, LoopState)


def test_the_planner_menu_offers_every_registered_planner(
    distribution: Path, tmp_path: Path
) -> None:
    from ui_support import wait_for

    from workbench.session.live import LiveConfig, LiveSession
    from workbench.ui.app import WorkbenchApp

    live = LiveSession(
        LiveConfig(sessions_root=tmp_path / "sessions", speed=10.0, variant=PLANNERS.spec(SPEC))
    )
    server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    app = WorkbenchApp(live, server=server)
    live.start()
    try:
        assert live.wait_ready(120)
        menu = app.run_panel.planner
        assert {"socratic", "static", "no-std", "cot", "llm-planner", "stepwise", SPEC} <= set(
            menu.options
        )
        assert menu.value == SPEC
        assert "before each step" in app.run_panel.planner_note.content
        menu.value = "stepwise"
        app.run_panel.instruction.value = WASHED
        app.run_panel.plan_button.value = True
        wait_for(lambda: app.run_panel.status.value == "ready", what="status ready")
        app.run_panel.run_button.value = True
        wait_for(lambda: app.run_panel.status.value in ("succeeded", "failed"), what="the run")
        app.wait_idle()
        assert app.run_panel.status.value == "succeeded", app.run_panel.detail.content
        session = load_export(live.session_dir / "session.json")
        assert session.events[0].config["variant"] == "stepwise"
        # The planner given to serve is the person's choice: its sessions rebuild in 3D with it.
        menu.value = SPEC
        app.run_panel.plan_button.value = True
        wait_for(lambda: app.run_panel.status.value == "ready", what="status ready")
        app.run_panel.run_button.value = True
        wait_for(lambda: app.run_panel.status.value in ("succeeded", "failed"), what="the run")
        app.wait_idle()
        app.sessions.replay_button.value = True
        wait_for(lambda: app.sessions.last_replay is not None, 180, what="the 3D replay")
        assert not any("refused" in title for title, _, _ in app.notices)
    finally:
        live.close()
        app.close()


def test_the_readme_skeleton_runs(run_episode, tmp_path: Path) -> None:
    readme = (ROOT / "README.md").read_text()
    section = readme[readme.index("## Bring your own planner") :]
    start = section.index("from workbench.planner.api import")
    source = tmp_path / "one_shot.py"
    source.write_text(section[start : section.index("```", start)])
    result, runner = run_episode(WASHED, variant=f"{source}:OneShot")
    assert result["success"] is True, result["stop_reason"]
    assert runner.loop is not None and runner.loop.state.llm_calls == 1
