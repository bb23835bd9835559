"""The humanoid rule book (``envs/engine/humanoid.py``): each rule as a function, and each applied
identically by the corner kick (pybullet, plain Python) and the full match (kernel code).

The expectations come from the rules as the rule book's docs state them (reach 0.35 m, the front
half-plane, 0.15 m above rolling height, 2 m/s, 0.1 m of strike slack, 0.4 s setups and 1.5 s
get-ups counted in 20 ms cycles, the kicks' fall chances), not from running the code. The
full-match side calls the kernels of ``envs/full_match/physics.py`` and ``agents.py`` on one
world, as plain Python, on a state built by hand (as ``test_full_match_physics.py`` does); the
corner-kick side runs :class:`CornerKickSimulation` cycles with the random numbers replaced by
chosen ones."""

from __future__ import annotations

import math
from contextlib import contextmanager

import numba
import numpy as np
import pytest

from soccerzoo.envs.corner_kick.config import MAX_GET_UP_FAILURE, CornerKickConfig
from soccerzoo.envs.corner_kick.controllers import walk
from soccerzoo.envs.corner_kick.simulation import STAND_STILL, Command, CornerKickSimulation
from soccerzoo.envs.engine import ball as B
from soccerzoo.envs.engine import humanoid as H
from soccerzoo.envs.engine.ball import ROBOCUP_BALL
from soccerzoo.envs.engine.skills import NAO, SHORT_KICK, kick_velocity
from soccerzoo.envs.full_match.agents import KICK_SKILL_FIRST, KICK_SKILL_LAST, NUM_SKILLS, action_mask
from soccerzoo.envs.full_match.config import KICKS, FullMatchConfig, TeamLevel
from soccerzoo.envs.full_match.physics import DT, move_players
from soccerzoo.envs.full_match.simulation import FullMatchSimulation
from soccerzoo.envs.full_match.state import (
    B_VX,
    B_VY,
    B_VZ,
    B_WX,
    B_WY,
    B_X,
    B_Y,
    B_Z,
    IT_KICK,
    IT_KICK_DIR,
    IT_KICK_DIST,
    IT_SPEED,
    IT_TH,
    IT_TX,
    IT_TY,
    NUM_PLAYERS,
    P_DOWN,
    P_H,
    P_KICK_KIND,
    P_KICK_LEFT,
    P_VX,
    P_VY,
    P_X,
    P_Y,
)

R = ROBOCUP_BALL.radius
REACH = SHORT_KICK.reach  # 0.35 m, every kick's
GAIT = (NAO.run_speed, NAO.back_speed, NAO.side_speed, NAO.acceleration, NAO.turn_rate)
KX, KY = 10.0, 0.0  # where the player under test stands in both games: on the pitch, clear of everything
SETUP_CYCLES = 20  # the short kick's 0.4 s setup
GET_UP_CYCLES = 75  # the NAO's 1.5 s get-up time


# -- the corner kick, with chosen random numbers ---------------------------------------------------
class Draws:
    """Stands in for a corner-kick simulation's NumPy ``Generator``: its uniforms are ``uniforms``
    in turn (the last one repeated), its standard normals ``normals``."""

    def __init__(self, uniforms=(0.999,), normals=(0.0, 0.0, 0.0)):
        self.uniforms, self.normals = list(uniforms), normals

    def random(self) -> float:
        return self.uniforms.pop(0) if len(self.uniforms) > 1 else self.uniforms[0]

    def standard_normal(self, n: int) -> np.ndarray:
        return np.array(self.normals[:n], dtype=float)


@contextmanager
def corner(h: float = 0.0, draws: Draws | None = None, **cfg):
    """A continuous-mode corner-kick simulation whose kicker stands at ``(KX, KY)`` facing ``h``
    (the crosser far away), the ball at rest on the corner spot, the random numbers ``draws``."""
    sim = CornerKickSimulation(CornerKickConfig(mode="continuous", **cfg))
    try:
        sim.reset(draws or Draws(), {"crosser": (0.0, 9.0, 0.0), "kicker": (KX, KY, h)})
        yield sim
    finally:
        sim.close()


def corner_ball(sim, dx: float, dy: float, z: float = R, v=(0.0, 0.0, 0.0)) -> None:
    sim.scene.set_ball((KX + dx, KY + dy, z), v, (0.0, 0.0, 0.0))


def corner_kick_command(direction: float = 0.0, distance: float = 5.0):
    return [STAND_STILL, Command(kick=(direction, distance, SHORT_KICK))]


