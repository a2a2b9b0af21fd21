"""The openai provider against a scripted OpenAI-wire-format server on a real loopback socket.

Nothing in httpx is mocked: the server (``tests/openai_server.py``) is a real HTTP/1.1 server
(chunked transfer encoding, keep-alive) whose answers each test scripts, byte by byte where it
matters.
"""

from __future__ import annotations

import contextlib
import json
import logging
import socket
import threading
import time
import traceback
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import pytest
from openai_server import (
    Behaviour,
    Handler,
    WireServer,
    completion_json,
    event,
    hang,
    real_llama_server,
    reply_json,
    serve,
    stream_bytes,
    stream_text,
)

from workbench.core.errors import CancelledError, ConfigError, LLMConfigError, LLMError
from workbench.core.types import Detection
from workbench.llm.cache import CachedModel
from workbench.llm.openai_provider import OpenAIProvider
from workbench.llm.pricing import DEFAULT_PRICES, cost_usd, price_table
from workbench.llm.protocol import ChatRequest, ImagePart, Message, TextPart, Usage
from workbench.llm.registry import PROVIDERS, make_model, model_from_config

FAKE_KEY = "sk-wbtest-DISTINCTIVE-7f3a9c2e51d84b06"

# --------------------------------------------------------------------------- the server


@pytest.fixture
def server() -> Iterator[WireServer]:
    with serve() as wire:
        yield wire


# --------------------------------------------------------------------------- helpers


def req(text: str = "Hello", **kw: Any) -> ChatRequest:
    return ChatRequest(
        purpose="std",
        template="std",
        template_hash="abc123",
        messages=[Message.text("system", "You are a planner."), Message.text("user", text)],
        **kw,
    )


def provider(server: WireServer, **kw: Any) -> OpenAIProvider:
    kw.setdefault("model", "test-model")
    kw.setdefault("backoff_base", 0.001)
    kw.setdefault("backoff_max", 0.05)
    kw.setdefault("read_timeout", 5.0)
    kw.setdefault("connect_timeout", 2.0)
    client = OpenAIProvider(server.url, **kw)
    server.clients.append(client)
    return client


USAGE = {"prompt_tokens": 21, "completion_tokens": 7, "total_tokens": 28}
UNICODE_TEXT = ["Schö", "ne Grü", "ße 🤖 ", "日本語", " naïve café — ", "done."]


# --------------------------------------------------------------------------- streaming


def test_stream_split_inside_words_and_utf8_characters(server: WireServer) -> None:
    """Pieces of 1..3 bytes cut every multi-byte character apart; text arrives intact."""
    for cut in (1, 2, 3):
        server.then(stream_text(UNICODE_TEXT, usage=USAGE, cut=cut))
    model = provider(server)
    for _ in range(3):
        chunks: list[str] = []
        completion = model.generate(req(), on_chunk=chunks.append)
        assert completion.text == "".join(UNICODE_TEXT)
        assert chunks == UNICODE_TEXT
        assert completion.usage == Usage(prompt_tokens=21, completion_tokens=7)
        assert completion.model == "openai/test-model"
        assert completion.latency_s > 0
    body = server.seen[0].body
    assert body["stream"] is True
    assert body["stream_options"] == {"include_usage": True}
    assert body["model"] == "test-model"
    assert body["messages"][1] == {"role": "user", "content": "Hello"}


def test_chunks_are_forwarded_as_they_arrive(server: WireServer) -> None:
    """The server waits for the client to have seen chunk 1 before it sends chunk 2."""
    got_first = threading.Event()
    handed_over: list[bool] = []

    def behave(h: Handler, _body: dict) -> None:
        h.start_chunked()
        h.chunk(event("first "))
        handed_over.append(got_first.wait(3))
        h.chunk(event("second") + event(finish="stop") + b"data: [DONE]\n\n")
        h.end_chunked()

    server.then(behave)
    chunks: list[str] = []

    def on_chunk(text: str) -> None:
        chunks.append(text)
        got_first.set()

    assert provider(server).generate(req(), on_chunk=on_chunk).text == "first second"
    assert handed_over == [True]
    assert chunks == ["first ", "second"]


