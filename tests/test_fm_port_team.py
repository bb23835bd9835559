"""The built-in team's kernel (:mod:`soccerzoo.envs.full_match.kernels.team`) against the NumPy
reference (``BuiltinTeam.decide`` and the team loop of ``FullMatchSimulation._cycle``).

States come from reference matches played with random discrete actions, from the same states
with the rules' fields stirred (any play mode, a carrier at the ball, set-play reservations)
and from hand-built scenes (set plays of both sides, a shot at the keeper, marking). Each
kernel runs as plain Python and compiled; intents, dives and players must agree.
"""

from __future__ import annotations

import copy
from dataclasses import replace

import numba
import numpy as np
import pytest

from soccerzoo.envs.engine.backend import numpy_ops
from soccerzoo.envs.full_match.actions import NUM_SKILLS
from soccerzoo.envs.full_match.config import AGENTS, LEVELS, PlayMode
from soccerzoo.envs.full_match.full_match import make_config
from soccerzoo.envs.full_match.kernels import layout as L
from soccerzoo.envs.full_match.kernels.port_check import pack, unpack
from soccerzoo.envs.full_match.kernels.team import builtin_teams, decide
from soccerzoo.envs.full_match.simulation import FullMatchSimulation
from soccerzoo.envs.full_match.state import Intents

OPS = numpy_ops(np.float64)
B = 8
TOL = {"rtol": 1e-7, "atol": 1e-7}
INTENT_NAMES = tuple(n for n in L.INTENT_FIELDS if n != "reserved")
# a level that neither marks nor supports nor dives (the calibrated levels all do)
LAZY = replace(LEVELS["medium"], name="lazy", marks=False, supporters=0, dive_reach=0.0, passes=True)


@numba.njit(cache=False)
def _decide_all(players, intents, ball, match, fp, ip, pp, lv, side, dives):
    for w in range(players.shape[0]):
        dives[w] = decide(players, intents, ball, match, fp, ip, pp, lv, side, w)


@numba.njit(cache=False)
def _teams_all(players, intents, ball, match, fp, ip, pp, lv):
    for w in range(players.shape[0]):
        builtin_teams(players, intents, ball, match, fp, ip, pp, lv, w)


def _decide_py(players, intents, ball, match, fp, ip, pp, lv, side, dives):
    for w in range(players.shape[0]):
        dives[w] = decide(players, intents, ball, match, fp, ip, pp, lv, side, w)


def _teams_py(players, intents, ball, match, fp, ip, pp, lv):
    for w in range(players.shape[0]):
        builtin_teams(players, intents, ball, match, fp, ip, pp, lv, w)


def _config(team="medium", opponent="medium", controlled=("left_3",)):
    cfg = make_config(controlled=controlled or ("left_0",))
    levels = {**cfg.levels, "lazy": LAZY}
    return replace(cfg, controlled=tuple(controlled), levels=levels, team=team, opponent=opponent)


def _sim(cfg, seed, cycles):
    """A reference simulation after ``cycles`` cycles of random discrete actions."""
    sim = FullMatchSimulation(OPS, cfg, B)
    rng = OPS.make_rng(seed)
    sim.reset(rng)
    draw = np.random.default_rng(seed)
    for _ in range(cycles):
        actions = draw.integers(0, NUM_SKILLS, (len(sim.rows), B)) if sim.rows else None
        sim.step(rng, actions)
    return sim


