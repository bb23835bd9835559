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

from ..core.backend import ArrayOps
from .config import SKILLS, TEAM_SIZE, FullMatchConfig
from .physics import KickTable, PlayerParams
from .state import Intents, MatchState
from .team import BuiltinTeam

__all__ = ["NUM_SKILLS", "CONTINUOUS_SIZE", "discrete_intents", "continuous_intents", "action_masks", "KICK_SKILLS"]

Array = Any
NUM_SKILLS = len(SKILLS)
CONTINUOUS_SIZE = 6
KICK_SKILLS = tuple(SKILLS.index(n) for n in ("dribble", "short_pass", "long_pass", "shoot"))
_MOVE = {SKILLS.index(f"move_{d}"): k * math.pi / 4 for k, d in enumerate(("e", "ne", "n", "nw", "w", "sw", "s", "se"))}


class AgentFrames:
    """Team-frame signs of the learning players' rows: ``sign`` ``(A, 1)`` is +1 left, -1 right."""

    def __init__(self, ops: ArrayOps, rows: list[int]):
        self.rows = rows
        self.index = ops.asarray(rows).reshape(len(rows), 1)
        self.sign = ops.asarray([1.0 if r < TEAM_SIZE else -1.0 for r in rows]).reshape(len(rows), 1)
        self.offset = (1.0 - self.sign) * (math.pi / 2)  # heading offset: 0 left, pi right


def action_masks(ops: ArrayOps, s: MatchState, rows: list[int], may_kick: Array, reach: float) -> Array:
    """``(A, NUM_SKILLS, B)`` 0/1: the kick skills need the ball within reach and the right to kick."""
    dbx, dby = s.bx - s.x[rows], s.by - s.y[rows]
    near = ops.to_float(dbx * dbx + dby * dby <= reach * reach) * ops.to_float(s.down[rows] <= 0.0)
    near = near * ops.to_float(s.kick_left[rows] <= 0.0) * may_kick[rows]
    mask = ops.full((len(rows), NUM_SKILLS, s.bx.shape[0]), 1.0)
    for k in KICK_SKILLS:
        mask[:, k] = near
    return mask


