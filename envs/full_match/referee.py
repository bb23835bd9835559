"""The league's referee as functions of the match state, over many worlds at once.

Each rule is a function that reads a :class:`~.state.MatchState` and writes the changes it
makes (play mode, ball spot, score, moved players) into it, returning a ``(B,)`` 0/1 mask
(or count) of the worlds where it acted; :func:`referee_cycle` applies them in the order
rcssserver3d's ``SoccerRuleAspect`` does and collects the events. Values are
rcssserver3d 0.7.3's (``naosoccersim.rb``, ``soccerruleaspect.cpp``; SoccerZoo's reference
notes, part A): goals only between the posts and under the bar, kick-ins, corners and goal
kicks from the league's spots, indirect kick-offs, kick-ins and free kicks (no goal until
another player touched), opponents kept 2 m from a set play's ball (moved to 2.5 m) and out
of the area at a goal kick, the taker's second touch punished by a free kick, a drop ball
after 15 s without a touch, at most 3 players in their own penalty area, and players that
lie too long (15 s, goalkeepers 30 s) beamed off the pitch.
"""

from __future__ import annotations

import math
from typing import Any

from ..engine.backend import ArrayOps
from ..engine.league import (
    FREE_KICK_DISTANCE,
    FREE_KICK_MOVE_DISTANCE,
    corner_spot,
    crossed_goal_line,
    in_penalty_area,
    is_goal,
    over_touch_line,
)
from .config import (
    INDIRECT_MODES,
    KICK_OFF_FORMATION,
    MODE_TEAM,
    NUM_MODES,
    PINNED_MODES,
    SET_PLAY_MODES,
    TEAM_SIZE,
    FullMatchConfig,
    PlayMode,
)
from .state import EVENTS, NUM_PLAYERS, MatchState

__all__ = [
    "RuleTables",
    "referee_cycle",
    "ball_free",
    "start_mode",
    "kick_off",
    "check_goal",
    "check_out",
    "check_double_touch",
    "register_touch",
    "clear_set_play",
    "check_illegal_defence",
    "check_fallen",
    "check_drop_ball",
    "check_time",
    "GOAL_KICK_X",
    "ILLEGAL_DEFENCE_MARGIN",
]

Array = Any
_BEFORE_KICK_OFF = int(PlayMode.BEFORE_KICK_OFF)
_CORNER_KICK_LEFT = int(PlayMode.CORNER_KICK_LEFT)
_CORNER_KICK_RIGHT = int(PlayMode.CORNER_KICK_RIGHT)
_FREE_KICK_LEFT = int(PlayMode.FREE_KICK_LEFT)
_FREE_KICK_RIGHT = int(PlayMode.FREE_KICK_RIGHT)
_GAME_OVER = int(PlayMode.GAME_OVER)
_GOAL_KICK_LEFT = int(PlayMode.GOAL_KICK_LEFT)
_GOAL_KICK_RIGHT = int(PlayMode.GOAL_KICK_RIGHT)
_GOAL_LEFT = int(PlayMode.GOAL_LEFT)
_GOAL_RIGHT = int(PlayMode.GOAL_RIGHT)
_KICK_IN_LEFT = int(PlayMode.KICK_IN_LEFT)
_KICK_IN_RIGHT = int(PlayMode.KICK_IN_RIGHT)
_KICK_OFF_LEFT = int(PlayMode.KICK_OFF_LEFT)
_KICK_OFF_RIGHT = int(PlayMode.KICK_OFF_RIGHT)
_PLAY_ON = int(PlayMode.PLAY_ON)
DT = 0.02
GOAL_KICK_X = 14.0  # the goal kick's spot is (+-14, 0) (AwardGoalKick)
ILLEGAL_DEFENCE_MARGIN = 0.4  # a player moved out of its area stands this far outside it
TAKER_CONTACT_S = 0.3  # one kick's contact may last a few cycles: the taker's touches within it are one