# -- the full match, one world by hand ---------------------------------------------------------------
# a level that leaves the NAO and the kicks as they are, with the medium level's failed get-ups
LEVEL = TeamLevel("rules", speed=1.0, kick_error=1.0, kick_setup=1.0, reaction_cycles=1, fall=1.0,
                  get_up_failure=0.15, shoot_range=5.0, passes=False, supporters=1, marks=False,
                  dive_reach=0.0)  # fmt: skip
FM_CFG = FullMatchConfig(controlled=("left_9",), team="rules", opponent="rules", levels={"rules": LEVEL})
P = 9  # left_9: the one agent, agent 0


def full_match(h: float = 0.0) -> FullMatchSimulation:
    """A world with player ``P`` at ``(KX, KY)`` facing ``h``, every other player parked on the
    y = +-9 lines, the ball at rest far away, idle intents."""
    sim = FullMatchSimulation(FM_CFG, 1)
    sim.seed(0)
    sim.reset()
    pl = sim.players
    pl[0] = 0.0
    for p in range(NUM_PLAYERS):
        pl[0, p, P_X], pl[0, p, P_Y] = -12.0 + 2.4 * (p % 11), 9.0 if p < 11 else -9.0
    pl[0, P, P_X], pl[0, P, P_Y], pl[0, P, P_H] = KX, KY, h
    full_ball(sim, -5.0 - KX, 5.0)
    sim.intents[...] = 0.0
    for field, of in ((IT_TX, P_X), (IT_TY, P_Y), (IT_TH, P_H)):  # everybody stands where it is
        sim.intents[0, :, field] = pl[0, :, of]
    return sim


def full_ball(sim, dx: float, dy: float, z: float = R, v=(0.0, 0.0, 0.0)) -> None:
    b = sim.ball[0]
    b[B_X], b[B_Y], b[B_Z], b[B_VX], b[B_VY], b[B_VZ], b[B_WX], b[B_WY] = KX + dx, KY + dy, z, *v, 0.0, 0.0


def draws(u: float = 0.999, normals=(0.0, 0.0, 0.0)) -> np.ndarray:
    """The full match's draws of one world: ``u`` for player ``P`` (no falls for the others), the
    kick's normals."""
    d = np.full((1, NUM_PLAYERS + 3), 0.999)
    d[0, P] = u
    d[0, NUM_PLAYERS:] = normals
    return d


def full_cycle(sim, d=None, may_kick: float = 1.0):
    """One ``move_players`` of the world, the ball in play; returns its result."""
    fp, pp, kt = sim.params.fp, sim.params.pp, sim.params.kt
    return move_players(sim.players, sim.intents, sim.ball, fp, pp, kt, draws() if d is None else d, sim.scratch, 0,
                        1.0, may_kick, may_kick)  # fmt: skip


def ask_kick(sim, kind: float = 1.0, direction: float = 0.0, distance: float = 5.0) -> None:
    it = sim.intents[0, P]
    it[IT_KICK], it[IT_KICK_DIR], it[IT_KICK_DIST] = kind, direction, distance


def kick_skills_allowed(sim, may_kick: float = 1.0) -> bool:
    """The full match's action mask for the agent: one answer for the four ball skills."""
    masks = np.zeros((1, 1, NUM_SKILLS), dtype=np.float32)
    action_mask(sim.players, sim.ball, sim.params.fp, sim.params.ip, 0, 0, may_kick, R + H.KICK_CLEARANCE, masks)
    ball_skills = {float(v) for v in masks[0, 0, KICK_SKILL_FIRST : KICK_SKILL_LAST + 1]}
    assert len(ball_skills) == 1 and masks[0, 0, :KICK_SKILL_FIRST].all()
    return ball_skills == {1.0}


def test_both_games_play_the_same_player_and_kicks():
    assert all(k.reach == REACH for k in KICKS) and FM_CFG.levels["rules"].player_spec(NAO) == NAO
    assert CornerKickConfig().cross_kick == SHORT_KICK == KICKS[0] and SHORT_KICK.setup_time == SETUP_CYCLES * DT
    assert NAO.get_up_time == GET_UP_CYCLES * DT


# -- a kick may start: the same answer in both games and in the full match's mask -----------------
def at(distance: float, degrees: float) -> tuple[float, float]:
    a = math.radians(degrees)
    return distance * math.cos(a), distance * math.sin(a)


