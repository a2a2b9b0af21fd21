"""The chat-model providers by id, and :func:`make_model` to build one from options.

Providers are addressed as ``provider/model`` (``openai/gpt-4o-mini``) or by provider id plus
options (``make_model("openai", base_url=..., model=...)``). A session records a model's
``config()``; :func:`model_from_config` rebuilds the model from it. Provider modules are
imported only when their provider is built.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable, Mapping
from typing import Any

from workbench.core.errors import ConfigError
from workbench.core.registry import Registry
from workbench.llm.protocol import ChatModel

ProviderFactory = Callable[..., ChatModel]

PROVIDERS: Registry[ProviderFactory] = Registry("LLM provider")
"""Factories keyed by provider id; each takes the provider's options as keyword arguments."""


def _bind(backend: str, cls: type, options: dict[str, Any]) -> None:
    """Check ``options`` against ``cls``'s constructor, with a one-line error naming them."""
    params = inspect.signature(cls).parameters
    allowed = [n for n, p in params.items() if p.kind in (p.KEYWORD_ONLY, p.POSITIONAL_OR_KEYWORD)]
    unknown = sorted(set(options) - set(allowed))
    if unknown:
        raise ConfigError(
            f"unknown option(s) for {backend}: {', '.join(unknown)} "
            f"(allowed: {', '.join(allowed) or 'none'})"
        )
    missing = [
        n for n in allowed if params[n].default is inspect.Parameter.empty and n not in options
    ]
    if missing:
        raise ConfigError(f"{backend} needs option(s): {', '.join(missing)}")


@PROVIDERS.register("offline")
def _offline(**options: Any) -> ChatModel:
    from workbench.llm.offline import OfflineReasoner

    model = options.pop("model", None)
    if "model" in inspect.signature(OfflineReasoner).parameters:
        if model is not None:
            options["model"] = model
    elif model is not None and model != OfflineReasoner.model:
        raise ConfigError(f"offline has one model, {OfflineReasoner.model!r}, not {model!r}")
    _bind("offline", OfflineReasoner, options)
    return OfflineReasoner(**options)


@PROVIDERS.register("openai")
def _openai(**options: Any) -> ChatModel:
    from workbench.llm.openai_provider import OpenAIProvider

    missing = [k for k in ("base_url", "model") if not options.get(k)]
    if missing:
        raise ConfigError(
            f"openai needs {' and '.join(missing)} "
            "(e.g. base_url='http://127.0.0.1:8000/v1', model='<the server's model name>')"
        )
    _bind("openai", OpenAIProvider, options)
    return OpenAIProvider(**options)


@PROVIDERS.register("replay")
def _replay(**options: Any) -> ChatModel:
    from workbench.llm.replay import ReplayModel

    if not options.get("session"):
        raise ConfigError(
            "replay needs a session: the recorded session's directory or its session.json "
            "(--session PATH)"
        )
    _bind("replay", ReplayModel, options)
    return ReplayModel(**options)


def make_model(backend: str, **options: Any) -> ChatModel:
    """Build a chat model.

    Args:
        backend: A provider id (``offline``, ``openai``, ``replay``) or ``provider/model``.
        **options: The provider's constructor options. ``cache_dir`` wraps the model in a
            :class:`~workbench.llm.cache.CachedModel` over that directory. ``provider``, as
            found in a recorded ``config()``, must agree with ``backend``.

    Raises:
        ConfigError: unknown provider (the message lists the known ones), or bad options.
    """
    if not isinstance(backend, str) or not backend.strip():
        raise ConfigError(f"no LLM provider given (known: {', '.join(PROVIDERS.keys())})")
    provider, _, model = backend.strip().partition("/")
    if model:
        if options.get("model") not in (None, model):
            raise ConfigError(f"model given twice: {backend!r} and model={options['model']!r}")
        options["model"] = model
    recorded = options.pop("provider", provider)
    if recorded != provider:
        raise ConfigError(f"config is for provider {recorded!r}, not {provider!r}")
    cache_dir = options.pop("cache_dir", None)
    factory = PROVIDERS.get(provider)
    chat_model = factory(**options)
    if cache_dir is not None:
        from workbench.llm.cache import CachedModel

        chat_model = CachedModel(chat_model, cache_dir)
    return chat_model


def model_from_config(config: Mapping[str, Any]) -> ChatModel:
    """Rebuild a model from what its ``config()`` returned (as recorded in a session)."""
    options = dict(config)
    provider = options.pop("provider", None)
    if not provider:
        raise ConfigError("model config has no 'provider'")
    return make_model(str(provider), **options)
