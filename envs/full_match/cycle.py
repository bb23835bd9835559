"""One cycle, one step and one reset of a full match, for one world: the kernels both APIs call.

:func:`cycle_world` is the order of a 20 ms cycle (rcssserver3d's, then the league agents'):
the built-in teams decide (:mod:`.team`), the learning players' actions become intents
(:mod:`.agents`), the players and the ball move (:mod:`.physics`) and the referee applies the
rules (:mod:`.referee`). :func:`step_world` runs ``cycles_per_step`` cycles with the same
actions, pays the rewards, restarts a finished match where the worlds reset themselves (the
batched API) and writes the observations and action masks. The loops at the bottom compile
them for one world or a range of worlds (``*_range``) and for a batch shared out to threads
(``*_parallel``); :mod:`.cuda` compiles the same functions for NVIDIA GPUs.

A step writes fresh output arrays (never written again, so tensors that share their memory
stay valid): ``obs`` ``(B, A, D)`` float32 (after any automatic restart the new match's),
``final_obs`` ``(B, A, D)`` (the observation the step ended on; automatic restarts only),
``rewards`` ``(B, A, 3)`` float32 (reward, goal term, ball-progress term), ``flags`` ``(B, 2)``
float32 (goals this step: + left, - right; 1 where the match ended), ``events`` ``(B, 13)``
float32 (each rule event's count this step), ``masks`` ``(B, A, 16)`` float32 (discrete
actions) and ``final`` ``(B, N_FINAL)`` float32 (the statistics of a match that ended this step,
zero elsewhere).

Random numbers: every cycle draws a uniform per player and three normals (the kick's errors)
from the world's own Philox stream into ``draws[w]``, whether or not they are used, so a world's
trajectory depends only on its seed and its actions.
"""

from __future__ import annotations

from numba import njit, prange
from numba.extending import register_jitable

from ..engine.rng import normal, uniform
from .agents import action_mask, continuous_intents, discrete_intents, observe
from .physics import LOW_BALL_CLEARANCE, count_kick, move_ball, move_players
from .referee import ball_free, may_kick_team, referee_cycle, reset_world
from .state import (
    B_X,
    B_Y,
    F_BALL_RADIUS,
    F_GOAL_REWARD,
    F_LENGTH,
    F_SHAPING,
    GAME_OVER,
    IP_AGENTS,
    IP_AUTORESET,
    IP_CONTINUOUS,
    IP_CYCLES_PER_STEP,
    IP_NUM_AGENTS,
    M_BALL_X_BEFORE,
    M_BALL_Y_BEFORE,
    M_CYCLES,
    M_EVENTS,
    M_MODE,
    M_PASSES_LEFT,
    M_PASSES_RIGHT,
    M_POSSESSION_LEFT,
    M_POSSESSION_RIGHT,
    M_SCORE_LEFT,
    M_SCORE_RIGHT,
    M_SHOTS_LEFT,
    M_SHOTS_RIGHT,
    N_EVENTS,
    NUM_PLAYERS,
    team_of,
)
from .team import builtin_teams

N_DRAWS = NUM_PLAYERS + 3  # a uniform per player, three normals
TRACE_FIELDS = 2  # ball x, y
# final[w, column]: the statistics of a finished match
FINAL_FIELDS = ("goals_left", "goals_right", "shots_left", "shots_right", "passes_left", "passes_right",
                "possession_left")  # fmt: skip
N_FINAL = len(FINAL_FIELDS) + N_EVENTS
R_REWARD, R_GOAL, R_PROGRESS = 0, 1, 2
FLAG_SCORED, FLAG_DONE = 0, 1


@register_jitable
def fill_draws(rng, draws, w):
    """This cycle's random numbers of world ``w``: a uniform per player, three normals."""
    for p in range(NUM_PLAYERS):
        draws[w, p] = uniform(rng, w)
    for k in range(3):
        draws[w, NUM_PLAYERS + k] = normal(rng, w)


@register_jitable
def apply_actions(players, intents, ball, match, fp, ip, pp, kt, actions, w):
    """The learning players' actions as intents: ``actions`` ``(B, A, 6)`` continuous commands, or
    ``(B, A, 1)`` skill indices (as floats: one array type serves both action types)."""
    continuous = ip[IP_CONTINUOUS] != 0
    for a in range(ip[IP_NUM_AGENTS]):
        if continuous:
            continuous_intents(players, intents, fp, ip, pp, kt, w, a, actions[w, a, 0], actions[w, a, 1],
                               actions[w, a, 2], actions[w, a, 3], actions[w, a, 4], actions[w, a, 5])  # fmt: skip
        else:
            discrete_intents(players, intents, ball, match, fp, ip, pp, w, a, int(actions[w, a, 0]))


@register_jitable
def decide_world(players, intents, ball, match, fp, ip, pp, lv, w):
    """The first part of a cycle: the built-in teams' decisions (set plays may rewrite intents after it)."""
    builtin_teams(players, intents, ball, match, fp, ip, pp, lv, w)


