"""Agents' actions as player intents: the discrete skill set and the continuous command.

Both work in the agent's team frame (attacking ``+x``) and write the same
:class:`~.state.Intents` the built-in team produces, for the learning players' rows only.

Discrete skills (``SKILLS`` in :mod:`.config`): ``idle`` stands still; ``move_<dir>`` walks
2 m toward one of 8 compass directions of the team frame (``e`` is toward the opponent
goal); ``chase_ball`` goes behind the ball on its line to the goal; ``dribble`` walks at the
goal with the ball at the feet (slower); ``short_pass`` passes along the ground to the
nearest teammate more than 2.5 m away; ``long_pass`` lofts the ball to the most advanced
teammate within 14 m; ``shoot`` shoots at the far side of the goal from the keeper;
``mark`` stands 1 m goal-side of the nearest opponent; ``formation`` walks to the home
position the built-in team would take. Kick skills start when the ball is within reach
(the action masks say when); otherwise the player walks to the ball first.

Continuous, 6 floats in [-1, 1]: forward, sideways and turning velocity as fractions of the
player's fastest (run speed forward, walk back and side speed, turn rate); a kick trigger
(kicks where > 0 and the ball is within reach); the kick's direction relative to the
heading (times pi); its power (-1..1 maps to a roll of 0..14 m, along the ground).
"""

from __future__ import annotations

import math
from typing import Any

from ..engine.backend import ArrayOps
from .config import SKILLS, TEAM_SIZE, FullMatchConfig
from .physics import KickTable, PlayerParams
from .state import Intents, MatchState
from .team import BuiltinTeam

__all__ = ["NUM_SKILLS", "CONTINUOUS_SIZE", "discrete_intents", "continuous_intents", "action_masks", "KICK_SKILLS"]

Array = Any
NUM_SKILLS = len(SKILLS)
CONTINUOUS_SIZE = 6
KICK_SKILLS = tuple(SKILLS.index(n) for n in ("dribble", "short_pass", "long_pass", "shoot"))
assert tuple(range(KICK_SKILLS[0], KICK_SKILLS[0] + 4)) == KICK_SKILLS, "the kick skills must be consecutive"
_MOVE = {SKILLS.index(f"move_{d}"): k * math.pi / 4 for k, d in enumerate(("e", "ne", "n", "nw", "w", "sw", "s", "se"))}


class AgentFrames:
    """The learning players' rows, their team-frame signs (``sign`` ``(A, 1)``: +1 left, -1
    right) and the skills' lookup tables (per skill index: target kind, speed, kick, ...)."""

    def __init__(self, ops: ArrayOps, rows: list[int]):
        self.rows = rows
        self.index = ops.asarray(rows).reshape(len(rows), 1)
        self.sign = ops.asarray([1.0 if r < TEAM_SIZE else -1.0 for r in rows]).reshape(len(rows), 1)
        self.offset = (1.0 - self.sign) * (math.pi / 2)  # heading offset: 0 left, pi right
        self.sides = any(r < TEAM_SIZE for r in rows), any(r >= TEAM_SIZE for r in rows)  # has left, right rows

        def table(f: Any, dtype: Any = None) -> Array:
            return ops.asarray([f(name, k) for k, name in enumerate(SKILLS)], dtype=dtype)

        kinds = {"chase_ball": _BALL, "short_pass": _BALL, "long_pass": _BALL, "shoot": _BALL, "dribble": _DRIBBLE,
                 "mark": _MARK, "formation": _FORMATION}  # fmt: skip
        self.kind = table(lambda n, k: kinds.get(n, _SELF), ops.xp.int64)
        self.move_dx = table(lambda n, k: 2.0 * math.cos(_MOVE[k]) if k in _MOVE else 0.0)
        self.move_dy = table(lambda n, k: 2.0 * math.sin(_MOVE[k]) if k in _MOVE else 0.0)
        self.move_th = table(lambda n, k: _MOVE.get(k, 0.0))
        self.is_move = table(lambda n, k: 1.0 if k in _MOVE else 0.0)
        self.walks = table(lambda n, k: 1.0 if k in _MOVE or n in ("dribble", "mark", "formation") else 0.0)
        self.runs = table(lambda n, k: 1.0 if kinds.get(n) == _BALL else 0.0)
        self.kick = table(lambda n, k: {"short_pass": 1.0, "long_pass": 2.0, "shoot": 3.0}.get(n, 0.0))
        self.dribble = table(lambda n, k: 1.0 if n == "dribble" else 0.0)


