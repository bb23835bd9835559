"""The full match's physics (one 20 ms cycle of a world): the ball against the pybullet corner kick
and closed forms, goal frames, players, kicks, dribbling, and batch independence.

The kernels of ``envs/full_match/physics.py`` are called on one world at a time, as plain Python,
on states built by resetting a :class:`FullMatchSimulation` and editing ``sim.state`` (views of its
arrays) and ``sim.intents_view``; the batch test steps worlds together through the compiled loop of
``envs/full_match/cycle.py``."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from soccerzoo.envs.corner_kick.scene import BulletScene
from soccerzoo.envs.engine.ball import ROBOCUP_BALL, BallModel
from soccerzoo.envs.engine.geometry import ROBOCUP_3D
from soccerzoo.envs.engine.skills import CONTROLLED_KICK, NAO, SHORT_KICK, kick_velocity
from soccerzoo.envs.full_match import cycle as C
from soccerzoo.envs.full_match.config import LEVELS, LONG_KICK, FullMatchConfig
from soccerzoo.envs.full_match.physics import DT, _fly_and_roll, move_ball, move_players
from soccerzoo.envs.full_match.simulation import FullMatchSimulation
from soccerzoo.envs.full_match.state import (
    F_REACH,
    IT_TH,
    IT_TX,
    IT_TY,
    M_LAST_PLAYER,
    M_PASSES_LEFT,
    N_EVENTS,
    NUM_PLAYERS,
    P_H,
    P_X,
    P_Y,
    PLAY_ON,
    PP_WALK,
    parameters,
)

BALL = ROBOCUP_BALL
R = BALL.radius
G = BALL.gravity
E = BALL.restitution
CFG = FullMatchConfig(controlled=(), team="medium", opponent="strong")
BULLET_DT = 0.01  # the corner kick's physics step (two per 20 ms cycle)
KICKER = 9  # a left forward (medium); right players (11-21) are strong
N_DRAWS = NUM_PLAYERS + 3  # draws[w]: a uniform per player, then the kick's three normals


# -- building worlds ---------------------------------------------------------------------------------
def make_sim(num_worlds: int = 1, cfg: FullMatchConfig = CFG) -> FullMatchSimulation:
    """Worlds with every player parked at rest on the y = +-9 lines, the ball at rest at the centre,
    and idle intents (everybody stands where it is)."""
    sim = FullMatchSimulation(cfg, num_worlds)
    sim.seed(0)
    sim.reset()
    for w in range(num_worlds):
        park(sim, w)
    idle(sim)
    return sim


def park(sim: FullMatchSimulation, w: int) -> None:
    s = sim.state
    for p in range(NUM_PLAYERS):
        s.x[p, w], s.y[p, w] = -12.0 + 2.4 * (p % 11), 9.0 if p < 11 else -9.0
    for name in ("h", "vx", "vy", "down", "down_time", "kick_left", "kick_kind", "kick_dir", "kick_dist"):
        getattr(s, name)[:, w] = 0.0
    for name, value in (("bx", 0.0), ("by", 0.0), ("bz", R), ("bvx", 0.0), ("bvy", 0.0), ("bvz", 0.0)):
        getattr(s, name)[w] = value
    s.bwx[w] = s.bwy[w] = 0.0


def idle(sim: FullMatchSimulation):
    """Every player's intent to stand still where it is (all worlds); returns ``sim.intents_view``."""
    sim.intents[...] = 0.0
    sim.intents[:, :, IT_TX] = sim.players[:, :, P_X]
    sim.intents[:, :, IT_TY] = sim.players[:, :, P_Y]
    sim.intents[:, :, IT_TH] = sim.players[:, :, P_H]
    return sim.intents_view


def one_player(x: float, y: float, h: float = 0.0, p: int = KICKER, cfg: FullMatchConfig = CFG):
    """A world with player ``p`` at ``(x, y)`` facing ``h`` (the others parked), and idle intents."""
    sim = make_sim(cfg=cfg)
    s = sim.state
    s.x[p, 0], s.y[p, 0], s.h[p, 0] = x, y, h
    return sim, s, idle(sim), p


def planned_draws(num_worlds: int) -> np.ndarray:
    """No random falls, failed get-ups or kick errors: uniforms of 1, normals of 0."""
    draws = np.ones((num_worlds, N_DRAWS))
    draws[:, NUM_PLAYERS:] = 0.0
    return draws


