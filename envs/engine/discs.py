"""2-D physics of differential-drive discs and a ball in a walled pitch, for compiled kernels.

Every function is a :func:`numba.extending.register_jitable` function on numbers or on one
world's columns of the world arrays, so the same source runs compiled for the CPU (one
world, or many under ``prange``), compiled for CUDA (one thread per world) and as plain
Python (``NUMBA_DISABLE_JIT=1``). Arrays are batch first, each world's numbers side by side
in memory: ``robots[world, body, field]`` with the fields below, ``ball[world, field]``.

The model is the one a robot-soccer simulator needs and no more:

* robots are discs moved by their drive: the two wheels' rim speeds follow their commands
  with a traction-limited acceleration. Contacts correct their positions, and a robot held
  back loses the wheel speed it could not use (:func:`stall_wheels`), so pushing an
  immovable body stalls it;
* the ball is a disc with velocity, slowed by viscous damping and rolling friction;
* contacts are resolved by projecting overlapping bodies apart (shares set by the mass
  ratio) and, for the ball, by a restitution impulse along the contact normal. Discs carry
  no friction at contact, so spin never enters;
* walls are half-planes (plus goal posts as points), so a body is put back inside whatever
  its speed: nothing tunnels through a wall.
"""

from __future__ import annotations

import math

from numba.extending import register_jitable

__all__ = [
    "ROBOT_FIELDS",
    "BALL_FIELDS",
    "track",
    "cos_sin_small",
    "diff_drive_motion",
    "roll_ball",
    "push_ball",
    "separate_discs",
    "unpin_from_ball",
    "stall_wheels",
    "confine_disc",
    "confine_ball",
]

# robots[world, body, field]
ROBOT_FIELDS = ("rx", "ry", "rvx", "rvy", "hc", "hs", "spin", "wl", "wr")
RX, RY, RVX, RVY, HC, HS, SPIN, WL, WR = range(len(ROBOT_FIELDS))
# ball[world, field]
BALL_FIELDS = ("bx", "by", "bvx", "bvy")
BX, BY, BVX, BVY = range(len(BALL_FIELDS))

_SQRT_HALF = math.sqrt(0.5)
_EPS = 1e-9


@register_jitable
def track(current, target, max_step):
    """``current`` moved toward ``target`` by at most ``max_step`` (a rate limiter)."""
    return current + min(max(target - current, -max_step), max_step)


# Taylor coefficients (-1)^k / (2k)! and (-1)^k / (2k + 1)!, k = 1..7
_COS = tuple((-1.0) ** k / math.factorial(2 * k) for k in range(1, 8))
_SIN = tuple((-1.0) ** k / math.factorial(2 * k + 1) for k in range(1, 8))


@register_jitable
def cos_sin_small(x):
    """``(cos x, sin x)``: Taylor series to degree 14 and 15 for ``|x| <= 0.5`` (truncation
    under 1e-18: they agree with the library functions to rounding, 1.1e-16, and cost less),
    the library functions beyond. A robot of the default size turns at most 0.4 rad per
    sub-step."""
    if abs(x) > 0.5:
        return math.cos(x), math.sin(x)
    x2 = x * x
    c = 0.0
    s = 0.0
    for k in range(len(_COS) - 1, -1, -1):  # Horner's rule in x^2
        c = _COS[k] + x2 * c
        s = _SIN[k] + x2 * s
    return 1.0 + x2 * c, x + x * (x2 * s)


@register_jitable
def diff_drive_motion(hc, hs, left, right, axle_half_length, dt):
    """Displacement and new heading ``(dx, dy, hc, hs)`` of a differential-drive robot over ``dt``.

    ``(hc, hs)`` is the heading as a unit vector, ``left``/``right`` the wheels' rim speeds
    (m/s). The robot turns at ``(right - left) / (2 * axle_half_length)`` and moves along the
    chord of its arc (trapezoidal rule: exact direction, length short by ``cos(delta / 2)``,
    under 0.5% for a robot that drives while turning at full rate).
    """
    half_distance = (left + right) * (0.5 * dt * 0.5)
    delta = (right - left) * (dt * 0.5 / axle_half_length)
    cos_d, sin_d = cos_sin_small(delta)
    hc_new = hc * cos_d - hs * sin_d
    hs_new = hs * cos_d + hc * sin_d
    return (hc + hc_new) * half_distance, (hs + hs_new) * half_distance, hc_new, hs_new


