"""The humanoid's rule book: walking, turning, dribbling, kicks, kick errors, falls and get-ups.

Both environments that model the league's NAO-class robots call these functions and nothing
else for these rules: the full match from its compiled kernels (:mod:`soccerzoo.envs.full_match.physics`
and the action mask of :mod:`soccerzoo.envs.full_match.agents`), the corner kick as plain Python
(:mod:`soccerzoo.envs.corner_kick.simulation`, its scripted opponents), which keeps pybullet
for the ball's flight, bounces and contacts only. Each function is a
:func:`numba.extending.register_jitable` function of plain floats (no dataclasses, no
allocation, no exceptions), so that it compiles into a kernel (CPU or CUDA) and runs as plain
Python alike; the parameters are :class:`~.skills.PlayerSpec`'s, :class:`~.skills.KickSpec`'s
and a team level's fields, passed one by one.

Each rule as decided, with its source ("001" is the corner-kick seed, Pereira's *FCPortugal
Multi-Robot Action Learning*; "000" the full-match seed, Simoes and Nogueira; "A.n" a section of
the SoccerZoo reference facts, the league's figures):

* **Walking and turning** (:func:`advance_player`, :func:`walk_to_command`): an omnidirectional
  gait whose command is scaled into the ellipse of the forward (``run_speed``), backward and
  sideways speeds, the world velocity moving toward it by at most ``acceleration * dt``, the
  heading by at most ``turn_rate * dt``. NAO: walk 0.7 m/s, run 1.2 m/s, sideways and back
  0.4 m/s, 1.5 m/s^2, 2 rad/s (A.8: UT Austin Villa's walk 0.71 m/s, magma's 0.84 m/s, FC
  Portugal's learned run 1.55 m/s; 001 §2.1.4, FC Portugal's omnidirectional walk). Walking
  to a point faces it beyond 0.5 m and side-steps closer in, and slows so as to stop on it.
* **Dribbling** (:func:`dribble_walk_speed`, :func:`dribble_carries`, :func:`dribble_velocity`):
  a dribbler walks at most ``dribble_speed`` times its walk speed and carries a ball within
  :data:`DRIBBLE_REACH` (0.4 m) of its centre and at most :data:`DRIBBLE_LOW` (5 cm) above
  rolling height toward its foot, :data:`FOOT_OFFSET` (0.22 m) ahead of its centre. The sources
  name the skill (B.1: the set-play action ``(dribble :region R)``; B.2: BahiaRT's "Dribble"
  behaviour; 001 §2.1: a low-level skill) but give no figures: these are the full match's. The corner
  kick has no dribble (its tap-in walks through the ball, a pybullet contact), so only the full
  match calls them.
* **A kick may start** (:func:`kick_may_start`) when the player stands and sets up no other
  kick (the callers' state, with each game's own permissions: the referee's in the full match,
  the taker's single touch in the corner kick) and the ball

  - lies within the kick's ``reach`` of the body's centre, on the ground plane (0.35 m for
    every kick; magma's FatProxy kickable margin is 0.44 m, A.9, which the setup's slack
    below reaches);
  - lies in front of the player: its bearing within :data:`KICK_CONE` (90 degrees) of the
    heading, so front and side kicks (A.9: magma's KickWalkSide among its kicks; FatProxy kicks
    any bearing, at a quarter less power from behind) but no kick behind the body, which the
    league's kick lists do not have (was 60 degrees in the corner kick, the front half-plane
    in the full match);
  - is low: its centre at most :data:`KICK_CLEARANCE` (0.15 m) above rolling height (0.19 m
    up, a third of the NAO's 57 cm, 001 §2.3.2: about its knee), so that the bounce of a lofted
    pass can be played. No source gives a height (FatProxy kicks balls in the air within its
    0.44 m margin, A.9); 0.15 m is the full match's value (the corner kick's was one ball radius,
    4.2 cm);
  - is slower than :data:`MAX_KICKABLE_SPEED` (2 m/s, speed in 3-D): the seed's kicks are
    taken on a ball at rest (001 §3.1.3: the crosser kicks "if the ball is in position with its
    velocity equal to zero", the kicker "once it stops"), the kick in motion being new work
    (001 §2.1.5.4). The figure is the corner kick's: a kick may start on a slowing ball, whose
    fate the strike rule decides (the full match had no limit).
* **The setup** (the callers): the player stands still, its velocity zeroed, for the kick's
  ``setup_time`` times the level's setup multiplier: "the usual kick requires some time of
  preparation where the robot will be static" (001 §2.1.5.4); A.8-A.9: kick motions of 0.3 s
  and more (the full match let the player coast to a stop during the setup). A kick started
  in a cycle meets the ball in the first cycle that begins ``setup_time`` or more later, at
  least one cycle on (:func:`timer_over`: timers within :data:`TIMER_DONE` of zero are over,
  whatever the rounding of the 20 ms steps; the full match fired one cycle earlier, the corner
  kick a cycle late where the rounding of its clock fell short).
* **The strike** (:func:`kick_meets_ball`): when the setup ends the kick meets the ball if it
  still lies within ``reach`` plus :data:`STRIKE_SLACK` (0.1 m: 0.45 m for the 0.35 m reach,
  the league's 0.44 m kickable margin, A.9), in front (:data:`KICK_CONE`) and low
  (:data:`KICK_CLEARANCE`), whatever its speed; else the kick misses (was reach + 0.1 m, cone +
  0.3 rad and one radius high in the corner kick; 1.5 reaches, low, any bearing in the full
  match). Where two kicks meet the ball in one cycle the full match takes the nearer kicker.
* **Kick errors** (:func:`launch_velocity`): the ball leaves toward the aimed direction plus
  ``N(0, direction_sigma)``, to roll the planned distance (plus the kick's overshoot, capped at
  its range) times ``1 + N(0, distance_sigma)``, at the kick's elevation plus
  ``N(0, elevation_sigma)`` kept within 0-60 degrees; the launch speed inverts the ball's
  rolling law (A.10). The sigmas are the kick's times the level's kick-error multiplier (1 in
  the corner kick). Ranges and times: the short kick 14 m after 0.4 s (001 §3.1.3: crosses of
  "max of 14 meters"), the controlled kick's long preparation (001 §3.1.3), A.9.
* **Falls** (:func:`run_fall_probability`, :func:`fall_probability`): a standing player falls
  within a cycle with the chance of running (none up to ``walk_speed``, growing with the square
  of the excess to ``run_fall_rate`` per second at ``run_speed``), plus its kick's
  ``fall_probability`` (times the level's fall multiplier) in the cycle its kick meets the
  ball (001 §3.1.5.2: the crosser "has fallen, this happens due to a lost of balance when
  kicking the ball"), plus a contact chance where a game models contacts (the full match's hard
  player contacts; the corner kick's kinematic players do not push each other). One uniform
  draw decides. A fall ends a kick setup.
* **Get-ups** (:func:`get_up_fails`, :func:`lie_down`): a fallen player lies still for
  ``get_up_time`` (1.5 s, and at least one cycle, counted as the setup is, by
  :func:`timer_over`; A.8: FC Portugal's get-ups take 0.6-1.0 s plus at least four stable
  cycles, about 1-2 s in all), then tries to get up; the attempt fails with chance
  ``get_up_failure`` (one uniform draw) and the player lies another ``get_up_time``. The full
  match's levels set the chance (weak 0.3, medium 0.15, strong 0, calibrated on 000's Table 1);
  the corner kick's default is 0: its robots are FC Portugal's, whose get-up "achieved good
  results" (001 §2.1.4), and A.8's 1-2 s already count the cycles it takes to stand stably.
"""