def cycle(sim: FullMatchSimulation, draws: np.ndarray | None = None):
    """One physics cycle of every world as the simulation's cycle runs it (ball in play, everybody
    may kick), from ``sim.intents``. Returns ``(kicker, (kvx, kvy, kvz), toucher)``, ``(B,)`` each."""
    b = sim.num_worlds
    draws = planned_draws(b) if draws is None else draws
    fp, pp, kt = sim.params.fp, sim.params.pp, sim.params.kt
    kicker, toucher, vel = np.full(b, -1), np.full(b, -1), np.zeros((3, b))
    for w in range(b):
        k, kvx, kvy, kvz, fired, _ = move_players(sim.players, sim.intents, sim.ball, fp, pp, kt, draws, sim.scratch,
                                                  w, 1.0, 1.0, 1.0)  # fmt: skip
        toucher[w] = move_ball(sim.players, sim.intents, sim.ball, fp, w, k, kvx, kvy, kvz, fired, 1.0)
        kicker[w], vel[:, w] = k, (kvx, kvy, kvz)
    return kicker, tuple(vel), toucher


def ball_cycle(sim: FullMatchSimulation) -> np.ndarray:
    """The ball's part of a cycle with no kick (players do not move). Returns the toucher per world."""
    fp = sim.params.fp
    return np.array([move_ball(sim.players, sim.intents, sim.ball, fp, w, -1, 0.0, 0.0, 0.0, 0.0, 1.0)
                     for w in range(sim.num_worlds)])  # fmt: skip


def ball_params(ball: BallModel) -> np.ndarray:
    """The ``fp`` parameter vector of the test configuration with ``ball`` as its ball model."""
    return parameters(replace(CFG, ball=ball)).fp


def fly_and_roll(sim: FullMatchSimulation, fp: np.ndarray | None = None) -> None:
    """The ball's own motion over a cycle in every world (no players)."""
    fp = sim.params.fp if fp is None else fp
    for w in range(sim.num_worlds):
        _fly_and_roll(sim.ball, fp, w)


def set_ball(sim, x, y, z=R, v=(0.0, 0.0, 0.0), w=0):
    s = sim.state
    s.bx[w], s.by[w], s.bz[w] = x, y, z
    s.bvx[w], s.bvy[w], s.bvz[w] = v
    s.bwx[w] = s.bwy[w] = 0.0


def ball_at_rest(s, w=0) -> bool:
    return s.bvx[w] == 0.0 and s.bvy[w] == 0.0 and s.bvz[w] == 0.0 and s.bz[w] <= R + 1e-6


def touchdown(x, y, z, vx, vy, vz) -> tuple[float, float]:
    """Where a ball at ``(x, y, z)`` moving at ``v`` meets the ground (drag neglected over the last step)."""
    t = (vz + math.sqrt(vz * vz + 2.0 * G * max(z - R, 0.0))) / G
    return x + vx * t, y + vy * t


# -- the same kick in pybullet and in the full match ------------------------------------------------
START = (-10.0, -2.0)
DIRECTION = 0.1
KICKS_COMPARED = {
    "short_6m": (SHORT_KICK, 6.0),
    "short_12m": (SHORT_KICK, 12.0),
    "controlled_10m": (CONTROLLED_KICK, 10.0),
    "long_10m": (LONG_KICK, 10.0),
}
LOFTED = ("controlled_10m", "long_10m")


@pytest.fixture(scope="module")
def scene():
    s = BulletScene(ROBOCUP_3D, BALL, NAO, 2, BULLET_DT)
    yield s
    s.close()


def bullet_kick(scene, velocity):
    """The kick in the corner kick's scene: rest point, first touchdown, hops."""
    scene.reset((*START, R))
    scene.kick_ball(velocity)
    first, hops = None, 0
    for _ in range(3000):
        before = list(scene.ball_state)
        scene.substep()
        s = scene.ball_state
        if before[5] < 0.0 <= s[5]:  # it landed in this step
            hops += 1
            first = first or touchdown(*before[:6])
        if s[3] ** 2 + s[4] ** 2 + s[5] ** 2 < 1e-12 and scene.ball_grounded():
            return (s[0], s[1]), first, hops
    raise AssertionError("the ball did not come to rest in pybullet")


