"""The full match's referee kernels (``envs/full_match/kernels/referee.py``) against the NumPy referee.

States come from the NumPy simulation itself (each cycle's state just before its referee, and
the player who touched the ball), from those states with ball, play mode, clocks, taker and
players shuffled to where the rules act, and from hand-made states for every rule. Each is
judged by the NumPy referee and by the kernel, as plain Python and compiled: equal values on
the batch (as the reference runs many worlds), and equal bits, the signs of zeros included,
against the reference run on each world alone (``B = 1``, what the kernel ports).
"""

from __future__ import annotations

import copy
import dataclasses
import math

import numba
import numpy as np
import pytest

from soccerzoo.envs.engine.backend import numpy_ops
from soccerzoo.envs.full_match import referee as ref
from soccerzoo.envs.full_match import simulation as simulation_module
from soccerzoo.envs.full_match.actions import NUM_SKILLS
from soccerzoo.envs.full_match.config import FullMatchConfig, PlayMode
from soccerzoo.envs.full_match.full_match import make_config
from soccerzoo.envs.full_match.kernels import layout as L
from soccerzoo.envs.full_match.kernels import referee as K
from soccerzoo.envs.full_match.kernels.port_check import pack
from soccerzoo.envs.full_match.simulation import FullMatchSimulation
from soccerzoo.envs.full_match.state import EVENTS, MatchState

OPS = numpy_ops(np.float64)
PM = PlayMode
CFG = FullMatchConfig(controlled=())
R = CFG.ball.radius
ENTERED_MODES = tuple(m for m in PM if m not in (PM.OFFSIDE_LEFT, PM.OFFSIDE_RIGHT, PM.DIRECT_FREE_KICK_LEFT,
                                                 PM.DIRECT_FREE_KICK_RIGHT, PM.PASS_LEFT, PM.PASS_RIGHT))  # fmt: skip
ARRAYS = ("players", "ball", "match")


# -- compiled wrappers -----------------------------------------------------------------------------------------
@numba.njit(cache=False)
def _referee_all(players, ball, match, fp, ip, touchers, events, scored):
    for w in range(players.shape[0]):
        scored[w] = K.referee_cycle(players, ball, match, fp, ip, w, touchers[w], events)


@numba.njit(cache=False)
def _reset_all(players, intents, ball, match, fp, tosses):
    for w in range(players.shape[0]):
        K.reset_world(players, intents, ball, match, fp, w, tosses[w])


@numba.njit(cache=False)
def _may_kick_all(match, fp, out):
    for w in range(match.shape[0]):
        free = K.ball_free(match, fp, w)
        out[w, 0] = free
        out[w, 1] = K.may_kick_team(match, 1.0, free, w)
        out[w, 2] = K.may_kick_team(match, -1.0, free, w)


def _rule(rule, players, ball, match, fp, ip, w, toucher, out):
    """Kernel rule number ``rule`` on world ``w``; what it returns into ``out[w]``."""
    play = L.in_play(match[w, L.M_MODE])
    if rule == 0:
        out[w, 0], out[w, 1] = K.register_touch(match, w, toucher)
    elif rule == 1:
        out[w, 0] = K.check_double_touch(ball, match, fp, w, toucher)
    elif rule == 2:
        out[w, 0], out[w, 1], out[w, 2] = K.check_goal(ball, match, fp, w, play)
    elif rule == 3:
        out[w, 0], out[w, 1], out[w, 2] = K.check_out(ball, match, fp, w, play)
    elif rule == 4:
        K.clear_set_play(players, ball, match, fp, w)
    elif rule == 5:
        out[w, 0] = K.check_illegal_defence(players, fp, ip, w)
    elif rule == 6:
        out[w, 0] = K.check_fallen(players, ball, fp, w)
    elif rule == 7:
        out[w, 0] = K.check_drop_ball(ball, match, fp, w)
    elif rule == 8:
        out[w, 0], out[w, 1], out[w, 2] = K.check_time(players, ball, match, fp, w)
    elif rule == 9:
        K.kick_off(players, ball, match, fp, w, 1.0 if toucher % 2 == 0 else -1.0)
    else:
        K.start_mode(
            ball, match, w, float(toucher % L.NUM_MODES), ball[w, L.B_X] - 1.0, -ball[w, L.B_Y], fp[L.F_BALL_RADIUS]
        )


_rule_compiled = numba.njit(cache=False)(_rule)


@numba.njit(cache=False)
def _rule_all(rule, players, ball, match, fp, ip, touchers, out):
    for w in range(players.shape[0]):
        _rule_compiled(rule, players, ball, match, fp, ip, w, touchers[w], out)


def _rule_all_python(rule, players, ball, match, fp, ip, touchers, out):
    for w in range(players.shape[0]):
        _rule(rule, players, ball, match, fp, ip, w, touchers[w], out)


def _referee_all_python(players, ball, match, fp, ip, touchers, events, scored):
    for w in range(players.shape[0]):
        scored[w] = K.referee_cycle(players, ball, match, fp, ip, w, touchers[w], events)


RUNNERS = {"python": _referee_all_python, "compiled": _referee_all}
RULE_RUNNERS = {"python": _rule_all_python, "compiled": _rule_all}


