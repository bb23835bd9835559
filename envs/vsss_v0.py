"""``vsss_v0``: the IEEE Very Small Size Soccer attacker (see :mod:`soccerzoo.envs.vsss.vsss`)."""

from .vsss.batched import VSSSBatchedEnv, batched_env
from .vsss.vsss import VSSSParallelEnv, env, parallel_env, raw_env

__doc__ = __doc__ + "\n" + (__import__("soccerzoo.envs.vsss.vsss", fromlist=["_"]).__doc__ or "")

__all__ = ["parallel_env", "env", "raw_env", "batched_env", "VSSSParallelEnv", "VSSSBatchedEnv"]