def full_match_kick(velocity):
    """The kick as the full match's ball: rest point, first touchdown, hops."""
    sim = make_sim()
    set_ball(sim, *START, v=velocity)
    s = sim.state
    first, hops = None, 0
    for _ in range(1500):
        before = [float(v[0]) for v in (s.bx, s.by, s.bz, s.bvx, s.bvy, s.bvz)]
        ball_cycle(sim)
        if before[5] < 0.0 <= s.bvz[0]:
            hops += 1
            first = first or touchdown(*before)
        if ball_at_rest(s):
            return (float(s.bx[0]), float(s.by[0])), first, hops
    raise AssertionError("the ball did not come to rest in the full match")


@pytest.mark.parametrize("name", [k for k in KICKS_COMPARED if k not in LOFTED])
def test_ground_kick_rests_at_the_same_spot_in_both_engines(scene, name):
    kick, distance = KICKS_COMPARED[name]
    v, _ = kick_velocity(DIRECTION, distance, kick, BALL, None)
    end_b, _, _ = bullet_kick(scene, v)
    end_f, _, _ = full_match_kick(v)
    # both step the ball with BallModel.step in 10 ms steps: the same rest point to a millimetre
    assert math.dist(end_b, end_f) < 0.005
    # where the kick meant it to stop, short by the semi-implicit steps' v0 dt / 2 and the last
    # centimetres below rest_speed
    v0 = math.hypot(*v[:2])
    assert distance - v0 * BULLET_DT / 2 - 0.04 < math.dist(START, end_f) < distance


@pytest.mark.parametrize("name", LOFTED)
def test_lofted_kick_first_lands_at_the_same_spot_in_both_engines(scene, name):
    kick, distance = KICKS_COMPARED[name]
    v, _ = kick_velocity(DIRECTION, distance, kick, BALL, None)
    assert v[2] > 1.0  # really lofted
    _, land_b, _ = bullet_kick(scene, v)
    _, land_f, _ = full_match_kick(v)
    # the ballistic flight with the league's linear air drag k
    k, vh = BALL.air_drag, math.hypot(*v[:2])
    t = 2.0 * v[2] / G
    for _ in range(50):  # Newton on the landing time
        z = (v[2] + G / k) * (1 - math.exp(-k * t)) / k - G * t / k
        t -= z / ((v[2] + G / k) * math.exp(-k * t) - G / k)
    reach = vh * (1 - math.exp(-k * t)) / k
    # the semi-implicit 10 ms flight lands up to one step of travel early (its apex is v_z dt / 2 lower)
    assert reach - vh * BULLET_DT - 0.01 < math.dist(START, land_f) < reach + 0.01
    assert math.dist(land_b, land_f) < 0.01  # both engines: the same flight


@pytest.mark.parametrize("name", LOFTED)
def test_lofted_kick_rests_at_the_same_spot_in_both_engines(scene, name):
    kick, distance = KICKS_COMPARED[name]
    v, _ = kick_velocity(DIRECTION, distance, kick, BALL, None)
    end_b, _, _ = bullet_kick(scene, v)
    end_f, _, _ = full_match_kick(v)
    # flight, bounces with spin and friction, low hops and the roll: one BallModel.step in both
    assert math.dist(end_b, end_f) < 0.02
    assert math.dist(START, end_f) > distance  # a lofted kick carries further than its ground roll


# -- rolling ----------------------------------------------------------------------------------------
@pytest.mark.parametrize("speed", [5.0, 10.0])
def test_ball_rolls_the_models_distance(speed):
    sim = make_sim()
    set_ball(sim, -5.0, 1.0, v=(speed * 0.8, speed * 0.6, 0.0))
    cycles = 0
    while not ball_at_rest(sim.state) and cycles < 1000:
        ball_cycle(sim)
        cycles += 1
    s = sim.state
    d = math.hypot(s.bx[0] + 5.0, s.by[0] - 1.0)
    # short of the continuous model by the semi-implicit 10 ms steps' v0 dt / 2 and the last ~3 cm
    # it rolls below rest_speed
    assert BALL.roll_distance(speed) - speed * DT / 4 - 0.04 < d <= BALL.roll_distance(speed) + 1e-3
    assert math.atan2(s.by[0] - 1.0, s.bx[0] + 5.0) == pytest.approx(math.atan2(0.6, 0.8))
    assert s.bz[0] == R and cycles * DT == pytest.approx(6.0, abs=1.5)  # about 6 s (rest_speed 3 cm/s)


