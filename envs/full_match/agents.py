"""The learning players as kernel code: their actions as intents, action masks, observations, global state.

Ports :mod:`soccerzoo.envs.full_match.actions` and :mod:`soccerzoo.envs.full_match.observations`
onto the batch-first world arrays of :mod:`.layout`, one world ``w`` and one agent ``a`` at a time.
Agent ``a`` plays row ``p = ip[IP_AGENTS + a]``; it sees and acts in its team's frame
(attacking ``+x``; the right team's frame is the world turned by pi). The observation's blocks
are documented in :mod:`soccerzoo.envs.full_match.observations`.

The k nearest teammates and opponents are ordered by squared distance, equal distances by
player index (a stable sort, as ``np.argsort(kind="stable")``), picked by k selection passes
so that nothing is allocated.
"""

from __future__ import annotations

import math

import numpy as np
from numba.extending import register_jitable

from ..engine.humanoid import kick_may_start
from .config import ROLES, SKILLS, TEAM_SIZE
from .observations import RELATIVE_MODES, STATE_SIZE, observation_size, relative_table
from .state import (
    B_VX,
    B_VY,
    B_VZ,
    B_X,
    B_Y,
    B_Z,
    F_BALL_RADIUS,
    F_HALF_GOAL,
    F_HALF_LENGTH,
    F_HALF_TIME,
    F_REACH,
    IP_AGENTS,
    IP_K_NEAREST,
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
    K_MAX_DISTANCE,
    M_MODE,
    M_MODE_TIME,
    M_SCORE_LEFT,
    M_SCORE_RIGHT,
    M_SECOND_HALF,
    M_TIME,
    NUM_MODES,
    NUM_PLAYERS,
    P_DOWN,
    P_H,
    P_KICK_LEFT,
    P_VX,
    P_VY,
    P_X,
    P_Y,
    PP_BACK,
    PP_RUN,
    PP_SIDE,
    PP_TURN_RATE,
    PP_WALK,
    clip,
)
from .team import home, side_sign

__all__ = [
    "NUM_SKILLS",
    "RELATIVE_MODES",
    "STATE_SIZE",
    "observation_size",
    "discrete_intents",
    "continuous_intents",
    "action_mask",
    "observe",
    "global_state",
]

NUM_SKILLS = len(SKILLS)
NUM_RELATIVE = len(RELATIVE_MODES)
# the kick skills (dribble, short pass, long pass, shot) are consecutive skill indices
KICK_SKILL_FIRST = SKILLS.index("dribble")
KICK_SKILL_LAST = SKILLS.index("shoot")
assert KICK_SKILL_LAST - KICK_SKILL_FIRST == 3

# target kinds of the discrete skills (as actions.py)
_SELF, _BALL, _DRIBBLE, _MARK, _FORMATION = range(5)
_KINDS = {"chase_ball": _BALL, "short_pass": _BALL, "long_pass": _BALL, "shoot": _BALL, "dribble": _DRIBBLE,
          "mark": _MARK, "formation": _FORMATION}  # fmt: skip
_MOVE = {SKILLS.index(f"move_{d}"): k * math.pi / 4 for k, d in enumerate(("e", "ne", "n", "nw", "w", "sw", "s", "se"))}

# per skill index: the target kind, the move's offset and heading, and what the skill asks for
SKILL_KIND = np.array([_KINDS.get(n, _SELF) for n in SKILLS], dtype=np.int64)
MOVE_DX = np.array([2.0 * math.cos(_MOVE[k]) if k in _MOVE else 0.0 for k in range(NUM_SKILLS)])
MOVE_DY = np.array([2.0 * math.sin(_MOVE[k]) if k in _MOVE else 0.0 for k in range(NUM_SKILLS)])
MOVE_TH = np.array([_MOVE.get(k, 0.0) for k in range(NUM_SKILLS)])
IS_MOVE = np.array([1 if k in _MOVE else 0 for k in range(NUM_SKILLS)], dtype=np.int64)
SKILL_WALKS = np.array([1 if k in _MOVE or n in ("dribble", "mark", "formation") else 0 for k, n in enumerate(SKILLS)],
                       dtype=np.int64)  # fmt: skip