from __future__ import annotations

import math

from numba import njit
from numba.extending import register_jitable

from .ball import launch_speed

__all__ = [
    "KICK_CONE",
    "KICK_CLEARANCE",
    "MAX_KICKABLE_SPEED",
    "STRIKE_SLACK",
    "TIMER_DONE",
    "FOOT_OFFSET",
    "DRIBBLE_REACH",
    "DRIBBLE_LOW",
    "FACE_DISTANCE",
    "wrap_angle",
    "walk_to_command",
    "advance_player",
    "dribble_walk_speed",
    "dribble_carries",
    "dribble_velocity",
    "kick_may_start",
    "kick_meets_ball",
    "launch_velocity",
    "timer_over",
    "run_fall_probability",
    "fall_probability",
    "get_up_fails",
    "lie_down",
    "walk_to_command_compiled",
    "advance_player_compiled",
    "load_compiled",
]

KICK_CONE = math.pi / 2  # rad: a kick meets a ball whose bearing is within this of the heading
KICK_CLEARANCE = 0.15  # m: ... and whose centre is at most this above rolling height
MAX_KICKABLE_SPEED = 2.0  # m/s: a kick may start on a ball slower than this
STRIKE_SLACK = 0.1  # m: the ball may lie this much beyond the reach when the setup ends
TIMER_DONE = 1e-4  # s: a kick setup or a get-up time counted down to this is over
FOOT_OFFSET = 0.22  # m from the body's centre to the ball's centre at the foot (kicks placed, dribbles carried)
DRIBBLE_REACH = 0.4  # m: a dribbler carries a ball at most this far from its centre
DRIBBLE_LOW = 0.05  # m: ... and at most this above rolling height
DRIBBLE_GAIN = 5.0  # 1/s: the carried ball's velocity toward the foot per metre off it
DRIBBLE_PUSH = 1.5  # m/s: at most this fast toward the foot, on top of the dribbler's velocity
FACE_DISTANCE = 0.5  # m: farther from its target a walking player faces where it goes
_MAX_ELEVATION = math.radians(60.0)  # launch angles are kept in [0, 60] degrees
_COS_CONE = math.cos(KICK_CONE)  # 6e-17: the front half-plane, to rounding