class RuleTables:
    """Lookup arrays of the play modes and players, on the simulation's backend."""

    def __init__(self, ops: ArrayOps):
        modes = range(NUM_MODES)
        self.mode_team = ops.asarray([float(MODE_TEAM[m]) for m in modes])
        self.is_set_play = ops.asarray([1.0 if m in SET_PLAY_MODES else 0.0 for m in modes])
        self.is_indirect = ops.asarray([1.0 if m in INDIRECT_MODES else 0.0 for m in modes])
        self.is_pinned = ops.asarray([1.0 if m in PINNED_MODES else 0.0 for m in modes])
        self.in_play = ops.asarray([1.0 if m == _PLAY_ON or m in SET_PLAY_MODES else 0.0 for m in modes])
        self.team = ops.asarray([1.0] * TEAM_SIZE + [-1.0] * TEAM_SIZE)  # (22,) +1 left, -1 right
        self.team_col = self.team.reshape(NUM_PLAYERS, 1)
        self.unum = ops.asarray([float(p % TEAM_SIZE + 1) for p in range(NUM_PLAYERS)]).reshape(NUM_PLAYERS, 1)
        self.goalie = ops.asarray([1.0 if p % TEAM_SIZE == 0 else 0.0 for p in range(NUM_PLAYERS)]).reshape(
            NUM_PLAYERS, 1
        )
        left = [(x, y) for x, y in KICK_OFF_FORMATION]
        # the team that does not kick off keeps its centre forward outside the centre circle
        defending = list(left)
        defending[9] = (-FREE_KICK_MOVE_DISTANCE - 0.1, 0.0)
        self.kick_off_x = ops.asarray([x for x, _ in left] + [-x for x, _ in left]).reshape(NUM_PLAYERS, 1)
        self.kick_off_y = ops.asarray([y for _, y in left] + [-y for _, y in left]).reshape(NUM_PLAYERS, 1)
        self.defend_x = ops.asarray([x for x, _ in defending] + [-x for x, _ in defending]).reshape(NUM_PLAYERS, 1)
        self.defend_y = ops.asarray([y for _, y in defending] + [-y for _, y in defending]).reshape(NUM_PLAYERS, 1)


def _team_of(t: RuleTables, player: Array, ops: ArrayOps) -> Array:
    """+1 / -1 for the team of ``player`` (an index per world), 0 where it is -1 (nobody)."""
    return t.team[player * (player >= 0)] * ops.to_float(player >= 0)


def _mode_code(team: Array, left: int, right: int, ops: ArrayOps) -> Array:
    """``left`` where ``team`` is +1, ``right`` elsewhere, as an int array."""
    return ops.where(team > 0, left, right)


def ball_free(ops: ArrayOps, s: MatchState, t: RuleTables, cfg: FullMatchConfig) -> Array:
    """``(B,)`` 1 where the ball may be played: play on, or a set play whose ball is no longer pinned."""
    pinned = t.is_pinned[s.mode] * ops.to_float(s.mode_time < cfg.set_play_pin_s)
    return t.in_play[s.mode] * (1.0 - pinned)


def start_mode(
    ops: ArrayOps, s: MatchState, mask: Array, mode: Array | int, spot_x: Array, spot_y: Array, radius: float
) -> None:
    """Where ``mask`` is 1: enter ``mode`` with the ball (of ``radius``) still on the ground at ``(spot_x, spot_y)``."""
    on = mask > 0
    keep = 1.0 - mask
    s.mode = ops.where(on, mode, s.mode)
    s.mode_time = s.mode_time * keep
    s.spot_x = s.spot_x * keep + spot_x * mask
    s.spot_y = s.spot_y * keep + spot_y * mask
    s.bx, s.by = s.bx * keep + spot_x * mask, s.by * keep + spot_y * mask
    s.bz = s.bz * keep + radius * mask
    for name in ("bvx", "bvy", "bvz", "bwx", "bwy"):
        setattr(s, name, getattr(s, name) * keep)
    s.taker = ops.where(on, -1, s.taker)
    s.indirect = s.indirect * keep
    s.since_touch = s.since_touch * keep


def kick_off(ops: ArrayOps, s: MatchState, t: RuleTables, mask: Array, team: Array, radius: float) -> None:
    """Where ``mask`` is 1: players beamed to their kick-off places, ball at the centre, KickOff for ``team``."""
    on = mask > 0
    kicking = ops.to_float(t.team_col * team > 0)  # (22, B): players of the kicking team
    tx = t.kick_off_x * kicking + t.defend_x * (1.0 - kicking)
    ty = t.kick_off_y * kicking + t.defend_y * (1.0 - kicking)
    keep = 1.0 - mask
    s.x, s.y = s.x * keep + tx * mask, s.y * keep + ty * mask
    heading = (1.0 - t.team_col) * (math.pi / 2)  # 0 for left, pi for right
    s.h = s.h * keep + heading * mask
    for name in ("vx", "vy", "down", "down_time", "kick_left", "kick_kind"):
        setattr(s, name, getattr(s, name) * keep)
    start_mode(ops, s, mask, _mode_code(team, _KICK_OFF_LEFT, _KICK_OFF_RIGHT, ops), 0.0 * mask, 0.0 * mask, radius)
    s.last_team = s.last_team * keep
    s.last_player = ops.where(on, -1, s.last_player)


