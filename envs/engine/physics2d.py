"""Batched 2-D physics of discs and a ball, written once for NumPy and torch.

Every function is pure: it takes arrays laid out batch last (``(N, B)`` for N bodies in
B worlds, ``(B,)`` for the one ball of each world) and returns new arrays; nothing is
modified in place. ``ops`` is the :class:`~soccerzoo.envs.engine.backend.ArrayOps` of the
arrays.

The model is the one a robot-soccer simulator needs and no more:

* robots are discs moved by their drive (differential drive here: the two wheels' rim
  speeds follow their commands with a traction-limited acceleration). Contacts correct
  their positions, and a robot held back loses the wheel speed it could not use
  (:func:`stall_wheels`), so pushing an immovable body stalls it;
* the ball is a disc with velocity, slowed by viscous damping and rolling friction;
* contacts are resolved by projecting overlapping bodies apart (shares set by the mass
  ratio) and, for the ball, by a restitution impulse along the contact normal. Discs
  carry no friction at contact, so spin never enters;
* walls are half-planes (plus goal posts as points), so a body is put back inside
  whatever its speed: nothing tunnels through a wall.

``ops.any_positive(x)`` lets NumPy skip a block whose effect is zero in every world (a
contact that touches nothing); torch always runs it, so no host synchronisation happens
on a GPU. Skipping changes no bit of the result.
"""

from __future__ import annotations

import math
from typing import Any

from .backend import ArrayOps
from .geometry import Pitch

__all__ = [
    "rotate_unit",
    "track",
    "diff_drive_motion",
    "roll_ball",
    "pair_difference_matrix",
    "separate_equal_discs",
    "push_ball",
    "unpin_from_ball",
    "stall_wheels",
    "confine_discs",
    "confine_ball",
]

Array = Any

_SQRT_HALF = math.sqrt(0.5)
_EPS = 1e-9


def rotate_unit(ops: ArrayOps, c: Array, s: Array, delta: Array) -> tuple[Array, Array]:
    """Rotate unit vectors ``(c, s)`` by angles ``delta`` (radians)."""
    cos_d = ops.cos(delta)
    sin_d = ops.sin(delta)
    return c * cos_d - s * sin_d, s * cos_d + c * sin_d


def track(ops: ArrayOps, current: Array, target: Array, max_step: float) -> Array:
    """Move ``current`` toward ``target`` by at most ``max_step`` (rate limiter)."""
    return current + ops.clip(target - current, -max_step, max_step)


def diff_drive_motion(
    ops: ArrayOps,
    hc: Array,
    hs: Array,
    left: Array,
    right: Array,
    axle_half_length: float,
    dt: float,
) -> tuple[Array, Array, Array, Array]:
    """Displacement and new heading of differential-drive robots over ``dt``.

    ``(hc, hs)`` is the heading as a unit vector, ``left``/``right`` the wheels' rim speeds
    (m/s). The robot turns at ``(right - left) / (2 * axle_half_length)`` and moves along the
    chord of its arc (trapezoidal rule: exact direction, length short by a factor
    ``cos(delta / 2)``, under 0.5% for a robot that drives while turning at full rate).

    Returns ``(dx, dy, hc_new, hs_new)``.
    """
    speed = (left + right) * (0.5 * dt * 0.5)  # half the distance travelled
    delta = (right - left) * (dt * 0.5 / axle_half_length)
    hc_new, hs_new = rotate_unit(ops, hc, hs, delta)
    return (hc + hc_new) * speed, (hs + hs_new) * speed, hc_new, hs_new


def roll_ball(
    ops: ArrayOps,
    vx: Array,
    vy: Array,
    damping_factor: float,
    friction_step: float,
    stop_speed: float,
) -> tuple[Array, Array]:
    """Slow a rolling ball over one sub-step.

    ``damping_factor`` = exp(-k * dt) for viscous damping k (1/s); ``friction_step`` =
    mu_r * g * dt, the speed rolling friction takes per sub-step; a ball slower than
    ``stop_speed`` stops.
    """
    speed = ops.sqrt(vx * vx + vy * vy)
    if not ops.any_positive(speed):
        return vx, vy
    new_speed = ops.clamp_min(speed * damping_factor - friction_step, 0.0)
    moving = ops.positive(new_speed - stop_speed)
    scale = new_speed * moving / ops.clamp_min(speed, _EPS)
    return vx * scale, vy * scale


