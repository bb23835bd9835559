"""The corner kick's physics: the league's ball model, posts, net, players, skills and rules."""

from __future__ import annotations

import math

import numpy as np
import pytest
from corner_kick_helpers import crosser_at_the_ball

from soccerzoo.envs.corner_kick.scene import BulletScene
from soccerzoo.envs.engine.ball import ROBOCUP_BALL, BallModel
from soccerzoo.envs.engine.geometry import ROBOCUP_3D
from soccerzoo.envs.engine.humanoid import FACE_DISTANCE, advance_player, walk_to_command
from soccerzoo.envs.engine.league import corner_spot, in_penalty_area, is_goal
from soccerzoo.envs.engine.skills import NAO, SHORT_KICK, kick_velocity

R = ROBOCUP_BALL.radius


@pytest.fixture(scope="module")
def scene():
    s = BulletScene(ROBOCUP_3D, ROBOCUP_BALL, NAO, 2, 0.01)
    yield s
    s.close()


def run_until_rest(scene, limit=3000, step=None):
    step = step or scene.substep
    for _ in range(limit):
        step()
        s = scene.ball_state
        if s[3] ** 2 + s[4] ** 2 + s[5] ** 2 < 1e-12 and scene.ball_grounded():
            return
    raise AssertionError("the ball did not come to rest")


def test_league_numbers():
    assert corner_spot(ROBOCUP_3D, R, side=1.0) == pytest.approx((14.958, 5.483))
    assert corner_spot(ROBOCUP_3D, R, side=-1.0) == pytest.approx((14.958, -5.483))
    assert is_goal(15.05, 0.5, 0.3, ROBOCUP_3D, R)
    assert not is_goal(15.03, 0.5, 0.3, ROBOCUP_3D, R)  # not all of the ball over the line
    assert not is_goal(15.05, 1.06, 0.3, ROBOCUP_3D, R) and not is_goal(15.05, 0.0, 0.81, ROBOCUP_3D, R)
    assert in_penalty_area(13.5, 2.9, ROBOCUP_3D) and not in_penalty_area(13.0, 0.0, ROBOCUP_3D)


@pytest.mark.parametrize("v0, expected", [(3, 2.96), (5, 4.88), (8, 7.70), (10, 9.53), (15, 13.98)])
def test_rolling_model_matches_the_league_figures(v0, expected):
    assert ROBOCUP_BALL.roll_distance(v0) == pytest.approx(expected, abs=0.01)
    assert ROBOCUP_BALL.launch_speed(ROBOCUP_BALL.roll_distance(v0)) == pytest.approx(v0)


def test_roll_factor_is_the_exact_solution():
    m = BallModel()
    v, dt = 7.0, 1e-4
    for _ in range(10000):  # one second of fine Euler steps
        v -= (m.roll_linear * v + m.roll_quadratic * v * v) * dt
    assert 7.0 * m.roll_factor(7.0, 1.0) == pytest.approx(v, rel=1e-3)


@pytest.mark.parametrize("speed", [3.0, 8.0, 14.0])
def test_ball_in_pybullet_rolls_as_the_model_says(scene, speed):
    scene.reset((0.0, 0.0, R))
    scene.kick_ball((speed, 0.0, 0.0))
    run_until_rest(scene)
    # within 1% (10 ms steps) and the last few centimetres (the ball stops below rest_speed)
    assert scene.ball_state[0] == pytest.approx(ROBOCUP_BALL.roll_distance(speed), rel=0.01, abs=0.05)
    assert abs(scene.ball_state[1]) < 1e-6 and scene.ball_state[2] == pytest.approx(R, abs=1e-3)


def test_ground_kicks_roll_and_lofted_kicks_skid(scene):
    scene.reset((0.0, 0.0, R))
    scene.kick_ball((6.0, 0.0, 0.0))
    assert scene.ball_state[6:9] == pytest.approx([0.0, 6.0 / R, 0.0])  # rolling from the start
    scene.kick_ball((6.0, 0.0, 2.0))
    assert scene.ball_state[6:9] == [0.0, 0.0, 0.0]
    for _ in range(60):  # in the air, then a landing that slows it
        scene.substep()
    assert scene.ball_state[3] < 6.0 * ROBOCUP_BALL.air_factor(0.6) - 0.3