def test_usage_absent_is_estimated(server: WireServer) -> None:
    server.then(stream_text(["a" * 40]))
    completion = provider(server).generate(req("x" * 80))
    assert completion.usage.estimated
    assert completion.usage.completion_tokens == 10
    assert completion.usage.prompt_tokens > 20


def test_crlf_comments_and_multiline_data(server: WireServer) -> None:
    body = (
        b": keep-alive\r\n\r\n"
        b'event: message\r\ndata: {"choices":[{"index":0,\r\ndata: "delta":{"content":"Hi"}}]}\r\n\r\n'
        b'data: {"choices":[{"index":0,"delta":{"content":" there"},"finish_reason":"stop"}]}\r\n\r\n'
        b"data: [DONE]\r\n\r\n"
    )
    server.then(stream_bytes(body, cut=5))
    assert provider(server).generate(req()).text == "Hi there"


def test_non_streaming(server: WireServer) -> None:
    server.then(reply_json(200, completion_json("plan: 1. Pickup(Apple)", USAGE)))
    server.then(reply_json(200, completion_json("no usage")))
    model = provider(server, stream=False)
    chunks: list[str] = []
    completion = model.generate(req(), on_chunk=chunks.append)
    assert completion.text == "plan: 1. Pickup(Apple)"
    assert chunks == [completion.text]
    assert completion.usage == Usage(prompt_tokens=21, completion_tokens=7)
    assert server.seen[0].body["stream"] is False
    assert "stream_options" not in server.seen[0].body
    assert server.seen[0].headers["Accept"] == "application/json"
    assert model.generate(req()).usage.estimated


def test_stream_request_answered_with_plain_json(server: WireServer) -> None:
    server.then(reply_json(200, completion_json("json anyway", USAGE)))
    chunks: list[str] = []
    completion = provider(server).generate(req(), on_chunk=chunks.append)
    assert (completion.text, chunks) == ("json anyway", ["json anyway"])
    assert not completion.usage.estimated


def test_keep_alive_reuses_the_connection(server: WireServer) -> None:
    server.then(stream_text(["one"]), stream_text(["two"]), stream_text(["three"]))
    model = provider(server)
    for _ in range(3):
        model.generate(req())
    assert len({s.client_port for s in server.seen}) == 1


def test_images_sent_as_data_urls_without_detections(server: WireServer) -> None:
    server.then(stream_text(["visible"]))
    detection = Detection(type="Apple", instance="Apple_1", bbox=(1, 2, 3, 4), pixels=9)
    request = ChatRequest(
        purpose="validity",
        template="validity",
        template_hash="h",
        vision=True,
        messages=[
            Message(
                role="user",
                content=[
                    TextPart(text="Is the apple visible?"),
                    ImagePart(jpeg_b64="/9j/4AAQSkZJRgABAQ==", detections=[detection]),
                ],
            )
        ],
    )
    completion = provider(server, vision_model="vision-model").generate(request)
    assert completion.model == "openai/vision-model"
    seen = server.seen[0]
    assert seen.body["model"] == "vision-model"
    assert seen.body["messages"][0]["content"] == [
        {"type": "text", "text": "Is the apple visible?"},
        {"type": "image_url", "image_url": {"url": "data:image/jpeg;base64,/9j/4AAQSkZJRgABAQ=="}},
    ]
    assert b"Apple_1" not in seen.raw and b"detections" not in seen.raw


def test_parameters_from_request_unless_overridden(server: WireServer) -> None:
    server.then(stream_text(["a"]), stream_text(["b"]))
    provider(server).generate(req(temperature=0.3, max_tokens=64))
    provider(server, temperature=0.9, max_tokens=16).generate(req(temperature=0.3, max_tokens=64))
    assert (server.seen[0].body["temperature"], server.seen[0].body["max_tokens"]) == (0.3, 64)
    assert (server.seen[1].body["temperature"], server.seen[1].body["max_tokens"]) == (0.9, 16)


def test_server_refusing_stream_options_is_asked_again_without(server: WireServer) -> None:
    server.then(
        reply_json(400, {"error": {"message": "Unrecognized request argument: stream_options"}}),
        stream_text(["ok"]),
    )
    assert provider(server).generate(req()).text == "ok"
    assert "stream_options" in server.seen[0].body
    assert "stream_options" not in server.seen[1].body