SKILL_RUNS = np.array([1 if _KINDS.get(n) == _BALL else 0 for n in SKILLS], dtype=np.int64)
SKILL_KICK = np.array([{"short_pass": 1.0, "long_pass": 2.0, "shoot": 3.0}.get(n, 0.0) for n in SKILLS])
SKILL_DRIBBLE = np.array([1.0 if n == "dribble" else 0.0 for n in SKILLS])


# RELATIVE_TABLE[side, mode]: the play mode's team-relative category for side 0 (left) or 1 (right)
RELATIVE_TABLE = np.array([relative_table(True), relative_table(False)], dtype=np.int64)
# ROLE_INDEX[i]: player i's role (0 goalkeeper, 1 defender, 2 midfielder, 3 forward)
ROLE_INDEX = np.array([("goalkeeper", "defender", "midfielder", "forward").index(r) for r in ROLES], dtype=np.int64)


@register_jitable
def _agent(ip, a):
    """Agent ``a``'s row, side (0 left, 1 right), frame sign and heading offset (0 or pi)."""
    p = ip[IP_AGENTS + a]
    side = 0 if p < TEAM_SIZE else 1
    sg = side_sign(side)
    return p, side, sg, (1.0 - sg) * (math.pi / 2)


@register_jitable
def discrete_intents(players, intents, ball, match, fp, ip, pp, w, a, skill):
    """Write the intents of skill ``skill`` (0-15) of agent ``a`` in world ``w``
    (:func:`soccerzoo.envs.full_match.actions.discrete_intents`).

    Targets are computed in the team frame and turned back into the world frame. A kick skill
    also writes its target (nearest teammate beyond 2.5 m, the most advanced within 14 m, the
    goal's far side from the keeper); the others leave ``kick_dir`` and ``kick_dist`` as they
    were (they matter only where ``kick > 0``).
    """
    p, side, sg, dh = _agent(ip, a)
    x = players[w, p, P_X] * sg
    y = players[w, p, P_Y] * sg
    h = players[w, p, P_H] + dh
    bx = ball[w, B_X] * sg
    by = ball[w, B_Y] * sg
    hl = fp[F_HALF_LENGTH]
    kind = SKILL_KIND[skill]
    # goal direction from the ball
    gdx = hl - bx
    gdy = -by
    gd = max(math.sqrt(gdx * gdx + gdy * gdy), 1e-6)
    ux = gdx / gd
    uy = gdy / gd
    if kind == _SELF:
        tx = x + MOVE_DX[skill]
        ty = y + MOVE_DY[skill]
        th = h + (MOVE_TH[skill] - h) if IS_MOVE[skill] else h
    elif kind == _BALL:  # behind the ball on its line to the goal
        tx = bx - 0.2 * ux
        ty = by - 0.2 * uy
        th = math.atan2(uy, ux)
    elif kind == _DRIBBLE:
        tx = bx + ux
        ty = by + uy
        th = math.atan2(uy, ux)
    elif kind == _MARK:  # 1 m goal-side of the nearest opponent (the first among equals)
        o0 = TEAM_SIZE - side * TEAM_SIZE
        mx = players[w, o0, P_X] * sg
        my = players[w, o0, P_Y] * sg
        best = (mx - x) * (mx - x) + (my - y) * (my - y)
        for j in range(o0 + 1, o0 + TEAM_SIZE):
            ox = players[w, j, P_X] * sg
            oy = players[w, j, P_Y] * sg
            d = (ox - x) * (ox - x) + (oy - y) * (oy - y)
            if d < best:
                best, mx, my = d, ox, oy
        mgx = -hl - mx
        mgy = -my
        mg = max(math.sqrt(mgx * mgx + mgy * mgy), 1e-6)
        tx = mx + mgx / mg
        ty = my + mgy / mg
        th = math.atan2(my - y, mx - x)
    else:  # formation: the built-in team's home position, facing the ball
        tx, ty = home(ball, match, fp, side, p - side * TEAM_SIZE, w)
        th = math.atan2(by - y, bx - x)
    intents[w, p, IT_TX] = tx * sg
    intents[w, p, IT_TY] = ty * sg
    intents[w, p, IT_TH] = th - dh
    if SKILL_WALKS[skill]:
        intents[w, p, IT_SPEED] = pp[p, PP_WALK]
    elif SKILL_RUNS[skill]:
        intents[w, p, IT_SPEED] = pp[p, PP_RUN]
    else:
        intents[w, p, IT_SPEED] = 0.0
    intents[w, p, IT_DIRECT] = 0.0
    intents[w, p, IT_DRIBBLE] = SKILL_DRIBBLE[skill]
    kick = SKILL_KICK[skill]
    intents[w, p, IT_KICK] = kick
    if kick == 0.0:  # the kick's direction and distance matter only to a kick
        return

    # kick targets among the own team (the agent included), measured from the ball
    t0 = side * TEAM_SIZE
    near_v = 0.0
    far_v = 0.0
    sx = sy = lx = ly = 0.0
    for j in range(TEAM_SIZE):
        mx = players[w, t0 + j, P_X] * sg
        my = players[w, t0 + j, P_Y] * sg
        rdx = mx - bx
        rdy = my - by
        rd = math.sqrt(rdx * rdx + rdy * rdy)
        eligible = 1.0 if rd > 2.5 and rd < 14.0 else 0.0
        nv = rd + 1e3 * (1.0 - eligible)
        fv = mx + 1e3 * (eligible - 1.0)
        if j == 0 or nv < near_v:
            near_v, sx, sy = nv, mx, my
        if j == 0 or fv > far_v:
            far_v, lx, ly = fv, mx, my
    keeper_y = players[w, TEAM_SIZE, P_Y] if sg > 0 else -players[w, 0, P_Y]
    aim_y = -math.copysign(1.0, keeper_y) * (fp[F_HALF_GOAL] - 0.45)
    short = 1.0 if kick == 1.0 else 0.0
    long_ = 1.0 if kick == 2.0 else 0.0
    shot = 1.0 if kick == 3.0 else 0.0
    kdx = short * (sx - bx) + long_ * (lx + 0.5 - bx) + shot * (hl - bx)
    kdy = short * (sy - by) + long_ * (ly - by) + shot * (aim_y - by)
    intents[w, p, IT_KICK_DIR] = math.atan2(kdy, kdx) + dh
    intents[w, p, IT_KICK_DIST] = math.sqrt(kdx * kdx + kdy * kdy)


