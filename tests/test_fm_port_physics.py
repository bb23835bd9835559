"""The full match's physics kernels against the NumPy physics they port.

The humanoid rules (:mod:`soccerzoo.envs.engine.humanoid`) and the scalar ball model
(:mod:`soccerzoo.envs.engine.ball`) against the ``ops`` functions and :class:`BallModel`
methods on random inputs; then one cycle of :mod:`soccerzoo.envs.full_match.kernels.physics`
(``move_players``, ``count_kick``, ``move_ball``) against ``move_players``,
``FullMatchSimulation._count_kick`` and ``move_ball`` on states met in matches (captured where
``FullMatchSimulation._cycle`` calls the physics, with its ``free``, ``may_kick`` and draws)
and on hand-made edge cases, as plain Python and compiled. The NumPy side runs one world at a
time (its skipped blocks then decide per world, as the kernels do).
"""

from __future__ import annotations

import math
from dataclasses import fields
from types import SimpleNamespace

import numba
import numpy as np
import pytest

from soccerzoo.envs.engine import humanoid
from soccerzoo.envs.engine import skills as ops_skills
from soccerzoo.envs.engine.backend import numpy_ops, scalar_ops
from soccerzoo.envs.engine.ball import BallModel, ball_step, ground_impact, grounded, land, launch_speed, roll_factor
from soccerzoo.envs.full_match import simulation as simulation_module
from soccerzoo.envs.full_match.actions import CONTINUOUS_SIZE, NUM_SKILLS
from soccerzoo.envs.full_match.full_match import make_config
from soccerzoo.envs.full_match.kernels import layout as L
from soccerzoo.envs.full_match.kernels import physics as K
from soccerzoo.envs.full_match.kernels.port_check import pack
from soccerzoo.envs.full_match.physics import (
    BALL_SUBSTEPS,
    DT,
    KICK_DONE,
    LOW_BALL_CLEARANCE,
    PITCH_MARGIN,
    CycleDraws,
    move_ball,
    move_players,
)
from soccerzoo.envs.full_match.simulation import FullMatchSimulation
from soccerzoo.envs.full_match.state import NUM_PLAYERS, Intents, MatchState

OPS = numpy_ops(np.float64)
SC = scalar_ops()
TOL = {"rtol": 1e-7, "atol": 1e-7}


def test_constants_as_the_reference():
    assert (K.DT, K.LOW_BALL_CLEARANCE, K.PITCH_MARGIN, K.KICK_DONE, K.BALL_SUBSTEPS) == (
        DT, LOW_BALL_CLEARANCE, PITCH_MARGIN, KICK_DONE, BALL_SUBSTEPS)  # fmt: skip


# -- the humanoid rules ---------------------------------------------------------------------------------
def _spec(rng):
    walk = rng.uniform(0.2, 1.5)
    values = dict(walk_speed=walk, run_speed=walk + rng.choice([0.0, rng.uniform(0.0, 1.0)]),
                  side_speed=rng.uniform(0.1, 1.0), back_speed=rng.uniform(0.1, 1.0),
                  acceleration=rng.uniform(0.3, 5.0), turn_rate=rng.uniform(0.3, 6.0),
                  run_fall_rate=rng.uniform(0.0, 3.0))  # fmt: skip
    return SimpleNamespace(**{k: float(v) for k, v in values.items()})


def _humanoid_cases(n=1500, seed=0):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        sp = _spec(rng)
        x, y, tx, ty = rng.uniform(-15, 15, 4)
        if rng.random() < 0.3:  # close to the target: side-steps and turns to th
            tx, ty = x + rng.uniform(-0.6, 0.6), y + rng.uniform(-0.6, 0.6)
        if rng.random() < 0.05:
            tx, ty = x, y
        h, th = rng.uniform(-math.pi, math.pi, 2)
        vx, vy = rng.uniform(-1.5, 1.5, 2)
        fwd, side, turn = rng.uniform(-2, 2, 3) * rng.choice([0.0, 0.3, 1.0])
        speed = rng.uniform(0.0, 2.0)
        yield sp, (float(v) for v in (x, y, h, vx, vy, tx, ty, th, fwd, side, turn, speed))


def _humanoid_reference(sp, vals):
    """The ops functions' results on one input (walk command, walk step, run fall, wrapped angle), flat."""
    x, y, h, vx, vy, tx, ty, th, fwd, side, turn, speed = vals
    return (
        *ops_skills.walk_to_command(SC, x, y, h, tx, ty, th, sp, speed),
        *ops_skills.advance_player(SC, x, y, h, vx, vy, fwd, side, turn, sp, DT),
        ops_skills.run_fall_probability(math.sqrt(vx * vx + vy * vy), sp, DT, SC),
        ops_skills.wrap_angle(SC, h * 7.0),
    )


