"""``vsss_v0``: the IEEE Very Small Size Soccer attacker.

The environment's documentation is the docstring of :mod:`soccerzoo.envs.vsss.vsss`,
repeated below.
"""

from .vsss import vsss as _module
from .vsss.batched import VSSSBatchedEnv, batched_env
from .vsss.vsss import VSSSParallelEnv, env, parallel_env, raw_env

__doc__ = (__doc__ or "") + (_module.__doc__ or "")

__all__ = ["parallel_env", "env", "raw_env", "batched_env", "VSSSParallelEnv", "VSSSBatchedEnv"]
