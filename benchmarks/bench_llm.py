"""Benchmark the openai provider's client side and the response cache.

Three figures, each against its target:

1. **Client overhead per call**: wall time of ``OpenAIProvider.generate`` minus the loopback
   server's own handling time (the server reports it in the answer). Target < 5 ms.
   Measured streaming (30 chunks), streaming with a ``cancel`` event (as the session runner
   calls it) and non-streaming; a bare ``http.client`` request to the same server is the floor.
2. **Chunk latency**: from the server writing a chunk to the socket (it stamps the send time,
   ``CLOCK_MONOTONIC``, shared by both processes) to that chunk's ``on_chunk`` callback.
   Target < 10 ms.
3. **Cache hit latency**: ``CachedModel.generate`` answering from disk for a request with a
   realistic prompt and a camera frame. Target < 2 ms.

The server runs in a separate process so that it does not compete for the client's GIL.
Run: ``python benchmarks/bench_llm.py [--calls 200] [--json]``.
"""

from __future__ import annotations

import argparse
import base64
import http.client
import json
import os
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from workbench.llm.cache import CachedModel  # noqa: E402
from workbench.llm.openai_provider import OpenAIProvider  # noqa: E402
from workbench.llm.protocol import (  # noqa: E402
    ChatModel,
    ChatRequest,
    Completion,
    ImagePart,
    Message,
    TextPart,
    Usage,
)

TARGETS_MS = {"client_overhead": 5.0, "chunk_latency": 10.0, "cache_hit": 2.0}
CHUNKS_PER_ANSWER = 30
LATENCY_CHUNK_GAP_S = 0.01


# --------------------------------------------------------------------------- the server process


def _event(content: str, finish: str | None = None) -> bytes:
    obj = {
        "id": "bench",
        "object": "chat.completion.chunk",
        "model": "bench",
        "choices": [{"index": 0, "delta": {"content": content}, "finish_reason": finish}],
    }
    return b"data: " + json.dumps(obj).encode() + b"\n\n"


class _BenchHandler(BaseHTTPRequestHandler):
    protocol_version = "HTTP/1.1"

    def setup(self) -> None:
        super().setup()
        self.connection.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)

    def log_message(self, format: str, *args: Any) -> None:
        pass

    def _chunk(self, data: bytes) -> None:
        self.wfile.write(b"%x\r\n%s\r\n" % (len(data), data))

    def do_POST(self) -> None:
        t0 = time.monotonic_ns()
        body = json.loads(self.rfile.read(int(self.headers["Content-Length"])))
        mode = body["model"]
        usage = {"prompt_tokens": 50, "completion_tokens": CHUNKS_PER_ANSWER}
        if not body.get("stream"):
            text = "word " * CHUNKS_PER_ANSWER
            answer = {
                "choices": [{"index": 0, "message": {"role": "assistant", "content": text}}],
                "usage": usage,
            }
            t1 = time.monotonic_ns()
            answer["choices"][0]["message"]["content"] += f"|srv_ns={t1 - t0}"
            data = json.dumps(answer).encode()
            self.send_response(200)
            self.send_header("Content-Type", "application/json")
            self.send_header("Content-Length", str(len(data)))
            self.end_headers()
            self.wfile.write(data)
            return
        self.send_response(200)
        self.send_header("Content-Type", "text/event-stream")
        self.send_header("Transfer-Encoding", "chunked")
        self.end_headers()
        for _ in range(CHUNKS_PER_ANSWER):
            if mode == "latency":
                time.sleep(LATENCY_CHUNK_GAP_S)
                self._chunk(_event(f"{time.monotonic_ns()};"))
            else:
                self._chunk(_event("word "))
        tail = b'data: {"choices":[],"usage":' + json.dumps(usage).encode() + b"}\n\n"
        t1 = time.monotonic_ns()
        self._chunk(_event(f"|srv_ns={t1 - t0}", finish="stop") + tail + b"data: [DONE]\n\n")
        self.wfile.write(b"0\r\n\r\n")


def serve() -> None:
    httpd = ThreadingHTTPServer(("127.0.0.1", 0), _BenchHandler)
    httpd.daemon_threads = True
    print(httpd.server_address[1], flush=True)
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    sys.stdin.read()  # runs until the parent closes our stdin


# --------------------------------------------------------------------------- measurements


def _request(prompt_chars: int = 2000, image: bool = False) -> ChatRequest:
    parts: list[TextPart | ImagePart] = [
        TextPart(text=("Put the apple in the fridge. " * 80)[:prompt_chars])
    ]
    if image:
        parts.append(ImagePart(jpeg_b64=base64.b64encode(os.urandom(30_000)).decode()))
    return ChatRequest(
        purpose="tp",
        template="tp",
        template_hash="bench",
        messages=[
            Message.text("system", "You are a planner."),
            Message(role="user", content=parts),
        ],
        vision=image,
    )


def _stats(samples_s: list[float]) -> dict[str, float]:
    ms = sorted(s * 1000 for s in samples_s)
    return {
        "median_ms": statistics.median(ms),
        "p95_ms": ms[min(len(ms) - 1, int(0.95 * len(ms)))],
        "max_ms": ms[-1],
        "n": len(ms),
    }


def _server_ns(text: str) -> int:
    return int(text.rsplit("|srv_ns=", 1)[1])


