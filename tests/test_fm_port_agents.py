"""Equivalence of the learning players' kernels (:mod:`soccerzoo.envs.full_match.kernels.agents`)
with the NumPy reference (actions.py, observations.py, FullMatchSimulation's masks/observe/global_state).

States come from reference matches stepped with random actions for several sets of learning
players (left, right, both teams, a few of each) and ``k_nearest`` 1, 4 and 10, checked
as they are and again with hand-made edits (every play mode for both sides, fallen players,
kicks being set up, a ball at an agent's feet or in the air, scores and times to clip).
Each kernel runs as plain Python and compiled.
"""

from __future__ import annotations

import copy

import numba
import numpy as np
import pytest

from soccerzoo.envs.engine.backend import numpy_ops
from soccerzoo.envs.full_match import observations as ref_obs
from soccerzoo.envs.full_match.actions import NUM_SKILLS, AgentFrames, continuous_intents, discrete_intents
from soccerzoo.envs.full_match.config import KICK_OFF_FORMATION, TEAM_SIZE
from soccerzoo.envs.full_match.full_match import make_config
from soccerzoo.envs.full_match.kernels import agents as K
from soccerzoo.envs.full_match.kernels import layout as L
from soccerzoo.envs.full_match.kernels.port_check import pack
from soccerzoo.envs.full_match.physics import LOW_BALL_CLEARANCE
from soccerzoo.envs.full_match.simulation import FullMatchSimulation
from soccerzoo.envs.full_match.state import Intents

OPS = numpy_ops(np.float64)
TOL = {"rtol": 1e-7, "atol": 1e-7}


# -- the kernels over every world and agent, as plain Python and compiled ------------------------
def _discrete(players, intents, ball, match, fp, ip, pp, skills):
    for w in range(players.shape[0]):
        for a in range(ip[L.IP_NUM_AGENTS]):
            K.discrete_intents(players, intents, ball, match, fp, ip, pp, w, a, skills[w, a])


def _continuous(players, intents, fp, ip, pp, kt, action):
    for w in range(players.shape[0]):
        for a in range(ip[L.IP_NUM_AGENTS]):
            K.continuous_intents(players, intents, fp, ip, pp, kt, w, a, action[w, a, 0], action[w, a, 1],
                                 action[w, a, 2], action[w, a, 3], action[w, a, 4], action[w, a, 5])  # fmt: skip


def _masks(players, ball, fp, ip, may_kick, low_ball, masks):
    for w in range(players.shape[0]):
        for a in range(ip[L.IP_NUM_AGENTS]):
            K.action_mask(players, ball, fp, ip, w, a, may_kick[w, a], low_ball, masks)


def _observe(players, ball, match, fp, ip, out):
    for w in range(players.shape[0]):
        for a in range(ip[L.IP_NUM_AGENTS]):
            K.observe(players, ball, match, fp, ip, w, a, out)


def _global_state(players, ball, match, fp, out):
    for w in range(players.shape[0]):
        K.global_state(players, ball, match, fp, w, out)


FUNCTIONS = (_discrete, _continuous, _masks, _observe, _global_state)
RUNNERS = {"python": {f.__name__: f for f in FUNCTIONS}}


def runners() -> dict[str, dict]:
    """The plain Python and the compiled wrappers (compiled once, on first use)."""
    if "compiled" not in RUNNERS:
        RUNNERS["compiled"] = {f.__name__: numba.njit(cache=False)(f) for f in FUNCTIONS}
    return RUNNERS


# -- the reference ---------------------------------------------------------------------------------
def _copy_intents(it: Intents) -> Intents:
    return Intents(**{name: getattr(it, name).copy() for name in Intents.__dataclass_fields__})


def _stable_neighbours(sim: FullMatchSimulation) -> tuple[np.ndarray, list]:
    """The reference observation's neighbour blocks ``(A, 6k, B)`` with ties broken by index
    (a stable argsort), and per group (teammates, opponents) the squared distances ``(A, m, B)``
    and the members' triplets ``(A, m, 3, B)`` as the reference computes them."""
    obs, s, k = sim.observer, sim.state, sim.cfg.k_nearest
    rows, sg = obs.rows, obs.sign
    x, y = s.x[rows] * sg, s.y[rows] * sg
    standing = OPS.to_float(s.down <= 0.0)
    blocks, groups = [], []
    for group in (obs.mates, obs.opps):
        dx = s.x[group] * sg[:, :, None] - x[:, None]
        dy = s.y[group] * sg[:, :, None] - y[:, None]
        d = dx * dx + dy * dy
        order = np.argsort(d, axis=1, kind="stable")[:, :k]
        block = np.zeros((len(rows), 3 * k, s.bx.shape[0]))
        block[:, 0::3] = np.take_along_axis(dx, order, 1) / 30.0
        block[:, 1::3] = np.take_along_axis(dy, order, 1) / 20.0
        block[:, 2::3] = np.take_along_axis(standing[group], order, 1)
        blocks.append(np.clip(block, -1.0, 1.0))
        triplets = np.clip(np.stack([dx / 30.0, dy / 20.0, standing[group]], 2), -1.0, 1.0)
        groups.append((d, triplets))
    return np.concatenate(blocks, 1), groups


