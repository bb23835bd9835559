"""``full_match_v0``: full 11 v 11 matches in the style of the RoboCup 3D Soccer Simulation league.

The environment's documentation is the docstring of
:mod:`soccerzoo.envs.full_match.full_match`, repeated below.
"""

from .full_match import full_match as _module
from .full_match.batched import FullMatchBatchedEnv, batched_env
from .full_match.full_match import FullMatchParallelEnv, env, parallel_env, raw_env

__doc__ = (__doc__ or "") + (_module.__doc__ or "")

__all__ = ["parallel_env", "env", "raw_env", "batched_env", "FullMatchParallelEnv", "FullMatchBatchedEnv"]
