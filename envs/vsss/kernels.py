"""The VSSS world's per-cycle work as compiled kernels: one step of one world, written once.

:func:`step_world` does everything an environment step needs for world ``w``: the built-in
robots' decisions, the agents' wheel commands, the physics sub-steps with their contacts,
the ball potential, the reward and its terms, the end of the episode, the reset of a
finished world (batched API) and the observations. :func:`reset_world` starts an episode.
Both are :func:`~numba.extending.register_jitable` functions, compiled for the CPU by the
loops at the bottom of this module (``step_range`` for one world or a small batch,
``step_parallel`` sharing a batch out to threads with ``prange``) and for CUDA by
:mod:`soccerzoo.envs.vsss.cuda`.

The world arrays (batch first, see :mod:`soccerzoo.envs.engine.discs`):

* ``robots`` ``(B, 6, 9)`` float64: x, y, vx, vy, heading cos, sin, angular velocity,
  wheel rim speeds (left, right), robots in :data:`~.config.ROBOT_NAMES` order;
* ``ball`` ``(B, 4)`` float64: x, y, vx, vy;
* ``world`` ``(B, 4)`` float64: ball potential after the last step, the episode's
  difficulty, the difficulty the next episode starts with, and the robots that have touched
  the ball in the episode (a bitmask of robot indices, bit ``i`` for robot ``i``: exact in a
  float64; see :func:`note_touches`);
* ``steps`` ``(B,)`` int64, ``returns`` ``(B, A)`` float32 (the episode's return so far,
  summed in float32 as a training loop would), ``rng`` ``(B, 3)`` int64, the generators
  (:mod:`soccerzoo.envs.engine.rng`);
* ``scratch`` ``(B, 6, 9)`` float64, work space of the step.

A step writes three fresh arrays: ``out`` ``(B, A, C)`` float32 (each agent's observation,
the observation the step ended on where worlds reset automatically, then reward, the four
reward terms, the episode's return, the goal signal and whether the agent's robot touched
the ball in the episode at the ``O_*`` columns), ``flags`` ``(B, 2)`` bool (terminated,
truncated) and ``lengths`` ``(B,)`` int64.

Constants come in two vectors built by :func:`~.simulation.kernel_parameters` (``fp``, float64,
indexed by the ``F_*`` names; ``ip``, int64, by the ``I_*`` names), so that one compiled
kernel serves every configuration.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange
from numba.extending import register_jitable

from ..engine.discs import (
    BVX,
    BVY,
    BX,
    BY,
    HC,
    HS,
    RVX,
    RVY,
    RX,
    RY,
    SPIN,
    WL,
    WR,
    _to_ball,
    confine_ball,
    confine_disc,
    diff_drive_motion,
    push_ball,
    roll_ball,
    separate_discs,
    stall_wheels,
    track,
    unpin_from_ball,
)
from ..engine.rng import uniform
from .config import N_ROBOTS, team_sign
from .observations import EGO, RSOCCER_BOUND, RSOCCER_SIZE, STATE_SIZE

N_BODIES = N_ROBOTS + 1  # the ball is body 6 of a start layout
START_ATTEMPTS = 16

# world[world, field]
POTENTIAL, DIFFICULTY, NEXT_DIFFICULTY, TOUCHED = range(4)
WORLD_FIELDS = ("potential", "difficulty", "next_difficulty", "touched")
# scratch[world, robot, field]
_MOVE_X, _MOVE_Y, _X0, _Y0, _XS, _YS, _TURNED, _CMD_L, _CMD_R = range(9)
SCRATCH_FIELDS = 9
# reward terms, in TERMS order
TERM_BALL_POTENTIAL, TERM_MOVE, TERM_ENERGY, TERM_GOAL = range(4)

# float parameters, fp[...]
(
    F_DT, F_CONTROL_DT, F_DV, F_DAMPING, F_FRICTION, F_STOP_SPEED, F_CONTACT, F_BALL_SHARE,
    F_RESTITUTION_ROBOT, F_RESTITUTION_WALL, F_ROBOT_RADIUS, F_BALL_RADIUS, F_AXLE, F_WHEEL_RADIUS,
    F_MAX_WHEEL_SPEED, F_DEAD_ZONE, F_HALF_LENGTH, F_HALF_WIDTH, F_HALF_GOAL, F_GOAL_DEPTH, F_CORNER_LEG,
    F_CORNER_LINE, F_LENGTH, F_W_BALL_POTENTIAL, F_W_MOVE, F_W_ENERGY, F_W_GOAL, F_INV_DIAGONAL,
    F_INV_BALL_SPEED, F_INV_SPEED, F_INV_SPIN, F_RS_POSITION, F_RS_VELOCITY, F_RS_SPIN, F_START_X,
    F_START_Y, F_START_GAP, F_CHASER_SPEED, F_KEEPER_SPEED, F_DEFENDER_SPEED, F_FIXED,
) = range(41)  # fmt: skip
# F_FIXED .. F_FIXED + 18: the fixed layout, (x, y, heading) of each robot in world coordinates
N_FLOAT_PARAMETERS = F_FIXED + 3 * N_ROBOTS
# int parameters, ip[...]: the options, then the agents' robot indices and the learning robots' flags
(
    I_SUBSTEPS, I_CONTACT_ITERATIONS, I_MAX_CYCLES, I_RSOCCER_OBS, I_AUTORESET, I_OBS_SIZE, I_NUM_AGENTS,
    I_REWARD_COLUMN, I_AGENTS,
) = range(9)  # fmt: skip
I_CONTROLLED = I_AGENTS + N_ROBOTS  # ip[I_AGENTS + a]: robot of agent a; ip[I_CONTROLLED + i]: 1 if robot i learns
N_INT_PARAMETERS = I_CONTROLLED + N_ROBOTS
# the step's float32 output out[world, agent, column]: the observation, the observation the step
# ended on (automatic resets only), then these columns from ip[I_REWARD_COLUMN] on; O_TOUCHED is 1 where
# the agent's robot touched the ball in the episode, as of the end of the step (before any automatic reset)
O_REWARD, O_TERMS, O_RETURN, O_GOAL, O_TOUCHED = 0, 1, 5, 6, 7
N_OUTPUT_COLUMNS = 8
# the step's flags[world, k]
TERMINATED, TRUNCATED = 0, 1

EGO_SIZE = EGO.size
__all__ = ["step_world", "reset_world", "step_range", "step_parallel", "reset_range", "reset_parallel",
           "observe_all", "global_state_all", "steer", "attack_target", "ball_potential", "RSOCCER_SIZE", "STATE_SIZE"]

_BEHIND = 0.09  # how far behind the ball the approach point lies, m
_AROUND = 0.10  # sideways clearance when going around the ball, m
_THROUGH = 0.20  # how far past the ball a push aims, m
_INV_PI = 1.0 / math.pi


@register_jitable
def _positive(x):
    return 1.0 if x > 0.0 else 0.0


@register_jitable
def _clip(x, lo, hi):
    return min(max(x, lo), hi)


# -- decisions ---------------------------------------------------------------------------------
@register_jitable
def steer(fwd, left, speed, arrive):
    """Wheel fractions ``(left, right)`` in [-1, 1] that drive a differential robot to a point
    ``(fwd, left)`` in its own frame (x along its heading).

    The robot drives whichever face (front or back) points closer to the target, turns
    toward it in proportion to the sine of the heading error, and slows within ``arrive``
    metres.
    """
    dist = math.sqrt(fwd * fwd + left * left)
    inv = 1.0 / max(dist, 1e-6)
    cos_e = fwd * inv
    sin_e = left * inv
    approach = min(dist * (1.0 / arrive), 1.0)
    v = speed * cos_e * approach
    w = speed * sin_e * math.copysign(1.0, cos_e)
    l_wheel = v - w
    r_wheel = v + w
    scale = 1.0 / max(max(abs(l_wheel), abs(r_wheel)), 1.0)
    return l_wheel * scale, r_wheel * scale


@register_jitable
def attack_target(px, py, bx, by, gx, gy):
    """Where a robot at ``(px, py)`` should drive to push the ball at ``(bx, by)`` toward ``(gx, gy)``.

    Behind the ball and lined up: a point past the ball on the line to the goal. Behind but
    off the line: the approach point behind the ball. In front of or beside the ball: the
    approach point moved sideways, so the robot goes around the ball instead of pushing it
    the wrong way. Any frame works, as long as all points share it.
    """
    ux = gx - bx
    uy = gy - by
    inv = 1.0 / max(math.sqrt(ux * ux + uy * uy), 1e-6)
    ux *= inv
    uy *= inv
    rx = px - bx
    ry = py - by
    along = rx * ux + ry * uy  # negative: the robot is behind the ball
    across = ry * ux - rx * uy
    in_front = _positive(along + 0.05)
    lined_up = _positive(-0.02 - along) * _positive(0.035 - abs(across))
    side = math.copysign(1.0, across) * (_AROUND * in_front)
    approach_x = bx - ux * _BEHIND - uy * side
    approach_y = by - uy * _BEHIND + ux * side
    push_x = bx + ux * _THROUGH
    push_y = by + uy * _THROUGH
    return approach_x + lined_up * (push_x - approach_x), approach_y + lined_up * (push_y - approach_y)


@register_jitable
def builtin_wheels(robots, ball, world, fp, j, w):
    """Wheel fractions of built-in robot ``j`` of world ``w`` (role ``j % 3``: chaser,
    goalkeeper, defender; see :mod:`soccerzoo.envs.vsss.control`)."""
    role = j % 3
    sign = team_sign(j)
    speed = world[w, DIFFICULTY] * fp[F_CHASER_SPEED + role]
    if speed <= 0.0:  # at difficulty 0 the built-in robots stand still
        return 0.0, 0.0
    half_length = fp[F_HALF_LENGTH]
    px = robots[w, j, RX]
    py = robots[w, j, RY]
    hc = robots[w, j, HC]
    hs = robots[w, j, HS]
    # the team frame: each robot's team attacks +x
    qx = px * sign
    qy = py * sign
    cx = ball[w, BX] * sign
    cy = ball[w, BY] * sign
    # chasers, and defenders with the ball in their half (0.1 m margin): push it forward
    ax, ay = attack_target(qx, qy, cx, cy, half_length, 0.0)
    tx = ax
    ty = ay
    if role == 2 and cx > 0.1:  # defenders with the ball in the other half wait at the edge of their own
        tx = -0.1 - fp[F_ROBOT_RADIUS]
        ty = _clip(cy * 0.5, -0.3, 0.3)
    elif role == 1:
        # goalkeepers: on their goal line where the ball is heading; a ball within 0.12 m that
        # the keeper has between itself and the other goal is cleared like a chaser would
        reach = fp[F_HALF_GOAL] - 0.02
        tx = -half_length + fp[F_ROBOT_RADIUS] + 0.02
        ty = _clip(cy + ball[w, BVY] * sign * 0.3, -reach, reach)
        dxb = cx - qx
        dyb = cy - qy
        if dxb * dxb + dyb * dyb < 0.12 * 0.12 and dxb > 0.01:
            tx = ax
            ty = ay
    # back to the world frame, then into the robot's own frame
    dx = tx * sign - px
    dy = ty * sign - py
    return steer(dx * hc + dy * hs, dy * hc - dx * hs, speed, 0.04)


@register_jitable
def wheel_command(fraction, fp):
    """An action fraction in [-1, 1] to a wheel rim speed (m/s), with rSoccer's dead zone."""
    speed = fraction * fp[F_MAX_WHEEL_SPEED]
    return speed if abs(speed) > fp[F_DEAD_ZONE] else 0.0