@register_jitable
def _clip(x, lo, hi):
    return min(max(x, lo), hi)


@register_jitable
def wrap_angle(a):
    """Angle ``a`` wrapped into (-pi, pi] (a modulo: three times cheaper than atan2(sin, cos))."""
    return math.pi - (math.pi - a) % (2.0 * math.pi)


# -- walking and turning -------------------------------------------------------------------------
@register_jitable
def walk_to_command(x, y, h, tx, ty, th, speed, acceleration, turn_rate, face_distance):
    """Body-frame command ``(forward, side, turn)`` that walks a player at ``(x, y)`` facing ``h``
    to ``(tx, ty)`` and turns it to ``th``, at up to ``speed``: beyond ``face_distance``
    (:data:`FACE_DISTANCE` as a rule) it faces where it goes, so that it walks forward; closer in
    it side-steps while turning to ``th``; it slows down so as to stop on the target with its
    ``acceleration``."""
    dx = tx - x
    dy = ty - y
    dist = math.sqrt(dx * dx + dy * dy)
    goal_heading = math.atan2(dy, dx) if dist - face_distance > 0.0 else th
    turn = min(max(4.0 * wrap_angle(goal_heading - h), -turn_rate), turn_rate)  # clipped (inline: no call in Python)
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
    """One step of the walk: ``(x, y, h, vx, vy)`` after ``dt`` seconds of the body-frame command
    ``forward``, ``side`` (m/s) and ``turn`` (rad/s), scaled into the gait's speed ellipse
    (``run_speed`` forward, ``back_speed`` backward, ``side_speed`` sideways), the world velocity
    moving toward it by at most ``acceleration * dt`` and the heading turning at most
    ``turn_rate``."""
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
    h = wrap_angle(h + min(max(turn, -turn_rate), turn_rate) * dt)
    return x + vx * dt, y + vy * dt, h, vx, vy


