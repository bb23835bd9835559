"""SoccerZoo: robot-soccer benchmark environments for multi-agent reinforcement learning.

* :mod:`soccerzoo.envs`: the environments (PettingZoo and Gymnasium), their catalogue and engine.
* :mod:`soccerzoo.baselines`: the reference learners, their configs, training and evaluation.
* :mod:`soccerzoo.benchmark`: throughput, training and set-play measurements, ``watch`` and ``demo``.
* :mod:`soccerzoo.leaderboards`: the standard suites, their results and tables.
* :mod:`soccerzoo.cli`: the ``soccerzoo`` command.

Importing this package imports none of them.
"""

from __future__ import annotations

__all__ = ["__version__"]


def __getattr__(name: str) -> str:
    # ``soccerzoo.__version__``, read from the installed metadata when first asked for, so that
    # importing the package stays cheap (see soccerzoo.baselines.common.provenance)
    if name == "__version__":
        from .baselines.common.provenance import version

        value = version()
        globals()["__version__"] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