def _check_reference_is_a_sort(ref_block: np.ndarray, groups: list, k: int) -> None:
    """The reference's neighbours are the k nearest in some order of equal distances: each entry
    is a member's triplet whose distance is the entry's place in the sorted distances."""
    for g, (d, triplets) in enumerate(groups):
        sorted_d = np.sort(d, axis=1)[:, :k]  # (A, k, B)
        ref = ref_block[:, 3 * k * g : 3 * k * (g + 1)].reshape(d.shape[0], k, 3, d.shape[2])
        same = (ref[:, :, None] == triplets[:, None]).all(3)  # (A, k, m, B)
        at_place = d[:, None] == sorted_d[:, :, None]  # (A, k, m, B)
        assert (same & at_place).any(2).all()


def _low_ball(sim: FullMatchSimulation) -> float:
    return sim.cfg.ball.radius + LOW_BALL_CLEARANCE


def check_state(sim: FullMatchSimulation, rng: np.random.Generator, ties: bool = False) -> None:
    """Compare every kernel with the reference on the simulation's current state."""
    cfg, s = sim.cfg, sim.state
    rows, n_agents, B = sim.rows, len(sim.rows), sim.num_worlds
    k = cfg.k_nearest
    size = ref_obs.observation_size(k)
    params = L.parameters(cfg, size)
    fp, ip, pp, kt = params.fp, params.ip, params.pp, params.kt
    assert fp[L.F_REACH] == sim.kicks.reach

    # discrete intents: every skill appears, and once no kick skill at all (the reference then
    # leaves kick_dir and kick_dist alone: NaN marks them, not compared)
    skill_sets = [(np.arange(n_agents)[:, None] + np.arange(B)[None] * 5 + rng.integers(0, 16)) % NUM_SKILLS,
                  rng.integers(0, NUM_SKILLS, (n_agents, B)),
                  rng.choice([0, 1, 5, 9, 10, 14, 15], (n_agents, B)),
                  np.full((n_agents, B), 14)]  # fmt: skip
    expected_continuous = None
    for skills in skill_sets:
        ref_it = _copy_intents(sim.intents)
        ref_it.kick_dir[rows] = np.nan
        ref_it.kick_dist[rows] = np.nan
        discrete_intents(OPS, s, sim.frames, skills, sim.teams, sim.pp, cfg, ref_it)
        expected = pack(s, ref_it)["intents"]
        for run in runners().values():
            arrays = pack(s, sim.intents)
            run["_discrete"](arrays["players"], arrays["intents"], arrays["ball"], arrays["match"], fp, ip, pp,
                             np.ascontiguousarray(skills.T))  # fmt: skip
            known = ~np.isnan(expected)
            np.testing.assert_allclose(arrays["intents"][known], expected[known], **TOL)
            assert np.isnan(expected[:, rows][:, :, [L.IT_KICK_DIR, L.IT_KICK_DIST]]).all() == (
                not (expected[:, rows, L.IT_KICK] > 0).any()
            )

    # continuous intents, with the boundaries (0 forward, 0 trigger) among the random actions
    action = rng.uniform(-1.0, 1.0, (n_agents, 6, B))
    action[rng.random(action.shape) < 0.1] = 0.0
    action[rng.random(action.shape) < 0.05] = 1.0
    action[rng.random(action.shape) < 0.05] = -1.0
    ref_it = _copy_intents(sim.intents)
    continuous_intents(OPS, s, sim.frames, action, sim.pp, sim.kicks, ref_it)
    expected_continuous = pack(s, ref_it)["intents"]
    for run in runners().values():
        arrays = pack(s, sim.intents)
        run["_continuous"](arrays["players"], arrays["intents"], fp, ip, pp, kt,
                           np.ascontiguousarray(action.transpose(2, 0, 1)))  # fmt: skip
        np.testing.assert_allclose(arrays["intents"], expected_continuous, **TOL)

    # masks (float and integer arrays), exactly
    arrays = pack(s, sim.intents)
    ref_masks = sim.masks().transpose(2, 0, 1)  # (B, A, 16)
    may_kick = np.ascontiguousarray(sim._may_kick()[1][rows].T)  # (B, A)
    for run in runners().values():
        for dtype in (np.float64, np.float32, np.int8):
            masks = np.full((B, n_agents, NUM_SKILLS), 7, dtype=dtype)
            run["_masks"](arrays["players"], arrays["ball"], fp, ip, may_kick, _low_ball(sim), masks)
            np.testing.assert_array_equal(masks, ref_masks)

    # observations: neighbours in stable order (the reference's argsort breaks ties by the
    # machine's sort: checked to be a sort), everything else as the reference
    ref = sim.observe()  # (A, D, B)
    stable, groups = _stable_neighbours(sim)
    _check_reference_is_a_sort(ref[:, 16 : 16 + 6 * k], groups, k)
    expected_obs = ref.copy()
    expected_obs[:, 16 : 16 + 6 * k] = stable
    expected_obs = expected_obs.transpose(2, 0, 1)
    if ties:  # some agent has neighbours at equal distances
        assert any((np.diff(np.sort(d, axis=1), axis=1) == 0.0).any() for d, _ in groups)
    for run in runners().values():
        for dtype in (np.float64, np.float32):
            out = np.full((B, n_agents, size), np.nan, dtype=dtype)
            run["_observe"](arrays["players"], arrays["ball"], arrays["match"], fp, ip, out)
            tol = TOL if dtype == np.float64 else {"rtol": 1e-6, "atol": 1e-6}
            np.testing.assert_allclose(out, expected_obs, **tol)

    # global state
    ref_state = sim.global_state().T
    assert ref_state.shape[1] == K.STATE_SIZE
    for run in runners().values():
        out = np.full((B, K.STATE_SIZE), np.nan)
        run["_global_state"](arrays["players"], arrays["ball"], arrays["match"], fp, out)
        np.testing.assert_allclose(out, ref_state, **TOL)


