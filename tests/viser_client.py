"""A websocket client that speaks viser's protocol, as a foreign page or program would.

It connects as viser's own web client does (the ``viser-v<version>`` subprotocol), decodes what
the server sends (the GUI's controls with their uuids, labels, options and values; notifications;
file downloads), and sends ``GuiUpdateMessage``\\ s: setting a control's value or pressing a
button, with any value at all. The tests use it to probe the server the way an attacker would.
"""

from __future__ import annotations

import struct
import threading
import time
from typing import Any

import msgspec
import viser
import websockets.sync.client
import zstandard
from websockets.exceptions import ConnectionClosed, InvalidStatus


class Refused(Exception):
    """The server refused the handshake (``status`` is its HTTP status)."""

    def __init__(self, status: int) -> None:
        super().__init__(f"handshake refused with HTTP {status}")
        self.status = status


class ViserClient:
    """One connection; a background thread keeps reading and decoding what the server sends.

    Args:
        url: ``ws://host:port`` (a ``?token=...`` query is sent as it is).
        origin: the ``Origin`` header to send (``None`` sends none, as a program would).
        cookie: a ``Cookie`` header to send.

    Raises:
        Refused: the server answered the handshake with an HTTP error (a 403).
    """

    def __init__(self, url: str, origin: str | None = None, cookie: str | None = None) -> None:
        headers = {}
        if cookie:
            headers["Cookie"] = cookie
        try:
            self.ws = websockets.sync.client.connect(
                url,
                origin=origin,  # type: ignore[arg-type]
                additional_headers=headers,
                subprotocols=[f"viser-v{viser.__version__}"],  # type: ignore[list-item]
                max_size=64 * 1024 * 1024,
                open_timeout=10,
            )
        except InvalidStatus as e:
            raise Refused(e.response.status_code) from None
        self.controls: dict[str, dict[str, Any]] = {}
        """uuid → ``{"type", "label", "value", "props"}`` of every GUI control seen."""
        self.notifications: list[dict[str, Any]] = []
        self.downloads: list[str] = []
        """File names of the downloads the server started."""
        self.messages = 0
        self.closed = threading.Event()
        self._lock = threading.Lock()
        self._zstd = zstandard.ZstdDecompressor()
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()
        # viser counts a client as connected (and runs its callbacks for it) once the page
        # reports its camera, as viser's web client does right away.
        self.send(
            {
                "type": "ViewerCameraMessage",
                "wxyz": (1.0, 0.0, 0.0, 0.0),
                "position": (3.0, 3.0, 3.0),
                "fov": 1.0,
                "near": 0.01,
                "far": 100.0,
                "image_height": 600,
                "image_width": 800,
                "look_at": (0.0, 0.0, 0.0),
                "up_direction": (0.0, 0.0, 1.0),
            }
        )

    # -- receiving -------------------------------------------------------------------------
    def _read(self) -> None:
        try:
            while True:
                raw = self.ws.recv()
                if isinstance(raw, bytes):
                    self._decode(raw)
        except (ConnectionClosed, OSError):
            pass
        finally:
            self.closed.set()

    def _decode(self, raw: bytes) -> None:
        _, compressed = struct.unpack_from("<QQ", raw, 0)
        inner = self._zstd.decompress(raw[16 : 16 + compressed])
        batch = msgspec.msgpack.decode(inner)
        with self._lock:
            for m in batch.get("messages", ()):
                self.messages += 1
                self._apply(m)

    def _apply(self, m: dict[str, Any]) -> None:
        kind = m.get("type", "")
        if kind.startswith("Gui") and kind.endswith("Message") and "props" in m and "uuid" in m:
            props = m["props"] or {}
            self.controls[m["uuid"]] = {
                "type": kind,
                "label": props.get("label"),
                "value": m.get("value"),
                "props": props,
            }
        elif kind == "GuiUpdateMessage" and m.get("uuid") in self.controls:
            c = self.controls[m["uuid"]]
            for k, v in (m.get("updates") or {}).items():
                if k == "value":
                    c["value"] = v
                else:
                    c["props"][k] = v
        elif kind == "NotificationShowMessage":
            self.notifications.append(m)
        elif kind == "FileTransferStartDownload":
            self.downloads.append(m.get("filename", ""))

    # -- looking ---------------------------------------------------------------------------
    def wait_for_control(self, label: str, timeout: float = 20.0) -> str:
        """The uuid of the (last) control labelled ``label``, once the server has sent it."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            with self._lock:
                found = [u for u, c in self.controls.items() if c["label"] == label]
            if found:
                return found[-1]
            if self.closed.is_set():
                break
            time.sleep(0.05)
        raise AssertionError(f"no control labelled {label!r} arrived")

    def value(self, label: str) -> Any:
        return self.controls[self.wait_for_control(label)]["value"]

    # -- sending ---------------------------------------------------------------------------
    def send(self, message: dict[str, Any]) -> None:
        self.ws.send(msgspec.msgpack.encode(message))

    def set(self, label: str, value: Any, **more: Any) -> None:
        """Set the control labelled ``label`` to ``value`` (and any other fields ``more``)."""
        uuid = self.wait_for_control(label)
        self.send({"type": "GuiUpdateMessage", "uuid": uuid, "updates": {"value": value, **more}})

    def press(self, label: str) -> None:
        """Press the button labelled ``label`` (whether or not it is enabled)."""
        self.set(label, True)

    def close(self) -> None:
        self.ws.close()
        self._reader.join(5)
