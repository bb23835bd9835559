"""Wording shared by the commands' messages."""

from __future__ import annotations

__all__ = ["plural"]


def plural(n: int, word: str, many: str | None = None) -> str:
    """``"1 run"``, ``"42 runs"``, ``"0 runs"``; ``many`` for an irregular plural."""
    return f"{n} {word if n == 1 else many or word + 's'}"
