"""Humanoid skills at the level a RoboCup 3D team's behaviour layer sees them.

A NAO-class player is modelled by what its skills achieve, not by its joints: an
omnidirectional walk with speed, acceleration and turn limits, kicks that send the ball
toward a point after a setup time with an error that grows with distance, and falls (from
running fast or kicking) after which it lies on the ground for a while. ``corner_kick``
(pybullet) and ``full_match`` (compiled kernels) use these parameters, and the rules that use
them live in one place, :mod:`.humanoid` (scalar functions both call), so that a kick or a run
is the same in both; :func:`kick_velocity` is the rule book's kick launch with a summary.

Figures (sources in the SoccerZoo reference notes): UT Austin Villa's 2011 walk reached
0.71 m/s, FC Portugal's learned run 1.55 m/s, magma's straight walk 0.84 m/s; FC Portugal's
get-ups take 0.8-1.0 s before the robot is stable again; kick motions take 0.3 s or more
after the robot has placed itself, and skilled kicks reach 11-16 m.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar

from .ball import BallModel
from .humanoid import launch_velocity
from .validation import check_bounds, check_fields, excerpt

__all__ = [
    "PlayerSpec",
    "KickSpec",
    "MAX_LAUNCH_SPEED",
    "check_label",
    "check_kick_speed",
    "NAO",
    "SHORT_KICK",
    "CONTROLLED_KICK",
    "kick_velocity",
]


@dataclass(frozen=True)
class PlayerSpec:
    """A humanoid player at skill level. Lengths in m, speeds in m/s, times in s.

    Attributes:
        height, width, depth: the body's box (NAO: 0.574 m tall, 0.275 m across the
            shoulders; 0.20 m is torso and feet front to back).
        mass: kg (NAO: 5.2).
        walk_speed: fastest forward speed that never makes the player fall.
        run_speed: fastest forward speed of all.
        side_speed, back_speed: fastest sideways and backward speed. Commands are scaled
            into the ellipse these speeds span.
        acceleration: how fast the velocity can change, m/s^2.
        turn_rate: fastest turn, rad/s.
        run_fall_rate: falls per second while moving at ``run_speed``; none at ``walk_speed``
            or slower, growing with the square of the excess speed in between.
        get_up_time: time on the ground after a fall.

    Valid ranges (:attr:`BOUNDS`, checked at construction; ``ValueError`` naming the field):
    body sizes around a NAO's, from a kid-size humanoid to an adult one (height 0.2-1.5 m;
    width and depth 0.05-0.45 m, so that players placed 0.8 m apart and a player facing the
    ball from 0.5 m, as the corner kick starts them, never overlap; mass 0.5-60 kg); speeds
    0.01-5 m/s, about three times FC Portugal's 1.55 m/s learned run, the fastest figure the
    league has (FACTS A.8); acceleration 0.1-15 m/s^2 and turn rate 0.1-20 rad/s (10 times
    the defaults); run falls 0-1000 per second (from 50 up a player at full speed falls every
    20 ms cycle); get-up time 0-30 s (the league repositions a player down for 30 s).
    """

    BOUNDS: ClassVar[dict[str, tuple[float, float]]] = {
        "height": (0.2, 1.5),
        "width": (0.05, 0.45),
        "depth": (0.05, 0.45),
        "mass": (0.5, 60.0),
        "walk_speed": (0.01, 5.0),
        "run_speed": (0.01, 5.0),
        "side_speed": (0.01, 5.0),
        "back_speed": (0.01, 5.0),
        "acceleration": (0.1, 15.0),
        "turn_rate": (0.1, 20.0),
        "run_fall_rate": (0.0, 1000.0),
        "get_up_time": (0.0, 30.0),
    }

    height: float = 0.574
    width: float = 0.275
    depth: float = 0.20
    mass: float = 5.2
    walk_speed: float = 0.7
    run_speed: float = 1.2
    side_speed: float = 0.4
    back_speed: float = 0.4
    acceleration: float = 1.5
    turn_rate: float = 2.0
    run_fall_rate: float = 0.02
    get_up_time: float = 1.5

    def __post_init__(self) -> None:
        check_fields(self, positive=("height", "width", "depth", "mass", "walk_speed", "run_speed", "side_speed",
                                     "back_speed", "acceleration", "turn_rate"),
                     non_negative=("run_fall_rate", "get_up_time"))  # fmt: skip
        check_bounds(self)
        if self.run_speed < self.walk_speed:
            raise ValueError("PlayerSpec.run_speed must not be below walk_speed")


@dataclass(frozen=True)
class KickSpec:
    """A kick skill: the player stands still for ``setup_time``, then the ball leaves its foot.

    The planned kick rolls the ball ``min(distance + overshoot, max_distance)`` metres along
    the ground (the launch speed comes from the ball's rolling model) at ``elevation``. The
    executed kick differs by a direction error ``N(0, direction_sigma)`` (so the sideways miss
    grows in proportion to the distance), a distance error ``N(0, distance_sigma)`` times the
    distance (capped at ``max_distance``), and an elevation error ``N(0, elevation_sigma)`` (launch angles are kept in
    [0, 60] degrees).

    Attributes:
        name: label reported in ``infos``.
        setup_time: seconds between the decision and the contact.
        max_distance: longest roll the kick can give the ball, m.
        overshoot: metres beyond the target the ball is meant to roll (0: stop at the target;
            a shot aims past the goal line so that the ball arrives with speed).
        direction_sigma, distance_sigma, elevation_sigma: error scales (rad, fraction, rad).
        elevation: mean launch angle, rad.
        fall_probability: chance that the kick motion makes the player fall (after the contact).
        reach: a kick may start on a ball within this distance of the body's centre, in front
            of it (and meets it, when the setup ends, within 0.1 m more): the rule book's
            :func:`~.humanoid.kick_may_start` and :func:`~.humanoid.kick_meets_ball`.

    Valid ranges (:attr:`BOUNDS`, checked at construction; ``ValueError`` naming the field):
    setup time 0-5 s (the league's kick motions take 0.3 s and more, FACTS A.8-A.9); range
    0.5-20 m (the league's longest kicks roll 15-16 m, FACTS A.9) and overshoot 0-10 m;
    direction and elevation errors 0-0.5 rad, distance error 0-1 (a fraction of the
    distance); elevation 0-60 degrees (where launch angles are kept); fall probability 0-1;
    reach 0.05-1 m (magma's kickable margin is 0.44 m). ``name`` is a label: 1-64 printable
    characters. With a ball, :func:`check_kick_speed` bounds the launch speed.
    """

    BOUNDS: ClassVar[dict[str, tuple[float, float]]] = {
        "setup_time": (0.0, 5.0),
        "max_distance": (0.5, 20.0),
        "overshoot": (0.0, 10.0),
        "direction_sigma": (0.0, 0.5),
        "distance_sigma": (0.0, 1.0),
        "elevation": (0.0, math.radians(60.0)),
        "elevation_sigma": (0.0, 0.5),
        "fall_probability": (0.0, 1.0),
        "reach": (0.05, 1.0),
    }

    name: str
    setup_time: float
    max_distance: float
    overshoot: float
    direction_sigma: float
    distance_sigma: float
    elevation: float
    elevation_sigma: float
    fall_probability: float
    reach: float = 0.35

    def __post_init__(self) -> None:
        check_fields(self, positive=("max_distance", "reach"),
                     non_negative=("setup_time", "overshoot", "direction_sigma", "distance_sigma",
                                   "elevation_sigma"))  # fmt: skip
        check_label("KickSpec.name", self.name)
        check_bounds(self, f"KickSpec {self.name!r} ")


# Fastest launch a kick may ask of a ball, m/s: twice the 15 m/s that rolls the league's ball
# 14 m (FC Portugal's rolling model, FACTS A.10), about a human professional's shot.
MAX_LAUNCH_SPEED = 30.0

LABEL_CHARS = 64


def check_label(name: str, value: Any) -> str:
    """``value`` if it is a label: a string of 1 to 64 printable characters (no control
    characters, newlines or NUL bytes), else ``ValueError`` naming ``name``."""
    if not isinstance(value, str) or not 1 <= len(value) <= LABEL_CHARS or not value.isprintable():
        raise ValueError(f"{name} must be 1 to {LABEL_CHARS} printable characters, got {excerpt(value)}")
    return value


def check_kick_speed(kick: KickSpec, ball: BallModel) -> float:
    """The launch speed of ``kick``'s longest kick with ``ball``; ``ValueError`` above
    :data:`MAX_LAUNCH_SPEED` (a light rolling law and a long range can ask for any speed)."""
    speed = ball.launch_speed(kick.max_distance)
    if not speed <= MAX_LAUNCH_SPEED:
        raise ValueError(
            f"KickSpec {kick.name!r}: rolling the ball {kick.max_distance:g} m takes a launch speed of "
            f"{speed:.3g} m/s with this BallModel, more than {MAX_LAUNCH_SPEED:g} m/s; lower max_distance "
            "or the ball's rolling deceleration (roll_linear, roll_quadratic)"
        )
    return speed


NAO = PlayerSpec()

# A pass along the ground to a point: FC Portugal's crossing kick, at most 14 m (the seed).
SHORT_KICK = KickSpec(
    name="short",
    setup_time=0.4,
    max_distance=14.0,
    overshoot=0.0,
    direction_sigma=math.radians(3.0),
    distance_sigma=0.08,
    elevation=0.0,
    elevation_sigma=0.0,
    fall_probability=0.05,
)

# An aimed shot: a longer setup (the seed: "the kick had a big time of preparation"), the ball
# aimed 4 m past the target and lifted a little, so that it can fly over the bar.
CONTROLLED_KICK = KickSpec(
    name="controlled",
    setup_time=1.0,
    max_distance=14.0,
    overshoot=4.0,
    direction_sigma=math.radians(4.0),
    distance_sigma=0.10,
    elevation=math.radians(8.0),
    elevation_sigma=math.radians(6.0),
    fall_probability=0.10,
)


def kick_velocity(
    direction: float,
    distance: float,
    kick: KickSpec,
    ball: BallModel,
    rng: Any | None,
) -> tuple[tuple[float, float, float], dict[str, float]]:
    """Ball velocity ``(vx, vy, vz)`` of one kick toward ``direction`` (rad) meant to roll ``distance`` m.

    ``rng`` (a NumPy ``Generator``) draws the kick's three errors (direction, distance,
    elevation: one ``standard_normal(3)``); ``None`` gives the planned kick. Returns the velocity
    and a summary (planned and executed direction, distance, elevation, launch speed). The
    arithmetic is the rule book's :func:`~.humanoid.launch_velocity`, which the compiled full
    match calls directly.
    """
    if rng is None:
        n_dir = n_dist = n_elev = 0.0
    else:
        n_dir, n_dist, n_elev = (float(v) for v in rng.standard_normal(3))
    vx, vy, vz, executed, elevation = launch_velocity(
        direction, distance, n_dir, n_dist, n_elev, kick.overshoot, kick.max_distance, kick.direction_sigma,
        kick.distance_sigma, kick.elevation, kick.elevation_sigma, ball.roll_linear, ball.roll_quadratic,
    )  # fmt: skip
    summary = {
        "planned_direction": direction,
        "direction": direction + kick.direction_sigma * n_dir,
        "planned_distance": min(max(distance, 0.0) + kick.overshoot, kick.max_distance),
        "distance": executed,
        "elevation": elevation,
        "speed": ball.launch_speed(executed),
    }
    return (vx, vy, vz), summary