def reference_rule(rule, s, t, toucher, cfg):
    """The NumPy rule ``rule`` (as :func:`_rule` numbers them) on ``s``; what it returns, ``(k, B)``."""
    b = s.bx.shape[0]
    ones = np.ones(b)
    if rule == 0:
        out = ref.register_touch(OPS, s, t, toucher)
    elif rule == 1:
        out = (ref.check_double_touch(OPS, s, t, toucher, cfg),)
    elif rule == 2:
        out = ref.check_goal(OPS, s, t, cfg, t.in_play[s.mode])
    elif rule == 3:
        out = ref.check_out(OPS, s, cfg, t.in_play[s.mode])
    elif rule == 4:
        out = (ref.clear_set_play(OPS, s, t, cfg),)
    elif rule == 5:
        out = (ref.check_illegal_defence(OPS, s, t, cfg),)
    elif rule == 6:
        out = (ref.check_fallen(OPS, s, t, cfg),)
    elif rule == 7:
        out = (ref.check_drop_ball(OPS, s, t, cfg),)
    elif rule == 8:
        out = ref.check_time(OPS, s, t, cfg)
    elif rule == 9:
        out = (ref.kick_off(OPS, s, t, ones, np.where(toucher % 2 == 0, 1.0, -1.0), cfg.ball.radius),)
    else:
        out = (ref.start_mode(OPS, s, ones, toucher % L.NUM_MODES, s.bx - 1.0, -s.by, cfg.ball.radius),)
    return [np.zeros(b) if v is None else np.broadcast_to(np.asarray(v, dtype=float), (b,)) for v in out]


# -- states ----------------------------------------------------------------------------------------------------
def single(s: MatchState, w: int) -> MatchState:
    """World ``w`` of ``s`` as a state of its own (B = 1)."""
    values = {}
    for f in dataclasses.fields(MatchState):
        if f.name == "events":
            values["events"] = {e: v[w : w + 1].copy() for e, v in s.events.items()}
        else:
            values[f.name] = getattr(s, f.name)[..., w : w + 1].copy()
    return MatchState(**values)


def record(cfg: FullMatchConfig, num_worlds: int, cycles: int, seed: int, every: int) -> list:
    """``(state, toucher)`` just before the referee, every ``every`` cycles and wherever a ball is out,
    from a simulation stepped with random discrete actions."""
    sim = FullMatchSimulation(OPS, cfg, num_worlds)
    rng = OPS.make_rng(seed)
    sim.reset(rng)
    records = []
    real = simulation_module.referee_cycle
    pitch = cfg.pitch

    def spy(ops, s, t, toucher, c):
        out = (np.abs(s.bx) > pitch.half_length + R).any() or (np.abs(s.by) > pitch.half_width + R).any()
        if out or sim.cycle % every == 0:
            records.append((copy.deepcopy(s), toucher.copy()))
        return real(ops, s, t, toucher, c)

    pick = np.random.default_rng(seed)
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(simulation_module, "referee_cycle", spy)
        for _ in range(cycles):
            actions = pick.integers(0, NUM_SKILLS, (len(sim.rows), num_worlds)) if sim.rows else None
            sim.step(rng, actions)
    return records


def fuzz(s: MatchState, rng: np.random.Generator, cfg: FullMatchConfig) -> tuple[MatchState, np.ndarray]:
    """A copy of ``s`` with ball, mode, clocks, taker and some players moved to where rules act, and touchers."""
    s = copy.deepcopy(s)
    b = s.bx.shape[0]
    hl, hw, r = cfg.pitch.half_length, cfg.pitch.half_width, R
    for w in range(b):
        kind = rng.integers(0, 7)
        if kind == 0:  # into or beside a goal, maybe over the bar
            s.bx[w] = rng.choice([-1.0, 1.0]) * (hl + r + rng.uniform(0.0, 0.4))
            s.by[w] = rng.uniform(-1.6, 1.6)
            s.bz[w] = rng.choice([r, rng.uniform(r, 1.2)])
        elif kind == 1:  # over a touch line
            s.bx[w] = rng.uniform(-hl - 0.2, hl + 0.2)
            s.by[w] = rng.choice([-1.0, 1.0]) * (hw + r + rng.uniform(0.0, 0.3))
        elif kind == 2:  # in or near a penalty area
            s.bx[w] = rng.choice([-1.0, 1.0]) * rng.uniform(12.5, hl)
            s.by[w] = rng.uniform(-3.5, 3.5)
        elif kind == 3:  # on a line
            s.bx[w] = rng.choice([-1.0, 1.0]) * (hl + r)
        s.bvx[w], s.bvy[w] = rng.normal(0.0, 2.0, 2)
        s.mode[w] = int(PM.PLAY_ON) if rng.random() < 0.3 else int(rng.choice(ENTERED_MODES))
        s.mode_time[w] = rng.choice([rng.uniform(0.0, 16.0), 0.25, 0.29, 0.97, 0.99, 2.97, 2.99, 14.97, 14.99])
        s.taker[w] = rng.choice([-1, rng.integers(0, 22), s.last_player[w]])
        s.indirect[w] = float(rng.integers(0, 2))
        s.last_team[w] = rng.choice([-1.0, 0.0, 1.0])
        s.spot_x[w], s.spot_y[w] = rng.uniform(-hl, hl), rng.uniform(-hw, hw)
        half = cfg.half_cycles
        s.play_cycles[w] = rng.choice([rng.integers(0, 2 * half), half - 1, half, 2 * half - 1, 2 * half])
        s.second_half[w] = float(s.play_cycles[w] > half or rng.random() < 0.3)
        # a few players into the penalty areas, some lying long
        for p in rng.choice(22, rng.integers(0, 8), replace=False):
            side = 1.0 if p < 11 else -1.0
            s.x[p, w] = -side * rng.uniform(hl - 2.0, hl)
            s.y[p, w] = rng.uniform(-3.2, 3.2)
            s.in_area[p, w] = float(rng.integers(0, 2))
        for p in rng.choice(22, rng.integers(0, 3), replace=False):
            s.down_time[p, w] = rng.choice([rng.uniform(0.0, 40.0), 14.99, 15.01, 29.99, 30.01])
        for p in rng.choice(22, rng.integers(0, 3), replace=False):  # opponents at the ball
            s.x[p, w], s.y[p, w] = s.bx[w] + rng.uniform(-2.0, 2.0), s.by[w] + rng.uniform(-2.0, 2.0)
    s.time = s.play_cycles * 0.02
    touchers = np.where(rng.random(b) < 0.3, -1, rng.integers(0, 22, b))
    touchers = np.where(rng.random(b) < 0.3, s.taker, touchers)
    return s, touchers.astype(np.int64)


