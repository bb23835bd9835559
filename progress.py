"""Progress bars of the long commands (training, evaluation, watch, heat maps, set-play
clustering), through tqdm: one module every command imports (``soccerzoo.progress``).

:func:`progress_bar` is a ``tqdm`` bar on stderr with a label, or a stand-in that does nothing
where tqdm is not installed (it comes with the ``rl`` extra) or the caller turned it off. Like
tqdm with ``disable=None``, a bar shows only when stderr is a terminal: logs and pipes get no
bar lines.

:func:`tick` shows that an episode is moving (its step count) without slowing it down: the
bar redraws at most every ``mininterval`` seconds.
"""

from __future__ import annotations

import sys
from typing import Any

__all__ = ["progress_bar", "tick", "NoBar"]

TICK_EVERY = 64  # steps between updates of an episode's step count on the bar


class NoBar:
    """A progress bar that shows nothing (tqdm's methods the code here uses)."""

    n = 0

    def update(self, n: int = 1) -> None:
        self.n += n

    def set_postfix(self, *args: Any, **kwargs: Any) -> None:
        pass

    def set_postfix_str(self, *args: Any, **kwargs: Any) -> None:
        pass

    def set_description(self, *args: Any, **kwargs: Any) -> None:
        pass

    def write(self, text: str) -> None:
        print(text, file=sys.stderr)

    def close(self) -> None:
        pass

    def __enter__(self) -> NoBar:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


def progress_bar(total: int | None, desc: str | None, *, unit: str = "it", enabled: bool = True, leave: bool = True,
                 initial: int = 0) -> Any:  # fmt: skip
    """A labelled tqdm bar on stderr (``desc``), or a :class:`NoBar` (disabled, or no tqdm)."""
    if not enabled:
        return NoBar()
    try:
        from tqdm import tqdm
    except ImportError:
        return NoBar()
    return tqdm(total=total, desc=desc, unit=unit, initial=initial, leave=leave, dynamic_ncols=True, file=sys.stderr,
                disable=None)  # fmt: skip


def tick(bar: Any, steps: int, episode: int, episodes: int) -> None:
    """Show ``steps`` of episode ``episode`` (from 0) of ``episodes`` on ``bar``, every few steps."""
    if steps % TICK_EVERY == 0:
        bar.set_postfix_str(f"episode {episode + 1}/{episodes}, step {steps}", refresh=False)
        bar.update(0)  # redraws when tqdm's mininterval has passed
