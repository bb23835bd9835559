"""One 20 ms cycle of the full match's physics as kernel code, for one world ``w`` at a time.

Players walk, dribble, set up and fire kicks, fall and get up by the humanoid rule book
:mod:`soccerzoo.envs.engine.humanoid` (the rules the corner kick applies too; its docs give each
rule and its source), push each other apart, and the ball rolls, flies,
lands and bounces by the scalar ball model of :mod:`soccerzoo.envs.engine.ball` and off
players, posts and crossbars. A driver calls, per world and cycle, in this order (as
``FullMatchSimulation._cycle`` does): :func:`move_players`, :func:`count_kick`,
:func:`move_ball`, then the referee.

Each world is worked on by itself: where the NumPy code skips a block when it does nothing in
every world of the batch, the kernel decides per world, as the NumPy code does with one
world (the ball's rolling-only step where it lies on the ground; the goal frames where it is
near a goal line). Random numbers come in ``draws[w, :]`` (``0:22`` a uniform per player,
``22:25`` the kick's three standard normals), as the NumPy ``CycleDraws``.
"""

from __future__ import annotations

import math

from numba.extending import register_jitable

from ..engine.ball import ball_step, roll_factor
from ..engine.humanoid import (
    DRIBBLE_LOW,
    FACE_DISTANCE,
    KICK_CLEARANCE,
    TIMER_DONE,
    advance_player,
    dribble_carries,
    dribble_velocity,
    dribble_walk_speed,
    fall_probability,
    kick_may_start,
    kick_meets_ball,
    launch_velocity,
    lie_down,
    timer_over,
    walk_to_command,
)
from .state import (
    B_VX,
    B_VY,
    B_VZ,
    B_WX,
    B_WY,
    B_X,
    B_Y,
    B_Z,
    F_AIR_DRAG,
    F_BALL_RADIUS,
    F_BODY_RADIUS,
    F_BOUNCE_SPEED,
    F_COLLISION_FALL,
    F_DRIBBLE_SPEED,
    F_GOAL_HEIGHT,
    F_GRAVITY,
    F_GROUND_FRICTION,
    F_HALF_GOAL,
    F_HALF_LENGTH,
    F_HALF_WIDTH,
    F_LYING_RADIUS,
    F_PLAYER_HEIGHT,
    F_POST_RADIUS,
    F_REACH,
    F_REST_SPEED,
    F_RESTITUTION,
    F_ROLL_LINEAR,
    F_ROLL_QUADRATIC,
    IT_DIRECT,
    IT_DRIBBLE,
    IT_FORWARD,
    IT_KICK,
    IT_KICK_DIR,
    IT_KICK_DIST,
    IT_SIDE,
    IT_SPEED,
    IT_TH,
    IT_TURN,
    IT_TX,
    IT_TY,
    K_DIRECTION_SIGMA,
    K_DISTANCE_SIGMA,
    K_ELEVATION,
    K_ELEVATION_SIGMA,
    K_FALL,
    K_MAX_DISTANCE,
    K_OVERSHOOT,
    K_SETUP,
    M_PASSES_LEFT,
    M_PASSES_RIGHT,
    M_SHOTS_LEFT,
    M_SHOTS_RIGHT,
    NUM_PLAYERS,
    P_DOWN,
    P_DOWN_TIME,
    P_H,
    P_KICK_DIR,
    P_KICK_DIST,
    P_KICK_KIND,
    P_KICK_LEFT,
    P_VX,
    P_VY,
    P_X,
    P_Y,
    PP_ACCELERATION,
    PP_BACK,
    PP_FALL,
    PP_GET_UP_FAILURE,
    PP_GET_UP_TIME,
    PP_KICK_ERROR,
    PP_KICK_SETUP,
    PP_RUN,
    PP_RUN_FALL_RATE,
    PP_SIDE,
    PP_TURN_RATE,
    PP_WALK,
    clip,
    team_of,
)

__all__ = ["move_players", "move_ball", "count_kick", "DT", "LOW_BALL_CLEARANCE", "PITCH_MARGIN", "KICK_DONE",
           "BALL_SUBSTEPS", "SCRATCH_FIELDS"]  # fmt: skip