def assert_bits(got: np.ndarray, want: np.ndarray, what: str) -> None:
    """Equal values and equal signs of zeros."""
    np.testing.assert_array_equal(got, want, err_msg=what)
    np.testing.assert_array_equal(np.signbit(got), np.signbit(want), err_msg=f"{what}: signs of zeros")


def assert_state(arrays: dict, s: MatchState, what: str, bits: bool, worlds=slice(None)) -> None:
    """The kernel arrays (of ``worlds``) hold the state ``s``: exactly (``bits``: signs of zeros too)."""
    want = pack(s)
    for name in ARRAYS:
        if bits:
            assert_bits(arrays[name][worlds], want[name], f"{what}: {name}")
        else:
            np.testing.assert_allclose(
                arrays[name][worlds], want[name], rtol=1e-7, atol=1e-7, err_msg=f"{what}: {name}"
            )


def kernel_cycle(s: MatchState, touchers: np.ndarray, cfg: FullMatchConfig, runner: str):
    """The kernel referee cycle on a packed copy of ``s``: ``(arrays, scored, events)``."""
    par = L.parameters(cfg)
    arrays = pack(s)
    b = s.bx.shape[0]
    events = np.zeros((b, L.N_EVENTS))
    scored = np.zeros(b)
    RUNNERS[runner](arrays["players"], arrays["ball"], arrays["match"], par.fp, par.ip, touchers, events, scored)
    return arrays, scored, events


def reference_cycle(s: MatchState, touchers: np.ndarray, cfg: FullMatchConfig):
    """The NumPy referee cycle on a copy of ``s``: ``(state, scored, events (B, 13))``."""
    s = copy.deepcopy(s)
    scored, events = ref.referee_cycle(OPS, s, ref.RuleTables(OPS), touchers, cfg)
    b = s.bx.shape[0]
    table = np.stack([np.broadcast_to(np.asarray(events[e], dtype=float), (b,)) for e in EVENTS], axis=1)
    return s, np.broadcast_to(np.asarray(scored, dtype=float), (b,)), table


def assert_batch(arrays: dict, s: MatchState, cfg: FullMatchConfig, what: str) -> int:
    """The kernel arrays hold the batch state ``s`` but for players beamed to the other touch line by a
    fallen foul (returns how many): the reference's side is that of a ball at ``y = +-0.0``, and another
    world's restart this cycle turns -0.0 into +0.0 (``old + new * 0``), which the kernel, as one world, does not."""
    want = pack(s)
    flipped = 0
    for name in ARRAYS:
        got = arrays[name]
        differ = ~np.isclose(got, want[name], rtol=1e-7, atol=1e-7)
        if name == "players":
            beamed = (np.abs(want[name]) == cfg.pitch.half_width + 0.5) & (got == -want[name])
            beamed[..., : L.P_Y] = beamed[..., L.P_Y + 1 :] = False
            flipped = int((differ & beamed).sum())
            differ &= ~beamed
        assert not differ.any(), f"{what}: {name} differs at {np.argwhere(differ).tolist()}"
    return flipped


def check_cycle(s: MatchState, touchers: np.ndarray, cfg: FullMatchConfig, runner: str, what: str) -> int:
    """Kernel and reference agree on the whole batch (:func:`assert_batch`), and bit for bit with the
    reference on each world alone. Returns the players beamed to the other side than in the batch."""
    arrays, scored, events = kernel_cycle(s, touchers, cfg, runner)
    want, want_scored, want_events = reference_cycle(s, touchers, cfg)
    flipped = assert_batch(arrays, want, cfg, what)
    np.testing.assert_array_equal(scored, want_scored, err_msg=f"{what}: scored")
    np.testing.assert_array_equal(events, want_events, err_msg=f"{what}: events")
    for w in range(s.bx.shape[0]):
        one, one_scored, one_events = reference_cycle(single(s, w), touchers[w : w + 1], cfg)
        assert_state(arrays, one, f"{what}, world {w} alone", bits=True, worlds=slice(w, w + 1))
        assert scored[w] == one_scored[0], f"{what}, world {w}: scored"
        np.testing.assert_array_equal(events[w], one_events[0], err_msg=f"{what}, world {w}: events")
    return flipped


@pytest.fixture(scope="module")
def records():
    """Realistic states: random skills against a built-in team (short halves: half time and the end
    come), and two built-in teams of different levels."""
    fast = make_config(controlled="left", half_time_s=6.0, team="strong", opponent="weak")
    builtin = FullMatchConfig(controlled=(), half_time_s=8.0, team="strong", opponent="medium")
    return [(fast, *rec) for rec in record(fast, 12, 650, 1, 9)] + [
        (builtin, *rec) for rec in record(builtin, 8, 450, 2, 15)
    ]


# -- equivalence on realistic and shuffled states ----------------------------------------------------------------
@pytest.mark.parametrize("runner", ["python", "compiled"])
def test_referee_cycle_on_simulated_states(records, runner):
    """Each recorded state with the toucher the physics found, with nobody, and with other players."""
    rng = np.random.default_rng(5)
    stride = 1 if runner == "compiled" else 3
    for i, (cfg, s, toucher) in enumerate(records[::stride]):
        b = s.bx.shape[0]
        others = np.where(rng.random(b) < 0.5, s.taker, rng.integers(0, 22, b)).astype(np.int64)
        for variant, t in (("physics", toucher), ("nobody", np.full(b, -1)), ("others", others)):
            check_cycle(s, t.astype(np.int64), cfg, runner, f"record {i}, toucher {variant}")


