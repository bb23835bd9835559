"""The built-in team, after BahiaRT's Tactical Intelligence Center (the seed's team description).

Every player has a static role by its number (goalkeeper 0, defenders 1-4, midfielders
5-7, forwards 8-10) and the team decides, every ``reaction_cycles`` cycles of its level:

* *generic reasoning*: a fallen player gets up (the physics does that); before a kick-off
  and after a goal everybody walks to the kick-off formation;
* *ball chasing*: the two players nearest the ball (the goalkeeper only when the ball is in
  its own penalty area) go for it: the nearest places itself behind the ball on the line to
  the goal (``PositionBallGoal``), the second covers 2 m behind it (levels with a supporter);
* *the ball carrier*: shoots when the goal is within ``shoot_range``, else passes to the
  most advanced teammate who is ahead of the ball and free of opponents (levels that pass;
  along the ground up to 8 m, lofted beyond), else dribbles toward the goal, or clears long
  when an opponent is close;
* *defenders* guard a sector around their home position: the ball in the sector is
  attacked from the goal side (``DefendingPositioning``), otherwise the nearest opponent in
  the sector is marked (levels that mark);
* *forwards* run toward the end line while their team has the ball;
* *the goalkeeper* stands on its goal line across from the ball and dives (levels with a
  ``dive_reach``) at a shot it would otherwise miss;
* *set plays*: the nearest player takes the team's own set plays (a pass, a cross from a
  corner, a long clearance from a goal kick); at the other team's the players hold their
  places (the referee keeps them away from the ball).

Everything is computed in the team's frame (attacking ``+x``), for one world at a time:
``side`` is 0 for the left team (rows 0-10, frame sign +1) and 1 for the right (rows 11-21,
sign -1, the world turned by pi). The decisions are intents (``intents[w, p, IT_*]``, see
:mod:`.state`), the same interface the learning agents' actions are translated into, so any
player can be handed to a policy at any moment; set plays (:mod:`.setplays.executor`) replace
the intents of the players in a play, and the team leaves players a play reserves alone.

:func:`decide` is one side's decision in one world; :func:`builtin_teams` is the start of a
cycle (both sides decide on their level's ``reaction_cycles``, a built-in goalkeeper's dive
is applied at once). All are ``register_jitable`` functions: compiled into the cycle kernels
(:mod:`.cycle`), plain Python when called from Python.
"""

from __future__ import annotations

import math

from numba.extending import register_jitable

from .config import TEAM_SIZE
from .state import (
    B_VX,
    B_VY,
    B_X,
    B_Y,
    CORNER_KICK_LEFT,
    CORNER_KICK_RIGHT,
    F_HALF_GOAL,
    F_HALF_LENGTH,
    F_HALF_WIDTH,
    FORMATION_X,
    FORMATION_Y,
    GOAL_KICK_LEFT,
    GOAL_KICK_RIGHT,
    IP_BUILTIN_LEFT,
    IP_LEARNING,
    IT_DIRECT,
    IT_DRIBBLE,
    IT_KICK,
    IT_KICK_DIR,
    IT_KICK_DIST,
    IT_RESERVED,
    IT_SPEED,
    IT_TH,
    IT_TX,
    IT_TY,
    KICK_OFF_X,
    KICK_OFF_Y,
    L_DIVE_REACH,
    L_MARKS,
    L_PASSES,
    L_REACTION,
    L_SHOOT_RANGE,
    L_SUPPORTERS,
    M_CYCLES,
    M_HANDS_OFF_LEFT,
    M_LAST_TEAM,
    M_MODE,
    M_TAKER,
    P_DOWN,
    P_KICK_LEFT,
    P_VX,
    P_VY,
    P_X,
    P_Y,
    PLAY_ON,
    PP_GET_UP_TIME,
    PP_RUN,
    PP_WALK,
    clip,
    in_penalty_area,
    in_play,
    is_indirect,
    is_set_play,
    mode_team,
)

SHORT_PASS_MAX = 8.0  # m: passes up to this long go along the ground
PASS_MAX = 14.0
FREE_OF_OPPONENTS = 2.0  # m: a pass receiver with no opponent this close is free
PRESSURE = 1.5  # m: an opponent this close to the carrier makes it clear the ball instead of dribbling
_FREE2 = FREE_OF_OPPONENTS**2
_PRESSURE2 = PRESSURE**2


@register_jitable
def side_sign(side):
    """The team frame's sign: +1.0 for side 0 (left), -1.0 for side 1 (right)."""
    return 1.0 - 2.0 * side


