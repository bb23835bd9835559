"""Set-play selection in the full match: the seed's reward (Equation 2), the set-play executor,
case-based choice, and the ``full_match_v0`` set-play selection environment.

* ``setplay_reward``: Equation 2 computed by hand (signs, every flag alone and together,
  ``dx = 0``, ``dx_scale``) and bad inputs.
* :class:`SetplayExecutor` on constructed states (``B = 1``: reset a
  :class:`FullMatchSimulation` and edit ``sim.state``): role binding, orientation (mirror and
  shift), a hand-written corner run through its steps, every way a play ends, every condition
  leaf and operator, which intents the play writes and what the built-in team leaves alone,
  and the right side in its mirrored frame.
* :class:`CaseBase`: applicability, similarity preferences, success histories, ties, members,
  :class:`CaseWeights` checks.
* :class:`SetplaySelectionEnv`: the PettingZoo API (Parallel and AEC), spaces, observations,
  masks, action checks, determinism, ``case_based`` selection, self-play, rewards against
  Equation 2, the final infos, case histories across matches, and constructor checks.

Libraries are built from ``generate_demonstrations`` with one cluster per play idea (the
shipped clustering artefact is not used). Coordinates of hand-made states are given in the
acting side's team frame (attacking ``+x``) and turned into the simulation frame by ``side``.
"""

from __future__ import annotations

import dataclasses
import functools
import json
import math

import numpy as np
import pytest
from gymnasium import spaces
from pettingzoo.test import api_test, parallel_api_test

from soccerzoo.envs import full_match_v0
from soccerzoo.envs.full_match import setplay_reward
from soccerzoo.envs.full_match import state as L
from soccerzoo.envs.full_match.config import TEAM_SIZE, FullMatchConfig, PlayMode
from soccerzoo.envs.full_match.full_match import FullMatchParallelEnv
from soccerzoo.envs.full_match.selection import OBSERVATION_SIZE, SetplaySelectionEnv
from soccerzoo.envs.full_match.setplays.artefact import SetplayClustering, save_clustering
from soccerzoo.envs.full_match.setplays.casebase import REACH, CaseBase, CaseWeights, Decision
from soccerzoo.envs.full_match.setplays.executor import (
    LOOSE_LIMIT_S,
    MAX_SETPLAY_S,
    PASS_PATIENCE_S,
    SETUP_LIMIT_S,
    SETUP_RADIUS,
    SetplayExecutor,
    Situation,
    bind_roles,
    orient,
    situation,
)
from soccerzoo.envs.full_match.setplays.generator import generate_demonstrations
from soccerzoo.envs.full_match.setplays.language import (
    Behaviour,
    Condition,
    Placement,
    Region,
    Setplay,
    SetplayError,
    Step,
    check_setplay,
)
from soccerzoo.envs.full_match.simulation import FullMatchSimulation
from soccerzoo.envs.full_match.team import decide

pytestmark = [
    pytest.mark.filterwarnings("ignore:.*ignores reset options"),
    pytest.mark.filterwarnings("ignore:We recommend agents to be named"),
]

PM = PlayMode
R = 0.042  # ball radius
SPOT = (14.958, 5.483)  # the corner spot on the left of the attacked goal (team frame)
CYCLE = 0.02
FALSE = Condition("false")


# -- helpers: set plays ---------------------------------------------------------------------------
def owner(target: str) -> Condition:
    return Condition("ball_owner", target=target)


def leaf(op: str, **fields) -> Condition:
    return Condition(op, **fields)


def step(sid, ours, behaviours=(), condition=None, next_step=None, wait=0.0, abort_time=0.0, theirs=None):
    """A step; ``ours`` / ``theirs`` as ``{role: (x, y)}``, ``behaviours`` as ``(role, action, kw)`` tuples."""
    return Step(
        sid,
        wait,
        abort_time,
        tuple(Placement(r, x, y) for r, (x, y) in ours.items()),
        tuple(Placement(r, x, y) for r, (x, y) in (theirs or {}).items()),
        tuple(Behaviour(r, a, **kw) for r, a, kw in behaviours),
        next_step,
        condition if condition is not None else FALSE,
    )


def play(steps, ours, theirs=(), kind="offensive", mode="play_on", ball=(0.0, 0.0), abort=None, **kw) -> Setplay:
    sp = Setplay(
        kw.pop("name", "hand_made"),
        mode,
        kind,
        ball,
        tuple(ours),
        tuple(theirs),
        abort if abort is not None else Condition("false"),
        tuple(steps),
        **kw,
    )
    return check_setplay(sp)


def one_step_play(ours, theirs=None, condition=None, abort=None, abort_time=0.0, **kw) -> Setplay:
    """A single-step play of our roles ``ours`` (and their ``theirs``), as ``{role: (x, y)}``."""
    theirs = theirs or {}
    s = step(0, ours, condition=condition, abort_time=abort_time, theirs=theirs)
    return play([s], list(ours), list(theirs), abort=abort, **kw)


def corner_play(invertible=True, name="corner_test") -> Setplay:
    """A short corner: the taker passes to the receiver (step 0, on ``ball_owner(receiver)``),
    who holds the ball for half a second (step 1); aborts when they win the ball or it leaves
    their back zone."""
    abort = Condition("or", (owner("them"), Condition("not", (leaf("ball_in", region=Region.named("their_back")),))))
    s0 = step(
        0,
        {"taker": (14.6, 5.9), "receiver": (12.5, 3.5)},
        [("taker", "pass_to", {"target": "receiver"})],
        owner("receiver"),
        next_step=1,
        wait=0.5,
        abort_time=12.0,
    )
    s1 = step(1, {"receiver": (12.5, 3.5)}, [("receiver", "hold", {})], leaf("time_after", value=0.5), abort_time=8.0)
    return play(
        [s0, s1], ["taker", "receiver"], mode="corner", ball=SPOT, abort=abort, invertible=invertible, name=name
    )


# -- helpers: constructed states ------------------------------------------------------------------
def make_sim(mode=PM.PLAY_ON, ball=(0.0, 0.0), side=1, ours=None, theirs=None, seed=0, last_team=0.0, time=100.0):
    """A one-world match in ``mode`` with the ball at ``ball`` (also the set-play spot).

    ``ours`` / ``theirs`` place players of ``side`` / the other side (team index -> (x, y)),
    everything in ``side``'s team frame; the others stand far from the action (ours along
    x = -9, theirs along x = -6; our goalkeeper in its goal). ``last_team`` is in the team frame.
    """
    sim = FullMatchSimulation(FullMatchConfig(controlled=()), 1)
    sim.seed(seed)
    sim.reset()
    s, sg = sim.state, float(side)
    s.mode[:] = int(mode)
    s.mode_time[:] = 0.0
    s.time[:] = time
    s.play_cycles[:] = round(time / CYCLE)
    s.bx[:], s.by[:], s.bz[:] = ball[0] * sg, ball[1] * sg, R
    s.spot_x[:], s.spot_y[:] = ball[0] * sg, ball[1] * sg
    s.last_team[:] = last_team * sg
    us = 0 if side > 0 else TEAM_SIZE
    them = TEAM_SIZE - us
    pos = {us + k: (-9.0, -8.0 + 1.6 * k) for k in range(TEAM_SIZE)}
    pos[us] = (-14.2, 0.0)
    pos.update({them + k: (-6.0, -8.0 + 1.6 * k) for k in range(TEAM_SIZE)})
    pos.update({us + k: p for k, p in (ours or {}).items()})
    pos.update({them + k: p for k, p in (theirs or {}).items()})
    for p, (x, y) in pos.items():
        s.x[p, 0], s.y[p, 0] = x * sg, y * sg
    return sim


def advance(sim, cycles):
    """Move the simulation's cycle count (``sim.cycle``) on by ``cycles`` without playing them."""
    sim.match[:, L.M_CYCLES] += cycles


def start(sim, sp, side=1) -> SetplayExecutor:
    ex = SetplayExecutor(sim, side).attach()
    ex.start(orient(sp, situation(sim.state, side).ball))
    return ex


def run_until_end(sim, ex, cycles=3000):
    """Step the simulation until the play ends; ``(outcome, step ids seen)``."""
    seen = []
    for _ in range(cycles):
        sim.step()
        out = ex.update()
        if out is not None:
            return out, seen
        seen.append(ex.run.step.id)
    return None, seen


def corner_sim(seed, side=1):
    """Our corner (``side``'s), taker and receiver next to their first places, opponents far."""
    mode = PM.CORNER_KICK_LEFT if side > 0 else PM.CORNER_KICK_RIGHT
    return make_sim(mode, SPOT, side, ours={9: (14.5, 5.9), 8: (12.3, 3.6)}, seed=seed, last_team=-1.0)


def make_situation(ball=(0.0, 0.0), ours=None, theirs=None, mode="play_on", mode_team=0) -> Situation:
    """A situation of the left side: players as in :func:`make_sim` unless placed."""
    o = np.array([(-9.0, -8.0 + 1.6 * k) for k in range(TEAM_SIZE)])
    o[0] = (-14.2, 0.0)
    t = np.array([(-6.0, -8.0 + 1.6 * k) for k in range(TEAM_SIZE)])
    for k, p in (ours or {}).items():
        o[k] = p
    for k, p in (theirs or {}).items():
        t[k] = p
    standing = np.ones(TEAM_SIZE, dtype=bool)
    return Situation(1, mode, mode_team, ball, R, o, t, standing, standing.copy())


# -- helpers: environments ------------------------------------------------------------------------
@functools.cache
def idea_library(n: int = 60, seed: int = 0) -> SetplayClustering:
    """The generated demonstrations, one cluster per play idea (sorted by name)."""
    sps = generate_demonstrations(n, seed)
    ideas = sorted({sp.idea for sp in sps})
    return SetplayClustering(sps, [ideas.index(sp.idea) for sp in sps], len(ideas))


def make_env(**kw) -> SetplaySelectionEnv:
    kw.setdefault("half_time_s", 10.0)
    return full_match_v0.parallel_env(control="setplay", setplays=idea_library(), **kw)


def first_valid(infos, agents, rng=None) -> dict:
    """A valid action per agent: a random (or the first) allowed cluster where it decides, else 0."""
    out = {}
    for a in agents:
        allowed = np.flatnonzero(infos[a]["action_mask"])
        if not infos[a]["deciding"] or allowed.size == 0:
            out[a] = 0
        else:
            out[a] = int(rng.choice(allowed)) if rng is not None else int(allowed[0])
    return out


def play_match(env, seed, policy=None, max_steps=500):
    """A whole match; a list of ``(actions, obs, rewards, terms, details)`` (the first: reset),
    ``details`` the environment's :attr:`details` after the step (infos keep numbers only)."""
    rng = np.random.default_rng(1)
    obs, infos = env.reset(seed=seed)
    out = [(None, obs, None, None, dict(env.details))]
    for _ in range(max_steps):
        if not env.agents:
            return out
        actions = policy(infos, env.agents) if policy is not None else first_valid(infos, env.agents, rng)
        obs, rew, term, trunc, infos = env.step(actions)
        assert not any(trunc.values())
        out.append((actions, obs, rew, term, dict(env.details)))
    raise AssertionError("the match did not end")


def trajectory(record) -> tuple:
    """What must repeat: observations, rewards and every agent's set-play entries and masks."""
    obs = [np.concatenate([o[a] for a in sorted(o)]) for _, o, _, _, _ in record]
    rew = [sorted(r.items()) for _, _, r, _, _ in record[1:]]
    ended = [[(a, e) for a in sorted(i) for e in i[a]["setplays"]] for *_, i in record]
    masks = [[(a, i[a]["deciding"], i[a]["action_mask"].tolist()) for a in sorted(i)] for *_, i in record]
    return np.concatenate(obs), rew, ended, masks


def same_trajectory(a, b) -> bool:
    ta, tb = trajectory(a), trajectory(b)
    return ta[0].shape == tb[0].shape and np.array_equal(ta[0], tb[0]) and ta[1:] == tb[1:]