# target kinds of the discrete skills
_SELF, _BALL, _DRIBBLE, _MARK, _FORMATION = range(5)


def action_masks(
    ops: ArrayOps, s: MatchState, rows: list[int], may_kick: Array, reach: float, low_ball: float
) -> Array:
    """``(A, NUM_SKILLS, B)`` 0/1: the kick skills need the ball within reach in front of the
    player and lower than ``low_ball``, the player standing and free, and the right to kick."""
    dbx, dby = s.bx - s.x[rows], s.by - s.y[rows]
    h = s.h[rows]
    near = ops.to_float(dbx * dbx + dby * dby <= reach * reach) * ops.to_float(s.down[rows] <= 0.0)
    near = near * ops.to_float(dbx * ops.cos(h) + dby * ops.sin(h) > 0.0)  # in front of the body
    near = near * ops.to_float(s.kick_left[rows] <= 0.0) * may_kick[rows] * ops.to_float(s.bz < low_ball)
    mask = ops.full((len(rows), NUM_SKILLS, s.bx.shape[0]), 1.0)
    mask[:, KICK_SKILLS[0] : KICK_SKILLS[-1] + 1] = near[:, None]  # the kick skills are consecutive
    return mask


def discrete_intents(
    ops: ArrayOps, s: MatchState, fr: AgentFrames, skill: Array, teams: tuple[BuiltinTeam, BuiltinTeam],
    pp: PlayerParams, cfg: FullMatchConfig, out: Intents,
) -> None:  # fmt: skip
    """Write the intents of skills ``skill`` ``(A, B)`` (ints) of the learning players into ``out``.

    Each skill is a target kind (stay or move, the ball, dribble, mark, formation) looked up in
    :class:`AgentFrames`' tables; a kind's target is computed only where some agent uses it.
    """
    rows, sg, dh = fr.rows, fr.sign, fr.offset
    pitch = cfg.pitch
    x, y = s.x[rows] * sg, s.y[rows] * sg
    h = s.h[rows] + dh
    bx, by = s.bx * sg, s.by * sg
    walk, run = pp.walk_speed[rows], pp.run_speed[rows]
    kind = fr.kind[skill]
    # goal direction from the ball, and the point behind the ball on that line
    gdx, gdy = pitch.half_length - bx, -by
    gd = ops.clamp_min(ops.sqrt(gdx * gdx + gdy * gdy), 1e-6)
    ux, uy = gdx / gd, gdy / gd
    ball_heading = ops.atan2(uy, ux) + 0.0 * x
    is_move = fr.is_move[skill]
    targets_x = [x + fr.move_dx[skill], bx - 0.2 * ux + 0.0 * x, bx + ux + 0.0 * x, x, x]
    targets_y = [y + fr.move_dy[skill], by - 0.2 * uy + 0.0 * y, by + uy + 0.0 * y, y, y]
    headings = [h + is_move * (fr.move_th[skill] - h), ball_heading, ball_heading, h, h]

    left = sg[:, :, None] > 0  # (A, 1, 1)
    opp_x = opp_y = None
    if ops.any_positive(ops.to_float(kind == _MARK)):
        opp_x = ops.where(left, s.x[TEAM_SIZE:][None], -s.x[:TEAM_SIZE][None])  # (A, 11, B)
        opp_y = ops.where(left, s.y[TEAM_SIZE:][None], -s.y[:TEAM_SIZE][None])
        odx, ody = opp_x - x[:, None], opp_y - y[:, None]
        nearest = (odx * odx + ody * ody).argmin(1)[:, None]
        mx = ops.take_along(opp_x, nearest, 1)[:, 0]
        my = ops.take_along(opp_y, nearest, 1)[:, 0]
        mgx, mgy = -pitch.half_length - mx, -my
        mg = ops.clamp_min(ops.sqrt(mgx * mgx + mgy * mgy), 1e-6)
        targets_x[_MARK], targets_y[_MARK] = mx + mgx / mg, my + mgy / mg
        headings[_MARK] = ops.atan2(my - y, mx - x)
    if ops.any_positive(ops.to_float(kind == _FORMATION)):
        # both teams' home positions (team frames), stacked as the 22 players, then the agents' rows
        homes = [team.home(s) if used else (s.x[:TEAM_SIZE] * 0.0,) * 2 for team, used in zip(teams, fr.sides)]
        targets_x[_FORMATION] = ops.concat([homes[0][0], homes[1][0]], 0)[rows]
        targets_y[_FORMATION] = ops.concat([homes[0][1], homes[1][1]], 0)[rows]
        headings[_FORMATION] = ops.atan2(by - y, bx - x)
    pick = kind[None]
    out.tx[rows] = ops.take_along(ops.stack(targets_x, 0), pick, 0)[0] * sg
    out.ty[rows] = ops.take_along(ops.stack(targets_y, 0), pick, 0)[0] * sg
    out.th[rows] = ops.take_along(ops.stack(headings, 0), pick, 0)[0] - dh
    out.speed[rows] = walk * fr.walks[skill] + run * fr.runs[skill]
    out.direct[rows] = 0.0
    out.dribble[rows] = fr.dribble[skill]
    kick = fr.kick[skill]
    out.kick[rows] = kick
    if not ops.any_positive(kick):
        return
    # kick targets: the nearest teammate beyond 2.5 m (short pass), the most advanced within
    # 14 m (long pass), the goal's far side from the keeper (shot)
    team_x = ops.where(left, s.x[:TEAM_SIZE][None], -s.x[TEAM_SIZE:][None])  # (A, 11, B)
    team_y = ops.where(left, s.y[:TEAM_SIZE][None], -s.y[TEAM_SIZE:][None])
    rdx, rdy = team_x - bx[:, None], team_y - by[:, None]
    rd = ops.sqrt(rdx * rdx + rdy * rdy)  # (A, 11, B) from the ball
    eligible = ops.to_float(rd > 2.5) * ops.to_float(rd < 14.0)
    near_mate = (rd + 1e3 * (1.0 - eligible)).argmin(1)[:, None]  # (A, 1, B)
    far_mate = (team_x + 1e3 * (eligible - 1.0)).argmax(1)[:, None]
    sx = ops.take_along(team_x, near_mate, 1)[:, 0]
    sy = ops.take_along(team_y, near_mate, 1)[:, 0]
    lx = ops.take_along(team_x, far_mate, 1)[:, 0]
    ly = ops.take_along(team_y, far_mate, 1)[:, 0]
    keeper_y = ops.where(sg > 0, s.y[TEAM_SIZE], -s.y[0])
    aim_y = -ops.unit_sign(keeper_y) * (pitch.half_goal - 0.45)
    short, long_, shot = (ops.to_float(kick == code) for code in (1.0, 2.0, 3.0))
    kdx = short * (sx - bx) + long_ * (lx + 0.5 - bx) + shot * (pitch.half_length - bx)
    kdy = short * (sy - by) + long_ * (ly - by) + shot * (aim_y - by)
    out.kick_dir[rows] = ops.atan2(kdy, kdx) + dh
    out.kick_dist[rows] = ops.sqrt(kdx * kdx + kdy * kdy)


def continuous_intents(ops: ArrayOps, s: MatchState, fr: AgentFrames, action: Array, pp: PlayerParams,
                       kt: KickTable, out: Intents) -> None:  # fmt: skip
    """Write the intents of continuous actions ``action`` ``(A, 6, B)`` into ``out``."""
    rows = fr.rows
    fwd = action[:, 0]
    out.direct[rows] = 1.0
    out.forward[rows] = fwd * ops.where(fwd > 0, pp.run_speed[rows], pp.back_speed[rows])
    out.side[rows] = action[:, 1] * pp.side_speed[rows]
    out.turn[rows] = action[:, 2] * pp.turn_rate[rows]
    out.speed[rows] = 0.0
    out.dribble[rows] = 0.0
    out.kick[rows] = ops.positive(action[:, 3])
    out.kick_dir[rows] = s.h[rows] + action[:, 4] * math.pi
    out.kick_dist[rows] = (action[:, 5] + 1.0) * (0.5 * float(kt.max_distance[1]))
