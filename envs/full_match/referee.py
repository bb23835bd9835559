"""The league's referee as functions of the match state, over many worlds at once.

Each rule is a function of world ``w`` of the world arrays (:mod:`.state`) that writes the
changes it makes (play mode, ball spot, score, moved players) and returns whether it acted
(or how many players it moved); :func:`referee_cycle` applies them in the order rcssserver3d's
``SoccerRuleAspect`` does and counts the events; :func:`reset_world` starts a match. Values are
rcssserver3d 0.7.3's (``naosoccersim.rb``, ``soccerruleaspect.cpp``; SoccerZoo's reference
notes, part A): goals only between the posts and under the bar, kick-ins, corners and goal
kicks from the league's spots, indirect kick-offs, kick-ins and free kicks (no goal until
another player touched), opponents kept 2 m from a set play's ball (moved to 2.5 m) and out
of the area at a goal kick, the taker's second touch punished by a free kick, a drop ball
after 15 s without a touch, at most 3 players in their own penalty area, and players that
lie too long (15 s, goalkeepers 30 s) beamed off the pitch.

Some rules take the sign of a position (``copysign``: the side a fallen player is beamed to, the
keeper's side a shooter aims away from), so the sign of a zero matters; the rules write their
changes as ``old * (1 - m) + new * m``, which keeps zeros' signs consistent from rule to rule.
No ``min``/``max`` builtins: Numba 0.68's built-in CUDA target (without ``numba-cuda``) fails to
compile them for scalars.
"""

from __future__ import annotations

import math

import numpy as np
from numba.extending import register_jitable

from ..engine.league import FREE_KICK_DISTANCE, FREE_KICK_MOVE_DISTANCE
from .state import (
    B_VX,
    B_VY,
    B_VZ,
    B_WX,
    B_WY,
    B_X,
    B_Y,
    B_Z,
    BEFORE_KICK_OFF,
    CORNER_KICK_LEFT,
    CORNER_KICK_RIGHT,
    DT,
    E_CORNER_KICK,
    E_DROP_BALL,
    E_FALLEN_FOUL,
    E_FREE_KICK,
    E_GAME_OVER,
    E_GOAL,
    E_GOAL_KICK,
    E_HALF_TIME,
    E_ILLEGAL_DEFENCE,
    E_KICK_IN,
    E_KICK_OFF,
    E_NO_GOAL_INDIRECT,
    E_NO_GOAL_OWN,
    F_BALL_RADIUS,
    F_DROP_BALL,
    F_FALLEN_FOUL,
    F_GOAL_HEIGHT,
    F_GOAL_PAUSE,
    F_GOALIE_FALLEN_FOUL,
    F_HALF_GOAL,
    F_HALF_LENGTH,
    F_HALF_TIME,
    F_HALF_WIDTH,
    F_PENALTY_DEPTH,
    F_PENALTY_WIDTH,
    F_PIN,
    FREE_KICK_LEFT,
    FREE_KICK_RIGHT,
    GAME_OVER,
    GOAL_KICK_LEFT,
    GOAL_KICK_RIGHT,
    GOAL_LEFT,
    GOAL_RIGHT,
    IP_MAX_IN_AREA,
    IT_TH,
    IT_TX,
    IT_TY,
    KICK_IN_LEFT,
    KICK_IN_RIGHT,
    KICK_OFF_LEFT,
    KICK_OFF_RIGHT,
    KICK_OFF_X,
    KICK_OFF_Y,
    M_CYCLES,
    M_EVENTS,
    M_FIRST_KICK_OFF,
    M_INDIRECT,
    M_LAST_PLAYER,
    M_LAST_TEAM,
    M_MODE,
    M_MODE_TIME,
    M_PLAY_CYCLES,
    M_POSSESSION_LEFT,
    M_POSSESSION_RIGHT,
    M_SCORE_LEFT,
    M_SCORE_RIGHT,
    M_SECOND_HALF,
    M_SINCE_TOUCH,
    M_SPOT_X,
    M_SPOT_Y,
    M_TAKER,
    M_TIME,
    N_BALL_FIELDS,
    N_INTENT_FIELDS,
    N_MATCH_FIELDS,
    N_PLAYER_FIELDS,
    NUM_PLAYERS,
    P_DOWN,
    P_DOWN_TIME,
    P_H,
    P_IN_AREA,
    P_KICK_KIND,
    P_KICK_LEFT,
    P_VX,
    P_VY,
    P_X,
    P_Y,
    PLAY_ON,
    in_penalty_area,
    in_play,
    is_indirect,
    is_pinned,
    is_set_play,
    mode_team,
    team_of,
)

