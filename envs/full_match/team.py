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

Everything is computed in the team's frame (attacking ``+x``) over all worlds at once. The
decisions are :class:`~.state.Intents`, the same interface the learning agents' actions are
translated into, so any player can be handed to a policy at any moment (set plays in a later
SoccerZoo version replace the intents of the players in a play).
"""

from __future__ import annotations

import math
from typing import Any

from ..engine.backend import ArrayOps
from ..engine.league import in_penalty_area
from .config import FORMATION, KICK_OFF_FORMATION, TEAM_SIZE, FullMatchConfig, PlayMode, TeamLevel
from .physics import PlayerParams
from .referee import RuleTables
from .state import Intents, MatchState

__all__ = ["BuiltinTeam", "team_frame", "min_along"]

Array = Any
_CORNER_KICK_LEFT = int(PlayMode.CORNER_KICK_LEFT)
_CORNER_KICK_RIGHT = int(PlayMode.CORNER_KICK_RIGHT)
_GOAL_KICK_LEFT = int(PlayMode.GOAL_KICK_LEFT)
_GOAL_KICK_RIGHT = int(PlayMode.GOAL_KICK_RIGHT)
_PLAY_ON = int(PlayMode.PLAY_ON)
SHORT_PASS_MAX = 8.0  # m: passes up to this long go along the ground
PASS_MAX = 14.0
FREE_OF_OPPONENTS = 2.0  # m: a pass receiver with no opponent this close is free
PRESSURE = 1.5  # m: an opponent this close to the carrier makes it clear the ball instead of dribbling


def team_frame(side: int) -> tuple[float, float]:
    """``(sign, heading offset)`` that turn the simulation frame into a team's (left: identity)."""
    return (1.0, 0.0) if side > 0 else (-1.0, math.pi)


