"""``corner_kick_v0``: the two-agent FC Portugal corner kick with 3-D ball physics (pybullet).

The environment's documentation is the docstring of
:mod:`soccerzoo.envs.corner_kick.corner_kick`, repeated below. pybullet is imported when an
environment is created, so importing this module needs only SoccerZoo's core dependencies.
"""

from .corner_kick import corner_kick as _module
from .corner_kick.config import OUTCOMES
from .corner_kick.corner_kick import CornerKickParallelEnv, env, parallel_env, raw_env
from .corner_kick.scripted import random_actions, scripted_actions, scripted_continuous_actions

__doc__ = (__doc__ or "") + (_module.__doc__ or "")

__all__ = [
    "parallel_env",
    "env",
    "raw_env",
    "OUTCOMES",
    "CornerKickParallelEnv",
    "scripted_actions",
    "scripted_continuous_actions",
    "random_actions",
]