__all__ = [
    "GOAL_KICK_X",
    "ILLEGAL_DEFENCE_MARGIN",
    "TAKER_CONTACT_S",
    "ball_free",
    "may_kick_team",
    "start_mode",
    "kick_off",
    "register_touch",
    "check_double_touch",
    "check_goal",
    "check_out",
    "clear_set_play",
    "check_illegal_defence",
    "check_fallen",
    "check_drop_ball",
    "check_time",
    "referee_cycle",
    "reset_world",
]

GOAL_KICK_X = 14.0  # the goal kick's spot is (+-14, 0) (AwardGoalKick)
ILLEGAL_DEFENCE_MARGIN = 0.4  # a player moved out of its area stands this far outside it
TAKER_CONTACT_S = 0.3  # one kick's contact may last a few cycles: the taker's touches within it are one
TEAM_SIZE = NUM_PLAYERS // 2

# kick-off places of all 22 players (simulation frame; the right team's mirrored, -0.0 where
# the left's is 0): the kicking team's, and the other team's with its centre forward (9)
# outside the centre circle (referee.RuleTables)
_KICK_OFF_X = np.concatenate((KICK_OFF_X, -KICK_OFF_X))
_KICK_OFF_Y = np.concatenate((KICK_OFF_Y, -KICK_OFF_Y))
_defend_x, _defend_y = KICK_OFF_X.copy(), KICK_OFF_Y.copy()
_defend_x[9], _defend_y[9] = -FREE_KICK_MOVE_DISTANCE - 0.1, 0.0
_DEFEND_X = np.concatenate((_defend_x, -_defend_x))
_DEFEND_Y = np.concatenate((_defend_y, -_defend_y))
del _defend_x, _defend_y


@register_jitable
def _flag(condition):
    """1.0 where ``condition`` holds, else 0.0."""
    return 1.0 if condition else 0.0


@register_jitable
def _is_goal_kick(mode):
    """1.0 at a goal kick of either team."""
    return _flag(mode == GOAL_KICK_LEFT) + _flag(mode == GOAL_KICK_RIGHT)


@register_jitable
def _side(p):
    """+1.0 for players 0-10, -1.0 for 11-21 (``RuleTables.team``)."""
    return 1.0 if p < TEAM_SIZE else -1.0


@register_jitable
def _goalie(p):
    """1.0 for the goalkeepers (players 0 and 11)."""
    return 1.0 if p % TEAM_SIZE == 0 else 0.0


@register_jitable
def _sign(x):
    """+1.0 or -1.0 with the sign bit of ``x`` (``ops.unit_sign``: -1 at -0.0)."""
    return math.copysign(1.0, x)


@register_jitable
def _corner_spot(fp):
    """The corner kick's spot toward +x, on the +y side (:func:`~soccerzoo.envs.engine.league.corner_spot`)."""
    r = fp[F_BALL_RADIUS]
    return fp[F_HALF_LENGTH] - r, (2.0 * fp[F_HALF_WIDTH] + 2.0 * fp[F_HALF_GOAL]) / 4.0 - r


@register_jitable
def _crossed_goal_line(x, fp, attack_sign):
    return attack_sign * x > fp[F_HALF_LENGTH] + fp[F_BALL_RADIUS]


@register_jitable
def _is_goal(ball, fp, w, attack_sign):
    """The league's goal test at the goal ``x = attack_sign * L/2`` (:func:`~soccerzoo.envs.engine.league.is_goal`)."""
    return (
        _crossed_goal_line(ball[w, B_X], fp, attack_sign)
        and abs(ball[w, B_Y]) < fp[F_HALF_GOAL]
        and ball[w, B_Z] < fp[F_GOAL_HEIGHT]
    )


@register_jitable
def _ball_in_an_area(ball, fp, w):
    """1.0 where the ball lies in either penalty area."""
    bx, by = ball[w, B_X], ball[w, B_Y]
    return _flag(in_penalty_area(bx, by, fp, 1.0)) + _flag(in_penalty_area(bx, by, fp, -1.0))


@register_jitable
def ball_free(match, fp, w):
    """1.0 where the ball may be played: play on, or a set play whose ball is no longer pinned."""
    mode = match[w, M_MODE]
    pinned = is_pinned(mode) * _flag(match[w, M_MODE_TIME] < fp[F_PIN])
    return in_play(mode) * (1.0 - pinned)


@register_jitable
def may_kick_team(match, team, free, w):
    """1.0 where a player of ``team`` (+1.0 left, -1.0 right) may start a kick (``_may_kick``): in
    play on, or at its own team's set play, once the ball is ``free`` (:func:`ball_free`)."""
    mode = match[w, M_MODE]
    own_set_play = is_set_play(mode) * _flag(team * mode_team(mode) > 0.0)
    return free * (_flag(mode == PLAY_ON) + own_set_play)