def register_touch(ops: ArrayOps, s: MatchState, t: RuleTables, toucher: Array) -> tuple[Array, Array]:
    """A touch by ``toucher`` (index per world, -1 none): starts play from a set play and
    clears the taker and the indirect flag once someone else touches.

    Returns ``(touched, set_play_taken)`` masks.
    """
    touched = ops.to_float(toucher >= 0)
    team = _team_of(t, toucher, ops)
    mode_team = t.mode_team[s.mode]
    set_play = t.is_set_play[s.mode] * touched
    by_owner = set_play * ops.to_float(team * mode_team > 0)
    by_other = set_play * (1.0 - ops.to_float(team * mode_team > 0))
    # someone other than the taker touched: the indirect kick is over, and so is the taker's ban
    other = touched * ops.to_float(toucher != s.taker) * (1.0 - by_owner)
    s.taker = ops.where(other > 0, -1, s.taker)
    s.indirect = s.indirect * (1.0 - other)
    # the set-play team's touch takes the set play; a goal kick plays on once the ball leaves the area
    goal_kick = ops.to_float(s.mode == _GOAL_KICK_LEFT) + ops.to_float(s.mode == _GOAL_KICK_RIGHT)
    first = by_owner * ops.to_float(s.taker < 0)
    s.indirect = s.indirect * (1.0 - first) + first * t.is_indirect[s.mode]
    s.taker = ops.where(first > 0, toucher, s.taker)
    to_play_on = first * (1.0 - goal_kick) + by_other
    s.mode = ops.where(to_play_on > 0, _PLAY_ON, s.mode)
    s.mode_time = s.mode_time * (1.0 - to_play_on)
    s.last_team = s.last_team * (1.0 - touched) + team
    s.last_player = ops.where(touched > 0, toucher, s.last_player)
    s.since_touch = s.since_touch * (1.0 - touched)
    return touched, first


def check_double_touch(ops: ArrayOps, s: MatchState, t: RuleTables, toucher: Array, cfg: FullMatchConfig) -> Array:
    """The set-play taker touched the ball again before anyone else: free kick to the opponents.

    Call before :func:`register_touch`. The free kick is taken where the ball is; inside a
    penalty area, from the area's corner nearest the ball.
    """
    foul = (
        ops.to_float(s.mode == _PLAY_ON)
        * ops.to_float(s.taker >= 0)
        * ops.to_float(toucher == s.taker)
        * ops.to_float(s.mode_time > TAKER_CONTACT_S)
    )
    if not ops.any_positive(foul):
        return foul
    pitch = cfg.pitch
    team = -_team_of(t, s.taker, ops)  # the free kick goes to the other team
    in_area = ops.to_float(in_penalty_area(s.bx, s.by, pitch, 1.0)) + ops.to_float(
        in_penalty_area(s.bx, s.by, pitch, -1.0)
    )
    corner_x = ops.unit_sign(s.bx) * (pitch.half_length - pitch.penalty_depth)
    corner_y = ops.unit_sign(s.by) * pitch.penalty_width / 2
    sx = s.bx * (1.0 - in_area) + corner_x * in_area
    sy = s.by * (1.0 - in_area) + corner_y * in_area
    start_mode(ops, s, foul, _mode_code(team, _FREE_KICK_LEFT, _FREE_KICK_RIGHT, ops), sx, sy, cfg.ball.radius)
    return foul