def test_slow_ball_stops_and_a_faster_one_rolls_on():
    sim = make_sim(2)
    set_ball(sim, 0.0, 0.0, v=(0.5 * BALL.rest_speed, 0.0, 0.0), w=0)
    set_ball(sim, 0.0, 0.0, v=(2.0 * BALL.rest_speed, 0.0, 0.0), w=1)
    fly_and_roll(sim)
    s = sim.state
    assert s.bvx[0] == 0.0 and s.bx[0] < 1e-3
    assert s.bvx[1] > BALL.rest_speed


# -- bouncing ---------------------------------------------------------------------------------------
def drop_apexes(height: float, cycles: int = 200, ball: BallModel = BALL) -> list[float]:
    sim = make_sim()
    set_ball(sim, 0.0, 0.0, z=R + height)
    s, apexes, top, rising, fp = sim.state, [], 0.0, False, ball_params(ball)
    for _ in range(cycles):
        z0 = float(s.bz[0])
        fly_and_roll(sim, fp)
        if s.bz[0] > z0:
            rising, top = True, float(s.bz[0])
        elif rising:
            apexes.append(top - R)
            rising = False
    return apexes


def test_dropped_ball_bounces_with_the_leagues_restitution():
    vacuum = drop_apexes(1.0, ball=BallModel(air_drag=0.0))
    # the landing is solved at its moment with restitution e: e^2 of the drop height, less what the
    # semi-implicit 10 ms flight loses (about v dt / 2 of height each way: 4.5 cm at 4.4 m/s)
    assert E * E - 0.05 < vacuum[0] < E * E
    assert vacuum[1] / vacuum[0] == pytest.approx(E * E, abs=0.05)
    apexes = drop_apexes(1.0)
    # closed form with linear drag k: fall from rest, rebound at e times the impact speed, rise
    k = BALL.air_drag
    t = math.sqrt(2.0 / G)
    for _ in range(50):  # Newton on the fall time
        fallen = (G / k) * (t - (1 - math.exp(-k * t)) / k)
        t -= (fallen - 1.0) / ((G / k) * (1 - math.exp(-k * t)))
    v0 = E * (G / k) * (1 - math.exp(-k * t))
    t_up = math.log1p(k * v0 / G) / k
    apex = (v0 + G / k) * (1 - math.exp(-k * t_up)) / k - G * t_up / k
    assert 0.45 < apex < E * E  # the drag (0.385 /s) takes a fifth of it
    # less the semi-implicit steps' loss, as in a vacuum
    assert apex - 0.05 < apexes[0] < apex
    assert 0.45 < apexes[1] / apexes[0] < E * E
    assert 3 <= len(apexes) < 15  # and the bounces die out


def test_slow_landing_does_not_bounce():
    drop = 0.005  # lands at sqrt(2 g 5 mm) = 0.31 m/s, below bounce_speed
    assert math.sqrt(2 * G * drop) < BALL.bounce_speed
    assert drop_apexes(drop, 50) == []
    sim = make_sim(2)
    set_ball(sim, 0.0, 0.0, z=R + drop, w=0)
    set_ball(sim, 0.0, 0.0, z=R + 0.01, v=(0.0, 0.0, -1.2 * BALL.bounce_speed), w=1)  # a faster one does
    heights = []
    for _ in range(10):
        fly_and_roll(sim)
        heights.append(sim.state.bz.copy())
    heights = np.array(heights)
    assert heights[-1, 0] == R and sim.state.bvz[0] == 0.0
    assert heights[:, 1].max() > R + 0.005


# -- goal frames ------------------------------------------------------------------------------------
HALF_GOAL = ROBOCUP_3D.half_goal
GOAL_X = ROBOCUP_3D.half_length
FRAME_REACH = ROBOCUP_3D.post_radius + R


def roll_at_the_goal(sim, cycles):
    """Cycles of the ball; returns (vx before, vx after) of the first cycle whose x velocity turned."""
    s, turn = sim.state, None
    for _ in range(cycles):
        vx, speed = float(s.bvx[0]), math.hypot(s.bvx[0], s.bvy[0])
        ball_cycle(sim)
        if turn is None and vx > 0 and s.bvx[0] < 0:
            turn = (vx, speed, float(s.bvx[0]))
    return turn