# ================================================================================================
# 1. The seed's Equation 2
# ================================================================================================
@pytest.mark.parametrize(
    "dx, flags, expected",
    [
        (2.0, (0, 0, 0, 0), 4.0),
        (-2.0, (0, 0, 0, 0), -4.0),
        (3.0, (1, 0, 0, 0), 8.0 * 11.0),
        (3.0, (0, 1, 0, 0), 8.0 * 11.0),
        (1.0, (0, 0, 1, 0), 2.0 * 4.0),
        (1.0, (0, 0, 0, 1), 2.0 * 1.5),
        (-1.0, (0, 0, 0, 1), -2.0 * 1.5),
        (2.0, (1, 0, 1, 0), 4.0 * 14.0),  # scored and the play succeeded
        (-2.0, (0, 1, 0, 1), -4.0 * 11.5),  # conceded and the play failed
        (0.5, (1, 1, 1, 1), math.sqrt(2.0) * (1 + 20 + 3 + 0.5)),
        (-10.0, (0, 0, 1, 0), -1024.0 * 4.0),
    ],
)
def test_reward_is_equation_2(dx, flags, expected):
    assert setplay_reward(dx, *flags) == pytest.approx(expected, rel=1e-12)
    assert setplay_reward(dx, *map(bool, flags)) == pytest.approx(expected, rel=1e-12)


def test_reward_zero_move_and_scale():
    for flags in ((0, 0, 0, 0), (1, 1, 1, 1), (True, False, True, False)):
        assert setplay_reward(0.0, *flags) == 0.0
        assert setplay_reward(-0.0, *flags, dx_scale=0.3) == 0.0
    # dx_scale multiplies dx first: a 30 m move at 0.2 is a 6 m move at 1.0
    assert setplay_reward(30.0, False, False, True, False, dx_scale=0.2) == pytest.approx(2.0**6 * 4.0)
    assert setplay_reward(-30.0, False, False, False, True, dx_scale=0.2) == pytest.approx(-(2.0**6) * 1.5)
    assert setplay_reward(3.0, 0, 0, 0, 0, dx_scale=2.0) == pytest.approx(setplay_reward(6.0, 0, 0, 0, 0))
    # numpy flags and numbers are fine
    assert setplay_reward(np.float32(1.0), np.bool_(True), 0, np.int64(0), 0) == pytest.approx(22.0)
    assert isinstance(setplay_reward(1.0, 0, 0, 0, 0), float)


@pytest.mark.parametrize(
    "args, kwargs, name",
    [
        ((float("nan"), 0, 0, 0, 0), {}, "delta_x"),
        ((float("inf"), 0, 0, 0, 0), {}, "delta_x"),
        ((-float("inf"), 0, 0, 0, 0), {}, "delta_x"),
        (("1.0", 0, 0, 0, 0), {}, "delta_x"),
        ((None, 0, 0, 0, 0), {}, "delta_x"),
        ((True, 0, 0, 0, 0), {}, "delta_x"),
        ((1.0, 2, 0, 0, 0), {}, "goal_scored"),
        ((1.0, 0, -1, 0, 0), {}, "goal_conceded"),
        ((1.0, 0, 0, "yes", 0), {}, "setplay_succeeded"),
        ((1.0, 0, 0, 0, 0.5), {}, "setplay_failed"),
        ((1.0, 0, 0, 0, None), {}, "setplay_failed"),
        ((1.0, 0, 0, 0, 0), {"dx_scale": float("nan")}, "dx_scale"),
        ((1.0, 0, 0, 0, 0), {"dx_scale": "2"}, "dx_scale"),
    ],
)
def test_reward_bad_input_names_the_argument(args, kwargs, name):
    with pytest.raises(ValueError, match=name):
        setplay_reward(*args, **kwargs)


# ================================================================================================
# 2. The executor on constructed states
# ================================================================================================
def test_bind_roles_nearest_and_goalkeeper_only_in_its_area():
    players = np.array([(-14.2, 0.0)] + [(-9.0, -8.0 + 1.6 * k) for k in range(1, TEAM_SIZE)])
    players[4] = (0.0, 0.0)
    players[7] = (5.0, 1.0)
    standing = np.ones(TEAM_SIZE, dtype=bool)
    assert bind_roles({"a": (0.3, 0.2), "b": (4.0, 1.0)}, players, standing, True) == {"a": 4, "b": 7}
    # greedy by distance: the closest pair first, the other role takes the next nearest player
    assert bind_roles({"a": (4.5, 1.0), "b": (5.2, 1.0)}, players, standing, True) == {"b": 7, "a": 4}
    # a position in our penalty area may take the goalkeeper ...
    assert bind_roles({"k": (-14.4, 0.5)}, players, standing, True) == {"k": 0}
    # ... one outside it never does, even with the keeper right there
    out = players.copy()
    out[0] = (-10.0, 0.0)
    assert bind_roles({"k": (-10.0, 0.1)}, out, standing, True)["k"] != 0
    # the opponents' goalkeeper may take any position (keeper_only_in_area False)
    assert bind_roles({"k": (-10.0, 0.1)}, out, standing, False) == {"k": 0}
    # a fallen player costs 5 m more
    down = standing.copy()
    down[4] = False
    players[5] = (2.0, 0.0)
    assert bind_roles({"a": (0.3, 0.2)}, players, down, True) == {"a": 5}
    # with every field player taken, the keeper is the last resort
    places = {f"r{k}": (5.0 + k, 0.0) for k in range(TEAM_SIZE)}
    bound = bind_roles(places, players, standing, True)
    assert sorted(bound.values()) == list(range(TEAM_SIZE))


def test_start_binds_roles_to_the_nearest_players():
    sim = make_sim(ours={3: (2.0, 1.0), 6: (5.0, -2.0)}, theirs={4: (3.0, 3.0), 0: (14.0, 0.0)})
    sp = one_step_play({"a": (2.2, 1.1), "b": (5.0, -2.5)}, {"x": (3.5, 3.0), "gk": (13.5, 0.2)})
    ex = start(sim, sp)
    assert ex.run.roles == {"a": 3, "b": 6}
    assert ex.run.opponents == {"x": 4, "gk": 0}
    # the team's players of the play are reserved; an offensive play keeps the others off the ball
    assert np.flatnonzero(np.asarray(ex.team.reserved[:, 0])).tolist() == [3, 6]
    assert float(ex.team.hands_off[0]) == 1.0
    # a defensive play reserves its players but leaves the ball to the team
    sim2 = make_sim(ours={3: (2.0, 1.0), 6: (5.0, -2.0)})
    ex2 = start(sim2, one_step_play({"a": (2.2, 1.1)}, kind="defensive"))
    assert float(ex2.team.hands_off[0]) == 0.0 and float(ex2.team.reserved[3, 0]) == 1.0


def test_orient_mirrors_invertible_plays_and_shifts_by_the_ball():
    sp = corner_play(invertible=True)
    same = orient(sp, SPOT)
    assert not same.mirrored and same.offset == pytest.approx((0.0, 0.0))
    other = orient(sp, (SPOT[0], -SPOT[1]))
    assert other.mirrored and other.offset == pytest.approx((0.0, 0.0))
    assert other.setplay.ball == (SPOT[0], -SPOT[1])
    assert other.setplay.steps[0].ours[1] == Placement("receiver", 12.5, -3.5)
    assert other.point((12.5, -3.5)) == pytest.approx((12.5, -3.5))
    # a ball near the x axis (|y| <= 0.5) is on neither side: no mirror, only a shift
    near = orient(sp, (10.0, -0.4))
    assert not near.mirrored and near.offset == pytest.approx((10.0 - SPOT[0], -0.4 - SPOT[1]))
    # shifts move placements and boxes; named zones stay; points are clipped into the pitch
    shifted = orient(sp, (12.0, 3.0))
    assert not shifted.mirrored
    dx, dy = 12.0 - SPOT[0], 3.0 - SPOT[1]
    assert shifted.offset == pytest.approx((dx, dy))
    assert shifted.point((12.5, 3.5)) == pytest.approx((12.5 + dx, 3.5 + dy))
    box = Region(1.0, 2.0, 3.0, 4.0)
    assert shifted.region(box) == Region(1.0 + dx, 2.0 + dx, 3.0 + dy, 4.0 + dy)
    zone = Region.named("their_back")
    assert shifted.region(zone) is zone
    assert orient(sp, (-10.0, 9.5)).point((14.6, 9.0)) == pytest.approx((14.6 - 10.0 - SPOT[0], 9.8))


def test_orient_never_mirrors_a_non_invertible_play():
    sp = corner_play(invertible=False)
    o = orient(sp, (SPOT[0], -SPOT[1]))
    assert not o.mirrored and o.setplay is sp
    assert o.offset == pytest.approx((0.0, -2 * SPOT[1]))
    # the placements only move with the ball: the receiver, 2 m inside the corner's y, stays so
    assert o.point((12.5, 3.5)) == pytest.approx((12.5, 3.5 - 2 * SPOT[1]))


def test_start_orients_the_play_to_a_ball_on_the_other_side():
    sim = make_sim(PM.CORNER_KICK_LEFT, (SPOT[0], -SPOT[1]), ours={9: (14.5, -5.9), 8: (12.3, -3.6)})
    ex = start(sim, corner_play(invertible=True))
    assert ex.run.oriented.mirrored and ex.run.roles == {"taker": 9, "receiver": 8}


@pytest.mark.parametrize("side", [1, -1])
def test_corner_play_runs_through_its_steps(side):
    """Participants next to their places, opponents far away: the pass reaches the receiver
    (the transition on ``ball_owner``), who holds it; the play finishes, a success."""
    results = []
    for seed in range(4):
        sim = corner_sim(seed, side)
        ex = start(sim, corner_play(), side)
        assert ex.run.roles == {"taker": 9, "receiver": 8}
        out, seen = run_until_end(sim, ex)
        assert out is not None
        results.append(out)
        if out.succeeded:
            assert out.reason == "finished" and out.steps_done == 2
            assert 0 in seen and 1 in seen  # it went through both steps
            assert not out.failed and not out.goal_scored and not out.goal_conceded
            assert float(sim.state.last_team[0]) == float(side)  # our team touched the ball last
    assert sum(o.succeeded for o in results) >= 2, results
    assert ex.run is None and float(np.asarray(ex.team.reserved).sum()) == 0.0  # cleared at the end


def test_transition_moves_to_the_next_step_and_reserves_its_players():
    sp = play(
        [
            step(0, {"a": (0.0, 0.0), "b": (3.0, 3.0)}, condition=leaf("time_after", value=0.1), next_step=5),
            step(5, {"b": (3.0, 3.0)}),
        ],
        ["a", "b"],
    )
    sim = make_sim(ours={9: (0.0, 0.0), 8: (3.0, 3.0)})
    ex = start(sim, sp)
    assert np.flatnonzero(np.asarray(ex.team.reserved[:, 0])).tolist() == [8, 9]
    assert ex.update() is None and ex.run.step.id == 0  # no cycle has passed yet
    advance(sim, 4)
    assert ex.update() is None and ex.run.step.id == 0  # 0.08 s: not yet
    advance(sim, 1)
    assert ex.update() is None and ex.run.step.id == 5 and ex.run.steps_done == 1
    # only the new step's players stay reserved: a goes back to the team
    assert np.flatnonzero(np.asarray(ex.team.reserved[:, 0])).tolist() == [8]
    assert float(ex.team.hands_off[0]) == 1.0


def test_wait_time_delays_the_transition():
    sp = play([step(0, {"a": (0.0, 0.0)}, condition=Condition("true"), wait=1.0)], ["a"])
    sim = make_sim(ours={9: (0.0, 0.0)})
    ex = start(sim, sp)
    advance(sim, 49)
    assert ex.update() is None
    advance(sim, 1)
    out = ex.update()
    assert out.result == "succeeded" and out.reason == "finished" and out.steps_done == 1
    assert out.duration_s == pytest.approx(1.0)