DT = 0.02
LOW_BALL_CLEARANCE = KICK_CLEARANCE  # m: a kick meets a ball whose centre is at most this above rolling height
PITCH_MARGIN = 1.0  # m players may stand beyond the touch and goal lines
KICK_DONE = TIMER_DONE  # s: a setup counted down to this is over (the rule book's timers)
BALL_SUBSTEPS = 2  # the ball moves in 10 ms steps, as in the pybullet corner kick
LYING_HEIGHT = 0.15  # m: a lying player's body stops only balls lower than this
GOAL_ZONE = 0.5  # m: the goal frames are tested when the ball ends within this of a goal line (or beyond)
_MARGIN = 1e-6  # m: bounding-box rejections keep this much room for rounding
# scratch[w, p, field]: the contacts' work space (see move_players)
SCRATCH_NEW_X, SCRATCH_NEW_Y, SCRATCH_HARD = 0, 1, 2
SCRATCH_FIELDS = 4


@register_jitable
def _swept_contact(x0, y0, dx, dy, cx, cy, reach):
    """Whether a point moving from ``(x0, y0)`` by ``(dx, dy)`` comes within ``reach`` of
    ``(cx, cy)`` during the move, and the fraction of the move in [0, 1] at which it first does
    (0 if it starts within)."""
    fx = x0 - cx
    fy = y0 - cy
    a = max(dx * dx + dy * dy, 1e-12)
    b = fx * dx + fy * dy
    c = fx * fx + fy * fy - reach * reach
    t_near = clip(-b / a, 0.0, 1.0)  # the closest approach along the move
    nx = fx + t_near * dx
    ny = fy + t_near * dy
    hit = nx * nx + ny * ny < reach * reach
    t_first = (-b - math.sqrt(max(b * b - a * c, 0.0))) / a
    return hit, clip(t_first, 0.0, 1.0)


@register_jitable
def _may_touch(x0, y0, x1, y1, cx, cy, reach):
    """False where the circle ``(cx, cy, reach)`` lies clear of the box around the move from
    ``(x0, y0)`` to ``(x1, y1)``: :func:`_swept_contact` cannot hit it (a cheap rejection)."""
    r = reach + _MARGIN
    return min(x0, x1) - r < cx < max(x0, x1) + r and min(y0, y1) - r < cy < max(y0, y1) + r


@register_jitable
def _bounce(t, a0, b0, a1, b1, va, vb, ca, cb, reach, restitution):
    """A ball moving from ``(a0, b0)`` to ``(a1, b1)`` in a plane that meets a fixed circle
    (centre ``(ca, cb)``, radius ``reach``) at fraction ``t`` of the move: put at the contact
    point with its velocity reflected off the circle, if it moves into it. Returns the new
    ``(a, b, va, vb)``."""
    pa = a0 + t * (a1 - a0) - ca
    pb = b0 + t * (b1 - b0) - cb
    d = max(math.sqrt(pa * pa + pb * pb), 1e-9)
    na = pa / d
    nb = pb / d
    vn = va * na + vb * nb
    if not -vn > 0.0:
        return a1, b1, va, vb
    j = (1.0 + restitution) * vn
    return ca + na * max(d, reach), cb + nb * max(d, reach), va - j * na, vb - j * nb


@register_jitable
def _contact_push(players, w, i, j, thr2, body_radius, lying_radius):
    """The push of the pair ``i < j`` (half the overlap over the distance, 0 if none) and
    whether it is a hard contact, from the positions and velocities in ``players``."""
    dx = players[w, i, P_X] - players[w, j, P_X]
    dy = players[w, i, P_Y] - players[w, j, P_Y]
    d2 = dx * dx + dy * dy
    if not d2 < thr2:
        return 0.0, dx, dy, False
    ri = body_radius if players[w, i, P_DOWN] <= 0.0 else lying_radius
    rj = body_radius if players[w, j, P_DOWN] <= 0.0 else lying_radius
    d = math.sqrt(max(d2, 1e-12))
    push = max(ri + rj - d, 0.0) * 0.5 / d
    if not push > 0.0:
        return 0.0, dx, dy, False
    dvx = players[w, i, P_VX] - players[w, j, P_VX]
    dvy = players[w, i, P_VY] - players[w, j, P_VY]
    return push, dx, dy, dvx * dvx + dvy * dvy >= 0.25


