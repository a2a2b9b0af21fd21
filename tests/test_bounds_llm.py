"""Bounds on what an endpoint, a report or a prompt file can make the workbench hold or show.

The endpoints are the real loopback server of ``tests/openai_server.py``, scripted to stream
without end, trickle, stall, or answer under a model name another server also uses.
"""

from __future__ import annotations

import gzip
import json
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from openai_server import (
    Handler,
    WireServer,
    completion_json,
    endless_json,
    endless_stream,
    hang,
    reply_json,
    serve,
    stream_text,
    trickle,
)

from workbench.core.errors import LLMConfigError, LLMError
from workbench.core.redact import redact_url, redact_urls
from workbench.llm.cache import CachedModel
from workbench.llm.openai_provider import (
    DEFAULT_MAX_TOKENS,
    MAX_RESPONSE_BYTES,
    TOTAL_TIMEOUT_S,
    OpenAIProvider,
)
from workbench.llm.protocol import ChatRequest, Message

SECRET = "hunter2-DISTINCTIVE-9c1e"


@pytest.fixture
def server() -> Iterator[WireServer]:
    with serve() as wire:
        yield wire


def req(text: str = "Hello", **kw: Any) -> ChatRequest:
    return ChatRequest(
        purpose="std",
        template="std",
        template_hash="abc123",
        messages=[Message.text("user", text)],
        **kw,
    )


def provider(server: WireServer, url: str | None = None, **kw: Any) -> OpenAIProvider:
    kw.setdefault("model", "test-model")
    kw.setdefault("backoff_base", 0.001)
    kw.setdefault("backoff_max", 0.05)
    kw.setdefault("read_timeout", 30.0)
    kw.setdefault("connect_timeout", 5.0)
    kw.setdefault("total_timeout", 30.0)
    client = OpenAIProvider(url or server.url, **kw)
    server.clients.append(client)
    return client


def fails(model: OpenAIProvider, request: ChatRequest | None = None) -> tuple[str, float]:
    """The one-line message of the LLMError ``model`` raises, and how long the call took."""
    start = time.monotonic()
    with pytest.raises(LLMError) as info:
        model.generate(request or req())
    message = str(info.value)
    assert "\n" not in message
    return message, time.monotonic() - start


# --------------------------------------------------------------------------- response size


def test_the_defaults_are_named_and_used() -> None:
    model = OpenAIProvider("http://127.0.0.1:1/v1", model="m")
    assert (MAX_RESPONSE_BYTES, TOTAL_TIMEOUT_S, DEFAULT_MAX_TOKENS) == (4 << 20, 300.0, 1024)
    assert (model.max_response_bytes, model.total_timeout) == (MAX_RESPONSE_BYTES, 300.0)


def test_an_endless_stream_stops_at_the_default_cap(server: WireServer) -> None:
    server.then(endless_stream)
    chunks: list[str] = []
    model = provider(server)
    start = time.monotonic()
    with pytest.raises(LLMError) as info:
        model.generate(req(), on_chunk=chunks.append)
    assert time.monotonic() - start < 30
    assert str(info.value) == (
        f"response from {server.host} exceeds {MAX_RESPONSE_BYTES} bytes "
        "(max_response_bytes); connection closed"
    )
    assert sum(len(c) for c in chunks) <= MAX_RESPONSE_BYTES
    assert server.dropped.wait(10), "the connection was left open"


def test_an_endless_json_body_stops_at_the_cap(server: WireServer) -> None:
    server.then(endless_json)
    message, took = fails(provider(server, stream=False, max_response_bytes=256 * 1024))
    assert message.startswith(f"response from {server.host} exceeds 262144 bytes")
    assert took < 30
    assert server.dropped.wait(10)
    assert len(server.seen) == 1, "an answer over the cap is not asked for again"


def test_an_answer_within_the_cap_is_read_whole(server: WireServer) -> None:
    text = "word " * 2000
    server.then(stream_text([text]))
    assert provider(server, max_response_bytes=64 * 1024).generate(req()).text == text


