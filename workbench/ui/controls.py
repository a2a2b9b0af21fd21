"""The browser chooses only among what the server offers: every control value is checked.

viser applies a browser's ``GuiUpdateMessage`` to the control it names after converting the
value's type, but it does not check the value against the control: a page that speaks viser's
protocol can set a dropdown to a string that is not one of its options, a slider outside its
range, press a greyed-out button, or rewrite a control's other fields. :func:`guard_controls`
puts one check in front of viser's handler for every control of ``server.gui``, so no panel's
callback ever sees a value its control does not offer:

- only ``value`` may change (a browser never sends anything else);
- the control must be visible and enabled (a person cannot use a hidden or greyed-out one);
- a dropdown's or button group's value is one of its options; a slider's or number's is a finite
  number within its range; a checkbox's is a bool; a text's is a string of at most
  :data:`MAX_TEXT` characters; a vector's has the control's length, each entry finite and in range.

Anything else is dropped and logged (``refused`` lists it), and the browser is sent the
control's real value back, so its page shows what the server holds. The messages by which a
browser would upload a file (into any control), open a public share tunnel, or trigger hold
buttons, forms and commands (none of which the workbench has) are dropped altogether.
"""

from __future__ import annotations

import inspect
import logging
import math
import threading
from typing import Any

import viser
from viser import _messages

logger = logging.getLogger(__name__)

MAX_TEXT = 200_000
"""The longest text a control takes from a browser (the prompt editors are the longest)."""


class ControlGuard:
    """The check in front of viser's handlers of what a browser sends (see the module docstring).

    Args:
        server: the server whose shared GUI (``server.gui``) is guarded.

    Raises:
        RuntimeError: this viser does not have the handlers the guard wraps (the workbench
            would rather not serve than serve unchecked).
    """

    def __init__(self, server: viser.ViserServer) -> None:
        self.server = server
        self.refused: list[tuple[str, str]] = []
        """``(what, reason)`` of every message dropped, newest last (at most 200 kept)."""
        self._lock = threading.Lock()
        self._gui = server.gui
        try:
            interface = self._gui._websock_interface
            self._inputs = self._gui._gui_input_handle_from_uuid
            handlers = interface._incoming_handlers
            self._update = self._take(interface, handlers, _messages.GuiUpdateMessage)
            # Nothing of the workbench takes a file from the browser (an upload names any
            # control and would set its value to a file), shares the server through a public
            # tunnel, or has hold buttons, forms or commands: those messages are dropped.
            dropped = (
                _messages.FileTransferStartUpload,
                _messages.FileTransferPart,
                _messages.ShareUrlRequest,
                _messages.ShareUrlDisconnect,
                _messages.GuiButtonHoldMessage,
                _messages.GuiFormSubmitMessage,
                _messages.CommandTriggerMessage,
            )
            for cls in dropped:
                self._take(interface, handlers, cls)
                interface.register_handler(cls, self._dropper(cls.__name__))
        except AttributeError as e:
            raise RuntimeError(f"cannot guard this viser's controls: {e}") from None
        interface.register_handler(_messages.GuiUpdateMessage, self._handle)

    @staticmethod
    def _take(interface: Any, handlers: dict[Any, list[Any]], cls: Any) -> list[Any]:
        """Unregister (and return) every handler viser has for messages of ``cls``."""
        taken = list(handlers.get(cls, ()))
        for h in taken:
            interface.unregister_handler(cls, h)
        return taken

    def _note(self, what: str, reason: str) -> None:
        logger.warning("ignored a browser's %s: %s", what, reason)
        with self._lock:
            self.refused.append((what, reason))
            del self.refused[:-200]

    def _dropper(self, name: str) -> Any:
        def drop(client_id: Any, message: Any) -> None:
            self._note(name, "the workbench takes no such message")

        return drop

    async def _handle(self, client_id: Any, message: Any) -> None:
        handle = self._inputs.get(message.uuid)
        if handle is None or handle._impl.removed:
            return
        reason = refusal(handle._impl, message.updates)
        if reason is not None:
            label = str(getattr(handle._impl.props, "label", message.uuid))
            self._note(f"update of {label!r}", reason)
            self._send_back(client_id, message.uuid, handle._impl.value)
            return
        for h in self._update:
            result = h(client_id, message)
            if inspect.isawaitable(result):
                await result

    def _send_back(self, client_id: Any, uuid: str, value: Any) -> None:
        client = self.server.get_clients().get(client_id)
        if client is None:
            return
        try:
            client._websock_connection.queue_message(
                _messages.GuiUpdateMessage(uuid, {"value": value})
            )
        except Exception:  # noqa: BLE001 - a tab that just closed
            logger.debug("sending a control's value back failed", exc_info=True)


def refusal(state: Any, updates: Any) -> str | None:
    """Why ``updates`` from a browser may not be applied to the control ``state``, or ``None``."""
    if not isinstance(updates, dict) or set(updates) != {"value"}:
        return f"only its value may change, not {sorted(map(str, updates or {}))}"
    props = state.props
    if not getattr(props, "visible", True):
        return "it is hidden"
    if getattr(props, "disabled", False):
        return "it is disabled"
    return value_refusal(state.value, props, updates["value"], state.is_button)


def value_refusal(current: Any, props: Any, value: Any, is_button: bool = False) -> str | None:
    """Why ``value`` is not one the control (``props``, holding ``current``) offers."""
    if is_button:
        return None if isinstance(value, bool) else "a button press is true or false"
    options = getattr(props, "options", None)
    if options is not None:
        return None if isinstance(value, str) and value in options else "not one of its options"
    if isinstance(current, bool):
        return None if isinstance(value, bool) else "not true or false"
    if isinstance(current, str):
        if not isinstance(value, str):
            return "not text"
        return None if len(value) <= MAX_TEXT else f"longer than {MAX_TEXT} characters"
    if isinstance(current, (int, float)):
        return _number_refusal(value, getattr(props, "min", None), getattr(props, "max", None))
    if isinstance(current, tuple):
        if not isinstance(value, (list, tuple)) or len(value) != len(current):
            return f"not {len(current)} values"
        lows = getattr(props, "min", None) or (None,) * len(current)
        highs = getattr(props, "max", None) or (None,) * len(current)
        if not isinstance(lows, (list, tuple)):
            lows = (lows,) * len(current)
        if not isinstance(highs, (list, tuple)):
            highs = (highs,) * len(current)
        for v, lo, hi in zip(value, lows, highs, strict=False):
            why = _number_refusal(v, lo, hi)
            if why is not None:
                return why
        return None
    return f"a value of type {type(current).__name__} is not taken from a browser"


def _number_refusal(value: Any, lo: Any, hi: Any) -> str | None:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return "not a number"
    if not math.isfinite(value):
        return "not a finite number"
    if lo is not None and value < lo or hi is not None and value > hi:
        return f"outside its range [{lo}, {hi}]"
    return None