def check_goal(
    ops: ArrayOps, s: MatchState, t: RuleTables, cfg: FullMatchConfig, in_play: Array
) -> tuple[Array, Array, Array]:
    """Goals: ``(scored, no_goal, own_goal)``: ``scored`` is +1 where the left team scored, -1 the right.

    Only worlds where ``in_play`` is 1 (play on or a set play) are judged. A ball that goes
    in straight from an indirect set play (``indirect``) is no goal: the defending team gets a
    goal kick (``no_goal`` 1). A ball that goes straight from a direct set play (a corner or
    goal kick, nobody but the taker touched) into the taker's own goal is no goal either: the
    other team gets a corner kick (``own_goal`` 1; CheckGoal: no own goals off direct kicks).
    """
    pitch, r = cfg.pitch, cfg.ball.radius
    left = ops.to_float(is_goal(s.bx, s.by, s.bz, pitch, r, 1.0)) * in_play
    right = ops.to_float(is_goal(s.bx, s.by, s.bz, pitch, r, -1.0)) * in_play
    into = left + right
    if not ops.any_positive(into):
        return into, into, into
    attacker = left - right  # the team whose goal it would be
    no_goal = into * s.indirect
    own = into * (1.0 - s.indirect) * ops.to_float(_team_of(t, s.taker, ops) * attacker < 0)
    scored = attacker * (1.0 - s.indirect) * (1.0 - own)
    counted = ops.abs(scored)
    s.score_left = s.score_left + ops.clamp_min(scored, 0.0)
    s.score_right = s.score_right + ops.clamp_min(-scored, 0.0)
    start_mode(ops, s, counted, _mode_code(scored, _GOAL_LEFT, _GOAL_RIGHT, ops), s.bx, s.by, r)
    # a goal kick for the defenders: the right team defends +x
    defender = -(left - right)
    gx = (left - right) * GOAL_KICK_X
    start_mode(ops, s, no_goal, _mode_code(defender, _GOAL_KICK_LEFT, _GOAL_KICK_RIGHT, ops), gx, 0.0 * gx, r)
    if ops.any_positive(own):
        cx, cy = corner_spot(pitch, r, 1.0, 1.0)
        side = ops.unit_sign(s.by)
        start_mode(ops, s, own, _mode_code(attacker, _CORNER_KICK_LEFT, _CORNER_KICK_RIGHT, ops), attacker * cx,
                   side * cy, r)  # fmt: skip
    return scored, no_goal, own


def check_out(ops: ArrayOps, s: MatchState, cfg: FullMatchConfig, in_play: Array) -> tuple[Array, Array, Array]:
    """The ball left the pitch: ``(kick_in, corner, goal_kick)`` masks.

    Over a touch line: kick-in for the team that did not touch last, on the touch line where
    the ball left. Over a goal line (not a goal): a corner for the attackers if a defender
    touched last, else a goal kick for the defenders. Call after :func:`check_goal`.
    """
    pitch, r = cfg.pitch, cfg.ball.radius
    side = ops.to_float(over_touch_line(s.by, pitch, r)) * in_play
    beyond_pos = ops.to_float(crossed_goal_line(s.bx, pitch, r, 1.0)) * in_play
    beyond_neg = ops.to_float(crossed_goal_line(s.bx, pitch, r, -1.0)) * in_play
    end = ops.clamp_max(beyond_pos + beyond_neg, 1.0)
    side = side * (1.0 - end)
    if not ops.any_positive(side + end):
        return side, side, side
    last = s.last_team
    # nobody touched yet (a drop ball rolled out): a goal kick, or a kick-in for the team whose half it is
    attack = beyond_pos - beyond_neg  # +1: the goal line at +x (the right team defends it)
    last = last + (1.0 - ops.abs(last)) * (attack * end + ops.unit_sign(s.bx) * side)
    # kick-in: for the other team, on the touch line
    kx = ops.clip(s.bx, -(pitch.half_length - r), pitch.half_length - r)
    ky = ops.unit_sign(s.by) * (pitch.half_width - r)
    start_mode(ops, s, side, _mode_code(-last, _KICK_IN_LEFT, _KICK_IN_RIGHT, ops), kx, ky, r)
    # goal line: the attacker of that end touched last -> goal kick, else corner
    attacker_last = end * ops.to_float(last * attack > 0)
    corner = end * (1.0 - attacker_last)
    cx, cy = corner_spot(pitch, r, 1.0, 1.0)
    csx = attack * cx
    csy = ops.unit_sign(s.by) * cy
    start_mode(ops, s, corner, _mode_code(attack, _CORNER_KICK_LEFT, _CORNER_KICK_RIGHT, ops), csx, csy, r)
    start_mode(ops, s, attacker_last, _mode_code(-attack, _GOAL_KICK_LEFT, _GOAL_KICK_RIGHT, ops),
               attack * GOAL_KICK_X, 0.0 * attack, r)  # fmt: skip
    return side, corner, attacker_last