def test_a_compressed_body_is_refused(server: WireServer) -> None:
    def gzipped(h: Handler, _body: dict) -> None:
        data = gzip.compress(json.dumps(completion_json("x" * 100_000)).encode())
        h.send_response(200)
        h.send_header("Content-Type", "application/json")
        h.send_header("Content-Encoding", "gzip")
        h.send_header("Content-Length", str(len(data)))
        h.end_headers()
        h.wfile.write(data)

    server.then(gzipped)
    message, _ = fails(provider(server, stream=False))
    assert (
        message
        == f"malformed response from {server.host}: compressed body (gzip) although none was asked"
    )
    assert server.seen[0].headers["Accept-Encoding"] == "identity"


def test_bad_bounds_are_config_errors() -> None:
    with pytest.raises(LLMConfigError, match="max_response_bytes must be a positive integer"):
        OpenAIProvider("http://127.0.0.1:1/v1", model="m", max_response_bytes=0)
    with pytest.raises(LLMConfigError, match="total_timeout must be a positive number"):
        OpenAIProvider("http://127.0.0.1:1/v1", model="m", total_timeout=0)


# --------------------------------------------------------------------------- total time


def test_a_trickling_stream_stops_at_the_total_timeout(server: WireServer) -> None:
    server.then(trickle(0.1))
    message, took = fails(provider(server, total_timeout=1.0))
    assert message == (
        f"no complete answer from {server.host} within 1s (total_timeout); connection closed"
    )
    assert took < 30
    assert server.dropped.wait(10)


def test_a_silent_server_stops_at_the_total_timeout(server: WireServer) -> None:
    server.then(hang)
    message, took = fails(provider(server, total_timeout=1.0, read_timeout=60.0))
    assert message.startswith(f"no complete answer from {server.host} within 1s")
    assert took < 30


def test_retries_stop_at_the_total_timeout(server: WireServer) -> None:
    server.default = reply_json(503, {"error": {"message": "busy"}})
    model = provider(server, total_timeout=1.0, max_retries=1000, backoff_base=0.05)
    message, took = fails(model)
    assert message.startswith(f"server error from {server.host} (503): busy; no time left")
    assert "total_timeout" in message
    assert took < 30


# --------------------------------------------------------------------------- max_tokens


def test_max_tokens_is_sent_by_default_and_overridable(server: WireServer) -> None:
    from workbench.session.runner import ModelConfig, build_model

    server.default = stream_text(["ok"])
    provider(server).generate(req())
    provider(server).generate(req(max_tokens=64))
    provider(server, max_tokens=16).generate(req(max_tokens=64))
    configured = build_model(
        ModelConfig(provider="openai", base_url=server.url, model="m", max_tokens=7)
    )
    server.clients.append(configured)
    configured.generate(req())
    assert [s.body["max_tokens"] for s in server.seen] == [DEFAULT_MAX_TOKENS, 64, 16, 7]


# --------------------------------------------------------------------------- the cache key


def test_two_endpoints_with_one_model_name_do_not_share_answers(tmp_path: Path) -> None:
    with serve() as first, serve() as second:
        first.default = stream_text(["from the first"])
        second.default = stream_text(["from the second"])
        a = CachedModel(provider(first, model="same"), tmp_path)
        b = CachedModel(provider(second, model="same"), tmp_path)
        assert a.generate(req()).text == "from the first"
        answer = b.generate(req())
        assert (answer.text, answer.cached) == ("from the second", False)
        assert b.generate(req()).cached
        assert len(first.seen) == len(second.seen) == 1


# --------------------------------------------------------------------------- redaction