def test_abort_condition_fails_the_play():
    sp = one_step_play({"a": (-3.0, 0.0)}, abort=owner("them"))
    sim = make_sim(ball=(2.0, 0.0), ours={9: (-3.0, 0.0)}, theirs={9: (2.2, 0.0)})
    ex = start(sim, sp)
    out, _ = run_until_end(sim, ex, cycles=50)
    assert out.result == "failed" and out.reason == "abort_condition" and out.failed and not out.succeeded
    assert out.steps_done == 0 and out.duration_s < 0.5
    # the same play with nobody of theirs near the ball does not abort
    sim = make_sim(ball=(2.0, 0.0), ours={9: (-3.0, 0.0)})
    ex = start(sim, sp)
    sim.step()
    assert ex.update() is None


def test_abort_time_and_the_longest_play():
    sp = one_step_play({"a": (0.0, 0.0)}, abort_time=1.0)
    sim = make_sim(ours={9: (0.0, 0.0)})
    ex = start(sim, sp)
    advance(sim, 50)  # exactly 1.0 s: not yet longer than the abort time
    assert ex.update() is None
    advance(sim, 1)
    out = ex.update()
    assert (out.result, out.reason) == ("failed", "abort_time")
    # no abort time: the play fails once it runs longer than MAX_SETPLAY_S
    sim = make_sim(ours={9: (0.0, 0.0)})
    ex = start(sim, one_step_play({"a": (0.0, 0.0)}))
    advance(sim, round(MAX_SETPLAY_S / CYCLE))
    assert ex.update() is None
    advance(sim, 1)
    out = ex.update()
    assert (out.result, out.reason) == ("failed", "too_long")


def test_abort_time_in_a_real_run():
    sim = make_sim(ours={9: (0.0, 0.0)}, ball=(-5.0, 0.0))
    ex = start(sim, one_step_play({"a": (0.0, 0.0)}, abort_time=0.6))
    out, _ = run_until_end(sim, ex, cycles=100)
    assert (out.result, out.reason) == ("failed", "abort_time") and out.duration_s == pytest.approx(0.62)


@pytest.mark.parametrize("side", [1, -1])
def test_a_goal_by_the_team_ends_the_play_succeeded(side):
    """A ball rolling into the goal the side attacks (team frame +x), nobody near it."""
    sim = make_sim(ball=(14.3, 0.2), side=side, ours={9: (10.0, 3.0)}, theirs={0: (5.0, -9.0)}, last_team=1.0)
    s = sim.state
    s.bvx[:] = 4.0 * side
    s.last_player[:] = 9 if side > 0 else 20
    ex = start(sim, one_step_play({"a": (10.0, 3.0)}), side)
    out, _ = run_until_end(sim, ex, cycles=100)
    assert out.result == "succeeded" and out.reason == "goal_scored"
    assert out.goal_scored and not out.goal_conceded
    assert (int(s.score_left[0]), int(s.score_right[0])) == ((1, 0) if side > 0 else (0, 1))


def test_a_goal_against_ends_the_play_failed():
    sim = make_sim(ball=(-14.3, 0.2), ours={0: (-5.0, 9.0), 9: (0.0, 0.0)}, last_team=-1.0)
    sim.state.bvx[:] = -4.0
    sim.state.last_player[:] = 20
    ex = start(sim, one_step_play({"a": (0.0, 0.0)}, kind="defensive"))
    out, _ = run_until_end(sim, ex, cycles=100)
    assert (out.result, out.reason, out.goal_scored, out.goal_conceded) == ("failed", "goal_conceded", False, True)


def kick_in_outcome(kind, last_team, side=1):
    """The ball rolls over the touch line after a touch by ``last_team`` (team frame)."""
    sim = make_sim(ball=(0.0, 9.8), side=side, ours={9: (-3.0, 0.0)}, last_team=last_team)
    sim.state.bvy[:] = 3.0 * side
    ex = start(sim, one_step_play({"a": (-3.0, 0.0)}, kind=kind), side)
    out, _ = run_until_end(sim, ex, cycles=50)
    return out, situation(sim.state, side)


@pytest.mark.parametrize("side", [1, -1])
def test_restarts_end_plays(side):
    # offensive: their restart is a failure, our own an interruption
    out, sit = kick_in_outcome("offensive", last_team=1.0, side=side)
    assert (sit.mode, sit.mode_team) == ("kick_in", -1)
    assert (out.result, out.reason) == ("failed", "their_restart")
    out, sit = kick_in_outcome("offensive", last_team=-1.0, side=side)
    assert (sit.mode, sit.mode_team) == ("kick_in", 1)
    assert (out.result, out.reason) == ("interrupted", "own_restart") and not out.succeeded and not out.failed
    # defensive: our restart is a success
    out, sit = kick_in_outcome("defensive", last_team=-1.0, side=side)
    assert (sit.mode, sit.mode_team) == ("kick_in", 1)
    assert (out.result, out.reason) == ("succeeded", "won_restart") and not out.goal_scored


def test_end_of_the_match_interrupts_the_play():
    sim = make_sim(ours={9: (0.0, 0.0)}, time=2 * 300.0 - 0.1)
    sim.state.second_half[:] = 1.0
    ex = start(sim, one_step_play({"a": (0.0, 0.0)}))
    out, _ = run_until_end(sim, ex, cycles=20)
    assert (out.result, out.reason) == ("interrupted", "pause")
    assert int(sim.state.mode[0]) == int(PM.GAME_OVER)


def half_time_outcome(kind, side, second_half_kicker):
    """A play running when the first half ends; ``second_half_kicker`` +1: ``side`` kicks off the
    second half, -1: the other side does."""
    sim = make_sim(side=side, ours={9: (0.0, 0.0)}, time=300.0 - 0.1)
    sim.state.first_kick_off[:] = -second_half_kicker * side  # the second half's kick-off: -first_kick_off
    ex = start(sim, one_step_play({"a": (0.0, 0.0)}, kind=kind), side)
    out, _ = run_until_end(sim, ex, cycles=20)
    assert int(sim.state.second_half[0]) == 1 and situation(sim.state, side).mode == "kick_off"
    assert situation(sim.state, side).mode_team == second_half_kicker
    return out


@pytest.mark.parametrize("side", [1, -1])
def test_half_time_interrupts_an_offensive_play_of_the_second_half_kicker(side):
    out = half_time_outcome("offensive", side, +1)
    assert out.result == "interrupted" and not out.succeeded and not out.failed


@pytest.mark.parametrize("kind, kicker", [("offensive", -1), ("defensive", -1), ("defensive", 1)])
@pytest.mark.parametrize("side", [1, -1])
def test_half_time_interrupts_the_play(kind, kicker, side):
    out = half_time_outcome(kind, side, kicker)
    assert out.result == "interrupted" and not out.succeeded and not out.failed


# -- conditions ------------------------------------------------------------------------------------
def condition_executor(mode=PM.PLAY_ON, kind="offensive", ball=(0.0, 0.0), side=1, mode_kind=None):
    """An executor running a play with our roles a (player 9), b (player 8) and their x (their 4)."""
    sim = make_sim(mode, ball, side, ours={9: (0.0, 0.0), 8: (6.0, 0.0)}, theirs={4: (3.0, 5.0)})
    sp = one_step_play(
        {"a": (0.0, 0.0), "b": (6.0, 0.0)}, {"x": (3.0, 5.0)}, kind=kind, mode=mode_kind or "play_on", ball=ball
    )
    ex = start(sim, sp, side)
    assert ex.run.roles == {"a": 9, "b": 8} and ex.run.opponents == {"x": 4}
    return sim, ex


def holds(sim, ex, c, t=0.0, side=1):
    return ex._holds(c, situation(sim.state, side), t)


def place(sim, team_index, x, y, side=1, theirs=False):
    row = team_index + (0 if (side > 0) != theirs else TEAM_SIZE)
    sim.state.x[row, 0], sim.state.y[row, 0] = x * side, y * side


def test_conditions_ball_in_and_player_in():
    sim, ex = condition_executor()
    box = Region(-1.0, 1.0, -1.0, 1.0)
    assert holds(sim, ex, leaf("ball_in", region=box))
    assert not holds(sim, ex, leaf("ball_in", region=Region(2.0, 3.0, -1.0, 1.0)))
    assert holds(sim, ex, leaf("ball_in", region=Region.named("their_front")))  # x in [0, 5)
    assert not holds(sim, ex, leaf("ball_in", region=Region.named("their_back")))
    assert holds(sim, ex, leaf("ball_in", region=Region.named("their_front/center_left")))  # y in [0, 3.33)
    assert not holds(sim, ex, leaf("ball_in", region=Region.named("far_right")))
    assert holds(sim, ex, leaf("player_in", role="b", region=Region(5.0, 7.0, -1.0, 1.0)))
    assert not holds(sim, ex, leaf("player_in", role="b", region=box))
    assert holds(sim, ex, leaf("player_in", role="x", region=Region(2.0, 4.0, 4.0, 6.0)))
    place(sim, 4, 0.0, -5.0, theirs=True)
    assert not holds(sim, ex, leaf("player_in", role="x", region=Region(2.0, 4.0, 4.0, 6.0)))
    assert holds(sim, ex, leaf("player_in", role="x", region=Region.named("middle_right")))  # y in [-6.7, -3.3]


def test_region_conditions_follow_the_shift_of_the_play():
    """A box is shifted with the play (the demonstrated ball onto the ball), a named zone is not."""
    sim = make_sim(ball=(5.0, 2.0), ours={9: (5.0, 2.0)})
    sp = one_step_play({"a": (0.0, 0.0)}, ball=(0.0, 0.0))  # demonstrated at the centre
    ex = start(sim, sp)
    assert ex.run.oriented.offset == pytest.approx((5.0, 2.0))
    assert holds(sim, ex, leaf("ball_in", region=Region(-0.5, 0.5, -0.5, 0.5)))  # around the demonstrated ball
    assert not holds(sim, ex, leaf("ball_in", region=Region(4.5, 5.5, 1.5, 2.5)))  # shifted away from the ball
    assert holds(sim, ex, leaf("ball_in", region=Region.named("their_middle")))  # x in [5, 10): not shifted


def test_conditions_ball_owner():
    sim, ex = condition_executor()
    assert holds(sim, ex, owner("us")) and holds(sim, ex, owner("a"))
    assert not holds(sim, ex, owner("them")) and not holds(sim, ex, owner("b"))
    sim.state.bz[:] = 0.5  # a high ball has no owner
    assert not holds(sim, ex, owner("us")) and not holds(sim, ex, owner("them"))
    sim.state.bz[:] = R
    sim.state.down[9, 0] = 1.0  # a fallen player does not own the ball
    assert not holds(sim, ex, owner("a"))
    sim.state.down[9, 0] = 0.0
    place(sim, 9, -0.6, 0.0)  # 0.6 m away: too far
    assert not holds(sim, ex, owner("us"))
    place(sim, 4, 0.2, 0.1, theirs=True)
    assert holds(sim, ex, owner("them")) and not holds(sim, ex, owner("us"))


def test_conditions_can_shoot():
    sim, ex = condition_executor(ball=(7.0, 1.0))
    place(sim, 9, 6.8, 1.0)
    assert holds(sim, ex, leaf("can_shoot", role="a"))  # 8.06 m from the goal's centre
    assert not holds(sim, ex, leaf("can_shoot", role="b"))  # b does not have the ball
    sim, ex = condition_executor(ball=(5.5, 0.0))
    place(sim, 9, 5.3, 0.0)
    assert not holds(sim, ex, leaf("can_shoot", role="a"))  # 9.5 m: out of range


def test_conditions_can_pass_with_the_lane_free_and_blocked():
    sim, ex = condition_executor()
    c = leaf("can_pass", role="a", target="b")
    assert holds(sim, ex, c)  # a on the ball, b 6 m away, x 5 m off the line
    assert not holds(sim, ex, leaf("can_pass", role="b", target="a"))  # b does not have the ball
    place(sim, 4, 3.0, 0.8, theirs=True)  # within 1 m of the lane
    assert not holds(sim, ex, c)
    place(sim, 4, 3.0, 1.2, theirs=True)  # just outside it
    assert holds(sim, ex, c)
    place(sim, 8, 2.0, 0.0)  # too close for a pass
    assert not holds(sim, ex, c)
    place(sim, 8, 14.5, 0.0)  # too far
    assert not holds(sim, ex, c)
    place(sim, 8, 10.0, 0.0)
    assert holds(sim, ex, c)
    sim.state.down[8, 0] = 2.0  # a fallen receiver
    assert not holds(sim, ex, c)