START_CASES = {
    # name: (dx, dy, z, velocity, heading, whether a kick may start by the rules)
    "ahead, in reach": (0.3, 0.0, R, (0.0, 0.0, 0.0), 0.0, True),
    "just inside the reach": (REACH - 1e-3, 0.0, R, (0.0, 0.0, 0.0), 0.0, True),
    "just beyond the reach": (REACH + 1e-3, 0.0, R, (0.0, 0.0, 0.0), 0.0, False),
    "at its side, 80 degrees": (*at(0.3, 80.0), R, (0.0, 0.0, 0.0), 0.0, True),
    "behind its side, 100 degrees": (*at(0.3, 100.0), R, (0.0, 0.0, 0.0), 0.0, False),
    "behind it": (-0.3, 0.0, R, (0.0, 0.0, 0.0), 0.0, False),
    "the player turned toward it": (-0.3, 0.0, R, (0.0, 0.0, 0.0), math.pi, True),
    "40 degrees off a turned heading": (*at(0.3, 130.0), R, (0.0, 0.0, 0.0), math.radians(90.0), True),
    "a hop below the knee": (0.3, 0.0, R + 0.14, (0.0, 0.0, 0.0), 0.0, True),
    "above the knee": (0.3, 0.0, R + 0.16, (0.0, 0.0, 0.0), 0.0, False),
    "rolling slowly": (0.3, 0.0, R, (1.9, 0.0, 0.0), 0.0, True),
    "rolling too fast": (0.3, 0.0, R, (2.1, 0.0, 0.0), 0.0, False),
    "too fast across": (0.3, 0.0, R, (1.5, -1.5, 0.0), 0.0, False),
    "hopping too fast": (0.3, 0.0, R + 0.01, (0.0, 0.0, 2.05), 0.0, False),
}


@pytest.mark.parametrize("name", list(START_CASES))
def test_a_kick_starts_in_both_games_or_in_neither(name):
    dx, dy, z, v, h, expected = START_CASES[name]
    assert H.kick_may_start(dx, dy, z, *v, h, REACH, R) == expected
    with corner(h) as sim:
        corner_ball(sim, dx, dy, z, v)
        assert sim.may_kick(sim.kicker, SHORT_KICK) == expected
        sim.cycle(corner_kick_command())
        assert sim.kicker.kicking == expected
    fm = full_match(h)
    full_ball(fm, dx, dy, z, v)
    assert kick_skills_allowed(fm) == expected  # the mask says before the cycle what the cycle does
    ask_kick(fm)
    full_cycle(fm)
    assert (fm.players[0, P, P_KICK_LEFT] > 0.0) == expected
    if expected:  # both stand still for the setup
        assert (fm.players[0, P, P_VX], fm.players[0, P, P_VY]) == (0.0, 0.0)


def test_the_mask_follows_the_players_state_and_the_referee():
    fm = full_match()
    full_ball(fm, 0.3, 0.0)
    assert kick_skills_allowed(fm) and not kick_skills_allowed(fm, may_kick=0.0)
    fm.players[0, P, P_DOWN] = 0.5  # lying
    assert not kick_skills_allowed(fm)
    fm.players[0, P, P_DOWN], fm.players[0, P, P_KICK_LEFT], fm.players[0, P, P_KICK_KIND] = 0.0, 0.3, 2.0
    assert not kick_skills_allowed(fm)  # setting up another kick
    with corner() as sim:
        corner_ball(sim, 0.3, 0.0)
        # the crosser where the kicker is, but it has played the ball once (the taker's single touch)
        sim.crosser.x, sim.crosser.y, sim.crosser.h, sim.crosser.kicks = KX, KY, 0.0, 1
        assert sim.may_kick(sim.kicker, SHORT_KICK) and not sim.may_kick(sim.crosser, SHORT_KICK)


def test_the_mask_agrees_with_the_physics_on_random_states():
    rng = np.random.default_rng(3)
    fm = full_match()
    started = allowed = 0
    for _ in range(600):
        h = rng.uniform(-math.pi, math.pi)
        fm.players[0, P, P_X], fm.players[0, P, P_Y], fm.players[0, P, P_H] = KX, KY, h
        fm.players[0, P, P_VX] = fm.players[0, P, P_VY] = 0.0
        fm.players[0, P, P_DOWN] = 0.4 if rng.random() < 0.15 else 0.0
        kicking = rng.random() < 0.15
        fm.players[0, P, P_KICK_LEFT], fm.players[0, P, P_KICK_KIND] = (0.3, 2.0) if kicking else (0.0, 0.0)
        full_ball(fm, *rng.uniform(-0.45, 0.45, 2), z=R + rng.uniform(0.0, 0.25) * (rng.random() < 0.4),
                  v=tuple(rng.uniform(-2.5, 2.5, 3) * (rng.random() < 0.5)))  # fmt: skip
        may_kick = float(rng.random() < 0.85)
        mask = kick_skills_allowed(fm, may_kick)
        ask_kick(fm)
        full_cycle(fm, may_kick=may_kick)
        start = fm.players[0, P, P_KICK_KIND] == 1.0  # a short kick's setup began this cycle
        assert mask == start
        started += start
        allowed += mask
    assert 25 < started < 575  # both answers came up often