def measure_overhead(
    port: int, calls: int, stream: bool, with_cancel: bool = False
) -> dict[str, float]:
    model = OpenAIProvider(f"http://127.0.0.1:{port}/v1", model="overhead", stream=stream)
    request = _request()
    chunks = 0

    def on_chunk(_: str) -> None:
        nonlocal chunks
        chunks += 1

    for _ in range(10):
        model.generate(request, on_chunk=on_chunk)
    samples = []
    for _ in range(calls):
        cancel = threading.Event() if with_cancel else None
        start = time.perf_counter()
        completion = model.generate(request, on_chunk=on_chunk, cancel=cancel)
        wall = time.perf_counter() - start
        samples.append(wall - _server_ns(completion.text) / 1e9)
    model.close()
    return _stats(samples)


def measure_floor(port: int, calls: int) -> dict[str, float]:
    """A bare http.client request with the same payload: what no client can go below."""
    body = json.dumps(
        {"model": "overhead", "stream": True, "messages": [{"role": "user", "content": "x" * 2000}]}
    ).encode()
    conn = http.client.HTTPConnection("127.0.0.1", port)
    conn.connect()
    conn.sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
    samples = []
    for i in range(calls + 10):
        start = time.perf_counter()
        conn.request("POST", "/v1/chat/completions", body, {"Content-Type": "application/json"})
        data = conn.getresponse().read()
        wall = time.perf_counter() - start
        server_ns = int(data.rsplit(b"|srv_ns=", 1)[1].split(b'"', 1)[0])
        if i >= 10:
            samples.append(wall - server_ns / 1e9)
    conn.close()
    return _stats(samples)


def measure_chunk_latency(port: int, calls: int) -> dict[str, float]:
    model = OpenAIProvider(f"http://127.0.0.1:{port}/v1", model="latency")
    request = _request()
    samples: list[float] = []

    def on_chunk(text: str) -> None:
        now = time.monotonic_ns()
        for stamp in text.split(";"):
            if stamp.isdigit():
                samples.append((now - int(stamp)) / 1e9)

    for _ in range(calls):
        model.generate(request, on_chunk=on_chunk)
    model.close()
    return _stats(samples)


class _Instant(ChatModel):
    provider = "bench"
    model = "instant"

    def generate(self, request, on_chunk=None, cancel=None) -> Completion:  # type: ignore[override]
        text = "1. Pickup(Apple)\n2. Open(Fridge)\n3. Put(Apple, Fridge)\n" * 10
        return Completion(text=text, usage=Usage(prompt_tokens=500, completion_tokens=120))


def measure_cache_hit(calls: int, image: bool) -> dict[str, float]:
    with tempfile.TemporaryDirectory() as tmp:
        model = CachedModel(_Instant(), tmp)
        request = _request(image=image)
        model.generate(request)
        chunks: list[str] = []
        samples = []
        for _ in range(calls):
            start = time.perf_counter()
            completion = model.generate(request, on_chunk=chunks.append)
            samples.append(time.perf_counter() - start)
            assert completion.cached
        return _stats(samples)


# --------------------------------------------------------------------------- main


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--calls", type=int, default=200)
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--serve", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.serve:
        serve()
        return 0

    server = subprocess.Popen(
        [sys.executable, __file__, "--serve"], stdin=subprocess.PIPE, stdout=subprocess.PIPE
    )
    try:
        assert server.stdout is not None
        port = int(server.stdout.readline())
        results = {
            "client_overhead_stream": measure_overhead(port, args.calls, stream=True),
            "client_overhead_cancel": measure_overhead(
                port, args.calls, stream=True, with_cancel=True
            ),
            "client_overhead_json": measure_overhead(port, args.calls, stream=False),
            "http_client_floor": measure_floor(port, args.calls),
            "chunk_latency": measure_chunk_latency(port, max(3, args.calls // 40)),
            "cache_hit_text": measure_cache_hit(args.calls, image=False),
            "cache_hit_with_frame": measure_cache_hit(args.calls, image=True),
        }
    finally:
        if server.stdin:
            server.stdin.close()
        server.wait(10)

    targets = {
        "client_overhead_stream": TARGETS_MS["client_overhead"],
        "client_overhead_cancel": TARGETS_MS["client_overhead"],
        "client_overhead_json": TARGETS_MS["client_overhead"],
        "chunk_latency": TARGETS_MS["chunk_latency"],
        "cache_hit_text": TARGETS_MS["cache_hit"],
        "cache_hit_with_frame": TARGETS_MS["cache_hit"],
    }
    if args.json:
        print(json.dumps({"results": results, "targets_ms": targets}, indent=2))
    else:
        print(f"{'measure':<26}{'median':>9}{'p95':>9}{'max':>9}{'n':>6}   target (median)")
        for name, r in results.items():
            target = targets.get(name)
            verdict = (
                ""
                if target is None
                else f"< {target:g} ms  " + ("ok" if r["median_ms"] < target else "MISSED")
            )
            print(
                f"{name:<26}{r['median_ms']:>8.3f} {r['p95_ms']:>8.3f} {r['max_ms']:>8.3f}"
                f"{r['n']:>6}   {verdict}"
            )
        print(f"({CHUNKS_PER_ANSWER} chunks per streamed answer; times in ms)")
    missed = [n for n, t in targets.items() if results[n]["median_ms"] >= t]
    return 1 if missed else 0


if __name__ == "__main__":
    sys.exit(main())