def pair_difference_matrix(ops: ArrayOps, n: int) -> tuple[Array, Array, Array]:
    """Pair bookkeeping for ``n`` bodies: ``(D, D.T, tie)``.

    ``D`` is ``(n (n - 1) / 2, n)`` with ``(D @ x)[p] = x[i] - x[j]`` for each pair
    ``p = (i < j)``, so pairwise differences and the scatter of pair corrections back onto
    bodies (``D.T @ f``) cost one matrix product each on every backend. ``tie`` ``(P, 1)``
    holds distinct sub-micrometre offsets that give two bodies on the same spot a direction
    to separate in.
    """
    rows = []
    for i in range(n):
        for j in range(i + 1, n):
            rows.append([1.0 if k == i else -1.0 if k == j else 0.0 for k in range(n)])
    d = ops.asarray(rows)
    tie = ops.asarray([[1e-7 * (p + 1)] for p in range(len(rows))])
    return d, ops.copy(d.T), tie


def separate_equal_discs(
    ops: ArrayOps,
    x: Array,
    y: Array,
    radius: float,
    pairs: Array,
    pairs_t: Array,
    tie: Array,
) -> tuple[Array, Array]:
    """Push apart overlapping discs of equal radius and mass, half the overlap each.

    ``x``, ``y``: ``(N, B)``; ``pairs, pairs_t, tie`` come from :func:`pair_difference_matrix`.
    One Jacobi pass: with several simultaneous contacts part of an overlap may remain, so
    callers iterate.
    """
    dx = pairs @ x + tie  # (P, B): x_i - x_j for every pair i < j
    dy = pairs @ y
    inv_dist = 1.0 / ops.sqrt(dx * dx + dy * dy)
    # each disc of an overlapping pair moves half the overlap: (2 r / d - 1) / 2 of the gap
    share = ops.clamp_min(inv_dist * radius - 0.5, 0.0)
    if not ops.any_positive(share):
        return x, y
    return x + pairs_t @ (share * dx), y + pairs_t @ (share * dy)


def _ball_overlap(ops: ArrayOps, rx: Array, ry: Array, bx: Array, by: Array, contact_distance: float):
    """Vector from each disc to the ball, its length, and how much the two overlap."""
    dx = bx - rx
    dy = by - ry
    dist = ops.sqrt(dx * dx + dy * dy)
    return dx, dy, dist, ops.clamp_min(contact_distance - dist, 0.0)


def push_ball(
    ops: ArrayOps,
    rx: Array,
    ry: Array,
    rvx: Array,
    rvy: Array,
    bx: Array,
    by: Array,
    bvx: Array,
    bvy: Array,
    contact_distance: float,
    ball_share: float,
    restitution: float,
) -> tuple[Array, Array, Array, Array, Array, Array]:
    """Contacts between discs ``(N, B)`` moving at ``(rvx, rvy)`` and one ball ``(B,)``.

    An overlap is split between the two, the ball taking ``ball_share`` of it (the robot's
    mass over the sum of both masses); a ball approaching a disc gets the impulse of a
    collision with restitution ``restitution`` against a body of that mass ratio, the disc
    keeping its (motor-held) velocity. Several discs touching the ball act together.

    Returns ``(rx, ry, bx, by, bvx, bvy)``.
    """
    dx, dy, dist, overlap = _ball_overlap(ops, rx, ry, bx, by, contact_distance)
    if not ops.any_positive(overlap):
        return rx, ry, bx, by, bvx, bvy
    inv = 1.0 / ops.clamp_min(dist, _EPS)
    nx = dx * inv
    ny = dy * inv
    touching = ops.positive(overlap)
    # normal speed of the ball relative to each disc; negative when they approach
    vn = (bvx - rvx) * nx + (bvy - rvy) * ny
    impulse = ops.clamp_max(vn, 0.0) * touching * ((1.0 + restitution) * ball_share)
    push_b = overlap * ball_share
    push_r = overlap - push_b
    return (
        rx - push_r * nx,
        ry - push_r * ny,
        bx + (push_b * nx).sum(0),
        by + (push_b * ny).sum(0),
        bvx - (impulse * nx).sum(0),
        bvy - (impulse * ny).sum(0),
    )


def unpin_from_ball(ops: ArrayOps, rx: Array, ry: Array, bx: Array, by: Array, contact_distance: float):
    """Move discs ``(N, B)`` fully off a ball that cannot move (it was already placed against
    walls and other bodies): what is left of an overlap after :func:`push_ball`."""
    dx, dy, dist, overlap = _ball_overlap(ops, rx, ry, bx, by, contact_distance)
    if not ops.any_positive(overlap):
        return rx, ry
    share = overlap / ops.clamp_min(dist, _EPS)
    return rx - share * dx, ry - share * dy