def test_landing_is_solved_at_the_moment_of_contact():
    m, g = ROBOCUP_BALL, ROBOCUP_BALL.gravity
    z, vz, vx, vy, wx, wy = m.land(R + 0.1, 0.0, 2.0, 0.0, 0.0, 2.0 / R, 0.2)  # rolling spin: no skid
    t = math.sqrt(2 * 0.1 / g)  # it touches down after 0.143 s of the 0.2 s step
    up = m.restitution * g * t
    rest = 0.2 - t
    assert z == pytest.approx(R + up * rest - g * rest * rest / 2)
    assert vz == pytest.approx(up - g * rest)
    assert (vx, vy) == pytest.approx((2.0, 0.0))
    z, vz, vx, *_ = m.land(R + 0.005, -0.2, 2.0, 0.0, 0.0, 0.0, 0.01)  # slow, and skidding
    assert (z, vz) == (R, 0.0)  # lands for good
    assert 2.0 * 5 / 7 - 1e-9 <= vx < 2.0  # friction works against the skid, at most to rolling


def test_free_rolling_shortcut_matches_pybullet(scene):
    ends = []
    for step in (scene.substep, scene.roll):
        scene.reset((-5.0, -3.0, R))
        scene.kick_ball((10.0, 7.3, 0.0))  # a 12 m roll
        run_until_rest(scene, step=step)
        ends.append(scene.ball_state[:2])
    assert math.hypot(ends[0][0] + 5.0, ends[0][1] + 3.0) > 11.5
    assert math.hypot(ends[0][0] - ends[1][0], ends[0][1] - ends[1][1]) < 5e-3


def test_ball_bounces_off_the_post(scene):
    scene.reset((12.0, ROBOCUP_3D.half_goal, R))  # straight at the left post
    scene.kick_ball((10.0, 0.0, 0.0))
    for _ in range(100):
        v_in = scene.ball_state[3]
        scene.substep()
        if scene.ball_touches_static("post_left"):
            break
    else:
        raise AssertionError("the ball missed the post")
    for _ in range(3):
        scene.substep()
    # straight back into the field with the league's bounce (0.8)
    assert scene.ball_state[3] == pytest.approx(-ROBOCUP_BALL.restitution * v_in, rel=0.1)
    for _ in range(100):
        scene.substep()
    assert scene.ball_state[0] < 14.0


def test_ball_bounces_off_the_crossbar(scene):
    scene.reset((14.4, 0.0, 0.83))
    scene.kick_ball((8.0, 0.0, 0.0))
    for _ in range(40):
        scene.substep()
        if scene.ball_touches_static("crossbar"):
            break
    else:
        raise AssertionError("the ball missed the crossbar")
    for _ in range(5):
        scene.substep()
    assert scene.ball_state[3] < 0.0


@pytest.mark.parametrize("velocity", [(15.0, 0.0, 0.0), (12.0, 3.0, 2.0), (9.0, -2.0, 1.5)])
def test_ball_in_the_net_stays_in(scene, velocity):
    scene.reset((12.5, 0.0, R))
    scene.kick_ball(velocity)
    for _ in range(400):  # four seconds
        scene.substep()
    x, y, z = scene.ball_state[:3]
    assert 15.0 + R < x < 15.0 + ROBOCUP_3D.goal_depth, (x, y, z)
    assert abs(y) < ROBOCUP_3D.half_goal + ROBOCUP_3D.post_radius and z < ROBOCUP_3D.goal_height


@pytest.mark.parametrize("air_drag, ratio", [(0.0, 0.64), (ROBOCUP_BALL.air_drag, None)])
def test_dropped_ball_bounces_with_the_leagues_restitution(air_drag, ratio):
    scene = BulletScene(ROBOCUP_3D, BallModel(air_drag=air_drag), NAO, 1, 0.01)
    scene.reset((0.0, 0.0, 1.0 + R))
    peaks, rising, top = [], False, 1.0
    for _ in range(400):
        z_before = scene.ball_state[2]
        scene.substep()
        z = scene.ball_state[2]
        if z > z_before:
            rising, top = True, max(top if rising else 0.0, z)
        elif rising:
            peaks.append(top - R)
            rising, top = False, 0.0
    scene.close()
    assert len(peaks) >= 2
    if ratio is not None:
        # in vacuum the bounce height ratio is the restitution squared; the 10 ms flight steps
        # lose a little height on the way up (0.61 measured), and never gain any
        assert ratio - 0.05 <= peaks[0] <= ratio
        assert ratio - 0.05 <= peaks[1] / peaks[0] <= ratio
    else:  # air drag takes a little more
        assert 0.45 < peaks[0] < 0.64
    assert len(peaks) < 12  # and the bounces die out: the ball lands for good