# -- physics -----------------------------------------------------------------------------------
@register_jitable
def ball_potential(bx, by, fp):
    """rSoccer's ball potential in blue's frame: -1 at blue's goal, 0 at yellow's, -0.5 at the centre.

    phi = ((|b - own goal'| - |b - their goal'|) / L - 1) / 2 with distances stretched by
    sqrt(2) across the pitch, measured to the backs of the goals (rSoccer ``vss_gym.py``).
    Yellow's potential is ``-1 - phi``.
    """
    reach = fp[F_HALF_LENGTH] + fp[F_GOAL_DEPTH]
    dy2 = 2.0 * by * by
    to_attacked = reach - bx
    to_defended = reach + bx
    d_att = math.sqrt(to_attacked * to_attacked + dy2)
    d_def = math.sqrt(to_defended * to_defended + dy2)
    return ((d_def - d_att) * (1.0 / fp[F_LENGTH]) - 1.0) * 0.5


@register_jitable
def note_touches(robots, ball, world, w, contact_distance):
    """Add the robots of world ``w`` that touch its ball to the episode's ``world[w, TOUCHED]``.

    A robot touches the ball where :func:`~soccerzoo.envs.engine.discs.push_ball` finds a
    contact, so this runs just before it, on the same positions, with the same test: a contact
    whichever of the two moved (a ball rolling into a robot that stands still touches it too).
    """
    touched = int(world[w, TOUCHED])
    for i in range(N_ROBOTS):
        bit = 1 << i
        if touched & bit:  # already counted: no distance to measure
            continue
        if _to_ball(robots, w, i, ball[w, BX], ball[w, BY], contact_distance)[2] >= 0.0:
            touched |= bit
    world[w, TOUCHED] = float(touched)