def clear_set_play(ops: ArrayOps, s: MatchState, t: RuleTables, cfg: FullMatchConfig) -> None:
    """Keep players where a set play puts them.

    At a kick-in, corner, goal kick or free kick, opponents closer than 2 m to the ball are
    moved to 2.5 m from it; at a goal kick they are also kept out of the kicking team's
    penalty area. At a kick-off everybody stays in their own half and the other team
    outside the centre circle.
    """
    set_play = t.is_set_play[s.mode]
    if not ops.any_positive(set_play):
        return
    mode_team = t.mode_team[s.mode]
    opponent = ops.to_float(t.team_col * mode_team < 0) * set_play  # (22, B)
    kick_off = ops.to_float(s.mode == _KICK_OFF_LEFT) + ops.to_float(s.mode == _KICK_OFF_RIGHT)
    dx, dy = s.x - s.bx, s.y - s.by
    d = ops.sqrt(dx * dx + dy * dy)
    close = opponent * ops.to_float(d < FREE_KICK_DISTANCE)
    if ops.any_positive(close):
        safe = ops.clamp_min(d, 1e-6)
        # a player exactly on the ball steps back toward its own goal
        ux = dx / safe * ops.to_float(d > 1e-6) - t.team_col * ops.to_float(d <= 1e-6)
        uy = dy / safe * ops.to_float(d > 1e-6)
        s.x = s.x + close * (s.bx + FREE_KICK_MOVE_DISTANCE * ux - s.x)
        s.y = s.y + close * (s.by + FREE_KICK_MOVE_DISTANCE * uy - s.y)
    goal_kick = ops.to_float(s.mode == _GOAL_KICK_LEFT) + ops.to_float(s.mode == _GOAL_KICK_RIGHT)
    if ops.any_positive(goal_kick):
        pitch = cfg.pitch
        # the kicking team's own area is at x = -mode_team * L/2
        inside = opponent * goal_kick * ops.to_float(in_penalty_area(s.x, s.y, pitch, -mode_team))
        edge = -mode_team * (pitch.half_length - pitch.penalty_depth - 0.5)
        s.x = s.x + inside * (edge - s.x)
    if ops.any_positive(kick_off):
        wrong_half = ops.to_float(s.x * t.team_col > 0.0) * kick_off  # own half: x <= 0 for the left team
        s.x = s.x * (1.0 - wrong_half)
        dx, dy = s.x - s.bx, s.y - s.by  # after the move to the own half
        circle = opponent * kick_off * ops.to_float(dx * dx + dy * dy < FREE_KICK_DISTANCE**2)
        if ops.any_positive(circle):
            s.x = s.x + circle * (-t.team_col * FREE_KICK_MOVE_DISTANCE - s.x)
            s.y = s.y * (1.0 - circle)


def check_illegal_defence(ops: ArrayOps, s: MatchState, t: RuleTables, cfg: FullMatchConfig) -> Array:
    """More than ``max_in_own_area`` players of a team in their own penalty area: the field
    players who just entered are moved out, 0.4 m outside the area's front line. Returns the
    number of players moved per world."""
    pitch = cfg.pitch
    inside = ops.to_float(in_penalty_area(s.x, s.y, pitch, -t.team_col))  # own area
    over_left = ops.to_float(inside[:TEAM_SIZE].sum(0) > cfg.max_in_own_area)
    over_right = ops.to_float(inside[TEAM_SIZE:].sum(0) > cfg.max_in_own_area)
    left_rows = ops.to_float(t.team_col > 0)
    over = left_rows * over_left + (1.0 - left_rows) * over_right  # (22, B)
    entered = over * inside * (1.0 - s.in_area)
    moved = entered * (1.0 - t.goalie)
    keeper_entered = entered * t.goalie
    if ops.any_positive(keeper_entered):
        # the goalkeeper was the one too many: the field player farthest from the goal goes
        far = inside * (1.0 - t.goalie) * ops.abs(s.x + t.team_col * pitch.half_length)
        for rows in (slice(0, TEAM_SIZE), slice(TEAM_SIZE, 2 * TEAM_SIZE)):
            need = keeper_entered[rows].sum(0) * ops.to_float(moved[rows].sum(0) == 0.0)
            pick = ops.to_float(row_index(ops, far[rows]) == far[rows].argmax(0)) * need
            moved[rows] = moved[rows] + pick * inside[rows]
    if ops.any_positive(moved):
        edge = -t.team_col * (pitch.half_length - pitch.penalty_depth - ILLEGAL_DEFENCE_MARGIN)
        s.x = s.x + moved * (edge - s.x)
        inside = inside * (1.0 - moved)
    s.in_area = inside
    return moved.sum(0)