@register_jitable
def _player_contacts(players, fp, w, scratch):
    """Overlapping players pushed apart, half each, all pushes from the positions before any
    (as the NumPy ``scatter_add``, summed in its order). Writes the hard contacts (closing at
    0.5 m/s or more) per player into ``scratch[w, p, SCRATCH_HARD]`` (1.0 or 0.0) and returns
    whether any pair was near enough to touch (else ``scratch`` is not written)."""
    br = fp[F_BODY_RADIUS]
    lr = fp[F_LYING_RADIUS]
    reach = 2.0 * max(br, lr)
    thr2 = reach * reach
    near = False
    for i in range(NUM_PLAYERS - 1):
        xi = players[w, i, P_X]
        yi = players[w, i, P_Y]
        for j in range(i + 1, NUM_PLAYERS):
            dx = xi - players[w, j, P_X]
            dy = yi - players[w, j, P_Y]
            if dx * dx + dy * dy < thr2:
                near = True
                break
        if near:
            break
    if not near:
        return False
    for k in range(NUM_PLAYERS):
        nx = players[w, k, P_X]
        ny = players[w, k, P_Y]
        hard = False
        for j in range(k + 1, NUM_PLAYERS):  # k first in the pair
            push, dx, dy, hd = _contact_push(players, w, k, j, thr2, br, lr)
            if push > 0.0:
                nx += push * dx
                ny += push * dy
                hard = hard or hd
        for i in range(k):  # k second
            push, dx, dy, hd = _contact_push(players, w, i, k, thr2, br, lr)
            if push > 0.0:
                nx += -push * dx
                ny += -push * dy
                hard = hard or hd
        scratch[w, k, SCRATCH_NEW_X] = nx
        scratch[w, k, SCRATCH_NEW_Y] = ny
        scratch[w, k, SCRATCH_HARD] = 1.0 if hard else 0.0
    for k in range(NUM_PLAYERS):
        players[w, k, P_X] = scratch[w, k, SCRATCH_NEW_X]
        players[w, k, P_Y] = scratch[w, k, SCRATCH_NEW_Y]
    return True