def discrete_intents(
    ops: ArrayOps, s: MatchState, fr: AgentFrames, skill: Array, teams: tuple[BuiltinTeam, BuiltinTeam],
    pp: PlayerParams, cfg: FullMatchConfig, out: Intents,
) -> None:  # fmt: skip
    """Write the intents of skills ``skill`` ``(A, B)`` (ints) of the learning players into ``out``."""
    rows, sg, dh = fr.rows, fr.sign, fr.offset
    pitch = cfg.pitch
    x, y = s.x[rows] * sg, s.y[rows] * sg
    bx, by = s.bx * sg, s.by * sg
    walk, run = pp.walk_speed[rows], pp.run_speed[rows]
    is_ = [ops.to_float(skill == k) for k in range(NUM_SKILLS)]
    # goal direction and the point behind the ball
    gdx, gdy = pitch.half_length - bx, -by
    gd = ops.clamp_min(ops.sqrt(gdx * gdx + gdy * gdy), 1e-6)
    ux, uy = gdx / gd, gdy / gd
    tx, ty, th = ops.copy(x), ops.copy(y), s.h[rows] + dh
    speed = walk * 0.0
    for k, angle in _MOVE.items():
        tx = tx + is_[k] * 2.0 * math.cos(angle)
        ty = ty + is_[k] * 2.0 * math.sin(angle)
        th = th + is_[k] * (angle - th)
        speed = speed + is_[k] * walk
    chase = is_[SKILLS.index("chase_ball")]
    dribble = is_[SKILLS.index("dribble")]
    kicks = is_[SKILLS.index("short_pass")] + is_[SKILLS.index("long_pass")] + is_[SKILLS.index("shoot")]
    to_ball = chase + kicks  # a kick skill walks to the ball until it is within reach
    ball_heading = ops.atan2(uy, ux)
    tx = tx + to_ball * (bx - 0.2 * ux - tx) + dribble * (bx + ux - tx)
    ty = ty + to_ball * (by - 0.2 * uy - ty) + dribble * (by + uy - ty)
    th = th + (to_ball + dribble) * (ball_heading - th)
    speed = speed + to_ball * run + dribble * walk

    # teammates and opponents in the team frame, per agent
    left = sg[:, :, None] > 0  # (A, 1, 1)
    team_x = ops.where(left, s.x[:TEAM_SIZE][None], -s.x[TEAM_SIZE:][None])  # (A, 11, B)
    team_y = ops.where(left, s.y[:TEAM_SIZE][None], -s.y[TEAM_SIZE:][None])
    opp_x = ops.where(left, s.x[TEAM_SIZE:][None], -s.x[:TEAM_SIZE][None])
    opp_y = ops.where(left, s.y[TEAM_SIZE:][None], -s.y[:TEAM_SIZE][None])
    rdx, rdy = team_x - bx, team_y - by
    rd = ops.sqrt(rdx * rdx + rdy * rdy)  # (A, 11, B) from the ball
    eligible = ops.to_float(rd > 2.5) * ops.to_float(rd < 14.0)
    near_mate = (rd + 1e3 * (1.0 - eligible)).argmin(1)[:, None]  # (A, 1, B)
    far_mate = (team_x + 1e3 * (eligible - 1.0)).argmax(1)[:, None]
    sx = ops.take_along(team_x, near_mate, 1)[:, 0]
    sy = ops.take_along(team_y, near_mate, 1)[:, 0]
    lx = ops.take_along(team_x, far_mate, 1)[:, 0]
    ly = ops.take_along(team_y, far_mate, 1)[:, 0]
    keeper_y = opp_y[:, 0]
    aim_y = -ops.unit_sign(keeper_y) * (pitch.half_goal - 0.45)
    short, long_, shot = is_[SKILLS.index("short_pass")], is_[SKILLS.index("long_pass")], is_[SKILLS.index("shoot")]
    kdx = short * (sx - bx) + long_ * (lx + 0.5 - bx) + shot * (pitch.half_length - bx)
    kdy = short * (sy - by) + long_ * (ly - by) + shot * (aim_y - by)
    kdist = ops.sqrt(kdx * kdx + kdy * kdy)

    # mark: goal-side of the nearest opponent; formation: the built-in team's home position
    odx, ody = opp_x - x[:, None], opp_y - y[:, None]
    nearest = (odx * odx + ody * ody).argmin(1)[:, None]
    mx = ops.take_along(opp_x, nearest, 1)[:, 0]
    my = ops.take_along(opp_y, nearest, 1)[:, 0]
    mgx, mgy = -pitch.half_length - mx, -my
    mg = ops.clamp_min(ops.sqrt(mgx * mgx + mgy * mgy), 1e-6)
    mark = is_[SKILLS.index("mark")]
    tx = tx + mark * (mx + mgx / mg - tx)
    ty = ty + mark * (my + mgy / mg - ty)
    th = th + mark * (ops.atan2(my - y, mx - x) - th)
    speed = speed + mark * walk
    form = is_[SKILLS.index("formation")]
    if ops.any_positive(form):
        hx, hy = ops.zeros(x.shape), ops.zeros(x.shape)
        for i, r in enumerate(rows):
            team = teams[0] if r < TEAM_SIZE else teams[1]
            px, py = team.home(s)
            hx[i], hy[i] = px[r % TEAM_SIZE], py[r % TEAM_SIZE]
        tx = tx + form * (hx - tx)
        ty = ty + form * (hy - ty)
        th = th + form * (ops.atan2(by - y, bx - x) - th)
        speed = speed + form * walk

    out.tx[rows] = tx * sg
    out.ty[rows] = ty * sg
    out.th[rows] = th - dh
    out.speed[rows] = speed
    out.direct[rows] = 0.0
    out.dribble[rows] = dribble
    out.kick[rows] = short + long_ * 2.0 + shot * 3.0
    out.kick_dir[rows] = ops.atan2(kdy, kdx) + dh
    out.kick_dist[rows] = kdist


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
