"""``workbench serve``: the browser workbench on the offline reasoner by default.

``--alfred FILE.jsonl`` (or ``--alfred ALFRED_DIR --split NAME``) adds the Run panel's ALFRED
picker; records that cannot be read are one line on stderr, and the workbench serves without the
picker.

Only its own page commands it: the printed URL carries a random token (``--no-token`` serves
without one, for trusted setups), and binding anything but loopback needs ``--allow-remote``.
The browser may switch only among the endpoints given here (``--base-url`` and every
``--endpoint NAME=URL``), unless ``--allow-browser-endpoints``; the key goes only to those.
"""

from __future__ import annotations

import argparse
import re
import signal
import threading
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

from workbench.console import EXIT_OK, say, stdout_to_stderr
from workbench.core.errors import ConfigError
from workbench.session.alfred_cli import add_split_arg
from workbench.session.model_args import add_model_args, model_config_from_args
from workbench.session.planner_args import add_planner_args, planner_from_args
from workbench.session.scene_args import add_scene_arg, scene_from_args


def parse_endpoints(values: list[str] | None) -> tuple[tuple[str, str], ...]:
    """``--endpoint NAME=URL`` values as ``(name, url)`` pairs.

    Raises:
        ConfigError: a value is not ``NAME=http(s)://...``, or a name is given twice.
    """
    out: dict[str, str] = {}
    for value in values or ():
        name, sep, url = value.partition("=")
        name, url = name.strip(), url.strip()
        if not sep or not re.fullmatch(r"[A-Za-z0-9_.-]{1,40}", name):
            raise ConfigError(
                f"--endpoint {value!r}: give NAME=URL (a name of letters, digits, _.-)"
            )
        parts = urlsplit(url)
        if parts.scheme not in ("http", "https") or not parts.netloc:
            raise ConfigError(f"--endpoint {name}: {url!r} is not an http(s) URL")
        if name in out or name == "default":
            raise ConfigError(f"--endpoint {name}: the name is taken")
        out[name] = url
    return tuple(out.items())


def check_bind(host: str, allow_remote: bool) -> str | None:
    """The warning for a bind beyond loopback (``None`` on loopback).

    Raises:
        ConfigError: it is not loopback and ``--allow-remote`` was not given.
    """
    from workbench.ui.access import is_loopback

    if is_loopback(host):
        return None
    risk = (
        f"--host {host} lets anyone who reaches the port drive the workbench and spend the API key"
    )
    if not allow_remote:
        raise ConfigError(f"{risk}: add --allow-remote to serve there anyway")
    return f"warning: {risk} (--allow-remote)"


def cmd_serve(args: argparse.Namespace) -> int:
    from workbench.session.live import LiveConfig, LiveSession
    from workbench.ui.access import Access
    from workbench.ui.app import WorkbenchApp

    remote_note = check_bind(args.host, args.allow_remote)
    config = LiveConfig(
        scene=scene_from_args(args.scene),
        seed=args.seed,
        model=model_config_from_args(args),
        variant=planner_from_args(args),
        sessions_root=Path(args.sessions_dir) if args.sessions_dir else None,
        prompts_dir=args.prompts_dir,
        speed=args.speed,
        alfred=args.alfred,
        alfred_split=args.split,
        endpoints=parse_endpoints(args.endpoint),
        allow_browser_endpoints=args.allow_browser_endpoints,
    )
    access = Access.for_bind(args.host, token=not args.no_token)
    stop = threading.Event()
    with stdout_to_stderr():
        live = LiveSession(config)
        for line in live.alfred_skipped:
            say(f"skipped {line}")
        if live.alfred_error is not None:
            say(f"error: --alfred: {live.alfred_error} (serving without the ALFRED picker)")
        app = WorkbenchApp(
            live,
            host=args.host,
            port=args.port,
            access=access,
            runs_root=Path(args.runs_dir) if args.runs_dir else None,
        )
        live.start()
        live.wait_ready(120)

    def _stop(*_: Any) -> None:
        stop.set()

    # Ctrl-C and SIGTERM both end the wait below (SIGINT explicitly: a shell that starts the
    # server in the background leaves SIGINT ignored), from the moment the URL is printed.
    previous = {sig: signal.signal(sig, _stop) for sig in (signal.SIGINT, signal.SIGTERM)}
    url = app.url
    print(url, flush=True)
    if remote_note:
        say(remote_note)
    if args.no_token:
        say(
            "warning: --no-token: any program on this machine (or page served from it) may drive it"
        )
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
    p.add_argument("--host", default="127.0.0.1", help="where to listen (loopback by default)")
    p.add_argument("--port", type=int, default=8080, help="0 picks a free port")
    p.add_argument(
        "--allow-remote",
        action="store_true",
        help="allow a --host beyond loopback (anyone who reaches the port can spend the key)",
    )
    p.add_argument(
        "--no-token",
        action="store_true",
        help="serve without the URL's token (trusted setups only)",
    )
    p.add_argument("--seed", type=int, default=0)
    add_planner_args(p)
    p.add_argument("--speed", type=float, default=1.0, help="pace of the run (10 = no pauses)")
    p.add_argument(
        "--sessions-dir",
        help="where sessions are written (default: $WORKBENCH_SESSIONS_DIR or ./sessions/)",
    )
    p.add_argument(
        "--runs-dir",
        help="where the Evaluate tab writes and lists runs (default: $WORKBENCH_RUNS_DIR or ./runs/)",
    )
    p.add_argument(
        "--prompts-dir",
        help="the prompt templates to use and edit (default: the shipped ones; "
        "`workbench prompts --copy-to DIR` makes an editable copy)",
    )
    p.add_argument(
        "--alfred",
        metavar="FILE.jsonl|DIR",
        help="ALFRED-format records to pick from in the Run panel (each builds its room): a "
        "records file, or an ALFRED directory with --split",
    )
    add_split_arg(p)
    add_model_args(p)
    p.add_argument(
        "--endpoint",
        action="append",
        metavar="NAME=URL",
        help="an OpenAI-compatible endpoint the browser may switch to (repeatable; gets the key)",
    )
    p.add_argument(
        "--allow-browser-endpoints",
        action="store_true",
        help="let the browser name any base URL (such URLs never get the key)",
    )
    p.set_defaults(func=cmd_serve)
