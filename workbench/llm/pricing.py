"""What a chat-model call cost: USD per million input and output tokens, per model.

The default table is small and dated (it covers the two OpenAI models the paper's setting
needs); anything else is unknown and costs ``None`` rather than a guess. A person can supply
their own prices (``{"my-model": (0.2, 0.8)}``), which take precedence over the defaults.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

from workbench.core.errors import ConfigError
from workbench.llm.protocol import Usage


@dataclass(frozen=True)
class ModelPrice:
    """USD per million tokens for one model."""

    input_per_mtok: float
    """Price of a million prompt tokens."""
    output_per_mtok: float
    """Price of a million completion tokens."""

    def cost(self, usage: Usage) -> float:
        return (
            usage.prompt_tokens * self.input_per_mtok
            + usage.completion_tokens * self.output_per_mtok
        ) / 1_000_000


DEFAULT_PRICES: Mapping[str, ModelPrice] = {
    "gpt-4o": ModelPrice(2.50, 10.00),
    "gpt-4o-mini": ModelPrice(0.15, 0.60),
}
"""OpenAI list prices (standard tier) for the models the defaults know about."""

PriceSpec = ModelPrice | tuple[float, float] | list[float] | Mapping[str, float]
"""A price as a person may write it: ``ModelPrice``, ``(input, output)`` or
``{"input": ..., "output": ...}`` (USD per million tokens)."""

_SNAPSHOT = re.compile(r"-\d{4}-\d{2}-\d{2}$")


def _as_price(model: str, spec: Any) -> ModelPrice:
    if isinstance(spec, ModelPrice):
        return spec
    try:
        if isinstance(spec, Mapping):
            if set(spec) != {"input", "output"}:
                raise ValueError
            inp, out = spec["input"], spec["output"]
        else:
            inp, out = spec
        price = ModelPrice(float(inp), float(out))
    except (TypeError, ValueError):
        raise ConfigError(
            f"bad price for model {model!r}: expected (input, output) or "
            "{'input': x, 'output': y} in USD per million tokens"
        ) from None
    if price.input_per_mtok < 0 or price.output_per_mtok < 0:
        raise ConfigError(f"bad price for model {model!r}: prices must not be negative")
    return price


def price_table(overrides: Mapping[str, PriceSpec] | None = None) -> dict[str, ModelPrice]:
    """The default prices with ``overrides`` (validated) on top."""
    table = dict(DEFAULT_PRICES)
    for model, spec in (overrides or {}).items():
        table[model] = _as_price(model, spec)
    return table


def lookup_price(model: str, table: Mapping[str, ModelPrice]) -> ModelPrice | None:
    """The price of ``model``; a dated snapshot (``gpt-4o-2024-08-06``) falls back to its base."""
    if model in table:
        return table[model]
    base = _SNAPSHOT.sub("", model)
    return table.get(base)


def cost_usd(model: str, usage: Usage, table: Mapping[str, ModelPrice]) -> float | None:
    """What ``usage`` cost on ``model``, or ``None`` when the model's price is unknown."""
    price = lookup_price(model, table)
    return None if price is None else price.cost(usage)


def sum_costs(costs: Iterable[float | None]) -> float | None:
    """The total of the known costs; ``None`` when no cost is known (a free call counts 0)."""
    known = [c for c in costs if c is not None]
    return round(sum(known), 6) if known else None