@register_jitable
def _start_mode_masked(ball, match, w, mode, spot_x, spot_y, radius, m):
    """:func:`start_mode` with the mask ``m`` (1.0 acts, 0.0 only normalises zeros' signs)."""
    keep = 1.0 - m
    if m > 0.0:
        match[w, M_MODE] = mode
        match[w, M_TAKER] = -1.0
    match[w, M_MODE_TIME] = match[w, M_MODE_TIME] * keep
    match[w, M_SPOT_X] = match[w, M_SPOT_X] * keep + spot_x * m
    match[w, M_SPOT_Y] = match[w, M_SPOT_Y] * keep + spot_y * m
    ball[w, B_X] = ball[w, B_X] * keep + spot_x * m
    ball[w, B_Y] = ball[w, B_Y] * keep + spot_y * m
    ball[w, B_Z] = ball[w, B_Z] * keep + radius * m
    for f in (B_VX, B_VY, B_VZ, B_WX, B_WY):
        ball[w, f] = ball[w, f] * keep
    match[w, M_INDIRECT] = match[w, M_INDIRECT] * keep
    match[w, M_SINCE_TOUCH] = match[w, M_SINCE_TOUCH] * keep


@register_jitable
def start_mode(ball, match, w, mode, spot_x, spot_y, radius):
    """Enter play mode ``mode`` with the ball (of ``radius``) at rest on the ground at ``(spot_x, spot_y)``:
    the mode's clock, the taker, the indirect flag and the time since the last touch start afresh."""
    _start_mode_masked(ball, match, w, mode, spot_x, spot_y, radius, 1.0)


@register_jitable
def kick_off(players, ball, match, fp, w, team):
    """Players beamed to their kick-off places, the ball at the centre, KickOff for ``team``
    (+1.0 left; otherwise right). The team that does not kick off keeps its centre forward
    outside the centre circle."""
    for p in range(NUM_PLAYERS):
        side = _side(p)
        if side * team > 0.0:
            tx, ty = _KICK_OFF_X[p], _KICK_OFF_Y[p]
        else:
            tx, ty = _DEFEND_X[p], _DEFEND_Y[p]
        players[w, p, P_X] = players[w, p, P_X] * 0.0 + tx
        players[w, p, P_Y] = players[w, p, P_Y] * 0.0 + ty
        players[w, p, P_H] = players[w, p, P_H] * 0.0 + (1.0 - side) * (math.pi / 2)  # 0 left, pi right
        for f in (P_VX, P_VY, P_DOWN, P_DOWN_TIME, P_KICK_LEFT, P_KICK_KIND):
            players[w, p, f] = players[w, p, f] * 0.0
    code = KICK_OFF_LEFT if team > 0.0 else KICK_OFF_RIGHT
    _start_mode_masked(ball, match, w, code, 0.0, 0.0, fp[F_BALL_RADIUS], 1.0)
    match[w, M_LAST_TEAM] = match[w, M_LAST_TEAM] * 0.0
    match[w, M_LAST_PLAYER] = -1.0


@register_jitable
def register_touch(match, w, toucher):
    """A touch by player ``toucher`` (-1 none): the set-play team's first touch takes the set play
    (the toucher becomes the taker; play on, except at a goal kick, which plays on once the
    ball leaves the area), an opponent's touch plays on, and anyone but the taker ends the
    indirect kick and the taker's ban. Returns ``(touched, set_play_taken)``, 0.0 or 1.0 each."""
    t = int(toucher)
    touched = _flag(t >= 0)
    team = team_of(t)
    mode = match[w, M_MODE]
    mt = mode_team(mode)
    set_play = is_set_play(mode) * touched
    owner = _flag(team * mt > 0.0)
    by_owner = set_play * owner
    by_other = set_play * (1.0 - owner)
    other = touched * _flag(t != int(match[w, M_TAKER])) * (1.0 - by_owner)
    if other > 0.0:
        match[w, M_TAKER] = -1.0
    match[w, M_INDIRECT] = match[w, M_INDIRECT] * (1.0 - other)
    goal_kick = _is_goal_kick(mode)
    first = by_owner * _flag(match[w, M_TAKER] < 0.0)
    match[w, M_INDIRECT] = match[w, M_INDIRECT] * (1.0 - first) + first * is_indirect(mode)
    if first > 0.0:
        match[w, M_TAKER] = t
    to_play_on = first * (1.0 - goal_kick) + by_other
    if to_play_on > 0.0:
        match[w, M_MODE] = PLAY_ON
    match[w, M_MODE_TIME] = match[w, M_MODE_TIME] * (1.0 - to_play_on)
    match[w, M_LAST_TEAM] = match[w, M_LAST_TEAM] * (1.0 - touched) + team
    if touched > 0.0:
        match[w, M_LAST_PLAYER] = t
    match[w, M_SINCE_TOUCH] = match[w, M_SINCE_TOUCH] * (1.0 - touched)
    return touched, first