def _stir(sim, seed):
    """The simulation's state with its rules' fields drawn at random: any play mode, a last
    team and a taker, the ball moved in some worlds (often in front of a goal), a player of
    either side put at it, the ball set rolling."""
    s = copy.deepcopy(sim.state)
    g = np.random.default_rng(seed)
    s.mode = np.where(g.random(B) < 0.4, L.PLAY_ON, g.integers(0, L.NUM_MODES, B))
    s.last_team = g.choice([-1.0, 0.0, 1.0], B)
    s.taker = g.integers(-1, 22, B)
    s.taker[g.random(B) < 0.3] = -1
    for w in range(B):
        u = g.random()
        if u < 0.2:
            s.bx[w], s.by[w] = g.uniform(-15.0, 15.0), g.uniform(-10.0, 10.0)
        elif u < 0.4:  # in front of a goal
            s.bx[w], s.by[w] = g.choice([-1.0, 1.0]) * g.uniform(9.0, 14.5), g.uniform(-3.0, 3.0)
        if g.random() < 0.7:
            p = int(g.integers(0, 22))
            a = g.uniform(-np.pi, np.pi)
            r = g.uniform(0.0, 0.35)
            s.x[p, w] = s.bx[w] - r * np.cos(a)
            s.y[p, w] = s.by[w] - r * np.sin(a)
            s.down[p, w] = 0.0
        if g.random() < 0.3:
            s.bvx[w], s.bvy[w] = g.normal(0.0, 3.0, 2)
    return s


def _reservations(seed):
    """``(reserved (11, B), hands_off (B,))`` drawn at random for one side."""
    g = np.random.default_rng(seed)
    reserved = (g.random((11, B)) < 0.2).astype(np.float64)
    hands_off = (g.random(B) < 0.3).astype(np.float64)
    return reserved, hands_off


def _check_decide(sim, s, it, t, reserved=None, hands_off=None):
    """Reference ``teams[t].decide`` against the kernel (plain and compiled) on state ``s``;
    returns the reference's intents and dive."""
    team = sim.teams[t]
    side = 0 if team.side > 0 else 1
    arrays = pack(s, it)
    if reserved is not None:
        arrays["intents"][:, team.rows, L.IT_RESERVED] = reserved.T
        arrays["match"][:, L.M_HANDS_OFF_LEFT + side] = hands_off
    params = L.parameters(sim.cfg)
    ref_s, ref_it = copy.deepcopy(s), copy.deepcopy(it)
    team.reserved, team.hands_off = reserved, hands_off
    try:
        ref_dive = team.decide(ref_s, sim.tables, ref_it)
    finally:
        team.reserved, team.hands_off = None, None
    for run in (_decide_py, _decide_all):
        a = {k: v.copy() for k, v in arrays.items()}
        dives = np.zeros(B)
        run(a["players"], a["intents"], a["ball"], a["match"], params.fp, params.ip, params.pp, params.lv, side, dives)
        np.testing.assert_allclose(dives, ref_dive, **TOL)
        got = copy.deepcopy(it)
        unpack(a, copy.deepcopy(s), got)
        for name in INTENT_NAMES:
            np.testing.assert_allclose(getattr(got, name), getattr(ref_it, name), **TOL, err_msg=name)
        np.testing.assert_array_equal(got.kick, ref_it.kick)
        np.testing.assert_array_equal(got.dribble, ref_it.dribble)
        np.testing.assert_array_equal(a["intents"][:, :, L.IT_RESERVED], arrays["intents"][:, :, L.IT_RESERVED])
        np.testing.assert_array_equal(a["players"], arrays["players"])
    return ref_it, ref_dive


class _Stop(Exception):
    pass


def _stop(_sim):
    raise _Stop


