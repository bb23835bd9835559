"""The VSSS world: its start layouts and named views of its state.

The state lives in the simulation's flat arrays (:mod:`soccerzoo.envs.vsss.kernels` lists
them) and the physics in its kernels; :class:`VSSSState` names the arrays for renderers,
recorders and tests.
"""

from __future__ import annotations

import math
from types import SimpleNamespace
from typing import Any

import numpy as np

from ..engine.discs import BALL_FIELDS, ROBOT_FIELDS
from .kernels import WORLD_FIELDS

__all__ = ["VSSSState", "FIXED_LAYOUT", "START_REGION", "MIN_START_GAP"]

# rSoccer's random start: uniform in this box, bodies at least 0.1 m apart, ball at rest.
START_REGION = (0.65, 0.55)  # |x| <= 0.65, |y| <= 0.55
MIN_START_GAP = 0.1

# Difficulty 0 puts every robot that is not a learning agent here, immobile. Per team
# index, in the team's own frame (it attacks +x): (x, y, heading). Index 0 is the
# team's chaser (the blue attacker of the seed), 1 its goalkeeper, 2 its defender.
FIXED_LAYOUT: tuple[tuple[float, float, float], ...] = (
    (-0.20, 0.00, 0.0),
    (-0.68, 0.00, math.pi / 2),
    (-0.40, 0.20, 0.0),
)


class VSSSState:
    """Named views of a simulation's world arrays: ``rx`` is ``(6, B)``, ``bx`` ``(B,)``.

    Reading gives a view that writes through to the simulation; assigning a field copies the
    value in. Velocities of robots are measured over the last control step.
    """

    ROBOT_FIELDS = ROBOT_FIELDS  # (6, B): x, y, vx, vy, heading cos, sin, angular velocity, wheel rim speeds
    BALL_FIELDS = BALL_FIELDS  # (B,): ball x, y, vx, vy
    # (B,): ball potential in blue's frame, the episode's difficulty, the next episode's, the robots
    # that touched the ball in the episode (a bitmask: bit i for robot i)
    WORLD_FIELDS = WORLD_FIELDS
    FIELDS = (*ROBOT_FIELDS, *BALL_FIELDS, *WORLD_FIELDS, "steps")

    def __init__(self, sim: Any):
        self._sim = sim

    def _array(self, name: str) -> np.ndarray:
        sim = self._sim
        if name in ROBOT_FIELDS:
            return sim.robots[..., ROBOT_FIELDS.index(name)].T
        if name in BALL_FIELDS:
            return sim.ball[:, BALL_FIELDS.index(name)]
        if name == "steps":
            return sim.steps
        return sim.world[:, self.WORLD_FIELDS.index(name)]

    def take(self, worlds: Any) -> SimpleNamespace:
        """A copy of the fields of the worlds at indices ``worlds`` (batch ``len(worlds)``)."""
        return SimpleNamespace(**{name: self._array(name)[..., worlds].copy() for name in self.FIELDS})


def _field(name: str) -> property:
    def get(self: VSSSState) -> np.ndarray:
        return self._array(name)

    def set(self: VSSSState, value: Any) -> None:
        self._array(name)[...] = value

    return property(get, set, doc=f"``{name}`` of every world (a view)")


for _name in VSSSState.FIELDS:
    setattr(VSSSState, _name, _field(_name))