# --------------------------------------------------------------------------- retries


def test_429_honours_retry_after_then_succeeds(server: WireServer) -> None:
    server.then(
        reply_json(429, {"error": {"message": "slow down"}}, {"Retry-After": "0.3"}),
        stream_text(["after wait"]),
    )
    start = time.monotonic()
    completion = provider(server, backoff_max=5).generate(req())
    assert completion.text == "after wait"
    assert time.monotonic() - start >= 0.28
    assert len(server.seen) == 2


def test_retry_after_is_capped(server: WireServer) -> None:
    server.then(reply_json(429, {}, {"Retry-After": "3600"}), stream_text(["ok"]))
    start = time.monotonic()
    assert provider(server, backoff_max=0.05).generate(req()).text == "ok"
    assert time.monotonic() - start < 1.5


def test_500_then_success(server: WireServer) -> None:
    server.then(reply_json(500, {"error": {"message": "oops"}}), stream_text(["fine"]))
    assert provider(server).generate(req()).text == "fine"
    assert len(server.seen) == 2


def test_5xx_retries_exhausted(server: WireServer) -> None:
    server.then(*[reply_json(503, {"error": {"message": "overloaded"}})] * 3)
    with pytest.raises(LLMError) as info:
        provider(server, max_retries=2).generate(req())
    assert str(info.value) == f"server error from {server.host} (503): overloaded after 3 attempts"
    assert not isinstance(info.value, LLMConfigError)
    assert len(server.seen) == 3


def test_unsupported_500_is_not_retried(server: WireServer) -> None:
    """llama.cpp refuses image parts with a 500 that no retry can fix."""
    server.then(reply_json(500, {"error": {"message": "image input is not supported"}}))
    with pytest.raises(LLMError, match="image input is not supported"):
        provider(server).generate(req())
    assert len(server.seen) == 1


@pytest.mark.parametrize("status", [401, 403])
def test_rejected_key_is_a_config_error_without_retry(server: WireServer, status: int) -> None:
    server.then(reply_json(status, {"error": {"message": "Incorrect API key provided"}}))
    with pytest.raises(LLMConfigError) as info:
        provider(server, api_key="k-123456").generate(req())
    assert str(info.value) == f"API key rejected by {server.host} ({status})"
    assert len(server.seen) == 1