@pytest.mark.parametrize("runner", ["python", "compiled"])
def test_referee_cycle_on_shuffled_states(records, runner):
    """Recorded states with the ball out, in goals and areas, every play mode, clocks at the rules' limits."""
    rng = np.random.default_rng(7)
    cfg, _, _ = records[0]
    count = {e: 0.0 for e in EVENTS}
    for i, (cfg, s, _) in enumerate(records[::3]):
        fuzzed, touchers = fuzz(s, rng, cfg)
        check_cycle(fuzzed, touchers, cfg, runner, f"shuffled record {i}")
        _, _, events = reference_cycle(fuzzed, touchers, cfg)
        for e, name in enumerate(EVENTS):
            count[name] += events[:, e].sum()
    assert [e for e, v in count.items() if v == 0] == [], count  # every rule acted somewhere


@pytest.mark.parametrize("runner", ["python", "compiled"])
@pytest.mark.parametrize("rule", range(11))
def test_rules_alone(records, rule, runner):
    """Each rule function on shuffled states: what it returns and writes, on the batch and on each world alone."""
    rng = np.random.default_rng(11 + rule)
    tables = ref.RuleTables(OPS)
    for i, (cfg, s, _) in enumerate(records[::10]):
        fuzzed, touchers = fuzz(s, rng, cfg)
        par = L.parameters(cfg)
        arrays = pack(fuzzed)
        b = fuzzed.bx.shape[0]
        out = np.zeros((b, 3))
        RULE_RUNNERS[runner](rule, arrays["players"], arrays["ball"], arrays["match"], par.fp, par.ip, touchers, out)
        want = copy.deepcopy(fuzzed)
        returned = reference_rule(rule, want, tables, touchers, cfg)
        assert_state(arrays, want, f"rule {rule}, record {i}", bits=False)
        for k, v in enumerate(returned):
            np.testing.assert_array_equal(out[:, k], v, err_msg=f"rule {rule}, record {i}: returned {k}")
        for w in range(b):
            one = single(fuzzed, w)
            returned = reference_rule(rule, one, tables, touchers[w : w + 1], cfg)
            assert_state(arrays, one, f"rule {rule}, record {i}, world {w} alone", bits=True, worlds=slice(w, w + 1))
            for k, v in enumerate(returned):
                assert out[w, k] == v[0], f"rule {rule}, record {i}, world {w}: returned {k}"


@pytest.mark.parametrize("runner", ["python", "compiled"])
def test_ball_free_and_may_kick(records, runner):
    """``ball_free`` and ``may_kick_team`` are ``FullMatchSimulation._may_kick`` per world and team."""
    sim = FullMatchSimulation(OPS, CFG, 2 * len(ENTERED_MODES))
    sim.reset(OPS.make_rng(0))
    states = [s for _, s, _ in records[::5]]
    seen = set()
    modes = np.array([int(m) for m in ENTERED_MODES] * 2)
    sim.state.mode[:] = modes
    sim.state.mode_time[:] = np.repeat([0.5, 1.5], len(ENTERED_MODES))  # pinned, then free
    for s in [sim.state, *states]:
        sim.state = s
        free, may_kick = sim._may_kick()
        arrays = pack(s)
        par = L.parameters(CFG)
        out = np.zeros((s.bx.shape[0], 3))
        if runner == "compiled":
            _may_kick_all(arrays["match"], par.fp, out)
        else:
            for w in range(out.shape[0]):
                out[w, 0] = K.ball_free(arrays["match"], par.fp, w)
                out[w, 1] = K.may_kick_team(arrays["match"], 1.0, out[w, 0], w)
                out[w, 2] = K.may_kick_team(arrays["match"], -1.0, out[w, 0], w)
        np.testing.assert_array_equal(out[:, 0], free)
        np.testing.assert_array_equal(np.broadcast_to(out[:, 1], (11, out.shape[0])), may_kick[:11])
        np.testing.assert_array_equal(np.broadcast_to(out[:, 2], (11, out.shape[0])), may_kick[11:])
        seen |= {tuple(row) for row in out}
    assert seen == {(0.0, 0.0, 0.0), (1.0, 1.0, 1.0), (1.0, 1.0, 0.0), (1.0, 0.0, 1.0)}, seen


@pytest.mark.parametrize("runner", ["python", "compiled"])
@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_reset_world(runner, seed):
    """``reset_world`` is ``FullMatchSimulation.reset``: both coin-toss outcomes, on worlds full of old numbers."""
    b = 6
    sim = FullMatchSimulation(OPS, CFG, b)
    sim.reset(np.random.Generator(np.random.PCG64(seed)))
    tosses = np.random.Generator(np.random.PCG64(seed)).random(b)
    arrays = {k: np.random.default_rng(seed).normal(size=v.shape) for k, v in L.empty_worlds(b).items()}
    par = L.parameters(CFG)
    if runner == "compiled":
        _reset_all(arrays["players"], arrays["intents"], arrays["ball"], arrays["match"], par.fp, tosses)
    else:
        for w in range(b):
            K.reset_world(arrays["players"], arrays["intents"], arrays["ball"], arrays["match"], par.fp, w, tosses[w])
    want = pack(sim.state, sim.intents)
    for name in (*ARRAYS, "intents"):
        assert_bits(arrays[name], want[name], name)
    assert list(arrays["match"][:, L.M_FIRST_KICK_OFF]) == [1.0 if t <= 0.5 else -1.0 for t in tosses]


