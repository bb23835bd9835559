"""The VSSS world: its state, start layouts and one control step of physics.

Arrays are batch last (``(6, B)`` for the robots, ``(B,)`` for the ball) and every function
works on NumPy and torch alike (see :mod:`soccerzoo.envs.engine.backend`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from functools import cache
from typing import Any

from ..engine import physics2d
from ..engine.backend import ArrayOps
from .config import N_ROBOTS, VSSSConfig, team_sign

__all__ = [
    "VSSSState",
    "ball_potential",
    "wheel_command",
    "world_step",
    "start_layout",
    "FIXED_LAYOUT",
    "START_REGION",
    "MIN_START_GAP",
]

Array = Any

# rSoccer's random start: uniform in this box, bodies at least 0.1 m apart, ball at rest.
START_REGION = (0.65, 0.55)  # |x| <= 0.65, |y| <= 0.55
MIN_START_GAP = 0.1
_START_ATTEMPTS = 16

# Difficulty 0 puts every robot that is not a learning agent here, immobile. Per team
# index, in the team's own frame (it attacks +x): (x, y, heading). Index 0 is the
# team's chaser (the blue attacker of the seed), 1 its goalkeeper, 2 its defender.
FIXED_LAYOUT: tuple[tuple[float, float, float], ...] = (
    (-0.20, 0.00, 0.0),
    (-0.68, 0.00, math.pi / 2),
    (-0.40, 0.20, 0.0),
)


@dataclass
class VSSSState:
    """State of B worlds. Velocities of robots are measured over the last control step."""

    rx: Array  # (6, B) robot positions, m
    ry: Array
    rvx: Array  # (6, B) robot velocities, m/s
    rvy: Array
    hc: Array  # (6, B) heading as a unit vector (cos, sin)
    hs: Array
    spin: Array  # (6, B) angular velocity, rad/s
    wl: Array  # (6, B) wheel rim speeds, m/s
    wr: Array
    bx: Array  # (B,) ball position and velocity
    by: Array
    bvx: Array
    bvy: Array
    potential: Array  # (B,) ball potential in blue's frame after the last step
    steps: Array  # (B,) control steps taken in the episode (int64: a float32 count stops at 2**24)
    difficulty: Array  # (B,) difficulty the episode was started with

    ROBOT_FIELDS = ("rx", "ry", "rvx", "rvy", "hc", "hs", "spin", "wl", "wr")

    @classmethod
    def zeros(cls, ops: ArrayOps, num_worlds: int) -> VSSSState:
        """All worlds at rest with every body at the centre (call a reset before stepping)."""
        arrays = {
            f.name: ops.zeros((N_ROBOTS, num_worlds) if f.name in cls.ROBOT_FIELDS else (num_worlds,))
            for f in fields(cls)
        }
        arrays["hc"] = ops.full((N_ROBOTS, num_worlds), 1.0)
        arrays["steps"] = ops.zeros((num_worlds,), dtype=ops.xp.int64)
        return cls(**arrays)

    def take(self, worlds: Array) -> VSSSState:
        """The state of the worlds at indices ``worlds`` (a new state, batch ``len(worlds)``)."""
        return VSSSState(**{f.name: getattr(self, f.name)[..., worlds] for f in fields(self)})


def ball_potential(ops: ArrayOps, bx: Array, by: Array, cfg: VSSSConfig) -> Array:
    """rSoccer's ball potential in blue's frame: -1 at blue's goal, 0 at yellow's, -0.5 at the centre.

    phi = ((|b - own goal'| - |b - their goal'|) / L - 1) / 2 with distances stretched by
    sqrt(2) across the pitch, measured to the backs of the goals (rSoccer ``vss_gym.py``).
    Yellow's potential is ``-1 - phi``.
    """
    reach = cfg.pitch.half_length + cfg.pitch.goal_depth
    dy2 = 2.0 * by * by
    to_attacked = reach - bx
    to_defended = reach + bx
    d_att = ops.sqrt(to_attacked * to_attacked + dy2)
    d_def = ops.sqrt(to_defended * to_defended + dy2)
    return ((d_def - d_att) * (1.0 / cfg.pitch.length) - 1.0) * 0.5


def wheel_command(ops: ArrayOps, fraction: Array, cfg: VSSSConfig) -> Array:
    """Action fractions in [-1, 1] to wheel rim speeds, with rSoccer's dead zone."""
    speed = fraction * cfg.robot.max_wheel_speed
    return speed * ops.positive(ops.abs(speed) - cfg.robot.dead_zone)