@register_jitable
def move_players(players, intents, ball, fp, pp, kt, draws, scratch, w, free, may_kick_left, may_kick_right):
    """Kick setups and kicks, walking and falls of every player of world ``w``, then the
    player-player contacts (the NumPy ``move_players``).

    ``free`` is 1.0 where the ball may be played (not pinned at a set play); ``may_kick_left``
    and ``may_kick_right`` are 1.0 where the referee lets a player of that team start a kick.
    ``draws[w, p]`` is player ``p``'s uniform (falls, failed get-ups), ``draws[w, 22:25]`` the
    kick's normals. ``scratch`` is a ``(B, 22, SCRATCH_FIELDS)`` float64 work array (its
    world ``w`` is overwritten: the players' positions after the contacts and their hard
    contacts, held while every push is worked out from the positions before any).

    Writes the players' fields and, for the kicker, ``intents[w, kicker, IT_KICK] = 0`` (the
    kick is done). Returns ``(kicker, kvx, kvy, kvz, fired, kind)``: the player whose kick
    meets the ball this cycle (``-1`` none; then the rest is 0), the ball's new velocity, 1.0
    and the kick's kind code.
    """
    r = fp[F_BALL_RADIUS]
    reach = fp[F_REACH]
    bx = ball[w, B_X]
    by = ball[w, B_Y]
    bz = ball[w, B_Z]
    bvx = ball[w, B_VX]
    bvy = ball[w, B_VY]
    bvz = ball[w, B_VZ]
    hl = fp[F_HALF_LENGTH]
    hw = fp[F_HALF_WIDTH]
    dribble_speed = fp[F_DRIBBLE_SPEED]
    kicker = -1
    kicker_kind = 0.0
    best = 1e6
    for p in range(NUM_PLAYERS):
        x = players[w, p, P_X]
        y = players[w, p, P_Y]
        h = players[w, p, P_H]
        standing = players[w, p, P_DOWN] <= 0.0
        kick_left = players[w, p, P_KICK_LEFT]
        kicking = kick_left > 0.0  # a setup under way since an earlier cycle
        if kicking:
            # the setup runs down; when it is over the kick meets the ball if the rule book says it
            # still can (where several do, the nearest kicker's)
            left = kick_left - DT
            if timer_over(left):
                players[w, p, P_KICK_LEFT] = 0.0
                if free > 0.0 and kick_meets_ball(bx - x, by - y, bz, h, reach, r):
                    dbx = bx - x
                    dby = by - y
                    dist = math.sqrt(dbx * dbx + dby * dby)
                    if dist < best:
                        best = dist
                        kicker = p
                        kicker_kind = players[w, p, P_KICK_KIND]
                players[w, p, P_KICK_KIND] = 0.0
            else:
                players[w, p, P_KICK_LEFT] = left
        else:
            # a new kick starts where asked and allowed, the player free, and the rule book lets it
            # (the ball within reach, in front, low, slow); the player stands still for the setup,
            # which runs down from the next cycle (at least one cycle, as a kick of no setup takes)
            may_kick = may_kick_left if p < 11 else may_kick_right
            kick = intents[w, p, IT_KICK]
            if (kick > 0.0 and standing and may_kick > 0.0
                    and kick_may_start(bx - x, by - y, bz, bvx, bvy, bvz, h, reach, r)):  # fmt: skip
                players[w, p, P_KICK_LEFT] = max(kt[int(kick), K_SETUP] * pp[p, PP_KICK_SETUP], DT)
                players[w, p, P_KICK_KIND] = kick
                players[w, p, P_KICK_DIR] = intents[w, p, IT_KICK_DIR]
                players[w, p, P_KICK_DIST] = intents[w, p, IT_KICK_DIST]
                players[w, p, P_VX] = 0.0
                players[w, p, P_VY] = 0.0
                kicking = True
            else:
                players[w, p, P_KICK_KIND] = 0.0
                if kick_left < 0.0:
                    players[w, p, P_KICK_LEFT] = 0.0

        # walking: to the target, or by a direct command; none while down or setting up a kick
        fwd = 0.0
        side = 0.0
        turn = 0.0
        if standing and not kicking:
            if intents[w, p, IT_DIRECT] > 0.0:
                fwd = intents[w, p, IT_FORWARD]
                side = intents[w, p, IT_SIDE]
                turn = intents[w, p, IT_TURN]
            else:
                # a dribbler walks at most dribble_speed times its walk speed
                speed = dribble_walk_speed(intents[w, p, IT_SPEED], intents[w, p, IT_DRIBBLE], dribble_speed,
                                           pp[p, PP_WALK])  # fmt: skip
                fwd, side, turn = walk_to_command(x, y, h, intents[w, p, IT_TX], intents[w, p, IT_TY],
                                                  intents[w, p, IT_TH], speed, pp[p, PP_ACCELERATION],
                                                  pp[p, PP_TURN_RATE], FACE_DISTANCE)  # fmt: skip
        x, y, h, vx, vy = advance_player(x, y, h, players[w, p, P_VX], players[w, p, P_VY], fwd, side, turn,
                                         pp[p, PP_RUN], pp[p, PP_BACK], pp[p, PP_SIDE], pp[p, PP_ACCELERATION],
                                         pp[p, PP_TURN_RATE], DT)  # fmt: skip
        # players stay within a metre of the pitch (the league's field is bounded just beyond the lines)
        players[w, p, P_X] = clip(x, -hl - PITCH_MARGIN, hl + PITCH_MARGIN)
        players[w, p, P_Y] = clip(y, -hw - PITCH_MARGIN, hw + PITCH_MARGIN)
        players[w, p, P_H] = h
        players[w, p, P_VX] = vx
        players[w, p, P_VY] = vy

    kvx = 0.0
    kvy = 0.0
    kvz = 0.0
    fell_kick = 0.0
    if kicker >= 0:
        kind = int(kicker_kind)
        err = pp[kicker, PP_KICK_ERROR]
        kvx, kvy, kvz, _, _ = launch_velocity(
            players[w, kicker, P_KICK_DIR], players[w, kicker, P_KICK_DIST], draws[w, 22], draws[w, 23], draws[w, 24],
            kt[kind, K_OVERSHOOT], kt[kind, K_MAX_DISTANCE], kt[kind, K_DIRECTION_SIGMA] * err,
            kt[kind, K_DISTANCE_SIGMA] * err, kt[kind, K_ELEVATION], kt[kind, K_ELEVATION_SIGMA] * err,
            fp[F_ROLL_LINEAR], fp[F_ROLL_QUADRATIC],
        )  # fmt: skip
        fell_kick = kt[kind, K_FALL] * pp[kicker, PP_FALL]  # the kick motion may make the kicker fall
        intents[w, kicker, IT_KICK] = 0.0  # the kick is done: no new setup on the leaving ball

    contacts = _player_contacts(players, fp, w, scratch)

    # the rule book's falls: running too fast, the kick motion, hard contacts (one uniform draw per
    # player); and get-ups: the time runs down, a failed attempt (same draw) lies another get-up time
    collision_fall = fp[F_COLLISION_FALL]
    for p in range(NUM_PLAYERS):
        u = draws[w, p]
        down = players[w, p, P_DOWN]
        if down <= 0.0:  # standing
            vx = players[w, p, P_VX]
            vy = players[w, p, P_VY]
            kick_fall = fell_kick if p == kicker else 0.0
            contact_fall = collision_fall * pp[p, PP_FALL] if contacts and scratch[w, p, SCRATCH_HARD] > 0.0 else 0.0
            p_fall = fall_probability(math.sqrt(vx * vx + vy * vy), pp[p, PP_WALK], pp[p, PP_RUN],
                                      pp[p, PP_RUN_FALL_RATE], DT, kick_fall, contact_fall)  # fmt: skip
            down = max(pp[p, PP_GET_UP_TIME], DT) if u < p_fall else 0.0  # a fall lies at least one cycle
        else:
            down = lie_down(down, DT, u, pp[p, PP_GET_UP_FAILURE], pp[p, PP_GET_UP_TIME])
        players[w, p, P_DOWN] = down
        if down > 0.0:
            players[w, p, P_DOWN_TIME] = players[w, p, P_DOWN_TIME] + DT
            players[w, p, P_VX] = 0.0
            players[w, p, P_VY] = 0.0
            players[w, p, P_KICK_LEFT] = 0.0  # a fall ends a kick setup
            players[w, p, P_KICK_KIND] = 0.0
        else:
            players[w, p, P_DOWN_TIME] = 0.0

    if kicker < 0:
        return kicker, 0.0, 0.0, 0.0, 0.0, 0.0
    return kicker, kvx, kvy, kvz, 1.0, kicker_kind