@register_jitable
def home(ball, match, fp, side, i, w):
    """Team-frame home position ``(x, y)`` of player ``i`` (0-10) of ``side`` in world ``w``: the
    formation shifted with the ball, forwards pushed toward the end line while the team has
    the ball, the keeper across from it on its goal line."""
    sg = side_sign(side)
    bx = ball[w, B_X] * sg
    by = ball[w, B_Y] * sg
    if i == 0:
        return -fp[F_HALF_LENGTH] + 0.5, clip(by * 0.35, -0.9, 0.9)
    shift = clip(bx, -10.0, 10.0) * 0.5 + 2.0
    hx = clip(FORMATION_X[i] + shift, -14.0, 13.0)
    hy = clip(FORMATION_Y[i] + by * 0.25, -9.0, 9.0)
    if i >= 8 and match[w, M_LAST_TEAM] * sg > 0.0:  # forwards push up while the team has the ball
        hx = max(hx, min(bx + 3.0, 12.0))
    return hx, hy


@register_jitable
def _cost(players, intents, ball, match, ip, sg, own_area, p, i, w):
    """How unfit player ``p`` (index ``i`` within its team) is to go for the ball: its distance
    to it plus 1000 for each of fallen, the keeper with the ball outside its own penalty area,
    the set-play taker in play on (a second touch would be a foul), learning, and 1000 times
    its set-play reservation."""
    ux = players[w, p, P_X] * sg
    uy = players[w, p, P_Y] * sg
    dbx = ball[w, B_X] * sg - ux
    dby = ball[w, B_Y] * sg - uy
    cost = math.sqrt(dbx * dbx + dby * dby)
    if not players[w, p, P_DOWN] <= 0.0:
        cost = cost + 1e3
    if i == 0 and not own_area:
        cost = cost + 1e3
    if float(p) == match[w, M_TAKER] and int(match[w, M_MODE]) == PLAY_ON:
        cost = cost + 1e3
    if ip[IP_LEARNING + p] != 0:
        cost = cost + 1e3
    return cost + 1e3 * intents[w, p, IT_RESERVED]


@register_jitable
def _nearest_opponent(players, sg, o0, x, y, w):
    """``(squared distance, index within the team)`` of the opponent nearest ``(x, y)`` (team
    frame; the first among equals, as ``argmin``)."""
    best = 0
    best_d2 = math.inf
    for j in range(TEAM_SIZE):
        dx = players[w, o0 + j, P_X] * sg - x
        dy = players[w, o0 + j, P_Y] * sg - y
        d2 = dx * dx + dy * dy
        if d2 < best_d2:
            best_d2 = d2
            best = j
    return best_d2, best