@register_jitable
def move_world(players, intents, ball, match, rng, draws, scratch, events, fp, ip, pp, kt, actions, has_actions,
               trace, w):  # fmt: skip
    """The rest of a cycle after the decisions: actions, physics, referee. Returns the goals
    scored this cycle (+1 left, -1 right)."""
    cycle = match[w, M_CYCLES] + 1.0  # the cycle's number, as the ball trace counts it
    every = int(trace[w, 0, 0]) if trace.shape[1] > 0 else 0
    if every > 0 and int(cycle) % every == 0:  # trace[w, 0] = (sample every, samples taken)
        n = int(trace[w, 0, 1])
        if n + 1 < trace.shape[1]:
            trace[w, n + 1, 0] = ball[w, B_X]
            trace[w, n + 1, 1] = ball[w, B_Y]
            trace[w, 0, 1] = n + 1
    free = ball_free(match, fp, w)
    kick_left = may_kick_team(match, 1.0, free, w)
    kick_right = may_kick_team(match, -1.0, free, w)
    if has_actions:
        apply_actions(players, intents, ball, match, fp, ip, pp, kt, actions, w)
    fill_draws(rng, draws, w)
    kicker, kvx, kvy, kvz, fired, kind = move_players(players, intents, ball, fp, pp, kt, draws, scratch, w, free,
                                                      kick_left, kick_right)  # fmt: skip
    if fired > 0.0:
        count_kick(ball, match, fp, w, kicker, kvx, kvy, fired, kind)
    toucher = move_ball(players, intents, ball, fp, w, kicker, kvx, kvy, kvz, fired, free)
    match[w, M_BALL_X_BEFORE] = ball[w, B_X]
    match[w, M_BALL_Y_BEFORE] = ball[w, B_Y]
    return referee_cycle(players, ball, match, fp, ip, w, toucher, events)


@register_jitable
def cycle_world(players, intents, ball, match, rng, draws, scratch, events, fp, ip, pp, kt, lv, actions, has_actions,
                trace, w):  # fmt: skip
    """One 20 ms cycle of world ``w``. Returns the goals scored (+1 left, -1 right)."""
    decide_world(players, intents, ball, match, fp, ip, pp, lv, w)
    return move_world(players, intents, ball, match, rng, draws, scratch, events, fp, ip, pp, kt, actions,
                      has_actions, trace, w)  # fmt: skip


@register_jitable
def write_views(players, ball, match, fp, ip, w, obs, masks):
    """Observations and (discrete actions) action masks of world ``w``'s agents."""
    n = ip[IP_NUM_AGENTS]
    free = ball_free(match, fp, w)
    low_ball = fp[F_BALL_RADIUS] + LOW_BALL_CLEARANCE
    for a in range(n):
        observe(players, ball, match, fp, ip, w, a, obs)
        if masks.shape[2]:
            team = team_of(ip[IP_AGENTS + a])
            action_mask(players, ball, fp, ip, w, a, may_kick_team(match, team, free, w), low_ball, masks)


@register_jitable
def write_final(match, w, final):
    """The statistics of world ``w``'s match into ``final[w]``."""
    final[w, 0] = match[w, M_SCORE_LEFT]
    final[w, 1] = match[w, M_SCORE_RIGHT]
    final[w, 2] = match[w, M_SHOTS_LEFT]
    final[w, 3] = match[w, M_SHOTS_RIGHT]
    final[w, 4] = match[w, M_PASSES_LEFT]
    final[w, 5] = match[w, M_PASSES_RIGHT]
    held = match[w, M_POSSESSION_LEFT] + match[w, M_POSSESSION_RIGHT]
    final[w, 6] = match[w, M_POSSESSION_LEFT] / held if held > 0.0 else 0.5
    for e in range(N_EVENTS):
        final[w, 7 + e] = match[w, M_EVENTS + e]