@register_jitable
def count_kick(ball, match, fp, w, kicker, kvx, kvy, fired, kind):
    """Counts a fired kick in world ``w`` as a shot (kind shot, or aimed between the posts from
    within 12 m of the goal line the kicker attacks) or a pass (``match[w, M_SHOTS_*]``,
    ``M_PASSES_*``). Call it between :func:`move_players` and :func:`move_ball` (it reads the
    ball where the kick meets it)."""
    if not fired > 0.0:
        return
    team = team_of(kicker) * fired
    vx = kvx * team
    reach = max(fp[F_HALF_LENGTH] - ball[w, B_X] * team, 0.0)
    t_line = reach / max(vx, 1e-6)
    y_line = ball[w, B_Y] + kvy * t_line
    aimed = vx > 1e-6 and abs(y_line) < fp[F_HALF_GOAL] and reach < 12.0
    shot = kind == 3.0 or aimed
    if team > 0.0:
        if shot:
            match[w, M_SHOTS_LEFT] += fired
        else:
            match[w, M_PASSES_LEFT] += fired
    elif team < 0.0:
        if shot:
            match[w, M_SHOTS_RIGHT] += fired
        else:
            match[w, M_PASSES_RIGHT] += fired


@register_jitable
def _fly_and_roll(ball, fp, w):
    """The ball's own motion over a cycle in :data:`BALL_SUBSTEPS` steps: on the ground the
    rolling law (rolling without slip), in the air :func:`~soccerzoo.envs.engine.ball.ball_step`."""
    dt = DT / BALL_SUBSTEPS
    r = fp[F_BALL_RADIUS]
    for _ in range(BALL_SUBSTEPS):
        z = ball[w, B_Z]
        vz = ball[w, B_VZ]
        vx = ball[w, B_VX]
        vy = ball[w, B_VY]
        if z < r + 2e-3 and abs(vz) < 0.5:  # grounded
            speed = math.sqrt(vx * vx + vy * vy)
            f = roll_factor(speed, dt, fp[F_ROLL_LINEAR], fp[F_ROLL_QUADRATIC])
            if not speed * f - fp[F_REST_SPEED] + 1e-15 > 0.0:
                f = 0.0
            vx = vx * f
            vy = vy * f
            ball[w, B_WX] = -vy * (1.0 / r)
            ball[w, B_WY] = vx * (1.0 / r)
            ball[w, B_Z] = r
            ball[w, B_VZ] = 0.0  # on the ground (a last low hop settles)
        else:
            vx, vy, vz, wx, wy, z_end = ball_step(z, vx, vy, vz, ball[w, B_WX], ball[w, B_WY], dt, r,
                                                  fp[F_ROLL_LINEAR], fp[F_ROLL_QUADRATIC], fp[F_AIR_DRAG],
                                                  fp[F_RESTITUTION], fp[F_REST_SPEED], fp[F_GRAVITY],
                                                  fp[F_GROUND_FRICTION], fp[F_BOUNCE_SPEED])  # fmt: skip
            ball[w, B_VZ] = vz
            ball[w, B_WX] = wx
            ball[w, B_WY] = wy
            ball[w, B_Z] = max(z_end, r)
        ball[w, B_VX] = vx
        ball[w, B_VY] = vy
        ball[w, B_X] = ball[w, B_X] + vx * dt
        ball[w, B_Y] = ball[w, B_Y] + vy * dt


