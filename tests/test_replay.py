"""Replay, real endpoints from the command line, cached evaluations, and keys that stay secret.

Sessions are recorded the way a person records them (``workbench run`` in a subprocess), with
the offline reasoner and against the loopback OpenAI-wire server of ``tests/openai_server.py``
(scripted with canned answers: it never reads the prompts' inputs), then replayed with
``workbench replay``.
"""

from __future__ import annotations

import json
import shutil
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from cli_support import wb as run_cli
from openai_server import (
    Behaviour,
    Handler,
    WireServer,
    real_llama_server,
    reply_json,
    serve,
    stream_text,
)

from workbench.core.errors import CancelledError, ConfigError, LLMError
from workbench.llm.protocol import ChatRequest, Message
from workbench.llm.registry import make_model, model_from_config
from workbench.llm.replay import ReplayDivergence, ReplayModel
from workbench.session.export import load_export

REPO = Path(__file__).resolve().parents[1]
CHILLED = "Put a chilled apple slice on the dining table"
MUG = "Put a mug on the dining table"
KEY = "sk-wbtest-REPLAYSECRET-4be19d07c3a5f8e2"

STD_TEXT = (
    "Q1: What are the sub-tasks of the instruction?\n"
    "A1: One sub-task: placing the Mug on the DiningTable.\n"
    "Q2: In which order must the sub-tasks happen?\n"
    "A2: First pick up the Mug; then put it on the DiningTable.\n"
    "Q3: Which object is the target, and where must it end?\n"
    "A3: The Mug; on the DiningTable. Schöne Grüße ☕"
)
TP_TEXT = "1. Pickup(Mug)\n2. Put(Mug, DiningTable)"
VALIDITY_TEXT = (
    "Target visible: yes\nAction feasible: yes\nVerdict: valid\n"
    "Reason: The Mug is in hand and the DiningTable is in view."
)
USAGE = {"prompt_tokens": 400, "completion_tokens": 60, "total_tokens": 460}


def wb(*args: str, env: dict[str, str] | None = None, timeout: float = 180) -> Any:
    return run_cli(*args, env=env, timeout=timeout, cwd=REPO)


def lines(stderr: str) -> list[str]:
    """stderr without pybullet's banner."""
    return [ln for ln in stderr.strip().splitlines() if not ln.startswith("pybullet build time")]


@pytest.fixture
def server() -> Iterator[WireServer]:
    with serve() as wire:
        yield wire


