"""IEEE Very Small Size Soccer: the attacker environment ``vsss_v0`` and its parts.

* :mod:`.vsss` the PettingZoo environment (its docstring is the environment's documentation),
* :mod:`.batched` the batched torch API,
* :mod:`.simulation` the one simulation both run: the world arrays and the calls into
  :mod:`.kernels` (the compiled step: built-in team, physics, rewards, resets, observations;
  :mod:`.cuda` compiles it for GPUs), with :mod:`.world` (start layouts, named views of the state),
  :mod:`.observations` and :mod:`.rewards` (layouts and names) and :mod:`.control` (roles,
  scripted attacker),
* :mod:`.curriculum` the seed's Eq. 5 difficulty schedule,
* :mod:`.config` every constant and option, :mod:`.rendering` the top-down frames.
"""

from .config import BallSpec, RewardWeights, RobotSpec, VSSSConfig
from .control import scripted_attacker
from .curriculum import Curriculum

__all__ = ["BallSpec", "RewardWeights", "RobotSpec", "VSSSConfig", "Curriculum", "scripted_attacker"]