def test_reset_covers_both_tosses():
    """The seeds of :func:`test_reset_world` draw both kick-off teams."""
    firsts = {
        float(np.random.Generator(np.random.PCG64(seed)).random(6)[w] <= 0.5) for seed in range(4) for w in range(6)
    }
    assert firsts == {0.0, 1.0}


def test_constants():
    """The rule constants and the kick-off places are the reference's (``RuleTables``), zeros' signs included."""
    assert (K.GOAL_KICK_X, K.ILLEGAL_DEFENCE_MARGIN, K.TAKER_CONTACT_S) == (
        ref.GOAL_KICK_X,
        ref.ILLEGAL_DEFENCE_MARGIN,
        ref.TAKER_CONTACT_S,
    )
    t = ref.RuleTables(OPS)
    assert_bits(K._KICK_OFF_X, t.kick_off_x[:, 0], "kick-off x")
    assert_bits(K._KICK_OFF_Y, t.kick_off_y[:, 0], "kick-off y")
    assert_bits(K._DEFEND_X, t.defend_x[:, 0], "defending x")
    assert_bits(K._DEFEND_Y, t.defend_y[:, 0], "defending y")


# -- hand-made states, one rule each ------------------------------------------------------------------------------
def make(mode=PM.PLAY_ON, ball=(0.0, 0.0), z=R, mode_time=5.0, time=100.0, last_team=0.0, cfg=CFG):
    """One world in ``mode`` with the ball at ``ball`` (also the set-play spot), players in the kick-off formation."""
    sim = FullMatchSimulation(OPS, cfg, 1)
    sim.reset(OPS.make_rng(0))
    s = sim.state
    s.mode[:] = int(mode)
    s.mode_time[:] = mode_time
    s.play_cycles[:] = round(time / 0.02)
    s.time[:] = s.play_cycles * 0.02
    s.bx[:], s.by[:], s.bz[:] = ball[0], ball[1], z
    s.spot_x[:], s.spot_y[:] = ball
    s.last_team[:] = last_team
    return s


def judge(s: MatchState, toucher: int = -1, cfg: FullMatchConfig = CFG):
    """The referee cycle of the one-world state ``s`` by the kernel (plain and compiled) and the reference,
    checked bit for bit; the reference's ``(state, scored, {event: count})``."""
    t = np.array([toucher], dtype=np.int64)
    want, scored, events = reference_cycle(s, t, cfg)
    for runner in RUNNERS:
        arrays, got_scored, got_events = kernel_cycle(s, t, cfg, runner)
        assert_state(arrays, want, runner, bits=True)
        assert got_scored[0] == scored[0]
        np.testing.assert_array_equal(got_events, events)
        np.testing.assert_array_equal(arrays["match"][:, L.M_EVENTS :], pack(want)["match"][:, L.M_EVENTS :])
    return want, float(scored[0]), {e: float(events[0, k]) for k, e in enumerate(EVENTS) if events[0, k]}


def mode_of(s: MatchState) -> PM:
    return PM(int(s.mode[0]))


@pytest.mark.parametrize("bx, by, bz, scorer", [(15.1, 0.3, 0.2, 1.0), (-15.2, -1.0, R, -1.0)])
def test_goal(bx, by, bz, scorer):
    s, scored, events = judge(make(ball=(bx, by), z=bz, last_team=scorer))
    assert scored == scorer and events == {"goal": 1.0}
    assert mode_of(s) == (PM.GOAL_LEFT if scorer > 0 else PM.GOAL_RIGHT)
    assert (s.bx[0], s.by[0], s.spot_x[0]) == (bx, by, bx)


def test_goal_straight_from_an_indirect_set_play_is_a_goal_kick():
    s0 = make(ball=(15.1, 0.2), last_team=1.0)
    s0.indirect[:], s0.taker[:] = 1.0, 9
    s, scored, events = judge(s0)
    assert scored == 0.0 and events == {"no_goal_indirect": 1.0, "goal_kick": 1.0}
    assert mode_of(s) == PM.GOAL_KICK_RIGHT and (s.bx[0], s.by[0]) == (14.0, 0.0)


@pytest.mark.parametrize("taker, bx, want", [(0, -15.1, PM.CORNER_KICK_RIGHT), (12, 15.1, PM.CORNER_KICK_LEFT)])
def test_own_goal_straight_from_a_direct_set_play_is_a_corner(taker, bx, want):
    s0 = make(ball=(bx, -0.4), last_team=1.0 if taker < 11 else -1.0)
    s0.taker[:] = taker
    s, scored, events = judge(s0)
    assert scored == 0.0 and events == {"no_goal_own": 1.0, "corner_kick": 1.0}
    cx, cy = ref.corner_spot(CFG.pitch, R, 1.0, 1.0)
    assert mode_of(s) == want and (s.bx[0], s.by[0]) == (math.copysign(cx, bx), -cy)


@pytest.mark.parametrize(
    "ball, last_team, want",
    [((3.0, 10.1), 1.0, PM.KICK_IN_RIGHT), ((-5.0, -10.2), -1.0, PM.KICK_IN_LEFT),
     ((14.0, 10.5), 0.0, PM.KICK_IN_RIGHT), ((-4.0, 10.1), 0.0, PM.KICK_IN_LEFT)],
)  # fmt: skip
def test_kick_in(ball, last_team, want):
    s, _, events = judge(make(ball=ball, last_team=last_team))
    assert events == {"kick_in": 1.0} and mode_of(s) == want
    assert abs(s.by[0]) == 10.0 - R and abs(s.bx[0]) <= 15.0 - R