def test_conditions_time_after_and_logic():
    sim, ex = condition_executor()
    t3 = leaf("time_after", value=3.0)
    assert not holds(sim, ex, t3, t=2.98) and holds(sim, ex, t3, t=3.0) and holds(sim, ex, t3, t=10.0)
    yes, no = Condition("true"), Condition("false")
    assert holds(sim, ex, yes) and not holds(sim, ex, no)
    assert holds(sim, ex, Condition("not", (no,))) and not holds(sim, ex, Condition("not", (yes,)))
    assert holds(sim, ex, Condition("and", (yes, owner("a")))) and not holds(sim, ex, Condition("and", (yes, no)))
    assert holds(sim, ex, Condition("or", (no, owner("a")))) and not holds(sim, ex, Condition("or", (no, no)))
    nested = Condition("and", (Condition("or", (no, t3)), Condition("not", (owner("them"),))))
    assert holds(sim, ex, nested, t=3.5) and not holds(sim, ex, nested, t=1.0)


@pytest.mark.parametrize("side", [1, -1])
def test_conditions_play_mode_by_kind(side):
    ours_corner = PM.CORNER_KICK_LEFT if side > 0 else PM.CORNER_KICK_RIGHT
    their_corner = PM.CORNER_KICK_RIGHT if side > 0 else PM.CORNER_KICK_LEFT
    corner, play_on = leaf("play_mode", mode="corner"), leaf("play_mode", mode="play_on")
    sim, ex = condition_executor(ours_corner, "offensive", side=side, mode_kind="corner")
    assert holds(sim, ex, corner, side=side) and not holds(sim, ex, play_on, side=side)
    sim, ex = condition_executor(their_corner, "offensive", side=side, mode_kind="corner")
    assert not holds(sim, ex, corner, side=side)  # their corner is not an offensive play's corner
    sim, ex = condition_executor(their_corner, "defensive", side=side, mode_kind="corner")
    assert holds(sim, ex, corner, side=side)
    sim, ex = condition_executor(ours_corner, "defensive", side=side, mode_kind="corner")
    assert not holds(sim, ex, corner, side=side)
    for kind in ("offensive", "defensive"):
        sim, ex = condition_executor(PM.PLAY_ON, kind, side=side)
        assert holds(sim, ex, play_on, side=side) and not holds(sim, ex, corner, side=side)
        assert not holds(sim, ex, leaf("play_mode", mode="kick_in"), side=side)


def test_condition_updates_drive_the_transition():
    """``update`` takes the transition exactly when the step's condition starts to hold."""
    arrived = leaf("player_in", role="b", region=Region(-1.0, 1.0, -1.0, 1.0))
    sp = play([step(0, {"a": (0.0, 0.0), "b": (6.0, 0.0)}, condition=arrived)], ["a", "b"])
    sim = make_sim(ours={9: (0.0, 0.0), 8: (6.0, 0.0)})
    ex = start(sim, sp)
    advance(sim, 1)
    assert ex.update() is None
    place(sim, 8, 0.5, 0.5)
    advance(sim, 1)
    out = ex.update()
    assert (out.result, out.reason) == ("succeeded", "finished")


# -- intents ---------------------------------------------------------------------------------------
def builtin_intents(sim):
    """Let both built-in teams decide; a copy of the intents."""
    for side in range(2):
        decide(sim.players, sim.intents, sim.ball, sim.match, *sim.params.arrays()[:3], sim.params.lv, side, 0)
    return {k: np.array(v, copy=True) for k, v in vars(sim.intents_view).items()}


@pytest.mark.parametrize("side", [1, -1])
def test_intents_only_for_the_current_steps_players(side):
    """Step 0 has only ``a``; ``b`` joins in step 1: in step 0 only a's row changes."""
    sp = play(
        [
            step(0, {"a": (1.0, 2.0)}, condition=Condition("false"), next_step=1, wait=5.0),
            step(1, {"a": (1.0, 2.0), "b": (4.0, -3.0)}),
        ],
        ["a", "b"],
        ball=(-3.0, 0.0),
    )
    sim = make_sim(side=side, ours={9: (0.0, 0.0), 8: (4.0, -2.0)}, ball=(-3.0, 0.0))
    ex = start(sim, sp, side)
    assert ex.run.roles == {"a": 9, "b": 8}
    before = builtin_intents(sim)
    ex._hook(sim)
    after = {k: np.asarray(v) for k, v in vars(sim.intents_view).items()}
    row_a = 9 if side > 0 else 20
    changed = sorted({int(r) for k in before for r in np.flatnonzero(np.any(before[k] != after[k], axis=1))})
    assert changed == [row_a]
    # a walks to its place (simulation frame), facing the ball, no kick
    assert (after["tx"][row_a, 0], after["ty"][row_a, 0]) == pytest.approx((1.0 * side, 2.0 * side))
    assert after["kick"][row_a, 0] == 0.0
    heading_team = math.atan2(0.0 - 0.0, -3.0 - 0.0)  # toward the ball, team frame
    sim_heading = after["th"][row_a, 0] + (0.0 if side > 0 else math.pi)
    assert math.cos(sim_heading - heading_team) == pytest.approx(1.0)
    # no play running: the hook writes nothing
    ex.clear()
    before = builtin_intents(sim)
    ex._hook(sim)
    assert all(np.array_equal(before[k], np.asarray(v)) for k, v in vars(sim.intents_view).items())


def test_behaviour_intents_after_the_wait():
    """Once ``wait_time`` has passed the behaviours run: a pass to a teammate asks for a kick toward it."""
    s0 = step(0, {"a": (0.0, 0.0), "b": (6.0, 0.0)}, [("a", "pass_to", {"target": "b"})], wait=0.4)
    sp = play([s0], ["a", "b"])
    sim = make_sim(ours={9: (-0.2, 0.0), 8: (6.0, 0.0)})
    ex = start(sim, sp)
    builtin_intents(sim)
    ex._hook(sim)
    assert float(sim.intents_view.kick[9, 0]) == 0.0  # still waiting
    advance(sim, 20)
    ex._hook(sim)
    assert float(sim.intents_view.kick[9, 0]) == 1.0  # a short pass (6 m, along the ground)
    assert float(sim.intents_view.kick_dir[9, 0]) == pytest.approx(0.0, abs=1e-9)
    assert float(sim.intents_view.kick_dist[9, 0]) == pytest.approx(6.0)


def chasers(sim, ball, team_rows=range(TEAM_SIZE)):
    """Rows of the left team the built-in team sends to the ball (target within 0.3 m of it)."""
    it = builtin_intents(sim)
    return [r for r in team_rows if math.hypot(it["tx"][r, 0] - ball[0], it["ty"][r, 0] - ball[1]) < 0.3]


def test_builtin_team_keeps_off_the_ball_during_an_offensive_play():
    ball = (3.0, 8.0)
    ours = {5: (2.4, 7.6), 9: (-3.0, 0.0), 8: (-2.0, -5.0)}
    sim = make_sim(ball=ball, ours=ours, last_team=1.0)
    assert 5 in chasers(sim, ball)  # without a play, the nearest player goes for the ball
    ex = start(sim, one_step_play({"a": (-3.0, 0.0), "b": (-2.0, -5.0)}, ball=ball))
    assert sorted(ex.run.roles.values()) == [8, 9]
    assert chasers(sim, ball) == []  # an offensive play: nobody else goes for the ball
    # a defensive play: its players are never picked, the others still chase
    sim = make_sim(ball=ball, ours={5: (2.0, 7.3), 9: (2.6, 7.7), 8: (-2.0, -5.0)}, last_team=1.0)
    assert chasers(sim, ball) == [9]
    ex = start(sim, one_step_play({"a": (2.6, 7.7)}, kind="defensive", ball=ball))
    assert ex.run.roles == {"a": 9}
    picked = chasers(sim, ball)
    assert 9 not in picked and 5 in picked
    # once the play is over the team chases as before
    ex.clear()
    assert 9 in chasers(sim, ball)


def test_pass_to_a_role_that_is_never_placed():
    """A role that no step places cannot be bound to a player: check_setplay refuses the play."""
    s0 = step(0, {"a": (0.0, 0.0)}, [("a", "pass_to", {"target": "b"})], Condition("false"))
    sp = Setplay("unplaced", "play_on", "offensive", (0.0, 0.0), ("a", "b"), (), Condition("false"), (s0,))
    with pytest.raises(SetplayError, match="never placed"):
        check_setplay(sp)


def test_a_back_pass_from_the_kick_off_spot_reaches_the_teammate():
    """The taker stands at the kick-off spot behind the ball (facing +x), the pivot 6 m behind it: the
    taker walks round the ball before it kicks, so the ball goes back to the pivot (free: the
    opponent that would stand on it is moved away, a pass is only played to a free receiver)."""
    sim = make_sim(PM.PLAY_ON, (0.0, 0.0), ours={9: (-0.3, 0.0), 6: (-6.0, 0.0)}, theirs={5: (6.0, 0.0)},
                   last_team=1.0)  # fmt: skip
    sim.state.h[9, 0] = 0.0
    s0 = step(
        0, {"taker": (-0.3, 0.0), "pivot": (-6.0, 0.0)}, [("taker", "pass_to", {"target": "pivot"})], owner("pivot")
    )
    ex = start(sim, play([s0], ["taker", "pivot"]))
    lowest = 0.0
    for _ in range(500):
        sim.step()
        lowest = min(lowest, float(sim.state.bx[0]))
        if ex.update() is not None:
            break
    assert lowest < -2.0  # the ball went some way toward the pivot


# ================================================================================================
# 3. Case-based choice
# ================================================================================================
def corner_variant(receiver, name, ball=SPOT, kind="offensive", mode="corner", invertible=True):
    s0 = step(0, {"taker": (ball[0] - 0.35, ball[1] + 0.4), "receiver": receiver}, condition=owner("receiver"))
    return play([s0], ["taker", "receiver"], kind=kind, mode=mode, ball=ball, name=name, invertible=invertible)


def corner_situation(receiver_at=(12.5, 3.5)):
    return make_situation(SPOT, ours={9: (SPOT[0] - 0.35, SPOT[1] + 0.4), 8: receiver_at}, mode="corner", mode_team=1)


def test_applicable_filters_kind_and_play_mode():
    lib = [
        corner_variant((12.5, 3.5), "off_corner"),
        corner_variant((12.5, 3.5), "def_corner", kind="defensive"),
        corner_variant((12.5, 3.5), "off_kick_in", mode="kick_in"),
        corner_variant((12.5, 3.5), "off_corner_2"),
    ]
    cb = CaseBase(lib)
    assert cb.applicable(Decision("offensive", "corner")).tolist() == [True, False, False, True]
    assert cb.applicable(Decision("defensive", "corner")).tolist() == [False, True, False, False]
    assert cb.applicable(Decision("offensive", "kick_in")).tolist() == [False, False, True, False]
    assert not cb.applicable(Decision("offensive", "goal_kick")).any()
    sit = corner_situation()
    assert cb.choose(Decision("offensive", "goal_kick"), sit) is None
    assert cb.choose(Decision("defensive", "corner"), sit).index == 1
    assert cb.choose(Decision("offensive", "kick_in"), sit).index == 2
    assert cb.choose(Decision("offensive", "corner"), sit).index in (0, 3)