@register_jitable
def continuous_intents(players, intents, fp, ip, pp, kt, w, a, forward, side, turn, trigger, direction, power):
    """Write the intents of agent ``a``'s continuous action (six floats in [-1, 1]) in world ``w``:
    body-frame velocity as fractions of the fastest, a kick where ``trigger > 0`` toward
    ``direction * pi`` from the heading, meant to roll ``(power + 1) / 2`` of the short pass's range."""
    p = ip[IP_AGENTS + a]
    intents[w, p, IT_DIRECT] = 1.0
    intents[w, p, IT_FORWARD] = forward * (pp[p, PP_RUN] if forward > 0 else pp[p, PP_BACK])
    intents[w, p, IT_SIDE] = side * pp[p, PP_SIDE]
    intents[w, p, IT_TURN] = turn * pp[p, PP_TURN_RATE]
    intents[w, p, IT_SPEED] = 0.0
    intents[w, p, IT_DRIBBLE] = 0.0
    intents[w, p, IT_KICK] = 1.0 if trigger > 0 else 0.0
    intents[w, p, IT_KICK_DIR] = players[w, p, P_H] + direction * math.pi
    intents[w, p, IT_KICK_DIST] = (power + 1.0) * (0.5 * kt[1, K_MAX_DISTANCE])


@register_jitable
def action_mask(players, ball, fp, ip, w, a, may_kick, low_ball, masks):
    """Write agent ``a``'s action mask into ``masks[w, a, 0:16]`` (1 allowed, 0 not): the ball
    skills (dribble, the passes, the shot) exactly where a kick could start next cycle, as the
    physics decides it: the player standing and not setting up a kick, ``may_kick > 0`` (the
    referee), and the humanoid rule book's
    :func:`~soccerzoo.envs.engine.humanoid.kick_may_start` on the ball (within reach, in front,
    low, slower than 2 m/s); every other skill is always allowed. ``low_ball`` is not used (the
    rule book's height rule decides; it is the same bound)."""
    p = ip[IP_AGENTS + a]
    ready = players[w, p, P_DOWN] <= 0.0 and players[w, p, P_KICK_LEFT] <= 0.0 and may_kick > 0.0
    near = ready and kick_may_start(ball[w, B_X] - players[w, p, P_X], ball[w, B_Y] - players[w, p, P_Y], ball[w, B_Z],
                                    ball[w, B_VX], ball[w, B_VY], ball[w, B_VZ], players[w, p, P_H], fp[F_REACH],
                                    fp[F_BALL_RADIUS])  # fmt: skip
    for s in range(NUM_SKILLS):
        masks[w, a, s] = 1
    for s in range(KICK_SKILL_FIRST, KICK_SKILL_LAST + 1):
        masks[w, a, s] = 1 if near else 0