def _humanoid_python(a):
    """The humanoid functions on the inputs ``a`` (the case's values, then the spec's), flat."""
    x, y, h, vx, vy, tx, ty, th, fwd, side, turn, speed = (
        a[0],
        a[1],
        a[2],
        a[3],
        a[4],
        a[5],
        a[6],
        a[7],
        a[8],
        a[9],
        a[10],
        a[11],
    )
    walk, run, side_s, back, acc, tr, fall = a[12], a[13], a[14], a[15], a[16], a[17], a[18]
    f, sd, t = humanoid.walk_to_command(x, y, h, tx, ty, th, speed, acc, tr, 0.5)
    x1, y1, h1, vx1, vy1 = humanoid.advance_player(x, y, h, vx, vy, fwd, side, turn, run, back, side_s, acc, tr, DT)
    rf = humanoid.run_fall_probability(math.sqrt(vx * vx + vy * vy), walk, run, fall, DT)
    return f, sd, t, x1, y1, h1, vx1, vy1, rf, humanoid.wrap_angle(h * 7.0)


_humanoid_compiled = numba.njit(_humanoid_python)


def test_humanoid_rules_equal_the_ops_versions():
    for sp, vals in _humanoid_cases():
        vals = list(vals)
        ref = _humanoid_reference(sp, vals)
        args = (*vals, sp.walk_speed, sp.run_speed, sp.side_speed, sp.back_speed, sp.acceleration, sp.turn_rate,
                sp.run_fall_rate)  # fmt: skip
        assert _humanoid_python(args) == ref  # exactly: the same arithmetic
        got = _humanoid_compiled(np.array(args))
        np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-12)


def _launch_cases(n=800, seed=1):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        ball = BallModel(roll_linear=rng.uniform(0.2, 5.0), roll_quadratic=rng.choice([0.0, rng.uniform(0, 0.1)]))
        kick = SimpleNamespace(overshoot=rng.choice([0.0, 4.0]), max_distance=rng.uniform(5, 20),
                               direction_sigma=rng.uniform(0, 0.3), distance_sigma=rng.uniform(0, 0.5),
                               elevation=rng.uniform(0, 1.0), elevation_sigma=rng.uniform(0, 0.4))  # fmt: skip
        normals = tuple(float(v) for v in rng.standard_normal(3) * rng.choice([0.0, 1.0, 4.0]))
        direction, distance = float(rng.uniform(-4, 4)), float(rng.uniform(-2, 25))
        yield ball, kick, normals, direction, distance


@numba.njit
def _launch_compiled(a):
    return humanoid.launch_velocity(a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8], a[9], a[10], a[11], a[12])


def test_launch_velocity_equals_the_ops_version():
    for ball, kick, normals, direction, distance in _launch_cases():
        ref = ops_skills.launch_velocity(SC, direction, distance, normals, kick, ball)
        args = (
            direction,
            distance,
            *normals,
            kick.overshoot,
            kick.max_distance,
            kick.direction_sigma,
            kick.distance_sigma,
            kick.elevation,
            kick.elevation_sigma,
            ball.roll_linear,
            ball.roll_quadratic,
        )
        assert humanoid.launch_velocity(*args) == ref
        np.testing.assert_allclose(_launch_compiled(np.array(args, dtype=np.float64)), ref, rtol=1e-12, atol=1e-12)


# -- the scalar ball model --------------------------------------------------------------------------------
def _ball_args(b: BallModel) -> tuple:
    return (b.radius, b.roll_linear, b.roll_quadratic, b.air_drag, b.restitution, b.rest_speed, b.gravity,
            b.ground_friction, b.bounce_speed)  # fmt: skip


def _random_ball(rng) -> BallModel:
    if rng.random() < 0.3:
        return BallModel()
    return BallModel(radius=rng.uniform(0.02, 0.12), roll_linear=rng.uniform(0.2, 5.0),
                     roll_quadratic=rng.choice([0.0, rng.uniform(0.0, 0.1)]), air_drag=rng.uniform(0.0, 2.0),
                     restitution=rng.uniform(0.0, 1.0), rest_speed=rng.uniform(0.0, 0.2), gravity=rng.uniform(5, 15),
                     ground_friction=rng.uniform(0.0, 1.5), bounce_speed=rng.uniform(0.0, 1.5))  # fmt: skip


def _ball_states(n=3000, seed=2):
    """Random balls in every branch: flying, landing within the step, rolling, stopping, settling."""
    rng = np.random.default_rng(seed)
    for k in range(n):
        b = _random_ball(rng)
        r = b.radius
        v = rng.uniform(-15, 15, 2) * rng.choice([1.0, 0.01, 0.001])
        w = rng.uniform(-300, 300, 2) * rng.choice([0.0, 1.0])
        branch = k % 4
        if branch == 0:  # in flight
            z, vz = r + rng.uniform(0.0, 3.0), rng.uniform(-8, 8)
        elif branch == 1:  # about to land
            z, vz = r + rng.uniform(0.0, 0.05), rng.uniform(-8, 0.2)
        elif branch == 2:  # on the ground, maybe hopping slightly
            z, vz = r + rng.uniform(-1e-3, 2e-3), rng.uniform(-0.6, 0.6) * rng.choice([1.0, 0.05])
        else:  # on the ground, slow (stops, settles)
            z, vz = r, rng.uniform(-0.06, 0.06)
            v = v * 1e-3
        dt = float(rng.choice([0.01, 0.02, 0.005]))
        yield b, float(z), float(v[0]), float(v[1]), float(vz), float(w[0]), float(w[1]), dt


