"""Pitch geometry shared by every SoccerZoo environment.

Coordinates: the centre spot is the origin, x runs along the pitch toward the goal the
"blue" (left, home) team attacks, y to the left of it; metres and radians. A team's *frame*
is the world rotated so that the goal it attacks lies at +x (a rotation by pi for the
team that attacks -x, which keeps left and right wheels where they were).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .validation import check_fields

__all__ = ["Pitch", "Box", "VSSS_3V3", "ROBOCUP_3D"]


@dataclass(frozen=True)
class Pitch:
    """A rectangular pitch with a goal at each end.

    Attributes:
        length: goal line to goal line (along x).
        width: touch line to touch line (along y).
        goal_width: distance between the posts.
        goal_depth: how far the goal box reaches behind the goal line.
        penalty_depth, penalty_width: the penalty (goal) area in front of each goal.
        centre_radius: radius of the centre circle.
        corner_leg: leg length of the 45-degree triangles that cut the corners of a
            walled arena (0 for an open pitch).
        walled: whether walls surround the pitch (VSSS) or the ball can leave it (RoboCup).
        goal_height: height of the crossbar (0 where goals are not modelled in 3-D).
        post_radius: radius of the goal posts and the crossbar (0 where posts are not bodies).
    """

    length: float
    width: float
    goal_width: float
    goal_depth: float
    penalty_depth: float
    penalty_width: float
    centre_radius: float
    corner_leg: float = 0.0
    walled: bool = False
    goal_height: float = 0.0
    post_radius: float = 0.0

    def __post_init__(self) -> None:
        check_fields(self, positive=("length", "width", "goal_width", "goal_depth", "penalty_depth", "penalty_width"),
                     non_negative=("corner_leg", "goal_height", "post_radius"))  # fmt: skip
        if self.goal_width >= self.width:
            raise ValueError("Pitch.goal_width must be smaller than the pitch width")
        if not 0 <= self.corner_leg < min(self.width, self.length) / 2 - self.goal_width / 2:
            raise ValueError(f"Pitch.corner_leg {self.corner_leg!r} does not fit the pitch")

    @property
    def half_length(self) -> float:
        return self.length / 2

    @property
    def half_width(self) -> float:
        return self.width / 2

    @property
    def half_goal(self) -> float:
        return self.goal_width / 2

    @property
    def diagonal(self) -> float:
        """Longest distance between two points of the playing space, goal boxes included."""
        return math.hypot(self.length + 2 * self.goal_depth, self.width)

    @property
    def corner_line(self) -> float:
        """``|x| + |y|`` on the corner walls: the chamfer joins (L/2 - c, W/2) and (L/2, W/2 - c)."""
        return self.half_length + self.half_width - self.corner_leg

    def wall_outline(self) -> list[tuple[float, float]]:
        """Corners of the walled arena (goal mouths not cut out), counter-clockwise."""
        hl, hw, k = self.half_length, self.half_width, self.corner_leg
        return [(-hl, -hw + k), (-hl + k, -hw), (hl - k, -hw), (hl, -hw + k),
                (hl, hw - k), (hl - k, hw), (-hl + k, hw), (-hl, hw - k)]  # fmt: skip

    def goal_centre(self, attacking_positive_x: bool = True) -> tuple[float, float]:
        """Centre of the goal mouth a team attacks."""
        return (self.half_length if attacking_positive_x else -self.half_length, 0.0)


# IEEE Very Small Size Soccer 3v3 arena as built by rSim (``vssconfig.h``): 1.50 x 1.30 m
# inside the walls, 0.40 m goals 0.10 m deep, a 0.70 x 0.15 m goal area, corner triangles
# with 0.07 m legs (IEEE VSSS rules).
VSSS_3V3 = Pitch(
    length=1.50,
    width=1.30,
    goal_width=0.40,
    goal_depth=0.10,
    penalty_depth=0.15,
    penalty_width=0.70,
    centre_radius=0.20,
    corner_leg=0.07,
    walled=True,
)


# RoboCup 3D Soccer Simulation league pitch (rcssserver3d 0.7.3 ``naosoccersim.rb``): 30 x 20 m,
# goals 2.1 m wide, 0.6 m deep and 0.8 m high with the posts centred on y = +-1.05, a penalty
# area 1.8 m deep reaching |y| <= 3.0 ((PenaltyWidth 3.9 + GoalWidth 2.1) / 2), centre circle
# of radius 2. The league does not publish a post radius; 0.05 m is SoccerZoo's choice.
ROBOCUP_3D = Pitch(
    length=30.0,
    width=20.0,
    goal_width=2.1,
    goal_depth=0.6,
    penalty_depth=1.8,
    penalty_width=6.0,
    centre_radius=2.0,
    goal_height=0.8,
    post_radius=0.05,
)


@dataclass(frozen=True)
class Box:
    """An axis-aligned rectangle of the pitch, m: the corner kick's action regions and the set
    plays' regions are boxes."""

    x_min: float
    x_max: float
    y_min: float
    y_max: float

    def contains(self, x: float, y: float) -> bool:
        return self.x_min <= x <= self.x_max and self.y_min <= y <= self.y_max

    @property
    def centre(self) -> tuple[float, float]:
        return (0.5 * (self.x_min + self.x_max), 0.5 * (self.y_min + self.y_max))

    def map(self, ax: float, ay: float) -> tuple[float, float]:
        """The point of the box that ``[-1, 1]^2`` coordinates name (an affine map)."""
        return (
            self.x_min + (ax + 1.0) * 0.5 * (self.x_max - self.x_min),
            self.y_min + (ay + 1.0) * 0.5 * (self.y_max - self.y_min),
        )

    def unmap(self, x: float, y: float) -> tuple[float, float]:
        """Inverse of :meth:`map` (the action that names a point)."""
        return (
            2.0 * (x - self.x_min) / (self.x_max - self.x_min) - 1.0,
            2.0 * (y - self.y_min) / (self.y_max - self.y_min) - 1.0,
        )