@register_jitable
def step_world(players, intents, ball, match, rng, draws, scratch, fp, ip, pp, kt, lv, actions, trace, obs, final_obs,
               rewards, flags, events, masks, final, w):  # fmt: skip
    """One environment step of world ``w``: ``cycles_per_step`` cycles with the same actions,
    the rewards, the automatic restart of a finished match (``ip[IP_AUTORESET]``) and the
    agents' observations and masks (see the module docs for the output arrays)."""
    n = ip[IP_NUM_AGENTS]
    for e in range(N_EVENTS):
        events[w, e] = 0.0
    scored = 0.0
    progress = 0.0  # the ball's progress toward +x (the left team's attack), over pitch lengths
    shaping = fp[F_SHAPING]
    for _ in range(ip[IP_CYCLES_PER_STEP]):
        ball_x = ball[w, B_X]
        scored += cycle_world(players, intents, ball, match, rng, draws, scratch, events, fp, ip, pp, kt, lv, actions,
                              True, trace, w)  # fmt: skip
        if shaping != 0.0:
            moved = ball[w, B_X] - ball_x
            if abs(moved) < 1.0:  # none across a restart (the ball placed at a spot)
                progress += moved / fp[F_LENGTH]
    for a in range(n):
        sign = team_of(ip[IP_AGENTS + a])
        goal = scored * sign * fp[F_GOAL_REWARD]
        shaped = progress * sign * shaping
        rewards[w, a, R_GOAL] = goal
        rewards[w, a, R_PROGRESS] = shaped
        rewards[w, a, R_REWARD] = goal + shaped
    done = 1.0 if int(match[w, M_MODE]) == GAME_OVER else 0.0
    flags[w, FLAG_SCORED] = scored
    flags[w, FLAG_DONE] = done
    if done > 0.0:
        write_final(match, w, final)
    else:
        for k in range(final.shape[1]):
            final[w, k] = 0.0
    if ip[IP_AUTORESET] == 0:
        write_views(players, ball, match, fp, ip, w, obs, masks)
        return
    write_views(players, ball, match, fp, ip, w, final_obs, masks)
    if done > 0.0:  # the next match starts: its first observations
        reset_world(players, intents, ball, match, fp, w, uniform(rng, w))
        if trace.shape[1]:
            trace[w, 0, 1] = 0.0
        write_views(players, ball, match, fp, ip, w, obs, masks)
    else:  # the same observations: a copy is cheaper than observing again
        for a in range(n):
            for k in range(obs.shape[2]):
                obs[w, a, k] = final_obs[w, a, k]


@register_jitable
def start_world(players, intents, ball, match, rng, fp, ip, trace, obs, masks, w):
    """A new match in world ``w`` (coin toss from its stream), and its first observations."""
    reset_world(players, intents, ball, match, fp, w, uniform(rng, w))
    if trace.shape[1]:
        trace[w, 0, 1] = 0.0
    write_views(players, ball, match, fp, ip, w, obs, masks)


# -- the compiled loops ---------------------------------------------------------------------------
# ``first``/``last`` bound a range of worlds; ``chunks`` cuts a batch into pieces that threads
# take in turn. The per-world code above is inlined into each loop.
@njit(cache=True)
def step_range(players, intents, ball, match, rng, draws, scratch, fp, ip, pp, kt, lv, actions, trace, obs, final_obs,
               rewards, flags, events, masks, final, first, last):  # fmt: skip
    for w in range(first, last):
        step_world(players, intents, ball, match, rng, draws, scratch, fp, ip, pp, kt, lv, actions, trace, obs,
                   final_obs, rewards, flags, events, masks, final, w)  # fmt: skip


@njit(cache=True, parallel=True)
def step_parallel(players, intents, ball, match, rng, draws, scratch, fp, ip, pp, kt, lv, actions, trace, obs,
                  final_obs, rewards, flags, events, masks, final, chunks):  # fmt: skip
    b = players.shape[0]
    for c in prange(chunks):
        for w in range(c * b // chunks, (c + 1) * b // chunks):
            step_world(players, intents, ball, match, rng, draws, scratch, fp, ip, pp, kt, lv, actions, trace, obs,
                       final_obs, rewards, flags, events, masks, final, w)  # fmt: skip


@njit(cache=True)
def start_range(players, intents, ball, match, rng, fp, ip, trace, obs, masks, worlds, first, last):
    for k in range(first, last):
        start_world(players, intents, ball, match, rng, fp, ip, trace, obs, masks, worlds[k])


@njit(cache=True, parallel=True)
def start_parallel(players, intents, ball, match, rng, fp, ip, trace, obs, masks, worlds, chunks):
    n = worlds.shape[0]
    for c in prange(chunks):
        for k in range(c * n // chunks, (c + 1) * n // chunks):
            start_world(players, intents, ball, match, rng, fp, ip, trace, obs, masks, worlds[k])


@njit(cache=True)
def views_range(players, ball, match, fp, ip, obs, masks, first, last):
    for w in range(first, last):
        write_views(players, ball, match, fp, ip, w, obs, masks)


@njit(cache=True)
def decide_range(players, intents, ball, match, fp, ip, pp, lv, first, last):
    """The decisions of a cycle alone (set-play selection runs its plays between the two halves)."""
    for w in range(first, last):
        decide_world(players, intents, ball, match, fp, ip, pp, lv, w)


@njit(cache=True)
def move_range(players, intents, ball, match, rng, draws, scratch, events, fp, ip, pp, kt, actions, has_actions,
               trace, scored, first, last):  # fmt: skip
    """The rest of a cycle after :func:`decide_range`; goals into ``scored[w]``."""
    for w in range(first, last):
        scored[w] = move_world(players, intents, ball, match, rng, draws, scratch, events, fp, ip, pp, kt, actions,
                               has_actions, trace, w)  # fmt: skip
