"""Benchmark of the browser workbench, measured in headless Chromium.

1. Latency from a runner event to it showing in the page: the server notes when the live session
   publishes a status change or a finished subgoal; an in-page MutationObserver notes when its
   text appears in the DOM (target: median < 100 ms).
2. 3D pose update rate during motion: an in-page hook on viser's websocket worker counts the
   message batches that move the agent, per motion burst (target: >= 20 Hz).
3. Server memory after 20 episodes: resident set size after the first and after the last
   episode (target: growth < 50 MB).

With ``--during-eval N``, figures 1 and 2 are measured while an ``eval alfred`` of N records runs
with two workers in a process of its own (as the Evaluate tab starts one): the live session and
the page must stay responsive.

Run: ``python benchmarks/bench_ui.py [--episodes 20] [--during-eval 40] [--json]`` (needs
/usr/bin/chromium).
"""

from __future__ import annotations

import argparse
import gc
import json
import shutil
import statistics
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

INSTRUCTION = "Put a chilled apple slice on the dining table"
CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
INIT_JS = """
(() => {
  window.__muts = [];
  window.__pose = [];
  const Orig = window.Worker;
  window.Worker = class extends Orig {
    constructor(...args) {
      super(...args);
      this.addEventListener("message", (ev) => {
        const d = ev.data;
        if (!d || d.type !== "message_batch") return;
        for (const m of d.messages) {
          if (m && m.type === "SetPositionMessage" && m.name === "/world/agent/base") {
            window.__pose.push(Date.now());
            break;
          }
        }
      });
    }
  };
  const start = () => {
    new MutationObserver((records) => {
      const t = Date.now();
      for (const r of records) {
        if (window.__muts.length > 50000) return;
        if (r.type === "characterData") {
          window.__muts.push([t, String(r.target.data).slice(0, 400)]);
        } else {
          for (const n of r.addedNodes) window.__muts.push([t, String(n.textContent || "").slice(0, 400)]);
        }
      }
    }).observe(document.documentElement, {subtree: true, childList: true, characterData: true});
  };
  if (document.documentElement) start(); else document.addEventListener("DOMContentLoaded", start);
})();
"""


def rss_mb() -> float:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return float("nan")


def wait_status(live: Any, wanted: set[str], timeout: float = 300.0) -> str:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if live.status.value in wanted:
            return live.status.value
        time.sleep(0.02)
    raise TimeoutError(f"status {live.status.value}, wanted {wanted}")


def episode(live: Any) -> str:
    live.plan(INSTRUCTION)
    wait_status(live, {"ready", "failed", "idle"})
    if live.status.value != "ready":
        return live.status.value
    live.run()
    return wait_status(live, {"succeeded", "failed"})