# -- the strike: the same answer in both games, in the same cycle ---------------------------------
STRIKE_CASES = {
    # name: (where the ball lies when the setup ends, whether the kick meets it by the rules)
    "still where it was": ((0.3, 0.0, R), True),
    "within the slack": ((REACH + 0.09, 0.0, R), True),
    "beyond the slack": ((REACH + 0.11, 0.0, R), False),
    "at its side": ((*at(0.4, 85.0), R), True),
    "behind it": ((-0.3, 0.0, R), False),
    "lifted above the knee": ((0.3, 0.0, R + 0.16), False),
}


@pytest.mark.parametrize("name", list(STRIKE_CASES))
def test_a_kick_meets_the_ball_in_both_games_or_in_neither(name):
    (dx, dy, z), expected = STRIKE_CASES[name]
    assert H.kick_meets_ball(dx, dy, z, 0.0, REACH, R) == expected
    with corner() as sim:  # the kick starts in cycle 0 on a ball 0.25 m ahead
        corner_ball(sim, 0.25, 0.0)
        sim.cycle(corner_kick_command())
        for _ in range(1, SETUP_CYCLES):
            sim.cycle([STAND_STILL, STAND_STILL])
        assert sim.kicker.kicking
        corner_ball(sim, dx, dy, z)  # the ball where the case puts it when the setup ends
        sim.cycle([STAND_STILL, STAND_STILL])  # cycle 20: 0.4 s after the start
        assert not sim.kicker.kicking
        events = [e["event"] for e in sim.referee.events if e.get("player") == "kicker"]
        assert events == (["kick"] if expected else ["kick_missed"])
    fm = full_match()
    full_ball(fm, 0.25, 0.0)
    ask_kick(fm)
    assert full_cycle(fm)[0] == -1
    fm.intents[0, P, IT_KICK] = 0.0
    for _ in range(1, SETUP_CYCLES):
        assert full_cycle(fm)[0] == -1 and fm.players[0, P, P_KICK_LEFT] > 0.0
    full_ball(fm, dx, dy, z)
    kicker = full_cycle(fm)[0]
    assert fm.players[0, P, P_KICK_LEFT] == 0.0  # the setup is over in cycle 20 in both
    assert (kicker == P) == expected


def record_kicks(sim) -> list:
    """The velocities the corner kick's scene gives the ball at each kick, from now on."""
    launched, real = [], sim.scene.kick_ball

    def kick_ball(velocity):
        launched.append(velocity)
        real(velocity)

    sim.scene.kick_ball = kick_ball
    return launched


def test_the_same_kick_leaves_with_the_same_velocity_and_falls_alike():
    """With the same three error draws both games launch the ball the same way (the rule book's
    ``launch_velocity``); with a uniform below the short kick's 5% both kickers fall, above it neither."""
    normals = (0.7, -0.4, 0.3)
    planned, _ = kick_velocity(0.2, 6.0, SHORT_KICK, ROBOCUP_BALL, None)
    for u, falls in ((0.04, True), (0.06, False)):
        with corner(draws=Draws([u], normals)) as sim:
            corner_ball(sim, 0.25, 0.0)
            launched = record_kicks(sim)
            sim.cycle(corner_kick_command(0.2, 6.0))
            for _ in range(SETUP_CYCLES):
                sim.cycle([STAND_STILL, STAND_STILL])
            assert len(launched) == 1 and (sim.kicker.falls == 1) == falls
        fm = full_match()
        full_ball(fm, 0.25, 0.0)
        ask_kick(fm, 1.0, 0.2, 6.0)
        full_cycle(fm)
        for _ in range(1, SETUP_CYCLES):
            full_cycle(fm)
        kicker, kvx, kvy, kvz, fired, _ = full_cycle(fm, draws(u, normals))
        assert kicker == P and fired == 1.0
        assert (kvx, kvy, kvz) == pytest.approx(launched[0], rel=1e-12)
        assert (fm.players[0, P, P_DOWN] > 0.0) == falls
    # the errors moved the ball off the planned kick: direction sigma 3 degrees times 0.7
    assert math.atan2(launched[0][1], launched[0][0]) == pytest.approx(0.2 + SHORT_KICK.direction_sigma * 0.7)
    assert math.hypot(*launched[0][:2]) != pytest.approx(math.hypot(*planned[:2]))


