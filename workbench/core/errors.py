"""Typed errors. Library code raises these; the CLI and the UI decide how a person sees them."""

from __future__ import annotations


class WorkbenchError(Exception):
    """Base of every error the workbench raises on purpose. ``str(e)`` is a one-line reason."""


class ConfigError(WorkbenchError):
    """Bad input from a person: an unknown scene, an empty instruction, a malformed file."""


class SceneFileError(ConfigError):
    """A scene file that does not load or validate; the message names the file and the field."""


class PromptError(ConfigError):
    """A prompt template that does not load, validate or render."""


class LLMError(WorkbenchError):
    """A chat model call that failed (endpoint down, refused, malformed output)."""


class LLMConfigError(LLMError, ConfigError):
    """A chat model call that cannot succeed as configured (bad key, unknown model)."""


class CancelledError(WorkbenchError):
    """Work stopped because the person pressed Pause or Reset."""


class PlanParseError(WorkbenchError):
    """LLM output from which no usable plan could be read."""