# -- dribbling -----------------------------------------------------------------------------------
@register_jitable
def dribble_walk_speed(speed, dribble, dribble_speed, walk_speed):
    """The speed a player asked to walk at ``speed`` walks at while it dribbles (``dribble`` 1;
    0 not): at most ``dribble_speed`` times its ``walk_speed``."""
    return speed - dribble * max(speed - dribble_speed * walk_speed, 0.0)


@register_jitable
def dribble_carries(distance, ball_z, radius):
    """Whether a dribbler carries a ball ``distance`` m from its centre whose centre is at height
    ``ball_z`` (ball ``radius``): within :data:`DRIBBLE_REACH` and :data:`DRIBBLE_LOW` above
    rolling height."""
    return distance < DRIBBLE_REACH and ball_z < radius + DRIBBLE_LOW


@register_jitable
def dribble_velocity(x, y, h, vx, vy, bx, by):
    """The velocity ``(bvx, bvy)`` a dribbler at ``(x, y)`` facing ``h`` moving at ``(vx, vy)``
    gives a ball at ``(bx, by)``: its own velocity plus a pull toward its foot
    (:data:`FOOT_OFFSET` ahead of its centre), :data:`DRIBBLE_GAIN` per metre off it and at
    most :data:`DRIBBLE_PUSH` along each axis."""
    fx = x + math.cos(h) * FOOT_OFFSET
    fy = y + math.sin(h) * FOOT_OFFSET
    return (vx + _clip((fx - bx) * DRIBBLE_GAIN, -DRIBBLE_PUSH, DRIBBLE_PUSH),
            vy + _clip((fy - by) * DRIBBLE_GAIN, -DRIBBLE_PUSH, DRIBBLE_PUSH))  # fmt: skip


# -- kicks ---------------------------------------------------------------------------------------
@register_jitable
def _in_front(dx, dy, h):
    """Whether a ball ``(dx, dy)`` from the body's centre lies within :data:`KICK_CONE` of the heading ``h``."""
    return dx * math.cos(h) + dy * math.sin(h) > _COS_CONE * math.sqrt(dx * dx + dy * dy)


@register_jitable
def kick_may_start(dx, dy, ball_z, bvx, bvy, bvz, h, reach, radius):
    """Whether a standing player facing ``h`` that sets up no other kick may start a kick of
    ``reach`` on a ball ``(dx, dy)`` from its centre (ball minus player, m), whose centre is at
    height ``ball_z`` (ball ``radius``) and which moves at ``(bvx, bvy, bvz)``: within ``reach``
    on the ground plane, in front (:data:`KICK_CONE`), low (:data:`KICK_CLEARANCE`) and slower
    than :data:`MAX_KICKABLE_SPEED`."""
    return (
        dx * dx + dy * dy <= reach * reach
        and ball_z < radius + KICK_CLEARANCE
        and bvx * bvx + bvy * bvy + bvz * bvz < MAX_KICKABLE_SPEED * MAX_KICKABLE_SPEED
        and _in_front(dx, dy, h)
    )


@register_jitable
def kick_meets_ball(dx, dy, ball_z, h, reach, radius):
    """Whether a kick of ``reach`` whose setup ends now meets a ball ``(dx, dy)`` from the
    kicker's centre, at height ``ball_z`` (ball ``radius``), the kicker facing ``h``: within
    ``reach`` plus :data:`STRIKE_SLACK`, in front (:data:`KICK_CONE`) and low
    (:data:`KICK_CLEARANCE`), whatever its speed."""
    limit = reach + STRIKE_SLACK
    return dx * dx + dy * dy <= limit * limit and ball_z < radius + KICK_CLEARANCE and _in_front(dx, dy, h)