def test_choose_prefers_the_play_that_fits_the_situation():
    near = corner_variant((12.5, 3.5), "near")
    far = corner_variant((8.0, -4.0), "far")
    dec = Decision("offensive", "corner")
    for lib, want in (([near, far], 0), ([far, near], 1)):
        cb = CaseBase(lib)
        assert cb.choose(dec, corner_situation((12.5, 3.5))).index == want
        assert cb.choose(dec, corner_situation((8.0, -4.0))).index == 1 - want
    choice = CaseBase([near, far]).choose(dec, corner_situation((12.5, 3.5)))
    assert choice.similarity == pytest.approx(1.0)  # the same ball, zone and places; no opponents in the play
    assert choice.score == pytest.approx(choice.similarity * 0.5)
    assert choice.oriented.setplay is near and not choice.oriented.mirrored
    # the demonstrated ball: the same layout demonstrated at the other corner, not invertible, loses
    other_ball = corner_variant((12.5, -3.5), "other", ball=(SPOT[0], -SPOT[1]), invertible=False)
    twin = CaseBase([other_ball, near])
    assert twin.choose(dec, corner_situation()).index == 1
    assert twin.similarity(orient(other_ball, SPOT), corner_situation()) < twin.similarity(
        orient(near, SPOT), corner_situation()
    )
    # an invertible play demonstrated at the other corner is mirrored and fits as well
    mirrored = dataclasses.replace(near.mirrored(), name="mirrored")
    assert mirrored.ball == (SPOT[0], -SPOT[1])
    c = CaseBase([mirrored]).choose(dec, corner_situation())
    assert c.oriented.mirrored and c.similarity == pytest.approx(choice.similarity)


def test_their_participants_count_in_the_similarity():
    def with_opponent(at, name):
        s0 = step(0, {"taker": (SPOT[0] - 0.35, SPOT[1] + 0.4)}, condition=owner("taker"), theirs={"x": at})
        return play([s0], ["taker"], ["x"], mode="corner", ball=SPOT, name=name)

    sit = make_situation(SPOT, ours={9: (SPOT[0] - 0.35, SPOT[1] + 0.4)}, theirs={3: (13.0, 2.0)}, mode="corner")
    cb = CaseBase([with_opponent((5.0, -5.0), "wrong"), with_opponent((13.0, 2.0), "right")])
    assert cb.choose(Decision("offensive", "corner"), sit).index == 1


def test_success_history_changes_the_choice():
    a, b = corner_variant((12.5, 3.5), "a"), corner_variant((12.6, 3.4), "b")  # b fits slightly worse
    dec, sit = Decision("offensive", "corner"), corner_situation()
    cb = CaseBase([a, b])
    assert cb.choose(dec, sit).index == 0
    cb.record(0, succeeded=False, failed=True)
    cb.record(0, succeeded=False, failed=True)
    assert cb.history[0].uses == 2 and cb.history[0].failures == 2 and cb.history[0].successes == 0
    c = cb.choose(dec, sit)
    assert c.index == 1 and c.score == pytest.approx(c.similarity * 0.5)
    # b fails too, more often: a comes back; a success counts in the score
    for _ in range(3):
        cb.record(1, False, True)
    assert cb.choose(dec, sit).index == 0
    cb.record(0, True, False)
    c = cb.choose(dec, sit)
    assert c.index == 0 and c.score == pytest.approx(c.similarity * 2.0 / 5.0)
    # an interrupted play counts as a use without success or failure
    cb.record(1, False, False)
    assert (cb.history[1].uses, cb.history[1].successes, cb.history[1].failures) == (4, 0, 3)
    cb.reset_history()
    assert all(h.uses == 0 for h in cb.history) and cb.choose(dec, sit).index == 0


def test_ties_are_deterministic_and_members_restrict():
    twins = [corner_variant((12.5, 3.5), f"twin_{k}") for k in range(3)]
    cb = CaseBase(twins)
    dec, sit = Decision("offensive", "corner"), corner_situation()
    picks = {cb.choose(dec, sit).index for _ in range(5)}
    assert picks == {0}
    assert cb.choose(dec, sit, members=[2, 1]).index in (1, 2)
    assert cb.choose(dec, sit, members=[2]).index == 2
    assert cb.choose(dec, sit, members=[]) is None
    # members outside the decision's plays are never chosen
    lib = [corner_variant((12.5, 3.5), "def", kind="defensive"), corner_variant((8.0, -4.0), "off")]
    cb = CaseBase(lib)
    assert cb.choose(dec, sit, members=[0]) is None
    assert cb.choose(dec, sit, members=[0, 1]).index == 1


def test_ties_go_to_the_earlier_play_whatever_the_members_order():
    cb = CaseBase([corner_variant((12.5, 3.5), f"twin_{k}") for k in range(3)])
    assert cb.choose(Decision("offensive", "corner"), corner_situation(), members=[2, 1]).index == 1


def test_available_plays_are_applicable_and_within_reach():
    """With a ``reach`` a play is chosen only if every player it would take stands near its role's
    first position (the environment's REACH: 6 m at restarts, 3 m in open play)."""
    near, far = corner_variant((12.5, 3.5), "near"), corner_variant((8.0, -4.0), "far")
    dec = Decision("offensive", "corner")
    sit = corner_situation((12.5, 3.5))  # nobody of ours within 6 m of (8, -4)
    assert CaseBase([near, far]).available(dec, sit).tolist() == [True, True]  # no reach: every applicable play
    cb = CaseBase([near, far], reach=REACH)
    assert cb.available(dec, sit).tolist() == [True, False]
    assert cb.available(Decision("defensive", "corner"), sit).tolist() == [False, False]
    assert cb.choose(dec, sit).index == 0 and cb.choose(dec, sit, members=[1]) is None
    assert cb.within_reach(orient(near, SPOT), sit) and not cb.within_reach(orient(far, SPOT), sit)
    # the receiver 5.9 m from its place: within a restart's reach, not within open play's
    moved = corner_situation((12.5, 3.5 - 5.9))
    assert cb.within_reach(orient(near, SPOT), moved)
    open_play = dataclasses.replace(near, play_mode="play_on", name="open")
    assert not cb.within_reach(orient(open_play, SPOT), moved)
    assert CaseBase([open_play], reach={"play_on": 6.0}).within_reach(orient(open_play, SPOT), moved)


def test_case_weights_validation():
    assert CaseWeights(0.5, 0.5, 0.0, 0.0).zone == 0.5
    for bad in ((0.5, 0.5, 0.5, -0.5), (0.3, 0.3, 0.3, 0.3), (float("nan"), 0.5, 0.5, 0.0), (0.25, 0.25, 0.25, 0.2)):
        with pytest.raises(ValueError, match="CaseWeights"):
            CaseWeights(*bad)
    # the weights change the choice: on the ball alone two plays at the same ball tie
    near, far = corner_variant((12.5, 3.5), "near"), corner_variant((8.0, -4.0), "far")
    sit = corner_situation((8.0, -4.0))
    ball_only = CaseBase([near, far], CaseWeights(0.0, 1.0, 0.0, 0.0))
    c = ball_only.choose(Decision("offensive", "corner"), sit)
    assert c.index == 0 and c.similarity == pytest.approx(1.0)
    assert CaseBase([near, far]).choose(Decision("offensive", "corner"), sit).index == 1


# ================================================================================================
# 4. The environment
# ================================================================================================
@pytest.fixture(scope="module")
def selfplay_match():
    """One self-play match (2 x 30 s, random valid clusters, ``reward_dx_scale`` 0.5)."""
    env = make_env(self_play=True, half_time_s=30.0, reward_dx_scale=0.5)
    return env, play_match(env, seed=4)


def test_parallel_api():
    parallel_api_test(make_env(self_play=True), num_cycles=200)
    parallel_api_test(make_env(selection="case_based", half_time_s=5.0), num_cycles=200)


def test_aec_api():
    env = full_match_v0.env(control="setplay", setplays=idea_library(), half_time_s=5.0)
    api_test(env, num_cycles=100)
    env.reset(seed=0)
    assert env.agents == ["left_selector"]
    for _ in env.agent_iter(max_iter=200):
        _, _, term, trunc, info = env.last()
        env.step(None if term or trunc else int(np.flatnonzero(info["action_mask"])[0]) if info["deciding"] else 0)
    assert env.agents == []


def test_spaces_and_agents():
    env = make_env()
    C = idea_library().num_clusters
    assert env.possible_agents == ["left_selector"]
    assert env.action_space("left_selector") == spaces.Discrete(C)
    obs_space = env.observation_space("left_selector")
    assert obs_space == spaces.Box(-1.0, 1.0, (71,), np.float32) and OBSERVATION_SIZE == 71
    assert env.observation_space("left_selector") is obs_space  # the same object every time
    two = make_env(self_play=True)
    assert two.possible_agents == ["left_selector", "right_selector"]
    assert two.action_space("right_selector").n == C and two.observation_space("right_selector") == obs_space
    assert isinstance(env, SetplaySelectionEnv)


def test_observations_masks_and_decisions(selfplay_match):
    env, record = selfplay_match
    decisions = 0
    for _, obs, _, _, infos in record:
        for a, o in obs.items():
            assert o.dtype == np.float32 and o.shape == (71,) and env.observation_space(a).contains(o), a
        for a, info in infos.items():
            mask = info["action_mask"]
            assert mask.shape == (env.num_clusters,) and set(np.unique(mask)) <= {0, 1}
            if info["deciding"]:
                decisions += 1
                assert mask.any() and info["decision"]["kind"] in ("offensive", "defensive")
                kind_bits = obs[a][69:71]
                assert kind_bits.tolist() == ([1.0, 0.0] if info["decision"]["kind"] == "offensive" else [0.0, 1.0])
                # the mask holds clusters with a play of that kind and mode (those within reach:
                # test_available_plays_are_applicable_and_within_reach)
                lib = idea_library()
                want = {
                    c
                    for sp, c in zip(lib.setplays, lib.clusters)
                    if sp.kind == info["decision"]["kind"] and sp.play_mode == info["decision"]["mode"]
                }
                assert set(np.flatnonzero(mask)) <= want
            else:
                assert not mask.any() and info["decision"] is None and obs[a][69:71].tolist() == [0.0, 0.0]
    assert decisions >= 3
    # both sides see the match in their own frame: our players are the other side's theirs, negated
    _, obs, *_ = record[0]
    left, right = obs["left_selector"], obs["right_selector"]
    assert np.allclose(left[:22], -right[22:44], atol=1e-6) and np.allclose(left[22:44], -right[:22], atol=1e-6)


def test_observation_layout_at_the_kick_off():
    env = make_env(self_play=True)
    obs, infos = env.reset(seed=0)
    s = env._sim.state
    kicker = "left_selector" if int(s.mode[0]) == int(PM.KICK_OFF_LEFT) else "right_selector"
    other = "right_selector" if kicker == "left_selector" else "left_selector"
    assert infos[kicker]["deciding"] and env.details[kicker]["decision"] == {"kind": "offensive", "mode": "kick_off"}
    assert not infos[other]["deciding"]  # no defensive kick-off play in the library
    o, p = obs[kicker], obs[other]
    assert o[44:46].tolist() == pytest.approx([0.0, 0.0], abs=1e-6)  # the ball at the centre
    assert o[46:57].tolist() == [1.0] + [0.0] * 10  # our kick-off
    assert p[46:57].tolist() == [0.0] * 5 + [1.0] + [0.0] * 5  # their kick-off
    assert o[57:63].argmax() == 3 and o[63:69].argmax() == 3 and o[57:69].sum() == 2.0  # the centre's zones
    side = 1.0 if kicker == "left_selector" else -1.0
    rows = slice(0, 11) if side > 0 else slice(11, 22)
    xs, ys = np.asarray(s.x[rows, 0]) * side, np.asarray(s.y[rows, 0]) * side
    assert o[0:22] == pytest.approx(np.clip(np.stack([xs / 16.0, ys / 11.0], 1).ravel(), -1, 1), abs=1e-6)


