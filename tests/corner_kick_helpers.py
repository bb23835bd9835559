"""Scenes the corner-kick tests set up by hand."""

from __future__ import annotations

import math

from soccerzoo.envs import corner_kick_v0


def crosser_at_the_ball(distance: float = 0.22, **kwargs):
    """A continuous-mode env (corner on the +y side) whose crosser stands ``distance`` m behind
    the ball on the corner spot, facing the goal mouth. Returns the env and the crosser."""
    env = corner_kick_v0.parallel_env(mode="continuous", side=1, **kwargs)
    env.reset(seed=0)
    crosser = env._sim.crosser
    bx, by = env.config.corner
    crosser.x, crosser.y, crosser.h = bx, by + distance, -math.pi / 2
    return env, crosser