@register_jitable
def _goal_frames(ball, fp, w, x0, y0, z0):
    """Bounces off the four posts (vertical cylinders) and the two crossbars (along y), tested
    along the ball's path from ``(x0, y0, z0)`` this cycle so that a fast ball cannot pass
    through; frames clear of the path's bounding box are skipped."""
    hl = fp[F_HALF_LENGTH]
    hg = fp[F_HALF_GOAL]
    gh = fp[F_GOAL_HEIGHT]
    e = fp[F_RESTITUTION]
    reach = fp[F_POST_RADIUS] + fp[F_BALL_RADIUS]
    for side in range(2):
        gx = hl if side == 0 else -hl
        for post in range(2):  # a post: a circle in the (x, y) plane
            gy = hg if post == 0 else -hg
            bx = ball[w, B_X]
            by = ball[w, B_Y]
            if ball[w, B_Z] < gh and _may_touch(x0, y0, bx, by, gx, gy, reach):
                hit, t = _swept_contact(x0, y0, bx - x0, by - y0, gx, gy, reach)
                if hit:
                    bx, by, bvx, bvy = _bounce(t, x0, y0, bx, by, ball[w, B_VX], ball[w, B_VY], gx, gy, reach, e)
                    ball[w, B_X] = bx
                    ball[w, B_Y] = by
                    ball[w, B_VX] = bvx
                    ball[w, B_VY] = bvy
        # the crossbar: a circle in the (x, z) plane
        bx = ball[w, B_X]
        bz = ball[w, B_Z]
        if abs(ball[w, B_Y]) < hg and _may_touch(x0, z0, bx, bz, gx, gh, reach):
            hit, t = _swept_contact(x0, z0, bx - x0, bz - z0, gx, gh, reach)
            if hit:
                bx, bz, bvx, bvz = _bounce(t, x0, z0, bx, bz, ball[w, B_VX], ball[w, B_VZ], gx, gh, reach, e)
                ball[w, B_X] = bx
                ball[w, B_Z] = bz
                ball[w, B_VX] = bvx
                ball[w, B_VZ] = bvz