def test_bad_actions_name_the_agent():
    env = make_env(self_play=True)
    _, infos = env.reset(seed=0)
    C = env.num_clusters
    good = {a: 0 for a in env.agents}
    for agent in env.agents:
        for bad in (C, -1, 1.0, 2.5, True, np.bool_(False), "3", None, np.array([1])):
            with pytest.raises(ValueError, match=agent):
                env.step({**good, agent: bad})
    with pytest.raises(ValueError, match="no action"):
        env.step({"left_selector": 0})
    with pytest.raises(ValueError, match="unknown"):
        env.step({**good, "left_0": 0})
    # numpy integers and 0-d arrays are fine, and the refused steps changed nothing
    decider = next(a for a in env.agents if infos[a]["deciding"])
    cluster = int(np.flatnonzero(infos[decider]["action_mask"])[0])
    actions = {a: np.int64(0) for a in env.agents}
    actions[decider] = np.array(cluster)
    env.step(actions)
    assert env._stats[decider]["decisions"] == 1 and env._stats[decider]["started"] == 1


def test_masked_out_cluster_runs_no_play():
    env = make_env()
    _, infos = env.reset(seed=0)
    while not infos["left_selector"]["deciding"] or infos["left_selector"]["action_mask"].all():
        _, _, _, _, infos = env.step({"left_selector": 0})
    mask = infos["left_selector"]["action_mask"]
    masked = int(np.flatnonzero(mask == 0)[0])
    before = dict(env._stats["left_selector"])
    _, rew, _, _, infos = env.step({"left_selector": masked})
    stats = env._stats["left_selector"]
    assert stats["no_play"] == before["no_play"] + 1 and stats["started"] == before["started"]
    assert stats["decisions"] == before["decisions"] + 1
    assert rew["left_selector"] == 0.0 and env.details["left_selector"]["setplays"] == []
    assert env._selectors[0].running is None and not env._executors[1].active


def test_same_seed_same_match_and_replay_after_reset():
    a_env = make_env(self_play=True)
    a = play_match(a_env, seed=7)
    b = play_match(make_env(self_play=True), seed=7)
    assert same_trajectory(a, b)
    again = play_match(a_env, seed=7)  # the same env object, reset with the seed
    assert same_trajectory(a, again)
    assert (
        a[-1][4]["left_selector"]["match"]["setplay_stats"] == again[-1][4]["left_selector"]["match"]["setplay_stats"]
    )
    assert np.array_equal(
        a[-1][4]["left_selector"]["match"]["ball_positions"], again[-1][4]["left_selector"]["match"]["ball_positions"]
    )
    other = play_match(make_env(self_play=True), seed=8)
    assert not same_trajectory(a, other)


def test_case_based_selection_ignores_actions():
    zeros = play_match(make_env(selection="case_based"), 3, lambda infos, agents: {a: 0 for a in agents})
    last = idea_library().num_clusters - 1
    lasts = play_match(make_env(selection="case_based"), 3, lambda infos, agents: {a: last for a in agents})
    assert same_trajectory(zeros, lasts)
    stats = zeros[-1][4]["left_selector"]["match"]["setplay_stats"]
    assert stats["started"] == stats["decisions"] >= 1 and stats["no_play"] == 0  # every decision ran a play
    # with selection="policy" the same fixed actions are mostly masked out
    policy = play_match(make_env(), 3, lambda infos, agents: {a: last for a in agents})
    assert policy[-1][4]["left_selector"]["match"]["setplay_stats"]["no_play"] >= 1
    # and a bad id is still refused
    env = make_env(selection="case_based")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="left_selector"):
        env.step({"left_selector": last + 1})


def test_self_play_non_deciding_agent(selfplay_match):
    _, record = selfplay_match
    lone = 0
    for *_, infos in record[:-1]:
        assert set(infos) == {"left_selector", "right_selector"}
        deciding = [a for a in infos if infos[a]["deciding"]]
        assert deciding  # every step but the last ends at a decision
        if len(deciding) == 1:
            lone += 1
            idle = next(a for a in infos if a not in deciding)
            assert not infos[idle]["action_mask"].any() and infos[idle]["decision"] is None
    assert lone >= 1


def test_rewards_are_equation_2_of_the_plays_that_ended(selfplay_match):
    env, record = selfplay_match
    clusters = {sp.name: c for sp, c in zip(idea_library().setplays, idea_library().clusters)}
    ended = 0
    for _, _, rew, _, infos in record[1:]:
        for a, info in infos.items():
            total = 0.0
            for e in info["setplays"]:
                ended += 1
                ss, fs = e["outcome"] == "succeeded", e["outcome"] == "failed"
                assert e["outcome"] in ("succeeded", "failed", "interrupted")
                r = setplay_reward(e["delta_x"], e["goal_scored"], e["goal_conceded"], ss, fs, dx_scale=0.5)
                assert e["reward"] == pytest.approx(r)
                assert e["cluster"] == clusters[e["name"]]
                total += r
            assert rew[a] == pytest.approx(total, rel=1e-12, abs=0.0)
    assert ended >= 3


def test_each_decision_runs_a_play_of_the_chosen_cluster(selfplay_match):
    """The plays that end, in order, are those the decisions started: of the chosen cluster, and of
    the decision's kind and play mode (a selector runs one play at a time)."""
    env, record = selfplay_match
    lib = idea_library()
    by_name = {sp.name: (i, sp) for i, sp in enumerate(lib.setplays)}
    for agent in env.possible_agents:
        started = []
        for (_, _, _, _, infos), (actions, *_) in zip(record[:-1], record[1:]):
            if infos[agent]["deciding"]:
                started.append((actions[agent], infos[agent]["decision"]))
        ended = [e for *_, i in record for e in i[agent]["setplays"]]
        assert len(ended) == len(started) >= 1
        for (cluster, decision), e in zip(started, ended):
            index, sp = by_name[e["name"]]
            assert e["cluster"] == cluster == lib.clusters[index] and e["idea"] == sp.idea
            assert (sp.kind, sp.play_mode) == (decision["kind"], decision["mode"])
            assert 0.0 < e["duration_s"] <= 30.0 + CYCLE and e["steps_done"] <= len(sp.steps)
            if e["outcome"] == "succeeded" and e["reason"] == "finished":
                assert e["steps_done"] >= 1


def test_decision_interval_in_open_play():
    """A play_on decision comes at least ``min_decision_interval_s`` after the selector's last one;
    with a 600 s interval only restarts are decided after the kick-off."""
    for interval, seed in ((3.0, 5), (600.0, 5)):
        env = make_env(min_decision_interval_s=interval, half_time_s=20.0)
        obs, infos = env.reset(seed=seed)
        last = None
        modes = []
        while env.agents:
            if infos["left_selector"]["deciding"]:
                mode = env.details["left_selector"]["decision"]["mode"]
                modes.append(mode)
                if mode == "play_on" and last is not None:
                    assert env._sim.cycle - last >= round(interval / CYCLE)
                last = env._sim.cycle
            obs, rew, term, trunc, infos = env.step(first_valid(infos, env.agents))
        if interval > 100:
            assert "play_on" not in modes[1:] and modes
        else:
            assert "play_on" in modes


def test_final_infos(selfplay_match):
    env, record = selfplay_match
    *_, term, infos = record[-1]
    assert all(term.values()) and env.agents == []
    for a, info in infos.items():
        match = info["match"]
        ours, theirs = info["score"]
        goals = match["goals"]
        assert (ours, theirs) == (
            (goals["left"], goals["right"]) if a == "left_selector" else (goals["right"], goals["left"])
        )
        assert match["result"] == ("win" if ours > theirs else "loss" if ours < theirs else "draw")
        bp = match["ball_positions"]
        assert bp.ndim == 2 and bp.shape[1] == 2 and bp.shape[0] == env._sim.cycle // 5 and bp.dtype == np.float32
        st = match["setplay_stats"]
        running = int(env._selectors[0 if a == "left_selector" else 1].running is not None)
        assert running == 0  # the end of the match interrupts every play
        assert st["started"] == st["succeeded"] + st["failed"] + st["interrupted"] + running
        assert st["decisions"] == st["started"] + st["no_play"]
        assert sum(st["cluster_uses"]) == st["started"] and len(st["cluster_uses"]) == env.num_clusters
        # the counts agree with the plays reported step by step
        entries = [e for *_, i in record for e in i[a]["setplays"]]
        assert len(entries) == st["succeeded"] + st["failed"] + st["interrupted"]
        assert st["reward"] == pytest.approx(sum(e["reward"] for e in entries))
        n_decisions = sum(i[a]["deciding"] for *_, i in record)
        assert st["decisions"] == n_decisions
        assert info["play_mode"] == "GameOver" and not info["deciding"]
    with pytest.raises(RuntimeError, match="reset"):
        env.step({"left_selector": 0, "right_selector": 0})


def test_step_before_reset_raises():
    with pytest.raises(RuntimeError):
        make_env().step({"left_selector": 0})


def test_case_history_across_matches():
    fresh = make_env(keep_case_history=False)
    play_match(fresh, 2)
    assert sum(h.uses for h in fresh._case_bases[1].history) >= 1
    fresh.reset(seed=2)
    assert sum(h.uses for h in fresh._case_bases[1].history) == 0
    kept = make_env(keep_case_history=True)
    first = play_match(kept, 2)
    uses = sum(h.uses for h in kept._case_bases[1].history)
    assert uses == first[-1][4]["left_selector"]["match"]["setplay_stats"]["started"] >= 1
    kept.reset(seed=2)
    assert sum(h.uses for h in kept._case_bases[1].history) == uses  # the history lives on
    # the history grows on, while the statistics of each match start afresh
    second = play_match(kept, 2)
    started = second[-1][4]["left_selector"]["match"]["setplay_stats"]["started"]
    assert sum(h.uses for h in kept._case_bases[1].history) == uses + started and started >= 1


def test_a_library_without_applicable_plays_gives_no_decisions():
    """Only a defensive free-kick play: a short match may have no decision at all."""
    sp = one_step_play({"a": (-10.0, 0.0)}, kind="defensive", mode="free_kick")
    env = full_match_v0.parallel_env(control="setplay", setplays=SetplayClustering([sp], [0], 1), half_time_s=3.0)
    obs, infos = env.reset(seed=0)
    steps = 0
    while env.agents:
        assert not infos["left_selector"]["deciding"] and not infos["left_selector"]["action_mask"].any()
        obs, rew, term, trunc, infos = env.step({"left_selector": 0})
        steps += 1
        assert rew["left_selector"] == 0.0
    # reset ran the whole match (nothing to decide): one step ends it
    assert steps == 1 and env.details["left_selector"]["match"]["setplay_stats"]["decisions"] == 0


@pytest.mark.parametrize(
    "kwargs, error, match",
    [
        ({"control": "x"}, ValueError, "control"),
        ({"selection": "x"}, ValueError, "selection"),
        ({"self_play": "yes"}, ValueError, "self_play"),
        ({"self_play": 1}, ValueError, "self_play"),
        ({"keep_case_history": None}, ValueError, "keep_case_history"),
        ({"reward_dx_scale": 0.0}, ValueError, "reward_dx_scale"),
        ({"reward_dx_scale": float("nan")}, ValueError, "reward_dx_scale"),
        ({"reward_dx_scale": -1.0}, ValueError, "reward_dx_scale"),
        ({"reward_dx_scale": 11.0}, ValueError, "reward_dx_scale"),
        ({"min_decision_interval_s": -1.0}, ValueError, "min_decision_interval_s"),
        ({"min_decision_interval_s": float("inf")}, ValueError, "min_decision_interval_s"),
        ({"min_decision_interval_s": "3"}, ValueError, "min_decision_interval_s"),
        ({"half_time_s": 0.0}, ValueError, "half_time_s"),
        ({"opponent": "champion"}, ValueError, "opponent"),
        ({"team": "x"}, ValueError, "team"),
        ({"speed": 2}, TypeError, "speed"),
        ({"action_type": "discrete"}, TypeError, "action_type"),  # a per-player argument
    ],
)
def test_bad_constructor_arguments(kwargs, error, match):
    with pytest.raises(error, match=match):
        full_match_v0.parallel_env(**{"control": "setplay", "setplays": idea_library(), "half_time_s": 10.0, **kwargs})


def test_bad_arguments_of_the_class():
    with pytest.raises(TypeError):
        SetplaySelectionEnv(setplays=idea_library(), speed=2)
    with pytest.raises(ValueError, match="control"):
        SetplaySelectionEnv(setplays=idea_library(), control="players")
    with pytest.raises(ValueError, match="seed"):
        SetplaySelectionEnv(setplays=idea_library(), half_time_s=10.0).reset(seed=-1)


