"""The on-disk response cache: keys, hits, corruption, concurrent writers."""

from __future__ import annotations

import json
import os
import threading
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

import pytest

from workbench.core.errors import CancelledError, LLMError
from workbench.core.types import Detection
from workbench.llm.cache import CachedModel, ResponseCache, cache_key
from workbench.llm.protocol import (
    ChatModel,
    ChatRequest,
    ChunkCallback,
    Completion,
    ImagePart,
    Message,
    TextPart,
    Usage,
)


class CountingModel(ChatModel):
    """A stand-in for a paid model: answers deterministically and counts its calls."""

    provider = "scripted"
    model = "counter-v1"

    def __init__(self, fail: bool = False) -> None:
        self.calls = 0
        self.fail = fail
        self._lock = threading.Lock()

    def generate(
        self,
        request: ChatRequest,
        on_chunk: ChunkCallback | None = None,
        cancel: threading.Event | None = None,
    ) -> Completion:
        with self._lock:
            self.calls += 1
        if self.fail:
            raise LLMError("endpoint unreachable: nowhere")
        text = "answer to: " + request.messages[-1].plain_text()
        for word in text.split(" "):
            if on_chunk:
                on_chunk(word + " ")
        return Completion(
            text=text,
            usage=Usage(prompt_tokens=10, completion_tokens=5),
            latency_s=0.5,
            model=self.name,
            cost_usd=0.001,
        )


def request(text: str = "Put the apple in the fridge.", **kw: Any) -> ChatRequest:
    return ChatRequest(
        purpose="tp",
        template="tp",
        template_hash="h1",
        messages=[Message.text("user", text)],
        **kw,
    )


def vision_request(jpeg_b64: str, visible: str = "Apple") -> ChatRequest:
    detection = Detection(type=visible, instance=f"{visible}_1", bbox=(0, 0, 5, 5), pixels=25)
    return ChatRequest(
        purpose="validity",
        template="validity",
        template_hash="h2",
        vision=True,
        messages=[
            Message(
                role="user",
                content=[
                    TextPart(text="Is it visible?"),
                    ImagePart(jpeg_b64=jpeg_b64, detections=[detection]),
                ],
            )
        ],
    )


def test_miss_then_hit(tmp_path: Path) -> None:
    inner = CountingModel()
    model = CachedModel(inner, tmp_path)
    first = model.generate(request())
    assert not first.cached and inner.calls == 1
    chunks: list[str] = []
    second = model.generate(request(), on_chunk=chunks.append)
    assert inner.calls == 1
    assert second.cached
    assert second.text == first.text and "".join(chunks) == first.text
    assert second.usage == first.usage
    assert second.model == "scripted/counter-v1"
    assert second.cost_usd == 0.0
    assert second.latency_s < 0.1
    assert model.name == inner.name
    assert model.config()["cache_dir"] == str(tmp_path)


def test_hit_survives_a_new_process_worth_of_objects(tmp_path: Path) -> None:
    CachedModel(CountingModel(), tmp_path).generate(request())
    fresh = CountingModel()
    assert CachedModel(fresh, ResponseCache(tmp_path)).generate(request()).cached
    assert fresh.calls == 0


def test_key_depends_on_what_determines_the_answer() -> None:
    messages = request().messages
    base = cache_key("openai", "m", messages, 0.0, None)
    assert base == cache_key("openai", "m", [m.model_copy(deep=True) for m in messages], 0.0, None)
    assert len(base) == 64 and int(base, 16) >= 0
    others = {
        cache_key("offline", "m", messages, 0.0, None),
        cache_key("openai", "m2", messages, 0.0, None),
        cache_key("openai", "m", request("Put the mug away.").messages, 0.0, None),
        cache_key("openai", "m", messages, 0.7, None),
        cache_key("openai", "m", messages, 0.0, 256),
    }
    assert base not in others and len(others) == 5


def test_image_change_changes_the_key(tmp_path: Path) -> None:
    inner = CountingModel()
    model = CachedModel(inner, tmp_path)
    keys = {
        model.key_for(vision_request("AAAA")),
        model.key_for(vision_request("AAAB")),
        model.key_for(vision_request("AAAA", visible="Mug")),
    }
    assert len(keys) == 3
    model.generate(vision_request("AAAA"))
    model.generate(vision_request("AAAB"))
    assert model.generate(vision_request("AAAA")).cached
    assert inner.calls == 2
    stored = "".join(p.read_text() for p in tmp_path.rglob("*.json"))
    assert "AAAA" not in stored, "entries hold the completion, not the request's images"