@register_jitable
def observe(players, ball, match, fp, ip, w, a, out):
    """Write agent ``a``'s observation in world ``w`` into ``out[w, a, 0:observation_size(k)]``
    (``k = ip[IP_K_NEAREST]``), each value clipped to [-1, 1]; the blocks are those of
    :mod:`soccerzoo.envs.full_match.observations`."""
    p, side, sg, dh = _agent(ip, a)
    k = ip[IP_K_NEAREST]
    x = players[w, p, P_X] * sg
    y = players[w, p, P_Y] * sg
    h = players[w, p, P_H] + dh
    cos_h = math.cos(h)
    sin_h = math.sin(h)
    bx = ball[w, B_X] * sg
    by = ball[w, B_Y] * sg
    rbx = bx - x
    rby = by - y
    # self
    out[w, a, 0] = clip(x / 15.0, -1.0, 1.0)
    out[w, a, 1] = clip(y / 10.0, -1.0, 1.0)
    out[w, a, 2] = clip(cos_h, -1.0, 1.0)
    out[w, a, 3] = clip(sin_h, -1.0, 1.0)
    out[w, a, 4] = clip(players[w, p, P_VX] * sg / 1.5, -1.0, 1.0)
    out[w, a, 5] = clip(players[w, p, P_VY] * sg / 1.5, -1.0, 1.0)
    out[w, a, 6] = 1.0 if players[w, p, P_DOWN] <= 0.0 else 0.0
    out[w, a, 7] = 1.0 if players[w, p, P_KICK_LEFT] > 0.0 else 0.0
    # ball
    reach = fp[F_REACH]
    # the rule book's kick condition on the ball (the mask's, without the player's own state)
    kickable = kick_may_start(ball[w, B_X] - players[w, p, P_X], ball[w, B_Y] - players[w, p, P_Y], ball[w, B_Z],
                              ball[w, B_VX], ball[w, B_VY], ball[w, B_VZ], players[w, p, P_H], reach,
                              fp[F_BALL_RADIUS])  # fmt: skip
    out[w, a, 8] = clip(rbx / 30.0, -1.0, 1.0)
    out[w, a, 9] = clip(rby / 20.0, -1.0, 1.0)
    out[w, a, 10] = clip(bx / 15.0, -1.0, 1.0)
    out[w, a, 11] = clip(by / 10.0, -1.0, 1.0)
    out[w, a, 12] = clip(ball[w, B_Z] * 0.5, -1.0, 1.0)
    out[w, a, 13] = clip(ball[w, B_VX] * sg / 15.0, -1.0, 1.0)
    out[w, a, 14] = clip(ball[w, B_VY] * sg / 15.0, -1.0, 1.0)
    out[w, a, 15] = 1.0 if kickable else 0.0
    # the k nearest teammates (itself left out), then opponents: k passes, each taking the
    # smallest (squared distance, index) after the previous pass's
    col = 16
    for group in range(2):
        g0 = side * TEAM_SIZE if group == 0 else TEAM_SIZE - side * TEAM_SIZE
        prev_d = -1.0
        prev_j = -1
        for n in range(k):
            best_j = -1
            best_d = 0.0
            best_dx = 0.0
            best_dy = 0.0
            for j in range(g0, g0 + TEAM_SIZE):
                if j == p:
                    continue
                dx = players[w, j, P_X] * sg - x
                dy = players[w, j, P_Y] * sg - y
                d = dx * dx + dy * dy
                if (d > prev_d or (d == prev_d and j > prev_j)) and (best_j < 0 or d < best_d):
                    best_j, best_d, best_dx, best_dy = j, d, dx, dy
            prev_d = best_d
            prev_j = best_j
            out[w, a, col + 3 * n] = clip(best_dx / 30.0, -1.0, 1.0)
            out[w, a, col + 3 * n + 1] = clip(best_dy / 20.0, -1.0, 1.0)
            out[w, a, col + 3 * n + 2] = 1.0 if players[w, best_j, P_DOWN] <= 0.0 else 0.0
        col += 3 * k
    # play mode, team-relative one-hot
    rel = RELATIVE_TABLE[side, int(match[w, M_MODE])]
    for i in range(NUM_RELATIVE):
        out[w, a, col + i] = 1.0 if i == rel else 0.0
    col += NUM_RELATIVE
    # time and score
    full = 2.0 * fp[F_HALF_TIME]
    ours = match[w, M_SCORE_LEFT] if sg > 0 else match[w, M_SCORE_RIGHT]
    theirs = match[w, M_SCORE_RIGHT] if sg > 0 else match[w, M_SCORE_LEFT]
    out[w, a, col] = clip(match[w, M_TIME] / full, -1.0, 1.0)
    out[w, a, col + 1] = clip(match[w, M_SECOND_HALF], -1.0, 1.0)
    out[w, a, col + 2] = clip(match[w, M_MODE_TIME] / 15.0, -1.0, 1.0)  # the reference's clamp at 1 is this clip
    out[w, a, col + 3] = clip(ours / 5.0, -1.0, 1.0)
    out[w, a, col + 4] = clip(theirs / 5.0, -1.0, 1.0)
    out[w, a, col + 5] = clip((ours - theirs) / 5.0, -1.0, 1.0)
    # role one-hot and number
    i = p - side * TEAM_SIZE
    for r in range(4):
        out[w, a, col + 6 + r] = 1.0 if r == ROLE_INDEX[i] else 0.0
    out[w, a, col + 10] = i / 10.0


