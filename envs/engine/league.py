"""Rules and numbers of the RoboCup 3D Soccer Simulation league, as predicates on positions.

Shared by the environments that play on the league's pitch (:data:`~.geometry.ROBOCUP_3D`):
``corner_kick`` and ``full_match``. Values are rcssserver3d 0.7.3's (``naosoccersim.rb``,
``soccerruleaspect.cpp``). Every function takes plain numbers or arrays (NumPy or torch)
and only compares and does arithmetic, so the same rule serves one world or a batch.

The constants below are the league's fixed values, not parameters: the simulations import
them by value (rebinding them afterwards changes nothing, or, for the recordings that read
``CYCLE`` late, only the time stamps), so they have no user range. What a user may change
is checked where it is given: the pitch (:class:`~.geometry.Pitch`), the ball
(:class:`~.ball.BallModel`) and the environments' configurations, whose docstrings give
the valid ranges.
"""

from __future__ import annotations

from typing import Any

from .geometry import Pitch

__all__ = [
    "CYCLE",
    "FREE_KICK_DISTANCE",
    "FREE_KICK_MOVE_DISTANCE",
    "corner_spot",
    "crossed_goal_line",
    "is_goal",
    "over_touch_line",
    "in_penalty_area",
]

CYCLE = 0.02  # s, one simulation cycle (rcssserver3d SetSimStep(0.02))
FREE_KICK_DISTANCE = 2.0  # m, opponents' distance from the ball at set plays
FREE_KICK_MOVE_DISTANCE = 2.5  # m, where opponents found closer than that are moved to


def corner_spot(pitch: Pitch, ball_radius: float, side: float = 1.0, attack_sign: float = 1.0) -> tuple[float, float]:
    """Where the ball is placed for a corner kick toward the goal at ``x = attack_sign * L/2``.

    The league's spot (``AwardCornerKick``): ``x = +-(L/2 - r)``, ``y = +-((W + goal width) / 4 - r)``,
    4.5 m inside the touch line on the 30 x 20 m pitch (x = 14.958, y = +-5.483), on the
    ``side`` (+1 or -1) of y where the ball went out.
    """
    x = attack_sign * (pitch.half_length - ball_radius)
    y = side * ((pitch.width + pitch.goal_width) / 4 - ball_radius)
    return x, y


def crossed_goal_line(x: Any, pitch: Pitch, ball_radius: float, attack_sign: float = 1.0) -> Any:
    """Whether the whole ball is beyond the goal line at ``x = attack_sign * L/2``."""
    return attack_sign * x > pitch.half_length + ball_radius


def is_goal(x: Any, y: Any, z: Any, pitch: Pitch, ball_radius: float, attack_sign: float = 1.0) -> Any:
    """The league's goal test (``CheckGoal``): the ball's centre beyond ``L/2 + r``, between the
    post centres (``|y| < goal width / 2``) and under the crossbar (``z < goal height``)."""
    return crossed_goal_line(x, pitch, ball_radius, attack_sign) & (abs(y) < pitch.half_goal) & (z < pitch.goal_height)


def over_touch_line(y: Any, pitch: Pitch, ball_radius: float) -> Any:
    """Whether the whole ball is beyond a touch line."""
    return abs(y) > pitch.half_width + ball_radius


def in_penalty_area(x: Any, y: Any, pitch: Pitch, attack_sign: float = 1.0) -> Any:
    """Whether a point lies in the penalty area in front of the goal at ``x = attack_sign * L/2``."""
    ax = attack_sign * x
    return (
        (ax >= pitch.half_length - pitch.penalty_depth)
        & (ax <= pitch.half_length)
        & (abs(y) <= pitch.penalty_width / 2)
    )