def test_cache_identity_hook_is_used(tmp_path: Path) -> None:
    class Overriding(CountingModel):
        def cache_identity(self, req: ChatRequest) -> dict[str, Any]:
            return {"model": "vision" if req.vision else "text", "temperature": 1.0}

    model = CachedModel(Overriding(), tmp_path)
    plain = CachedModel(CountingModel(), tmp_path)
    assert model.key_for(request(temperature=0.0)) == model.key_for(request(temperature=0.5))
    assert model.key_for(request()) != plain.key_for(request())


def test_corrupt_entries_are_misses_and_rewritten(tmp_path: Path) -> None:
    inner = CountingModel()
    model = CachedModel(inner, tmp_path)
    model.generate(request())
    path = model.cache.path(model.key_for(request()))
    good = path.read_bytes()
    corruptions = [
        b"",
        b"{not json",
        good[: len(good) // 2],
        b"\xff\xfe\x00garbage",
        json.dumps({"format": 1, "key": "other", "completion": {}}).encode(),
        json.dumps({"format": 1, "key": path.stem, "completion": {"text": 3}}).encode(),
        b"[]",
    ]
    for n, junk in enumerate(corruptions, start=2):
        path.write_bytes(junk)
        completion = model.generate(request())
        assert not completion.cached and inner.calls == n
        assert model.generate(request()).cached, "the entry was rewritten"
        assert json.loads(path.read_bytes())["completion"]["text"] == completion.text


def test_unreadable_entry_is_a_miss(tmp_path: Path) -> None:
    model = CachedModel(CountingModel(), tmp_path)
    key = model.key_for(request())
    model.cache.path(key).mkdir(parents=True)  # a directory where the file should be
    assert model.cache.get(key) is None
    assert model.generate(request()).text.startswith("answer")


def test_failures_are_not_stored(tmp_path: Path) -> None:
    model = CachedModel(CountingModel(fail=True), tmp_path)
    with pytest.raises(LLMError):
        model.generate(request())
    assert model.cache.count() == 0


def test_cancel_before_lookup(tmp_path: Path) -> None:
    cancel = threading.Event()
    cancel.set()
    with pytest.raises(CancelledError):
        CachedModel(CountingModel(), tmp_path).generate(request(), cancel=cancel)


def test_concurrent_writers_and_readers(tmp_path: Path) -> None:
    """Many threads write the same and different keys while others read: never a torn entry."""
    cache = ResponseCache(tmp_path)
    keys = [cache_key("p", "m", request(f"q{i}").messages, 0.0, None) for i in range(4)]
    errors: list[BaseException] = []

    def writer(n: int) -> None:
        key = keys[n % len(keys)]
        for i in range(40):
            cache.put(key, Completion(text=f"{key[:6]}-{n}-{i}" * 50, model="p/m"))

    def reader() -> None:
        for _ in range(200):
            for key in keys:
                hit = cache.get(key)
                if hit is not None and not hit.text.startswith(key[:6]):
                    errors.append(AssertionError(f"wrong entry under {key}"))

    with ThreadPoolExecutor(12) as pool:
        futures = [pool.submit(writer, n) for n in range(8)] + [
            pool.submit(reader) for _ in range(4)
        ]
        for f in futures:
            f.result()
    assert not errors
    assert cache.count() == 4
    for key in keys:
        assert cache.get(key) is not None
    leftovers = [p for p in tmp_path.rglob("*") if p.is_file() and p.suffix != ".json"]
    assert leftovers == []


def test_concurrent_writers_across_processes(tmp_path: Path) -> None:
    """Separate processes racing on one key leave one valid entry."""
    import subprocess
    import sys

    script = (
        "import sys\n"
        "from workbench.llm.cache import ResponseCache\n"
        "from workbench.llm.protocol import Completion\n"
        "c = ResponseCache(sys.argv[1])\n"
        "for i in range(100):\n"
        "    c.put('ab' + '0' * 62, Completion(text=sys.argv[2] * 200))\n"
    )
    procs = [
        subprocess.Popen([sys.executable, "-c", script, str(tmp_path), tag], cwd=os.getcwd())
        for tag in ("x", "y", "z")
    ]
    for p in procs:
        assert p.wait(60) == 0
    hit = ResponseCache(tmp_path).get("ab" + "0" * 62)
    assert hit is not None and hit.text in {"x" * 200, "y" * 200, "z" * 200}