@pytest.fixture(scope="module")
def offline_session(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """An offline session with a failure, VSR (validity and feedback on frames) and a re-plan."""
    out = tmp_path_factory.mktemp("offline") / "s"
    p = wb("run", "--instruction", CHILLED, "--inject", "door_closed", "--out", str(out), "--quiet")
    assert p.returncode == 0, p.stderr[-2000:]
    return out


def calls_of(session: Path) -> list[dict[str, Any]]:
    export = load_export(session)
    return [e.model_dump() for e in export.events if e.kind == "llm_request"]


# --------------------------------------------------------------------------- offline → replay


def test_offline_session_replays_identically(offline_session: Path, tmp_path: Path) -> None:
    p = wb("replay", str(offline_session), "--json", "--out", str(tmp_path / "again"))
    assert p.returncode == 0, p.stderr[-2000:]
    report = json.loads(p.stdout)
    assert report["identical"] is True and report["divergences"] == []
    recorded, replayed = report["recorded"], report["replayed"]
    assert recorded == replayed
    assert recorded["success"] is True and len(recorded["steps"]) > len(recorded["final_plan"]) - 1
    assert any(not ok for _, ok in recorded["steps"]), "the session should contain a failed step"
    assert "identical:" in lines(p.stderr)[-2]
    # The replayed session records how it was answered, and answers came from the recording.
    again = load_export(tmp_path / "again")
    model_cfg = again.config["model"]
    assert model_cfg["provider"] == "replay"
    assert Path(model_cfg["session"]) == offline_session.resolve()
    purposes = [c["purpose"] for c in calls_of(offline_session)]
    assert {"std", "tp", "validity", "feedback", "replan"} <= set(purposes)
    answers = [e for e in again.events if e.kind == "llm_response"]
    assert [a.model for a in answers] == ["replay/offline/socratic-rules-v1"] * len(purposes)
    # session.json and the directory both work, and a replayed session replays too.
    assert wb("replay", str(offline_session / "session.json")).returncode == 0
    assert wb("replay", str(tmp_path / "again")).returncode == 0


def _edited_prompts(tmp_path: Path, name: str) -> Path:
    prompts = tmp_path / "prompts"
    shutil.copytree(REPO / "prompts", prompts)
    path = prompts / f"{name}.md"
    path.write_text(path.read_text() + "\nAnswer carefully.\n")
    return prompts


def test_edited_prompt_diverges_at_the_first_call_that_uses_it(
    offline_session: Path, tmp_path: Path
) -> None:
    recorded = calls_of(offline_session)
    first_replan = next(c["call_id"] for c in recorded if c["purpose"] == "replan")
    prompts = _edited_prompts(tmp_path, "replan")
    p = wb("replay", str(offline_session), "--json", env={"WORKBENCH_PROMPTS_DIR": str(prompts)})
    assert p.returncode == 1, p.stderr[-2000:]
    report = json.loads(p.stdout)
    first = report["first_divergence"]
    assert first["what"] == "call" and first["index"] == first_replan
    assert first["message"].startswith(
        f"replay diverged at call {first_replan} (replan, template 'replan'): the template changed"
    )
    assert "recorded hash" in first["message"]
    assert report["identical"] is False
    # The steps before the re-plan matched; the replay stopped where no answer fitted.
    n = len(report["replayed"]["steps"])
    assert report["replayed"]["steps"] == report["recorded"]["steps"][:n]
    err = lines(p.stderr)
    assert err[0] == f"DIVERGED: {first['message']}"

    # The same with --prompts-dir, on the very first call.
    prompts = _edited_prompts(tmp_path / "std", "std")
    p = wb("replay", str(offline_session), "--prompts-dir", str(prompts))
    assert p.returncode == 1
    assert lines(p.stderr)[0].startswith(
        "DIVERGED: replay diverged at call 1 (std, template 'std'): the template changed"
    )


def test_run_with_the_replay_backend(offline_session: Path, tmp_path: Path) -> None:
    same = ["--instruction", CHILLED, "--inject", "door_closed", "--quiet", "--json"]
    p = wb("run", "--backend", "replay", "--session", str(offline_session), *same)
    assert p.returncode == 0, p.stderr[-2000:]
    assert json.loads(p.stdout)["success"] is True

    other = ["--instruction", "Put a chilled apple slice on the table", "--inject", "door_closed"]
    out = tmp_path / "other"
    p = wb(
        "run", "--backend", "replay", "--session", str(offline_session), *other, "--out", str(out)
    )
    assert p.returncode == 1
    last = lines(p.stderr)[-1]
    assert last.startswith("error: replay diverged at call 1 (std, template 'std'): ")
    assert "input 'instruction' differs" in last and "on the table" in last
    assert (out / "events.jsonl").is_file()


def test_serve_answers_from_a_recording_episode_after_episode(tmp_path: Path) -> None:
    """The browser's live session with ``--backend replay``: each new episode starts over."""
    from workbench.session.live import LiveConfig, LiveSession, Status
    from workbench.session.runner import ModelConfig

    recorded = tmp_path / "recorded"
    assert wb("run", "--instruction", MUG, "--out", str(recorded), "--quiet").returncode == 0
    model = ModelConfig(provider="replay", session=str(recorded))
    live = LiveSession(LiveConfig(sessions_root=tmp_path / "live", speed=10.0, model=model))
    live.start()
    try:
        assert live.wait_ready(120)
        for _ in range(2):
            live.plan(MUG)
            _wait_for(lambda: live.status == Status.READY)
            live.run()
            _wait_for(lambda: live.status in (Status.SUCCEEDED, Status.FAILED))
            assert live.status == Status.SUCCEEDED
    finally:
        live.close()
    sessions = sorted((tmp_path / "live").iterdir())
    assert len(sessions) == 2
    for session in sessions:
        assert load_export(session).config["model"]["provider"] == "replay"
        assert wb("replay", str(session)).returncode == 0


def _wait_for(pred: Any, timeout: float = 90.0) -> None:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if pred():
            return
        time.sleep(0.02)
    raise AssertionError("timed out")


@pytest.mark.parametrize(
    "args, message",
    [
        (["replay", "/nonexistent/session"], "no session at"),
        (["replay", "README.md"], "cannot read session README.md"),
        (["run", "--instruction", MUG, "--backend", "replay"], "replay needs a session"),
        (["run", "--instruction", MUG, "--session", "x"], "--session is for --backend replay"),
    ],
)
def test_bad_replay_input_exits_2(args: list[str], message: str) -> None:
    p = wb(*args)
    assert p.returncode == 2, (p.returncode, p.stderr)
    err = lines(p.stderr)
    assert err and message in err[-1] and "Traceback" not in p.stderr


# --------------------------------------------------------------------------- the provider itself


def _request(purpose: str, template: str, template_hash: str, **inputs: Any) -> ChatRequest:
    return ChatRequest(
        purpose=purpose,
        template=template,
        template_hash=template_hash,
        messages=[Message.text("user", "…")],
        inputs=inputs,
    )


def _recorded(offline_session: Path) -> list[ChatRequest]:
    return [
        _request(c["purpose"], c["template"], c["template_hash"], **c["inputs"])
        for c in calls_of(offline_session)
    ]


def test_replay_model_answers_in_order_and_rewinds(offline_session: Path) -> None:
    model = make_model("replay", session=str(offline_session))
    assert isinstance(model, ReplayModel)
    assert model.name == "replay/offline/socratic-rules-v1"
    assert model_from_config(model.config()).config() == model.config()
    answers = [e for e in load_export(offline_session).events if e.kind == "llm_response"]
    for _ in range(2):
        model.begin_episode()
        for request, answer in zip(_recorded(offline_session), answers, strict=True):
            chunks: list[str] = []
            completion = model.generate(request, on_chunk=chunks.append)
            assert completion.text == answer.text == "".join(chunks)
            assert len(chunks) > 1 or len(answer.text.split()) <= 3
            assert completion.usage.total_tokens == answer.prompt_tokens + answer.completion_tokens
        with pytest.raises(
            ReplayDivergence, match=r"at call \d+ .*the recording has only \d+ calls"
        ):
            model.generate(_recorded(offline_session)[0])


def test_replay_model_names_what_differs(offline_session: Path) -> None:
    model = ReplayModel(offline_session)
    first = _recorded(offline_session)[0]
    with pytest.raises(ReplayDivergence) as info:
        model.generate(first.model_copy(update={"purpose": "tp", "template": "tp"}))
    assert "the recording has a 'std' call (template 'std') here" in str(info.value)
    assert info.value.number == 1 and model.divergence is info.value

    model.begin_episode()
    assert model.divergence is None
    changed = first.model_copy(update={"inputs": {**first.inputs, "rules": "(none)"}})
    with pytest.raises(ReplayDivergence, match=r"call 1 \(std, template 'std'\): input 'rules'"):
        model.generate(changed)

    model.begin_episode()
    fewer = first.model_copy(update={"inputs": {"instruction": first.inputs["instruction"]}})
    with pytest.raises(ReplayDivergence, match="no longer given"):
        model.generate(fewer)

    model.begin_episode()
    cancel = threading.Event()
    cancel.set()
    with pytest.raises(CancelledError):
        model.generate(first, cancel=cancel)

    with pytest.raises(ConfigError, match="recorded with offline/socratic-rules-v1, not openai/x"):
        ReplayModel(offline_session, model="openai/x")
    with pytest.raises(ConfigError, match="no session at"):
        ReplayModel("/nonexistent")


# --------------------------------------------------------------------------- a real HTTP endpoint


def _script(server: WireServer, vision_calls: int = 1) -> None:
    """Canned answers for MUG with a controller glitch at step 2 (std, tp, validity → redo)."""
    pieces = lambda text: [text[i : i + 7] for i in range(0, len(text), 7)]  # noqa: E731
    server.then(stream_text(pieces(STD_TEXT), usage=USAGE, cut=5))
    server.then(stream_text(pieces(TP_TEXT)))  # no usage: estimated
    for _ in range(vision_calls):
        server.then(stream_text(pieces(VALIDITY_TEXT), usage=USAGE, cut=11))


def _run_openai(server: WireServer, out: Path, *extra: str, env: dict | None = None) -> Any:
    return wb(
        "run",
        "--instruction",
        MUG,
        "--inject",
        "controller_glitch@2",
        "--backend",
        "openai",
        "--base-url",
        server.url,
        "--model",
        "gpt-4o-mini",
        "--vision-model",
        "gpt-4o",
        "--temperature",
        "0.2",
        "--max-tokens",
        "300",
        "--out",
        str(out),
        *extra,
        env={"WORKBENCH_API_KEY": KEY, **(env or {})},
    )


def test_openai_session_streams_sends_frames_and_replays_exactly(
    server: WireServer, tmp_path: Path
) -> None:
    _script(server)
    out = tmp_path / "s"
    p = _run_openai(server, out, "--json")
    assert p.returncode == 0, p.stderr[-3000:]
    result = json.loads(p.stdout)
    assert result["success"] is True and result["redos"] == 1 and result["error"] is None

    seen = server.seen
    assert [s.body["model"] for s in seen] == ["gpt-4o-mini", "gpt-4o-mini", "gpt-4o"]
    assert all(s.body["stream"] is True and s.body["max_tokens"] == 300 for s in seen)
    assert all(s.body["temperature"] == 0.2 for s in seen)
    assert all(s.headers["Authorization"] == f"Bearer {KEY}" for s in seen)
    assert all(isinstance(s.body["messages"][0]["content"], str) for s in seen[:2])
    parts = seen[2].body["messages"][0]["content"]
    assert [p["type"] for p in parts] == ["text", "image_url"]
    assert parts[1]["image_url"]["url"].startswith("data:image/jpeg;base64,/9j/")

    export = load_export(out)
    answers = [e for e in export.events if e.kind == "llm_response"]
    assert [a.text for a in answers] == [STD_TEXT, TP_TEXT, VALIDITY_TEXT]
    assert [a.tokens_estimated for a in answers] == [False, True, False]
    assert [a.model for a in answers] == ["openai/gpt-4o-mini"] * 2 + ["openai/gpt-4o"]
    cost = 400 * 0.15 / 1e6 + 60 * 0.60 / 1e6 + 400 * 2.5 / 1e6 + 60 * 10 / 1e6
    assert export.summary["cost_usd"] == pytest.approx(cost + answers[1].cost_usd, abs=1e-6)
    assert result["cost_usd"] == export.summary["cost_usd"]
    assert export.summary["llm_calls"] == 3 and export.summary["tokens"] > 920
    assert export.summary["llm_latency_s"] > 0
    recorded_model = export.config["model"]
    assert recorded_model["provider"] == "openai" and recorded_model["base_url"] == server.url
    assert recorded_model["vision_model"] == "gpt-4o"

    p = wb("replay", str(out), "--json")
    assert p.returncode == 0, p.stderr[-2000:]
    assert json.loads(p.stdout)["identical"] is True
    assert len(server.seen) == 3, "a replay asks no endpoint"
    _assert_no_key(out)


def test_non_streaming_flag(server: WireServer, tmp_path: Path) -> None:
    def whole(text: str) -> Behaviour:
        body = {"choices": [{"index": 0, "message": {"content": text}, "finish_reason": "stop"}]}
        return reply_json(200, body)

    server.then(whole(STD_TEXT), whole(TP_TEXT), whole(VALIDITY_TEXT))
    p = _run_openai(server, tmp_path / "s", "--no-stream", "--quiet")
    assert p.returncode == 0, p.stderr[-2000:]
    assert [s.body["stream"] for s in server.seen] == [False] * 3


def _echo_key(status: int, message: str) -> Behaviour:
    """A server that refuses, and (rudely) echoes the key it was sent."""

    def behave(h: Handler, body: dict) -> None:
        auth = h.headers.get("Authorization", "")
        reply_json(status, {"error": {"message": f"{message} ({auth})", "code": status}})(h, body)

    return behave


@pytest.mark.parametrize(
    "status, message, expected",
    [
        (401, "Incorrect API key provided", "API key rejected by 127.0.0.1:{port} (401)"),
        (404, "The model `gpt-4o-mini` does not exist", "model 'gpt-4o-mini' not found at"),
    ],
)
def test_configuration_errors_exit_2_with_the_session_intact(
    server: WireServer, tmp_path: Path, status: int, message: str, expected: str
) -> None:
    server.default = _echo_key(status, message)
    out = tmp_path / "s"
    p = _run_openai(server, out, "--quiet")
    assert p.returncode == 2, p.stderr[-2000:]
    err = lines(p.stderr)
    assert len(err) == 1, err
    assert err[0].startswith(f"error: {expected.format(port=server.port)}")
    assert f"(session log: {out})" in err[0]
    assert len(server.seen) == 1, "a configuration error is not retried"
    events = [json.loads(line) for line in (out / "events.jsonl").read_text().splitlines()]
    kinds = [e["kind"] for e in events]
    assert kinds[0] == "session_started" and kinds[-1] == "episode_finished"
    assert any(e["kind"] == "notice" and e["level"] == "error" for e in events)
    assert any(e["kind"] == "llm_error" for e in events)
    assert (out / "session.json").is_file() and (out / "transcript.md").is_file()
    _assert_no_key(out)
    # A failed session replays to the same failure.
    assert wb("replay", str(out)).returncode == 0


def test_missing_base_url_exits_2_before_any_session(tmp_path: Path) -> None:
    p = wb("run", "--instruction", MUG, "--backend", "openai", "--model", "m", "--quiet")
    assert p.returncode == 2
    assert lines(p.stderr)[-1].startswith("error: openai needs base_url")


@pytest.mark.parametrize("failure", ["500", "unreachable"])
def test_transient_failures_exit_1_after_retries(
    server: WireServer, tmp_path: Path, failure: str
) -> None:
    server.default = reply_json(503, {"error": {"message": "overloaded"}})
    url = server.url
    if failure == "unreachable":
        import socket

        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            url = f"http://127.0.0.1:{s.getsockname()[1]}/v1"
    out = tmp_path / "s"
    p = wb(
        "run",
        "--instruction",
        MUG,
        "--backend",
        "openai",
        "--base-url",
        url,
        "--model",
        "m",
        "--out",
        str(out),
        "--quiet",
    )
    assert p.returncode == 1, p.stderr[-2000:]
    err = lines(p.stderr)
    assert len(err) == 1, err
    reason = "server error from" if failure == "500" else "endpoint unreachable: 127.0.0.1"
    assert err[0].startswith(f"error: {reason}") and "after 5 attempts" in err[0]
    if failure == "500":
        assert len(server.seen) == 5
    assert (out / "events.jsonl").is_file()


# --------------------------------------------------------------------------- evaluations


def _dataset(tmp_path: Path) -> Path:
    records = [
        {
            "id": f"r{i}",
            "task_type": "Pick",
            "instruction": text,
            "expert_subgoals": [["Pickup", "Mug", None], ["Put", "Mug", "DiningTable"]],
        }
        for i, text in enumerate([MUG, "Place the mug on the dining table"])
    ]
    path = tmp_path / "records.jsonl"
    path.write_text("".join(json.dumps(r) + "\n" for r in records))
    return path


def test_evaluations_cache_remote_answers(server: WireServer, tmp_path: Path) -> None:
    server.default = stream_text([TP_TEXT], usage=USAGE)
    cache = tmp_path / "cache"
    env = {"WORKBENCH_API_KEY": KEY, "WORKBENCH_CACHE_DIR": str(cache)}
    args = ["eval", "plans", "--dataset", str(_dataset(tmp_path)), "--json"]
    remote = ["--backend", "openai", "--base-url", server.url, "--model", "gpt-4o-mini"]

    first = wb(*args, *remote, env=env)
    assert first.returncode == 0, first.stderr[-2000:]
    report = json.loads(first.stdout)
    asked = len(server.seen)
    assert report["llm_calls"] == asked == 4 and report["cached_calls"] == 0
    assert report["cost_usd"] == pytest.approx(4 * (400 * 0.15 + 60 * 0.60) / 1e6)
    assert report["model"]["cache_dir"] == str(cache)
    assert len(list(cache.rglob("*.json"))) == 4

    again = json.loads(wb(*args, *remote, env=env).stdout)
    assert len(server.seen) == asked, "a rerun is answered from the cache"
    assert again["cached_calls"] == 4 and again["cost_usd"] == 0.0
    assert again["subgoal_acc"] == report["subgoal_acc"]

    fresh = json.loads(wb(*args, *remote, "--no-cache", env=env).stdout)
    assert len(server.seen) == 2 * asked and fresh["cached_calls"] == 0
    assert "cache_dir" not in fresh["model"]

    offline = json.loads(wb(*args, env=env).stdout)
    assert offline["cached_calls"] == 0 and "cache_dir" not in offline["model"]
    assert offline["cost_usd"] is None
    _assert_no_key(cache)


def test_eval_stops_at_a_configuration_error(server: WireServer, tmp_path: Path) -> None:
    server.default = _echo_key(401, "no")
    p = wb(
        "eval",
        "plans",
        "--dataset",
        str(_dataset(tmp_path)),
        "--backend",
        "openai",
        "--base-url",
        server.url,
        "--model",
        "m",
        env={"WORKBENCH_API_KEY": KEY, "WORKBENCH_CACHE_DIR": str(tmp_path / "cache")},
    )
    assert p.returncode == 2
    assert lines(p.stderr)[-1].startswith("error: API key rejected by")
    assert len(server.seen) == 1
    assert KEY not in p.stderr + p.stdout


def test_eval_suite_model_config_is_cached_for_remote_models(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from workbench.cli import build_parser
    from workbench.evals.cli import _model_dict
    from workbench.session.model_args import model_config_from_args

    monkeypatch.setenv("WORKBENCH_CACHE_DIR", str(tmp_path))
    remote = ["--backend", "openai", "--base-url", "http://127.0.0.1:1/v1", "--model", "m"]
    parse = build_parser().parse_args
    assert _model_dict(parse(["eval", "suite", *remote]))["cache_dir"] == str(tmp_path)
    assert "cache_dir" not in _model_dict(parse(["eval", "suite", *remote, "--no-cache"]))
    assert "cache_dir" not in _model_dict(parse(["eval", "suite"]))
    assert model_config_from_args(parse(["run", "--instruction", MUG, *remote])).cache_dir is None


# --------------------------------------------------------------------------- secrets


def _assert_no_key(directory: Path) -> None:
    """The key (or any recognisable part of it) is in no file under ``directory``."""
    files = [p for p in directory.rglob("*") if p.is_file()]
    assert files
    for path in files:
        data = path.read_bytes()
        assert KEY.encode() not in data, path
        assert b"REPLAYSECRET" not in data, path


def test_recorded_failure_is_replayed_as_a_failure(tmp_path: Path) -> None:
    from workbench.core.events import LLMFailed, LLMRequest, SessionStarted

    events = [
        SessionStarted(
            seq=1, session_id="f", config={"model": {"provider": "openai", "model": "m"}}
        ),
        LLMRequest(
            seq=2,
            call_id=1,
            purpose="std",
            template="std",
            template_hash="h",
            model="openai/m",
            inputs={},
        ),
        LLMFailed(seq=3, call_id=1, purpose="std", error="endpoint unreachable: 127.0.0.1:9"),
    ]
    (tmp_path / "events.jsonl").write_text("".join(e.model_dump_json() + "\n" for e in events))
    model = ReplayModel(tmp_path)
    assert model.name == "replay/openai/m"
    with pytest.raises(LLMError, match="^endpoint unreachable: 127.0.0.1:9$"):
        model.generate(_request("std", "std", "h"))


# --------------------------------------------------------------------------- a real model server


@pytest.fixture(scope="module")
def llama() -> Iterator[str]:
    with real_llama_server() as url:
        yield url


@pytest.mark.integration
def test_run_against_a_real_llama_server_and_replay(llama: str, tmp_path: Path) -> None:
    """``workbench run`` over real HTTP to llama.cpp (a 135M model: the plan may well be bad).

    What must hold is the protocol: the calls stream, report real usage, are recorded; the run
    ends with exit 0 or 1 (never a configuration error), one line when the model's output or a
    refused image stops it; and the recorded session replays exactly.
    """
    out = tmp_path / "s"
    p = wb(
        "run",
        "--instruction",
        MUG,
        "--backend",
        "openai",
        "--base-url",
        llama,
        "--model",
        "smollm2",
        "--max-tokens",
        "160",
        "--out",
        str(out),
        "--json",
    )
    assert p.returncode in (0, 1), p.stderr[-2000:]
    assert "Traceback" not in p.stderr
    result = json.loads(p.stdout)
    export = load_export(out)
    answers = [e for e in export.events if e.kind == "llm_response"]
    assert answers and all(not a.tokens_estimated and a.completion_tokens > 0 for a in answers)
    assert all(a.model == "openai/smollm2" for a in answers)
    if result["error"]:
        assert lines(p.stderr)[-1].startswith("error: ")
    p = wb("replay", str(out), "--json")
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    assert json.loads(p.stdout)["identical"] is True