def test_bad_clustering_files(tmp_path):
    with pytest.raises(SetplayError, match="cannot read"):
        full_match_v0.parallel_env(control="setplay", setplays=tmp_path / "missing.json")
    bad = tmp_path / "bad.json"
    for text, match in (
        ("{not json", "invalid JSON"),
        (json.dumps({"format": "something-else", "version": 1}), "format"),
        (json.dumps([1, 2]), "format"),
    ):
        bad.write_text(text, encoding="utf-8")
        with pytest.raises(SetplayError, match=match) as err:
            full_match_v0.parallel_env(control="setplay", setplays=str(bad))
        assert "bad.json" in str(err.value) and isinstance(err.value, ValueError)
    # a well-formed file loads; broken labels in it are refused
    good = tmp_path / "good.json"
    save_clustering(idea_library(), good)
    env = full_match_v0.parallel_env(control="setplay", setplays=good, half_time_s=10.0)
    assert env.num_clusters == idea_library().num_clusters
    doc = json.loads(good.read_text(encoding="utf-8"))
    doc["clusters"][0] = doc["num_clusters"]
    bad.write_text(json.dumps(doc), encoding="utf-8")
    with pytest.raises(SetplayError, match="clusters"):
        full_match_v0.parallel_env(control="setplay", setplays=bad)
    doc = json.loads(good.read_text(encoding="utf-8"))
    doc["setplays"][3]["kind"] = "sideways"
    bad.write_text(json.dumps(doc), encoding="utf-8")
    with pytest.raises(SetplayError, match=r"setplays\[3\]"):
        full_match_v0.parallel_env(control="setplay", setplays=bad)


def test_render_mode_directly():
    env = SetplaySelectionEnv(render_mode="rgb_array", setplays=idea_library(), half_time_s=10.0)
    assert env.render_mode == "rgb_array"
    env.reset(seed=0)
    frame = env.render()
    assert frame.ndim == 3 and frame.shape[2] == 3 and frame.dtype == np.uint8
    state = env.state()
    assert state.dtype == np.float32 and state.ndim == 1 and np.all(np.abs(state) <= 1.0)
    with pytest.raises(ValueError, match="render_mode"):
        SetplaySelectionEnv(render_mode="window", setplays=idea_library())


def test_render_mode_through_parallel_env():
    env = full_match_v0.parallel_env(
        control="setplay", setplays=idea_library(), half_time_s=10.0, render_mode="rgb_array"
    )
    assert env.render_mode == "rgb_array"


def test_control_players_still_gives_the_per_player_env():
    env = full_match_v0.parallel_env(control="players", half_time_s=6.0)
    assert isinstance(env, FullMatchParallelEnv) and len(env.possible_agents) == 11
    assert isinstance(full_match_v0.parallel_env(half_time_s=6.0), FullMatchParallelEnv)
    with pytest.raises(TypeError):
        full_match_v0.parallel_env(control="players", setplays=idea_library())


# ================================================================================================
# 5. Review findings (each fixed; these tests keep them fixed)
# ================================================================================================
def test_named_areas_stay_where_they_are_when_a_play_moves():
    """Fixed areas (our penalty area, the halves) are named zones: orienting a play to a ball far
    from its demonstrated scene moves its boxes, never its named areas."""
    area = Region.named("our_area")
    assert (area.x_min, area.x_max, area.y_min, area.y_max) == (-16.0, -13.2, -3.0, 3.0)
    assert Region.named("their_half").mirrored() == Region.named("their_half")
    sp = one_step_play({"a": (0.0, 0.0)}, abort=leaf("ball_in", region=area), ball=(0.0, 0.0))
    moved = orient(sp, (6.0, -3.0))
    assert moved.offset == (6.0, -3.0)
    assert moved.region(area) == area
    box = Region(-1.0, 1.0, -1.0, 1.0)
    assert moved.region(box) == Region(5.0, 7.0, -4.0, -2.0)


def test_a_box_around_a_clipped_point_moves_with_the_point():
    """A region around a point that clipping keeps inside the pitch moves as the point does, so
    a ``player_in`` condition on it can still hold."""
    sp = one_step_play({"a": (10.0, 0.0)}, ball=(0.0, 0.0))
    moved = orient(sp, (8.0, 0.0))  # the play's point (10, 0) would go to (18, 0): clipped to 14.8
    around = Region.around(10.0, 0.0, 0.5)
    region = moved.region(around)
    assert region.contains(*moved.point((10.0, 0.0)))


def test_the_goalkeeper_stays_in_its_area_during_a_play():
    """A goalkeeper bound to a role that goes for the ball at a corner stays in its penalty area."""
    s0 = step(0, {"near_post": (-14.6, 2.0)}, [("near_post", "intercept", {})], FALSE)
    sp = play([s0], ["near_post"], kind="defensive", mode="corner", ball=(-14.958, 5.483))
    sim = make_sim(PM.CORNER_KICK_RIGHT, (-14.958, 5.483), ours={0: (-14.5, 0.5)}, last_team=1.0)
    ex = start(sim, sp)
    assert ex.run.roles == {"near_post": 0}
    for _ in range(200):
        sim.step()
        assert ex.update() is None
        assert (
            float(sim.intents_view.tx[0, 0]) <= -15.0 + 1.8 + 1e-9
            and abs(float(sim.intents_view.ty[0, 0])) <= 3.0 + 1e-9
        )
    assert abs(float(sim.state.y[0, 0])) < 3.2


def test_at_its_own_kick_off_the_team_keeps_to_its_half():
    """A sideways kick-off pass: the taker gets behind the ball without crossing into the other
    half (the referee would move it back), then passes to the teammate beside it (the opponents
    stand in their half, away from it: a pass is only played to a free receiver)."""
    s0 = step(0, {"taker": (-0.35, 0.0), "pivot": (-0.5, 2.5)}, [("taker", "pass_to", {"target": "pivot"})],
              owner("pivot"), wait=0.3)  # fmt: skip
    sp = play([s0], ["taker", "pivot"], mode="kick_off")
    theirs = {k: (4.0, -8.0 + 1.6 * k) for k in range(TEAM_SIZE)}
    sim = make_sim(PM.KICK_OFF_LEFT, (0.0, 0.0), ours={9: (-0.35, 0.0), 7: (-0.5, 2.5)}, theirs=theirs)
    ex = start(sim, sp)
    out = None
    for _ in range(600):
        sim.step()
        if int(sim.state.mode[0]) == int(PM.KICK_OFF_LEFT):
            assert float(sim.intents_view.tx[9, 0]) <= 0.0 and float(sim.intents_view.tx[7, 0]) <= 0.0
        out = ex.update()
        if out is not None:
            break
    assert sim.state.events["free_kick"][0] == 0  # no double touch by the taker
    assert out is not None and out.result == "succeeded" and out.reason == "finished"


def test_a_pass_into_space_has_a_receiver():
    """A pass to a point: the teammate placed nearest the point goes to meet the ball."""
    s0 = step(0, {"a": (0.0, 0.0), "b": (5.0, 3.0), "c": (-3.0, -4.0)}, [("a", "pass_to", {"point": (6.0, 2.0)})],
              owner("b"))  # fmt: skip
    sim = make_sim(PM.PLAY_ON, (0.2, 0.0), ours={9: (0.0, 0.0), 8: (5.0, 3.0), 7: (-3.0, -4.0)}, last_team=1.0)
    sim.state.h[9, 0] = 0.0
    ex = start(sim, play([s0], ["a", "b", "c"]))
    assert ex._receiver("a", (6.0, 2.0)) == "b"
    received = False
    for _ in range(400):
        sim.step()
        if ex.run is not None and "b" in ex.run.receiving:
            received = True
        if ex.update() is not None:
            break
    assert received


def test_the_reward_takes_the_ball_where_play_left_it():
    """At a goal kick the referee places the ball on the spot (14, 0); the play's dx is measured
    where the ball crossed the line, not at the spot."""
    env = make_env(half_time_s=30.0)
    env.reset(seed=0)
    sim = env._sim
    sel = env._selectors[0]
    sel.running = {"decision_step": 0, "index": 0, "cluster": 0, "name": "x", "idea": "x", "ball_x0": 14.5,
                   "similarity": 1.0}  # fmt: skip
    sim.match[0, L.M_BALL_X_BEFORE], sim.match[0, L.M_BALL_Y_BEFORE] = 15.03, 0.5  # crossed the goal line
    sim.state.bx[:] = 14.0  # ... and placed on the goal-kick spot
    from soccerzoo.envs.full_match.setplays.executor import Outcome

    env._finish(sel, Outcome("failed", "their_restart", 1.0, 0, False, False))
    entry = sel.ended[-1]
    assert entry["delta_x"] == pytest.approx(0.53)
    assert entry["reward"] == pytest.approx(setplay_reward(0.53, False, False, False, True))


def test_no_open_play_decision_when_a_restart_is_taken():
    """Taking a kick-in is not winning the ball in play: no play_on decision fires in that cycle."""
    env = make_env(half_time_s=60.0)
    env.reset(seed=0)
    s = env._sim.state
    env._prev_mode, env._prev_last_team = int(PM.KICK_IN_LEFT), -1.0
    s.mode[:] = int(PM.PLAY_ON)
    s.last_team[:] = 1.0  # the kick-in taker's touch
    for sel in env._selectors:
        sel.running, sel.decision = None, None
    assert not env._detect_decisions()
    assert env._won is None


def test_a_ball_won_in_play_is_decided_once_controlled():
    """The other team's touch starts a pending win; the decision comes when a player of the
    winning team has the ball at its feet, not while the ball is still flying."""
    env = make_env(half_time_s=60.0)
    env.reset(seed=0)
    for cases in env._case_bases.values():
        cases.reach = None  # the players stand in the kick-off formation: every play counts as within reach
    s = env._sim.state
    for sel in env._selectors:
        sel.running, sel.decision, sel.last_end_cycle = None, None, -(10**9)
    env._prev_mode, env._prev_last_team = int(PM.PLAY_ON), -1.0
    s.mode[:] = int(PM.PLAY_ON)
    s.last_team[:] = 1.0
    s.bx[:], s.by[:], s.bz[:] = 3.0, 0.0, R
    s.bvx[:], s.bvy[:] = 4.0, 0.0  # deflected, still fast
    s.x[5, 0], s.y[5, 0], s.down[5, 0] = 3.2, 0.0, 0.0
    assert not env._detect_decisions()
    assert env._won is not None and env._won[0] == 1
    s.bvx[:] = 0.5  # now under control at player 5's feet
    assert env._detect_decisions()
    left = env._selectors[0]
    assert left.decision is not None and left.decision.kind == "offensive" and left.decision.mode == "play_on"


# ================================================================================================
# 6. Competent execution: setting up, passes that are on, plays abandoned when they stop making sense
# ================================================================================================
def test_at_our_restart_the_first_step_waits_for_its_participants():
    """The receiver starts 3 m from its place: the step's wait and abort times count from when it
    has walked there (the taker does not pass before)."""
    sim = make_sim(PM.CORNER_KICK_LEFT, SPOT, ours={9: (14.5, 5.9), 8: (12.3, 0.6)}, last_team=-1.0)
    ex = start(sim, corner_play())
    assert ex.run.roles == {"taker": 9, "receiver": 8} and not ex.run.ready
    kicked_before_ready = False
    for _ in range(round(SETUP_LIMIT_S / CYCLE)):
        sim.step()
        ex.update()
        if ex.run is None or ex.run.ready:
            break
        kicked_before_ready |= float(sim.state.kick_left[9, 0]) > 0.0 or float(sim.state.bx[0]) < SPOT[0] - 0.2
    assert ex.run is not None and ex.run.ready and not kicked_before_ready
    assert ex.run.step_began == sim.cycle  # the wait (0.5 s) and the abort time (12 s) count from now
    x, y = situation(sim.state, 1).ours[8]
    assert math.hypot(x - 12.5, y - 3.5) <= SETUP_RADIUS
    # a play in open play, and the other team's restart, start at once
    assert start(make_sim(), one_step_play({"a": (5.0, 5.0)})).run.ready
    their = make_sim(PM.CORNER_KICK_RIGHT, (-SPOT[0], SPOT[1]), last_team=1.0)
    assert start(their, one_step_play({"a": (-13.0, 2.0)}, kind="defensive", mode="corner")).run.ready