@register_jitable
def check_double_touch(ball, match, fp, w, toucher):
    """The set-play taker touched the ball again (after the kick's contact) before anyone else:
    a free kick to the opponents where the ball is; inside a penalty area, from the area's
    corner nearest the ball. Call before :func:`register_touch`. Returns 1.0 on the foul."""
    taker = match[w, M_TAKER]
    foul = (
        _flag(match[w, M_MODE] == PLAY_ON)
        * _flag(taker >= 0.0)
        * _flag(int(toucher) == int(taker))
        * _flag(match[w, M_MODE_TIME] > TAKER_CONTACT_S)
    )
    if foul <= 0.0:
        return foul
    team = -team_of(int(taker))  # the free kick goes to the other team
    bx, by = ball[w, B_X], ball[w, B_Y]
    in_area = _ball_in_an_area(ball, fp, w)
    corner_x = _sign(bx) * (fp[F_HALF_LENGTH] - fp[F_PENALTY_DEPTH])
    corner_y = _sign(by) * fp[F_PENALTY_WIDTH] / 2
    sx = bx * (1.0 - in_area) + corner_x * in_area
    sy = by * (1.0 - in_area) + corner_y * in_area
    code = FREE_KICK_LEFT if team > 0.0 else FREE_KICK_RIGHT
    start_mode(ball, match, w, code, sx, sy, fp[F_BALL_RADIUS])
    return foul


@register_jitable
def check_goal(ball, match, fp, w, play):
    """Goals, judged where ``play`` is 1.0 (play on or a set play). Returns ``(scored, no_goal,
    own_goal)``: ``scored`` +1.0 where the left team scored, -1.0 the right. Straight in from an
    indirect set play: no goal, a goal kick for the defenders (``no_goal``); straight from a
    direct set play into the taker's own goal: no goal, a corner for the other team (``own_goal``)."""
    r = fp[F_BALL_RADIUS]
    left = _flag(_is_goal(ball, fp, w, 1.0)) * play
    right = _flag(_is_goal(ball, fp, w, -1.0)) * play
    into = left + right
    if into <= 0.0:
        return into, into, into
    attacker = left - right  # the team whose goal it would be
    indirect = match[w, M_INDIRECT]
    no_goal = into * indirect
    own = into * (1.0 - indirect) * _flag(team_of(int(match[w, M_TAKER])) * attacker < 0.0)
    scored = attacker * (1.0 - indirect) * (1.0 - own)
    counted = abs(scored)
    match[w, M_SCORE_LEFT] = match[w, M_SCORE_LEFT] + (scored if scored > 0.0 else 0.0)
    match[w, M_SCORE_RIGHT] = match[w, M_SCORE_RIGHT] + (-scored if scored < 0.0 else 0.0)
    code = GOAL_LEFT if scored > 0.0 else GOAL_RIGHT
    _start_mode_masked(ball, match, w, code, ball[w, B_X], ball[w, B_Y], r, counted)
    # a goal kick for the defenders: the right team defends +x
    defender = -(left - right)
    gx = (left - right) * GOAL_KICK_X
    code = GOAL_KICK_LEFT if defender > 0.0 else GOAL_KICK_RIGHT
    _start_mode_masked(ball, match, w, code, gx, 0.0 * gx, r, no_goal)
    if own > 0.0:
        cx, cy = _corner_spot(fp)
        code = CORNER_KICK_LEFT if attacker > 0.0 else CORNER_KICK_RIGHT
        start_mode(ball, match, w, code, attacker * cx, _sign(ball[w, B_Y]) * cy, r)
    return scored, no_goal, own


@register_jitable
def check_out(ball, match, fp, w, play):
    """The ball left the pitch (judged where ``play`` is 1.0; call after :func:`check_goal`):
    over a touch line, a kick-in for the team that did not touch last; over a goal line, a
    corner for the attackers if a defender touched last, else a goal kick. Nobody touched yet:
    a goal kick, or a kick-in for the team whose half it is. Returns ``(kick_in, corner, goal_kick)``."""
    r = fp[F_BALL_RADIUS]
    hl = fp[F_HALF_LENGTH]
    bx = ball[w, B_X]
    side = _flag(abs(ball[w, B_Y]) > fp[F_HALF_WIDTH] + r) * play
    beyond_pos = _flag(_crossed_goal_line(bx, fp, 1.0)) * play
    beyond_neg = _flag(_crossed_goal_line(bx, fp, -1.0)) * play
    end = beyond_pos + beyond_neg  # 0 or 1: the ball is beyond one goal line at most
    side = side * (1.0 - end)
    if side + end <= 0.0:
        return side, side, side
    attack = beyond_pos - beyond_neg  # +1: the goal line at +x (the right team defends it)
    last = match[w, M_LAST_TEAM]
    last = last + (1.0 - abs(last)) * (attack * end + _sign(bx) * side)
    kx = -(hl - r) if bx < -(hl - r) else (hl - r if bx > hl - r else bx)
    ky = _sign(ball[w, B_Y]) * (fp[F_HALF_WIDTH] - r)
    code = KICK_IN_LEFT if -last > 0.0 else KICK_IN_RIGHT
    _start_mode_masked(ball, match, w, code, kx, ky, r, side)
    attacker_last = end * _flag(last * attack > 0.0)
    corner = end * (1.0 - attacker_last)
    cx, cy = _corner_spot(fp)
    code = CORNER_KICK_LEFT if attack > 0.0 else CORNER_KICK_RIGHT
    _start_mode_masked(ball, match, w, code, attack * cx, _sign(ball[w, B_Y]) * cy, r, corner)
    code = GOAL_KICK_LEFT if -attack > 0.0 else GOAL_KICK_RIGHT
    _start_mode_masked(ball, match, w, code, attack * GOAL_KICK_X, 0.0 * attack, r, attacker_last)
    return side, corner, attacker_last