def _check_teams(sim, s, it, cycle=None):
    """The team loop at the start of the reference's ``_cycle`` (run for real, stopped at the
    intent hooks) against :func:`builtin_teams` on state ``s`` at cycle ``cycle`` (default the
    simulation's); returns the reference's state and intents after it."""
    s = copy.deepcopy(s)
    cycle = sim.cycle if cycle is None else cycle
    s.cycles = s.cycles * 0 + cycle  # the reference counts one cycle for all worlds
    arrays = pack(s, it)
    saved = sim.state, sim.intents, sim.intent_hooks, sim.cycle
    sim.state, sim.intents, sim.cycle = copy.deepcopy(s), copy.deepcopy(it), cycle
    sim.intent_hooks = [_stop]  # the team loop runs, then the cycle stops before the physics
    try:
        with pytest.raises(_Stop):
            sim._cycle(None, None)
        ref_s, ref_it = sim.state, sim.intents
    finally:
        sim.state, sim.intents, sim.intent_hooks, sim.cycle = saved
    expected = pack(ref_s, ref_it)
    params = L.parameters(sim.cfg)
    for run in (_teams_py, _teams_all):
        a = {k: v.copy() for k, v in arrays.items()}
        run(a["players"], a["intents"], a["ball"], a["match"], params.fp, params.ip, params.pp, params.lv)
        for key in ("players", "intents", "ball", "match"):
            np.testing.assert_allclose(a[key], expected[key], **TOL, err_msg=key)
    return ref_s, ref_it


CONFIGS = [
    ("medium", "medium", ()),
    ("weak", "strong", ("left_3", "left_7")),
    ("strong", "weak", ("left_0", "right_5")),
    ("strong", "strong", ("right_0",)),
    ("lazy", "medium", ("left_9",)),
    ("medium", "lazy", ()),
    ("weak", "weak", tuple(f"left_{i}" for i in range(11))),
]


@pytest.mark.parametrize("k", range(len(CONFIGS)))
def test_decide_matches_reference_on_played_states(k):
    team, opponent, controlled = CONFIGS[k]
    cfg = _config(team, opponent, controlled)
    g = np.random.default_rng(100 + k)
    sim = _sim(cfg, 100 + k, int(g.integers(0, 40)))
    kinds = set()
    for stage in range(4):
        for t in range(2):
            it, _ = _check_decide(sim, sim.state, sim.intents, t)
            kinds.update(np.unique(it.kick).tolist())
            stirred = _stir(sim, 1000 * k + 10 * stage + t)
            _check_decide(sim, stirred, sim.intents, t)
            reserved, hands_off = _reservations(2000 * k + 10 * stage + t)
            _check_decide(sim, sim.state, sim.intents, t, reserved, hands_off)
            _check_decide(sim, stirred, sim.intents, t, reserved, hands_off)
        _check_teams(sim, sim.state, sim.intents)
        _check_teams(sim, stirred, sim.intents, cycle=0)  # both sides decide
        for _ in range(int(g.integers(20, 150))):
            actions = g.integers(0, NUM_SKILLS, (len(sim.rows), B)) if sim.rows else None
            sim.step(OPS.make_rng(int(g.integers(1 << 30))), actions)


def test_stirred_states_cover_every_decision():
    """Many stirred states, both sides: every kick kind and dribbles."""
    cfg = _config("strong", "medium", ("left_2",))
    sim = _sim(cfg, 7, 60)
    seen = {"kick": set(), "dribble": 0}
    for i in range(40):
        for t in range(2):
            s = _stir(sim, 5000 + 2 * i + t)
            it, _ = _check_decide(sim, s, sim.intents, t)
            seen["kick"].update(np.unique(it.kick[sim.teams[t].rows]).tolist())
            seen["dribble"] += int(it.dribble.sum())
        if i % 10 == 9:
            sim.step(OPS.make_rng(i), np.zeros((1, B), dtype=np.int64))
    assert seen["kick"] == {0.0, 1.0, 2.0, 3.0}
    assert seen["dribble"] > 0


