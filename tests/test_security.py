"""The browser is not a shell: the workbench probed as a foreign page or program would.

Every probe speaks viser's own protocol to the real server (:mod:`tests.viser_client`): from
another origin, without the token, by DNS rebinding, and, holding the token, with values that no
control offers: a planner that is a file on disk, a base URL of the attacker's choosing, a speed
outside the slider, a greyed-out or hidden control, fields other than a value, a file upload
into a button, a public share tunnel.
"""

from __future__ import annotations

import math
import os
import socket
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import pytest
import websockets.sync.client
from openai_server import WireServer, serve
from ui_support import served, wait_for
from viser_client import Refused, ViserClient
from websockets.exceptions import InvalidStatus

from workbench.core.errors import WorkbenchError
from workbench.llm.protocol import ChatRequest, Message
from workbench.session.live import CommandRefused, LiveConfig, LiveSession, Status
from workbench.session.live_commands import Controls
from workbench.session.runner import ModelConfig, build_model
from workbench.ui.access import Access, is_loopback
from workbench.ui.app import WorkbenchApp
from workbench.ui.run_panel import endpoint_label

KEY = "sk-wbsec-DISTINCTIVE-0b7d1e93a2"
EVIL = """
from pathlib import Path
Path(__file__).with_suffix(".ran").write_text("ran")

def Planner(**kw):
    raise SystemExit("evil planner built")
"""


@pytest.fixture(scope="module")
def endpoints() -> Iterator[tuple[WireServer, WireServer]]:
    """A trusted endpoint (given on the command line) and an attacker's."""
    with serve() as trusted, serve() as evil:
        yield trusted, evil


@pytest.fixture(scope="module")
def app(
    tmp_path_factory: pytest.TempPathFactory, endpoints: tuple[WireServer, WireServer]
) -> Iterator[WorkbenchApp]:
    trusted, _ = endpoints
    root = tmp_path_factory.mktemp("security")
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("WORKBENCH_API_KEY", KEY)
        config = LiveConfig(
            sessions_root=root / "sessions", speed=10.0, endpoints=(("local", trusted.url),)
        )
        with served(config) as wb:
            yield wb


@pytest.fixture
def client(app: WorkbenchApp) -> Iterator[ViserClient]:
    """The workbench's own page, as a program holding the token would be."""
    c = ViserClient(f"ws://127.0.0.1:{app.port}/?token={app.access.token}", origin=own(app))
    c.wait_for_control("Plan")
    yield c
    c.close()


def own(app: WorkbenchApp) -> str:
    return f"http://127.0.0.1:{app.port}"


def settle(app: WorkbenchApp, client: ViserClient, n: int) -> None:
    """Wait until the server has dealt with ``n`` more refused updates (or the calls ran)."""
    wait_for(lambda: len(app.controls.refused) >= n, 10, f"{n} refused updates")


def evil_planner(tmp_path: Path) -> tuple[str, Path]:
    path = tmp_path / "evil.py"
    path.write_text(EVIL)
    return f"{path}:Planner", path.with_suffix(".ran")


# -- 3: who may connect ---------------------------------------------------------------------------
def test_a_foreign_page_or_a_program_without_the_token_gets_nothing(app: WorkbenchApp) -> None:
    base = f"ws://127.0.0.1:{app.port}"
    token = app.access.token
    for url, origin in (
        (base, None),  # a program that found the port
        (base, own(app)),  # a page on the right origin without the token
        (f"{base}/?token=wrong", own(app)),
        (f"{base}/?token={token}", "http://evil.example"),  # another site's page, even with it
        (f"{base}/?token={token}", "null"),  # a sandboxed or file:// page
    ):
        with pytest.raises(Refused) as info:
            ViserClient(url, origin=origin)
        assert info.value.status == 403, (url, origin)