@register_jitable
def decide(players, intents, ball, match, fp, ip, pp, lv, side, w):
    """``BuiltinTeam.decide`` for world ``w``: writes the intents (``IT_TX`` .. ``IT_KICK_DIST``
    but the direct command's ``IT_FORWARD``, ``IT_SIDE``, ``IT_TURN``, and never ``IT_RESERVED``)
    of all 11 rows of ``side``, learning rows included (their agents' actions replace them
    later). Reads ``IT_RESERVED`` (players in a set play are never picked to chase) and
    ``M_HANDS_OFF_*`` of the side (a set play handles the ball: nobody chases or carries it).
    Returns the goalkeeper's dive (simulation frame, m; 0.0 none), not applied here."""
    sg = side_sign(side)
    dh = 0.0 if side == 0 else math.pi
    r0 = side * TEAM_SIZE
    o0 = TEAM_SIZE - r0
    hl = fp[F_HALF_LENGTH]
    hw = fp[F_HALF_WIDTH]
    hg = fp[F_HALF_GOAL]
    bx = ball[w, B_X] * sg
    by = ball[w, B_Y] * sg
    bvx = ball[w, B_VX] * sg
    bvy = ball[w, B_VY] * sg
    mode = int(match[w, M_MODE])
    set_play = is_set_play(mode) > 0.0
    ours = set_play and mode_team(mode) * sg > 0.0
    theirs = set_play and mode_team(mode) * sg < 0.0
    paused = in_play(mode) == 0.0  # before kick-off, goal, game over
    indirect = ours and is_indirect(mode) > 0.0
    corner = ours and (mode == CORNER_KICK_LEFT or mode == CORNER_KICK_RIGHT)  # noqa: SIM109 (plain compares: CUDA)
    goal_kick = ours and (mode == GOAL_KICK_LEFT or mode == GOAL_KICK_RIGHT)  # noqa: SIM109
    possession = match[w, M_LAST_TEAM] * sg > 0.0
    paused_or_played = paused or match[w, M_HANDS_OFF_LEFT + side] > 0.0
    supporters = lv[side, L_SUPPORTERS] > 0.0
    marks = lv[side, L_MARKS] > 0.0
    passes = lv[side, L_PASSES] > 0.0

    # the chasers: the two players of least cost (argmin, then argmin without the first)
    own_area = in_penalty_area(bx, by, fp, -1.0)
    first = 0
    first_cost = math.inf
    for i in range(TEAM_SIZE):
        c = _cost(players, intents, ball, match, ip, sg, own_area, r0 + i, i, w)
        if c < first_cost:
            first_cost = c
            first = i
    second = 0
    second_cost = math.inf
    for i in range(TEAM_SIZE):
        c = _cost(players, intents, ball, match, ip, sg, own_area, r0 + i, i, w)
        if i == first:
            c = c + 1e4
        if c < second_cost:
            second_cost = c
            second = i

    # PositionBallGoal: behind the ball on the line to the goal, toward the predicted ball
    px = bx
    py = by
    if bvx * bvx + bvy * bvy > 1.0:
        px = bx + bvx * 0.5
        py = by + bvy * 0.5
    px = clip(px, -hl, hl)
    py = clip(py, -hw, hw)
    gx = hl
    to_goal_x = gx - px
    to_goal_y = 0.0 - py
    to_goal = max(math.sqrt(to_goal_x * to_goal_x + to_goal_y * to_goal_y), 1e-6)
    dirx = to_goal_x / to_goal
    diry = to_goal_y / to_goal
    chase_x = px - 0.2 * dirx
    chase_y = py - 0.2 * diry
    ball_heading = math.atan2(diry, dirx)
    own_goal_x = -hl

    for i in range(TEAM_SIZE):
        p = r0 + i
        ux = players[w, p, P_X] * sg
        uy = players[w, p, P_Y] * sg
        walk = pp[p, PP_WALK]
        hx, hy = home(ball, match, fp, side, i, w)
        tx = hx
        ty = hy
        th = math.atan2(by - uy, bx - ux)

        # defenders: the ball in their sector, or the nearest opponent in it
        if marks and 1 <= i <= 4 and not possession:
            if (bx - hx) * (bx - hx) + (by - hy) * (by - hy) < 36.0:
                gdx = own_goal_x - bx
                gdy = -by
                gd = max(math.sqrt(gdx * gdx + gdy * gdy), 1e-6)
                tx = bx + 0.8 * gdx / gd
                ty = by + 0.8 * gdy / gd
            else:
                md2, near = _nearest_opponent(players, sg, o0, hx, hy, w)
                if md2 < 25.0:
                    mx = players[w, o0 + near, P_X] * sg
                    my = players[w, o0 + near, P_Y] * sg
                    odx = own_goal_x - mx
                    ody = -my
                    od = max(math.sqrt(odx * odx + ody * ody), 1e-6)
                    tx = mx + odx / od
                    ty = my + ody / od

        # the second chaser covers behind the ball; the first goes for it, except at the other
        # team's set play
        cover = i == second and supporters and not ours and not paused_or_played
        chase = i == first and not theirs and not paused_or_played
        if cover:
            tx = px - 2.0 * dirx
            ty = py - 2.0 * diry
        if chase:
            tx = chase_x
            ty = chase_y
            th = ball_heading
        speed = pp[p, PP_RUN] if chase or cover else walk

        # before a kick-off and after a goal: to the kick-off formation
        if paused:
            tx = KICK_OFF_X[i]
            ty = KICK_OFF_Y[i]

        kick = 0.0
        kick_dir = 0.0
        kick_dist = 0.0
        dribble = 0.0
        dbx = bx - ux
        dby = by - uy
        if chase and math.sqrt(dbx * dbx + dby * dby) <= 0.3:
            # the ball carrier's decision: shoot, pass, dribble or clear
            their_keeper_y = players[w, o0, P_Y] * sg
            aim_y = -math.copysign(1.0, their_keeper_y) * (hg - 0.45)  # copysign: -1 at -0.0
            sx = gx - bx
            sy = aim_y - by
            shoot = math.sqrt(sx * sx + sy * sy) < lv[side, L_SHOOT_RANGE] and not indirect
            # pass receivers: ahead of the ball, within range, free of opponents; the most advanced
            best = 0
            best_score = -math.inf
            best_able = False
            for k in range(TEAM_SIZE):
                q = r0 + k
                kx = players[w, q, P_X] * sg
                ky = players[w, q, P_Y] * sg
                rdx = kx - bx
                rdy = ky - by
                rdist = math.sqrt(rdx * rdx + rdy * rdy)
                free = _nearest_opponent(players, sg, o0, kx, ky, w)[0] > _FREE2
                ahead = kx > bx + 1.5 or ours  # at a set play any teammate will do
                able = (
                    ahead and free and players[w, q, P_DOWN] <= 0.0 and k != first and k != 0
                    and rdist < PASS_MAX and rdist > 2.5
                )  # fmt: skip
                if not passes:
                    able = able and ours  # a team that does not pass still passes from its set plays
                score = kx if able else kx + -1e3
                if score > best_score:
                    best_score = score
                    best = k
                    best_able = able
            can_pass = best_able
            rx = players[w, r0 + best, P_X] * sg + 0.5
            ry = players[w, r0 + best, P_Y] * sg
            pdx = rx - bx
            pdy = ry - by
            pdist = math.sqrt(pdx * pdx + pdy * pdy)
            pressed = _nearest_opponent(players, sg, o0, bx, by, w)[0] < _PRESSURE2
            # kick-offs and kick-ins pass; corners cross to the penalty spot; goal kicks clear long
            cross = corner
            clear_long = (goal_kick or (not can_pass and (pressed or ours))) and not cross
            do_shoot = shoot and not cross and not goal_kick
            do_pass = not do_shoot and can_pass and not cross and not goal_kick
            do_clear = not do_shoot and not do_pass and clear_long
            do_cross = cross and not do_shoot
            do_dribble = not do_shoot and not do_pass and not do_clear and not do_cross
            if do_shoot:
                kick = 3.0
            elif do_pass:
                kick = 2.0 if pdist > SHORT_PASS_MAX else 1.0
            elif do_clear or do_cross:
                kick = 2.0
            # a sum of masked terms, kept as arithmetic: a dribbler's direction is
            # atan2 of its signed zeros
            fs = 1.0 if do_shoot else 0.0
            fpass = 1.0 if do_pass else 0.0
            fc = 1.0 if do_clear else 0.0
            fx = 1.0 if do_cross else 0.0
            kdx = fs * sx + fpass * pdx + fc * (gx - 3.0 - bx) + fx * (gx - 2.5 - bx)
            kdy = fs * sy + fpass * pdy + fc * (by * 0.3 - by) + fx * -by
            kick_dir = math.atan2(kdy, kdx) + dh
            kick_dist = min(math.sqrt(kdx * kdx + kdy * kdy), PASS_MAX)
            if do_dribble:
                # the dribbler walks at the goal, facing it, with the ball in front
                dribble = 1.0
                tx = bx + 1.0 * dirx
                ty = by + 1.0 * diry
                speed = walk

        intents[w, p, IT_TX] = tx * sg
        intents[w, p, IT_TY] = ty * sg
        intents[w, p, IT_TH] = th - dh
        intents[w, p, IT_SPEED] = speed
        intents[w, p, IT_DIRECT] = 0.0
        intents[w, p, IT_DRIBBLE] = dribble
        intents[w, p, IT_KICK] = kick
        intents[w, p, IT_KICK_DIR] = kick_dir
        intents[w, p, IT_KICK_DIST] = kick_dist

    # the goalkeeper dives at a shot that would pass beside it
    dive = 0.0
    reach = lv[side, L_DIVE_REACH]
    if reach > 0.0 and bvx < -2.0 and bx < -9.0 and players[w, r0, P_DOWN] <= 0.0 and not paused:
        t_cross = (-hl - bx) / min(bvx, -1e-3)
        y_cross = by + bvy * t_cross
        offset = y_cross - players[w, r0, P_Y] * sg
        if t_cross < 0.8 and abs(y_cross) < hg + 0.3 and abs(offset) > 0.15:
            dive = clip(offset, -reach, reach)
    return dive * sg


@register_jitable
def builtin_teams(players, intents, ball, match, fp, ip, pp, lv, w):
    """The built-in teams' turn at the start of a cycle in world ``w``: each side with built-in
    players decides on the multiples of its ``reaction_cycles`` (counted by ``M_CYCLES``), left
    first (the right team sees the left keeper's dive); a built-in goalkeeper's dive moves it
    sideways at once and lays it down for its get-up time (a learning keeper dives itself)."""
    for side in range(2):
        if ip[IP_BUILTIN_LEFT + side] == 0 or int(match[w, M_CYCLES]) % int(lv[side, L_REACTION]) != 0:
            continue
        dive = decide(players, intents, ball, match, fp, ip, pp, lv, side, w)
        keeper = side * TEAM_SIZE
        if ip[IP_LEARNING + keeper] == 0 and abs(dive) > 0.0:
            players[w, keeper, P_Y] = players[w, keeper, P_Y] + dive
            players[w, keeper, P_DOWN] = pp[keeper, PP_GET_UP_TIME]
            players[w, keeper, P_VX] = 0.0
            players[w, keeper, P_VY] = 0.0
            players[w, keeper, P_KICK_LEFT] = 0.0