@register_jitable
def touched_ball(world, w, robot):
    """1.0 where ``robot`` of world ``w`` has touched the ball in the episode, else 0.0."""
    return 1.0 if int(world[w, TOUCHED]) & (1 << robot) else 0.0


@register_jitable
def world_physics(robots, ball, world, scratch, fp, ip, w):
    """Advance world ``w`` by one control step with the wheel commands in ``scratch``, noting
    in ``world[w, TOUCHED]`` the robots that touch the ball in any sub-step.

    Returns the goal signal: +1 where the ball is in yellow's goal (blue scored), -1 in
    blue's, else 0.
    """
    n = N_ROBOTS
    dt = fp[F_DT]
    inv_dt = 1.0 / dt
    radius = fp[F_ROBOT_RADIUS]
    half_length = fp[F_HALF_LENGTH]
    half_width = fp[F_HALF_WIDTH]
    corner_leg = fp[F_CORNER_LEG]
    corner_line = fp[F_CORNER_LINE]
    for i in range(n):
        scratch[w, i, _X0] = robots[w, i, RX]
        scratch[w, i, _Y0] = robots[w, i, RY]
        scratch[w, i, _TURNED] = 0.0
    for _ in range(ip[I_SUBSTEPS]):
        # drive: wheels follow their commands with traction-limited acceleration
        for i in range(n):
            scratch[w, i, _XS] = robots[w, i, RX]
            scratch[w, i, _YS] = robots[w, i, RY]
            wl = track(robots[w, i, WL], scratch[w, i, _CMD_L], fp[F_DV])
            wr = track(robots[w, i, WR], scratch[w, i, _CMD_R], fp[F_DV])
            robots[w, i, WL] = wl
            robots[w, i, WR] = wr
            scratch[w, i, _TURNED] += wr - wl
            dx, dy, hc, hs = diff_drive_motion(robots[w, i, HC], robots[w, i, HS], wl, wr, fp[F_AXLE], dt)
            robots[w, i, HC] = hc
            robots[w, i, HS] = hs
            robots[w, i, RX] += dx
            robots[w, i, RY] += dy
            robots[w, i, RVX] = dx * inv_dt  # the sub-step's velocity, for the ball contacts
            robots[w, i, RVY] = dy * inv_dt
        bvx, bvy = roll_ball(ball[w, BVX], ball[w, BVY], fp[F_DAMPING], fp[F_FRICTION], fp[F_STOP_SPEED])
        ball[w, BVX] = bvx
        ball[w, BVY] = bvy
        ball[w, BX] += bvx * dt
        ball[w, BY] += bvy * dt
        # contacts: robots kick the ball, the walls hold it; then robots separate from each
        # other, from the (now placed) ball and from the walls, in a few Jacobi passes
        note_touches(robots, ball, world, w, fp[F_CONTACT])
        push_ball(robots, ball, w, n, fp[F_CONTACT], fp[F_BALL_SHARE], fp[F_RESTITUTION_ROBOT])
        bx, by, bvx, bvy = confine_ball(
            ball[w, BX], ball[w, BY], ball[w, BVX], ball[w, BVY], fp[F_BALL_RADIUS], fp[F_RESTITUTION_WALL],
            half_length, half_width, fp[F_HALF_GOAL], fp[F_GOAL_DEPTH], corner_leg, corner_line,
        )  # fmt: skip
        ball[w, BX] = bx
        ball[w, BY] = by
        ball[w, BVX] = bvx
        ball[w, BVY] = bvy
        for _ in range(ip[I_CONTACT_ITERATIONS]):
            _confine_robots(robots, w, radius, half_length, half_width, corner_leg, corner_line)
            separated = separate_discs(robots, scratch, w, n, radius)
            unpinned = unpin_from_ball(robots, ball, w, n, fp[F_CONTACT])
            if not separated and not unpinned:  # later passes would change nothing
                break
        _confine_robots(robots, w, radius, half_length, half_width, corner_leg, corner_line)  # walls last
        # a blocked robot's wheels slow down with it (they roll on the floor): the motor must
        # accelerate them again, so a robot pushing an immovable one stalls instead of forcing its way in
        for i in range(n):
            moved = (robots[w, i, RX] - scratch[w, i, _XS]) * robots[w, i, HC] + (
                robots[w, i, RY] - scratch[w, i, _YS]
            ) * robots[w, i, HS]
            wl, wr = stall_wheels(robots[w, i, WL], robots[w, i, WR], moved, dt)
            robots[w, i, WL] = wl
            robots[w, i, WR] = wr
    inv_step = 1.0 / fp[F_CONTROL_DT]
    spin_scale = dt * 0.5 / fp[F_AXLE] * inv_step
    for i in range(n):
        hc = robots[w, i, HC]
        hs = robots[w, i, HS]
        norm = 1.0 / math.sqrt(hc * hc + hs * hs)  # keep the heading a unit vector despite rounding
        robots[w, i, HC] = hc * norm
        robots[w, i, HS] = hs * norm
        robots[w, i, RVX] = (robots[w, i, RX] - scratch[w, i, _X0]) * inv_step
        robots[w, i, RVY] = (robots[w, i, RY] - scratch[w, i, _Y0]) * inv_step
        robots[w, i, SPIN] = scratch[w, i, _TURNED] * spin_scale
    # Only a ball inside a goal box can be beyond a goal line (walls hold it elsewhere); like
    # rSoccer, a goal is the ball's centre crossing the line.
    bx = ball[w, BX]
    return math.copysign(1.0, bx) if abs(bx) > half_length else 0.0


