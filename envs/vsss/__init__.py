"""IEEE Very Small Size Soccer: the attacker environment ``vsss_v0`` and its parts.

* :mod:`.vsss` the PettingZoo environment (its docstring is the environment's documentation),
* :mod:`.batched` the batched torch API,
* :mod:`.simulation` the one simulation both run, over :mod:`.world` (state and physics step),
  :mod:`.observations`, :mod:`.rewards` and :mod:`.control` (built-in team, scripted attacker),
* :mod:`.curriculum` the seed's Eq. 5 difficulty schedule,
* :mod:`.config` every constant and option, :mod:`.rendering` the top-down frames.
"""

from .config import BallSpec, RewardWeights, RobotSpec, VSSSConfig
from .control import scripted_attacker
from .curriculum import Curriculum

__all__ = ["BallSpec", "RewardWeights", "RobotSpec", "VSSSConfig", "Curriculum", "scripted_attacker"]