@register_jitable
def _close(players, ball, w, p, opponent):
    """1.0 where player ``p`` is an ``opponent`` (1.0) of the set play closer than 2 m to the ball."""
    dx = players[w, p, P_X] - ball[w, B_X]
    dy = players[w, p, P_Y] - ball[w, B_Y]
    return opponent * _flag(math.sqrt(dx * dx + dy * dy) < FREE_KICK_DISTANCE)


@register_jitable
def _in_circle(players, ball, w, p, opponent):
    """1.0 where player ``p`` is an ``opponent`` (1.0) of the kick-off inside the centre circle."""
    dx = players[w, p, P_X] - ball[w, B_X]
    dy = players[w, p, P_Y] - ball[w, B_Y]
    return opponent * _flag(dx * dx + dy * dy < FREE_KICK_DISTANCE**2)


@register_jitable
def clear_set_play(players, ball, match, fp, w):
    """Keep players where a set play puts them: opponents closer than 2 m to the ball moved to
    2.5 m from it (one exactly on it steps back toward its own goal); at a goal kick also out of
    the kicking team's penalty area; at a kick-off everybody in their own half and the other
    team outside the centre circle."""
    mode = match[w, M_MODE]
    set_play = is_set_play(mode)
    if set_play <= 0.0:
        return
    mt = mode_team(mode)
    kicking_off = _flag(mode == KICK_OFF_LEFT) + _flag(mode == KICK_OFF_RIGHT)
    bx, by = ball[w, B_X], ball[w, B_Y]
    close = 0.0
    for p in range(NUM_PLAYERS):
        close += _close(players, ball, w, p, _flag(_side(p) * mt < 0.0) * set_play)
    if close > 0.0:
        for p in range(NUM_PLAYERS):
            side = _side(p)
            c = _close(players, ball, w, p, _flag(side * mt < 0.0) * set_play)
            dx = players[w, p, P_X] - bx
            dy = players[w, p, P_Y] - by
            d = math.sqrt(dx * dx + dy * dy)
            safe = d if d > 1e-6 else 1e-6
            ux = dx / safe * _flag(d > 1e-6) - side * _flag(d <= 1e-6)
            uy = dy / safe * _flag(d > 1e-6)
            players[w, p, P_X] = players[w, p, P_X] + c * (bx + FREE_KICK_MOVE_DISTANCE * ux - players[w, p, P_X])
            players[w, p, P_Y] = players[w, p, P_Y] + c * (by + FREE_KICK_MOVE_DISTANCE * uy - players[w, p, P_Y])
    if _is_goal_kick(mode) > 0.0:
        # the kicking team's own area is at x = -mode_team * L/2
        edge = -mt * (fp[F_HALF_LENGTH] - fp[F_PENALTY_DEPTH] - 0.5)
        for p in range(NUM_PLAYERS):
            x = players[w, p, P_X]
            inside = _flag(_side(p) * mt < 0.0) * set_play * _flag(in_penalty_area(x, players[w, p, P_Y], fp, -mt))
            players[w, p, P_X] = x + inside * (edge - x)
    if kicking_off > 0.0:
        circle = 0.0
        for p in range(NUM_PLAYERS):
            side = _side(p)
            wrong_half = _flag(players[w, p, P_X] * side > 0.0) * kicking_off  # own half: x <= 0 for the left
            players[w, p, P_X] = players[w, p, P_X] * (1.0 - wrong_half)
            circle += _in_circle(players, ball, w, p, _flag(side * mt < 0.0) * set_play * kicking_off)
        if circle > 0.0:
            for p in range(NUM_PLAYERS):
                side = _side(p)
                c = _in_circle(players, ball, w, p, _flag(side * mt < 0.0) * set_play * kicking_off)
                players[w, p, P_X] = players[w, p, P_X] + c * (-side * FREE_KICK_MOVE_DISTANCE - players[w, p, P_X])
                players[w, p, P_Y] = players[w, p, P_Y] * (1.0 - c)