@register_jitable
def launch_velocity(direction, distance, n_dir, n_dist, n_elev, overshoot, max_distance, direction_sigma,
                    distance_sigma, elevation, elevation_sigma, roll_linear, roll_quadratic):  # fmt: skip
    """Ball velocity of a kick toward ``direction`` (rad) meant to roll ``distance`` m:
    ``n_dir``, ``n_dist``, ``n_elev`` are the three standard-normal draws of its errors (zeros:
    the planned kick), the other parameters the kick's :class:`~.skills.KickSpec` fields (sigmas
    already scaled by the kicker's error) and the ball's rolling law. Returns ``(vx, vy, vz,
    executed_distance, elevation)``."""
    planned = min(max(distance, 0.0) + overshoot, max_distance)
    executed_dir = direction + direction_sigma * n_dir
    executed = min(max(planned * (1.0 + distance_sigma * n_dist), 0.0), max_distance)
    elev = _clip(elevation + elevation_sigma * n_elev, 0.0, _MAX_ELEVATION)
    speed = launch_speed(executed, roll_linear, roll_quadratic)
    ground = speed * math.cos(elev)
    return ground * math.cos(executed_dir), ground * math.sin(executed_dir), speed * math.sin(elev), executed, elev


@register_jitable
def timer_over(left):
    """Whether a kick setup or a get-up time with ``left`` seconds to go is over: at most
    :data:`TIMER_DONE` (0.1 ms) to go, so that whole cycles count it whatever their rounding."""
    return left <= TIMER_DONE


# -- falls and get-ups ---------------------------------------------------------------------------
@register_jitable
def run_fall_probability(speed, walk_speed, run_speed, run_fall_rate, dt):
    """Chance of falling within ``dt`` seconds while moving at ``speed``: none up to
    ``walk_speed``, growing with the square of the excess to ``run_fall_rate`` per second at
    ``run_speed``."""
    span = max(run_speed - walk_speed, 1e-9)
    excess = min(max((speed - walk_speed) / span, 0.0), 1.0)
    return run_fall_rate * dt * excess * excess


@register_jitable
def fall_probability(speed, walk_speed, run_speed, run_fall_rate, dt, kick_fall, contact_fall):
    """Chance that a standing player falls within a cycle of ``dt`` seconds (one uniform draw
    below it): running at ``speed`` (:func:`run_fall_probability`), plus ``kick_fall`` (its
    kick's ``fall_probability`` times the level's fall multiplier, in the cycle the kick meets
    the ball; else 0), plus ``contact_fall`` (a hard contact's chance; 0 where none)."""
    return run_fall_probability(speed, walk_speed, run_speed, run_fall_rate, dt) + kick_fall + contact_fall


@register_jitable
def get_up_fails(u, failure):
    """Whether an attempt to get up fails: ``u`` (a uniform draw in [0, 1)) below the chance
    ``failure``. A failed attempt leaves the player down for another get-up time."""
    return u < failure


@register_jitable
def lie_down(down, dt, u, failure, get_up_time):
    """Seconds a fallen player with ``down`` seconds to lie (> 0) still lies after a cycle of
    ``dt``: the time runs down; when it is over (:func:`timer_over`) the player tries to get up,
    and a failed attempt (:func:`get_up_fails` with the draw ``u``) lies another
    ``get_up_time``. 0 once up."""
    left = down - dt
    if not timer_over(left):
        return left
    return max(get_up_time, dt) if get_up_fails(u, failure) else 0.0  # a fall lies at least one cycle


# -- the walk compiled, for Python callers -------------------------------------------------------
# The corner kick walks every moving player every cycle from Python (and its controllers ask for a
# walk command as often): these are the same two functions compiled, whose call costs about a
# third of the interpreted one (compiled at the first call, cached on disk; the results are the
# same numbers, tested). Pass them floats: other argument types compile again.
walk_to_command_compiled = njit(cache=True)(walk_to_command)
advance_player_compiled = njit(cache=True)(advance_player)


def load_compiled() -> None:
    """Compile (or load from the cache) the compiled walk now rather than at its first use: the
    first load in a process takes about a second, Numba's own start."""
    walk_to_command_compiled(0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 1.0, 1.0, 1.0, FACE_DISTANCE)
    advance_player_compiled(0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.02)