# -- falls and get-ups ----------------------------------------------------------------------------
@pytest.mark.parametrize(
    "uniforms, up_cycle",
    [([0.01, 0.9], SETUP_CYCLES + GET_UP_CYCLES), ([0.01, 0.1, 0.9], SETUP_CYCLES + 2 * GET_UP_CYCLES)],
)
def test_a_fallen_kicker_gets_up_in_the_same_cycle_in_both(uniforms, up_cycle):
    """The kick falls (uniform 0.01) in cycle 20; the get-up attempts come 75 cycles apart; an
    attempt fails below the 0.15 chance (uniform 0.1) and succeeds above it (0.9)."""
    with corner(draws=Draws(uniforms), get_up_failure=0.15) as sim:
        corner_ball(sim, 0.25, 0.0)
        sim.cycle(corner_kick_command())
        down = []
        for _ in range(1, up_cycle + 5):
            sim.cycle([STAND_STILL, STAND_STILL])
            down.append(sim.kicker.fallen)
        corner_down = down
        fails = [e for e in sim.referee.events if e["event"] == "get_up_failed"]
        assert len(fails) == len(uniforms) - 2
    fm = full_match()
    full_ball(fm, 0.25, 0.0)
    ask_kick(fm)
    full_cycle(fm)
    attempt = iter(uniforms[1:])
    down = []
    for c in range(1, up_cycle + 5):
        # a uniform for each cycle: the kick fall's, then each attempt's, in the cycles they come
        u = uniforms[0] if c == SETUP_CYCLES else (next(attempt) if (c - SETUP_CYCLES) % GET_UP_CYCLES == 0 else 0.5)
        full_cycle(fm, draws(u))
        down.append(fm.players[0, P, P_DOWN] > 0.0)
    assert down == corner_down
    assert down.index(True) + 1 == SETUP_CYCLES and down.index(False, SETUP_CYCLES) + 1 == up_cycle


def test_walking_to_a_point_takes_the_same_path_in_both():
    with corner() as sim:
        corner_ball(sim, -15.0, 5.0)
        k = sim.kicker
        path_c = []
        for _ in range(200):
            sim.cycle([STAND_STILL, walk(sim, k, 12.0, 1.5, 1.0, NAO.run_speed)])
            path_c.append((k.x, k.y, k.h, k.vx, k.vy))
    fm = full_match()
    it = fm.intents[0, P]
    it[IT_TX], it[IT_TY], it[IT_TH], it[IT_SPEED] = 12.0, 1.5, 1.0, NAO.run_speed
    path_f = []
    for _ in range(200):
        full_cycle(fm)
        pl = fm.players[0, P]
        path_f.append((pl[P_X], pl[P_Y], pl[P_H], pl[P_VX], pl[P_VY]))
    assert np.array(path_f) == pytest.approx(np.array(path_c), abs=1e-12)
    assert math.hypot(path_f[-1][0] - 12.0, path_f[-1][1] - 1.5) < 0.05  # and it got there


def test_the_corner_kicks_get_up_failure_is_checked():
    with corner(get_up_failure=MAX_GET_UP_FAILURE):
        pass
    for bad in (-0.01, MAX_GET_UP_FAILURE + 0.01, 1.0, math.nan, True):
        with pytest.raises(ValueError, match="get_up_failure"):
            CornerKickConfig(get_up_failure=bad)
    assert CornerKickConfig().get_up_failure == 0.0  # FC Portugal's get-up does not fail


