"""The ``--backend`` options that ``run``, ``serve`` and ``eval`` share, and the
:class:`~workbench.session.runner.ModelConfig` they describe.

They live in the session layer because what they build is a session's model configuration;
the command-line modules of every layer above (evals, ui, the top-level ``workbench``) read
them from here. The runner and the cache are imported only when a config is built, so adding
the options to a parser stays cheap.
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from workbench.core.errors import ConfigError

if TYPE_CHECKING:
    from workbench.session.runner import ModelConfig


def add_model_args(p: argparse.ArgumentParser) -> None:
    """The backend options shared by run, serve and eval."""
    p.add_argument(
        "--backend", default="offline", help="offline (default), openai, or replay (see --session)"
    )
    p.add_argument("--base-url", help="OpenAI-compatible endpoint, e.g. http://127.0.0.1:8000/v1")
    p.add_argument("--model", help="model name at the endpoint")
    p.add_argument("--vision-model", help="model for the validity and feedback calls")
    p.add_argument("--temperature", type=float)
    p.add_argument("--max-tokens", type=int)
    p.add_argument("--no-stream", action="store_true", help="ask the endpoint for whole answers")
    p.add_argument(
        "--session",
        metavar="PATH",
        help="for --backend replay: the recorded session (directory or session.json) to answer from",
    )


def model_config_from_args(
    args: argparse.Namespace, chunk_delay_s: float = 0.0, cache: bool = False
) -> ModelConfig:
    """The :class:`ModelConfig` the backend options describe.

    Args:
        cache: Answer repeated calls from the response cache (``$WORKBENCH_CACHE_DIR`` or
            ``.cache/llm/``) for providers worth caching (remote models; not ``offline``).
    """
    from workbench.llm.cache import cached_by_default, default_cache_dir
    from workbench.session.runner import ModelConfig

    if args.session and args.backend != "replay":
        raise ConfigError(f"--session is for --backend replay, not {args.backend}")
    cache_dir = str(default_cache_dir()) if cache and cached_by_default(args.backend) else None
    return ModelConfig(
        provider=args.backend,
        model=args.model,
        base_url=args.base_url,
        vision_model=args.vision_model,
        temperature=args.temperature,
        max_tokens=args.max_tokens,
        stream=not args.no_stream,
        session=args.session,
        chunk_delay_s=chunk_delay_s,
        cache_dir=cache_dir,
    )