@register_jitable
def _inside_own_area(players, fp, w, p):
    """1.0 where player ``p`` stands in its own penalty area."""
    return _flag(in_penalty_area(players[w, p, P_X], players[w, p, P_Y], fp, -_side(p)))


@register_jitable
def _too_many(players, fp, ip, w, side):
    """1.0 where more than ``max_in_own_area`` players of ``side`` (0 left, 1 right) are in their own area."""
    count = 0.0
    for p in range(side * TEAM_SIZE, (side + 1) * TEAM_SIZE):
        count += _inside_own_area(players, fp, w, p)
    return _flag(count > ip[IP_MAX_IN_AREA])


@register_jitable
def check_illegal_defence(players, fp, ip, w):
    """More than ``max_in_own_area`` players of a team in their own penalty area: the field
    players who just entered are moved out, 0.4 m outside the area's front line (the
    goalkeeper the one too many: the field player farthest from the goal instead). Updates
    ``P_IN_AREA``; returns the number of players moved."""
    hl = fp[F_HALF_LENGTH]
    over_left = _too_many(players, fp, ip, w, 0)
    over_right = _too_many(players, fp, ip, w, 1)
    # per team: field players who entered, whether the keeper did, and the one to move instead
    picks_left = -1
    picks_right = -1
    for team in range(2):
        over = over_left if team == 0 else over_right
        field_moved = 0.0
        keeper = team * TEAM_SIZE
        keeper_entered = over * _inside_own_area(players, fp, w, keeper) * (1.0 - players[w, keeper, P_IN_AREA])
        for p in range(keeper + 1, keeper + TEAM_SIZE):
            field_moved += over * _inside_own_area(players, fp, w, p) * (1.0 - players[w, p, P_IN_AREA])
        need = keeper_entered * _flag(field_moved == 0.0)
        if need > 0.0:
            # argmax of inside * (1 - goalie) * |x + side * L/2| over the team (first among equals)
            best = keeper
            best_far = 0.0
            for p in range(keeper, keeper + TEAM_SIZE):
                far = _inside_own_area(players, fp, w, p) * (1.0 - _goalie(p)) * abs(players[w, p, P_X] + _side(p) * hl)
                if far > best_far:
                    best, best_far = p, far
            if team == 0:
                picks_left = best
            else:
                picks_right = best
    total = 0.0
    for p in range(NUM_PLAYERS):
        over = over_left if p < TEAM_SIZE else over_right
        inside = _inside_own_area(players, fp, w, p)
        moved = over * inside * (1.0 - players[w, p, P_IN_AREA]) * (1.0 - _goalie(p))
        moved = moved + (_flag(p == picks_left) + _flag(p == picks_right)) * inside
        total += moved
    edge = fp[F_HALF_LENGTH] - fp[F_PENALTY_DEPTH] - ILLEGAL_DEFENCE_MARGIN
    for p in range(NUM_PLAYERS):
        over = over_left if p < TEAM_SIZE else over_right
        inside = _inside_own_area(players, fp, w, p)
        moved = over * inside * (1.0 - players[w, p, P_IN_AREA]) * (1.0 - _goalie(p))
        moved = moved + (_flag(p == picks_left) + _flag(p == picks_right)) * inside
        if total > 0.0:
            x = players[w, p, P_X]
            players[w, p, P_X] = x + moved * (-_side(p) * edge - x)
            inside = inside * (1.0 - moved)
        players[w, p, P_IN_AREA] = inside
    return total


@register_jitable
def check_fallen(players, ball, fp, w):
    """Players lying longer than ``fallen_foul_s`` (goalkeepers ``goalie_fallen_foul_s``) are
    beamed off the pitch beside their own half, on the side away from the ball, and stand up
    there (the league's foul position ``(0.6 (7 - unum), W/2 + 0.5)``). Returns the number moved."""
    limit = fp[F_FALLEN_FOUL]
    keeper_limit = fp[F_FALLEN_FOUL] + (fp[F_GOALIE_FALLEN_FOUL] - fp[F_FALLEN_FOUL]) * 1.0
    count = 0.0
    for p in range(NUM_PLAYERS):
        count += _flag(players[w, p, P_DOWN_TIME] > (keeper_limit if _goalie(p) > 0.0 else limit))
    if count <= 0.0:
        return count
    by = -_sign(ball[w, B_Y]) * (fp[F_HALF_WIDTH] + 0.5)
    for p in range(NUM_PLAYERS):
        foul = _flag(players[w, p, P_DOWN_TIME] > (keeper_limit if _goalie(p) > 0.0 else limit))
        keep = 1.0 - foul
        bx = -_side(p) * 0.6 * (7.0 - (p % TEAM_SIZE + 1))
        players[w, p, P_X] = players[w, p, P_X] * keep + bx * foul
        players[w, p, P_Y] = players[w, p, P_Y] * keep + by * foul
        for f in (P_DOWN, P_DOWN_TIME, P_VX, P_VY):
            players[w, p, f] = players[w, p, f] * keep
    return count