def row_index(ops: ArrayOps, like: Array) -> Array:
    """Row indices ``(n, 1)`` of an ``(n, B)`` array, on its backend."""
    n = like.shape[0]
    xp = ops.xp
    return (xp.arange(n) if ops.name == "numpy" else xp.arange(n, device=like.device)).reshape(n, 1)


def check_fallen(ops: ArrayOps, s: MatchState, t: RuleTables, cfg: FullMatchConfig) -> Array:
    """Players lying longer than ``fallen_foul_s`` (goalkeepers ``goalie_fallen_foul_s``) are
    beamed off the pitch beside their own half, on the side away from the ball, and stand up
    there (the league's enforceable-foul position ``(0.6 (7 - unum), W/2 + 0.5)``). Returns
    the number of players moved per world."""
    limit = cfg.fallen_foul_s + (cfg.goalie_fallen_foul_s - cfg.fallen_foul_s) * t.goalie
    foul = ops.to_float(s.down_time > limit)
    if not ops.any_positive(foul):
        return foul.sum(0)
    bx = -t.team_col * 0.6 * (7.0 - t.unum)
    by = -ops.unit_sign(s.by) * (cfg.pitch.half_width + 0.5)
    keep = 1.0 - foul
    s.x = s.x * keep + bx * foul
    s.y = s.y * keep + by * foul
    s.down, s.down_time = s.down * keep, s.down_time * keep
    s.vx, s.vy = s.vx * keep, s.vy * keep
    return foul.sum(0)


def check_drop_ball(ops: ArrayOps, s: MatchState, t: RuleTables, cfg: FullMatchConfig) -> Array:
    """A set play still on after ``drop_ball_s`` (nobody took it, or a goal kick whose ball never
    left the area): the ball is dropped where it is (play on)."""
    drop = t.is_set_play[s.mode] * ops.to_float(s.mode_time >= cfg.drop_ball_s)
    if ops.any_positive(drop):
        start_mode(ops, s, drop, _PLAY_ON, s.bx, s.by, cfg.ball.radius)
    return drop


def check_time(ops: ArrayOps, s: MatchState, t: RuleTables, cfg: FullMatchConfig) -> tuple[Array, Array, Array]:
    """Goal pauses, half time and the end: ``(kick_off_after_goal, half_time, game_over)`` masks.

    After a goal the game pauses ``goal_pause_s`` and the team that conceded kicks off. At
    half time the teams change ends and the team that did not kick off the first half kicks
    off; at the end of the second half the game is over.
    """
    goal_mode = ops.to_float(s.mode == _GOAL_LEFT) + ops.to_float(s.mode == _GOAL_RIGHT)
    resume = goal_mode * ops.to_float(s.mode_time >= cfg.goal_pause_s)
    over = ops.to_float(s.time >= 2.0 * cfg.half_time_s - 1e-6) * ops.to_float(s.mode != _GAME_OVER)
    half = ops.to_float(s.time >= cfg.half_time_s - 1e-6) * (1.0 - s.second_half) * (1.0 - over)
    resume = resume * (1.0 - half) * (1.0 - over)
    if ops.any_positive(resume):
        conceded = ops.where(s.mode == _GOAL_LEFT, -1.0, 1.0)
        kick_off(ops, s, t, resume, conceded, cfg.ball.radius)
    if ops.any_positive(half):
        s.second_half = s.second_half + half
        kick_off(ops, s, t, half, -s.first_kick_off, cfg.ball.radius)
    if ops.any_positive(over):
        start_mode(ops, s, over, _GAME_OVER, s.bx, s.by, cfg.ball.radius)
    return resume, half, over