def test_ball_bounces_back_off_the_post():
    sim = make_sim()
    v = 4.0  # 8 cm per cycle: it cannot step past the post's near half (9.2 cm)
    set_ball(sim, GOAL_X - 2.0, HALF_GOAL, v=(v, 0.0, 0.0))
    turn = roll_at_the_goal(sim, 100)
    assert turn is not None, "the ball missed the post"
    vx_in, speed, vx_out = turn
    # head on: the rolling cycle's speed, reflected with the restitution
    assert vx_out == pytest.approx(-E * vx_in * BALL.roll_factor(speed, DT), rel=1e-9)
    assert sim.state.by[0] == pytest.approx(HALF_GOAL)
    assert sim.state.bx[0] < GOAL_X - 1.0  # back into the field


@pytest.mark.parametrize("speed", [10.0, 15.0])
def test_fast_ball_does_not_pass_through_the_post(speed):
    passed = []
    for phase in np.linspace(0.0, 1.0, 8, endpoint=False):
        sim = make_sim()
        set_ball(sim, GOAL_X - 2.0 + phase * speed * DT, HALF_GOAL, v=(speed, 0.0, 0.0))
        roll_at_the_goal(sim, 30)
        passed.append(sim.state.bx[0] > GOAL_X)
    assert not any(passed)


def test_ball_bounces_off_the_crossbar():
    sim = make_sim()
    v, t = 4.0, 0.1  # 0.4 m to the bar; thrown up just enough to meet it at its height
    set_ball(sim, GOAL_X - v * t, 0.3, z=ROBOCUP_3D.goal_height, v=(v, 0.0, G * t / 2))
    turn = roll_at_the_goal(sim, 30)
    assert turn is not None, "the ball missed the crossbar"
    assert turn[2] < -0.5 * E * v
    assert sim.state.bx[0] < GOAL_X


@pytest.mark.parametrize("y, z, vz", [(0.5, R, 0.0), (-0.9, R, 0.0), (0.0, 0.5, 1.0)])
def test_ball_between_the_posts_under_the_bar_goes_in(y, z, vz):
    sim = make_sim()
    set_ball(sim, GOAL_X - 1.5, y, z=z, v=(6.0, 0.0, vz))
    assert roll_at_the_goal(sim, 30) is None
    assert sim.state.bx[0] > GOAL_X + R and sim.state.bvx[0] > 0


# -- players ----------------------------------------------------------------------------------------
@pytest.mark.parametrize("player, level", [(KICKER, "medium"), (20, "strong")])
def test_walk_reaches_the_run_speed_within_the_acceleration(player, level):
    spec = LEVELS[level].player_spec(NAO)
    sim = make_sim()
    s, it = sim.state, idle(sim)
    s.x[player, 0], s.y[player, 0] = -10.0, 3.0
    it.tx[player, 0], it.ty[player, 0], it.speed[player, 0] = 10.0, 3.0, spec.run_speed
    speeds = []
    for _ in range(150):
        cycle(sim)
        speeds.append(math.hypot(s.vx[player, 0], s.vy[player, 0]))
    speeds = np.array(speeds)
    assert speeds.max() <= spec.run_speed + 1e-9
    assert speeds.max() > 0.99 * spec.run_speed
    assert np.abs(np.diff(speeds, prepend=0.0)).max() <= spec.acceleration * DT + 1e-9
    # the time to top speed is the acceleration's
    assert np.argmax(speeds > 0.99 * spec.run_speed) * DT == pytest.approx(spec.run_speed / spec.acceleration, abs=0.05)


