"""A session as a 3D replay that opens in any browser: viser's scene recording and its client.

The episode's motion comes from :func:`workbench.session.episode_motion.record_motion` (the
recorded world rebuilt and the episode run again from its recorded answers). It is drawn by the
same :class:`~workbench.ui.scene3d.SceneView` as the live 3D view, on a viser server that no
browser ever connects to, while viser's scene serializer records every message, with the
episode's clock between them: 1/30 s per motion frame, a pause after each step. A caption over
the agent says which subgoal is being executed and how it ended.

The folder written by :func:`write_replay3d`:

- ``index.html``: viser's web client with the recording inside it. It opens straight from disk
  (``file://``) or from any static file server, with nothing of ours installed.
- ``replay.viser``: the recording on its own, and ``viewer.html``, viser's client unchanged,
  which plays it from a static server as ``viewer.html?playbackPath=replay.viser``.
- ``replay.json``: what was recorded (session, scene, duration, steps, whether the rebuilt
  episode matched the recording).
"""

from __future__ import annotations

import base64
import contextlib
import html
import io
import json
import zipfile
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from workbench.core.errors import ConfigError
from workbench.session.episode_motion import (
    FRAME_DT,
    Ended,
    EpisodeMotion,
    Frame,
    Injected,
    StepFinished,
    StepStarted,
    record_motion,
)
from workbench.ui.scene3d import SceneView

STEP_PAUSE_S = 0.8
"""Replay time the world holds still after each step, so its outcome can be read."""
END_HOLD_S = 2.0
"""Replay time the last scene is shown before the replay starts over."""
FILES = ("index.html", "replay.viser", "viewer.html", "replay.json")


@dataclass(frozen=True)
class Replay3D:
    """What :func:`write_replay3d` wrote."""

    directory: str
    session_id: str
    scene: str
    instruction: str
    duration_s: float
    """Length of the replay (episode time plus the pauses)."""
    frames: int
    steps: int
    identical: bool
    """Whether the rebuilt episode did exactly what the recording did."""
    divergence: str | None
    viser_version: str
    notes: tuple[str, ...] = ()
    """How the recording was read, where a person should know (a torn ``session.json``); not
    written into ``replay.json``."""

    @property
    def index(self) -> Path:
        return Path(self.directory) / "index.html"


def _client_html() -> str:
    import viser

    path = Path(viser.__file__).parent / "client" / "build" / "index.html"
    if not path.is_file():
        raise ConfigError(f"this viser ({viser.__version__}) ships no web client at {path}")
    return path.read_text(encoding="utf-8")


def _with_recording(client: str, recording: bytes, title: str) -> str:
    """viser's client page with ``recording`` embedded (what ``StateSerializer.as_html`` does)."""
    data = base64.b64encode(recording).decode("ascii")
    inject = (
        f'<script>window.__VISER_EMBED_DATA__="{data}";'
        "window.__VISER_EMBED_CONFIG__={darkMode:false};</script>"
    )
    page = client.replace("<title>Viser</title>", f"<title>{html.escape(title)}</title>", 1)
    head_end = page.index("</head>")
    return page[:head_end] + inject + page[head_end:]


def _outcome(item: StepFinished) -> str:
    if item.success:
        return f"step {item.number}: {item.subgoal} ✓ done"
    return f"step {item.number}: {item.subgoal} ✗ failed ({item.reason or 'no reason given'})"


def record_scene(motion: EpisodeMotion) -> tuple[bytes, float, int]:
    """The replay as a viser recording: ``(bytes, duration in s, steps)``."""
    import viser

    # viser prints its address and "Server stopped" whatever ``verbose`` says; nobody connects
    # to this server, so neither means anything to the person.
    with contextlib.redirect_stdout(io.StringIO()):
        server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    try:
        view = SceneView(server)
        view.follow = False
        view.load(motion.geometry)
        position, look_at = view.home_view()
        server.initial_camera.position = position
        server.initial_camera.look_at = look_at
        caption = view.add_caption()
        caption.text = f"instruction: {motion.instruction}"
        recorder = server.get_scene_serializer()
        steps, duration = 0, 0.0

        def wait(seconds: float) -> None:
            nonlocal duration
            recorder.insert_sleep(seconds)
            duration += seconds

        for item in motion.timeline:
            if isinstance(item, Frame):
                wait(FRAME_DT)
                view.apply(item.bodies, item.joints, item.target)
            elif isinstance(item, StepStarted):
                steps += 1
                again = f" (attempt {item.attempt})" if item.attempt > 1 else ""
                caption.text = f"step {item.number}: {item.subgoal}{again}"
            elif isinstance(item, StepFinished):
                view.show_parts(item.parts)
                caption.text = _outcome(item)
                wait(STEP_PAUSE_S)
            elif isinstance(item, Injected):
                caption.text = f"{caption.text} · injected {item.kind}: {item.detail}"
            elif isinstance(item, Ended):
                verdict = "succeeded" if item.success else "failed"
                caption.text = f"episode {verdict} ({item.stop_reason}): {motion.instruction}"
        wait(END_HOLD_S)
        return recorder.serialize(), duration, steps
    finally:
        with contextlib.redirect_stdout(io.StringIO()):
            server.stop()