def _scene(cfg, mode, ball, carrier, cycles=0):
    """A simulation at a hand-built state: the kick-off formation, play mode ``mode``, the ball
    at ``ball`` (x, y, vx, vy) and player ``carrier`` (or none) 0.2 m behind it."""
    sim = FullMatchSimulation(OPS, cfg, B)
    sim.reset(OPS.make_rng(3))
    s = sim.state
    g = np.random.default_rng(int(mode) + 31 * (carrier or 0))
    s.x = s.x + g.normal(0.0, 0.5, s.x.shape)
    s.y = s.y + g.normal(0.0, 0.5, s.y.shape)
    s.mode = s.mode * 0 + int(mode)
    s.bx, s.by, s.bvx, s.bvy = (np.full(B, float(v)) + g.normal(0.0, 0.05, B) * (i < 2) for i, v in enumerate(ball))
    s.y[0, :2] = s.y[11, :2] = 0.0  # keepers at +0.0, -0.0 in the right team's frame: the shooter aims by its sign
    near = np.hypot(s.x - s.bx, s.y - s.by) < 0.8  # nobody but the carrier close to the ball
    s.y = s.y + near * np.where(s.by > 0, -1.0, 1.0)
    if carrier is not None:
        back = -0.2 if carrier < 11 else 0.2
        s.x[carrier] = s.bx + back
        s.y[carrier] = s.by
        s.down[carrier] = 0.0
    s.cycles = s.cycles * 0 + cycles
    sim.cycle = cycles
    return sim


M = PlayMode
SET_PLAYS = [
    # (mode, ball (x, y, vx, vy), carrier, expected kick of the carrier)
    (M.CORNER_KICK_LEFT, (14.8, 9.8, 0, 0), 9, 2.0),  # a cross
    (M.CORNER_KICK_RIGHT, (-14.8, -9.8, 0, 0), 20, 2.0),
    (M.GOAL_KICK_LEFT, (-13.5, 1.0, 0, 0), 2, 2.0),  # a long clearance
    (M.GOAL_KICK_RIGHT, (13.5, -1.0, 0, 0), 13, 2.0),
    (M.KICK_IN_LEFT, (3.0, 10.0, 0, 0), 7, None),  # a pass (or a clearance where nobody is free)
    (M.KICK_IN_RIGHT, (-3.0, -10.0, 0, 0), 18, None),
    (M.KICK_OFF_LEFT, (0.0, 0.0, 0, 0), 9, None),
    (M.FREE_KICK_RIGHT, (-5.0, 2.0, 0, 0), 19, None),
    (M.PLAY_ON, (12.0, 0.5, 0, 0), 9, 3.0),  # a shot
    (M.PLAY_ON, (-12.0, -0.5, 0, 0), 20, 3.0),
    (M.PLAY_ON, (-2.0, 3.0, 0, 0), 6, None),  # a dribble or a pass
    (M.PLAY_ON, (2.0, -3.0, 0, 0), 16, None),
]


@pytest.mark.parametrize("level", ["weak", "strong", "lazy"])
@pytest.mark.parametrize("k", range(len(SET_PLAYS)))
def test_set_plays_and_carriers(k, level):
    mode, ball, carrier, expected = SET_PLAYS[k]
    cfg = _config(level, level, ("left_1",))
    sim = _scene(cfg, mode, ball, carrier)
    for t in range(2):
        it, _ = _check_decide(sim, sim.state, sim.intents, t)
        reserved, hands_off = _reservations(k + 10 * t)
        _check_decide(sim, sim.state, sim.intents, t, reserved, hands_off)
        if (carrier < 11) == (t == 0):
            if expected is not None:
                assert (it.kick[carrier] == expected).all(), it.kick[carrier]
            else:
                assert ((it.kick[carrier] > 0) | (it.dribble[carrier] > 0)).all()
        else:  # the other team holds its places at a set play; no carrier of theirs
            assert (it.kick[sim.teams[t].rows] == 0).all()
    _check_teams(sim, sim.state, sim.intents)


def test_set_play_taker_is_not_a_chaser():
    cfg = _config("medium", "medium", ())
    sim = _scene(cfg, M.PLAY_ON, (4.0, 2.0, 0, 0), 9)
    sim.state.taker[:4] = 9  # the left centre forward took the set play: it leaves the ball
    for carrier, side, ball in ((9, 0, (4.0, 2.0, 0, 0)), (20, 1, (-4.0, 2.0, 0, 0))):
        sim = _scene(cfg, M.PLAY_ON, ball, carrier)
        sim.state.taker[:4] = carrier  # it took the last set play: it leaves the ball to the others
        it, _ = _check_decide(sim, sim.state, sim.intents, side)
        acts = (it.kick[carrier] > 0) | (it.dribble[carrier] > 0)
        assert not acts[:4].any() and acts[4:].all()