@pytest.mark.parametrize("level, failure_draw, stays_down", [("strong", 0.0, False), ("medium", 0.0, True)])
def test_fallen_player_lies_still_then_gets_up(level, failure_draw, stays_down):
    cfg = FullMatchConfig(controlled=(), team=level, opponent=level)
    sim, s, it, p = one_player(0.0, 3.0, cfg=cfg)
    get_up = NAO.get_up_time
    s.down[p, 0] = get_up
    it.tx[p, 0], it.ty[p, 0], it.speed[p, 0] = 5.0, 3.0, 1.0
    draws = planned_draws(1)
    draws[0, p] = failure_draw  # get_up_failure 0 (strong): an attempt never fails
    n_down = round(get_up / DT)
    for _ in range(n_down - 1):
        cycle(sim, draws)
        assert s.down[p, 0] > 0 and (s.x[p, 0], s.y[p, 0], s.vx[p, 0], s.vy[p, 0]) == (0.0, 3.0, 0.0, 0.0)
    cycle(sim, draws)
    cycle(sim, draws)
    if stays_down:  # a failed attempt (draw below get_up_failure) lies another get-up time
        assert s.down[p, 0] == pytest.approx(get_up - DT, abs=DT)
        assert s.x[p, 0] == 0.0
    else:
        assert s.down[p, 0] == 0.0
        for _ in range(10):
            cycle(sim, draws)
        assert s.x[p, 0] > 0.01


def test_overlapping_players_are_pushed_apart():
    sim = make_sim()
    s = sim.state
    s.x[5, 0], s.y[5, 0], s.x[16, 0], s.y[16, 0] = 1.0, 2.0, 1.06, 2.08  # 10 cm apart
    idle(sim)
    cycle(sim)
    d = math.hypot(s.x[5, 0] - s.x[16, 0], s.y[5, 0] - s.y[16, 0])
    assert d == pytest.approx(2 * CFG.body_radius, abs=1e-6)
    assert ((s.x[5, 0] + s.x[16, 0]) / 2, (s.y[5, 0] + s.y[16, 0]) / 2) == pytest.approx((1.03, 2.04))  # symmetric
    assert (s.y[16, 0] - s.y[5, 0]) / (s.x[16, 0] - s.x[5, 0]) == pytest.approx(0.08 / 0.06)  # along the line
    assert s.down[5, 0] == 0.0 and s.down[16, 0] == 0.0  # no random falls with uniform draws of 1


def test_player_walking_into_the_ball_pushes_it():
    sim, s, it, p = one_player(-0.5, 0.0)
    v = float(sim.params.pp[p, PP_WALK])
    s.vx[p, 0] = v
    it.direct[p, 0], it.forward[p, 0] = 1.0, v  # walk straight on at the walk speed
    for _ in range(50):
        _, _, toucher = cycle(sim)
        if toucher[0] >= 0:
            break
    else:
        raise AssertionError("the player never touched the ball")
    assert toucher[0] == p
    # a body much heavier than the ball: it leaves at (1 + e) times the player's speed along the normal
    assert s.bvx[0] == pytest.approx((1 + E) * v, rel=1e-9) and s.bvy[0] == 0.0
    assert s.bx[0] - s.x[p, 0] == pytest.approx(CFG.body_radius + R, abs=1e-9)  # on the body's surface
    for _ in range(10):
        cycle(sim)
    assert s.bx[0] - s.x[p, 0] > CFG.body_radius + R + 0.05  # and it rolls on ahead


# -- kicks ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("kind, spec", [(1, SHORT_KICK), (2, LONG_KICK), (3, CONTROLLED_KICK)])
def test_kick_sets_up_then_launches_the_planned_ball(kind, spec):
    sim, s, it, p = one_player(-0.3, 0.0)  # the ball (at the centre) within reach
    it.kick[p, 0], it.kick_dir[p, 0], it.kick_dist[p, 0] = float(kind), 0.4, 7.0
    setup = spec.setup_time * LEVELS["medium"].kick_setup
    kicker, _, toucher = cycle(sim)
    assert s.kick_left[p, 0] == pytest.approx(setup)  # the setup started; it runs down from the next cycle
    assert s.kick_kind[p, 0] == kind and kicker[0] == -1 and toucher[0] == -1
    it.kick[p, 0] = 0.0  # the setup goes on without the intent
    cycles = 1
    while True:
        kicker, vel, toucher = cycle(sim)
        cycles += 1
        if kicker[0] >= 0:
            break
        assert s.bvx[0] == 0.0 and s.bx[0] == 0.0, "the ball left before the setup ended"
        assert cycles < 200
    # the rule book's setup: the kick meets the ball in the first cycle that begins setup s after
    # the one it started in (the corner kick's timing)
    assert cycles == round(setup / DT) + 1
    assert kicker[0] == p and toucher[0] == p  # the kick is the kicker's touch
    planned, _ = kick_velocity(0.4, 7.0, spec, BALL, None)
    assert [float(c[0]) for c in vel] == pytest.approx(planned, rel=1e-12)
    assert s.kick_left[p, 0] == 0.0 and s.kick_kind[p, 0] == 0.0
    # then it moved one cycle: two 10 ms steps of the shared ball model
    z, (vx, vy, vz), w = R, planned, (0.0, 0.0, 0.0)
    for _ in range(2):
        vx, vy, vz, *w, z, _ = BALL.step(z, vx, vy, vz, *w, DT / 2)
    assert (s.bvx[0], s.bvy[0], s.bvz[0]) == pytest.approx((vx, vy, vz), rel=1e-9)
    assert (s.bz[0] > R) == (kind != 1)  # a lofted kick is in the air


