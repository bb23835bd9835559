"""Reference policies for the corner kick: the scripted set play and uniform random actions.

The scripted set play (macro mode) is the sanity check and a leaderboard row: the kicker runs
to a spot 1.3 m out from the goal line on the near-post side, turned toward the far post; the
crosser plays the ball half a metre in front of that spot, so that the kicker finds it between
itself and the goal, and the kicker shoots (or walks the ball) just inside the far post. Both
work from their observation alone (the crosser needs the kicker's start to map its action,
which it sees).
"""

from __future__ import annotations

import math

import numpy as np

from .config import CornerKickConfig, Regions
from .observations import PLAYER_SIZE

__all__ = ["RUN_POINT", "CROSS_POINT", "SHOT_POINT", "scripted_actions", "random_actions"]

RUN_POINT = (13.7, 0.5)  # near-post side of the goal mouth (the corner is on the +y side)
CROSS_POINT = (14.3, 0.4)  # just in front of the run point, toward the goal
SHOT_POINT = (15.3, -0.6)  # inside the far post


def scripted_actions(observations: dict[str, np.ndarray], cfg: CornerKickConfig | None = None) -> dict[str, np.ndarray]:
    """Macro actions of the scripted set play for the agents in ``observations``."""
    regions = cfg.regions if cfg is not None else Regions()
    half_length = cfg.pitch.half_length if cfg is not None else 15.0
    out = {}
    for agent, obs in observations.items():
        if agent == "crosser":
            kicker_x = float(obs[PLAYER_SIZE]) * half_length  # the teammate block starts with x / 15
            cross = regions.cross(kicker_x).unmap(*CROSS_POINT)
            out[agent] = np.clip(np.array(cross, dtype=np.float32), -1.0, 1.0)
        else:
            run = regions.run.unmap(*RUN_POINT)
            facing = math.atan2(SHOT_POINT[1] - RUN_POINT[1], SHOT_POINT[0] - RUN_POINT[0]) / math.pi
            shot = regions.kick.unmap(*SHOT_POINT)
            out[agent] = np.clip(np.array([*run, facing, *shot], dtype=np.float32), -1.0, 1.0)
    return out


def random_actions(env, rng: np.random.Generator) -> dict[str, np.ndarray]:
    """Uniform actions in every live agent's action box."""
    return {a: rng.uniform(-1.0, 1.0, env.action_space(a).shape).astype(np.float32) for a in env.agents}