@pytest.mark.parametrize(
    "ball, z, last_team, want",
    [((15.1, 3.0), R, -1.0, PM.CORNER_KICK_LEFT), ((15.1, 0.0), 0.9, 1.0, PM.GOAL_KICK_RIGHT),
     ((-15.1, -2.0), R, 1.0, PM.CORNER_KICK_RIGHT), ((-15.2, 1.5), R, -1.0, PM.GOAL_KICK_LEFT),
     ((15.3, -4.0), R, 0.0, PM.GOAL_KICK_RIGHT), ((-15.3, 4.0), R, 0.0, PM.GOAL_KICK_LEFT)],
)  # fmt: skip
def test_corners_and_goal_kicks(ball, z, last_team, want):
    s, _, events = judge(make(ball=ball, z=z, last_team=last_team))
    corner = want in (PM.CORNER_KICK_LEFT, PM.CORNER_KICK_RIGHT)
    assert events == ({"corner_kick": 1.0} if corner else {"goal_kick": 1.0}) and mode_of(s) == want


@pytest.mark.parametrize(
    "taker, ball, want_mode, spot",
    [(9, (3.0, 2.0), PM.FREE_KICK_RIGHT, (3.0, 2.0)), (14, (13.5, -1.0), PM.FREE_KICK_LEFT, (13.2, -3.0)),
     (3, (-14.0, 0.5), PM.FREE_KICK_RIGHT, (-13.2, 3.0))],
)  # fmt: skip
def test_double_touch_by_the_taker(taker, ball, want_mode, spot):
    s0 = make(ball=ball, mode_time=1.0)
    s0.taker[:] = taker
    s, _, events = judge(s0, toucher=taker)
    assert events == {"free_kick": 1.0} and mode_of(s) == want_mode
    np.testing.assert_allclose((s.bx[0], s.by[0]), spot)
    assert s.last_player[0] == s0.last_player[0]  # the foul is no touch


def test_taker_touch_within_the_contact_is_one_kick():
    s0 = make(ball=(3.0, 2.0), mode_time=0.2)
    s0.taker[:] = 9
    s, _, events = judge(s0, toucher=9)
    assert events == {} and mode_of(s) == PM.PLAY_ON and s.last_player[0] == 9


@pytest.mark.parametrize(
    "mode, ball, toucher, want_mode, want_taker, want_indirect",
    [(PM.KICK_IN_LEFT, (5.0, 9.958), 5, PM.PLAY_ON, 5, 1.0), (PM.KICK_IN_LEFT, (5.0, 9.958), 15, PM.PLAY_ON, -1, 0.0),
     (PM.GOAL_KICK_RIGHT, (14.0, 0.5), 11, PM.GOAL_KICK_RIGHT, 11, 0.0),
     (PM.CORNER_KICK_RIGHT, (-14.958, 5.483), 20, PM.PLAY_ON, 20, 0.0)],
)  # fmt: skip
def test_set_play_taken(mode, ball, toucher, want_mode, want_taker, want_indirect):
    """The set-play team's first touch takes it (a goal kick stays on until the ball leaves the area); an
    opponent's touch plays on."""
    s0 = make(mode=mode, ball=ball, mode_time=2.0)
    s, _, _ = judge(s0, toucher=toucher)
    assert (mode_of(s), int(s.taker[0]), float(s.indirect[0])) == (want_mode, want_taker, want_indirect)


def test_goal_kick_plays_on_once_the_ball_leaves_the_area():
    s0 = make(mode=PM.GOAL_KICK_LEFT, ball=(-12.0, 0.5), mode_time=2.0)
    s0.taker[:] = 0
    s, _, _ = judge(s0)
    assert mode_of(s) == PM.PLAY_ON and s.mode_time[0] == 0.0


def test_drop_ball():
    s, _, events = judge(make(mode=PM.KICK_IN_LEFT, ball=(2.0, 9.958), mode_time=14.99))
    assert events == {"drop_ball": 1.0} and mode_of(s) == PM.PLAY_ON


def area_state(entering: int, inside: tuple[int, ...]) -> MatchState:
    """Left players ``inside`` their own area since last cycle and ``entering`` just now (the ball far away)."""
    s = make(ball=(5.0, 0.0))
    for k, p in enumerate((*inside, entering)):
        s.x[p, 0], s.y[p, 0] = -14.5 + 0.3 * k, -2.0 + 0.8 * k
        s.in_area[p, 0] = 1.0 if p != entering else 0.0
    return s


def test_illegal_defence_moves_the_one_who_entered():
    s, _, events = judge(area_state(entering=4, inside=(0, 2, 3)))
    assert events == {"illegal_defence": 1.0} and s.x[4, 0] == pytest.approx(-12.8)
    assert s.in_area[:11, 0].sum() == 3.0


def test_illegal_defence_goalkeeper_the_one_too_many():
    s0 = area_state(entering=0, inside=(2, 3, 4))
    s, _, events = judge(s0)
    far = int(np.argmax(np.abs(s0.x[2:5, 0] + 15.0))) + 2  # the field player farthest from the goal line
    assert events == {"illegal_defence": 1.0} and s.x[far, 0] == pytest.approx(-12.8) and s.x[0, 0] == s0.x[0, 0]


def test_illegal_defence_argmax_takes_the_first_among_equals():
    s0 = area_state(entering=0, inside=(2, 3, 4))
    s0.x[2:5, 0] = -14.0  # three field players equally far from the goal
    s, _, _ = judge(s0)
    assert s.x[2, 0] == pytest.approx(-12.8) and list(s.x[3:5, 0]) == [-14.0, -14.0]


