"""Registries keyed by versioned ids: the only module-level state the workbench has."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Generic, TypeVar

from workbench.core.errors import ConfigError

T = TypeVar("T")


class Registry(Generic[T]):
    """A named mapping from id to entry, with a clear error for an unknown id.

    Entries are registered explicitly (``registry.register("kitchen-v1", entry)`` or as a
    decorator), never by import side effects of unrelated modules.
    """

    def __init__(self, kind: str) -> None:
        self.kind = kind
        self._entries: dict[str, T] = {}

    def register(self, key: str, entry: T | None = None) -> Callable[[T], T] | T:
        if entry is not None:
            self._add(key, entry)
            return entry

        def deco(obj: T) -> T:
            self._add(key, obj)
            return obj

        return deco

    def _add(self, key: str, entry: T) -> None:
        if key in self._entries:
            raise ValueError(f"{self.kind} {key!r} is registered twice")
        self._entries[key] = entry

    def get(self, key: str) -> T:
        try:
            return self._entries[key]
        except KeyError:
            known = ", ".join(sorted(self._entries)) or "none"
            raise ConfigError(f"unknown {self.kind} {key!r} (known: {known})") from None

    def __contains__(self, key: object) -> bool:
        return key in self._entries

    def __iter__(self) -> Iterator[str]:
        return iter(sorted(self._entries))

    def keys(self) -> list[str]:
        return sorted(self._entries)

    def items(self) -> list[tuple[str, T]]:
        return sorted(self._entries.items())
