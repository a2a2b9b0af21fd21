"""Grounding free-text object names ("coffee maker", "the table", "a knife") to a scene's types."""

from __future__ import annotations

import re
from dataclasses import dataclass
from difflib import get_close_matches

from workbench.domain import ALFRED

_ARTICLES = re.compile(r"\b(the|a|an|some|one|another|other|of|its|it)\b")

_SLICE_WORDS = re.compile(r"\b(slice|slices|sliced|piece|pieces|chopped|cut)\b")


@dataclass(frozen=True)
class Grounding:
    """The result of grounding one name."""

    text: str
    type: str | None
    """The scene type, or ``None`` when nothing in the scene fits."""
    exact: bool
    """True when the name was a type name (up to case and spacing), not a synonym or guess."""


def _key(text: str) -> str:
    text = re.sub(r"([a-z])([A-Z])", r"\1 \2", text)
    text = text.lower().replace("_", " ").replace("-", " ")
    text = re.sub(r"[^a-z0-9 ]", " ", text)
    text = _ARTICLES.sub(" ", text)
    return re.sub(r"\s+", "", text)


SYNONYMS: dict[str, tuple[str, ...]] = {_key(p): c for p, c in ALFRED.synonyms.items()}
"""Phrasings that do not reduce to a type name by spacing and case alone, keyed as names are
looked up (lower case, no spaces or articles): the domain table's natural names."""


def _singular(key: str) -> str:
    for suffix, repl in (("ies", "y"), ("ves", "f"), ("oes", "o"), ("shes", "sh"), ("ches", "ch")):
        if key.endswith(suffix) and len(key) > len(suffix) + 2:
            return key[: -len(suffix)] + repl
    if key.endswith("s") and not key.endswith("ss") and len(key) > 3:
        return key[:-1]
    return key


class Grounder:
    """Maps names to the types of one vocabulary; deterministic and cheap."""

    def __init__(self, types: list[str]) -> None:
        self.types = sorted(set(types))
        self._by_key = {_key(t): t for t in self.types}

    def ground(self, text: str) -> Grounding:
        raw = text.strip().strip("\"'`*.,;:")
        if not raw:
            return Grounding(text, None, False)
        if raw in self.types:
            return Grounding(text, raw, True)
        lowered = raw.lower()
        sliced = bool(_SLICE_WORDS.search(lowered))
        base = _SLICE_WORDS.sub(" ", lowered) if sliced else lowered
        key = _key(base)
        if key.endswith("sliced"):
            sliced, key = True, key[: -len("sliced")]
        if not key:
            return Grounding(text, None, False)
        found, exact = self._lookup(key)
        if found is None:
            return Grounding(text, None, False)
        if sliced and not found.endswith("Sliced"):
            piece = found + "Sliced"
            if piece in self._by_key.values():
                return Grounding(text, piece, exact)
        return Grounding(text, found, exact)

    def _lookup(self, key: str) -> tuple[str | None, bool]:
        for k in (key, _singular(key)):
            if k in self._by_key:
                return self._by_key[k], True
        for k in (key, _singular(key)):
            for cand in SYNONYMS.get(k, ()):
                if cand in self._by_key.values():
                    return cand, False
        # A name with extra words ("kitchen counter top", "red apple"): the longest type key
        # that ends the phrase, then one that it contains.
        for k in sorted(self._by_key, key=len, reverse=True):
            if len(k) >= 3 and (key.endswith(k) or _singular(key).endswith(k)):
                return self._by_key[k], False
        for syn, cands in sorted(SYNONYMS.items(), key=lambda kv: -len(kv[0])):
            if len(syn) >= 4 and key.endswith(syn):
                for cand in cands:
                    if cand in self._by_key.values():
                        return cand, False
        close = get_close_matches(key, list(self._by_key), n=1, cutoff=0.78)
        if close:
            return self._by_key[close[0]], False
        close = get_close_matches(key, list(SYNONYMS), n=1, cutoff=0.78)
        if close:
            for cand in SYNONYMS[close[0]]:
                if cand in self._by_key.values():
                    return cand, False
        return None, False