@register_jitable
def roll_ball(vx, vy, damping_factor, friction_step, stop_speed):
    """A rolling ball's velocity after one sub-step.

    ``damping_factor`` = exp(-k dt) for viscous damping k (1/s); ``friction_step`` = mu_r g dt,
    the speed rolling friction takes per sub-step; a ball slower than ``stop_speed`` stops.
    """
    speed = math.sqrt(vx * vx + vy * vy)
    if speed <= 0.0:
        return vx, vy
    new_speed = max(speed * damping_factor - friction_step, 0.0)
    if new_speed <= stop_speed:
        return 0.0, 0.0
    scale = new_speed / max(speed, _EPS)
    return vx * scale, vy * scale


@register_jitable
def _to_ball(robots, w, i, bx, by, contact_distance):
    """``(dx, dy, distance)`` from robot ``i`` to a ball at ``(bx, by)``; distance -1 where they
    do not touch (no square root for the bodies that are apart, most of them)."""
    dx = bx - robots[w, i, RX]
    dy = by - robots[w, i, RY]
    d2 = dx * dx + dy * dy
    if d2 >= contact_distance * contact_distance:
        return dx, dy, -1.0
    return dx, dy, math.sqrt(d2)


@register_jitable
def push_ball(robots, ball, w, n, contact_distance, ball_share, restitution):
    """Contacts between the ``n`` robots of world ``w`` and its ball, all at once.

    Each overlap is split between the two, the ball taking ``ball_share`` of it (the robot's
    mass over both masses); a ball approaching a robot gets the impulse of a collision with
    restitution ``restitution`` against a body of that mass ratio, the robot keeping its
    (motor-held) velocity ``robots[RVX/RVY]``. Every robot sees the ball where it was before
    the contacts, and the ball takes the sum of their pushes.
    """
    bx = ball[w, BX]
    by = ball[w, BY]
    bvx = ball[w, BVX]
    bvy = ball[w, BVY]
    push_x = 0.0
    push_y = 0.0
    kick_x = 0.0
    kick_y = 0.0
    for i in range(n):
        dx, dy, dist = _to_ball(robots, w, i, bx, by, contact_distance)
        if dist < 0.0:
            continue
        overlap = contact_distance - dist
        inv = 1.0 / max(dist, _EPS)
        nx = dx * inv
        ny = dy * inv
        vn = (bvx - robots[w, i, RVX]) * nx + (bvy - robots[w, i, RVY]) * ny  # negative: approaching
        impulse = min(vn, 0.0) * ((1.0 + restitution) * ball_share)
        push_b = overlap * ball_share
        push_r = overlap - push_b
        robots[w, i, RX] -= push_r * nx
        robots[w, i, RY] -= push_r * ny
        push_x += push_b * nx
        push_y += push_b * ny
        kick_x += impulse * nx
        kick_y += impulse * ny
    ball[w, BX] = bx + push_x
    ball[w, BY] = by + push_y
    ball[w, BVX] = bvx - kick_x
    ball[w, BVY] = bvy - kick_y


@register_jitable
def separate_discs(robots, moves, w, n, radius):
    """One Jacobi pass pushing apart the overlapping robots (equal discs) of world ``w``.

    Each disc of an overlapping pair moves half the overlap, all pairs measured before any
    moves (``moves[w, body, 0/1]`` is scratch space). With several simultaneous contacts part
    of an overlap may remain, so callers iterate. Two discs on the same spot separate along x,
    each pair by its own sub-micrometre offset. Returns whether anything moved.
    """
    limit = 4.0 * radius * radius
    moved = False
    for i in range(n):
        moves[w, i, 0] = 0.0
        moves[w, i, 1] = 0.0
    pair = 0
    for i in range(n):
        for j in range(i + 1, n):
            pair += 1
            dx = robots[w, i, RX] - robots[w, j, RX] + 1e-7 * pair
            dy = robots[w, i, RY] - robots[w, j, RY]
            d2 = dx * dx + dy * dy
            if d2 >= limit:
                continue
            share = radius / math.sqrt(d2) - 0.5  # half the overlap, as a fraction of the gap
            if share <= 0.0:
                continue
            moved = True
            moves[w, i, 0] += share * dx
            moves[w, i, 1] += share * dy
            moves[w, j, 0] -= share * dx
            moves[w, j, 1] -= share * dy
    if moved:
        for i in range(n):
            robots[w, i, RX] += moves[w, i, 0]
            robots[w, i, RY] += moves[w, i, 1]
    return moved