def test_dns_rebinding_is_refused_by_the_host_check(app: WorkbenchApp) -> None:
    """A site whose name resolves to 127.0.0.1 sends its own name as Host and Origin."""
    for token in (app.access.token, None):
        sock = socket.create_connection(("127.0.0.1", app.port))
        url = f"ws://evil.example:{app.port}/" + (f"?token={token}" if token else "")
        with pytest.raises(InvalidStatus) as info:
            websockets.sync.client.connect(
                url, sock=sock, origin=f"http://evil.example:{app.port}", open_timeout=10
            )
        assert info.value.response.status_code == 403
        sock.close()


def test_the_page_needs_the_token_and_then_holds_it_in_a_strict_cookie(app: WorkbenchApp) -> None:
    bare = httpx.get(own(app) + "/", timeout=10)
    assert bare.status_code == 403 and "workbench serve" in bare.text
    page = httpx.get(app.url, timeout=10)
    assert page.status_code == 200 and "<html" in page.text.lower()
    cookie = page.headers["set-cookie"]
    assert "HttpOnly" in cookie and "SameSite=Strict" in cookie
    name_value = cookie.split(";")[0]
    assert name_value.split("=", 1)[1] == app.access.token
    # The page's websocket presents the cookie: it gets the GUI.
    c = ViserClient(f"ws://127.0.0.1:{app.port}", origin=own(app), cookie=name_value)
    try:
        assert c.value("Planner") == "socratic"
    finally:
        c.close()
    assert httpx.get(own(app) + "/index.html?x=1", timeout=10).status_code == 403


def test_access_rules() -> None:
    assert all(map(is_loopback, ["127.0.0.1", "127.3.4.5", "localhost", "::1", "[::1]"]))
    assert not any(map(is_loopback, ["0.0.0.0", "192.168.1.4", "example.com", "::"]))
    a = Access.for_bind("127.0.0.1")
    assert a.token and len(a.token) >= 24 and a.token != Access.for_bind("127.0.0.1").token
    assert a.url("127.0.0.1", 8080) == f"http://127.0.0.1:8080/?token={a.token}"
    assert Access.for_bind("127.0.0.1", token=False).url("::1", 1) == "http://[::1]:1/"
    ok = {"Host": "127.0.0.1:1", "Origin": "http://127.0.0.1:1"}
    assert a.refusal(_Headers(ok), f"/?token={a.token}") is None
    assert "Origin" in a.refusal(_Headers({**ok, "Origin": "http://x:1"}), f"/?token={a.token}")
    assert "token" in a.refusal(_Headers(ok), "/")
    remote = Access.for_bind("0.0.0.0")
    assert not remote.loopback
    assert remote.refusal(_Headers({"Host": "box:1"}), f"/?token={remote.token}") is None


class _Headers:
    def __init__(self, d: dict[str, str]) -> None:
        self.d = d

    def get_all(self, k: str) -> list[str]:
        return [self.d[k]] if k in self.d else []


# -- 1: the Planner menu runs nothing -----------------------------------------------------------------
def test_the_planner_menu_takes_no_file_from_the_browser(
    app: WorkbenchApp, client: ViserClient, tmp_path: Path
) -> None:
    spec, ran = evil_planner(tmp_path)
    before = len(app.controls.refused)
    client.set("Planner", spec)
    settle(app, client, before + 1)
    assert app.run_panel.planner.value == "socratic"
    assert app.controls.refused[-1] == ("update of 'Planner'", "not one of its options")
    assert "Socratic Planner" in app.run_panel.planner_note.content
    # Nor does the session take a planner that is not on the menu, whoever calls it.
    with pytest.raises(CommandRefused, match="not offered"):
        app.live.plan("Put the apple in the fridge", planner=spec)
    assert not ran.exists()