@register_jitable
def move_ball(players, intents, ball, fp, w, kicker, kvx, kvy, kvz, fired, free):
    """The ball's cycle in world ``w`` (the NumPy ``move_ball``): a fired kick (``kicker``,
    velocity ``kvx, kvy, kvz``, ``fired`` 1.0, from :func:`move_players`) or the nearest
    dribbler sets its velocity, then it rolls or flies, then it bounces off the first player
    on its path, posts and crossbars. ``free`` is 1.0 where the ball may be played. Writes
    ``ball[w]``; returns the player who touched it (``-1`` none)."""
    r = fp[F_BALL_RADIUS]
    toucher = kicker
    if fired > 0.0:
        ball[w, B_VX] = kvx
        ball[w, B_VY] = kvy
        ball[w, B_VZ] = kvz
        ball[w, B_WX] = 0.0  # a kick leaves without spin: a lofted ball skids
        ball[w, B_WY] = 0.0

    x0 = ball[w, B_X]
    y0 = ball[w, B_Y]
    z0 = ball[w, B_Z]
    # dribbling (the rule book's carry): the nearest dribbler within reach carries a ball on the ground
    if free > 0.0 and not fired > 0.0 and z0 < r + DRIBBLE_LOW:
        idx = -1
        best = 1e300
        for p in range(NUM_PLAYERS):
            dribble = intents[w, p, IT_DRIBBLE]
            if dribble > 0.0 and players[w, p, P_DOWN] <= 0.0 and players[w, p, P_KICK_LEFT] <= 0.0:
                dbx = x0 - players[w, p, P_X]
                dby = y0 - players[w, p, P_Y]
                score = math.sqrt(dbx * dbx + dby * dby) + (1.0 - dribble) * 1e6
                if score < best:
                    best = score
                    idx = p
        if idx >= 0 and dribble_carries(best, z0, r):
            bvx, bvy = dribble_velocity(players[w, idx, P_X], players[w, idx, P_Y], players[w, idx, P_H],
                                        players[w, idx, P_VX], players[w, idx, P_VY], x0, y0)  # fmt: skip
            ball[w, B_VX] = bvx
            ball[w, B_VY] = bvy
            toucher = idx

    _fly_and_roll(ball, fp, w)

    # the first player's body on the ball's path this cycle (standing: a cylinder to its
    # height; lying: low), tested along the path so that a fast ball cannot pass through a player
    if free > 0.0 and toucher < 0:
        bx = ball[w, B_X]
        by = ball[w, B_Y]
        bz = ball[w, B_Z]
        dx = bx - x0
        dy = by - y0
        body = fp[F_BODY_RADIUS] + r
        lying = fp[F_LYING_RADIUS] + r
        tall = fp[F_PLAYER_HEIGHT]
        idx = -1
        first = 2.0
        for p in range(NUM_PLAYERS):
            standing = players[w, p, P_DOWN] <= 0.0
            if not bz < (tall if standing else LYING_HEIGHT):
                continue
            px = players[w, p, P_X]
            py = players[w, p, P_Y]
            rp = body if standing else lying
            if not _may_touch(x0, y0, bx, by, px, py, rp):
                continue
            hit, t = _swept_contact(x0, y0, dx, dy, px, py, rp)
            if hit and t < first:
                first = t
                idx = p
        if idx >= 0:
            # the ball stops at the contact point and bounces off the body's surface there
            t = clip(first, 0.0, 1.0)
            px = players[w, idx, P_X]
            py = players[w, idx, P_Y]
            nx = x0 + t * dx - px
            ny = y0 + t * dy - py
            d = max(math.sqrt(nx * nx + ny * ny), 1e-9)
            nx = nx / d
            ny = ny / d
            bvx = ball[w, B_VX]
            bvy = ball[w, B_VY]
            un = (bvx - players[w, idx, P_VX]) * nx + (bvy - players[w, idx, P_VY]) * ny
            if -un > 0.0:  # only a ball moving into the body bounces (not one leaving it)
                j = (1.0 + fp[F_RESTITUTION]) * un
                ball[w, B_VX] = bvx - j * nx
                ball[w, B_VY] = bvy - j * ny
                rp = (fp[F_BODY_RADIUS] if players[w, idx, P_DOWN] <= 0.0 else fp[F_LYING_RADIUS]) + r
                ball[w, B_X] = px + nx * max(d, rp)
                ball[w, B_Y] = py + ny * max(d, rp)
                toucher = idx

    if abs(ball[w, B_X]) - (fp[F_HALF_LENGTH] - GOAL_ZONE) > 0.0:
        _goal_frames(ball, fp, w, x0, y0, z0)
    return toucher
