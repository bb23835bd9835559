"""SoccerZoo's environments.

Each environment is a module with PettingZoo's conventions (``parallel_env``, ``env``,
``raw_env``) and, where it has one, a batched torch API (``batched_env``):

* :mod:`soccerzoo.envs.vsss_v0`: IEEE Very Small Size Soccer attacker with curriculum difficulty.
* :mod:`soccerzoo.envs.corner_kick_v0`: two-agent corner kick (crosser and kicker), 3-D ball in
  pybullet (``pip install 'soccerzoo[corner-kick]'``).
* :mod:`soccerzoo.envs.full_match_v0`: full 11 v 11 matches in the style of the RoboCup 3D
  Soccer Simulation league, with built-in teams at three strengths and per-player control.

Importing this package registers the environments in PettingZoo's registry, e.g.
``pettingzoo.make("parallel", "soccerzoo/vsss-v0")``, and their single-agent configurations in
Gymnasium's (:mod:`soccerzoo.envs.gymnasium_envs`), e.g. ``gymnasium.make("soccerzoo/VSSSAttacker-v0")``.

The list of environments is :mod:`soccerzoo.envs.catalog`. Importing this package imports
no environment: ``soccerzoo.envs.vsss_v0`` (and ``from soccerzoo.envs import vsss_v0``)
imports the module on first use.

The simulation engine and the parts every environment shares live in
:mod:`soccerzoo.envs.engine` (compiled 2-D physics and random numbers, pitch geometry, league
rules, ball model, humanoid skills, rendering, input validation); each environment's own parts
in its folder.
"""

import importlib

from .catalog import ENVIRONMENTS
from .registration import register_all, register_gymnasium

register_all()
register_gymnasium()

__all__ = [e.module.rpartition(".")[2] for e in ENVIRONMENTS]


def __getattr__(name: str):
    """The environment module ``name`` (``vsss_v0``, ...), imported on first use."""
    if name in __all__:
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