@register_jitable
def _confine_robots(robots, w, radius, half_length, half_width, corner_leg, corner_line):
    for i in range(N_ROBOTS):
        x, y = confine_disc(robots[w, i, RX], robots[w, i, RY], radius, half_length, half_width, corner_leg,
                            corner_line)  # fmt: skip
        robots[w, i, RX] = x
        robots[w, i, RY] = y


# -- observations ------------------------------------------------------------------------------
@register_jitable
def _other_robot(robot, k):
    """The ``k``-th other robot seen by ``robot``: its two teammates by index, then the three opponents."""
    if k < 2:
        mate = (robot // 3) * 3 + k
        return mate + 1 if mate >= robot else mate
    return (3 - (robot // 3) * 3) + (k - 2)


@register_jitable
def observe_egocentric(robots, ball, fp, robot, w, out, a, k):
    """The seed's Table I for ``robot`` of world ``w`` into ``out[w, a, k:k + 21]``."""
    sign = team_sign(robot)
    ax = robots[w, robot, RX]
    ay = robots[w, robot, RY]
    hc = robots[w, robot, HC]
    hs = robots[w, robot, HS]
    for t in range(7):  # ball, attacked goal, two teammates, three opponents
        if t == 0:
            relx = ball[w, BX] - ax
            rely = ball[w, BY] - ay
        elif t == 1:
            relx = sign * fp[F_HALF_LENGTH] - ax
            rely = 0.0 - ay
        else:
            other = _other_robot(robot, t - 2)
            relx = robots[w, other, RX] - ax
            rely = robots[w, other, RY] - ay
        fwd = relx * hc + rely * hs
        left = rely * hc - relx * hs
        out[w, a, k + 2 * t] = min(math.sqrt(fwd * fwd + left * left) * fp[F_INV_DIAGONAL], 1.0)
        out[w, a, k + 2 * t + 1] = math.atan2(left, fwd) * _INV_PI
    out[w, a, k + 14] = hs * sign
    out[w, a, k + 15] = hc * sign
    out[w, a, k + 16] = _clip(ball[w, BVX] * sign * fp[F_INV_BALL_SPEED], -1.0, 1.0)
    out[w, a, k + 17] = _clip(ball[w, BVY] * sign * fp[F_INV_BALL_SPEED], -1.0, 1.0)
    out[w, a, k + 18] = _clip(robots[w, robot, RVX] * sign * fp[F_INV_SPEED], -1.0, 1.0)
    out[w, a, k + 19] = _clip(robots[w, robot, RVY] * sign * fp[F_INV_SPEED], -1.0, 1.0)
    out[w, a, k + 20] = _clip(robots[w, robot, SPIN] * fp[F_INV_SPIN], -1.0, 1.0)


@register_jitable
def _scaled_ball(ball, w, pos, vel, out, a, k):
    """The ball as rSoccer scales it into ``out[w, a, k:k + 4]``: x, y, vx, vy."""
    b = RSOCCER_BOUND
    out[w, a, k + 0] = _clip(ball[w, BX] * pos, -b, b)
    out[w, a, k + 1] = _clip(ball[w, BY] * pos, -b, b)
    out[w, a, k + 2] = _clip(ball[w, BVX] * vel, -b, b)
    out[w, a, k + 3] = _clip(ball[w, BVY] * vel, -b, b)


@register_jitable
def _scaled_robot(robots, r, w, pos, vel, ang, sign, heading, out, a, k):
    """Robot ``r`` as rSoccer scales it into ``out[w, a, k:]``: x, y, (sin, cos of the heading,) vx, vy,
    angular velocity. Returns the index after it."""
    b = RSOCCER_BOUND
    out[w, a, k] = _clip(robots[w, r, RX] * pos, -b, b)
    out[w, a, k + 1] = _clip(robots[w, r, RY] * pos, -b, b)
    k += 2
    if heading:
        out[w, a, k] = robots[w, r, HS] * sign
        out[w, a, k + 1] = robots[w, r, HC] * sign
        k += 2
    out[w, a, k] = _clip(robots[w, r, RVX] * vel, -b, b)
    out[w, a, k + 1] = _clip(robots[w, r, RVY] * vel, -b, b)
    out[w, a, k + 2] = _clip(robots[w, r, SPIN] * ang, -b, b)
    return k + 3


@register_jitable
def observe_rsoccer(robots, ball, fp, robot, w, out, a, k):
    """rSoccer VSS-v0's 40 floats for ``robot`` of world ``w`` into ``out[w, a, k:k + 40]``, in its team's
    frame:
    the ball, the robot and its teammates by index (with headings), the opponents by index."""
    sign = team_sign(robot)
    pos = fp[F_RS_POSITION] * sign
    vel = fp[F_RS_VELOCITY] * sign
    ang = fp[F_RS_SPIN]
    _scaled_ball(ball, w, pos, vel, out, a, k)
    k = _scaled_robot(robots, robot, w, pos, vel, ang, sign, True, out, a, k + 4)
    for m in range(5):
        k = _scaled_robot(robots, _other_robot(robot, m), w, pos, vel, ang, sign, m < 2, out, a, k)


@register_jitable
def observe_world(robots, ball, fp, ip, w, out, column):
    """Every agent's observation of world ``w`` into ``out[w, agent, column:column + D]``.

    The kernels write through indices, never through views (a view of an array is a new
    reference to it, counted atomically: threads writing views of one array would contend)."""
    for a in range(ip[I_NUM_AGENTS]):
        if ip[I_RSOCCER_OBS]:
            observe_rsoccer(robots, ball, fp, ip[I_AGENTS + a], w, out, a, column)
        else:
            observe_egocentric(robots, ball, fp, ip[I_AGENTS + a], w, out, a, column)


@register_jitable
def global_state_of(robots, ball, steps, fp, ip, w, out):
    """World ``w`` in absolute coordinates for centralised critics into ``out[w, 0]`` (47
    floats): the ball and every robot as rSoccer scales them, then the fraction of
    ``max_cycles`` elapsed."""
    pos = fp[F_RS_POSITION]
    vel = fp[F_RS_VELOCITY]
    _scaled_ball(ball, w, pos, vel, out, 0, 0)
    k = 4
    for r in range(N_ROBOTS):
        k = _scaled_robot(robots, r, w, pos, vel, fp[F_RS_SPIN], 1.0, True, out, 0, k)
    out[w, 0, k] = _clip(steps[w] * (1.0 / ip[I_MAX_CYCLES]), -RSOCCER_BOUND, RSOCCER_BOUND)


# -- episodes ----------------------------------------------------------------------------------
@register_jitable
def start_layout(robots, ball, scratch, rng, fp, ip, difficulty, w):
    """Start positions of world ``w``'s robots and ball (see :mod:`soccerzoo.envs.vsss.world`).

    The ball and the learning robots (``ip[I_CONTROLLED + i]`` 1) start uniformly in the start
    region, facing anywhere. Every other robot starts at ``fixed + difficulty * (uniform -
    fixed)``. Bodies are redrawn (up to 16 times) until no two are closer than the start gap;
    a redrawn robot keeps its fixed share.
    """
    hx = fp[F_START_X]
    hy = fp[F_START_Y]
    gap2 = fp[F_START_GAP] * fp[F_START_GAP]
    for i in range(N_ROBOTS):
        free = 1.0 if ip[I_CONTROLLED + i] else difficulty
        scratch[w, i, _X0] = free  # the weight of the random draw
        fx = fp[F_FIXED + 3 * i]
        fy = fp[F_FIXED + 3 * i + 1]
        robots[w, i, RX] = fx + free * ((uniform(rng, w) * 2.0 - 1.0) * hx - fx)
        robots[w, i, RY] = fy + free * ((uniform(rng, w) * 2.0 - 1.0) * hy - fy)
    ball[w, BX] = (uniform(rng, w) * 2.0 - 1.0) * hx
    ball[w, BY] = (uniform(rng, w) * 2.0 - 1.0) * hy
    for i in range(N_ROBOTS):
        heading = fp[F_FIXED + 3 * i + 2] + scratch[w, i, _X0] * (uniform(rng, w) * 2.0 - 1.0) * math.pi
        robots[w, i, HC] = math.cos(heading)
        robots[w, i, HS] = math.sin(heading)
    for _ in range(START_ATTEMPTS):
        # which bodies are too close to another (scratch[..., _Y0]; the ball's flag on its own)
        any_close = False
        ball_close = False
        for i in range(N_BODIES):
            close = False
            xi = ball[w, BX] if i == N_ROBOTS else robots[w, i, RX]
            yi = ball[w, BY] if i == N_ROBOTS else robots[w, i, RY]
            for j in range(N_BODIES):
                if j == i:
                    continue
                xj = ball[w, BX] if j == N_ROBOTS else robots[w, j, RX]
                yj = ball[w, BY] if j == N_ROBOTS else robots[w, j, RY]
                if (xi - xj) * (xi - xj) + (yi - yj) * (yi - yj) < gap2:
                    close = True
                    break
            if i == N_ROBOTS:
                ball_close = close
            else:
                scratch[w, i, _Y0] = 1.0 if close else 0.0
            any_close = any_close or close
        if not any_close:
            break
        for i in range(N_ROBOTS):
            if scratch[w, i, _Y0] > 0.0:
                free = scratch[w, i, _X0]
                robots[w, i, RX] = fp[F_FIXED + 3 * i] * (1.0 - free) + free * (uniform(rng, w) * 2.0 - 1.0) * hx
                robots[w, i, RY] = fp[F_FIXED + 3 * i + 1] * (1.0 - free) + free * (uniform(rng, w) * 2.0 - 1.0) * hy
        if ball_close:
            ball[w, BX] = (uniform(rng, w) * 2.0 - 1.0) * hx
            ball[w, BY] = (uniform(rng, w) * 2.0 - 1.0) * hy


@register_jitable
def reset_world(robots, ball, world, steps, returns, rng, scratch, fp, ip, w):
    """Start a new episode in world ``w`` at its next difficulty: everything at rest, no robot
    has touched the ball."""
    difficulty = world[w, NEXT_DIFFICULTY]
    start_layout(robots, ball, scratch, rng, fp, ip, difficulty, w)
    for i in range(N_ROBOTS):
        robots[w, i, RVX] = 0.0
        robots[w, i, RVY] = 0.0
        robots[w, i, SPIN] = 0.0
        robots[w, i, WL] = 0.0
        robots[w, i, WR] = 0.0
    ball[w, BVX] = 0.0
    ball[w, BVY] = 0.0
    world[w, DIFFICULTY] = difficulty
    world[w, TOUCHED] = 0.0
    world[w, POTENTIAL] = ball_potential(ball[w, BX], ball[w, BY], fp)
    steps[w] = 0
    for a in range(returns.shape[1]):
        returns[w, a] = 0.0


@register_jitable
def step_world(robots, ball, world, steps, returns, rng, scratch, fp, ip, actions, out, flags, lengths, w):
    """One environment step of world ``w`` (see the module docs); ``actions[w]`` is ``(A, 2)``
    wheel fractions, already checked and clipped to [-1, 1]. Writes ``out[w]`` (observations
    and the ``O_*`` columns), ``flags[w]`` (terminated, truncated) and ``lengths[w]``."""
    num_agents = ip[I_NUM_AGENTS]
    # wheel commands: built-in robots decide on the state before the step, agents act
    for i in range(N_ROBOTS):
        if ip[I_CONTROLLED + i] == 0:
            frac_l, frac_r = builtin_wheels(robots, ball, world, fp, i, w)
            scratch[w, i, _CMD_L] = wheel_command(frac_l, fp)
            scratch[w, i, _CMD_R] = wheel_command(frac_r, fp)
    for a in range(num_agents):
        scratch[w, ip[I_AGENTS + a], _CMD_L] = wheel_command(actions[w, a, 0], fp)
        scratch[w, ip[I_AGENTS + a], _CMD_R] = wheel_command(actions[w, a, 1], fp)

    potential_before = world[w, POTENTIAL]
    scored = world_physics(robots, ball, world, scratch, fp, ip, w)
    potential = ball_potential(ball[w, BX], ball[w, BY], fp)
    world[w, POTENTIAL] = potential
    steps[w] += 1

    # the seed's Eqs. 1-4 (see soccerzoo.envs.vsss.rewards)
    gradient = _clip((potential - potential_before) * (3.0 / fp[F_CONTROL_DT]), -5.0, 5.0)
    energy_scale = -1.0 / fp[F_WHEEL_RADIUS]
    ended = scored != 0.0
    cut = steps[w] >= ip[I_MAX_CYCLES] and not ended
    c = ip[I_REWARD_COLUMN]
    for a in range(num_agents):
        i = ip[I_AGENTS + a]
        sign = team_sign(i)
        dx = ball[w, BX] - robots[w, i, RX]
        dy = ball[w, BY] - robots[w, i, RY]
        towards = (dx * robots[w, i, RVX] + dy * robots[w, i, RVY]) / max(math.sqrt(dx * dx + dy * dy), 1e-9)
        t_ball = gradient * sign * fp[F_W_BALL_POTENTIAL]
        t_move = _clip(towards * (1.0 / 0.4), -5.0, 5.0) * fp[F_W_MOVE]
        t_energy = (abs(scratch[w, i, _CMD_L]) + abs(scratch[w, i, _CMD_R])) * energy_scale * fp[F_W_ENERGY]
        t_goal = scored * sign * fp[F_W_GOAL]
        out[w, a, c + O_TERMS + TERM_BALL_POTENTIAL] = t_ball
        out[w, a, c + O_TERMS + TERM_MOVE] = t_move
        out[w, a, c + O_TERMS + TERM_ENERGY] = t_energy
        out[w, a, c + O_TERMS + TERM_GOAL] = t_goal
        r = np.float32(t_ball + t_move + t_energy + t_goal)
        out[w, a, c + O_REWARD] = r
        total = returns[w, a] + r  # float32, as a training loop's running sum
        returns[w, a] = total
        out[w, a, c + O_RETURN] = total
        out[w, a, c + O_GOAL] = scored
        out[w, a, c + O_TOUCHED] = touched_ball(world, w, i)
    flags[w, TERMINATED] = ended
    flags[w, TRUNCATED] = cut
    lengths[w] = steps[w]

    observe_world(robots, ball, fp, ip, w, out, 0)
    if ip[I_AUTORESET]:
        size = ip[I_OBS_SIZE]
        for a in range(num_agents):
            for d in range(size):
                out[w, a, size + d] = out[w, a, d]
        if ended or cut:  # the next episode starts in the same step
            reset_world(robots, ball, world, steps, returns, rng, scratch, fp, ip, w)
            observe_world(robots, ball, fp, ip, w, out, 0)


# -- compiled loops over worlds ------------------------------------------------------------------
# The per-world functions are compiled once, into loops over a range of worlds (``*_range``); the
# threaded loops (``*_parallel``) share a batch's worlds out in chunks to those, so that the large
# per-world code is not compiled a second time under ``prange``. The loops allocate nothing, so
# they run without Numba's reference counting (_nrt=False): its atomic counts on the arrays passed
# between the per-world functions cost 10-15% of a step, more with threads sharing them.
@njit(cache=True, _nrt=False)
def step_range(robots, ball, world, steps, returns, rng, scratch, fp, ip, actions, out, flags, lengths, first, last):
    for w in range(first, last):
        step_world(robots, ball, world, steps, returns, rng, scratch, fp, ip, actions, out, flags, lengths, w)


@njit(cache=True, parallel=True, _nrt=False)
def step_parallel(robots, ball, world, steps, returns, rng, scratch, fp, ip, actions, out, flags, lengths, chunks):
    n = robots.shape[0]
    for c in prange(chunks):
        step_range(robots, ball, world, steps, returns, rng, scratch, fp, ip, actions, out, flags, lengths,
                   c * n // chunks, (c + 1) * n // chunks)  # fmt: skip


@njit(cache=True, _nrt=False)
def reset_range(robots, ball, world, steps, returns, rng, scratch, fp, ip, worlds, obs, first, last):
    for k in range(first, last):
        reset_world(robots, ball, world, steps, returns, rng, scratch, fp, ip, worlds[k])
        observe_world(robots, ball, fp, ip, worlds[k], obs, 0)


@njit(cache=True, parallel=True, _nrt=False)
def reset_parallel(robots, ball, world, steps, returns, rng, scratch, fp, ip, worlds, obs, chunks):
    n = worlds.shape[0]
    for c in prange(chunks):
        reset_range(robots, ball, world, steps, returns, rng, scratch, fp, ip, worlds, obs,
                    c * n // chunks, (c + 1) * n // chunks)  # fmt: skip


@njit(cache=True, _nrt=False)
def observe_all(robots, ball, fp, ip, obs):
    for w in range(robots.shape[0]):
        observe_world(robots, ball, fp, ip, w, obs, 0)


@njit(cache=True, _nrt=False)
def global_state_all(robots, ball, steps, fp, ip, out):
    for w in range(robots.shape[0]):
        global_state_of(robots, ball, steps, fp, ip, w, out)