@register_jitable
def check_drop_ball(ball, match, fp, w):
    """A set play still on after ``drop_ball_s`` (nobody took it, or a goal kick whose ball never
    left the area): the ball is dropped where it is (play on). Returns 1.0 on a drop."""
    drop = is_set_play(match[w, M_MODE]) * _flag(match[w, M_MODE_TIME] >= fp[F_DROP_BALL])
    if drop > 0.0:
        start_mode(ball, match, w, PLAY_ON, ball[w, B_X], ball[w, B_Y], fp[F_BALL_RADIUS])
    return drop


@register_jitable
def check_time(players, ball, match, fp, w):
    """Goal pauses, half time and the end. Returns ``(kick_off_after_goal, half_time, game_over)``.

    ``goal_pause_s`` after a goal the team that conceded kicks off; at half time the teams change
    ends (``M_SECOND_HALF``) and the team that did not kick off the first half kicks off; at the
    end of the second half the game is over."""
    mode = match[w, M_MODE]
    ht = fp[F_HALF_TIME]
    time = match[w, M_TIME]
    goal_mode = _flag(mode == GOAL_LEFT) + _flag(mode == GOAL_RIGHT)
    resume = goal_mode * _flag(match[w, M_MODE_TIME] >= fp[F_GOAL_PAUSE])
    over = _flag(time >= 2.0 * ht - 1e-6) * _flag(mode != GAME_OVER)
    half = _flag(time >= ht - 1e-6) * (1.0 - match[w, M_SECOND_HALF]) * (1.0 - over)
    resume = resume * (1.0 - half) * (1.0 - over)
    if resume > 0.0:
        kick_off(players, ball, match, fp, w, -1.0 if mode == GOAL_LEFT else 1.0)
    if half > 0.0:
        match[w, M_SECOND_HALF] = match[w, M_SECOND_HALF] + half
        kick_off(players, ball, match, fp, w, -match[w, M_FIRST_KICK_OFF])
    if over > 0.0:
        start_mode(ball, match, w, GAME_OVER, ball[w, B_X], ball[w, B_Y], fp[F_BALL_RADIUS])
    return resume, half, over


@register_jitable
def _count(events, match, w, e, value):
    events[w, e] += value
    match[w, M_EVENTS + e] += value