def _edit(sim: FullMatchSimulation, rng: np.random.Generator, offset: int) -> None:
    """Hand-made edits of the state: every play mode across the worlds, fallen players and kicks
    being set up, the ball at agents' feet (in front or behind, low or high), clipped values."""
    s, B = sim.state, sim.num_worlds
    s.mode = (np.arange(B) + offset) % L.NUM_MODES
    s.mode_time = rng.choice([0.0, 0.5, 1.0, 3.0, 20.0], B)
    s.down = np.where(rng.random(s.down.shape) < 0.2, rng.choice([0.3, 2.0], s.down.shape), 0.0)
    s.kick_left = np.where(rng.random(s.kick_left.shape) < 0.15, 0.2, 0.0)
    for w in range(B):
        p = sim.rows[rng.integers(len(sim.rows))]
        ahead = rng.choice([0.1, -0.1, 0.3, 0.0])
        s.bx[w] = s.x[p, w] + ahead * np.cos(s.h[p, w])
        s.by[w] = s.y[p, w] + ahead * np.sin(s.h[p, w])
        s.bz[w] = rng.choice([sim.cfg.ball.radius, 0.2, 1.5, 3.0])
    s.bvx, s.bvy, s.bvz = (rng.normal(0.0, 10.0, B) for _ in range(3))
    s.vx = rng.normal(0.0, 1.0, s.vx.shape)
    s.score_left = rng.integers(0, 8, B).astype(np.float64)
    s.score_right = rng.integers(0, 8, B).astype(np.float64)
    s.second_half = rng.integers(0, 2, B).astype(np.float64)
    s.time = rng.uniform(0.0, 2.5 * sim.cfg.half_time_s, B)
    s.x[rng.integers(0, 22), :] = 16.5  # beyond the end line: clipped
    # world 0: the first agent's two nearest opponents at equal distances (mark takes the first)
    p = sim.rows[0]
    o = np.array([12, 17]) if p < TEAM_SIZE else np.array([3, 6])
    s.x[p, 0], s.y[p, 0] = 1.0, 2.0
    s.x[o, 0], s.y[o, 0] = 1.5, (2.25, 1.75)


SCENARIOS = [
    ("left", 4, "discrete", (0, 1, 40, 200)),
    ("right", 1, "discrete", (0, 30, 150)),
    ("all", 10, "discrete", (0, 80, 300)),
    (["left_3", "right_0", "right_9"], 4, "continuous", (0, 50, 250)),
    (["right_10", "left_0"], 10, "discrete", (0, 120)),
]