@register_jitable
def unpin_from_ball(robots, ball, w, n, contact_distance):
    """Move robots fully off a ball that cannot move (it was already placed against walls
    and other bodies): what is left of an overlap after :func:`push_ball`. Returns whether
    anything moved."""
    bx = ball[w, BX]
    by = ball[w, BY]
    moved = False
    for i in range(n):
        dx, dy, dist = _to_ball(robots, w, i, bx, by, contact_distance)
        if dist < 0.0:
            continue
        share = (contact_distance - dist) / max(dist, _EPS)
        robots[w, i, RX] -= share * dx
        robots[w, i, RY] -= share * dy
        moved = True
    return moved


@register_jitable
def stall_wheels(left, right, moved, dt):
    """A differential drive's wheels slowed to the forward distance ``moved`` it covered.

    Where contacts let a robot advance less than its wheels' mean rim speed says (in the same
    direction), both wheels lose the difference, keeping their turn; a robot pushed along
    keeps its wheel speeds (its motors hold them).
    """
    mean = (left + right) * 0.5
    direction = math.copysign(1.0, mean)
    achieved = min(max(moved * (direction / dt), 0.0), abs(mean)) * direction
    slip = achieved - mean
    return left + slip, right + slip


@register_jitable
def confine_disc(x, y, radius, half_length, half_width, corner_leg, corner_line):
    """A disc's position kept inside a walled pitch with 45-degree corners, goal mouths closed."""
    lim_x = half_length - radius
    lim_y = half_width - radius
    x = min(max(x, -lim_x), lim_x)
    y = min(max(y, -lim_y), lim_y)
    if corner_leg > 0.0:
        excess = abs(x) + abs(y) - (corner_line - radius / _SQRT_HALF)
        if excess > 0.0:
            # along the corner wall's inward normal (-sx, -sy)/sqrt(2) by excess/sqrt(2)
            half = excess * 0.5
            x -= math.copysign(half, x)
            y -= math.copysign(half, y)
    return x, y


@register_jitable
def _reflect(u, penetration, e1):
    """Outward velocity component ``u`` after a wall contact flagged by ``penetration`` > 0."""
    if penetration > 0.0 and u > 0.0:
        return u - u * e1
    return u


@register_jitable
def confine_ball(x, y, vx, vy, radius, restitution, half_length, half_width, half_goal, goal_depth,
                 corner_leg, corner_line):  # fmt: skip
    """A ball kept inside a walled pitch and its goal boxes, bouncing off walls and posts.

    Works in the quarter ``x, y >= 0`` (the pitch is symmetric) with velocities taken
    positive outward. The goal mouth is open for a ball whose centre is between the posts;
    inside the goal box its side and back walls hold it; the posts are points.
    Returns ``(x, y, vx, vy)``.
    """
    ax = abs(x)
    ay = abs(y)
    # far from the end and touch lines (posts and corners included) nothing below applies
    if ax - (half_length - radius) <= 0.0 and ay - (half_width - radius - corner_leg) <= 0.0:
        return x, y, vx, vy
    e1 = 1.0 + restitution
    sx = math.copysign(1.0, x)
    sy = math.copysign(1.0, y)
    ux = vx * sx
    uy = vy * sy

    # end walls beside the goal; for a ball between the posts, the back of the goal box
    in_mouth = 1.0 if half_goal - ay > 0.0 else 0.0
    pen = max(ax - (half_length - radius) - in_mouth * goal_depth, 0.0)
    ax -= pen
    ux = _reflect(ux, pen, e1)

    # touch lines; inside a goal box (reachable only through the mouth) its side walls
    in_goal = 1.0 if ax - half_length > 0.0 else 0.0
    pen = max(ay - (half_width - radius) + in_goal * (half_width - half_goal), 0.0)
    ay -= pen
    uy = _reflect(uy, pen, e1)

    # the 45-degree corner walls
    if corner_leg > 0.0:
        pen = max((ax + ay - corner_line) * _SQRT_HALF + radius, 0.0)
        if pen > 0.0:
            ax -= pen * _SQRT_HALF
            ay -= pen * _SQRT_HALF
            un = max((ux + uy) * _SQRT_HALF, 0.0) * (e1 * _SQRT_HALF)
            ux -= un
            uy -= un

    # the posts, as points at (half_length, half_goal)
    px = ax - half_length
    py = ay - half_goal
    dist = math.sqrt(px * px + py * py)
    pen = max(radius - dist, 0.0)
    if pen > 0.0:
        inv = 1.0 / max(dist, _EPS)
        nx = px * inv
        ny = py * inv
        ax += pen * nx
        ay += pen * ny
        un = min(ux * nx + uy * ny, 0.0) * e1
        ux -= un * nx
        uy -= un * ny

    return ax * sx, ay * sy, ux * sx, uy * sy