def test_illegal_defence_on_the_right():
    s0 = make(ball=(-5.0, 0.0))
    for k, p in enumerate((11, 13, 14, 15, 16)):
        s0.x[p, 0], s0.y[p, 0], s0.in_area[p, 0] = 14.6 - 0.2 * k, 2.5 - k, float(k < 3)
    s, _, events = judge(s0)
    assert events == {"illegal_defence": 2.0} and list(s.x[[15, 16], 0]) == pytest.approx([12.8, 12.8])


@pytest.mark.parametrize(
    "p, down_time, fouled", [(6, 15.1, True), (17, 14.9, False), (0, 20.0, False), (11, 30.1, True)]
)
def test_fallen_foul(p, down_time, fouled):
    s0 = make(ball=(2.0, -3.0))
    s0.down[p, 0], s0.down_time[p, 0], s0.vx[p, 0] = 0.8, down_time, 0.3
    s0.down_time[5, 0] = 15.5 if p == 0 else 0.0  # the keeper judged with another player lying long
    s, _, events = judge(s0)
    n = float(fouled) + (1.0 if p == 0 else 0.0)
    assert events.get("fallen_foul", 0.0) == n
    if fouled:
        side = 1.0 if p < 11 else -1.0
        assert (s.x[p, 0], s.y[p, 0]) == pytest.approx((-side * 0.6 * (7 - (p % 11 + 1)), 10.5))
        assert s.down[p, 0] == s.down_time[p, 0] == s.vx[p, 0] == 0.0


def test_fallen_foul_side_follows_the_sign_of_a_zero_ball_y():
    """A ball at y = -0.0 (a goal kick's spot after the ball went out low on the -x line) beams to +y."""
    s0 = make(mode=PM.GOAL_KICK_LEFT, ball=(-14.0, -0.0), mode_time=5.0)
    s0.down_time[6, 0] = 16.0
    s, _, _ = judge(s0)
    assert s.y[6, 0] == 10.5


def test_keeper_limit_below_the_field_players_judged_as_one_world():
    """With ``goalie_fallen_foul_s`` below ``fallen_foul_s`` a keeper is only judged once somebody lies longer
    than ``fallen_foul_s`` (the reference's skip): the kernel does what one world alone does."""
    cfg = dataclasses.replace(CFG, goalie_fallen_foul_s=5.0)
    s0 = make(ball=(2.0, 1.0), cfg=cfg)
    s0.down_time[0, 0] = 10.0
    s, _, events = judge(s0, cfg=cfg)
    assert events == {} and s.down_time[0, 0] == 10.0
    s0.down_time[3, 0] = 16.0
    s, _, events = judge(s0, cfg=cfg)
    assert events == {"fallen_foul": 2.0}


@pytest.mark.parametrize("first", [1.0, -1.0])
def test_half_time(first):
    s0 = make(time=CFG.half_time_s - 0.02)
    s0.first_kick_off[:] = first
    s, _, events = judge(s0)
    assert events == {"half_time": 1.0, "kick_off": 1.0} and s.second_half[0] == 1.0
    assert mode_of(s) == (PM.KICK_OFF_RIGHT if first > 0 else PM.KICK_OFF_LEFT)


def test_game_over():
    s0 = make(time=2 * CFG.half_time_s - 0.02)
    s0.second_half[:] = 1.0
    s, _, events = judge(s0)
    assert events == {"game_over": 1.0} and mode_of(s) == PM.GAME_OVER
    s, _, events = judge(s)  # the clock stops
    assert events == {} and s.play_cycles[0] == round(2 * CFG.half_time_s / 0.02)


@pytest.mark.parametrize("goal, want", [(PM.GOAL_LEFT, PM.KICK_OFF_RIGHT), (PM.GOAL_RIGHT, PM.KICK_OFF_LEFT)])
def test_goal_pause_then_kick_off(goal, want):
    s, _, events = judge(make(mode=goal, ball=(15.2, 0.1), mode_time=2.9))
    assert events == {} and mode_of(s) == goal
    s, _, events = judge(make(mode=goal, ball=(15.2, 0.1), mode_time=2.99))
    assert events == {"kick_off": 1.0} and mode_of(s) == want and (s.bx[0], s.by[0]) == (0.0, 0.0)


def test_before_kick_off():
    s0 = make(mode=PM.BEFORE_KICK_OFF, time=0.0)
    s, _, events = judge(s0)
    assert events == {"kick_off": 1.0} and s.play_cycles[0] == 0
    assert mode_of(s) == (PM.KICK_OFF_LEFT if s0.first_kick_off[0] > 0 else PM.KICK_OFF_RIGHT)


def test_clear_kick_in_and_a_player_on_the_ball():
    s0 = make(mode=PM.KICK_IN_LEFT, ball=(4.0, 9.958), mode_time=2.0)
    s0.x[12, 0], s0.y[12, 0] = 4.5, 9.0  # a right player 1.1 m away
    s0.x[13, 0], s0.y[13, 0] = 4.0, 9.958  # on the ball
    s0.x[5, 0], s0.y[5, 0] = 4.2, 9.5  # the kicking team may stay
    s, _, _ = judge(s0)
    assert math.hypot(s.x[12, 0] - 4.0, s.y[12, 0] - 9.958) == pytest.approx(2.5)
    assert (s.x[13, 0], s.y[13, 0]) == pytest.approx((6.5, 9.958))  # back toward its own goal (+x)
    assert (s.x[5, 0], s.y[5, 0]) == (4.2, 9.5)