@numba.njit
def _ball_compiled(a, dt, p):
    """ball_step, land and ground_impact compiled, on the inputs ``a`` (z, vx, vy, vz, wx, wy)."""
    z, vx, vy, vz, wx, wy = a[0], a[1], a[2], a[3], a[4], a[5]
    s = ball_step(z, vx, vy, vz, wx, wy, dt, p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8])
    lnd = land(z, vz, vx, vy, wx, wy, dt, p[0], p[6], p[4], p[8], p[7])
    imp = ground_impact(vx, vy, -abs(vz), wx, wy, p[0], p[4], p[8], p[7])
    return s, lnd, imp


def test_ball_functions_equal_the_ball_model():
    seen = {"flies": 0, "lands": 0, "rolls": 0, "stops": 0, "bounces": 0}
    for b, z, vx, vy, vz, wx, wy, dt in _ball_states():
        p = _ball_args(b)
        ref = b.step(z, vx, vy, vz, wx, wy, 0.0, dt)
        got = ball_step(z, vx, vy, vz, wx, wy, dt, *p)
        assert got == (ref[0], ref[1], ref[2], ref[3], ref[4], ref[6])
        ref_land = b.land(z, vz, vx, vy, wx, wy, dt)
        assert land(z, vz, vx, vy, wx, wy, dt, b.radius, b.gravity, b.restitution, b.bounce_speed,
                    b.ground_friction) == ref_land  # fmt: skip
        ref_imp = b.ground_impact(vx, vy, -abs(vz), wx, wy)
        assert ground_impact(vx, vy, -abs(vz), wx, wy, b.radius, b.restitution, b.bounce_speed,
                             b.ground_friction) == ref_imp  # fmt: skip
        assert grounded(z, vz, b.radius) == b.grounded(z, vz)
        speed = math.hypot(vx, vy)
        assert roll_factor(speed, dt, b.roll_linear, b.roll_quadratic) == b.roll_factor(speed, dt)
        assert launch_speed(speed - 1.0, b.roll_linear, b.roll_quadratic) == b.launch_speed(speed - 1.0)
        c = _ball_compiled(np.array([z, vx, vy, vz, wx, wy]), dt, np.array(p))
        np.testing.assert_allclose(c[0], got, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(c[1], ref_land, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(c[2], ref_imp, rtol=1e-12, atol=1e-12)
        on_ground = b.grounded(z, vz)
        lands = not on_ground and ref[6] < z + (vz - b.gravity * dt) * dt - 1e-12
        seen["flies"] += not on_ground and not lands
        seen["lands"] += lands or (on_ground and ref[6] != z + ref[2] * dt)
        seen["rolls"] += on_ground and ref[0] != 0.0
        seen["stops"] += on_ground and ref[0] == 0.0 and ref[1] == 0.0
        seen["bounces"] += ref_land[1] > 0.0
    assert min(seen.values()) > 20, seen


# -- one physics cycle ------------------------------------------------------------------------------------
def _world(s: MatchState, w: int) -> MatchState:
    """World ``w`` of ``s`` as a one-world state (copies)."""
    values = {}
    for f in fields(MatchState):
        if f.name == "events":
            values["events"] = {e: v[w : w + 1].copy() for e, v in s.events.items()}
        else:
            values[f.name] = getattr(s, f.name)[..., w : w + 1].copy()
    return MatchState(**values)


def _copy_state(s: MatchState) -> MatchState:
    values = {f.name: np.array(getattr(s, f.name)) for f in fields(MatchState) if f.name != "events"}
    return MatchState(**values, events={e: v.copy() for e, v in s.events.items()})


def _intents(it: Intents, w: slice | None = None) -> Intents:
    sl = slice(None) if w is None else w
    return Intents(**{f.name: np.array(getattr(it, f.name)[:, sl]) for f in fields(Intents)})


@numba.njit
def _cycle_compiled(players, intents, ball, match, fp, pp, kt, draws, scratch, free, mkl, mkr, out):
    for w in range(players.shape[0]):
        k, vx, vy, vz, fired, kind = K.move_players(players, intents, ball, fp, pp, kt, draws, scratch, w, free[w],
                                                    mkl[w], mkr[w])  # fmt: skip
        K.count_kick(ball, match, fp, w, k, vx, vy, fired, kind)
        t = K.move_ball(players, intents, ball, fp, w, k, vx, vy, vz, fired, free[w])
        out[w, 0], out[w, 1], out[w, 2], out[w, 3], out[w, 4], out[w, 5], out[w, 6] = k, vx, vy, vz, fired, kind, t


def _cycle_python(players, intents, ball, match, fp, pp, kt, draws, scratch, free, mkl, mkr, out):
    for w in range(players.shape[0]):
        k, vx, vy, vz, fired, kind = K.move_players(players, intents, ball, fp, pp, kt, draws, scratch, w, free[w],
                                                    mkl[w], mkr[w])  # fmt: skip
        K.count_kick(ball, match, fp, w, k, vx, vy, fired, kind)
        t = K.move_ball(players, intents, ball, fp, w, k, vx, vy, vz, fired, free[w])
        out[w] = k, vx, vy, vz, fired, kind, t


class Case:
    """The physics' inputs in one cycle of ``B`` worlds: state, intents, draws, free, may_kick."""

    def __init__(self, s, it, draws, free, may_kick):
        self.s, self.it, self.draws = _copy_state(s), _intents(it), draws
        self.free, self.may_kick = np.array(free, dtype=np.float64), np.array(may_kick, dtype=np.float64)
        # a kick's kind is read only while it is set up: the kernel clears it for every player not
        # setting one up, the NumPy code only in cycles where someone in the batch is (a fallen
        # player's kind stays behind until then); start both without a stale one
        self.s.kick_kind = self.s.kick_kind * (self.s.kick_left > 0.0)


def _reference(sim1: FullMatchSimulation, case: Case, w: int):
    """One world's physics cycle by the NumPy code, as FullMatchSimulation._cycle calls it."""
    s1, it1 = _world(case.s, w), _intents(case.it, slice(w, w + 1))
    sim1.state, sim1.intents = s1, it1
    d = case.draws
    draws = CycleDraws(d.uniform[:, w : w + 1].copy(), tuple(n[w : w + 1].copy() for n in d.normals))
    free, may_kick = case.free[w : w + 1], case.may_kick[:, w : w + 1]
    kicker, vel, fired, kind = move_players(OPS, s1, it1, sim1.pp, sim1.kicks, draws, free, may_kick, sim1.idx,
                                            sim1.cfg)  # fmt: skip
    if OPS.any_positive(fired):
        sim1._count_kick(kicker, vel, fired, kind)
    toucher = move_ball(OPS, s1, it1, kicker, vel, fired, free, sim1.idx, sim1.cfg)
    v = (0.0, 0.0, 0.0) if vel[0] is None else (float(vel[0][0]), float(vel[1][0]), float(vel[2][0]))
    out = (int(kicker[0]), *v, float(fired[0]), float(kind[0]), int(toucher[0]))
    return pack(s1, it1), out


def check_case(sim1: FullMatchSimulation, case: Case, compiled: bool = True) -> dict[str, int]:
    """Runs ``case`` through the kernels (plain Python and compiled) and the NumPy code world by
    world, asserts that everything agrees, and counts what happened (for coverage checks)."""
    par = L.parameters(sim1.cfg)
    b = case.s.bx.shape[0]
    assert np.all(case.may_kick[:11] == case.may_kick[0]) and np.all(case.may_kick[11:] == case.may_kick[11])
    draws = np.concatenate([case.draws.uniform.T, np.stack(case.draws.normals, axis=1)], axis=1)
    start = pack(case.s, case.it)
    runs = [(_cycle_python, "python")] + ([(_cycle_compiled, "compiled")] if compiled else [])
    results = []
    for fn, name in runs:
        a = {k: v.copy() for k, v in start.items()}
        out = np.zeros((b, 7))
        fn(a["players"], a["intents"], a["ball"], a["match"], par.fp, par.pp, par.kt, draws.copy(),
           np.full((b, NUM_PLAYERS, K.SCRATCH_FIELDS), np.nan), case.free, case.may_kick[0].copy(),
           case.may_kick[11].copy(), out)  # fmt: skip
        results.append((name, a, out))
    seen = dict.fromkeys(("fired", "dribbled", "body_hit", "moved_by_contact", "fell", "retried", "frame", "air"), 0)
    for w in range(b):
        ref, ref_out = _reference(sim1, case, w)
        for name, a, out in results:
            where = f"{name}, world {w}"
            for key in ("players", "intents", "ball", "match"):
                np.testing.assert_allclose(a[key][w], ref[key][0], **TOL, err_msg=f"{key} ({where})")
            assert (int(out[w, 0]), int(out[w, 6])) == (ref_out[0], ref_out[6]), where  # kicker, toucher
            assert (out[w, 4], out[w, 5]) == (ref_out[4], ref_out[5]), where  # fired, kind
            np.testing.assert_allclose(out[w, 1:4], ref_out[1:4], **TOL, err_msg=f"kick velocity ({where})")
        p0, b0, p1, b1 = start["players"][w], start["ball"][w], ref["players"][0], ref["ball"][0]
        seen["fired"] += ref_out[4] > 0
        seen["dribbled"] += ref_out[0] < 0 <= ref_out[6] and int(case.it.dribble[ref_out[6], w]) == 1
        seen["body_hit"] += ref_out[0] < 0 <= ref_out[6] and int(case.it.dribble[ref_out[6], w]) == 0
        seen["fell"] += int(np.sum((p0[:, L.P_DOWN] <= 0) & (p1[:, L.P_DOWN] > 0)))
        seen["retried"] += int(np.sum((p0[:, L.P_DOWN] > 0) & (p0[:, L.P_DOWN] <= DT) & (p1[:, L.P_DOWN] > DT)))
        seen["air"] += b0[L.B_Z] > sim1.cfg.ball.radius + 0.01
        seen["frame"] += abs(b1[L.B_X]) > sim1.cfg.pitch.half_length - 0.5
        # contacts: some player ends away from where it would walk alone
        gap = (p1[:, None, L.P_X] - p1[None, :, L.P_X]) ** 2 + (p1[:, None, L.P_Y] - p1[None, :, L.P_Y]) ** 2
        seen["moved_by_contact"] += int(np.sum(np.triu(gap < (2 * sim1.cfg.lying_radius) ** 2, 1)))
    return seen


def _capture(cfg, num_worlds, cycles, seed, every=0.03):
    """Cases met in matches of ``cfg`` with random actions: captured where ``_cycle`` calls the
    physics (sometimes at random, more often where a kick is about to fire, a player to get up
    or the ball flies)."""
    sim = FullMatchSimulation(OPS, cfg, num_worlds)
    rng = OPS.make_rng(seed)
    pick = np.random.default_rng(seed + 1)
    sim.reset(rng)
    cases = []
    real = simulation_module.move_players

    def capturing(ops, s, it, pp, kt, draws, free, may_kick, k, c):
        firing = np.any((s.kick_left > 0) & (s.kick_left <= DT + KICK_DONE))
        rising = np.any((s.down > 0) & (s.down <= DT))
        flying = np.any(s.bz > cfg.ball.radius + 0.01)
        if pick.random() < (0.5 if firing or rising else 0.06 if flying else every):
            cases.append(Case(s, it, draws, free, may_kick))
        return real(ops, s, it, pp, kt, draws, free, may_kick, k, c)

    n = len(sim.rows)
    mp = pytest.MonkeyPatch()
    mp.setattr(simulation_module, "move_players", capturing)
    try:
        for _ in range(cycles):
            if cfg.action_type == "discrete":
                actions = pick.integers(0, NUM_SKILLS, (n, num_worlds))
            else:
                actions = pick.uniform(-1.0, 1.0, (n, CONTINUOUS_SIZE, num_worlds))
            sim.step(rng, actions)
    finally:
        mp.undo()
    return sim, cases


def _low_draws(case: Case, factor: float) -> Case:
    """The same case with small uniforms: falls and failed get-ups."""
    d = case.draws
    low = Case(case.s, case.it, CycleDraws(d.uniform * factor, d.normals), case.free, case.may_kick)
    return low


MATCHES = {
    "discrete": (make_config(controlled="left", action_type="discrete", team="medium", opponent="strong"), 11),
    "continuous": (make_config(controlled=("left_9", "left_10", "right_0", "right_4", "right_9"),
                               action_type="continuous", team="weak", opponent="strong"), 12),
}  # fmt: skip


@pytest.mark.parametrize("match", sorted(MATCHES))
def test_cycle_equals_the_reference_in_matches(match):
    cfg, seed = MATCHES[match]
    sim, cases = _capture(cfg, num_worlds=12, cycles=400, seed=seed)
    sim1 = FullMatchSimulation(OPS, cfg, 1)
    seen: dict[str, int] = {}
    for i, case in enumerate(cases):
        variants = [case, _low_draws(case, 0.02)] if i % 2 == 0 else [case]
        for c in variants:
            for key, v in check_case(sim1, c, compiled=i % 3 == 0).items():
                seen[key] = seen.get(key, 0) + v
    assert len(cases) > 20
    for key in ("fired", "dribbled", "fell", "moved_by_contact", "air"):
        assert seen[key] > 0, seen


# -- hand-made edge cases ---------------------------------------------------------------------------------
EDGE_CFG = make_config(controlled="left", action_type="discrete", team="medium", opponent="strong")


def _parked(num_worlds: int) -> tuple[FullMatchSimulation, MatchState, Intents]:
    """Worlds with every player at rest on the y = +-9 lines, the ball at rest at the centre."""
    sim = FullMatchSimulation(OPS, EDGE_CFG, num_worlds)
    sim.reset(OPS.make_rng(0))
    s = sim.state
    r = EDGE_CFG.ball.radius
    for p in range(NUM_PLAYERS):
        s.x[p], s.y[p] = -12.0 + 2.4 * (p % 11), 9.0 if p < 11 else -9.0
    for name in ("h", "vx", "vy", "down", "down_time", "kick_left", "kick_kind", "kick_dir", "kick_dist"):
        getattr(s, name)[:] = 0.0
    for name in ("bx", "by", "bvx", "bvy", "bvz", "bwx", "bwy"):
        getattr(s, name)[:] = 0.0
    s.bz[:] = r
    s.mode[:] = L.PLAY_ON
    return sim, s, Intents.idle(OPS, s)


def _set_ball(s, w, x, y, z, vx=0.0, vy=0.0, vz=0.0, wx=0.0, wy=0.0):
    s.bx[w], s.by[w], s.bz[w], s.bvx[w], s.bvy[w], s.bvz[w], s.bwx[w], s.bwy[w] = x, y, z, vx, vy, vz, wx, wy


def _place(s, it, w, p, x, y, h=0.0, vx=0.0, vy=0.0):
    s.x[p, w], s.y[p, w], s.h[p, w], s.vx[p, w], s.vy[p, w] = x, y, h, vx, vy
    it.tx[p, w], it.ty[p, w], it.th[p, w] = x, y, h


def _edge_cases() -> tuple[Case, list[str]]:
    names = []
    b = 24
    sim, s, it = _parked(b)
    r = EDGE_CFG.ball.radius
    hl, hg, gh = EDGE_CFG.pitch.half_length, EDGE_CFG.pitch.half_goal, EDGE_CFG.pitch.goal_height
    uniform = np.full((NUM_PLAYERS, b), 0.5)
    normals = [np.zeros(b), np.zeros(b), np.zeros(b)]
    free = np.ones(b)
    may_kick = np.ones((NUM_PLAYERS, b))

    def world(name):
        names.append(name)
        return len(names) - 1

    w = world("a short pass fires, with errors; the kick motion makes the kicker fall")
    _place(s, it, w, 9, -1.0, 0.0, 0.1)
    s.kick_left[9, w], s.kick_kind[9, w], s.kick_dir[9, w], s.kick_dist[9, w] = 0.01, 1.0, 0.3, 8.0
    _set_ball(s, w, -0.75, 0.02, r)
    normals[0][w], normals[1][w], normals[2][w] = 0.7, -1.2, 0.4
    uniform[9, w] = 1e-4
    w = world("a lofted long pass fires; a shot starts beside it")
    _place(s, it, w, 20, 3.0, 1.0, math.pi)
    s.kick_left[20, w], s.kick_kind[20, w], s.kick_dir[20, w], s.kick_dist[20, w] = 0.02, 2.0, 2.5, 12.0
    _set_ball(s, w, 2.8, 1.05, r)
    _place(s, it, w, 9, 2.5, 1.1, 0.0)
    it.kick[9, w], it.kick_dir[9, w], it.kick_dist[9, w] = 3.0, 0.0, 20.0
    normals[0][w], normals[1][w], normals[2][w] = -0.3, 0.5, 1.5
    w = world("two kicks fire at the same distance: the first player's meets the ball")
    for p, x in ((10, -0.3), (13, 0.3)):
        _place(s, it, w, p, x, 0.0, 0.0 if x < 0 else math.pi)
        s.kick_left[p, w], s.kick_kind[p, w], s.kick_dir[p, w], s.kick_dist[p, w] = 0.015, 3.0, 0.2 * p, 9.0
    _place(s, it, w, 4, 0.0, 0.45, -math.pi / 2)
    s.kick_left[4, w], s.kick_kind[4, w], s.kick_dir[4, w], s.kick_dist[4, w] = 0.005, 1.0, 1.0, 5.0
    w = world("a kick fires at a pinned ball: it misses; a kick start is not allowed")
    _place(s, it, w, 9, -1.0, 0.0)
    s.kick_left[9, w], s.kick_kind[9, w] = 0.01, 1.0
    _place(s, it, w, 8, -0.6, 0.3, -0.6)
    it.kick[8, w] = 1.0
    _set_ball(s, w, -0.75, 0.0, r)
    free[w], may_kick[:, w] = 0.0, 0.0
    w = world("a kick fires at a ball in the air: it misses")
    _place(s, it, w, 9, -1.0, 0.0)
    s.kick_left[9, w], s.kick_kind[9, w] = 0.01, 1.0
    _set_ball(s, w, -0.75, 0.0, 0.4, 0.0, 0.0, 1.0)
    w = world("a kick starts with the ball at the edge of reach; none with the ball behind the player")
    _place(s, it, w, 3, 5.0, 5.0, 0.0)
    it.kick[3, w], it.kick_dir[3, w], it.kick_dist[3, w] = 1.0, -0.5, 6.0
    _place(s, it, w, 14, 5.0, 5.6, math.pi)
    it.kick[14, w] = 2.0
    _set_ball(s, w, 5.0 + EDGE_CFG.body_radius + 0.2, 5.0, r)
    w = world("a lofted ball lands and bounces, skidding with spin")
    _set_ball(s, w, 2.0, 3.0, r + 0.04, 6.0, -1.0, -3.5, 40.0, -20.0)
    w = world("a ball high in the air; a lying player below it")
    _set_ball(s, w, -4.0, -3.0, 1.2, -3.0, 2.0, 1.5, 5.0, 5.0)
    _place(s, it, w, 5, -4.05, -2.98)
    s.down[5, w] = 1.0
    w = world("a ball hops low and settles")
    _set_ball(s, w, 1.0, 1.0, r + 0.001, 0.02, 0.01, 0.3)
    w = world("a slow ball stops")
    _set_ball(s, w, 1.0, 1.0, r, 0.02, -0.01)
    w = world("a fast ball hits the near post")
    _set_ball(s, w, hl - 0.35, hg + 0.03, r, 20.0, 0.0)
    w = world("a ball hits the crossbar")
    _set_ball(s, w, hl - 0.3, 0.3, gh + 0.03, 18.0, 0.0, 0.0)
    w = world("a ball hits the far goal's post from inside the goal, and the bar")
    _set_ball(s, w, -hl - 0.1, -hg + 0.05, gh - 0.02, -2.0, -5.0, 3.0)
    w = world("a fast ball hits a standing player")
    _place(s, it, w, 6, 5.0, 0.0, 0.0, 0.5, 0.2)
    _set_ball(s, w, 4.55, 0.05, r, 25.0, 0.0)
    w = world("a fast low ball hits a lying player; another player stands beyond")
    _place(s, it, w, 3, -5.0, 2.0)
    s.down[3, w] = 1.0
    _place(s, it, w, 14, -4.6, 2.0)
    _set_ball(s, w, -5.5, 2.02, r, 22.0, 0.0)
    w = world("a ball leaves a player it lies against (no bounce, no touch)")
    _place(s, it, w, 6, 5.0, 0.0)
    _set_ball(s, w, 5.1, 0.0, r, 2.0, 0.0)
    w = world("a ball starts within two players' reach: the first player's body counts (it leaves it)")
    _place(s, it, w, 6, 5.0, 0.13)
    _place(s, it, w, 15, 5.0, -0.13)
    _set_ball(s, w, 5.0, 0.0, r, 0.0, -3.0)
    w = world("dribbling: the nearer of two dribblers carries the ball")
    _place(s, it, w, 9, 0.0, 0.0, 0.5)
    it.tx[9, w], it.ty[9, w], it.speed[9, w], it.dribble[9, w] = 5.0, 3.0, 1.5, 1.0
    _place(s, it, w, 16, 0.55, 0.3, 2.0)
    it.dribble[16, w], it.speed[16, w] = 1.0, 1.0
    _set_ball(s, w, 0.2, 0.1, r, 0.3, 0.0)
    w = world("overlapping players push each other apart, hard contacts make some fall")
    for p, (x, y, vx) in {1: (0.0, 0.0, 1.0), 2: (0.1, 0.05, -0.5), 3: (0.05, -0.12, 0.0), 12: (-0.12, 0.02, 0.6),
                          13: (0.3, 0.3, 0.0)}.items():  # fmt: skip
        _place(s, it, w, p, x, y, 0.3 * p, vx, 0.1)
    s.down[13, w] = 0.5
    uniform[:, w] = 1e-3
    w = world("a fall and a failed get-up; a get-up; a run fast enough to fall")
    _place(s, it, w, 4, -3.0, 4.0)
    s.down[4, w], s.down_time[4, w] = 0.01, 2.0
    uniform[4, w] = 0.0
    _place(s, it, w, 5, -1.0, 4.0)
    s.down[5, w], s.down_time[5, w] = 0.015, 1.0
    _place(s, it, w, 15, 2.0, -4.0, 0.0, 1.6, 0.0)
    it.tx[15, w], it.ty[15, w], it.speed[15, w] = 12.0, -4.0, 2.0
    uniform[15, w] = 0.0
    w = world("direct commands drive players against the pitch's margins")
    for p, (x, y, vx, vy) in {7: (hl + 0.99, 0.0, 1.0, 0.0), 18: (0.0, -EDGE_CFG.pitch.half_width - 0.99, 0.0, -1.0),
                              8: (-hl - 0.995, 3.0, -1.0, 0.5)}.items():  # fmt: skip
        _place(s, it, w, p, x, y, 0.2, vx, vy)
        it.direct[p, w], it.forward[p, w], it.side[p, w], it.turn[p, w] = 1.0, 2.0 * vx, 0.5, -3.0
    w = world("a player setting up a kick stands still, one walks to its target and turns")
    _place(s, it, w, 2, 1.0, 1.0, 0.0, 0.4, 0.0)
    s.kick_left[2, w], s.kick_kind[2, w] = 0.5, 2.0
    _place(s, it, w, 12, -1.0, 1.0)
    it.tx[12, w], it.ty[12, w], it.th[12, w], it.speed[12, w] = -1.3, 1.2, 2.5, 0.8
    w = world("a kick at its own team's set play only: the right team may kick, the left may not")
    _place(s, it, w, 9, -0.3, 0.0, 0.0)
    it.kick[9, w] = 1.0
    _place(s, it, w, 11 + 9, 0.3, 0.0, math.pi)
    it.kick[20, w] = 1.0
    _set_ball(s, w, 0.0, 0.0, r)
    may_kick[:11, w] = 0.0
    w = world("a kick setup ends in a fall")
    _place(s, it, w, 9, -0.3, 0.0, 0.0, 1.0, 0.0)
    s.kick_left[9, w], s.kick_kind[9, w] = 0.3, 1.0
    _place(s, it, w, 10, -0.3, 0.05, 0.0, -1.0, 0.0)
    uniform[:, w] = 0.0
    assert len(names) <= b
    return Case(s, it, CycleDraws(uniform, tuple(normals)), free, may_kick), names


def test_cycle_equals_the_reference_on_edge_cases():
    case, names = _edge_cases()
    sim1 = FullMatchSimulation(OPS, EDGE_CFG, 1)
    seen = check_case(sim1, case)
    assert seen["fired"] == 3 and seen["dribbled"] == 1 and seen["body_hit"] >= 2, seen
    assert seen["fell"] >= 3 and seen["retried"] >= 1 and seen["frame"] >= 3, seen


def test_edge_cases_do_what_they_say():
    """The edge cases reach the branches they are named for (kernel outputs, plain Python)."""
    case, names = _edge_cases()
    par = L.parameters(EDGE_CFG)
    b = case.s.bx.shape[0]
    a = pack(case.s, case.it)
    before = {k: v.copy() for k, v in a.items()}
    out = np.zeros((b, 7))
    draws = np.concatenate([case.draws.uniform.T, np.stack(case.draws.normals, axis=1)], axis=1)
    _cycle_python(a["players"], a["intents"], a["ball"], a["match"], par.fp, par.pp, par.kt, draws,
                  np.zeros((b, NUM_PLAYERS, K.SCRATCH_FIELDS)), case.free, case.may_kick[0].copy(),
                  case.may_kick[11].copy(), out)  # fmt: skip
    by = {n: i for i, n in enumerate(names)}
    kicker = {n: int(out[i, 0]) for n, i in by.items()}
    toucher = {n: int(out[i, 6]) for n, i in by.items()}
    pl, bl = a["players"], a["ball"]
    w = by["a short pass fires, with errors; the kick motion makes the kicker fall"]
    assert kicker[names[w]] == 9 and pl[w, 9, L.P_DOWN] > 0 and a["intents"][w, 9, L.IT_KICK] == 0
    assert a["match"][w, L.M_PASSES_LEFT] == 1
    w = by["a lofted long pass fires; a shot starts beside it"]
    assert kicker[names[w]] == 20 and bl[w, L.B_VZ] > 0 and pl[w, 9, L.P_KICK_LEFT] > 0
    assert pl[w, 9, L.P_KICK_KIND] == 3.0
    assert kicker["two kicks fire at the same distance: the first player's meets the ball"] == 10
    assert kicker["a kick fires at a pinned ball: it misses; a kick start is not allowed"] == -1
    assert kicker["a kick fires at a ball in the air: it misses"] == -1
    w = by["a kick starts with the ball at the edge of reach; none with the ball behind the player"]
    assert pl[w, 3, L.P_KICK_LEFT] > 0 and pl[w, 14, L.P_KICK_LEFT] == 0
    w = by["a lofted ball lands and bounces, skidding with spin"]
    assert bl[w, L.B_VZ] > 0 and bl[w, L.B_WX] != before["ball"][w, L.B_WX]
    w = by["a fast ball hits the near post"]
    assert bl[w, L.B_VX] < 0
    w = by["a ball hits the crossbar"]
    assert bl[w, L.B_VX] < 0
    assert toucher["a fast ball hits a standing player"] == 6
    assert toucher["a fast low ball hits a lying player; another player stands beyond"] == 3
    assert toucher["a ball leaves a player it lies against (no bounce, no touch)"] == -1
    assert toucher["dribbling: the nearer of two dribblers carries the ball"] == 9
    assert toucher["a ball starts within two players' reach: the first player's body counts (it leaves it)"] == -1
    w = by["a fall and a failed get-up; a get-up; a run fast enough to fall"]
    assert pl[w, 4, L.P_DOWN] > 1.0 and pl[w, 5, L.P_DOWN] == 0 and pl[w, 5, L.P_DOWN_TIME] == 0
    w = by["direct commands drive players against the pitch's margins"]
    assert pl[w, 7, L.P_X] == EDGE_CFG.pitch.half_length + PITCH_MARGIN
    w = by["a kick at its own team's set play only: the right team may kick, the left may not"]
    assert pl[w, 9, L.P_KICK_LEFT] == 0 and pl[w, 20, L.P_KICK_LEFT] > 0