def _target(out: str | Path) -> Path:
    """The replay's folder: new, empty, or holding an earlier replay (which is replaced)."""
    target = Path(out).expanduser()
    if target.exists() and not target.is_dir():
        raise ConfigError(f"{target} is a file; give a folder for the 3D replay")
    if target.is_dir():
        foreign = sorted(p.name for p in target.iterdir() if p.name not in FILES)
        if foreign:
            raise ConfigError(
                f"{target} already holds other files ({', '.join(foreign[:3])}); "
                "give a new or empty folder for the 3D replay"
            )
    return target


def write_replay3d(motion: EpisodeMotion, out: str | Path) -> Replay3D:
    """Write the 3D replay of ``motion`` into the folder ``out`` (created if missing).

    Raises:
        ConfigError: ``out`` is a file, or a folder that holds something other than a replay.
    """
    import viser

    target = _target(out)
    client = _client_html()
    recording, duration, steps = record_scene(motion)
    target.mkdir(parents=True, exist_ok=True)
    title = f"Replay {motion.session_id} · {motion.instruction}"
    (target / "index.html").write_text(_with_recording(client, recording, title), "utf-8")
    (target / "viewer.html").write_text(client, encoding="utf-8")
    (target / "replay.viser").write_bytes(recording)
    result = Replay3D(
        directory=str(target),
        session_id=motion.session_id,
        scene=motion.scene,
        instruction=motion.instruction,
        duration_s=round(duration, 3),
        frames=motion.frames,
        steps=steps,
        identical=motion.identical,
        divergence=motion.divergence,
        viser_version=viser.__version__,
        notes=tuple(motion.notes),
    )
    manifest = {k: v for k, v in asdict(result).items() if k not in ("directory", "notes")}
    (target / "replay.json").write_text(json.dumps(manifest, indent=2) + "\n", encoding="utf-8")
    return result


def export_replay3d(source: str | Path, out: str | Path, planner: str | None = None) -> Replay3D:
    """Rebuild the session at ``source`` and write its 3D replay into ``out``.

    Args:
        source: A session directory or its ``session.json``.
        out: The replay's folder.
        planner: The planner the person chose instead of the recorded one; without it the
            recorded planner must be a registered id (nothing a session names is imported).

    Raises:
        ConfigError: ``source`` is not a readable session, its world cannot be rebuilt, its
            planner is not a registered id (and ``planner`` is not given), or ``out`` cannot
            take the replay.
    """
    _target(out)
    return write_replay3d(record_motion(source, planner=planner), out)


def zip_replay3d(directory: str | Path, session_id: str) -> tuple[str, bytes]:
    """The replay folder zipped in memory, for a browser download."""
    folder = Path(directory)
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as z:
        for name in FILES:
            if (folder / name).is_file():
                z.write(folder / name, f"replay-{session_id}/{name}")
    return f"replay-{session_id}.zip", buf.getvalue()


def decode_recording(data: bytes) -> dict[str, Any]:
    """A ``.viser`` recording's metadata and messages (``durationSeconds``, ``messages``)."""
    import msgspec
    import zstandard

    size = int.from_bytes(data[:8], "little")
    inner = zstandard.ZstdDecompressor().decompress(data[8:], max_output_size=size)
    n = int.from_bytes(inner[:8], "little")
    return msgspec.msgpack.decode(inner[8 : 8 + n])


__all__ = [
    "Replay3D",
    "decode_recording",
    "export_replay3d",
    "record_scene",
    "write_replay3d",
    "zip_replay3d",
]