@register_jitable
def global_state(players, ball, match, fp, w, out):
    """Write world ``w``'s global state (simulation frame) into ``out[w, 0:STATE_SIZE]``, clipped to
    [-1, 1]: the ball (6), per player x, y, cos and sin of the heading, velocity, standing (7 x 22),
    the play mode one-hot (21), match time, second half, the two scores."""
    out[w, 0] = clip(ball[w, B_X] / 15.0, -1.0, 1.0)
    out[w, 1] = clip(ball[w, B_Y] / 10.0, -1.0, 1.0)
    out[w, 2] = clip(ball[w, B_Z] * 0.5, -1.0, 1.0)
    out[w, 3] = clip(ball[w, B_VX] / 15.0, -1.0, 1.0)
    out[w, 4] = clip(ball[w, B_VY] / 15.0, -1.0, 1.0)
    out[w, 5] = clip(ball[w, B_VZ] / 15.0, -1.0, 1.0)
    for p in range(NUM_PLAYERS):
        c = 6 + 7 * p
        h = players[w, p, P_H]
        out[w, c] = clip(players[w, p, P_X] / 15.0, -1.0, 1.0)
        out[w, c + 1] = clip(players[w, p, P_Y] / 10.0, -1.0, 1.0)
        out[w, c + 2] = clip(math.cos(h), -1.0, 1.0)
        out[w, c + 3] = clip(math.sin(h), -1.0, 1.0)
        out[w, c + 4] = clip(players[w, p, P_VX] / 1.5, -1.0, 1.0)
        out[w, c + 5] = clip(players[w, p, P_VY] / 1.5, -1.0, 1.0)
        out[w, c + 6] = 1.0 if players[w, p, P_DOWN] <= 0.0 else 0.0
    c = 6 + 7 * NUM_PLAYERS
    mode = int(match[w, M_MODE])
    for m in range(NUM_MODES):
        out[w, c + m] = 1.0 if m == mode else 0.0
    c += NUM_MODES
    out[w, c] = clip(match[w, M_TIME] / (2.0 * fp[F_HALF_TIME]), -1.0, 1.0)
    out[w, c + 1] = clip(match[w, M_SECOND_HALF], -1.0, 1.0)
    out[w, c + 2] = clip(match[w, M_SCORE_LEFT] / 5.0, -1.0, 1.0)
    out[w, c + 3] = clip(match[w, M_SCORE_RIGHT] / 5.0, -1.0, 1.0)
