"""The league's ball: constants and the rolling model, shared by every 3-D SoccerZoo pitch.

On the ground the ball decelerates as FC Portugal's ball predictor measured on the league's
simulator (``ball_predictor.cpp``): ``dv/dt = -(a v + b v^2)`` with ``a = 1 /s`` and
``b = 0.01 /m``, which brings a ball kicked at ``v0`` to rest after
``d(v0) = ln(1 + b v0 / a) / b`` (about ``v0`` metres: 4.88 m from 5 m/s, 13.98 m from 15 m/s).
In the air only a light linear drag acts (SimSpark's 0.01 N s/m on the 0.026 kg ball).

The model is solved exactly over a step, so a simulator that applies
:meth:`BallModel.roll_factor` once per physics step (pybullet in ``corner_kick``, the 2.5-D
ball of ``full_match``) rolls the ball the same way at any step length.

The model is implemented once, in the module-level functions (:func:`step_ball`,
:func:`ball_step`, :func:`land`, :func:`ground_impact`, :func:`grounded`, :func:`roll_factor`,
:func:`air_factor`, :func:`launch_speed`) on plain floats, with the model's constants passed
one by one: they are :func:`numba.extending.register_jitable` functions for the compiled
simulators (CPU and CUDA), and run as plain Python too. :class:`BallModel`'s methods of the
same names are thin wrappers that pass its constants (Python floats only).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

from numba.extending import register_jitable

from .validation import check_bounds, check_fields

__all__ = [
    "BallModel",
    "ROBOCUP_BALL",
    "roll_factor",
    "air_factor",
    "launch_speed",
    "grounded",
    "ground_impact",
    "land",
    "step_ball",
    "ball_step",
]


@dataclass(frozen=True)
class BallModel:
    """Physical constants of a ball.

    Attributes:
        radius, mass: metres, kilograms (league: 0.042, 0.026).
        roll_linear, roll_quadratic: ``a`` (1/s) and ``b`` (1/m) of the rolling deceleration
            ``a v + b v^2`` (FC Portugal's fit: k2 = -1, k1 = -0.01).
        air_drag: linear drag rate in the air, 1/s (SimSpark: 0.01 / 0.026).
        restitution: bounce on the ground, posts, crossbar and players (SimSpark ball bounce 0.8).
        rest_speed: a ball on the ground slower than this (m/s) stops (static friction; the
            exponential model alone never stops, and the last millimetres do not matter).
        gravity: m/s^2.
        ground_friction: friction coefficient of an impact on the ground: a ball that lands
            skidding loses up to this times the change of its vertical speed.
        bounce_speed: a ball that lands slower than this (m/s) does not bounce (a hop under
            13 mm): it lands for good, so that a ball hopping in place settles.

    Valid ranges (:attr:`BOUNDS`, checked at construction; ``ValueError`` naming the field):
    sizes and masses from the league's ball (0.042 m, 0.026 kg) up to a size-5 football
    (0.11 m, 0.41 kg, RCSSServerMJ) with room on both sides: radius 0.01-0.15 m (it fits the
    league's 2.1 x 0.8 m goal and clears a player facing it from 0.5 m away), mass
    0.005-1 kg; the rolling law within 10 times FC Portugal's fit (a 0.1-10 /s, b 0-0.1 /m);
    air drag 0-10 /s (26 times SimSpark's); restitution and friction coefficients 0-1 and
    0-2; speeds below which the ball stops or lands 0-1 and 0-5 m/s; gravity 1-30 m/s^2.
    """

    BOUNDS: ClassVar[dict[str, tuple[float, float]]] = {
        "radius": (0.01, 0.15),
        "mass": (0.005, 1.0),
        "roll_linear": (0.1, 10.0),
        "roll_quadratic": (0.0, 0.1),
        "air_drag": (0.0, 10.0),
        "restitution": (0.0, 1.0),
        "rest_speed": (0.0, 1.0),
        "gravity": (1.0, 30.0),
        "ground_friction": (0.0, 2.0),
        "bounce_speed": (0.0, 5.0),
    }

    radius: float = 0.042
    mass: float = 0.026
    roll_linear: float = 1.0
    roll_quadratic: float = 0.01
    air_drag: float = 0.01 / 0.026
    restitution: float = 0.8
    rest_speed: float = 0.03
    gravity: float = 9.81
    ground_friction: float = 0.5
    bounce_speed: float = 0.5

    def __post_init__(self) -> None:
        check_fields(self, positive=("radius", "mass", "roll_linear", "gravity"),
                     non_negative=("roll_quadratic", "air_drag", "rest_speed", "ground_friction",
                                   "bounce_speed"))  # fmt: skip
        check_bounds(self)

    # The methods are the module-level functions below with this model's constants: one
    # implementation, for the pybullet scene and the compiled full match alike (floats only).
    def roll_factor(self, speed: float, dt: float) -> float:
        """Factor by which rolling for ``dt`` seconds scales a ground speed ``speed``
        (:func:`roll_factor`: the exact solution of ``dv/dt = -(a v + b v^2)``)."""
        return roll_factor(speed, dt, self.roll_linear, self.roll_quadratic)

    def air_factor(self, dt: float) -> float:
        """Factor by which air drag scales the velocity over ``dt`` seconds (:func:`air_factor`)."""
        return air_factor(dt, self.air_drag)

    def roll_distance(self, speed: float) -> float:
        """Distance a ball rolling at ``speed`` covers before it stops (continuous model)."""
        if self.roll_quadratic == 0:
            return speed / self.roll_linear
        return math.log1p(self.roll_quadratic * speed / self.roll_linear) / self.roll_quadratic

    def launch_speed(self, distance: float) -> float:
        """Ground speed that makes the ball roll ``distance`` metres (:func:`launch_speed`, the
        inverse of :meth:`roll_distance`)."""
        return launch_speed(distance, self.roll_linear, self.roll_quadratic)

    def ground_impact(self, vx: float, vy: float, vz: float, wx: float, wy: float) -> tuple[float, ...]:
        """Velocity and spin ``(vx, vy, vz, wx, wy)`` just after the ball hits the ground at ``vz < 0``
        (:func:`ground_impact`): the vertical speed reflected with :attr:`restitution` (or cancelled
        below :attr:`bounce_speed`); friction against the skid of the contact point, with an
        impulse of at most :attr:`ground_friction` times the vertical one and no more than brings
        the ball to rolling (2/7 of the skid for a solid sphere)."""
        return ground_impact(vx, vy, vz, wx, wy, self.radius, self.restitution, self.bounce_speed,
                             self.ground_friction)  # fmt: skip

    def land(self, z: float, vz: float, vx: float, vy: float, wx: float, wy: float, dt: float) -> tuple[float, ...]:
        """A step of ``dt`` seconds in which a ball at height ``z`` falling at ``vz`` reaches the
        ground (:func:`land`): the moment of contact is solved from ``z + vz t - g t^2 / 2 =
        radius``, the impact is :meth:`ground_impact`, the rest of the step is flown (or the ball
        lies still, after a landing for good). Returns ``(z, vz, vx, vy, wx, wy)`` at the end of
        the step."""
        return land(z, vz, vx, vy, wx, wy, dt, self.radius, self.gravity, self.restitution, self.bounce_speed,
                    self.ground_friction)  # fmt: skip

    def grounded(self, z: float, vz: float) -> bool:
        """Whether a ball rolls on the ground: its centre within 2 mm of rolling height, not
        hopping faster than 0.5 m/s (:func:`grounded`)."""
        return grounded(z, vz, self.radius)

    def step(
        self, z: float, vx: float, vy: float, vz: float, wx: float, wy: float, wz: float, dt: float
    ) -> tuple[float, ...]:
        """The ball's own dynamics over a step of ``dt`` seconds, before any contact
        (:func:`step_ball`).

        On the ground (:meth:`grounded`) the rolling law scales velocity and spin (a ball
        slower than :attr:`rest_speed` stops); in the air drag scales them; gravity acts; a
        ball that would pass the ground within the step lands (:meth:`land`, solved at the
        moment of contact). Returns ``(vx, vy, vz, wx, wy, wz, z_end, vz_move)``: velocity and
        spin at the end of the step, the height at its end (``z + vz dt`` in flight, the
        semi-implicit step a rigid-body engine takes), and the vertical speed that moves the
        ball from ``z`` to ``z_end`` in ``dt`` (what to hand such an engine). The pybullet
        corner kick and the full match's 2.5-D ball both step their ball with this.
        """
        return step_ball(z, vx, vy, vz, wx, wy, wz, dt, self.radius, self.roll_linear, self.roll_quadratic,
                         self.air_drag, self.restitution, self.rest_speed, self.gravity, self.ground_friction,
                         self.bounce_speed)  # fmt: skip

    def rest_point(self, x: float, y: float, vx: float, vy: float) -> tuple[float, float]:
        """Where a ball rolling from ``(x, y)`` at ``(vx, vy)`` comes to rest (no obstacles)."""
        speed = math.hypot(vx, vy)
        if speed == 0.0:
            return x, y
        d = self.roll_distance(speed) / speed
        return x + vx * d, y + vy * d


ROBOCUP_BALL = BallModel()


# -- the same model on plain floats, for compiled kernels ---------------------------------------------
@register_jitable
def roll_factor(speed, dt, roll_linear, roll_quadratic):
    """:meth:`BallModel.roll_factor`: the factor rolling for ``dt`` seconds scales ``speed`` by."""
    growth = math.exp(roll_linear * dt)
    ratio = roll_quadratic / roll_linear
    return 1.0 / (growth + (growth - 1.0) * ratio * speed)


@register_jitable
def air_factor(dt, air_drag):
    """:meth:`BallModel.air_factor`: the factor air drag scales the velocity by over ``dt`` seconds."""
    return math.exp(-air_drag * dt)


@register_jitable
def launch_speed(distance, roll_linear, roll_quadratic):
    """:meth:`BallModel.launch_speed`: the ground speed that rolls the ball ``distance`` metres."""
    distance = max(distance, 0.0)
    if roll_quadratic == 0:
        return distance * roll_linear
    return math.expm1(roll_quadratic * distance) * (roll_linear / roll_quadratic)


@register_jitable
def grounded(z, vz, radius):
    """:meth:`BallModel.grounded`: whether a ball at height ``z`` moving up at ``vz`` rolls on the ground."""
    return z < radius + 2e-3 and abs(vz) < 0.5


@register_jitable
def ground_impact(vx, vy, vz, wx, wy, radius, restitution, bounce_speed, ground_friction):
    """:meth:`BallModel.ground_impact`: velocity and spin ``(vx, vy, vz, wx, wy)`` just after the
    ball hits the ground at ``vz < 0`` (a bounce, or none below ``bounce_speed``; friction
    against the skid)."""
    vz_after = -restitution * vz if -bounce_speed - vz > 0.0 else 0.0
    slip_x = vx - radius * wy  # velocity of the contact point
    slip_y = vy + radius * wx
    slip = math.sqrt(slip_x * slip_x + slip_y * slip_y)
    impulse = min(ground_friction * (vz_after - vz), 2.0 / 7.0 * slip)
    per_slip = impulse / max(slip, 1e-12)
    jx = -per_slip * slip_x
    jy = -per_slip * slip_y
    return vx + jx, vy + jy, vz_after, wx + 2.5 / radius * jy, wy - 2.5 / radius * jx


@register_jitable
def land(z, vz, vx, vy, wx, wy, dt, radius, gravity, restitution, bounce_speed, ground_friction):
    """:meth:`BallModel.land`: a step of ``dt`` seconds in which a ball at height ``z`` falling at
    ``vz`` reaches the ground; returns ``(z, vz, vx, vy, wx, wy)`` at the end of the step."""
    g = gravity
    drop = max(z - radius, 0.0)
    t = 0.0  # a ball already on the ground lands at once
    if drop > 0.0:
        fall = (vz + math.sqrt(max(vz * vz + 2.0 * g * drop, 0.0))) * (1.0 / g)
        t = min(max(fall, 0.0), dt)
    vx, vy, up, wx, wy = ground_impact(vx, vy, vz - g * t, wx, wy, radius, restitution, bounce_speed,
                                       ground_friction)  # fmt: skip
    rest = dt - t
    lift = up * rest - 0.5 * g * rest * rest
    # a landing for good, or a bounce too small to last the step, leaves the ball on the ground
    if up > 0.0 and lift > 0.0:
        return radius + lift, up - g * rest, vx, vy, wx, wy
    return radius, 0.0, vx, vy, wx, wy


@register_jitable
def step_ball(z, vx, vy, vz, wx, wy, wz, dt, radius, roll_linear, roll_quadratic, air_drag, restitution, rest_speed,
              gravity, ground_friction, bounce_speed):  # fmt: skip
    """:meth:`BallModel.step`: the ball's own motion over ``dt`` seconds (rolling law on the
    ground, drag in the air, gravity, a landing solved at its moment). Returns ``(vx, vy, vz,
    wx, wy, wz, z_end, vz_move)``: ``vz_move`` moves the ball from ``z`` to ``z_end`` in ``dt``
    (``vz`` unless it lands within the step)."""
    on_ground = grounded(z, vz, radius)
    speed = math.sqrt(vx * vx + vy * vy)
    f = roll_factor(speed, dt, roll_linear, roll_quadratic)
    if not speed * f - rest_speed + 1e-15 > 0.0:
        f = 0.0  # stops below the rest speed
    air = air_factor(dt, air_drag)
    scale = f if on_ground else air
    vx = vx * scale
    vy = vy * scale
    wx = wx * scale
    wy = wy * scale
    wz = wz * scale
    # a stopped ball on the ground stops hopping too; in the air drag slows the fall
    if on_ground:
        vz0 = vz * 0.0 if 1e-15 - f > 0.0 and 0.05 - abs(vz) > 0.0 else vz
    else:
        vz0 = vz * air
    vz = vz0 - gravity * dt
    z_end = z + vz * dt
    if -vz > 0.0 and radius - z_end > 0.0:  # the ball lands within the step
        z_end, vz, vx, vy, wx, wy = land(z, vz0, vx, vy, wx, wy, dt, radius, gravity, restitution, bounce_speed,
                                         ground_friction)  # fmt: skip
        return vx, vy, vz, wx, wy, wz, z_end, (z_end - z) * (1.0 / dt)
    return vx, vy, vz, wx, wy, wz, z_end, vz


@register_jitable
def ball_step(z, vx, vy, vz, wx, wy, dt, radius, roll_linear, roll_quadratic, air_drag, restitution, rest_speed,
              gravity, ground_friction, bounce_speed):  # fmt: skip
    """:func:`step_ball` without the spin about z: the ball's own motion over ``dt`` seconds.
    Returns ``(vx, vy, vz, wx, wy, z_end)``."""
    vx, vy, vz, wx, wy, _, z_end, _ = step_ball(z, vx, vy, vz, wx, wy, 0.0, dt, radius, roll_linear, roll_quadratic,
                                                air_drag, restitution, rest_speed, gravity, ground_friction,
                                                bounce_speed)  # fmt: skip
    return vx, vy, vz, wx, wy, z_end