def test_no_kick_starts_with_the_ball_out_of_reach():
    sim, s, it, p = one_player(-0.4, 0.0)
    assert sim.params.fp[F_REACH] < 0.4
    it.kick[p, 0], it.kick_dist[p, 0] = 1.0, 5.0
    for _ in range(60):
        kicker, _, _ = cycle(sim)
        assert kicker[0] == -1 and s.kick_left[p, 0] == 0.0
    assert s.bvx[0] == 0.0


def test_kick_misses_a_ball_that_left_during_the_setup():
    sim, s, it, p = one_player(-0.3, 0.0)
    it.kick[p, 0], it.kick_dist[p, 0] = 1.0, 5.0
    cycle(sim)
    it.kick[p, 0] = 0.0
    s.bvy[0] = 2.0  # someone else plays the ball away
    for _ in range(40):
        kicker, _, _ = cycle(sim)
        assert kicker[0] == -1
    assert s.kick_left[p, 0] == 0.0 and s.bvx[0] == 0.0


def test_no_kick_with_the_ball_behind_the_player():
    sim, s, it, p = one_player(-0.3, 0.0, math.pi)  # facing away from the ball
    it.kick[p, 0], it.kick_dist[p, 0] = 1.0, 5.0
    cycle(sim)
    assert s.kick_left[p, 0] == 0.0


# -- dribbling --------------------------------------------------------------------------------------
def test_dribbler_keeps_the_ball_at_its_feet():
    sim, s, it, p = one_player(-0.22, 0.0)
    walk = float(sim.params.pp[p, PP_WALK])
    it.tx[p, 0], it.ty[p, 0], it.th[p, 0], it.speed[p, 0], it.dribble[p, 0] = 20.0, 0.0, 0.0, walk, 1.0
    gaps, speeds, touchers = [], [], []
    for _ in range(150):  # 3 s
        _, _, toucher = cycle(sim)
        gaps.append(math.hypot(s.bx[0] - s.x[p, 0], s.by[0] - s.y[p, 0]))
        speeds.append(math.hypot(s.vx[p, 0], s.vy[p, 0]))
        touchers.append(int(toucher[0]))
    assert max(gaps) < 0.5 and s.bx[0] > s.x[p, 0]  # in front of it, all along
    # the walk command is scaled by dribble_speed: at most that fraction of the commanded walk speed
    assert max(speeds) <= CFG.dribble_speed * walk + 1e-9
    assert max(speeds) > 0.95 * CFG.dribble_speed * walk
    assert s.x[p, 0] > 0.5 * CFG.dribble_speed * walk * 3.0  # it got somewhere
    assert set(touchers) == {p}  # carrying is touching, every cycle


def test_ball_out_of_the_dribblers_reach_is_not_carried():
    sim, s, it, p = one_player(-0.6, 0.0)
    it.dribble[p, 0] = 1.0
    _, _, toucher = cycle(sim)
    assert toucher[0] == -1 and s.bvx[0] == 0.0


# -- batched worlds -------------------------------------------------------------------------------
def scenario(sim, w):
    """A busy world: a kick under way, a dribble, a collision, a runner, a lofted ball later."""
    park(sim, w)
    s = sim.state
    s.x[KICKER, w], s.y[KICKER, w] = -0.3, 0.0
    s.x[3, w], s.y[3, w], s.x[14, w], s.y[14, w] = 2.0, 2.0, 2.1, 2.05
    s.x[7, w], s.y[7, w], s.h[7, w] = -5.0, -4.0, 0.5
    s.down[18, w] = 0.7