@pytest.mark.parametrize(
    ("url", "shown"),
    [
        (f"http://user:{SECRET}@host:8000/v1", "http://host:8000/v1"),
        (f"https://{SECRET}@host/v1", "https://host/v1"),
        (f"http://host/v1?api_key={SECRET}&x=1", "http://host/v1?api_key=***&x=1"),
        (f"http://host/v1?key={SECRET}", "http://host/v1?key=***"),
        (f"http://host/v1?token={SECRET}", "http://host/v1?token=***"),
        (f"http://host/v1?access_token={SECRET}", "http://host/v1?access_token=***"),
        (f"http://u:{SECRET}@host:bad/v1?key=1", "http://host:bad/v1"),
        ("http://127.0.0.1:8000/v1", "http://127.0.0.1:8000/v1"),
        ("not a url", "not a url"),
    ],
)
def test_redact_url(url: str, shown: str) -> None:
    assert redact_url(url) == shown


def test_redact_urls_reaches_into_reports_and_text() -> None:
    report = {
        "model": {"base_url": f"http://u:{SECRET}@h/v1"},
        "rows": [f"called http://h/v1?token={SECRET} twice", 3, None],
        "pair": ("x", f"http://h/?api_key={SECRET}"),
    }
    assert SECRET not in json.dumps(redact_urls(report))
    assert SECRET in json.dumps(report), "the input is left as it was"


def test_the_provider_shows_no_credentials_and_sends_them(server: WireServer) -> None:
    url = f"http://user:{SECRET}@{server.host}/v1?api_key={SECRET}"
    server.then(reply_json(401, {"error": {"message": f"bad key {SECRET}"}}))
    model = provider(server, url=url, api_key="")
    message, _ = fails(model)
    assert SECRET not in message
    assert SECRET not in repr(model) and SECRET not in json.dumps(model.config())
    assert model.config()["base_url"] == f"http://{server.host}/v1?api_key=***"
    assert server.seen[0].path == f"/v1/chat/completions?api_key={SECRET}"


def test_eval_reports_and_configs_show_no_credentials(tmp_path: Path) -> None:
    from workbench.evals.plans import PlanEvalConfig, build_report
    from workbench.evals.report import markdown, summary, write_report
    from workbench.evals.suite import SuiteEvalConfig, build_suite_report

    model = {
        "provider": "openai",
        "model": "m",
        "base_url": f"http://user:{SECRET}@127.0.0.1:8000/v1?token={SECRET}",
    }
    reports = [
        build_suite_report([], SuiteEvalConfig(model=model), 0.0),
        build_report([], PlanEvalConfig(model=model), 0.0),
    ]
    for n, report in enumerate(reports):
        assert report["model"]["base_url"] == "http://127.0.0.1:8000/v1?token=***"
        written = write_report(report, tmp_path / str(n))
        shown = [json.dumps(summary(report)), markdown(report)]
        shown += [p.read_text(encoding="utf-8") for p in written if p.suffix != ".png"]
        assert all(SECRET not in text for text in shown)
    assert reports[0]["config"]["model"]["base_url"] == "http://127.0.0.1:8000/v1?token=***"


def test_sessions_show_no_credentials(server: WireServer, kitchen: Any, tmp_path: Path) -> None:
    from workbench.session.runner import EpisodeConfig, EpisodeRunner, ModelConfig

    url = f"http://user:{SECRET}@{server.host}/v1?api_key={SECRET}"
    server.default = reply_json(400, {"error": {"message": "no plans today"}})
    model = provider(server, url=url, max_retries=0)
    cfg = EpisodeConfig(
        instruction="Put the apple in the fridge.",
        model=ModelConfig(provider="openai", model="test-model", base_url=url),
    )
    result = EpisodeRunner(cfg, world=kitchen, model=model, session_dir=tmp_path / "s").run()
    assert "no plans today" in result["stop_reason"]
    files = ["events.jsonl", "session.json", "transcript.md"]
    for name in files:
        assert SECRET not in (tmp_path / "s" / name).read_text(encoding="utf-8"), name
    started = json.loads((tmp_path / "s" / "session.json").read_text())["config"]
    assert started["model"]["base_url"] == f"http://{server.host}/v1?api_key=***"
    assert server.seen[0].path.endswith(f"?api_key={SECRET}"), "the request keeps the key"


# --------------------------------------------------------------------------- prompt templates