def stall_wheels(ops: ArrayOps, left: Array, right: Array, moved: Array, dt: float) -> tuple[Array, Array]:
    """Slow a differential drive's wheels to the forward distance ``moved`` it actually covered.

    Where contacts let a robot advance less than its wheels' mean rim speed says (in the
    same direction), both wheels lose the difference, keeping their turn; a robot pushed
    along keeps its wheel speeds (its motors hold them).
    """
    mean = (left + right) * 0.5
    direction = ops.unit_sign(mean)
    achieved = ops.minimum(ops.clamp_min(moved * (direction / dt), 0.0), ops.abs(mean)) * direction
    slip = achieved - mean
    return left + slip, right + slip


def confine_discs(ops: ArrayOps, x: Array, y: Array, radius: float, pitch: Pitch) -> tuple[Array, Array]:
    """Keep discs inside a walled pitch, goal mouths closed (robots stay on the field)."""
    lim_x = pitch.half_length - radius
    lim_y = pitch.half_width - radius
    x = ops.clip(x, -lim_x, lim_x)
    y = ops.clip(y, -lim_y, lim_y)
    if pitch.corner_leg > 0:
        excess = ops.abs(x) + ops.abs(y) - (pitch.corner_line - radius / _SQRT_HALF)
        if ops.any_positive(excess):
            # move along the corner wall's inward normal (-sx, -sy)/sqrt(2) by excess/sqrt(2)
            half = ops.clamp_min(excess, 0.0) * 0.5
            x = x - ops.copysign(half, x)
            y = y - ops.copysign(half, y)
    return x, y


def _reflect(ops: ArrayOps, u: Array, penetration: Array, e1: float) -> Array:
    """Outward velocity component ``u`` after a wall contact flagged by ``penetration`` >= 0."""
    return u - ops.clamp_min(u, 0.0) * ops.positive(penetration) * e1


def confine_ball(
    ops: ArrayOps,
    x: Array,
    y: Array,
    vx: Array,
    vy: Array,
    radius: float,
    restitution: float,
    pitch: Pitch,
) -> tuple[Array, Array, Array, Array]:
    """Keep a ball inside a walled pitch and its goal boxes, bouncing off walls and posts.

    Works in the quarter ``x, y >= 0`` (the pitch is symmetric) with velocities taken
    positive outward. The goal mouth is open for a ball whose centre is between the posts;
    inside the goal box its side and back walls hold it; the posts are points.
    """
    e1 = 1.0 + restitution
    hl, hw, hg = pitch.half_length, pitch.half_width, pitch.half_goal
    ax = ops.abs(x)
    ay = ops.abs(y)
    # the nearest wall is never closer than the nearer of the end and touch lines (posts
    # and corners included): far from both, nothing below can change the ball
    if not ops.any_positive(ops.maximum(ax - (hl - radius), ay - (hw - radius - pitch.corner_leg))):
        return x, y, vx, vy
    sx = ops.unit_sign(x)
    sy = ops.unit_sign(y)
    ux = vx * sx
    uy = vy * sy

    # end walls beside the goal; for a ball between the posts, the back of the goal box
    in_mouth = ops.positive(hg - ay)
    pen = ops.clamp_min(ax - (hl - radius) - in_mouth * pitch.goal_depth, 0.0)
    ax = ax - pen
    ux = _reflect(ops, ux, pen, e1)

    # touch lines; inside a goal box (reachable only through the mouth) its side walls
    in_goal = ops.positive(ax - hl)
    pen = ops.clamp_min(ay - (hw - radius) + in_goal * (hw - hg), 0.0)
    ay = ay - pen
    uy = _reflect(ops, uy, pen, e1)

    # the 45-degree corner walls
    if pitch.corner_leg > 0:
        pen = ops.clamp_min((ax + ay - pitch.corner_line) * _SQRT_HALF + radius, 0.0)
        ax = ax - pen * _SQRT_HALF
        ay = ay - pen * _SQRT_HALF
        un = ops.clamp_min((ux + uy) * _SQRT_HALF, 0.0) * ops.positive(pen) * (e1 * _SQRT_HALF)
        ux = ux - un
        uy = uy - un

    # the posts, as points at (hl, hg)
    px = ax - hl
    py = ay - hg
    dist = ops.sqrt(px * px + py * py)
    pen = ops.clamp_min(radius - dist, 0.0)
    inv = 1.0 / ops.clamp_min(dist, _EPS)
    nx = px * inv
    ny = py * inv
    ax = ax + pen * nx
    ay = ay + pen * ny
    un = ops.clamp_max(ux * nx + uy * ny, 0.0) * ops.positive(pen) * e1
    ux = ux - un * nx
    uy = uy - un * ny

    return ax * sx, ay * sy, ux * sx, uy * sy