def test_missing_key_is_mentioned(server: WireServer, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("WORKBENCH_API_KEY", raising=False)
    monkeypatch.delenv("OPENAI_API_KEY", raising=False)
    server.then(reply_json(401, {}))
    with pytest.raises(LLMConfigError, match="no API key is set"):
        provider(server).generate(req())
    assert "Authorization" not in server.seen[0].headers


def test_404_unknown_model(server: WireServer) -> None:
    server.then(
        reply_json(
            404,
            {"error": {"message": "The model `nope` does not exist", "code": "model_not_found"}},
        )
    )
    with pytest.raises(LLMConfigError) as info:
        provider(server, model="nope").generate(req())
    assert str(info.value) == f"model 'nope' not found at {server.host}"
    assert len(server.seen) == 1


def test_404_wrong_endpoint(server: WireServer) -> None:
    with (
        OpenAIProvider(server.url.replace("/v1", "/api"), model="m") as model,
        pytest.raises(LLMConfigError) as info,
    ):
        model.generate(req())
    assert str(info.value) == (
        f"endpoint not found at {server.host}: /api/chat/completions (404); check base_url"
    )


@pytest.mark.parametrize(
    "error",
    [
        {
            "code": 400,
            "message": "the request exceeds the available context size, try increasing it",
            "type": "exceed_context_size_error",
        },
        {
            "message": "This model's maximum context length is 8192 tokens. However, you "
            "requested 9000 tokens.",
            "code": "context_length_exceeded",
        },
    ],
)
def test_context_too_long(server: WireServer, error: dict) -> None:
    server.then(reply_json(400, {"error": error}))
    with pytest.raises(LLMError) as info:
        provider(server).generate(req())
    assert str(info.value) == "prompt too long for the model's context"
    assert len(server.seen) == 1


def test_other_400_is_short_and_not_retried(server: WireServer) -> None:
    server.then(reply_json(400, {"error": {"message": "bad temperature\n" + "x" * 1000}}))
    with pytest.raises(LLMError) as info:
        provider(server).generate(req())
    message = str(info.value)
    assert message.startswith(f"request rejected by {server.host} (400): bad temperature x")
    assert "\n" not in message and len(message) < 300
    assert len(server.seen) == 1


def test_read_timeout_is_not_retried(server: WireServer) -> None:
    server.then(hang)
    start = time.monotonic()
    with pytest.raises(LLMError) as info:
        provider(server, read_timeout=0.3).generate(req())
    assert str(info.value) == f"no response from {server.host} within 0.3s (read timeout)"
    assert time.monotonic() - start < 2
    assert len(server.seen) == 1


def test_silence_mid_stream_is_an_interruption(server: WireServer) -> None:
    def behave(h: Handler, _body: dict) -> None:
        h.start_chunked()
        h.chunk(event("partial"))
        h.wire.stop.wait(10)

    server.then(behave)
    with pytest.raises(LLMError, match=r"^stream interrupted: no data from .* \(read timeout\)$"):
        provider(server, read_timeout=0.3).generate(req())


def test_connection_closed_mid_stream(server: WireServer) -> None:
    def behave(h: Handler, _body: dict) -> None:
        h.start_chunked()
        h.chunk(event("half an ans"))
        time.sleep(0.05)
        h.abort()

    server.then(behave, stream_text(["never asked"]))
    chunks: list[str] = []
    with pytest.raises(LLMError) as info:
        provider(server).generate(req(), on_chunk=chunks.append)
    assert str(info.value) == f"stream interrupted: connection to {server.host} closed"
    assert chunks == ["half an ans"]
    assert len(server.seen) == 1


def test_connection_closed_before_any_chunk_is_retried(server: WireServer) -> None:
    def behave(h: Handler, _body: dict) -> None:
        h.start_chunked()
        h.chunk(b'data: {"choices":[{"index":0,"delta":{"role":"assistant"}}]}\n\n')
        h.abort()

    server.then(behave, stream_text(["second try"]))
    assert provider(server).generate(req()).text == "second try"
    assert len(server.seen) == 2


def test_stream_ending_without_done(server: WireServer) -> None:
    body = event("cut off")  # no finish_reason, no [DONE], but a clean end of the body
    server.then(stream_bytes(body))
    with pytest.raises(LLMError, match="^stream interrupted: the stream ended before"):
        provider(server).generate(req())


@pytest.mark.parametrize(
    ("behaviour", "what"),
    [
        (stream_bytes(b"data: {not json}\n\n"), "an event is not JSON"),
        (reply_json(200, {"object": "chat.completion"}), "no choices"),
        (stream_bytes(b"<html>gateway</html>"), "the stream ended without any answer"),
    ],
)
def test_malformed_responses(server: WireServer, behaviour: Behaviour, what: str) -> None:
    server.then(behaviour)
    with pytest.raises(LLMError) as info:
        provider(server).generate(req())
    assert str(info.value) == f"malformed response from {server.host}: {what}"


def test_error_event_in_stream(server: WireServer) -> None:
    body = event("Hel") + b'data: {"error":{"message":"model crashed"}}\n\n'
    server.then(stream_bytes(body))
    with pytest.raises(LLMError) as info:
        provider(server).generate(req())
    assert str(info.value) == f"stream interrupted: {server.host} reported an error: model crashed"


def test_unreachable_port() -> None:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    model = OpenAIProvider(
        f"http://127.0.0.1:{port}/v1", model="m", max_retries=2, backoff_base=0.001
    )
    with pytest.raises(LLMError) as info:
        model.generate(req())
    assert str(info.value) == f"endpoint unreachable: 127.0.0.1:{port} after 3 attempts"
    assert not isinstance(info.value, LLMConfigError)


# --------------------------------------------------------------------------- cancellation


def test_cancel_between_chunks_closes_the_connection(server: WireServer) -> None:
    closed: list[float | None] = []

    def behave(h: Handler, _body: dict) -> None:
        h.start_chunked()
        h.chunk(event("one "))
        time.sleep(0.05)
        with contextlib.suppress(OSError):
            h.chunk(event("two "))
        closed.append(h.wait_for_client_close(3))

    server.then(behave)
    cancel = threading.Event()
    chunks: list[str] = []

    def on_chunk(text: str) -> None:
        chunks.append(text)
        cancel.set()

    with pytest.raises(CancelledError):
        provider(server).generate(req(), on_chunk=on_chunk, cancel=cancel)
    assert chunks == ["one "]
    deadline = time.monotonic() + 3
    while not closed and time.monotonic() < deadline:
        time.sleep(0.01)
    assert closed and closed[0] is not None


def test_cancel_while_the_server_is_silent(server: WireServer) -> None:
    """A blocked read is interrupted: cancellation does not wait for the next byte."""
    closed: list[float | None] = []

    def behave(h: Handler, _body: dict) -> None:
        h.start_chunked()
        h.chunk(event("thinking..."))
        closed.append(h.wait_for_client_close(5))

    server.then(behave)
    cancel = threading.Event()
    threading.Timer(0.2, cancel.set).start()
    start = time.monotonic()
    with pytest.raises(CancelledError):
        provider(server, read_timeout=10).generate(req(), cancel=cancel)
    assert time.monotonic() - start < 1.0
    deadline = time.monotonic() + 3
    while not closed and time.monotonic() < deadline:
        time.sleep(0.01)
    assert closed and closed[0] is not None


def test_cancel_during_backoff(server: WireServer) -> None:
    server.then(reply_json(503, {}, {"Retry-After": "30"}))
    cancel = threading.Event()
    threading.Timer(0.2, cancel.set).start()
    start = time.monotonic()
    with pytest.raises(CancelledError):
        provider(server, backoff_max=30).generate(req(), cancel=cancel)
    assert time.monotonic() - start < 1.0
    assert len(server.seen) == 1


def test_cancel_before_the_call_sends_nothing(server: WireServer) -> None:
    cancel = threading.Event()
    cancel.set()
    with pytest.raises(CancelledError):
        provider(server).generate(req(), cancel=cancel)
    assert server.seen == []


def test_concurrency_bound(server: WireServer) -> None:
    def slow(h: Handler, body: dict) -> None:
        time.sleep(0.15)
        stream_text(["ok"])(h, body)

    server.default = slow
    model = provider(server, max_concurrency=2)
    with ThreadPoolExecutor(6) as pool:
        results = list(pool.map(lambda _: model.generate(req()).text, range(6)))
    assert results == ["ok"] * 6
    assert server.max_active == 2


# --------------------------------------------------------------------------- secrets


def test_the_key_never_leaks(
    server: WireServer,
    monkeypatch: pytest.MonkeyPatch,
    caplog: pytest.LogCaptureFixture,
    tmp_path: Any,
) -> None:
    """A nasty server echoes the key; it must appear nowhere the workbench writes or says."""
    monkeypatch.setenv("WORKBENCH_API_KEY", FAKE_KEY)
    monkeypatch.setenv("OPENAI_API_KEY", "sk-other-key-that-must-not-be-used")
    caplog.set_level(logging.DEBUG)

    def echo(status: int) -> Behaviour:
        def behave(h: Handler, body: dict) -> None:
            auth = h.headers["Authorization"]
            reply_json(status, {"error": {"message": f"bad key {auth} / {auth[7:]}"}})(h, body)

        return behave

    server.then(echo(400), echo(401), echo(500), echo(500), echo(429), stream_text(["cached"]))
    model = provider(server, max_retries=1)
    cached = CachedModel(model, tmp_path / "cache")
    texts: list[str] = []
    for _ in range(3):
        with pytest.raises(LLMError) as info:
            cached.generate(req())
        error = info.value
        assert error.__cause__ is None and error.__context__ is None
        texts += [str(error), repr(error), "".join(traceback.format_exception(error))]
    assert cached.generate(req()).text == "cached"
    assert cached.generate(req()).cached
    texts += [repr(model), repr(cached), json.dumps(model.config()), json.dumps(cached.config())]
    texts += [caplog.text, *(r.getMessage() for r in caplog.records)]
    texts += [p.read_text() for p in (tmp_path / "cache").rglob("*") if p.is_file()]
    assert all(s.headers["Authorization"] == f"Bearer {FAKE_KEY}" for s in server.seen)
    assert "bad key" in texts[0]
    for text in texts:
        assert FAKE_KEY not in text
        assert "DISTINCTIVE" not in text


def test_url_credentials_become_basic_auth_and_stay_out_of_logs(
    server: WireServer, caplog: pytest.LogCaptureFixture
) -> None:
    caplog.set_level(logging.DEBUG)
    server.then(reply_json(400, {"error": {"message": "nope hunter22"}}))
    url = server.url.replace("http://", "http://robot:hunter22@")
    with OpenAIProvider(url, model="m", api_key="") as model, pytest.raises(LLMError) as info:
        model.generate(req())
    assert server.seen[0].headers["Authorization"] == "Basic cm9ib3Q6aHVudGVyMjI="
    assert "hunter22" not in str(info.value) + caplog.text + json.dumps(model.config())
    assert "HTTP Request: POST" in caplog.text


def test_key_precedence(server: WireServer, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("WORKBENCH_API_KEY", raising=False)
    monkeypatch.setenv("OPENAI_API_KEY", "sk-from-openai-env")
    server.then(stream_text(["a"]), stream_text(["b"]))
    provider(server).generate(req())
    provider(server, api_key="explicit-key").generate(req())
    assert server.seen[0].headers["Authorization"] == "Bearer sk-from-openai-env"
    assert server.seen[1].headers["Authorization"] == "Bearer explicit-key"


def test_config_and_repr(server: WireServer) -> None:
    model = OpenAIProvider(
        "http://user:hunter22@127.0.0.1:1/v1/", model="m", vision_model="v", api_key=FAKE_KEY
    )
    assert model.config() == {
        "provider": "openai",
        "model": "m",
        "vision_model": "v",
        "base_url": "http://127.0.0.1:1/v1",
        "temperature": None,
        "max_tokens": None,
        "stream": True,
    }
    assert model.name == "openai/m"
    assert FAKE_KEY not in repr(model) and "hunter22" not in repr(model)
    assert FAKE_KEY not in repr(vars(model))


# --------------------------------------------------------------------------- pricing


def test_cost_from_price_table(server: WireServer) -> None:
    server.then(stream_text(["x"], usage=USAGE), stream_text(["y"], usage=USAGE))
    server.then(stream_text(["z"], usage=USAGE))
    priced = provider(server, model="gpt-4o-mini").generate(req())
    assert priced.cost_usd == pytest.approx((21 * 0.15 + 7 * 0.60) / 1e6)
    assert provider(server, model="local-llama").generate(req()).cost_usd is None
    custom = provider(server, model="local-llama", prices={"local-llama": (1.0, 2.0)})
    assert custom.generate(req()).cost_usd == pytest.approx((21 + 14) / 1e6)


def test_price_table_lookup() -> None:
    table = price_table({"gpt-4o": {"input": 1.0, "output": 1.0}})
    usage = Usage(prompt_tokens=1_000_000, completion_tokens=0)
    assert cost_usd("gpt-4o", usage, table) == 1.0
    assert (
        cost_usd("gpt-4o-mini-2024-07-18", usage, table)
        == DEFAULT_PRICES["gpt-4o-mini"].input_per_mtok
    )
    assert cost_usd("gpt-4o-audio-preview", usage, table) is None
    with pytest.raises(ConfigError, match="bad price for model 'x'"):
        price_table({"x": "cheap"})  # type: ignore[dict-item]


# --------------------------------------------------------------------------- registry

EXAMPLE_OPTIONS: dict[str, dict[str, Any]] = {
    "offline": {},
    "openai": {"base_url": "http://127.0.0.1:1/v1", "model": "m"},
    "replay": {"session": "<a recorded session, written by the test>"},
}


def _tiny_session(directory: Any) -> str:
    """A session.json with one recorded call (enough for the replay provider to load)."""
    from workbench.core.events import LLMRequest, LLMResponse, SessionStarted

    events = [
        SessionStarted(seq=1, session_id="tiny", config={"model": {"provider": "offline"}}),
        LLMRequest(
            seq=2, call_id=1, purpose="std", template="std", template_hash="h", model="m", inputs={}
        ),
        LLMResponse(seq=3, call_id=1, purpose="std", text="Q1: ?\nA1: !", model="offline/m"),
    ]
    path = directory / "session.json"
    path.write_text(
        json.dumps(
            {
                "schema_version": 1,
                "session_id": "tiny",
                "events": [e.model_dump(mode="json") for e in events],
            }
        )
    )
    return str(path)


def test_every_registered_provider_has_an_example() -> None:
    assert set(PROVIDERS.keys()) == set(EXAMPLE_OPTIONS)


@pytest.mark.parametrize("backend", PROVIDERS.keys())
def test_make_model_round_trips_config(backend: str, tmp_path: Any) -> None:
    options = dict(EXAMPLE_OPTIONS[backend])
    if backend == "replay":
        options["session"] = _tiny_session(tmp_path)
    model = make_model(backend, **options)
    assert model.provider == backend
    rebuilt = model_from_config(model.config())
    assert rebuilt.config() == model.config()


def test_make_model_addresses_and_errors(tmp_path: Any) -> None:
    model = make_model("openai/meta-llama/Llama-3-8B", base_url="http://127.0.0.1:1/v1")
    assert model.name == "openai/meta-llama/Llama-3-8B"
    cached = make_model("openai", cache_dir=tmp_path, base_url="http://127.0.0.1:1/v1", model="m")
    assert isinstance(cached, CachedModel)
    assert model_from_config(cached.config()).config() == cached.config()
    with pytest.raises(
        ConfigError, match=r"unknown LLM provider 'gpt' \(known: offline, openai, replay\)"
    ):
        make_model("gpt")
    with pytest.raises(ConfigError) as info:
        make_model("openai")
    assert str(info.value).startswith("openai needs base_url and model")
    assert "\n" not in str(info.value)
    with pytest.raises(ConfigError, match="openai needs base_url"):
        make_model("openai", model="m")
    with pytest.raises(ConfigError, match="unknown option.*: colour"):
        make_model("openai/m", base_url="http://127.0.0.1:1/v1", colour="red")
    with pytest.raises(ConfigError, match="base_url must be an http"):
        make_model("openai/m", base_url="ftp://example")


# --------------------------------------------------------------------------- a real server


@pytest.fixture(scope="module")
def llama_server() -> Iterator[str]:
    """llama.cpp's server with SmolLM2-135M (``make integration`` installs both)."""
    with real_llama_server() as url:
        yield url


@pytest.mark.integration
def test_real_llama_server(llama_server: str) -> None:
    model = OpenAIProvider(llama_server, model="smollm2", backoff_base=0.01, max_retries=1)
    ask = req("Name three fruits, one per line.", max_tokens=24)

    chunks: list[str] = []
    streamed = model.generate(ask, on_chunk=chunks.append)
    assert streamed.text and "".join(chunks) == streamed.text and len(chunks) > 1
    assert not streamed.usage.estimated
    assert 0 < streamed.usage.completion_tokens <= 24 and streamed.usage.prompt_tokens > 5

    with OpenAIProvider(llama_server, model="smollm2", stream=False) as non_streaming:
        plain = non_streaming.generate(ask)
    assert plain.text and not plain.usage.estimated

    cancel = threading.Event()
    with pytest.raises(CancelledError):
        model.generate(
            req("Write a long story.", max_tokens=400),
            on_chunk=lambda _: cancel.set(),
            cancel=cancel,
        )

    with pytest.raises(LLMError, match="^prompt too long for the model's context$"):
        model.generate(req("apple " * 3000))

    image = ChatRequest(
        purpose="validity",
        template="validity",
        template_hash="h",
        vision=True,
        messages=[Message(role="user", content=[TextPart(text="?"), ImagePart(jpeg_b64="/9j/")])],
    )
    with pytest.raises(LLMError) as info:
        model.generate(image)
    assert "attempts" not in str(info.value)
    assert model.generate(ask).text, "the server still answers after the errors"
    model.close()
