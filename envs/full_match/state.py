"""The full match's world arrays and parameter vectors: the layout every kernel indexes.

State is held batch first, so that one world's numbers lie together in memory (a kernel works
on one world at a time), in float64 (integers such as the play mode are exact in it):

* ``players`` ``(B, 22, N_PLAYER_FIELDS)``: players 0-10 the left team, 11-21 the right, in the
  simulation frame (the left team attacks ``+x`` in both halves), fields ``P_*``;
* ``intents`` ``(B, 22, N_INTENT_FIELDS)``: what each player wants this cycle, fields ``IT_*``
  (from the built-in team, an agent's action or a set play);
* ``ball`` ``(B, N_BALL_FIELDS)``: fields ``B_*``;
* ``match`` ``(B, N_MATCH_FIELDS)``: rules, clock, score, statistics and rule-event counts,
  fields ``M_*`` (``M_EVENTS + e`` counts event ``e`` of :data:`EVENTS` over the match);
* ``rng`` ``(B, 3)`` int64: each world's Philox stream (:mod:`soccerzoo.envs.engine.rng`).

Constants come in parameter arrays built once per configuration by :func:`parameters`:
``fp`` (float64, ``F_*``), ``ip`` (int64, ``IP_*``), ``pp`` ``(22, N_PP)`` per-player skill
parameters (``PP_*``; each side plays at its own level), ``kt`` ``(4, N_KT)`` kicks by kind
code (``K_*``; row 0 unused, 1 short pass, 2 long pass, 3 shot) and ``lv`` ``(2, N_LV)`` the
built-in teams' decision parameters (``L_*``; row 0 left, row 1 right). One compiled kernel
then serves every configuration.

The small jitable helpers at the bottom (play-mode tables as bit masks, the penalty area)
are shared by every kernel module; they run as plain Python too.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba.extending import register_jitable

from .config import (
    AGENTS,
    FORMATION,
    INDIRECT_MODES,
    KICK_OFF_FORMATION,
    KICKS,
    MODE_TEAM,
    PINNED_MODES,
    SET_PLAY_MODES,
    TEAM_SIZE,
    FullMatchConfig,
    PlayMode,
)

NUM_PLAYERS = 22
DT = 0.02  # s, one cycle

# rule events, counted per world in match[:, M_EVENTS + e] and reported in infos
EVENTS = (
    "kick_off",
    "goal",
    "no_goal_indirect",  # the ball went in straight from an indirect set play: goal kick instead
    "no_goal_own",  # straight from a direct set play into the taker's own goal: corner kick instead
    "kick_in",
    "corner_kick",
    "goal_kick",
    "free_kick",  # the set-play taker touched the ball twice
    "drop_ball",  # no touch within drop_ball_s of a set play
    "illegal_defence",  # players moved out of their own penalty area
    "fallen_foul",  # players beamed off the pitch after lying too long
    "half_time",
    "game_over",
)
(
    E_KICK_OFF, E_GOAL, E_NO_GOAL_INDIRECT, E_NO_GOAL_OWN, E_KICK_IN, E_CORNER_KICK, E_GOAL_KICK, E_FREE_KICK,
    E_DROP_BALL, E_ILLEGAL_DEFENCE, E_FALLEN_FOUL, E_HALF_TIME, E_GAME_OVER,
) = range(13)  # fmt: skip
N_EVENTS = len(EVENTS)

# players[w, p, field]
PLAYER_FIELDS = ("x", "y", "h", "vx", "vy", "down", "down_time", "kick_left", "kick_kind", "kick_dir", "kick_dist",
                 "in_area")  # fmt: skip
P_X, P_Y, P_H, P_VX, P_VY, P_DOWN, P_DOWN_TIME, P_KICK_LEFT, P_KICK_KIND, P_KICK_DIR, P_KICK_DIST, P_IN_AREA = range(12)
N_PLAYER_FIELDS = len(PLAYER_FIELDS)
# P_DOWN: seconds until a fallen player is up again (0 standing); P_DOWN_TIME: seconds lying
# without a break (the incapable-player foul); P_KICK_LEFT: seconds of kick setup left (0 not
# kicking); P_KICK_KIND: code of the kick being set up (0 none, 1 short, 2 long, 3 shot);
# P_IN_AREA: 1 where the player was inside its own penalty area last cycle.

# intents[w, p, field]: a player walks to (tx, ty) and turns to th at up to speed m/s, unless
# direct is 1, in which case forward, side and turn are its body-frame velocity command;
# dribble 1 keeps the ball at its feet; kick > 0 asks for a kick of that kind toward kick_dir
# (rad, world) meant to roll kick_dist m. reserved 1: a set play owns the player (the built-in
# team never picks it to chase).
INTENT_FIELDS = ("tx", "ty", "th", "speed", "direct", "forward", "side", "turn", "dribble", "kick", "kick_dir",
                 "kick_dist", "reserved")  # fmt: skip
(
    IT_TX, IT_TY, IT_TH, IT_SPEED, IT_DIRECT, IT_FORWARD, IT_SIDE, IT_TURN, IT_DRIBBLE, IT_KICK, IT_KICK_DIR,
    IT_KICK_DIST, IT_RESERVED,
) = range(13)  # fmt: skip
N_INTENT_FIELDS = len(INTENT_FIELDS)

# ball[w, field]: position, velocity, spin about x and y (rad/s; matters for a landing ball's skid)
BALL_FIELDS = ("bx", "by", "bz", "bvx", "bvy", "bvz", "bwx", "bwy")
B_X, B_Y, B_Z, B_VX, B_VY, B_VZ, B_WX, B_WY = range(8)
N_BALL_FIELDS = len(BALL_FIELDS)

# match[w, field]
MATCH_FIELDS = (
    "mode",  # PlayMode code
    "mode_time",  # seconds since the play mode began
    "spot_x", "spot_y",  # where a set play's ball is held while it is pinned
    "time",  # match seconds played (play_cycles x 20 ms)
    "play_cycles",  # cycles of the match clock
    "second_half",  # 1 in the second half (the world is turned by 180 degrees)
    "first_kick_off",  # +1 or -1: the team that kicked off the first half
    "score_left", "score_right",
    "last_team",  # +1 left, -1 right, 0 nobody: who touched the ball last
    "last_player",  # index of the last toucher (-1 nobody)
    "taker",  # the set-play taker, who may not touch again before someone else (-1 none)
    "indirect",  # 1 while a goal would not count (indirect set play, taker only so far)
    "since_touch",  # seconds since the ball was last touched
    "cycles",  # cycles played since the reset (the built-in teams decide on its multiples)
    "possession_left", "possession_right",  # seconds of play with each team the last to touch
    "shots_left", "shots_right", "passes_left", "passes_right",
    "hands_off_left", "hands_off_right",  # 1 while a set play of that side handles the ball
    "ball_x_before", "ball_y_before",  # the ball at the end of the last cycle's physics, before the referee
)  # fmt: skip
(
    M_MODE, M_MODE_TIME, M_SPOT_X, M_SPOT_Y, M_TIME, M_PLAY_CYCLES, M_SECOND_HALF, M_FIRST_KICK_OFF, M_SCORE_LEFT,
    M_SCORE_RIGHT, M_LAST_TEAM, M_LAST_PLAYER, M_TAKER, M_INDIRECT, M_SINCE_TOUCH, M_CYCLES, M_POSSESSION_LEFT,
    M_POSSESSION_RIGHT, M_SHOTS_LEFT, M_SHOTS_RIGHT, M_PASSES_LEFT, M_PASSES_RIGHT, M_HANDS_OFF_LEFT,
    M_HANDS_OFF_RIGHT, M_BALL_X_BEFORE, M_BALL_Y_BEFORE,
) = range(26)  # fmt: skip
M_EVENTS = len(MATCH_FIELDS)
N_MATCH_FIELDS = M_EVENTS + N_EVENTS

# fp[...]: pitch, ball model, bodies, rules, rewards
(
    F_HALF_LENGTH, F_HALF_WIDTH, F_HALF_GOAL, F_GOAL_HEIGHT, F_PENALTY_DEPTH, F_PENALTY_WIDTH, F_POST_RADIUS,
    F_LENGTH, F_BALL_RADIUS, F_ROLL_LINEAR, F_ROLL_QUADRATIC, F_AIR_DRAG, F_RESTITUTION, F_REST_SPEED, F_GRAVITY,
    F_GROUND_FRICTION, F_BOUNCE_SPEED, F_PLAYER_HEIGHT, F_BODY_RADIUS, F_LYING_RADIUS, F_DRIBBLE_SPEED,
    F_COLLISION_FALL, F_REACH, F_HALF_TIME, F_GOAL_PAUSE, F_PIN, F_DROP_BALL, F_FALLEN_FOUL, F_GOALIE_FALLEN_FOUL,
    F_SHAPING, F_GOAL_REWARD,
) = range(31)  # fmt: skip
N_FP = 31
# ip[...]: options, then the agents' rows (ip[IP_AGENTS + a], a < num_agents) and each
# player's learning flag (ip[IP_LEARNING + p])
(
    IP_MAX_IN_AREA, IP_CYCLES_PER_STEP, IP_CONTINUOUS, IP_K_NEAREST, IP_NUM_AGENTS, IP_OBS_SIZE, IP_BUILTIN_LEFT,
    IP_BUILTIN_RIGHT, IP_AUTORESET, IP_AGENTS,
) = range(10)  # fmt: skip
IP_LEARNING = IP_AGENTS + NUM_PLAYERS
N_IP = IP_LEARNING + NUM_PLAYERS
# pp[player, field]: the player's level's body and skill parameters
PP_FIELDS = ("walk_speed", "run_speed", "side_speed", "back_speed", "acceleration", "turn_rate", "run_fall_rate",
             "get_up_time", "kick_error", "kick_setup", "fall", "get_up_failure")  # fmt: skip
(
    PP_WALK, PP_RUN, PP_SIDE, PP_BACK, PP_ACCELERATION, PP_TURN_RATE, PP_RUN_FALL_RATE, PP_GET_UP_TIME, PP_KICK_ERROR,
    PP_KICK_SETUP, PP_FALL, PP_GET_UP_FAILURE,
) = range(12)  # fmt: skip
N_PP = len(PP_FIELDS)
# kt[kind, field]: KickSpec fields by kind code
KT_FIELDS = ("setup_time", "max_distance", "overshoot", "direction_sigma", "distance_sigma", "elevation",
             "elevation_sigma", "fall_probability")  # fmt: skip
(K_SETUP, K_MAX_DISTANCE, K_OVERSHOOT, K_DIRECTION_SIGMA, K_DISTANCE_SIGMA, K_ELEVATION, K_ELEVATION_SIGMA,
 K_FALL) = range(8)  # fmt: skip
N_KT = len(KT_FIELDS)
# lv[side, field]: side 0 left, 1 right
LV_FIELDS = ("reaction_cycles", "shoot_range", "passes", "supporters", "marks", "dive_reach")
L_REACTION, L_SHOOT_RANGE, L_PASSES, L_SUPPORTERS, L_MARKS, L_DIVE_REACH = range(6)
N_LV = len(LV_FIELDS)

# formations (team frame, attacking +x), by player index within the team
FORMATION_X = np.array([x for x, _ in FORMATION])
FORMATION_Y = np.array([y for _, y in FORMATION])
KICK_OFF_X = np.array([x for x, _ in KICK_OFF_FORMATION])
KICK_OFF_Y = np.array([y for _, y in KICK_OFF_FORMATION])

# play modes
BEFORE_KICK_OFF = int(PlayMode.BEFORE_KICK_OFF)
KICK_OFF_LEFT = int(PlayMode.KICK_OFF_LEFT)
KICK_OFF_RIGHT = int(PlayMode.KICK_OFF_RIGHT)
PLAY_ON = int(PlayMode.PLAY_ON)
KICK_IN_LEFT = int(PlayMode.KICK_IN_LEFT)
KICK_IN_RIGHT = int(PlayMode.KICK_IN_RIGHT)
CORNER_KICK_LEFT = int(PlayMode.CORNER_KICK_LEFT)
CORNER_KICK_RIGHT = int(PlayMode.CORNER_KICK_RIGHT)
GOAL_KICK_LEFT = int(PlayMode.GOAL_KICK_LEFT)
GOAL_KICK_RIGHT = int(PlayMode.GOAL_KICK_RIGHT)
GAME_OVER = int(PlayMode.GAME_OVER)
GOAL_LEFT = int(PlayMode.GOAL_LEFT)
GOAL_RIGHT = int(PlayMode.GOAL_RIGHT)
FREE_KICK_LEFT = int(PlayMode.FREE_KICK_LEFT)
FREE_KICK_RIGHT = int(PlayMode.FREE_KICK_RIGHT)
NUM_MODES = len(PlayMode)


def _mask(modes) -> int:
    return sum(1 << int(m) for m in modes)


_SET_PLAY_MASK = _mask(SET_PLAY_MODES)
_INDIRECT_MASK = _mask(INDIRECT_MODES)
_PINNED_MASK = _mask(PINNED_MODES)
_IN_PLAY_MASK = _mask((PlayMode.PLAY_ON, *SET_PLAY_MODES))
_LEFT_MASK = _mask(m for m in PlayMode if MODE_TEAM[m] > 0)
_RIGHT_MASK = _mask(m for m in PlayMode if MODE_TEAM[m] < 0)


@register_jitable
def is_set_play(mode):
    """1.0 for the set plays a team takes with opponents kept away (kick-off, kick-in, corner, goal kick, free kick)."""
    return float((_SET_PLAY_MASK >> int(mode)) & 1)


@register_jitable
def is_indirect(mode):
    """1.0 for the indirect set plays (a goal needs another player's touch first)."""
    return float((_INDIRECT_MASK >> int(mode)) & 1)


@register_jitable
def is_pinned(mode):
    """1.0 for the set plays whose ball is held at its spot for the first ``set_play_pin_s``."""
    return float((_PINNED_MASK >> int(mode)) & 1)


@register_jitable
def in_play(mode):
    """1.0 in play on and at set plays (the ball may be played), 0.0 before kick-off, after a goal, at the end."""
    return float((_IN_PLAY_MASK >> int(mode)) & 1)


@register_jitable
def mode_team(mode):
    """+1.0 for a left team's mode, -1.0 a right team's, 0.0 neither."""
    m = int(mode)
    return float((_LEFT_MASK >> m) & 1) - float((_RIGHT_MASK >> m) & 1)


@register_jitable
def team_of(player):
    """+1.0 for players 0-10, -1.0 for 11-21, 0.0 for -1 (nobody)."""
    if player < 0:
        return 0.0
    return 1.0 if player < TEAM_SIZE else -1.0


@register_jitable
def unit_sign(x):
    """+1.0 or -1.0 with the sign of ``x`` (+1 at 0)."""
    return -1.0 if x < 0.0 else 1.0


@register_jitable
def clip(x, lo, hi):
    return min(max(x, lo), hi)


@register_jitable
def in_penalty_area(x, y, fp, attack_sign):
    """Whether ``(x, y)`` lies in the penalty area in front of the goal at ``x = attack_sign * L/2``
    (:func:`soccerzoo.envs.engine.league.in_penalty_area`)."""
    ax = attack_sign * x
    return (
        ax >= fp[F_HALF_LENGTH] - fp[F_PENALTY_DEPTH]
        and ax <= fp[F_HALF_LENGTH]
        and abs(y) <= fp[F_PENALTY_WIDTH] * 0.5
    )


@dataclass(frozen=True)
class Parameters:
    """The parameter arrays of one configuration (see the module docs)."""

    fp: np.ndarray
    ip: np.ndarray
    pp: np.ndarray
    kt: np.ndarray
    lv: np.ndarray

    def arrays(self) -> tuple[np.ndarray, ...]:
        return self.fp, self.ip, self.pp, self.kt, self.lv


def parameters(cfg: FullMatchConfig, obs_size: int = 0, autoreset: bool = False) -> Parameters:
    """The parameter arrays of ``cfg``; ``obs_size`` is each agent's observation length."""
    pitch, ball = cfg.pitch, cfg.ball
    fp = np.zeros(N_FP)
    fp[F_HALF_LENGTH], fp[F_HALF_WIDTH], fp[F_HALF_GOAL] = pitch.half_length, pitch.half_width, pitch.half_goal
    fp[F_GOAL_HEIGHT], fp[F_PENALTY_DEPTH] = pitch.goal_height, pitch.penalty_depth
    fp[F_PENALTY_WIDTH] = pitch.penalty_width
    fp[F_POST_RADIUS], fp[F_LENGTH] = pitch.post_radius, pitch.length
    fp[F_BALL_RADIUS], fp[F_ROLL_LINEAR], fp[F_ROLL_QUADRATIC] = ball.radius, ball.roll_linear, ball.roll_quadratic
    fp[F_AIR_DRAG], fp[F_RESTITUTION], fp[F_REST_SPEED] = ball.air_drag, ball.restitution, ball.rest_speed
    fp[F_GRAVITY], fp[F_GROUND_FRICTION], fp[F_BOUNCE_SPEED] = ball.gravity, ball.ground_friction, ball.bounce_speed
    fp[F_PLAYER_HEIGHT], fp[F_BODY_RADIUS], fp[F_LYING_RADIUS] = cfg.player.height, cfg.body_radius, cfg.lying_radius
    fp[F_DRIBBLE_SPEED], fp[F_COLLISION_FALL] = cfg.dribble_speed, cfg.collision_fall
    fp[F_REACH] = max(k.reach for k in KICKS)
    fp[F_HALF_TIME], fp[F_GOAL_PAUSE], fp[F_PIN] = cfg.half_time_s, cfg.goal_pause_s, cfg.set_play_pin_s
    fp[F_DROP_BALL], fp[F_FALLEN_FOUL], fp[F_GOALIE_FALLEN_FOUL] = (cfg.drop_ball_s, cfg.fallen_foul_s,
                                                                    cfg.goalie_fallen_foul_s)  # fmt: skip
    fp[F_SHAPING], fp[F_GOAL_REWARD] = cfg.shaping, cfg.goal_reward

    rows = [AGENTS.index(a) for a in cfg.controlled]
    ip = np.zeros(N_IP, dtype=np.int64)
    ip[IP_MAX_IN_AREA], ip[IP_CYCLES_PER_STEP] = cfg.max_in_own_area, cfg.cycles_per_step
    ip[IP_CONTINUOUS], ip[IP_K_NEAREST] = int(cfg.action_type == "continuous"), cfg.k_nearest
    ip[IP_NUM_AGENTS], ip[IP_OBS_SIZE], ip[IP_AUTORESET] = len(rows), obs_size, int(autoreset)
    ip[IP_BUILTIN_LEFT] = int(any(p not in rows for p in range(TEAM_SIZE)))
    ip[IP_BUILTIN_RIGHT] = int(any(p not in rows for p in range(TEAM_SIZE, NUM_PLAYERS)))
    for a, p in enumerate(rows):
        ip[IP_AGENTS + a] = p
        ip[IP_LEARNING + p] = 1

    pp = np.zeros((NUM_PLAYERS, N_PP))
    for p in range(NUM_PLAYERS):
        level = cfg.level_of(p)
        spec = level.player_spec(cfg.player)
        pp[p, PP_WALK], pp[p, PP_RUN], pp[p, PP_SIDE] = spec.walk_speed, spec.run_speed, spec.side_speed
        pp[p, PP_BACK], pp[p, PP_ACCELERATION], pp[p, PP_TURN_RATE] = spec.back_speed, spec.acceleration, spec.turn_rate
        pp[p, PP_RUN_FALL_RATE] = spec.run_fall_rate * level.fall
        pp[p, PP_GET_UP_TIME], pp[p, PP_KICK_ERROR] = spec.get_up_time, level.kick_error
        pp[p, PP_KICK_SETUP], pp[p, PP_FALL] = level.kick_setup, level.fall
        pp[p, PP_GET_UP_FAILURE] = level.get_up_failure

    kt = np.zeros((len(KICKS) + 1, N_KT))
    for code, kick in enumerate(KICKS, start=1):
        for f, name in enumerate(KT_FIELDS):
            kt[code, f] = float(getattr(kick, name))

    lv = np.zeros((2, N_LV))
    for side, key in enumerate((cfg.team, cfg.opponent)):
        level = cfg.levels[key]
        lv[side] = (level.reaction_cycles, level.shoot_range, float(level.passes), level.supporters,
                    float(level.marks), level.dive_reach)  # fmt: skip
    return Parameters(fp, ip, pp, kt, lv)


def empty_worlds(num_worlds: int) -> dict[str, np.ndarray]:
    """Zeroed world arrays of ``num_worlds`` matches (``players``, ``intents``, ``ball``, ``match``)."""
    return {
        "players": np.zeros((num_worlds, NUM_PLAYERS, N_PLAYER_FIELDS)),
        "intents": np.zeros((num_worlds, NUM_PLAYERS, N_INTENT_FIELDS)),
        "ball": np.zeros((num_worlds, N_BALL_FIELDS)),
        "match": np.zeros((num_worlds, N_MATCH_FIELDS)),
    }