@pytest.mark.parametrize("scenario", range(len(SCENARIOS)))
def test_agents_match_reference(scenario):
    controlled, k, action_type, checkpoints = SCENARIOS[scenario]
    cfg = make_config(controlled=controlled, k_nearest=k, action_type=action_type)
    B = 6
    sim = FullMatchSimulation(OPS, cfg, B)
    rng = np.random.default_rng(100 + scenario)
    sim.reset(rng)
    n_agents = len(sim.rows)
    cycle = 0
    for c, target in enumerate(checkpoints):
        while cycle < target:
            if action_type == "discrete":  # mostly at the ball, so that kicks happen
                skills = rng.integers(0, NUM_SKILLS, (n_agents, B))
                skills = np.where(rng.random(skills.shape) < 0.5, rng.choice([9, 10, 11, 12, 13], skills.shape), skills)
                sim.step(rng, skills)
            else:
                sim.step(rng, rng.uniform(-1.0, 1.0, (n_agents, 6, B)))
            cycle += 1
        check_state(sim, rng, ties=target == 0)
        saved_state, saved_intents = copy.deepcopy(sim.state), _copy_intents(sim.intents)
        _edit(sim, rng, offset=7 * c + scenario)
        check_state(sim, rng)
        _edit(sim, rng, offset=7 * c + scenario + 11)  # the other half of the modes
        check_state(sim, rng)
        sim.state, sim.intents = saved_state, saved_intents


def test_kick_off_ties_are_broken_by_index():
    """In the symmetric kick-off formation a centre player sees pairs of teammates at equal
    distances: the nearer-indexed one comes first (the stable order)."""
    cfg = make_config(controlled="all", k_nearest=10)
    sim = FullMatchSimulation(OPS, cfg, 1)
    sim.reset(np.random.default_rng(3))
    fp, ip = L.parameters(cfg).fp, L.parameters(cfg).ip
    arrays = pack(sim.state)
    size = K.observation_size(10)
    out = np.zeros((1, 22, size))
    for run in runners().values():
        run["_observe"](arrays["players"], arrays["ball"], arrays["match"], fp, ip, out)
        a = 9  # left_9 at (-0.35, 0): left_8 and left_10 at (-3, -6) and (-3, 6), equally far
        assert KICK_OFF_FORMATION[8][0] == KICK_OFF_FORMATION[10][0] and KICK_OFF_FORMATION[9][1] == 0.0
        block = out[0, a, 16 : 16 + 30].reshape(10, 3)
        dy = [KICK_OFF_FORMATION[i][1] - KICK_OFF_FORMATION[9][1] for i in range(TEAM_SIZE) if i != 9]
        dx = [KICK_OFF_FORMATION[i][0] - KICK_OFF_FORMATION[9][0] for i in range(TEAM_SIZE) if i != 9]
        d = np.array(dx) ** 2 + np.array(dy) ** 2
        order = np.argsort(d, kind="stable")
        np.testing.assert_allclose(block[:, 0], np.clip(np.array(dx)[order] / 30.0, -1, 1), **TOL)
        np.testing.assert_allclose(block[:, 1], np.clip(np.array(dy)[order] / 20.0, -1, 1), **TOL)
        pair = [list(order).index(8), list(order).index(9)]  # left_8, left_10 (mates 8 and 9)
        assert pair[1] == pair[0] + 1


def test_tables_match_reference():
    frames = AgentFrames(OPS, [0, 12])
    np.testing.assert_array_equal(K.SKILL_KIND, frames.kind)
    np.testing.assert_array_equal(K.MOVE_DX, frames.move_dx)
    np.testing.assert_array_equal(K.MOVE_DY, frames.move_dy)
    np.testing.assert_array_equal(K.MOVE_TH, frames.move_th)
    np.testing.assert_array_equal(K.IS_MOVE, frames.is_move)
    np.testing.assert_array_equal(K.SKILL_WALKS, frames.walks)
    np.testing.assert_array_equal(K.SKILL_RUNS, frames.runs)
    np.testing.assert_array_equal(K.SKILL_KICK, frames.kick)
    np.testing.assert_array_equal(K.SKILL_DRIBBLE, frames.dribble)
    np.testing.assert_array_equal(K.RELATIVE_TABLE[0], ref_obs._relative_table(True))
    np.testing.assert_array_equal(K.RELATIVE_TABLE[1], ref_obs._relative_table(False))
    assert K.STATE_SIZE == ref_obs.STATE_SIZE == 185
    assert K.RELATIVE_MODES == ref_obs.RELATIVE_MODES
    assert [K.observation_size(k) for k in (1, 4, 10)] == [48, 66, 102]