class BuiltinTeam:
    """Decisions of one side's built-in players (see the module docs)."""

    def __init__(
        self, ops: ArrayOps, side: int, level: TeamLevel, pp: PlayerParams, cfg: FullMatchConfig,
        learning: tuple[int, ...] = (),
    ):  # fmt: skip
        self.ops, self.side, self.level, self.cfg = ops, side, level, cfg
        rows = slice(0, TEAM_SIZE) if side > 0 else slice(TEAM_SIZE, 2 * TEAM_SIZE)
        self.rows = rows
        self.them = slice(TEAM_SIZE, 2 * TEAM_SIZE) if side > 0 else slice(0, TEAM_SIZE)
        self.walk = pp.walk_speed[rows]
        self.run = pp.run_speed[rows]
        self.get_up_time = pp.get_up_time[rows]
        col = (TEAM_SIZE, 1)
        self.form_x = ops.asarray([x for x, _ in FORMATION]).reshape(col)
        self.form_y = ops.asarray([y for _, y in FORMATION]).reshape(col)
        self.kick_off_x = ops.asarray([x for x, _ in KICK_OFF_FORMATION]).reshape(col)
        self.kick_off_y = ops.asarray([y for _, y in KICK_OFF_FORMATION]).reshape(col)
        self.goalie_row = ops.asarray([1.0] + [0.0] * (TEAM_SIZE - 1)).reshape(col)
        self.defender_row = ops.asarray([0.0] + [1.0] * 4 + [0.0] * 6).reshape(col)
        self.forward_row = ops.asarray([0.0] * 8 + [1.0] * 3).reshape(col)
        self.index = ops.asarray(list(range(TEAM_SIZE))).reshape(col)
        # the side's learning players (their intents are the agents'): never picked to chase
        self.learning_row = ops.asarray([1.0 if p in learning else 0.0 for p in range(rows.start, rows.stop)]).reshape(
            col
        )
        # set plays (setplays.executor) in progress: ``reserved`` (11, B) marks the players in a
        # play (never picked to chase), ``hands_off`` (B,) the worlds where a play of this side
        # handles the ball (nobody else chases it or takes the set piece); None: no plays
        self.reserved: Array | None = None
        self.hands_off: Array | None = None

    def home(self, s: MatchState) -> tuple[Array, Array]:
        """Team-frame home positions ``(11, B)``: the formation shifted with the ball, forwards
        pushed toward the end line while the team has the ball, the keeper across from it."""
        ops, pitch = self.ops, self.cfg.pitch
        sg, _ = team_frame(self.side)
        bx, by = s.bx * sg, s.by * sg
        possession = ops.to_float(s.last_team * sg > 0)
        shift = ops.clip(bx, -10.0, 10.0) * 0.5 + 2.0
        home_x = ops.clip(self.form_x + shift * (1.0 - self.goalie_row), -14.0, 13.0)
        home_y = ops.clip(self.form_y + by * 0.25, -9.0, 9.0)
        push = self.forward_row * possession
        home_x = home_x + push * (ops.maximum(home_x, ops.clamp_max(bx + 3.0, 12.0)) - home_x)
        keeper_y = ops.clip(by * 0.35, -0.9, 0.9)
        home_x = home_x * (1.0 - self.goalie_row) + (-pitch.half_length + 0.5) * self.goalie_row
        home_y = home_y * (1.0 - self.goalie_row) + keeper_y * self.goalie_row
        return home_x, home_y

    def decide(self, s: MatchState, t: RuleTables, out: Intents) -> Array:
        """Write this side's intents into ``out`` (rows of the side). Returns the goalkeeper's
        dive ``(B,)``: the sideways jump (team frame, m) of a keeper that dives now, else 0."""
        ops, cfg, lv = self.ops, self.cfg, self.level
        sg, dh = team_frame(self.side)
        pitch = cfg.pitch
        rows, them = self.rows, self.them
        ux, uy = s.x[rows] * sg, s.y[rows] * sg
        ox, oy = s.x[them] * sg, s.y[them] * sg
        bx, by = s.bx * sg, s.by * sg
        bvx, bvy = s.bvx * sg, s.bvy * sg
        standing = ops.to_float(s.down[rows] <= 0.0)
        mode_team = t.mode_team[s.mode] * sg  # +1 ours, -1 theirs
        set_play = t.is_set_play[s.mode]
        ours = set_play * ops.to_float(mode_team > 0)
        theirs = set_play * ops.to_float(mode_team < 0)
        paused = 1.0 - t.in_play[s.mode]  # before kick-off, goal, game over
        indirect = t.is_indirect[s.mode] * ours
        corner = (ops.to_float(s.mode == _CORNER_KICK_LEFT) + ops.to_float(s.mode == _CORNER_KICK_RIGHT)) * ours
        goal_kick = (ops.to_float(s.mode == _GOAL_KICK_LEFT) + ops.to_float(s.mode == _GOAL_KICK_RIGHT)) * ours
        possession = ops.to_float(s.last_team * sg > 0)

        home_x, home_y = self.home(s)

        # the chasers: nearest standing players to the ball (the keeper only in its own area)
        dbx, dby = bx - ux, by - uy
        dist = ops.sqrt(dbx * dbx + dby * dby)
        own_area = ops.to_float(in_penalty_area(bx, by, pitch, -1.0))
        # the set-play taker leaves the ball to the others (a second touch would be a foul)
        taker = ops.to_float(self.index + rows.start == s.taker) * ops.to_float(s.mode == _PLAY_ON)
        cost = dist + 1e3 * (1.0 - standing) + 1e3 * self.goalie_row * (1.0 - own_area) + 1e3 * taker
        cost = cost + 1e3 * self.learning_row
        if self.reserved is not None:
            cost = cost + 1e3 * self.reserved
            paused_or_played = ops.clamp_max(paused + self.hands_off, 1.0)
        else:
            paused_or_played = paused
        first = cost.argmin(0)
        is_first = ops.to_float(self.index == first)
        second = (cost + 1e4 * is_first).argmin(0)
        is_second = ops.to_float(self.index == second) * float(lv.supporters) * (1.0 - ours)

        # PositionBallGoal: behind the ball on the line to the goal, toward the predicted ball
        moving = ops.to_float(bvx * bvx + bvy * bvy > 1.0)
        px = ops.clip(bx + bvx * 0.5 * moving, -pitch.half_length, pitch.half_length)
        py = ops.clip(by + bvy * 0.5 * moving, -pitch.half_width, pitch.half_width)
        gx, gy = pitch.half_length, 0.0
        to_goal_x, to_goal_y = gx - px, gy - py
        to_goal = ops.clamp_min(ops.sqrt(to_goal_x * to_goal_x + to_goal_y * to_goal_y), 1e-6)
        dirx, diry = to_goal_x / to_goal, to_goal_y / to_goal
        chase_x, chase_y = px - 0.2 * dirx, py - 0.2 * diry
        ball_heading = ops.atan2(diry, dirx)

        # defenders: the ball in their sector, or the nearest opponent in it
        tx, ty = home_x, home_y
        th = ops.atan2(by - uy, bx - ux)
        defend = self.defender_row * (1.0 - possession)
        if lv.marks:
            own_goal_x = -pitch.half_length
            in_sector = defend * ops.to_float((bx - home_x) ** 2 + (by - home_y) ** 2 < 36.0)
            gdx, gdy = own_goal_x - bx, -by
            gd = ops.clamp_min(ops.sqrt(gdx * gdx + gdy * gdy), 1e-6)
            tx = tx + in_sector * (bx + 0.8 * gdx / gd - tx)
            ty = ty + in_sector * (by + 0.8 * gdy / gd - ty)
            mdx = ox[None, :, :] - home_x[:, None, :]
            mdy = oy[None, :, :] - home_y[:, None, :]
            md2 = mdx * mdx + mdy * mdy  # (11 us, 11 them, B)
            near = md2.argmin(1)  # (11, B)
            mx = _take(ops, ox, near)
            my = _take(ops, oy, near)
            close = defend * (1.0 - in_sector) * ops.to_float(min_along(md2, 1) < 25.0)
            odx, ody = own_goal_x - mx, -my
            od = ops.clamp_min(ops.sqrt(odx * odx + ody * ody), 1e-6)
            tx = tx + close * (mx + odx / od - tx)
            ty = ty + close * (my + ody / od - ty)

        # the second chaser covers behind the ball
        cover = is_second * (1.0 - paused_or_played)
        tx = tx + cover * (px - 2.0 * dirx - tx)
        ty = ty + cover * (py - 2.0 * diry - ty)
        # the first goes for the ball, except at the other team's set play
        chase = is_first * (1.0 - theirs) * (1.0 - paused_or_played)
        tx = tx + chase * (chase_x - tx)
        ty = ty + chase * (chase_y - ty)
        th = th + chase * (ball_heading - th)
        speed = self.walk + (chase + cover) * (self.run - self.walk)

        # before a kick-off and after a goal: to the kick-off formation
        tx = tx + paused * (self.kick_off_x - tx)
        ty = ty + paused * (self.kick_off_y - ty)

        # the ball carrier's decision (shoot, pass, dribble or clear) where the ball is in reach
        carrier = is_first * ops.to_float(dist <= 0.3) * (1.0 - theirs) * (1.0 - paused_or_played)
        kick = ops.zeros(ux.shape)
        kick_dir = ops.zeros(ux.shape)
        kick_dist = ops.zeros(ux.shape)
        dribble = ops.zeros(ux.shape)
        has_ball = carrier.sum(0)  # (B,) 0 or 1
        if ops.any_positive(has_ball):
            their_keeper_y = oy[0]
            aim_y = -ops.unit_sign(their_keeper_y) * (pitch.half_goal - 0.45)
            sx, sy = gx - bx, aim_y - by
            goal_dist = ops.sqrt(sx * sx + sy * sy)
            shoot = ops.to_float(goal_dist < lv.shoot_range) * (1.0 - indirect)
            # pass receivers: ahead of the ball, within range, free of opponents
            rdx, rdy = ux - bx, uy - by
            rdist = ops.sqrt(rdx * rdx + rdy * rdy)
            odx = ox[None, :, :] - ux[:, None, :]
            ody = oy[None, :, :] - uy[:, None, :]
            free = ops.to_float(min_along(odx * odx + ody * ody, 1) > FREE_OF_OPPONENTS**2)
            ahead = ops.to_float(ux > bx + 1.5) + ours  # at a set play any teammate will do
            able = (
                ops.clamp_max(ahead, 1.0) * free * standing * (1.0 - is_first) * (1.0 - self.goalie_row)
                * ops.to_float(rdist < PASS_MAX) * ops.to_float(rdist > 2.5)
            )  # fmt: skip
            if not lv.passes:
                able = able * ours  # a team that does not pass still passes from its set plays
            score = ux + 1e3 * (able - 1.0)
            best = score.argmax(0)
            can_pass = ops.to_float(_take(ops, able, best[None, :])[0] > 0.0)
            rx = _take(ops, ux, best[None, :])[0] + 0.5
            ry = _take(ops, uy, best[None, :])[0]
            pdx, pdy = rx - bx, ry - by
            pdist = ops.sqrt(pdx * pdx + pdy * pdy)
            odx = ox - bx
            ody = oy - by
            pressed = ops.to_float(min_along(odx * odx + ody * ody, 0) < PRESSURE**2)
            # kick-offs and kick-ins pass; corners cross to the penalty spot; goal kicks clear long
            cross = corner
            clear_long = goal_kick + (1.0 - can_pass) * (pressed + ours - pressed * ours)
            clear_long = ops.clamp_max(clear_long, 1.0) * (1.0 - cross)
            do_shoot = shoot * (1.0 - cross) * (1.0 - goal_kick)
            do_pass = (1.0 - do_shoot) * can_pass * (1.0 - cross) * (1.0 - goal_kick)
            do_clear = (1.0 - do_shoot) * (1.0 - do_pass) * clear_long
            do_cross = cross * (1.0 - do_shoot)
            do_dribble = (1.0 - do_shoot) * (1.0 - do_pass) * (1.0 - do_clear) * (1.0 - do_cross)
            kind = do_shoot * 3.0 + do_pass * (1.0 + ops.to_float(pdist > SHORT_PASS_MAX)) + (do_clear + do_cross) * 2.0
            cl_x, cl_y = gx - 3.0 - bx, by * 0.3 - by
            cr_x, cr_y = gx - 2.5 - bx, -by
            kdx = do_shoot * sx + do_pass * pdx + do_clear * cl_x + do_cross * cr_x
            kdy = do_shoot * sy + do_pass * pdy + do_clear * cl_y + do_cross * cr_y
            kdist = ops.clamp_max(ops.sqrt(kdx * kdx + kdy * kdy), PASS_MAX)
            kick = carrier * kind
            kick_dir = carrier * (ops.atan2(kdy, kdx) + dh)
            kick_dist = carrier * kdist
            dribble = carrier * do_dribble
            # the dribbler walks at the goal, facing it, with the ball in front
            tx = tx + dribble * (bx + 1.0 * dirx - tx)
            ty = ty + dribble * (by + 1.0 * diry - ty)
            speed = speed * (1.0 - dribble) + dribble * self.walk

        # the goalkeeper dives at a shot that would pass beside it
        dive = ops.zeros(bx.shape)
        if lv.dive_reach > 0.0:
            toward = ops.to_float(bvx < -2.0) * ops.to_float(bx < -9.0) * standing[0] * (1.0 - paused)
            if ops.any_positive(toward):
                t_cross = (-pitch.half_length - bx) / ops.clamp_max(bvx, -1e-3)
                y_cross = by + bvy * t_cross
                offset = y_cross - uy[0]
                dive = (
                    toward * ops.to_float(t_cross < 0.8) * ops.to_float(ops.abs(y_cross) < pitch.half_goal + 0.3)
                    * ops.to_float(ops.abs(offset) > 0.15)
                    * ops.clip(offset, -lv.dive_reach, lv.dive_reach)
                )  # fmt: skip

        out.tx[rows] = tx * sg
        out.ty[rows] = ty * sg
        out.th[rows] = th - dh
        out.speed[rows] = speed
        out.direct[rows] = 0.0
        out.dribble[rows] = dribble
        out.kick[rows] = kick
        out.kick_dir[rows] = kick_dir
        out.kick_dist[rows] = kick_dist
        return dive * sg


def _take(ops: ArrayOps, values: Array, index: Array) -> Array:
    """``values[index[i, w], w]`` for ``values`` ``(n, B)`` and ``index`` ``(m, B)``."""
    return ops.take_along(values, index, 0)


def min_along(values: Array, axis: int) -> Array:
    """Minimum along ``axis`` (NumPy and torch spell it differently)."""
    out = values.min(axis)
    return out.values if hasattr(out, "values") else out