def scenario_intents(it, w):
    it.kick[KICKER, w], it.kick_dir[KICKER, w], it.kick_dist[KICKER, w] = 2.0, 0.2, 9.0
    it.tx[7, w], it.ty[7, w], it.speed[7, w] = 6.0, -3.0, 1.0
    it.tx[3, w], it.ty[3, w] = 3.0, 3.0
    it.tx[14, w], it.ty[14, w], it.speed[14, w] = 1.0, 1.0, 1.5


WORLD_ARRAYS = ("players", "intents", "ball", "match", "rng")
SEED = 7


def compiled_cycle(sim: FullMatchSimulation) -> None:
    """One cycle of every world after the decisions (physics and referee, draws from each world's
    stream) through the compiled loop ``cycle.move_range``, with the argument types the simulation's
    set-play path passes (its compiled code is shared)."""
    b = sim.num_worlds
    fp, ip, pp, kt, _ = sim.params.arrays()
    events = np.zeros((b, N_EVENTS), dtype=np.float32)
    C.move_range(sim.players, sim.intents, sim.ball, sim.match, sim.rng, sim.draws, sim.scratch, events, fp, ip, pp,
                 kt, np.zeros((b, 0, 1)), False, sim.trace, np.zeros(b), 0, b)  # fmt: skip


def batch(num_worlds, target):
    """``num_worlds`` worlds in play (mid-half, the ball free), world ``target`` the busy scenario, the
    others players scattered at random and the ball on its way, each world's stream seeded afresh."""
    rng = np.random.default_rng(SEED)
    sim = make_sim(num_worlds)
    s = sim.state
    s.mode[:], s.mode_time[:], s.first_kick_off[:] = PLAY_ON, 5.0, 1.0
    s.time[:], s.play_cycles[:] = 100.0, 5000
    for w in range(num_worlds):
        if w != target:  # other worlds: players scattered at random, the ball on its way
            s.x[:, w], s.y[:, w] = rng.uniform(-14, 14, NUM_PLAYERS), rng.uniform(-9, 9, NUM_PLAYERS)
            set_ball(sim, *rng.uniform(-5, 5, 2), z=0.3, v=tuple(rng.uniform(-4, 4, 3)), w=w)
    scenario(sim, target)
    it = idle(sim)
    for w in range(num_worlds):
        if w != target:
            it.tx[:, w] = rng.uniform(-14, 14, NUM_PLAYERS)
            it.ty[:, w] = rng.uniform(-9, 9, NUM_PLAYERS)
            it.speed[:, w] = 1.0
            it.kick[:, w] = 1.0
            it.kick_dist[:, w] = 6.0
    scenario_intents(it, target)
    sim.seed(SEED)
    return sim


def alone(sim: FullMatchSimulation, w: int) -> FullMatchSimulation:
    """World ``w`` of ``sim`` (its state and random stream) as a simulation of one world."""
    one = FullMatchSimulation(sim.cfg, 1)
    for name in WORLD_ARRAYS:
        getattr(one, name)[0] = getattr(sim, name)[w]
    return one


def test_a_world_moves_the_same_in_any_batch():
    """Four worlds stepped together by the compiled loop: each ends exactly as when stepped alone
    (from the same state and random stream), cycle by cycle, the busy one's touches included."""
    num_worlds, target, cycles = 4, 2, 120
    sim = batch(num_worlds, target)
    singles = [alone(sim, w) for w in range(num_worlds)]
    touch_batched, touch_alone = [], []
    for _ in range(cycles):
        compiled_cycle(sim)
        for one in singles:
            compiled_cycle(one)
        touch_batched.append(int(sim.match[target, M_LAST_PLAYER]))
        touch_alone.append(int(singles[target].match[0, M_LAST_PLAYER]))
        for w, one in enumerate(singles):
            for name in WORLD_ARRAYS:
                np.testing.assert_array_equal(getattr(sim, name)[w], getattr(one, name)[0], err_msg=f"{name} {w}")
    assert KICKER in touch_alone  # the scenario does something: the kick fired
    assert sim.match[target, M_PASSES_LEFT] >= 1.0
    assert touch_alone == touch_batched
    batched, single = sim.state.world(target), singles[target].state.world(0)
    for name in ("x", "y", "h", "vx", "vy", "down", "kick_left", "bx", "by", "bz", "bvx", "bvy", "bvz", "bwx", "bwy"):
        np.testing.assert_array_equal(batched[name], single[name], err_msg=name)