# -- each rule function ---------------------------------------------------------------------------
def test_kick_may_start_on_each_condition():
    ok = (0.3, 0.0, R, 0.0, 0.0, 0.0, 0.0, REACH, R)
    assert H.kick_may_start(*ok)
    assert H.kick_may_start(REACH, 0.0, *ok[2:])  # the reach itself counts
    assert not H.kick_may_start(0.0, 0.0, *ok[2:])  # a ball on the centre is in no direction
    assert H.kick_may_start(*at(0.3, 89.0), *ok[2:]) and not H.kick_may_start(*at(0.3, 91.0), *ok[2:])
    assert H.kick_may_start(*at(0.3, -89.0), *ok[2:]) and not H.kick_may_start(*at(0.3, -91.0), *ok[2:])
    assert H.kick_may_start(0.3, 0.0, R + H.KICK_CLEARANCE - 1e-9, *ok[3:])
    assert not H.kick_may_start(0.3, 0.0, R + H.KICK_CLEARANCE, *ok[3:])
    assert H.kick_may_start(0.3, 0.0, R, 1.99, 0.0, 0.0, *ok[6:]) and not H.kick_may_start(0.3, 0.0, R, 2.0, 0.0, 0.0,
                                                                                             *ok[6:])  # fmt: skip
    assert not H.kick_may_start(0.3, 0.0, R, 1.2, 1.2, 1.2, *ok[6:])  # 2.08 m/s in 3-D
    assert H.kick_may_start(0.0, 0.3, R, 0.0, 0.0, 0.0, math.pi / 2, REACH, R)  # the heading turns the cone
    assert not H.kick_may_start(0.3, 0.0, R, 0.0, 0.0, 0.0, 0.0, 0.25, R)  # the kick's own reach


def test_kick_meets_ball_with_the_slack_and_any_speed():
    assert H.STRIKE_SLACK == 0.1
    assert math.pi / 2 == H.KICK_CONE
    assert H.kick_meets_ball(REACH + 0.1 - 1e-9, 0.0, R, 0.0, REACH, R)
    assert not H.kick_meets_ball(REACH + 0.1 + 1e-9, 0.0, R, 0.0, REACH, R)
    assert not H.kick_meets_ball(-0.2, 0.0, R, 0.0, REACH, R)
    assert not H.kick_meets_ball(0.3, 0.0, R + 0.2, 0.0, REACH, R)
    assert H.kick_meets_ball(-0.2, 0.0, R, math.pi, REACH, R)


def test_timers_and_get_ups():
    assert H.timer_over(1e-4) and H.timer_over(-0.02) and not H.timer_over(1.1e-4)
    assert not H.get_up_fails(0.5, 0.0) and not H.get_up_fails(0.0, 0.0)  # no chance: never fails
    assert H.get_up_fails(0.1, 0.15) and not H.get_up_fails(0.15, 0.15)
    assert H.lie_down(1.0, DT, 0.0, 0.5, 1.5) == pytest.approx(1.0 - DT)  # still lying: no attempt
    assert H.lie_down(DT, DT, 0.9, 0.5, 1.5) == 0.0  # the time is over: up
    assert H.lie_down(DT + 5e-5, DT, 0.9, 0.5, 1.5) == 0.0  # within the timers' rounding
    assert H.lie_down(DT, DT, 0.1, 0.5, 1.5) == 1.5  # a failed attempt: another get-up time
    assert H.lie_down(DT, DT, 0.1, 0.5, 0.0) == DT  # which lasts at least a cycle
    # counted down in 20 ms cycles, 1.5 s is 75 of them whatever the rounding
    down, n = 1.5, 0
    while down > 0.0:
        down, n = H.lie_down(down, DT, 0.9, 0.0, 1.5), n + 1
    assert n == GET_UP_CYCLES


def test_fall_chances():
    walk, run, rate = NAO.walk_speed, NAO.run_speed, NAO.run_fall_rate
    assert H.run_fall_probability(walk, walk, run, rate, DT) == 0.0
    assert H.run_fall_probability(0.0, walk, run, rate, DT) == 0.0
    assert H.run_fall_probability(run, walk, run, rate, DT) == pytest.approx(rate * DT)
    assert H.run_fall_probability(2 * run, walk, run, rate, DT) == pytest.approx(rate * DT)  # capped at the run speed
    assert H.run_fall_probability((walk + run) / 2, walk, run, rate, DT) == pytest.approx(rate * DT / 4)  # quadratic
    assert H.fall_probability(0.0, walk, run, rate, DT, 0.05, 0.0) == 0.05  # a kick's chance, exactly
    assert H.fall_probability(run, walk, run, rate, DT, 0.05, 0.01) == pytest.approx(rate * DT + 0.06)


