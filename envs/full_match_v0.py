"""``full_match_v0``: full 11 v 11 matches in the style of the RoboCup 3D Soccer Simulation league.

The environments' documentation is the docstrings of
:mod:`soccerzoo.envs.full_match.full_match` (per-player control) and
:mod:`soccerzoo.envs.full_match.selection` (set-play selection, ``control="setplay"``),
repeated below.
"""

from .full_match import full_match as _module
from .full_match import selection as _selection
from .full_match.batched import FullMatchBatchedEnv, batched_env
from .full_match.full_match import MODE_NAMES, FullMatchParallelEnv, env, parallel_env, raw_env
from .full_match.selection import SetplaySelectionEnv
from .full_match.setplays.reward import setplay_reward
from .full_match.state import EVENTS

__doc__ = (__doc__ or "") + (_module.__doc__ or "") + (_selection.__doc__ or "")

__all__ = [
    "parallel_env",
    "env",
    "raw_env",
    "batched_env",
    "setplay_reward",
    "MODE_NAMES",
    "EVENTS",
    "FullMatchParallelEnv",
    "FullMatchBatchedEnv",
    "SetplaySelectionEnv",
]
