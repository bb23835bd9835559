"""The humanoid's rule book for compiled kernels: walk, turn, run falls and the kick's launch.

This is the one place these rules live for the compiled simulators (the full match now, the
corner kick later): each function is a :func:`numba.extending.register_jitable` function of
plain floats, so it compiles for the CPU and for CUDA (as a device function) and runs as plain
Python. The arithmetic is :mod:`.skills`' (the ``ops`` versions the NumPy and torch code call),
operation for operation, so that a player called through either gives the same numbers; the
parameters are :class:`~.skills.PlayerSpec`'s and :class:`~.skills.KickSpec`'s fields, passed
one by one (no dataclasses in a kernel).
"""

from __future__ import annotations

import math

from numba.extending import register_jitable

from .ball import launch_speed

__all__ = ["wrap_angle", "walk_to_command", "advance_player", "run_fall_probability", "launch_velocity"]

_MAX_ELEVATION = math.radians(60.0)  # launch angles are kept in [0, 60] degrees


@register_jitable
def _clip(x, lo, hi):
    return min(max(x, lo), hi)


@register_jitable
def wrap_angle(a):
    """Angle ``a`` wrapped into (-pi, pi] (a modulo, as :func:`.skills.wrap_angle`)."""
    return math.pi - (math.pi - a) % (2.0 * math.pi)


@register_jitable
def walk_to_command(x, y, h, tx, ty, th, speed, acceleration, turn_rate, face_distance):
    """Body-frame command ``(forward, side, turn)`` that walks a player at ``(x, y)`` facing ``h``
    to ``(tx, ty)`` and turns it to ``th``, at up to ``speed`` (:func:`.skills.walk_to_command`:
    beyond ``face_distance`` it faces where it goes, closer in it side-steps while turning to
    ``th``; it slows down so as to stop on the target with its ``acceleration``)."""
    dx = tx - x
    dy = ty - y
    dist = math.sqrt(dx * dx + dy * dy)
    goal_heading = math.atan2(dy, dx) if dist - face_distance > 0.0 else th
    turn = _clip(4.0 * wrap_angle(goal_heading - h), -turn_rate, turn_rate)
    want = min(speed, math.sqrt(2.0 * 0.8 * acceleration * dist))
    inv = want / max(dist, 1e-9)
    wx = dx * inv
    wy = dy * inv
    c = math.cos(h)
    s = math.sin(h)
    return c * wx + s * wy, -s * wx + c * wy, turn


@register_jitable
def advance_player(x, y, h, vx, vy, forward, side, turn, run_speed, back_speed, side_speed, acceleration, turn_rate,
                   dt):  # fmt: skip
    """One step of the walk (:func:`.skills.advance_player`): ``(x, y, h, vx, vy)`` after ``dt``
    seconds of the body-frame command ``forward``, ``side`` (m/s) and ``turn`` (rad/s), scaled
    into the gait's speed ellipse, the world velocity moving toward it by at most
    ``acceleration * dt``."""
    fmax = (run_speed - back_speed) + back_speed if forward > 0.0 else back_speed
    a = forward / fmax
    b = side / side_speed
    scale = 1.0 / max(math.sqrt(a * a + b * b), 1.0)
    forward = forward * scale
    side = side * scale
    c = math.cos(h)
    s = math.sin(h)
    dvx = c * forward - s * side - vx
    dvy = s * forward + c * side - vy
    dv = math.sqrt(dvx * dvx + dvy * dvy)
    step = min(acceleration * dt / max(dv, 1e-9), 1.0)
    vx = vx + dvx * step
    vy = vy + dvy * step
    h = wrap_angle(h + _clip(turn, -turn_rate, turn_rate) * dt)
    return x + vx * dt, y + vy * dt, h, vx, vy


@register_jitable
def run_fall_probability(speed, walk_speed, run_speed, run_fall_rate, dt):
    """Chance of falling within ``dt`` seconds while moving at ``speed``: none up to
    ``walk_speed``, growing with the square of the excess to ``run_fall_rate`` per second at
    ``run_speed`` (:func:`.skills.run_fall_probability`)."""
    span = max(run_speed - walk_speed, 1e-9)
    excess = _clip((speed - walk_speed) / span, 0.0, 1.0)
    return run_fall_rate * dt * excess * excess


@register_jitable
def launch_velocity(direction, distance, n_dir, n_dist, n_elev, overshoot, max_distance, direction_sigma,
                    distance_sigma, elevation, elevation_sigma, roll_linear, roll_quadratic):  # fmt: skip
    """Ball velocity of a kick toward ``direction`` (rad) meant to roll ``distance`` m
    (:func:`.skills.launch_velocity`): ``n_dir``, ``n_dist``, ``n_elev`` are the three
    standard-normal draws of its errors (zeros: the planned kick), the other parameters the
    kick's :class:`~.skills.KickSpec` fields (sigmas already scaled by the kicker's error) and
    the ball's rolling law. Returns ``(vx, vy, vz, executed_distance, elevation)``."""
    planned = min(max(distance, 0.0) + overshoot, max_distance)
    executed_dir = direction + direction_sigma * n_dir
    executed = min(max(planned * (1.0 + distance_sigma * n_dist), 0.0), max_distance)
    elev = _clip(elevation + elevation_sigma * n_elev, 0.0, _MAX_ELEVATION)
    speed = launch_speed(executed, roll_linear, roll_quadratic)
    ground = speed * math.cos(elev)
    return ground * math.cos(executed_dir), ground * math.sin(executed_dir), speed * math.sin(elev), executed, elev