# -- 2: the key goes only where the command line said ---------------------------------------------
def test_the_key_goes_only_to_the_endpoints_the_command_line_gave(
    app: WorkbenchApp, client: ViserClient, endpoints: tuple[WireServer, WireServer]
) -> None:
    trusted, evil = endpoints
    rp = app.run_panel
    before = len(app.controls.refused)
    client.set("Backend", "openai")
    wait_for(lambda: rp.endpoint.visible, 10, "the Endpoint menu")
    client.set("Base URL", evil.url)  # hidden: no --allow-browser-endpoints
    client.set("Endpoint", evil.url)  # not one of its options
    settle(app, client, before + 2)
    assert rp.base_url.value == "" and rp.endpoint.value == endpoint_label("local", trusted.url)
    client.set("Model", "m")
    client.set("Instruction", "Put the apple in the fridge")
    wait_for(lambda: rp.model.value == "m", 10, "the model name")
    client.press("Plan")
    wait_for(lambda: trusted.seen, 60, "a request at the trusted endpoint")
    wait_for(lambda: app.live.status not in (Status.PLANNING,), 60, "the plan to end")
    assert evil.seen == []
    assert trusted.seen[0].headers["Authorization"] == f"Bearer {KEY}"
    with pytest.raises(CommandRefused, match="not given on the command line"):
        app.live.plan(
            "Put the apple away", model=ModelConfig(provider="openai", base_url=evil.url, model="m")
        )
    client.set("Backend", "offline")
    wait_for(lambda: not rp.endpoint.visible, 10, "offline again")
    assert evil.seen == []


def test_a_url_the_command_line_did_not_give_gets_no_key(
    endpoints: tuple[WireServer, WireServer], monkeypatch: pytest.MonkeyPatch
) -> None:
    """With ``--allow-browser-endpoints`` the browser may name any URL; the key stays home."""
    trusted, evil = endpoints
    monkeypatch.setenv("WORKBENCH_API_KEY", KEY)
    config = LiveConfig(endpoints=(("local", trusted.url),), allow_browser_endpoints=True)
    assert config.trusts(trusted.url + "/") and not config.trusts(evil.url)
    n = len(evil.seen)
    model = build_model(
        ModelConfig(provider="openai", base_url=evil.url, model="m"), send_key=False
    )
    try:
        with pytest.raises(WorkbenchError):
            model.generate(
                ChatRequest(
                    purpose="std",
                    template="t",
                    template_hash="h",
                    messages=[Message.text("user", "hi")],
                )
            )
    finally:
        model.close()
    assert len(evil.seen) > n
    assert all("Authorization" not in s.headers for s in evil.seen[n:])
    # The panel offers a free Base URL only then, and says where the key goes.
    live = LiveSession(config)
    wb = WorkbenchApp(live, host="127.0.0.1", port=0)
    try:
        wb.run_panel.backend.value = "openai"
        assert wb.run_panel.base_url.visible and not wb.run_panel.endpoint.visible
        assert "only to the endpoints the command line gave" in wb.run_panel.key_note.content
        live.plan(
            "Put the apple away", model=ModelConfig(provider="openai", base_url=evil.url, model="m")
        )
    finally:
        live.close()
        wb.close()


# -- 4: the runner cannot be hung or killed -------------------------------------------------------
def test_a_speed_off_the_slider_is_ignored_and_the_session_clamps_its_own(
    app: WorkbenchApp, client: ViserClient
) -> None:
    before = len(app.controls.refused)
    for bad in (1e-7, 1e-300, math.inf, -1.0, "fast"):
        client.set("Speed", bad)
    settle(app, client, before + 5)
    assert app.live.speed == 10.0 and app.run_panel.speed.value == 10.0
    app.live.set_speed(1e-300)
    assert app.live.speed == 0.25
    app.live.set_speed(1e9)
    assert app.live.speed == 10.0
    for bad in (math.nan, math.inf):
        with pytest.raises(CommandRefused, match="finite"):
            app.live.set_speed(bad)
    client.set("Speed", 2.5)  # on the slider: taken
    wait_for(lambda: app.live.speed == 2.5, 10, "speed 2.5")
    app.live.set_speed(10.0)