@pytest.mark.parametrize("height", [0.005, 0.02, 0.3])
def test_a_dropped_ball_settles(scene, height):
    scene.reset((0.0, 0.0, R + height))
    for _ in range(150):  # 1.5 s
        scene.substep()
    assert scene.ball_state[2] == pytest.approx(R, abs=1e-3) and scene.ball_state[5] == 0.0
    assert scene.ball_grounded()


def test_a_player_falling_on_the_ball_does_not_bury_it():
    env, c = crosser_at_the_ball(0.3)
    sim = env._sim
    sim._fall(c, c.h, "test")  # falls forward, onto the ball
    for _ in range(30):
        env.step({a: np.zeros(5) for a in env.agents})
        assert sim.ball[2] >= R - 1e-3


def test_player_walking_into_the_ball_pushes_it(scene):
    scene.reset((1.0, 0.0, R))
    q = (0.0, 0.0, 0.0, 1.0)
    x, v = 0.5, 0.7
    for _ in range(100):
        x += v * scene.dt
        scene.place_player(0, x, 0.0, NAO.height / 2, q, v, 0.0, 0.0)
        scene.substep()
    # a body much heavier than the ball: it leaves at about (1 + e) times the walking speed
    assert scene.ball_state[0] > x + NAO.depth / 2
    assert 0.5 < scene.ball_state[3] < (1 + ROBOCUP_BALL.restitution) * v + 0.05
    scene.park_player(0)


GAIT = (NAO.run_speed, NAO.back_speed, NAO.side_speed, NAO.acceleration, NAO.turn_rate)


def test_walk_respects_speed_acceleration_and_reaches_the_spot():
    x = y = h = vx = vy = 0.0
    top, dv_max = 0.0, 0.0
    for _ in range(400):
        f, s, w = walk_to_command(x, y, h, 4.0, 2.0, 1.0, NAO.run_speed, NAO.acceleration, NAO.turn_rate,
                                  FACE_DISTANCE)  # fmt: skip
        pvx, pvy = vx, vy
        x, y, h, vx, vy = advance_player(x, y, h, vx, vy, f, s, w, *GAIT, 0.02)
        top = max(top, math.hypot(vx, vy))
        dv_max = max(dv_max, math.hypot(vx - pvx, vy - pvy))
    assert top <= NAO.run_speed + 1e-9
    assert dv_max <= NAO.acceleration * 0.02 + 1e-9
    assert math.hypot(x - 4.0, y - 2.0) < 0.02 and abs(h - 1.0) < 0.02
    # sideways and backward steps are slower than forward ones
    *_, vx, vy = advance_player(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 5.0, 0.0, *GAIT, 10.0)
    assert math.hypot(vx, vy) == pytest.approx(NAO.side_speed)


def test_kick_error_grows_with_distance():
    rng = np.random.default_rng(0)
    planned, _ = kick_velocity(0.3, 6.0, SHORT_KICK, ROBOCUP_BALL, None)
    assert ROBOCUP_BALL.roll_distance(math.hypot(*planned[:2])) == pytest.approx(6.0)
    assert math.atan2(planned[1], planned[0]) == pytest.approx(0.3)
    misses = {}
    for d in (4.0, 12.0):
        ends = []
        for _ in range(2000):
            v, _ = kick_velocity(0.0, d, SHORT_KICK, ROBOCUP_BALL, rng)
            ends.append(ROBOCUP_BALL.rest_point(0.0, 0.0, v[0], v[1]))
        ends = np.array(ends)
        misses[d] = np.hypot(ends[:, 0] - d, ends[:, 1]).mean()
    assert misses[12.0] > 2.5 * misses[4.0]
    v, summary = kick_velocity(0.0, 30.0, SHORT_KICK, ROBOCUP_BALL, None)
    assert summary["planned_distance"] == SHORT_KICK.max_distance  # the skill's range caps it