def test_dribbling():
    assert H.dribble_walk_speed(1.2, 0.0, 0.6, 0.7) == 1.2  # not dribbling
    assert H.dribble_walk_speed(1.2, 1.0, 0.6, 0.7) == pytest.approx(0.42)
    assert H.dribble_walk_speed(0.3, 1.0, 0.6, 0.7) == 0.3  # slower already
    assert H.dribble_carries(0.39, R + 0.04, R) and not H.dribble_carries(0.41, R, R)
    assert not H.dribble_carries(0.2, R + 0.06, R)
    # a ball on the foot moves with the dribbler; off it, it is pulled toward the foot, at most 1.5 m/s
    assert H.dribble_velocity(0.0, 0.0, 0.0, 0.5, 0.1, H.FOOT_OFFSET, 0.0) == pytest.approx((0.5, 0.1))
    assert H.dribble_velocity(0.0, 0.0, 0.0, 0.0, 0.0, 0.12, 0.0) == pytest.approx((0.5, 0.0))
    assert H.dribble_velocity(0.0, 0.0, math.pi / 2, 0.0, 0.0, 0.0, -1.0) == pytest.approx((0.0, 1.5))


def test_launch_velocity_plans_and_errs():
    ball = ROBOCUP_BALL
    spec = (SHORT_KICK.overshoot, SHORT_KICK.max_distance, SHORT_KICK.direction_sigma, SHORT_KICK.distance_sigma,
            SHORT_KICK.elevation, SHORT_KICK.elevation_sigma, ball.roll_linear, ball.roll_quadratic)  # fmt: skip
    vx, vy, vz, executed, elev = H.launch_velocity(0.3, 6.0, 0.0, 0.0, 0.0, *spec)
    assert executed == 6.0 and elev == 0.0 and vz == 0.0
    assert ball.roll_distance(math.hypot(vx, vy)) == pytest.approx(6.0) and math.atan2(vy, vx) == pytest.approx(0.3)
    assert H.launch_velocity(0.0, 30.0, 0.0, 0.0, 0.0, *spec)[3] == SHORT_KICK.max_distance  # the range caps it
    vx, vy, _, executed, _ = H.launch_velocity(0.0, 6.0, 1.0, -1.0, 0.0, *spec)
    assert math.atan2(vy, vx) == pytest.approx(SHORT_KICK.direction_sigma)
    assert executed == pytest.approx(6.0 * (1.0 - SHORT_KICK.distance_sigma))
    lofted = (4.0, 14.0, 0.0, 0.0, math.radians(8.0), math.radians(6.0), ball.roll_linear, ball.roll_quadratic)
    assert H.launch_velocity(0.0, 5.0, 0.0, 0.0, 20.0, *lofted)[4] == pytest.approx(math.radians(60.0))  # kept <= 60
    assert H.launch_velocity(0.0, 5.0, 0.0, 0.0, -20.0, *lofted)[4] == 0.0  # and >= 0
    assert H.launch_velocity(0.0, 5.0, 0.0, 0.0, 0.0, *lofted)[3] == 9.0  # the overshoot


def test_walk_and_turn():
    # the command is scaled into the speed ellipse; the velocity moves by at most acceleration x dt
    *_, vx, vy = H.advance_player(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 5.0, 0.0, *GAIT, 10.0)
    assert math.hypot(vx, vy) == pytest.approx(NAO.side_speed)
    *_, vx, vy = H.advance_player(0.0, 0.0, 0.0, 0.0, 0.0, -5.0, 0.0, 0.0, *GAIT, 10.0)
    assert (vx, vy) == pytest.approx((-NAO.back_speed, 0.0))
    *_, vx, _ = H.advance_player(0.0, 0.0, 0.0, 0.0, 0.0, 5.0, 0.0, 0.0, *GAIT, DT)
    assert vx == pytest.approx(NAO.acceleration * DT)
    h = H.advance_player(0.0, 0.0, 3.1, 0.0, 0.0, 0.0, 0.0, 50.0, *GAIT, 0.1)[2]
    assert h == pytest.approx(3.1 + NAO.turn_rate * 0.1 - 2 * math.pi)  # the turn rate, wrapped into (-pi, pi]
    assert H.wrap_angle(math.pi) == pytest.approx(math.pi) and H.wrap_angle(-math.pi) == pytest.approx(math.pi)
    # far from the target it faces it and walks forward; close to it it turns to the target heading
    f, s, w = H.walk_to_command(0.0, 0.0, 0.0, 5.0, 0.0, 2.0, 1.0, NAO.acceleration, NAO.turn_rate, H.FACE_DISTANCE)
    assert (f, s, w) == pytest.approx((1.0, 0.0, 0.0))
    f, s, w = H.walk_to_command(0.0, 0.0, 0.0, 0.0, 0.3, 2.0, 1.0, NAO.acceleration, NAO.turn_rate, H.FACE_DISTANCE)
    assert f == pytest.approx(0.0, abs=1e-12) and s == pytest.approx(math.sqrt(2 * 0.8 * NAO.acceleration * 0.3))
    assert w == NAO.turn_rate