def test_clear_goal_kick_area():
    s0 = make(mode=PM.GOAL_KICK_LEFT, ball=(-14.0, 0.0), mode_time=2.0)
    s0.x[19, 0], s0.y[19, 0] = -13.5, 2.9  # a right forward in the left team's area
    s0.x[20, 0], s0.y[20, 0] = -14.6, -2.0
    s, _, _ = judge(s0)
    assert list(s.x[[19, 20], 0]) == pytest.approx([-12.7, -12.7])
    s0 = make(mode=PM.GOAL_KICK_RIGHT, ball=(14.0, 0.0), mode_time=2.0)
    s0.x[8, 0], s0.y[8, 0] = 14.5, -2.5
    s, _, _ = judge(s0)
    assert s.x[8, 0] == pytest.approx(12.7)


def test_clear_kick_off_halves_and_centre_circle():
    s0 = make(mode=PM.KICK_OFF_LEFT, ball=(0.0, 0.0), mode_time=0.5)
    s0.x[3, 0], s0.y[3, 0] = 2.0, 5.0  # a left player in the right half
    s0.x[15, 0], s0.y[15, 0] = -3.0, 8.0  # a right player in the left half
    s0.x[20, 0], s0.y[20, 0] = -1.0, 0.5  # a right player near the ball: 2.5 m away, then in its half, in the circle
    s, _, _ = judge(s0)
    assert (s.x[3, 0], s.x[15, 0]) == (0.0, 0.0) and (s.x[20, 0], s.y[20, 0]) == (2.5, 0.0)


def test_pinned_ball_held_at_its_spot():
    s0 = make(mode=PM.CORNER_KICK_LEFT, ball=(14.958, 5.483), mode_time=0.5)
    s0.bx[:], s0.by[:], s0.bvx[:], s0.bvz[:] = 14.5, 5.2, -1.0, 0.4
    s, _, _ = judge(s0)
    assert (s.bx[0], s.by[0], s.bz[0], s.bvx[0], s.bvz[0]) == (14.958, 5.483, R, 0.0, 0.0)
    s0.mode_time[:] = 1.5  # no longer pinned
    s, _, _ = judge(s0)
    assert (s.bx[0], s.by[0]) == (14.5, 5.2)


def test_possession_counts_play_on_only():
    s0 = make(last_team=-1.0)
    s, _, _ = judge(s0)
    assert s.possession_right[0] == pytest.approx(0.02)
    s, _, _ = judge(make(mode=PM.KICK_IN_LEFT, ball=(2.0, 9.958), last_team=-1.0))
    assert s.possession_right[0] == 0.0


# -- where the reference's result for a world depends on the other worlds ----------------------------------------
def two_worlds(cfg: FullMatchConfig = CFG) -> MatchState:
    """Two worlds in play on, the ball at rest in the middle of each, the kick-off formation."""
    sim = FullMatchSimulation(OPS, cfg, 2)
    sim.reset(OPS.make_rng(0))
    s = sim.state
    s.mode[:], s.mode_time[:] = int(PM.PLAY_ON), 5.0
    s.play_cycles[:] = 5000
    s.time[:] = s.play_cycles * 0.02
    return s


def zero_sign_case() -> tuple[MatchState, FullMatchConfig]:
    """A goal kick whose ball lies at y = -0.0 and a player lying long; the other world kicks off this cycle."""
    s = two_worlds()
    s.mode[:] = [int(PM.GOAL_KICK_LEFT), int(PM.BEFORE_KICK_OFF)]
    s.bx[0], s.by[0], s.spot_x[0], s.spot_y[0] = -14.0, -0.0, -14.0, -0.0
    s.down_time[6, 0] = 16.0
    return s, CFG


def keeper_limit_case() -> tuple[MatchState, FullMatchConfig]:
    """Keepers beamed after 5 s, field players after 15 s: a keeper down 10 s, somebody elsewhere down 16 s."""
    cfg = dataclasses.replace(CFG, goalie_fallen_foul_s=5.0)
    s = two_worlds(cfg)
    s.down_time[0, 0], s.down_time[3, 1] = 10.0, 16.0
    return s, cfg


def area_line_case() -> tuple[MatchState, FullMatchConfig]:
    """Four left players exactly on their area's front line (inside it), one just arrived; nobody beyond the
    line in that world, somebody in the other."""
    s = two_worlds()
    s.x[0, 0], s.x[11, 0] = -13.0, 13.0  # the keepers out of their areas
    for k, p in enumerate((1, 2, 3, 4)):
        s.x[p, 0], s.y[p, 0], s.in_area[p, 0] = -13.2, -1.5 + k, float(p != 4)
    return s, CFG


@pytest.mark.parametrize("case", [zero_sign_case, keeper_limit_case, area_line_case])
def test_reference_depends_on_other_worlds(case):
    """Three places where a world's referee outcome in the NumPy batch depends on the other worlds (through
    blocks the batch runs because some world needs them); the kernel does what the world alone does."""
    s, cfg = case()
    touchers = np.array([-1, -1])
    batch, _, _ = reference_cycle(s, touchers, cfg)
    alone, _, _ = reference_cycle(single(s, 0), touchers[:1], cfg)
    arrays, _, _ = kernel_cycle(s, touchers, cfg, "python")
    assert_state(arrays, alone, "the world alone", bits=True, worlds=slice(0, 1))
    want, got = pack(batch)["players"][0], pack(alone)["players"][0]
    assert not np.array_equal(want, got)
    if case is zero_sign_case:  # beamed to the other touch line
        assert (batch.y[6, 0], alone.y[6, 0]) == (-10.5, 10.5)
    elif case is keeper_limit_case:  # the keeper beamed in the batch only
        assert (batch.down_time[0, 0], alone.down_time[0, 0]) == (0.0, 10.0)
    else:  # the player who arrived moved out in the batch only
        assert (batch.x[4, 0], alone.x[4, 0]) == (pytest.approx(-12.8), -13.2)
