"""Wording shared by the commands' messages."""

from __future__ import annotations

__all__ = ["plural"]


def plural(n: int, word: str, many: str | None = None) -> str:
    """``"1 run"``, ``"42 runs"``, ``"0 runs"``, ``"2 matches"``; ``many`` for an irregular plural."""
    if n == 1:
        return f"{n} {word}"
    return f"{n} {many or word + ('es' if word.endswith(('ch', 'sh', 's', 'x')) else 's')}"