SAMPLES = {
    "wrap_angle": (7.0,),
    "walk_to_command": (1.0, 2.0, 0.3, 4.0, 2.0, 1.0, 1.2, 1.5, 2.0, 0.5),
    "advance_player": (1.0, 2.0, 0.3, 0.5, 0.1, 0.8, 0.1, 0.5, *GAIT, 0.02),
    "dribble_walk_speed": (1.2, 1.0, 0.6, 0.7),
    "dribble_carries": (0.3, 0.05, R),
    "dribble_velocity": (1.0, 2.0, 0.4, 0.3, 0.1, 1.3, 2.05),
    "kick_may_start": (0.2, 0.1, 0.05, 0.5, 0.2, 0.0, 0.3, REACH, R),
    "kick_meets_ball": (0.4, -0.1, 0.05, 0.2, REACH, R),
    "launch_velocity": (0.3, 7.0, 0.4, -0.2, 0.8, 4.0, 14.0, 0.07, 0.1, 0.14, 0.1, 1.0, 0.01),
    "timer_over": (5e-5,),
    "run_fall_probability": (1.0, 0.7, 1.2, 0.02, 0.02),
    "fall_probability": (1.0, 0.7, 1.2, 0.02, 0.02, 0.05, 0.01),
    "get_up_fails": (0.1, 0.15),
    "lie_down": (0.01, 0.02, 0.1, 0.15, 1.5),
}


@pytest.mark.parametrize("name", list(SAMPLES))
def test_each_rule_compiles_and_gives_the_python_answer(name):
    fn = getattr(H, name)
    args = SAMPLES[name]
    compiled = numba.njit(fn)(*args)
    plain = fn(*args)
    assert compiled == pytest.approx(plain, rel=1e-12, abs=1e-15)


def test_the_compiled_walk_gives_the_same_numbers():
    """The corner kick walks through the compiled twins: bit for bit the interpreted rules."""
    rng = np.random.default_rng(5)
    for _ in range(200):
        x, y, h, tx, ty, th = rng.uniform(-3.0, 3.0, 6)
        vx, vy = rng.uniform(-1.5, 1.5, 2)
        args = (float(x), float(y), float(h), float(tx), float(ty), float(th), 1.2, NAO.acceleration, NAO.turn_rate)
        command = H.walk_to_command(*args, H.FACE_DISTANCE)
        assert H.walk_to_command_compiled(*args, H.FACE_DISTANCE) == command
        step = (float(x), float(y), float(h), float(vx), float(vy), *command, *GAIT, DT)
        assert H.advance_player_compiled(*step) == H.advance_player(*step)


def test_ball_model_methods_are_the_module_functions():
    m = ROBOCUP_BALL
    consts = (m.radius, m.roll_linear, m.roll_quadratic, m.air_drag, m.restitution, m.rest_speed, m.gravity,
              m.ground_friction, m.bounce_speed)  # fmt: skip
    states = [(R, 3.0, 1.0, 0.0, 0.0, 0.0, 0.5), (0.3, 3.0, 1.0, -2.0, 4.0, -1.0, 0.5)]  # rolling, landing
    states.append((R + 0.001, 0.01, 0.0, -0.01, 0.0, 0.0, 0.0))  # settling
    for state in states:
        full = B.step_ball(*state, 0.01, *consts)
        assert m.step(*state, 0.01) == full
        assert B.ball_step(*state[:6], 0.01, *consts) == tuple(full[i] for i in (0, 1, 2, 3, 4, 6))
    impact = (m.radius, m.gravity, m.restitution, m.bounce_speed, m.ground_friction)
    assert m.land(0.2, -1.0, 2.0, 0.0, 0.0, 0.0, 0.2) == B.land(0.2, -1.0, 2.0, 0.0, 0.0, 0.0, 0.2, *impact)
    assert m.roll_factor(5.0, 0.02) == B.roll_factor(5.0, 0.02, m.roll_linear, m.roll_quadratic)
    assert m.launch_speed(7.0) == B.launch_speed(7.0, m.roll_linear, m.roll_quadratic)
    assert m.grounded(R, 0.1) and not m.grounded(R + 0.01, 0.0)