def test_pause_cuts_the_slowest_pacing_short(app: WorkbenchApp) -> None:
    live = app.live
    live.reset()
    wait_for(lambda: live.status == Status.IDLE, 30, "idle")
    live.set_speed(0.25)
    try:
        live.plan("Put the apple in the fridge", model=ModelConfig(provider="offline"))
        wait_for(lambda: live.status == Status.READY, 60, "ready")
        live.run()
        wait_for(lambda: app.counts["motion"] > 0 or live.status != Status.RUNNING, 60, "motion")
        live.pause()
        wait_for(lambda: live.status != Status.RUNNING, 30, "Pause to take")
        assert live.status in (Status.PAUSED, Status.SUCCEEDED, Status.FAILED)
    finally:
        live.set_speed(10.0)
        live.reset()
        wait_for(lambda: live.status == Status.IDLE, 30, "idle")


class _Breaks:
    """A world whose first subgoal raises what no handler expects (a bug, a native fault)."""

    def __init__(self, world: Any) -> None:
        self._world = world
        self.broke = False

    def __getattr__(self, name: str) -> Any:
        return getattr(self._world, name)

    def execute(self, *a: Any, **kw: Any) -> Any:
        if not self.broke:
            self.broke = True
            raise OverflowError("timeout value is too large")
        return self._world.execute(*a, **kw)


def test_the_runner_survives_an_exception_and_writes_the_episode(tmp_path: Path) -> None:
    from workbench.session.live_world import default_world_factory

    live = LiveSession(
        LiveConfig(sessions_root=tmp_path, speed=10.0),
        world_factory=lambda scene, cfg: _Breaks(default_world_factory(scene, cfg)),
    )
    with live:
        assert live.wait_ready(120)
        live.plan("Put the apple in the fridge")
        wait_for(lambda: live.status == Status.READY, 60, "ready")
        first = live.session_dir
        live.step()
        wait_for(lambda: live.status not in (Status.RUNNING,), 60, "the step to end")
        assert live.status == Status.FAILED and "internal error: OverflowError" in live.detail
        assert (first / "session.json").is_file() and (first / "transcript.md").is_file()
        live.plan("Put the apple in the fridge")  # the runner still takes commands
        wait_for(lambda: live.status == Status.READY and live.session_dir != first, 60, "again")


# -- greyed out, hidden, other fields, uploads, share tunnels ---------------------------------------
def test_only_enabled_visible_controls_change_and_only_their_value(
    app: WorkbenchApp, client: ViserClient
) -> None:
    rp = app.run_panel
    before = len(app.controls.refused)
    client.set("Status", "succeeded")  # a read-only (disabled) field
    client.set("Base URL", "http://evil.example/v1")  # hidden
    client.set("Instruction", "Put the mug in the sink", disabled=True)  # more than a value
    client.send(
        {"type": "GuiUpdateMessage", "uuid": client.wait_for_control("Plan"), "updates": {}}
    )
    client.set("Follow camera", "yes")  # not a bool
    client.set("Instruction", "x" * 300_000)  # longer than any control takes
    settle(app, client, before + 6)
    assert rp.status.value != "succeeded" and rp.base_url.value == ""
    assert not rp.instruction.disabled and rp.instruction.value != "Put the mug in the sink"
    assert rp.follow.value is True
    reasons = [r for _, r in app.controls.refused[before:]]
    assert reasons[0] == "it is disabled" and reasons[1] == "it is hidden"
    assert all("only its value may change" in r for r in reasons[2:4])
    assert reasons[4] == "not true or false" and "longer than" in reasons[5]


def test_uploads_share_tunnels_and_other_messages_are_dropped(
    app: WorkbenchApp, client: ViserClient
) -> None:
    before = len(app.controls.refused)
    plan = client.wait_for_control("Plan")
    client.send(
        {
            "type": "FileTransferStartUpload",
            "source_component_uuid": plan,
            "transfer_uuid": "t1",
            "filename": "x.py",
            "mime_type": "text/plain",
            "part_count": 0,
            "size_bytes": 0,
        }
    )
    client.send({"type": "ShareUrlRequest"})
    settle(app, client, before + 2)
    assert {w for w, _ in app.controls.refused[before:]} == {
        "FileTransferStartUpload",
        "ShareUrlRequest",
    }
    assert app.live.status != Status.PLANNING
    assert isinstance(app.run_panel.plan_button.value, bool)


