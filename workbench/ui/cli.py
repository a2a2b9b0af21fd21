"""``workbench serve``: the browser workbench on the offline reasoner by default.

``--alfred FILE.jsonl`` adds the Run panel's ALFRED picker; a file that cannot be read is one
line on stderr, and the workbench serves without the picker.
"""

from __future__ import annotations

import argparse
import signal
import threading
from pathlib import Path
from typing import Any

from workbench.console import EXIT_OK, say, stdout_to_stderr
from workbench.session.model_args import add_model_args, model_config_from_args
from workbench.session.planner_args import add_planner_args, planner_from_args
from workbench.session.scene_args import add_scene_arg, scene_from_args


def cmd_serve(args: argparse.Namespace) -> int:
    from workbench.session.live import LiveConfig, LiveSession
    from workbench.ui.app import WorkbenchApp

    config = LiveConfig(
        scene=scene_from_args(args.scene),
        seed=args.seed,
        model=model_config_from_args(args),
        variant=planner_from_args(args),
        sessions_root=Path(args.sessions_dir) if args.sessions_dir else None,
        prompts_dir=args.prompts_dir,
        speed=args.speed,
        alfred=args.alfred,
    )
    stop = threading.Event()
    with stdout_to_stderr():
        live = LiveSession(config)
        if live.alfred_error is not None:
            say(f"error: --alfred: {live.alfred_error} (serving without the ALFRED picker)")
        app = WorkbenchApp(live, host=args.host, port=args.port)
        live.start()
        live.wait_ready(120)

    def _stop(*_: Any) -> None:
        stop.set()

    # Ctrl-C and SIGTERM both end the wait below (SIGINT explicitly: a shell that starts the
    # server in the background leaves SIGINT ignored), from the moment the URL is printed.
    previous = {sig: signal.signal(sig, _stop) for sig in (signal.SIGINT, signal.SIGTERM)}
    host = "127.0.0.1" if args.host in ("0.0.0.0", "::") else args.host
    url = f"http://{host}:{app.port}"
    print(url, flush=True)
    say(
        f"Socratic Workbench at {url} (scene {live.scene}, backend {config.model.provider}); Ctrl-C stops it"
    )
    try:
        while not stop.wait(0.5):
            pass
    except KeyboardInterrupt:
        pass
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        say("stopping: finishing the open episode…")
        with stdout_to_stderr():
            live.close()
            app.close()
        if live.session_dir is not None:
            say(f"Last session: {live.session_dir}")
    return EXIT_OK


def register(subparsers: Any) -> None:
    """Add ``workbench serve`` to the command line."""
    p = subparsers.add_parser("serve", help="open the browser workbench (a viser app)")
    add_scene_arg(p)
    p.add_argument("--host", default="127.0.0.1")
    p.add_argument("--port", type=int, default=8080, help="0 picks a free port")
    p.add_argument("--seed", type=int, default=0)
    add_planner_args(p)
    p.add_argument("--speed", type=float, default=1.0, help="pace of the run (10 = no pauses)")
    p.add_argument(
        "--sessions-dir",
        help="where sessions are written (default: $WORKBENCH_SESSIONS_DIR or ./sessions/)",
    )
    p.add_argument(
        "--prompts-dir",
        help="the prompt templates to use and edit (default: the shipped ones; "
        "`workbench prompts --copy-to DIR` makes an editable copy)",
    )
    p.add_argument(
        "--alfred",
        metavar="FILE.jsonl",
        help="ALFRED-format records to pick from in the Run panel (each builds its room)",
    )
    add_model_args(p)
    p.set_defaults(func=cmd_serve)
