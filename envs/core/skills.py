"""Humanoid skills at the level a RoboCup 3D team's behaviour layer sees them.

A NAO-class player is modelled by what its skills achieve, not by its joints: an
omnidirectional walk with speed, acceleration and turn limits, kicks that send the ball
toward a point after a setup time with an error that grows with distance, and falls (from
running fast or kicking) after which it lies on the ground for a while. ``corner_kick``
(pybullet) and ``full_match`` (batched torch) use these parameters and functions, so a kick
or a run is the same in both.

Kinematics are pure, branch-free functions over an :class:`~.backend.ArrayOps` backend
(:func:`~.backend.scalar_ops` for one player as Python floats, NumPy or torch for batches).
Figures (sources in the SoccerZoo reference notes): UT Austin Villa's 2011 walk reached
0.71 m/s, FC Portugal's learned run 1.55 m/s, magma's straight walk 0.84 m/s; FC Portugal's
get-ups take 0.8-1.0 s before the robot is stable again; kick motions take 0.3 s or more
after the robot has placed itself, and skilled kicks reach 11-16 m.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from .backend import scalar_ops
from .ball import BallModel
from .validation import check_fields

__all__ = [
    "PlayerSpec",
    "KickSpec",
    "NAO",
    "SHORT_KICK",
    "CONTROLLED_KICK",
    "wrap_angle",
    "advance_player",
    "walk_to_command",
    "run_fall_probability",
    "launch_velocity",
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
    """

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
        reach: the ball must lie within this distance of the body's centre, in front of it.
    """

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
        if not 0 <= self.fall_probability <= 1:
            raise ValueError(f"KickSpec {self.name!r}: fall_probability must lie in [0, 1]")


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


def wrap_angle(ops: Any, a: Any) -> Any:
    """Angle ``a`` wrapped into (-pi, pi] (a modulo: three times cheaper than atan2(sin, cos))."""
    return math.pi - (math.pi - a) % (2.0 * math.pi)


def advance_player(
    ops: Any, x: Any, y: Any, h: Any, vx: Any, vy: Any, forward: Any, side: Any, turn: Any, spec: PlayerSpec, dt: float
) -> tuple[Any, Any, Any, Any, Any]:
    """One step of the walk: ``(x, y, heading, vx, vy)`` after ``dt`` seconds.

    ``forward``, ``side`` (m/s, in the body frame) and ``turn`` (rad/s) are the commanded
    velocity; it is scaled into the gait's speed ellipse, and the world velocity moves toward
    it by at most ``acceleration * dt``.
    """
    fmax = ops.positive(forward) * (spec.run_speed - spec.back_speed) + spec.back_speed
    norm = ops.sqrt((forward / fmax) ** 2 + (side / spec.side_speed) ** 2)
    scale = 1.0 / ops.clamp_min(norm, 1.0)
    forward, side = forward * scale, side * scale
    c, s = ops.cos(h), ops.sin(h)
    dvx = c * forward - s * side - vx
    dvy = s * forward + c * side - vy
    dv = ops.sqrt(dvx * dvx + dvy * dvy)
    step = ops.clamp_max(spec.acceleration * dt / ops.clamp_min(dv, 1e-9), 1.0)
    vx = vx + dvx * step
    vy = vy + dvy * step
    h = wrap_angle(ops, h + ops.clip(turn, -spec.turn_rate, spec.turn_rate) * dt)
    return x + vx * dt, y + vy * dt, h, vx, vy


def walk_to_command(
    ops: Any,
    x: Any,
    y: Any,
    h: Any,
    tx: Any,
    ty: Any,
    th: Any,
    spec: PlayerSpec,
    speed: Any,
    face_distance: float = 0.5,
) -> tuple[Any, Any, Any]:
    """Body-frame command ``(forward, side, turn)`` that walks to ``(tx, ty)`` and turns to ``th``.

    Far from the target (beyond ``face_distance``) the player faces where it goes, so that it
    walks forward at up to ``speed``; closer in it turns to ``th`` while it side-steps the
    rest. It slows down so as to stop on the target with the gait's acceleration.
    """
    dx, dy = tx - x, ty - y
    dist = ops.sqrt(dx * dx + dy * dy)
    far = ops.positive(dist - face_distance)
    bearing = ops.atan2(dy, dx)
    goal_heading = bearing * far + th * (1.0 - far)  # far is exactly 0 or 1: one of the two
    turn_err = wrap_angle(ops, goal_heading - h)
    turn = ops.clip(4.0 * turn_err, -spec.turn_rate, spec.turn_rate)
    want = ops.minimum(speed, ops.sqrt(2.0 * 0.8 * spec.acceleration * dist))
    inv = want / ops.clamp_min(dist, 1e-9)
    wx, wy = dx * inv, dy * inv
    c, s = ops.cos(h), ops.sin(h)
    return c * wx + s * wy, -s * wx + c * wy, turn


def run_fall_probability(speed: Any, spec: PlayerSpec, dt: float, ops: Any) -> Any:
    """Chance of falling within ``dt`` seconds while moving at ``speed`` (see :class:`PlayerSpec`)."""
    span = ops.clamp_min(spec.run_speed - spec.walk_speed, 1e-9)
    excess = ops.clip((speed - spec.walk_speed) / span, 0.0, 1.0)
    return spec.run_fall_rate * dt * excess * excess


def launch_velocity(
    ops: Any, direction: Any, distance: Any, normals: tuple[Any, Any, Any], kick: Any, ball: BallModel
) -> tuple[Any, Any, Any, Any, Any]:
    """Ball velocity of kicks toward ``direction`` (rad) meant to roll ``distance`` m, over ``ops``.

    ``normals`` are three standard-normal draws (direction, distance, elevation errors; zeros
    give the planned kick). ``kick`` has :class:`KickSpec`'s error and range fields, as
    numbers or as arrays (one kick kind per element). Returns ``(vx, vy, vz, distance,
    elevation)``: the velocity and the executed roll distance and launch angle.
    """
    d_err, r_err, e_err = normals
    planned = ops.clamp_max(ops.clamp_min(distance, 0.0) + kick.overshoot, kick.max_distance)
    executed_dir = direction + kick.direction_sigma * d_err
    executed = ops.clamp_max(ops.clamp_min(planned * (1.0 + kick.distance_sigma * r_err), 0.0), kick.max_distance)
    elevation = ops.clip(kick.elevation + kick.elevation_sigma * e_err, 0.0, math.radians(60.0))
    speed = ball.launch_speed(executed, ops)
    ground = speed * ops.cos(elevation)
    return (
        ground * ops.cos(executed_dir),
        ground * ops.sin(executed_dir),
        speed * ops.sin(elevation),
        executed,
        elevation,
    )


def kick_velocity(
    direction: float,
    distance: float,
    kick: KickSpec,
    ball: BallModel,
    rng: Any | None,
) -> tuple[tuple[float, float, float], dict[str, float]]:
    """Ball velocity ``(vx, vy, vz)`` of one kick toward ``direction`` (rad) meant to roll ``distance`` m.

    ``rng`` (a NumPy ``Generator``) draws the kick's errors; ``None`` gives the planned kick.
    Returns the velocity and a summary (planned and executed direction, distance, elevation).
    The arithmetic is :func:`launch_velocity`'s, which the batched full match calls directly.
    """
    normals = (0.0, 0.0, 0.0) if rng is None else tuple(float(v) for v in rng.standard_normal(3))
    ops = scalar_ops()
    vx, vy, vz, executed, elevation = launch_velocity(ops, direction, distance, normals, kick, ball)
    summary = {
        "planned_direction": direction,
        "direction": direction + kick.direction_sigma * normals[0],
        "planned_distance": min(max(distance, 0.0) + kick.overshoot, kick.max_distance),
        "distance": executed,
        "elevation": elevation,
        "speed": ball.launch_speed(executed),
    }
    return (vx, vy, vz), summary
