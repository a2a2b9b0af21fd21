"""What each type of the domain table is, in a line of general knowledge (``descriptions.yaml``).

The offline reasoner reads a phrase that describes a thing ("something you would cut bread
with") by the meaning of these lines (:mod:`workbench.language.meaning`).
"""

from __future__ import annotations

from importlib import resources

import yaml

from workbench.core.errors import ConfigError


def load_descriptions(text: str, source: str = "descriptions.yaml") -> dict[str, str]:
    """``{type: description}``; a clear error for anything but one line of text per type."""
    data = yaml.safe_load(text)
    if not isinstance(data, dict) or not all(
        isinstance(k, str) and isinstance(v, str) and v.strip() for k, v in data.items()
    ):
        raise ConfigError(f"{source}: expected 'Type: description' lines")
    return {k: " ".join(v.split()) for k, v in data.items()}


DESCRIPTIONS: dict[str, str] = load_descriptions(
    resources.files("workbench.domain").joinpath("descriptions.yaml").read_text(encoding="utf-8")
)