def test_ties_go_to_the_first_player():
    """Equal chase costs: the lower index chases, the next covers, the third walks home
    (``argmin``'s first among equals)."""
    cfg = _config("medium", "medium", ())
    run = L.parameters(cfg).pp[:, L.PP_RUN]
    for t, sg in ((0, 1.0), (1, -1.0)):
        sim = _scene(cfg, M.PLAY_ON, (2.0 * sg, 0.0, 0, 0), None)
        s = sim.state
        s.bx, s.by = s.bx * 0 + 2.0 * sg, s.by * 0
        r0 = 11 * t
        for k, (x, y) in zip((5, 6, 7), ((1.0, 0.5), (1.0, -0.5), (3.0, 0.5))):
            s.x[r0 + k], s.y[r0 + k], s.down[r0 + k] = x * sg, y * sg, 0.0
        it, _ = _check_decide(sim, s, sim.intents, t)
        np.testing.assert_allclose(it.speed[r0 + 5 : r0 + 7], run[r0 + 5 : r0 + 7, None] + 0 * it.speed[:2], **TOL)
        assert (it.speed[r0 + 7] < run[r0 + 7]).all()
        np.testing.assert_allclose(it.tx[r0 + 5], 1.8 * sg, **TOL)  # behind the ball on the line to the goal


def test_keeper_is_never_a_receiver():
    """At an own kick-in with every other teammate down, the carrier clears (the keeper, free
    and in range, is no receiver)."""
    cfg = _config("strong", "strong", ())
    for t, sg, carrier in ((0, 1.0, 1), (1, -1.0, 12)):
        mode = M.KICK_IN_LEFT if t == 0 else M.KICK_IN_RIGHT
        sim = _scene(cfg, mode, (-10.0 * sg, -10.0 * sg, 0, 0), carrier)
        s = sim.state
        r0 = 11 * t
        s.down[r0 + 1 : r0 + 11] = 1.0
        s.down[carrier] = 0.0
        it, _ = _check_decide(sim, s, sim.intents, t)
        assert (it.kick[carrier] == 2.0).all()
        np.testing.assert_allclose(it.kick_dist[carrier], 14.0, **TOL)  # a long clearance, not the 10.8 m pass


def test_reserved_and_hands_off():
    """Reserved players are never the chaser; a hands-off world has no chaser and no carrier."""
    cfg = _config("strong", "strong", ())
    sim = _scene(cfg, M.PLAY_ON, (4.0, 2.0, 0, 0), 9)
    reserved = np.zeros((11, B))
    reserved[9, :3] = 1.0
    hands_off = np.zeros(B)
    hands_off[3:5] = 1.0
    it, _ = _check_decide(sim, sim.state, sim.intents, 0, reserved, hands_off)
    acts = (it.kick[9] > 0) | (it.dribble[9] > 0)
    assert not acts[:5].any() and acts[5:].all()
    sim = _scene(cfg, M.KICK_IN_RIGHT, (-3.0, -10.0, 0, 0), 18)
    reserved = np.ones((11, B))
    _check_decide(sim, sim.state, sim.intents, 1, reserved, np.ones(B))
    _check_decide(sim, sim.state, sim.intents, 1, reserved, np.zeros(B))