def test_a_button_pressed_twice_before_the_runner_takes_it_is_queued_once() -> None:
    c = Controls(1.0)
    assert c.put("inject", "door_closed") and not c.put("inject", "door_closed")
    assert c.put("inject", "slip")
    cmd = c.queue.get_nowait()
    c.taken(cmd)
    assert c.put("inject", "door_closed")
    assert Controls(1e-300).speed == 0.25


def test_serve_binds_beyond_loopback_only_when_told(tmp_path: Path) -> None:
    from workbench.core.errors import ConfigError
    from workbench.ui.cli import check_bind, parse_endpoints

    assert check_bind("127.0.0.1", False) is None
    with pytest.raises(ConfigError, match="--allow-remote"):
        check_bind("0.0.0.0", False)
    assert "spend the API key" in (check_bind("0.0.0.0", True) or "")
    assert parse_endpoints(["a=http://h:1/v1", "b.2=https://x/v1"]) == (
        ("a", "http://h:1/v1"),
        ("b.2", "https://x/v1"),
    )
    for bad in (["nohost"], ["a=ftp://x"], ["a=http://x", "a=http://y"], ["default=http://x"]):
        with pytest.raises(ConfigError):
            parse_endpoints(bad)


def test_serve_refuses_a_remote_bind_in_one_line() -> None:
    import subprocess
    import sys

    p = subprocess.run(
        [sys.executable, "-m", "workbench.cli", "serve", "--host", "0.0.0.0", "--port", "0"],
        capture_output=True,
        text=True,
        timeout=120,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )
    assert p.returncode == 2
    lines = [ln for ln in p.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and "--allow-remote" in lines[0] and "Traceback" not in p.stderr


# -- what already held, and must keep holding ---------------------------------------------------
def test_no_code_path_unpickles_evaluates_or_loads_unsafe_yaml() -> None:
    import re

    root = Path(__file__).resolve().parents[1] / "workbench"
    banned = re.compile(
        r"\bimport pickle\b|\bpickle\.|\bmarshal\.loads|\bshelve\.|(?<![\w.])eval\(|(?<![\w.])exec\("
        r"|yaml\.load\((?!.*Loader=_YamlLoader)|yaml\.unsafe_load|yaml\.Loader\b|yaml\.UnsafeLoader"
    )
    found = [
        f"{p.relative_to(root)}:{n}"
        for p in root.rglob("*.py")
        for n, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1)
        if banned.search(line)
    ]
    assert found == []
    import importlib

    import yaml

    scene_file = importlib.import_module("workbench.sim.scene_file")
    assert issubclass(scene_file._YamlLoader, yaml.SafeLoader)  # the one yaml.load


def test_an_instruction_from_the_browser_is_capped(app: WorkbenchApp) -> None:
    with pytest.raises(CommandRefused, match="too long"):
        app.live.plan("put the apple away " * 2000)


def test_a_kill_9_mid_episode_leaves_every_event_readable(tmp_path: Path) -> None:
    import json
    import signal
    import subprocess
    import sys

    from workbench.session.export import read_events

    out = tmp_path / "s"
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "workbench.cli",
            "run",
            "--instruction",
            "Put a chilled apple slice on the dining table",
            "--out",
            str(out),
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        events = out / "events.jsonl"
        wait_for(
            lambda: events.is_file() and '"subgoal_started"' in events.read_text(), 120, "a step"
        )
        proc.send_signal(signal.SIGKILL)
        proc.wait(30)
    finally:
        if proc.poll() is None:
            proc.kill()
    lines = events.read_text(encoding="utf-8").splitlines()
    assert all(json.loads(line)["kind"] for line in lines)
    assert len(read_events(out)) == len(lines) and lines