def world_step(
    ops: ArrayOps, s: VSSSState, cmd_l: Array, cmd_r: Array, cfg: VSSSConfig, pairs: tuple[Array, Array, Array]
) -> Array:
    """Advance every world by one control step with wheel commands ``(6, B)`` in m/s.

    Updates ``s`` (its arrays are replaced, not written into) and returns the goal signal
    ``(B,)``: +1 where the ball is in yellow's goal (blue scored), -1 in blue's, else 0.
    ``pairs`` is the robots' pair bookkeeping
    (:func:`~soccerzoo.envs.engine.physics2d.pair_difference_matrix`).
    """
    robot, ball, pitch = cfg.robot, cfg.ball, cfg.pitch
    dt = cfg.dt
    dv = robot.acceleration * dt
    damping = math.exp(-ball.damping * dt)
    friction = ball.rolling_friction * 9.81 * dt
    contact = robot.radius + ball.radius
    ball_share = robot.mass / (robot.mass + ball.mass)
    inv_dt = 1.0 / dt

    rx, ry, hc, hs, wl, wr = s.rx, s.ry, s.hc, s.hs, s.wl, s.wr
    bx, by, bvx, bvy = s.bx, s.by, s.bvx, s.bvy
    x0, y0 = rx, ry
    turned = 0.0
    for _ in range(cfg.substeps):
        x_start, y_start = rx, ry
        # drive: wheels follow their commands with traction-limited acceleration
        wl = physics2d.track(ops, wl, cmd_l, dv)
        wr = physics2d.track(ops, wr, cmd_r, dv)
        turned = turned + (wr - wl)
        dx, dy, hc, hs = physics2d.diff_drive_motion(ops, hc, hs, wl, wr, robot.axle_half_length, dt)
        rx = rx + dx
        ry = ry + dy
        bvx, bvy = physics2d.roll_ball(ops, bvx, bvy, damping, friction, ball.stop_speed)
        bx = bx + bvx * dt
        by = by + bvy * dt
        # contacts: robots kick the ball, the walls hold it; then robots separate from each
        # other, from the (now placed) ball and from the walls, in a few Jacobi passes
        rx, ry, bx, by, bvx, bvy = physics2d.push_ball(
            ops, rx, ry, dx * inv_dt, dy * inv_dt, bx, by, bvx, bvy, contact, ball_share, ball.restitution_robot
        )
        bx, by, bvx, bvy = physics2d.confine_ball(ops, bx, by, bvx, bvy, ball.radius, ball.restitution_wall, pitch)
        for _ in range(cfg.contact_iterations):
            rx, ry = physics2d.confine_discs(ops, rx, ry, robot.radius, pitch)
            sx, sy = physics2d.separate_equal_discs(ops, rx, ry, robot.radius, *pairs)
            ux, uy = physics2d.unpin_from_ball(ops, sx, sy, bx, by, contact)
            if ux is rx and uy is ry:  # nothing overlaps (NumPy only knows): later passes would change nothing
                break
            rx, ry = ux, uy
        rx, ry = physics2d.confine_discs(ops, rx, ry, robot.radius, pitch)  # the walls have the last word
        # a blocked robot's wheels slow down with it (they roll on the floor): the motor must
        # accelerate them again, so a robot pushing an immovable one stalls instead of
        # forcing its way in
        wl, wr = physics2d.stall_wheels(ops, wl, wr, (rx - x_start) * hc + (ry - y_start) * hs, dt)

    norm = 1.0 / ops.sqrt(hc * hc + hs * hs)  # keep the heading a unit vector despite rounding
    inv_step = 1.0 / cfg.control_dt
    s.rvx = (rx - x0) * inv_step
    s.rvy = (ry - y0) * inv_step
    s.spin = turned * (dt * 0.5 / robot.axle_half_length * inv_step)
    s.rx, s.ry, s.hc, s.hs, s.wl, s.wr = rx, ry, hc * norm, hs * norm, wl, wr
    s.bx, s.by, s.bvx, s.bvy = bx, by, bvx, bvy
    # Only a ball inside a goal box can be beyond a goal line (walls hold it elsewhere);
    # like rSoccer, a goal is the ball's centre crossing the line.
    return ops.positive(ops.abs(bx) - pitch.half_length) * ops.unit_sign(bx)


