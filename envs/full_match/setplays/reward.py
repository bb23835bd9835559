"""The seed's reward for a set play (its Equation 2), public as
``soccerzoo.envs.full_match.setplay_reward``."""

from __future__ import annotations

import math
import numbers
from typing import Any

import numpy as np

from ...engine.validation import check_finite_number

__all__ = ["setplay_reward"]


def _flag(name: str, value: Any) -> int:
    if isinstance(value, (bool, np.bool_)) or (isinstance(value, numbers.Integral) and value in (0, 1)):
        return int(value)
    raise ValueError(f"{name} must be a bool (or 0/1), got {value!r}")


def setplay_reward(
    delta_x: float,
    goal_scored: bool,
    goal_conceded: bool,
    setplay_succeeded: bool,
    setplay_failed: bool,
    *,
    dx_scale: float = 1.0,
) -> float:
    """The seed's Equation 2: ``sign(dx) 2^|dx| [1 + 10 (GS + GC) + 3 SS + FS / 2]``.

    ``delta_x`` is the ball's x at the end of the set play minus at the decision (m, the team
    attacking ``+x``); ``dx_scale`` multiplies it first (1.0: the seed's exact form). A
    ``delta_x`` of 0 gives 0.
    """
    dx = check_finite_number("delta_x", delta_x) * check_finite_number("dx_scale", dx_scale)
    gs, gc = _flag("goal_scored", goal_scored), _flag("goal_conceded", goal_conceded)
    ss, fs = _flag("setplay_succeeded", setplay_succeeded), _flag("setplay_failed", setplay_failed)
    if dx == 0.0:
        return 0.0
    return math.copysign(1.0, dx) * 2.0 ** abs(dx) * (1.0 + 10.0 * (gs + gc) + 3.0 * ss + fs / 2.0)
