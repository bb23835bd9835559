"""The two-agent corner kick (``corner_kick_v0``): a crosser and a kicker, 3-D ball in pybullet."""

from .config import AGENTS, OUTCOMES, CornerKickConfig, Region, Regions
from .corner_kick import CornerKickParallelEnv, env, parallel_env, raw_env

__all__ = ["AGENTS", "OUTCOMES", "CornerKickConfig", "Region", "Regions", "CornerKickParallelEnv", "parallel_env",
           "env", "raw_env"]  # fmt: skip
