"""Rewards (the seed's Eqs. 1-4 with rSoccer's constants) and observations (Table I, rSoccer's)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from soccerzoo.envs import vsss_v0
from soccerzoo.envs.vsss.config import RewardWeights
from soccerzoo.envs.vsss.observations import EGO

SIM = vsss_v0.VSSSParallelEnv().simulation


def potential(x, y):
    return SIM.ball_potential(x, y)


def test_ball_potential_landmarks():
    # rSoccer's potential: -0.5 at the centre, 0 at the attacked goal line, -1 at the own one
    assert potential(0.0, 0.0) == pytest.approx(-0.5)
    assert potential(0.75, 0.0) == pytest.approx(0.0)
    assert potential(-0.75, 0.0) == pytest.approx(-1.0)
    assert potential(0.3, 0.2) > potential(0.0, 0.2) > potential(-0.3, 0.2)
    assert potential(0.3, 0.0) > potential(0.3, 0.4)  # off-centre counts as further away
    for x, y in [(0.2, 0.1), (-0.6, 0.5), (0.74, -0.3)]:
        assert potential(-x, -y) == pytest.approx(-1.0 - potential(x, y))  # yellow's potential


def place(env, robot=None, ball=None, ball_v=(0.0, 0.0)):
    s = env.unwrapped._sim.state
    if robot is not None:
        x, y, h = robot
        s.rx[0, 0], s.ry[0, 0] = x, y
        s.hc[0, 0], s.hs[0, 0] = math.cos(h), math.sin(h)
    if ball is not None:
        s.bx[0], s.by[0] = ball
        s.bvx[0], s.bvy[0] = ball_v
        s.potential = env.unwrapped.simulation.ball_potential(s.bx[0], s.by[0])


def test_reward_is_the_weighted_sum_of_its_terms(rng):
    weights = {"ball_potential": 0.5, "move": 1.5, "energy": 1e-3, "goal": 3.0}
    env = vsss_v0.parallel_env(controlled=("blue_0", "yellow_1"), reward_weights=weights, difficulty=0.5)
    env.reset(seed=3)
    seen = set()
    for _ in range(2000):
        if not env.agents:
            env.reset()
        _, rewards, _, _, infos = env.step({a: rng.uniform(-1, 1, 2) for a in env.agents})
        for a, r in rewards.items():
            info = infos[a]
            total = info["ball_potential"] + info["move"] + info["energy"] + info["goal"]
            assert r == pytest.approx(total, rel=1e-6, abs=1e-7)  # float32 reward and terms
            assert abs(info["goal"]) in (0.0, 3.0)
            assert info["energy"] <= 0.0
            assert abs(info["move"]) <= 5 * 1.5 + 1e-9
            assert abs(info["ball_potential"]) <= 5 * 0.5 + 1e-9
            seen.update(k for k in ("ball_potential", "move", "energy") if info[k] != 0.0)
    assert seen == {"ball_potential", "move", "energy"}


def test_energy_term_is_the_commanded_wheel_speed():
    env = vsss_v0.parallel_env(difficulty=0.0)
    env.reset(seed=0)
    info = env.step({"blue_0": np.array([1.0, -0.5])})[4]["blue_0"]
    max_w = env.config.robot.max_wheel_angular_speed
    assert info["energy"] == pytest.approx(-RewardWeights().energy * 1.5 * max_w)
    assert -RewardWeights.rsoccer().energy * 2 * max_w == pytest.approx(-0.0184, abs=1e-4)  # rSoccer's minimum


def test_move_and_potential_terms_reward_going_for_the_ball_and_pushing_it_forward():
    env = vsss_v0.parallel_env(difficulty=0.0)
    env.reset(seed=0)
    place(env, robot=(-0.4, 0.3, 0.0), ball=(0.0, -0.3))
    s = env.unwrapped._sim.state
    # the robot drives at full speed, straight at the ball: move is positive
    s.hc[0, 0], s.hs[0, 0] = 0.4 / 0.72111, -0.6 / 0.72111
    s.wl[0, 0] = s.wr[0, 0] = env.config.robot.max_wheel_speed
    info = env.step({"blue_0": np.ones(2)})[4]["blue_0"]
    assert info["move"] == pytest.approx(RewardWeights().move * env.config.robot.max_wheel_speed / 0.4, rel=0.01)
    # a ball rolling toward yellow's goal pays blue; the same ball pays yellow's agent negatively
    for agent, sign in (("blue_0", 1.0), ("yellow_0", -1.0)):
        e = vsss_v0.parallel_env(controlled=(agent,), difficulty=0.0)
        e.reset(seed=0)
        s = e.unwrapped._sim.state
        s.rx[:, 0] = [-0.6, -0.6, -0.6, 0.6, 0.6, 0.6]
        s.ry[:, 0] = [-0.5, 0.0, 0.5, -0.5, 0.0, 0.5]
        s.bx[0], s.by[0], s.bvx[0], s.bvy[0] = 0.0, 0.0, 1.0, 0.0
        s.potential = e.unwrapped.simulation.ball_potential(s.bx[0], s.by[0])
        info = e.step({agent: np.zeros(2)})[4][agent]
        assert sign * info["ball_potential"] > 0.5


@pytest.mark.parametrize("agent, expected", [("blue_0", 100.0), ("yellow_0", -100.0)])
def test_goal_rewards_and_terminates(agent, expected):
    env = vsss_v0.parallel_env(controlled=(agent,), difficulty=0.0)
    env.reset(seed=0)
    s = env.unwrapped._sim.state
    s.rx[:, 0] = [-0.6, -0.6, -0.6, 0.3, 0.3, 0.3]
    s.ry[:, 0] = [-0.5, 0.0, 0.5, -0.5, 0.1, 0.5]
    s.bx[0], s.by[0], s.bvx[0], s.bvy[0] = 0.74, 0.0, 1.0, 0.0  # crosses the line this step
    obs, rewards, term, trunc, infos = env.step({agent: np.zeros(2)})
    assert term[agent] and not trunc[agent]
    assert infos[agent]["goal"] == expected
    assert infos[agent]["scored"] == math.copysign(1.0, expected)
    assert env.agents == []


def test_observations_stay_in_their_spaces(rng):
    for obs_mode in ("egocentric", "rsoccer"):
        env = vsss_v0.parallel_env(obs=obs_mode, controlled=("blue_0", "yellow_2"))
        obs, _ = env.reset(seed=1)
        for _ in range(1500):
            if not env.agents:
                obs, _ = env.reset()
            for a, o in obs.items():
                assert env.observation_space(a).contains(o), (obs_mode, a, o)
            assert env.state_space.contains(env.state())
            obs = env.step({a: rng.uniform(-1, 1, 2) for a in env.agents})[0]


def test_egocentric_observation_decodes_to_the_true_geometry():
    env = vsss_v0.parallel_env(difficulty=0.0)
    env.reset(seed=0)
    place(env, robot=(-0.2, 0.1, math.pi / 2), ball=(0.1, 0.5))
    obs = env.unwrapped._sim.observe()[0, 0]
    diag = env.config.pitch.diagonal
    assert obs[EGO.index("ball_distance")] * diag == pytest.approx(0.5)
    # ball at (+0.3, +0.4) from a robot facing +y: ahead and to the right
    assert obs[EGO.index("ball_angle")] * math.pi == pytest.approx(math.atan2(-0.3, 0.4))
    assert obs[EGO.index("goal_distance")] * diag == pytest.approx(math.hypot(0.95, 0.1))
    assert obs[EGO.index("heading_sin")] == pytest.approx(1.0)
    assert obs[EGO.index("heading_cos")] == pytest.approx(0.0, abs=1e-12)


def test_yellow_sees_the_mirrored_world_exactly_as_blue():
    """Turn a world by pi and swap the teams: yellow_i must then see what blue_i saw."""
    rng = np.random.default_rng(5)
    names = ("blue_0", "blue_1", "blue_2", "yellow_0", "yellow_1", "yellow_2")
    for obs_mode in ("egocentric", "rsoccer"):
        a = vsss_v0.parallel_env(controlled=names, obs=obs_mode)
        b = vsss_v0.parallel_env(controlled=names, obs=obs_mode)
        a.reset(seed=7)
        b.reset(seed=7)
        sa, sb = a._sim.state, b._sim.state
        swap = [3, 4, 5, 0, 1, 2]
        for name in ("rx", "ry", "rvx", "rvy", "hc", "hs"):
            getattr(sb, name)[:, 0] = -getattr(sa, name)[swap, 0]
        sb.spin[:, 0] = sa.spin[swap, 0]
        for name in ("bx", "by", "bvx", "bvy"):
            getattr(sb, name)[0] = -getattr(sa, name)[0]
        sa.rvx[:, 0] = rng.uniform(-1, 1, 6)
        sb.rvx[:, 0] = -sa.rvx[swap, 0]
        oa, ob = a._sim.observe()[0], b._sim.observe()[0]
        np.testing.assert_allclose(oa[:3], ob[3:], atol=1e-12)
        np.testing.assert_allclose(oa[3:], ob[:3], atol=1e-12)


def test_state_layout():
    env = vsss_v0.parallel_env(difficulty=0.0)
    env.reset(seed=0)
    place(env, robot=(0.45, -0.27, 0.0), ball=(0.09, 0.18))
    state = env.state()
    assert state.dtype == np.float32 and state.shape == (47,)
    assert state[0] == pytest.approx(0.1) and state[1] == pytest.approx(0.2)
    assert state[4] == pytest.approx(0.5) and state[5] == pytest.approx(-0.3)
    assert state[-1] == 0.0
    env.step({"blue_0": np.zeros(2)})
    assert env.state()[-1] == pytest.approx(1 / 1200)