TEMPLATE = "---\nname: {name}\npurpose: tp\nplaceholders: [a]\n---\n{body}{{a}}\n"


def test_an_oversized_template_is_refused_before_parsing(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from workbench import prompts
    from workbench.core.errors import PromptError

    def no_parsing(*_: Any) -> None:
        raise AssertionError("parsed")

    monkeypatch.setattr(prompts.yaml, "safe_load", no_parsing)
    huge = TEMPLATE.format(name="big", body="x" * prompts.MAX_TEMPLATE_BYTES)
    with pytest.raises(PromptError) as info:
        prompts.parse_template(huge, origin="edited big")
    assert str(info.value) == "edited big: over 65536 bytes, too large for a template"
    (tmp_path / "big.md").write_text(huge)
    lib = prompts.PromptLibrary(tmp_path)
    with pytest.raises(PromptError, match="too large for a template"):
        lib.get("big")
    with pytest.raises(PromptError, match="too large for a template"):
        lib.save("big", huge)
    assert (tmp_path / "big.md").read_text() == huge, "a refused save leaves the file"
    assert lib.read_raw("big") == ""


def test_the_parse_cache_is_bounded_in_entries_and_bytes() -> None:
    from workbench import prompts

    cache = prompts._PARSED
    for i in range(3 * prompts.PARSE_CACHE_ENTRIES):
        prompts.parse_template(TEMPLATE.format(name="t", body=f"{i} " + "y" * 40_000))
    assert len(cache.entries) <= prompts.PARSE_CACHE_ENTRIES
    assert cache.held <= prompts.PARSE_CACHE_BYTES
    assert sum(len(text) for text, _, _ in cache.entries) <= prompts.PARSE_CACHE_BYTES
    small = TEMPLATE.format(name="s", body="")
    assert prompts.parse_template(small) is prompts.parse_template(small), "still a cache"


def test_stray_files_in_the_prompts_dir_are_skipped_with_a_note(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    from workbench.prompts import PromptLibrary

    shipped = PromptLibrary()
    shipped.copy_to(tmp_path)
    (tmp_path / "README.md").write_text("# My prompts\n\nNotes about {these} templates.\n")
    (tmp_path / "notes.md").write_text("Ideas: {x.__class__}\n")
    lib = PromptLibrary(tmp_path)
    with caplog.at_level("INFO", logger="workbench.prompts"):
        scan = lib.scan()
        lib.scan()
    assert list(scan.names) == shipped.names()
    assert [note.split(":")[0] for note in scan.skipped] == ["README.md", "notes.md"]
    noted = [r.getMessage() for r in caplog.records if "skipped" in r.getMessage()]
    assert len(noted) == 2, "one note per file"
    assert lib.names() == shipped.names()
    lib.validate_all()
    assert len(lib.copy_to(tmp_path / "copy")) == len(shipped.names())


def test_a_broken_required_template_is_still_listed(tmp_path: Path) -> None:
    from workbench.prompts import PromptLibrary

    (tmp_path / "tp.md").write_text("lost its front matter {instruction}\n")
    assert PromptLibrary(tmp_path).scan().names == ("tp",)


def test_the_prompts_panel_and_listing_survive_a_readme(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import viser

    from workbench.cli import main
    from workbench.prompts import PromptLibrary
    from workbench.ui.prompts_panel import PromptsPanel

    PromptLibrary().copy_to(tmp_path)
    (tmp_path / "README.md").write_text("# Our prompts\n")
    server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    try:
        panel = PromptsPanel(server.gui, tmp_path, lambda *_: None)
    finally:
        server.stop()
    assert "README" not in panel.editors and set(panel.editors) == set(PromptLibrary().names())
    assert panel.skipped == (
        "README.md: not a template name (lower-case letters, digits and _); skipped",
    )
    capsys.readouterr()
    assert main(["prompts", "--prompts-dir", str(tmp_path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["skipped"] == list(panel.skipped)
    assert main(["prompts", "--prompts-dir", str(tmp_path)]) == 0
    assert "(skipped) README.md" in capsys.readouterr().out
