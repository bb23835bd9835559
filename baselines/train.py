"""``soccerzoo train``: run one baseline on one environment (see :mod:`.common.run` for the folder)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from .common.config import RunConfig
from .common.run import Run
from .common.run_log import DEFAULT_LOGGERS
from .registry import algorithm_module

__all__ = ["train"]


def train(config: RunConfig, out: str | Path, *, resume: bool = False, progress: bool = True,
          stop_after: int | None = None, loggers: Any = DEFAULT_LOGGERS) -> dict[str, Any]:  # fmt: skip
    """Train ``config.algo`` on ``config.env`` into folder ``out``; returns the result (``result.json``).

    ``loggers``: TorchRL's loggers the scalars also go to (see :mod:`.common.run_log`)."""
    run = Run(config, out, resume=resume, progress=progress, stop_after=stop_after, loggers=loggers)
    return algorithm_module(config.algo).train(run)