@register_jitable
def referee_cycle(players, ball, match, fp, ip, w, toucher, events):
    """One cycle of the referee of world ``w`` after the physics, ``toucher`` the player who
    touched the ball (-1 nobody). Adds this cycle's rule events to ``events[w]`` (the step's
    counts) and to ``match[w, M_EVENTS:]`` (the match's). Returns +1.0 where the left team
    scored, -1.0 the right, else 0.0.

    The clocks advance, the before-kick-off world kicks off, a touch is judged (the taker's
    second touch, the set play taken), possession counts, a pinned ball is held at its spot,
    goals and balls out are restarted, a goal kick plays on once the ball leaves the area, set
    plays are dropped or cleared, then the penalty areas, the fallen players and the clock.
    Rules that cannot act (play on, the ball inside the pitch, nobody near a penalty area or
    lying long) are skipped."""
    r = fp[F_BALL_RADIUS]
    hl = fp[F_HALF_LENGTH]
    mode = match[w, M_MODE]
    special = mode != PLAY_ON
    kicked_off = 0.0
    if special:
        if mode != BEFORE_KICK_OFF and mode != GAME_OVER:
            match[w, M_PLAY_CYCLES] += 1.0
        if mode == BEFORE_KICK_OFF:
            kick_off(players, ball, match, fp, w, match[w, M_FIRST_KICK_OFF])
            kicked_off = 1.0
    else:
        match[w, M_PLAY_CYCLES] += 1.0
    match[w, M_TIME] = match[w, M_PLAY_CYCLES] * DT
    match[w, M_MODE_TIME] += DT
    match[w, M_SINCE_TOUCH] += DT
    match[w, M_CYCLES] += 1.0

    free_kick = 0.0
    if toucher >= 0:
        free_kick = check_double_touch(ball, match, fp, w, toucher)
        register_touch(match, w, -1 if free_kick > 0.0 else toucher)
        special = special or free_kick > 0.0
    # possession: seconds of play with each team the last to touch the ball
    on = _flag(match[w, M_MODE] == PLAY_ON) * DT if special else DT
    match[w, M_POSSESSION_LEFT] += on * _flag(match[w, M_LAST_TEAM] > 0.0)
    match[w, M_POSSESSION_RIGHT] += on * _flag(match[w, M_LAST_TEAM] < 0.0)

    if special and is_pinned(match[w, M_MODE]) * _flag(match[w, M_MODE_TIME] < fp[F_PIN]) > 0.0:
        # the ball is held at a pinned set play's spot
        ball[w, B_X] = ball[w, B_X] * 0.0 + match[w, M_SPOT_X]
        ball[w, B_Y] = ball[w, B_Y] * 0.0 + match[w, M_SPOT_Y]
        ball[w, B_Z] = ball[w, B_Z] * 0.0 + r
        for f in (B_VX, B_VY, B_VZ, B_WX, B_WY):
            ball[w, f] = ball[w, f] * 0.0
    scored = 0.0
    if abs(ball[w, B_X]) - (hl + r) > 0.0 or abs(ball[w, B_Y]) - (fp[F_HALF_WIDTH] + r) > 0.0:
        scored, no_goal, own = check_goal(ball, match, fp, w, in_play(match[w, M_MODE]))
        kick_in, corner, goal_kick = check_out(ball, match, fp, w, in_play(match[w, M_MODE]))  # a goal ends play
        _count(events, match, w, E_GOAL, abs(scored))
        _count(events, match, w, E_NO_GOAL_INDIRECT, no_goal)
        _count(events, match, w, E_NO_GOAL_OWN, own)
        _count(events, match, w, E_KICK_IN, kick_in)
        _count(events, match, w, E_CORNER_KICK, corner + own)
        _count(events, match, w, E_GOAL_KICK, goal_kick + no_goal)
        special = True
    if special:
        mode = match[w, M_MODE]
        if _is_goal_kick(mode) > 0.0 and match[w, M_TAKER] >= 0.0 and _ball_in_an_area(ball, fp, w) == 0.0:
            match[w, M_MODE] = PLAY_ON
            match[w, M_MODE_TIME] = match[w, M_MODE_TIME] * 0.0
        _count(events, match, w, E_DROP_BALL, check_drop_ball(ball, match, fp, w))
        clear_set_play(players, ball, match, fp, w)
    near_area = False
    for p in range(NUM_PLAYERS):
        if abs(players[w, p, P_X]) - (hl - fp[F_PENALTY_DEPTH]) > 0.0:
            near_area = True
    if near_area:
        _count(events, match, w, E_ILLEGAL_DEFENCE, check_illegal_defence(players, fp, ip, w))
    else:
        for p in range(NUM_PLAYERS):
            players[w, p, P_IN_AREA] = players[w, p, P_X] * 0.0  # nobody is near a penalty area
    lying_long = False
    for p in range(NUM_PLAYERS):
        if players[w, p, P_DOWN_TIME] - fp[F_FALLEN_FOUL] > 0.0:
            lying_long = True
    if lying_long:
        _count(events, match, w, E_FALLEN_FOUL, check_fallen(players, ball, fp, w))
    if special or match[w, M_TIME] - (fp[F_HALF_TIME] - 1e-6) > 0.0:
        resume, half, over = check_time(players, ball, match, fp, w)
        kicked_off += resume + half
        _count(events, match, w, E_HALF_TIME, half)
        _count(events, match, w, E_GAME_OVER, over)
    _count(events, match, w, E_KICK_OFF, kicked_off)
    _count(events, match, w, E_FREE_KICK, free_kick)
    return scored


@register_jitable
def reset_world(players, intents, ball, match, fp, w, toss):
    """A new match in world ``w`` (``FullMatchSimulation.reset``): everything zeroed (statistics and
    event counts too), nobody the last toucher or taker, the first kick-off by coin toss (``toss``
    a uniform draw in [0, 1): left at most 0.5), the kick-off formation, BeforeKickOff, and every
    player's intent to stand where it is."""
    for p in range(NUM_PLAYERS):
        for f in range(N_PLAYER_FIELDS):
            players[w, p, f] = 0.0
    for f in range(N_BALL_FIELDS):
        ball[w, f] = 0.0
    for f in range(N_MATCH_FIELDS):
        match[w, f] = 0.0
    ball[w, B_Z] = fp[F_BALL_RADIUS]
    match[w, M_LAST_PLAYER] = -1.0
    match[w, M_TAKER] = -1.0
    match[w, M_FIRST_KICK_OFF] = (1.0 if toss <= 0.5 else -1.0) + 0.0
    kick_off(players, ball, match, fp, w, match[w, M_FIRST_KICK_OFF])
    match[w, M_MODE] = BEFORE_KICK_OFF
    for p in range(NUM_PLAYERS):
        for f in range(N_INTENT_FIELDS):
            intents[w, p, f] = 0.0
        intents[w, p, IT_TX] = players[w, p, P_X]
        intents[w, p, IT_TY] = players[w, p, P_Y]
        intents[w, p, IT_TH] = players[w, p, P_H]