def referee_cycle(
    ops: ArrayOps, s: MatchState, t: RuleTables, toucher: Array, cfg: FullMatchConfig
) -> tuple[Array, dict[str, Array]]:
    """One cycle of the referee after the physics. Returns ``(scored, events)``: ``scored``
    ``(B,)`` +1 where the left team scored, -1 the right; ``events`` the masks or counts of
    this cycle's rule events (names in :data:`~.state.EVENTS`).

    Rules that cannot act in any world this cycle are skipped (no touch, every world in play
    on, the ball inside the pitch, nobody near a penalty area or lying long): on one world
    most cycles need only a few checks.
    """
    pitch, r = cfg.pitch, cfg.ball.radius
    zero = s.bx * 0.0
    events = dict.fromkeys(EVENTS, zero)
    special = ops.any_positive(ops.to_float(s.mode != _PLAY_ON))  # some world is not in play on
    if special:
        before = ops.to_float(s.mode == _BEFORE_KICK_OFF)
        s.play_cycles = s.play_cycles + ((s.mode != _BEFORE_KICK_OFF) & (s.mode != _GAME_OVER))
        if ops.any_positive(before):
            kick_off(ops, s, t, before, s.first_kick_off, r)
            events["kick_off"] = before
    else:
        s.play_cycles = s.play_cycles + 1
    s.time = ops.to_float(s.play_cycles) * DT
    s.mode_time = s.mode_time + DT
    s.since_touch = s.since_touch + DT
    s.cycles = s.cycles + 1

    if ops.any_positive(ops.to_float(toucher >= 0)):
        free_kick = check_double_touch(ops, s, t, toucher, cfg)
        events["free_kick"] = free_kick
        register_touch(ops, s, t, ops.where(free_kick > 0, -1, toucher))
        special = special or ops.any_positive(free_kick)
    # possession: seconds of play with each team the last to touch the ball
    on = ops.to_float(s.mode == _PLAY_ON) * DT if special else DT
    s.possession_left = s.possession_left + on * ops.to_float(s.last_team > 0)
    s.possession_right = s.possession_right + on * ops.to_float(s.last_team < 0)

    if special:
        # the ball is held at a pinned set play's spot
        pinned = t.is_pinned[s.mode] * ops.to_float(s.mode_time < cfg.set_play_pin_s)
        if ops.any_positive(pinned):
            keep = 1.0 - pinned
            s.bx, s.by = s.bx * keep + s.spot_x * pinned, s.by * keep + s.spot_y * pinned
            s.bz = s.bz * keep + r * pinned
            for name in ("bvx", "bvy", "bvz", "bwx", "bwy"):
                setattr(s, name, getattr(s, name) * keep)
    outside = ops.any_positive(ops.abs(s.bx) - (pitch.half_length + r)) or ops.any_positive(
        ops.abs(s.by) - (pitch.half_width + r)
    )
    scored = zero
    if outside:
        in_play = t.in_play[s.mode]
        scored, no_goal, own = check_goal(ops, s, t, cfg, in_play)
        in_play = t.in_play[s.mode]  # a goal ends play
        kick_in, corner, goal_kick = check_out(ops, s, cfg, in_play)
        events.update(goal=ops.abs(scored), no_goal_indirect=no_goal, no_goal_own=own, kick_in=kick_in,
                      corner_kick=corner + own, goal_kick=goal_kick + no_goal)  # fmt: skip
        special = True
    if special:
        goal_kick_done = (
            (ops.to_float(s.mode == _GOAL_KICK_LEFT) + ops.to_float(s.mode == _GOAL_KICK_RIGHT))
            * ops.to_float(s.taker >= 0)
            * (1.0 - ops.to_float(in_penalty_area(s.bx, s.by, pitch, 1.0)))
            * (1.0 - ops.to_float(in_penalty_area(s.bx, s.by, pitch, -1.0)))
        )
        if ops.any_positive(goal_kick_done):
            s.mode = ops.where(goal_kick_done > 0, _PLAY_ON, s.mode)
            s.mode_time = s.mode_time * (1.0 - goal_kick_done)
        events["drop_ball"] = check_drop_ball(ops, s, t, cfg)
        clear_set_play(ops, s, t, cfg)
    if ops.any_positive(ops.abs(s.x) - (pitch.half_length - pitch.penalty_depth)):
        events["illegal_defence"] = check_illegal_defence(ops, s, t, cfg)
    else:
        s.in_area = s.x * 0.0  # nobody is near a penalty area
    if ops.any_positive(s.down_time - cfg.fallen_foul_s):
        events["fallen_foul"] = check_fallen(ops, s, t, cfg)
    if special or ops.any_positive(s.time - (cfg.half_time_s - 1e-6)):
        resume, half, over = check_time(ops, s, t, cfg)
        events.update(kick_off=events["kick_off"] + resume + half, half_time=half, game_over=over)
    for name, value in events.items():
        if value is not zero:
            s.events[name] = s.events[name] + value
    return scored, events