@pytest.mark.parametrize("mode", [M.BEFORE_KICK_OFF, M.GOAL_LEFT, M.GOAL_RIGHT, M.GAME_OVER])
def test_paused_modes_walk_to_the_kick_off_formation(mode):
    cfg = _config("weak", "strong", ("right_4",))
    sim = _scene(cfg, mode, (-12.0, 0.3, -8.0, 0.2), 9)
    for t in range(2):
        it, dive = _check_decide(sim, sim.state, sim.intents, t)
        assert (dive == 0).all()
        rows = sim.teams[t].rows
        sg = 1.0 if t == 0 else -1.0
        np.testing.assert_allclose(it.tx[rows] * sg, np.repeat(L.KICK_OFF_X[:, None], B, 1), **TOL)
    _check_teams(sim, sim.state, sim.intents)


@pytest.mark.parametrize("controlled", [(), ("left_0",), ("right_0",), ("left_0", "right_0")])
def test_keeper_dives_at_a_shot(controlled):
    """A fast ball at the goal beside the keeper: the keeper dives (by its level's reach), the
    loop moves it and lays it down unless it is learning; no dive when the shot is paused or
    the decision cycle is not the team's."""
    cfg = _config("medium", "weak", controlled)
    for t, (ball, keeper) in enumerate((((-12.0, 0.3, -8.0, 0.1), 0), ((12.0, -0.3, 8.0, -0.1), 11))):
        for cycles in (0, 8, 3):
            sim = _scene(cfg, M.PLAY_ON, ball, None, cycles)
            s = sim.state
            s.y[keeper] = -0.5 * (1 if t == 0 else -1)
            s.x[keeper] = ball[0] * 1.2
            s.down[keeper] = 0.0
            s.vx[keeper], s.vy[keeper], s.kick_left[keeper] = 0.3, 0.2, 0.1
            s.down[keeper, 6:] = 0.5  # a fallen keeper does not dive
            _, dive = _check_decide(sim, s, sim.intents, t)
            assert (dive[:6] != 0).all() and (dive[6:] == 0).all()
            ref_s, _ = _check_teams(sim, s, sim.intents)
            applied = ref_s.down[keeper, :6] > 0
            dives = cycles % cfg.levels[[cfg.team, cfg.opponent][t]].reaction_cycles == 0
            assert applied.all() == (dives and AGENTS[keeper] not in controlled)
            assert (ref_s.down[keeper, 6:] == 0.5).all()


def test_defenders_mark_the_nearest_opponent():
    """Defenders of the team without the ball mark an opponent near their home (the first of
    two equally near), or attack the ball in their sector from the goal side."""
    cfg = _config("medium", "medium", ())
    for t, sg in ((0, 1.0), (1, -1.0)):
        sim = _scene(cfg, M.PLAY_ON, (8.0 * sg, -5.0 * sg, 0, 0), None)
        s = sim.state
        s.last_team = s.last_team * 0 - sg  # the other team has the ball
        hx, hy = sim.teams[t].home(s)
        them = 11 if t == 0 else 0
        s.x[them + 1], s.y[them + 1] = (hx[1] + 1.0) * sg, (hy[1] + 1.0) * sg
        s.x[them + 2], s.y[them + 2] = (hx[1] - 1.0) * sg, (hy[1] + 1.0) * sg
        it, _ = _check_decide(sim, s, sim.intents, t)
        row = 1 if t == 0 else 12
        assert np.abs(it.tx[row] * sg - hx[1]).min() > 0.1
        s.bx, s.by = s.bx * 0 - 11.0 * sg, s.by * 0 - 1.0 * sg  # in the sectors of defenders 1 and 2
        it, _ = _check_decide(sim, s, sim.intents, t)
        s.last_team = -s.last_team  # with the ball: no defending
        _check_decide(sim, s, sim.intents, t)


def test_intents_of_other_rows_untouched():
    cfg = _config("medium", "medium", ("left_3",))
    sim = _sim(cfg, 5, 30)
    it = Intents.idle(OPS, sim.state)
    for name in INTENT_NAMES:
        setattr(it, name, np.random.default_rng(1).normal(size=(22, B)))
    _check_decide(sim, sim.state, it, 0)
    _check_decide(sim, sim.state, it, 1)