def test_a_pass_waits_for_a_free_receiver_and_is_abandoned_when_it_never_is():
    """An opponent next to the receiver: the passer waits behind the ball without kicking; the
    pass stays off, and the play is interrupted (``no_pass``) after the patience, ball kept."""
    s0 = step(0, {"a": (0.0, 0.0), "b": (6.0, 0.0)}, [("a", "pass_to", {"target": "b"})], owner("b"))
    sp = play([s0], ["a", "b"])
    sim = make_sim(ours={9: (-0.2, 0.0), 8: (6.0, 0.0)}, theirs={5: (6.8, 0.5)}, last_team=1.0)
    sim.state.h[9, 0] = 0.0
    ex = start(sim, sp)
    b = sp.steps[0].behaviours[0]
    assert not ex._pass_on(b, situation(sim.state, 1))
    out = None
    for _ in range(round((PASS_PATIENCE_S + 1.0) / CYCLE)):
        sim.step()
        assert float(sim.state.kick_left[9, 0]) == 0.0 and float(sim.intents_view.kick[9, 0]) == 0.0
        out = ex.update()
        if out is not None:
            break
    assert (out.result, out.reason) == ("interrupted", "no_pass") and not out.failed
    assert PASS_PATIENCE_S <= out.duration_s <= PASS_PATIENCE_S + 0.2
    # with the opponent gone the same pass is on (free receiver, free lane, 6 m along the ground)
    sim = make_sim(ours={9: (-0.2, 0.0), 8: (6.0, 0.0)}, last_team=1.0)
    ex = start(sim, sp)
    assert ex._pass_on(b, situation(sim.state, 1))
    place(sim, 4, 3.0, 0.5, theirs=True)  # in the lane
    assert not ex._pass_on(b, situation(sim.state, 1))


def test_a_pass_to_a_teammate_on_its_way_goes_into_its_path():
    """The receiver runs to a point: until it is there the pass goes where it is going, when it is
    near enough and nearer to it than any opponent."""
    s0 = step(0, {"a": (0.0, 0.0), "b": (4.0, 3.0)}, [("a", "pass_to", {"target": "b"}), ("b", "move_to",
              {"point": (7.0, 3.0)})], owner("b"))  # fmt: skip
    sp = play([s0], ["a", "b"])
    sim = make_sim(ours={9: (-0.2, 0.0), 8: (4.0, 3.0)}, last_team=1.0)
    ex = start(sim, sp)
    b = sp.steps[0].behaviours[0]
    sit = situation(sim.state, 1)
    assert ex._pass_point(b, sit) == ((7.0, 3.0), 8, True) and ex._pass_on(b, sit)
    place(sim, 4, 7.5, 5.0, theirs=True)  # an opponent as near the point as the receiver
    assert not ex._pass_on(b, situation(sim.state, 1))
    place(sim, 8, 6.8, 3.1)  # arrived: the pass goes to its feet
    assert ex._pass_point(b, situation(sim.state, 1))[1:] == (8, False)


def test_an_offensive_play_keeps_the_team_off_the_ball_only_while_it_has_it():
    """``hands_off`` while a player of the play owns the ball; once the other team wins it the play
    fails (``ball_lost``) and the team's players go for the ball again."""
    sim = make_sim(ball=(2.0, 0.0), ours={9: (1.8, 0.0), 5: (4.0, 3.0)}, last_team=1.0)
    ex = start(sim, one_step_play({"a": (1.8, 0.0)}))
    sim.step()
    assert ex.update() is None and float(ex.team.hands_off[0]) == 1.0
    place(sim, 9, -3.0, 0.0)  # the carrier is gone; an opponent has the ball
    place(sim, 4, 2.2, 0.0, theirs=True)
    out = ex.update()
    assert (out.result, out.reason) == ("failed", "ball_lost")
    assert float(ex.team.hands_off[0]) == 0.0 and float(np.asarray(ex.team.reserved).sum()) == 0.0
    # a loose ball nobody of the play collects: over after LOOSE_LIMIT_S, the team may chase meanwhile
    sim = make_sim(ball=(2.0, 0.0), ours={9: (-3.0, 0.0)}, last_team=1.0)
    ex = start(sim, one_step_play({"a": (-3.0, 0.0)}))
    advance(sim, 1)
    assert ex.update() is None and float(ex.team.hands_off[0]) == 0.0
    advance(sim, round(LOOSE_LIMIT_S / CYCLE))
    assert (ex.update().reason, ex.run) == ("ball_lost", None)


def test_a_pressed_carrier_hands_the_ball_back_in_open_play():
    """The play's carrier holds the ball (no pass, no shot) and an opponent closes in: interrupted
    (``pressed``), the team's own play takes over."""
    s0 = step(0, {"a": (1.8, 0.0)}, [("a", "hold", {})], FALSE)
    sim = make_sim(ball=(2.0, 0.0), ours={9: (1.8, 0.0)}, last_team=1.0)
    ex = start(sim, play([s0], ["a"], ball=(2.0, 0.0)))
    advance(sim, 1)
    assert ex.update() is None
    place(sim, 4, 3.0, 0.5, theirs=True)  # 1.1 m from the ball: pressing
    advance(sim, 1)
    out = ex.update()
    assert (out.result, out.reason) == ("interrupted", "pressed")


def test_a_defensive_play_the_ball_escapes_fails():
    """A pressing play whose ball the other team plays far past its players fails (``ball_escaped``)."""
    sim = make_sim(ball=(6.0, 2.0), ours={9: (4.0, 2.0)}, theirs={7: (6.3, 2.0)}, last_team=-1.0)
    ex = start(sim, one_step_play({"presser": (4.0, 2.0)}, kind="defensive", ball=(6.0, 2.0)))
    advance(sim, 1)
    assert ex.update() is None
    sim.state.bx[:], sim.state.by[:] = -3.0, 2.0  # cleared 9 m, 7 m past the presser
    advance(sim, 1)
    out = ex.update()
    assert (out.result, out.reason) == ("failed", "ball_escaped")


# -- the seed's experiment: the team before learning, one network against three opponents in turn --------------------
ROTATION = ("weak", "medium", "strong")


def test_the_opponent_rotation_alternates_match_by_match_and_follows_the_seed():
    """Match k is against opponent[k % 3]: reset(seed=s) makes it match s, reset() the next; the
    opponent is in infos (its index), details (its name) and the match's statistics."""
    env = make_env(opponent=ROTATION, half_time_s=2.0, selection="builtin")
    assert env.opponents == ROTATION
    seen = []
    for seed in (0, None, None, None, 7, None):
        _, infos = env.reset(seed=seed)
        assert env.details["left_selector"]["opponent"] == env.opponent == ROTATION[infos["left_selector"]["opponent"]]
        assert env.config.opponent == env.opponent
        seen.append(env.opponent)
        env.step({"left_selector": 0})
        assert env.details["left_selector"]["match"]["opponent"] == env.opponent
    assert seen == ["weak", "medium", "strong", "weak", "medium", "strong"]  # 7 % 3 = 1: medium, then strong
    one = make_env(opponent=["strong", "strong", "weak"], half_time_s=2.0, selection="builtin")
    met = []
    for s in range(4):
        one.reset(seed=s)
        met.append(one.opponent)
    assert met == ["strong", "strong", "weak", "strong"]  # a level may come more than once a round
    assert make_env().opponents == ("medium",) and make_env().opponent == "medium"  # one level: every match


def test_a_rotation_replays_exactly_and_its_first_level_is_the_single_opponent_s_match():
    def match(env, seed):
        env.reset(seed=seed)
        env.step({"left_selector": 0})
        m = env.details["left_selector"]["match"]
        return env.opponent, m["goals"], np.asarray(m["ball_positions"]).tolist()

    rotation = make_env(opponent=ROTATION, half_time_s=3.0, selection="builtin")
    first = [match(rotation, s) for s in (4, 5, 6)]
    assert [o for o, *_ in first] == ["medium", "strong", "weak"]
    assert [match(rotation, s) for s in (4, 5, 6)] == first  # the seed decides the opponent and the match
    # each level has its own simulation seeded as world j of the batch: the first level's is the plain env's
    assert match(make_env(opponent="weak", half_time_s=3.0, selection="builtin"), 6) == first[2]


@pytest.mark.parametrize(
    "opponent, message",
    [
        ("hard", r"opponent must be one of \['weak', 'medium', 'strong'\], got 'hard'"),
        ([], "opponent must be a level name or a non-empty list of them, got"),
        ((), "opponent must be a level name or a non-empty list of them"),
        (["weak", "nope"], r"opponent\[1\] must be one of \['weak', 'medium', 'strong'\], got 'nope'"),
        (("weak", 3), r"opponent\[1\] must be a level name"),
        (None, "opponent must be a level name or a non-empty list of them, got None"),
        ({"weak": 1}, "opponent must be a level name or a non-empty list of them"),
    ],
)
def test_a_bad_opponent_schedule_is_refused_naming_it(opponent, message):
    with pytest.raises(ValueError, match=message):
        make_env(opponent=opponent)


def test_builtin_selection_is_the_plain_full_match():
    """``selection="builtin"`` (the team before learning): no decisions, no set plays, one step of
    reward 0; the match is the full match's compiled simulation with the same seed, cycle for cycle."""
    from soccerzoo.envs.full_match.config import FullMatchConfig, PlayMode
    from soccerzoo.envs.full_match.simulation import FullMatchSimulation

    env = make_env(selection="builtin", opponent="weak", half_time_s=20.0)
    _, infos = env.reset(seed=11)
    assert not infos["left_selector"]["deciding"] and not infos["left_selector"]["action_mask"].any()
    _, rew, term, _, _ = env.step({"left_selector": 3})
    assert rew == {"left_selector": 0.0} and term == {"left_selector": True} and not env.agents
    match = env.details["left_selector"]["match"]
    assert match["setplay_stats"]["decisions"] == match["setplay_stats"]["started"] == 0
    sim = FullMatchSimulation(FullMatchConfig(controlled=(), opponent="weak", half_time_s=20.0), 1)
    sim.seed(11)
    sim.reset()
    while int(sim.state.mode[0]) != int(PlayMode.GAME_OVER):
        sim.advance_cycle()
    assert (match["goals"]["left"], match["goals"]["right"]) == (int(sim.state.score_left[0]),
                                                                 int(sim.state.score_right[0]))  # fmt: skip
    assert float(env._sim.state.bx[0]) == float(sim.state.bx[0]) and env._sim.cycle == sim.cycle


def test_evaluation_records_each_match_s_opponent():
    from soccerzoo.baselines.common.evaluation import reference_policy, run_episodes
    from soccerzoo.baselines.common.scripted import reference_env_args

    args = {"control": "setplay", "opponent": list(ROTATION), "half_time_s": 2.0}
    assert reference_env_args("full_match", "scripted", args)["selection"] == "builtin"
    assert reference_env_args("full_match", "casebased", args)["selection"] == "case_based"
    assert reference_env_args("full_match", "random", args) == args
    with pytest.raises(ValueError, match="casebased reference is set-play selection's"):
        reference_env_args("corner_kick", "casebased", {})
    with pytest.raises(ValueError, match="'random', 'scripted' or 'casebased', got 'greedy'"):
        reference_env_args("full_match", "greedy", args)
    played = reference_env_args("full_match", "scripted", args)
    records = run_episodes("full_match", played, reference_policy("scripted"), episodes=4, seed=1_000_000)
    # 1,000,000 % 3 = 1: medium first
    assert [r.extra["opponent"] for r in records] == ["medium", "strong", "weak", "medium"]
    assert all(r.length == 1 for r in records)  # the plain team: the match is one step