def bursts(times: list[float], gap_ms: float = 300.0) -> list[list[float]]:
    out: list[list[float]] = []
    for t in times:
        if out and t - out[-1][-1] <= gap_ms:
            out[-1].append(t)
        else:
            out.append([t])
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=20, help="episodes for the memory figure")
    ap.add_argument(
        "--watched", type=int, default=2, help="episodes at normal speed for latency and rate"
    )
    ap.add_argument("--viewport", default="1600x1000", help="browser window, WIDTHxHEIGHT")
    ap.add_argument("--no-follow", action="store_true", help="switch the follow camera off")
    ap.add_argument("--dpr", type=float, help="fix the 3D view's pixel ratio (viser's fixedDpr)")
    ap.add_argument(
        "--during-eval",
        type=int,
        metavar="N",
        help="measure latency while a 2-worker eval alfred of N records runs",
    )
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--verbose", action="store_true", help="print every event's latency")
    args = ap.parse_args(argv)
    if not Path(CHROMIUM).exists():
        print(f"skipped: {CHROMIUM} not found", file=sys.stderr)
        return 0

    from playwright.sync_api import sync_playwright

    from workbench.console import stdout_to_stderr
    from workbench.session.live import LiveConfig, LiveSession
    from workbench.ui.app import WorkbenchApp

    root = Path(tempfile.mkdtemp(prefix="bench-ui-"))
    live = LiveSession(LiveConfig(sessions_root=root / "sessions", speed=1.0))
    published: list[tuple[float, str]] = []
    lock = threading.Lock()

    def note(item: Any) -> None:
        kind = getattr(item, "kind", "")
        text = None
        if kind == "status" and item.detail:
            text = item.detail
        elif kind == "subgoal_finished":
            text = (
                f"step {item.index + 1} · {item.subgoal} · {'done' if item.success else 'failed'}"
            )
        if text:
            with lock:
                published.append((time.time() * 1000, text))

    app = WorkbenchApp(live, host="127.0.0.1", port=0)  # as `serve` builds it: token, checks
    if args.no_follow:
        app.scene_view.follow = False
        app.run_panel.follow.value = False
    live.subscribe(note)
    live.start()
    live.wait_ready(120)
    results: dict[str, Any] = {}
    profile = tempfile.mkdtemp(prefix="bench-chromium-")
    try:
        with sync_playwright() as p:
            width, height = (int(v) for v in args.viewport.lower().split("x"))
            ctx = p.chromium.launch_persistent_context(
                profile,
                executable_path=CHROMIUM,
                headless=True,
                args=CHROMIUM_ARGS,
                viewport={"width": width, "height": height},
            )
            page = ctx.new_page()
            page.add_init_script(INIT_JS)
            query = f"&fixedDpr={args.dpr}" if args.dpr else ""
            page.goto(app.url + query)
            page.get_by_role("button", name="Plan", exact=True).wait_for(timeout=30_000)
            time.sleep(4.0)  # SwiftShader compiles shaders once the meshes arrive

            # 1 + 2: episodes at normal speed, with the page watching.
            latencies: list[float] = []
            rates: list[float] = []
            events = 0
            outcomes = []
            evaluation = start_eval(args.during_eval, root) if args.during_eval else None
            for _ in range(args.watched):
                with lock:
                    published.clear()
                page.evaluate("window.__muts = []; window.__pose = []")
                outcomes.append(episode(live))
                time.sleep(1.0)
                muts: list[list[Any]] = page.evaluate("window.__muts")
                pose: list[float] = page.evaluate("window.__pose")
                with lock:
                    sent = list(published)
                events += len(sent)
                for t0, text in sent:
                    hit = next((t for t, s in muts if t >= t0 - 5 and text in s), None)
                    if hit is not None:
                        latencies.append(max(0.0, hit - t0))
                        if args.verbose:
                            print(f"{hit - t0:7.1f} ms  {text}", file=sys.stderr)
                motion = [b for b in bursts(pose) if len(b) >= 8]
                rates += [(len(b) - 1) / ((b[-1] - b[0]) / 1000) for b in motion if b[-1] > b[0]]
            results["watched_outcomes"] = outcomes
            if evaluation is not None:
                results["during_eval"] = {
                    "records": args.during_eval,
                    "still_running": evaluation.poll() is None,
                }
                evaluation.kill()
                evaluation.wait(30)
            results["latency_ms"] = {
                "samples": len(latencies),
                "of_events": events,
                "median": round(statistics.median(latencies), 1) if latencies else None,
                "p90": round(statistics.quantiles(latencies, n=10)[-1], 1)
                if len(latencies) >= 10
                else None,
                "max": round(max(latencies), 1) if latencies else None,
                "target_median": 100,
            }
            results["pose_rate_hz"] = {
                "bursts": len(rates),
                "median": round(statistics.median(rates), 1) if rates else None,
                "min": round(min(rates), 1) if rates else None,
                "target": 20,
            }

            # 3: memory over many episodes (fast: no pauses), the page still connected.
            live.set_speed(10.0)
            outcomes = [episode(live)]
            gc.collect()
            first = rss_mb()
            t0 = time.perf_counter()
            for _ in range(args.episodes - 1):
                outcomes.append(episode(live))
            app.wait_idle(30)
            gc.collect()
            last = rss_mb()
            results["memory_mb"] = {
                "episodes": args.episodes,
                "after_first": round(first, 1),
                "after_last": round(last, 1),
                "growth": round(last - first, 1),
                "target_growth": 50,
                "succeeded": sum(o == "succeeded" for o in outcomes),
                "wall_s_per_episode": round(
                    (time.perf_counter() - t0) / max(1, args.episodes - 1), 2
                ),
            }
            ctx.close()
    finally:
        live.close()
        with stdout_to_stderr():  # viser says "Server stopped" on stdout; --json owns stdout
            app.close()
        shutil.rmtree(profile, ignore_errors=True)
        shutil.rmtree(root, ignore_errors=True)

    ok = (
        (results["latency_ms"]["median"] or 1e9) < 100
        and (results["pose_rate_hz"]["median"] or 0) >= 20
        and results["memory_mb"]["growth"] < 50
    )
    results["targets_met"] = ok
    if args.json:
        print(json.dumps(results, indent=2))
    else:
        lat, rate, mem = results["latency_ms"], results["pose_rate_hz"], results["memory_mb"]
        print(
            f"event → page latency: median {lat['median']} ms, p90 {lat['p90']} ms, max {lat['max']} ms ({lat['samples']}/{lat['of_events']} events)"
        )
        print(
            f"3D pose updates during motion: median {rate['median']} Hz, min {rate['min']} Hz over {rate['bursts']} bursts"
        )
        print(
            f"server memory: {mem['after_first']} MB after 1 episode, {mem['after_last']} MB after {mem['episodes']} (growth {mem['growth']} MB)"
        )
        print("targets met" if ok else "TARGETS MISSED")
    return 0 if ok else 1


def start_eval(records: int, root: Path) -> Any:
    """``eval alfred`` of ``records`` valid_seen records on two workers, in the background."""
    import subprocess

    data = Path(__file__).resolve().parents[2] / "shared" / "data" / "alfred" / "valid_seen.jsonl"
    return subprocess.Popen(
        [
            sys.executable, "-m", "workbench.cli", "eval", "alfred", "--dataset", str(data),
            "--sample", str(records), "--workers", "2", "--run", str(root / "eval-run"),
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )  # fmt: skip


if __name__ == "__main__":
    sys.exit(main())
