"""The baselines by name: ``soccerzoo train --algo NAME`` and the config files' ``algo`` key.

Each algorithm is one module of :mod:`soccerzoo.baselines` with a ``Config`` dataclass (its
hyperparameters, the ``[<algo>]`` table of a config file) and ``train(run)``.
"""

from __future__ import annotations

import importlib
from types import ModuleType

__all__ = ["ALGORITHMS", "algorithm_module", "algorithm_config_class"]

ALGORITHMS = ("dqn", "ddpg", "td3", "sac", "ppo")


def algorithm_module(name: str) -> ModuleType:
    """The module of algorithm ``name`` (``soccerzoo.baselines.sac``, ...)."""
    if name not in ALGORITHMS:
        raise ValueError(f"algo must be one of {list(ALGORITHMS)}, got {name!r}")
    return importlib.import_module(f"soccerzoo.baselines.{name}")


def algorithm_config_class(name: str) -> type:
    """The hyperparameter dataclass of algorithm ``name``."""
    return algorithm_module(name).Config