def start_layout(
    ops: ArrayOps,
    rng: Any,
    num: int,
    difficulty: Array,
    controlled: Array,
    cfg: VSSSConfig,
) -> tuple[Array, Array, Array, Array, Array, Array]:
    """Start positions of ``num`` worlds: ``(rx, ry, hc, hs)`` of shape ``(6, num)``, ``(bx, by)``.

    The ball and the learning robots (``controlled``, a ``(6, 1)`` 0/1 array) start
    uniformly in the start region, facing anywhere. Every other robot starts at
    ``fixed + difficulty * (uniform - fixed)``: immobile obstacles on :data:`FIXED_LAYOUT` at
    difficulty 0, rSoccer's random start at 1. Bodies are redrawn (up to 16 times) until no
    two are closer than 0.1 m.
    """
    fixed_x, fixed_y, fixed_h, eye = _layout_constants(ops)
    free = controlled + (1.0 - controlled) * difficulty  # (6, num): weight of the random draw
    hx, hy = START_REGION
    px = ops.uniform(rng, (N_ROBOTS + 1, num), -hx, hx)
    py = ops.uniform(rng, (N_ROBOTS + 1, num), -hy, hy)
    turn = ops.uniform(rng, (N_ROBOTS, num), -math.pi, math.pi)
    fx = ops.concat([fixed_x + free * (px[:N_ROBOTS] - fixed_x), px[N_ROBOTS:]], 0)
    fy = ops.concat([fixed_y + free * (py[:N_ROBOTS] - fixed_y), py[N_ROBOTS:]], 0)
    # rejection: redraw every body of a too-close pair; fixed robots do not move when redrawn
    weight = ops.concat([free, ops.full((1, num), 1.0)], 0)
    base_x = ops.concat([fixed_x * (1.0 - free), ops.zeros((1, num))], 0)
    base_y = ops.concat([fixed_y * (1.0 - free), ops.zeros((1, num))], 0)
    for _ in range(_START_ATTEMPTS):
        dx = fx[:, None] - fx[None, :]
        dy = fy[:, None] - fy[None, :]
        close = ((dx * dx + dy * dy + eye) < MIN_START_GAP**2).any(1)  # (7, num)
        if not bool(close.any()):
            break
        redraw = ops.to_float(close)
        fx = fx + redraw * (base_x + weight * ops.uniform(rng, (N_ROBOTS + 1, num), -hx, hx) - fx)
        fy = fy + redraw * (base_y + weight * ops.uniform(rng, (N_ROBOTS + 1, num), -hy, hy) - fy)
    heading = fixed_h + free * turn
    return fx[:N_ROBOTS], fy[:N_ROBOTS], ops.cos(heading), ops.sin(heading), fx[N_ROBOTS], fy[N_ROBOTS]


@cache
def _layout_constants(ops: ArrayOps) -> tuple[Array, Array, Array, Array]:
    """:data:`FIXED_LAYOUT` for all six robots in world coordinates (x, y, heading, each
    ``(6, 1)``) and a ``(7, 7, 1)`` identity that keeps a body from being too close to itself."""
    xs, ys, hs = [], [], []
    for robot in range(N_ROBOTS):
        x, y, h = FIXED_LAYOUT[robot % len(FIXED_LAYOUT)]
        sign = team_sign(robot)  # yellow's frame is the world turned by pi
        xs.append(sign * x)
        ys.append(sign * y)
        hs.append(h if sign > 0 else h + math.pi)
    eye = [[1.0 if i == j else 0.0 for j in range(N_ROBOTS + 1)] for i in range(N_ROBOTS + 1)]
    return ops.asarray(xs)[:, None], ops.asarray(ys)[:, None], ops.asarray(hs)[:, None], ops.asarray(eye)[:, :, None]
