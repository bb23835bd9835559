"""corner_kick_v0 as a PettingZoo environment: API, spaces, rewards, outcomes, reference policies."""

from __future__ import annotations

import collections
import math
import subprocess
import sys

import numpy as np
import pettingzoo
import pytest
from corner_kick_helpers import crosser_at_the_ball
from pettingzoo.test import api_test, parallel_api_test, parallel_seed_test, render_test, seed_test

import soccerzoo.envs  # noqa: F401  (registers the environments)
from soccerzoo.envs import corner_kick_v0
from soccerzoo.envs.corner_kick import OUTCOMES
from soccerzoo.envs.corner_kick.config import Regions
from soccerzoo.envs.corner_kick.observations import obs_size

# PettingZoo's API tests pass reset options no environment knows (corner_kick_v0 warns and goes
# on), advise names like "player_0" and note that the two agents' actions differ in size (2, 5)
pytestmark = [
    pytest.mark.filterwarnings("ignore:.*ignores reset options"),
    pytest.mark.filterwarnings("ignore:We recommend agents to be named"),
    pytest.mark.filterwarnings("ignore:Agents have different action space sizes"),
]


def play_outcome(env, *args, **kwargs) -> str:
    """The outcome of :func:`play`'s episode, by name (``env.details``; infos hold its code)."""
    play(env, *args, **kwargs)
    return env.details["kicker"]["outcome"]


def play(env, seed, policy="scripted", rng=None, options=None):
    obs, _ = env.reset(seed=seed, options=options)
    if policy == "scripted":
        actions = corner_kick_v0.scripted_actions(obs, env.config)
    else:
        actions = corner_kick_v0.random_actions(env, rng)
    return env.step(actions)


@pytest.mark.parametrize("kwargs", [{}, {"finish": "tap_in", "goalkeeper": True, "n_defenders": 4}])
def test_pettingzoo_parallel_api(kwargs):
    parallel_api_test(corner_kick_v0.parallel_env(**kwargs), num_cycles=20)


def test_pettingzoo_parallel_api_continuous():
    parallel_api_test(corner_kick_v0.parallel_env(mode="continuous", goalkeeper=True), num_cycles=200)


def test_pettingzoo_aec_api():
    api_test(corner_kick_v0.env(), num_cycles=20)


def test_pettingzoo_seed_tests():
    parallel_seed_test(lambda: corner_kick_v0.parallel_env(mode="continuous", goalkeeper=True), num_cycles=300)
    seed_test(lambda: corner_kick_v0.env(n_defenders=2), num_cycles=20)


def test_pettingzoo_render_test():
    render_test(lambda render_mode=None: corner_kick_v0.env(render_mode=render_mode, mode="continuous"))


def test_docstring_opens_with_the_table():
    lines = [line for line in corner_kick_v0.__doc__.split("# Corner kick", 1)[1].splitlines() if line.strip()]
    table = [line for line in lines[:20] if line.startswith("|")]
    for row in ("Actions", "Parallel API", "Agents", "Action Shape", "Observation Shape", "State Shape"):
        assert any(line.startswith(f"| {row} |") for line in table), row
    for section in ("### Observations", "### Rewards", "### Arguments", "### Version History"):
        assert section in corner_kick_v0.__doc__


def test_registered_with_pettingzoo():
    env = pettingzoo.make("parallel", "soccerzoo/corner-kick-v0", n_defenders=1)
    obs, _ = env.reset(seed=0)
    assert set(obs) == {"crosser", "kicker"}
    assert obs["crosser"].shape == (obs_size(env.config),) == (28,)


def test_spaces_follow_the_seed():
    macro = corner_kick_v0.parallel_env()
    assert macro.action_space("crosser").shape == (2,) and macro.action_space("kicker").shape == (5,)
    cont = corner_kick_v0.parallel_env(mode="continuous", n_defenders=2, goalkeeper=True)
    assert cont.action_space("crosser").shape == cont.action_space("kicker").shape == (5,)
    assert cont.observation_space("kicker").shape == (23 + 5 * 3,)
    obs, _ = cont.reset(seed=3)
    for agent, o in obs.items():
        assert cont.observation_space(agent).contains(o)
    assert cont.state().shape == cont.state_space.shape


def test_macro_episode_is_one_step_with_outcome_and_summary():
    env = corner_kick_v0.parallel_env()
    obs, rewards, terms, truncs, infos = play(env, 0)
    assert not env.agents  # one step simulates the whole set play
    assert all(terms.values()) or all(truncs.values())
    info = env.details["kicker"]
    assert info["outcome"] in OUTCOMES
    assert info["kicks"][0]["player"] == "crosser"
    assert {"cross_target"} == set(env.details["crosser"]["action"])
    assert {"run_point", "orientation", "kick_target"} == set(info["action"])
    assert set(info["ball"]) >= {"final", "max_height", "path_length", "goal_line_crossing"}
    assert info["events"][-1] == {"time": info["time"], "event": "end", "outcome": info["outcome"]}
    assert info["touches"]["crosser"] == 1  # its cross (a kick is a touch)


def test_rewards_are_the_seeds():
    env = corner_kick_v0.parallel_env(post_reward=0.5)
    seen = collections.Counter()
    rng = np.random.default_rng(0)
    for seed in range(80):
        _, rewards, _, _, infos = play(env, seed, "random" if seed % 2 else "scripted", rng)
        info = env.details["kicker"]
        outcome = info["outcome"]
        seen[outcome] += 1
        terms = info["reward_terms"]
        assert rewards["kicker"] == pytest.approx(terms["goal_line"] + terms["posts"])
        assert terms["posts"] == (0.5 if outcome == "goal" else -0.5)
        if outcome == "goal":
            assert rewards["kicker"] == pytest.approx(1.5)
        if outcome in ("wide", "over"):
            assert terms["goal_line"] == 1.0 and info["ball"]["goal_line_crossing"] is not None
        if outcome in ("out", "fall"):  # the kicker never played the ball
            assert terms["goal_line"] == 0.0
        if outcome == "short":  # the seed's goalLine: the ball's centre went past x = 15
            assert terms["goal_line"] == float(info["ball"]["goal_line_crossing"] is not None)
        # crosser: minus the distance from the ball to the kicker when the cross was over
        assert rewards["crosser"] == pytest.approx(-env.details["crosser"]["cross"]["distance_to_kicker"])
        assert rewards["crosser"] <= 0
    assert seen["goal"] and seen["wide"] and seen["short"], seen


def test_post_reward_parameter_scales_posts_term():
    env = corner_kick_v0.parallel_env(post_reward=2.0)
    _, rewards, _, _, infos = play(env, 0)
    assert env.details["kicker"]["outcome"] == "goal"
    assert rewards["kicker"] == pytest.approx(3.0)


def test_scripted_set_play_beats_random_by_a_wide_margin():
    n = 60
    rates = {}
    for policy in ("scripted", "random"):
        env = corner_kick_v0.parallel_env()
        rng = np.random.default_rng(1)
        goals = sum(play_outcome(env, seed, policy, rng) == "goal" for seed in range(n))
        rates[policy] = goals / n
    assert rates["scripted"] >= 0.8, rates
    assert rates["random"] <= 0.3, rates
    assert rates["scripted"] - rates["random"] >= 0.5, rates


def test_scripted_set_play_in_continuous_mode_scores():
    env = corner_kick_v0.parallel_env(mode="continuous")
    goals = 0
    for seed in range(12):
        obs, _ = env.reset(seed=seed)
        while env.agents:
            obs, rewards, _, _, infos = env.step(corner_kick_v0.scripted_continuous_actions(obs, env.config))
        goals += env.details["kicker"]["outcome"] == "goal"
        if env.details["kicker"]["outcome"] == "goal":
            assert rewards["kicker"] == pytest.approx(1.5)
    assert goals >= 9, goals


def test_tap_in_finish_walks_the_ball_in():
    env = corner_kick_v0.parallel_env(finish="tap_in")
    outcomes = collections.Counter(play_outcome(env, seed) for seed in range(30))
    assert outcomes["goal"] >= 15, outcomes
    _, _, _, _, infos = play(env, 0)
    assert "tap_target" in env.details["kicker"]["action"]
    assert not any(k["player"] == "kicker" for k in env.details["kicker"]["kicks"])  # no kick: a walk into the ball


def test_defence_makes_it_harder():
    def goals(**kw):
        env = corner_kick_v0.parallel_env(**kw)
        return sum(play_outcome(env, s) == "goal" for s in range(30))

    open_goal = goals()
    defended = goals(goalkeeper=True, n_defenders=2, difficulty=1.0)
    assert defended < open_goal / 2, (open_goal, defended)
    env = corner_kick_v0.parallel_env(goalkeeper=True, n_defenders=4)
    seen = collections.Counter(play_outcome(env, s) for s in range(20))
    assert seen["saved"] > 0, seen


def test_opponents_respect_the_set_play_clearance():
    env = corner_kick_v0.parallel_env(goalkeeper=True, n_defenders=4)
    bx, by = env.config.corner
    for seed in range(20):
        env.reset(seed=seed)
        for p in env._sim.opponents:
            assert math.hypot(p.x - bx, p.y - by) >= 2.0


def test_side_is_mirrored_away():
    env = corner_kick_v0.parallel_env()
    sides = set()
    for seed in range(12):
        _, info = env.reset(seed=seed)
        sides.add(info["crosser"]["side"])
    assert sides == {1, -1}
    left = corner_kick_v0.parallel_env(side=1, render_mode="rgb_array")
    right = corner_kick_v0.parallel_env(side=-1, render_mode="rgb_array")
    obs_l, _ = left.reset(seed=5)
    obs_r, _ = right.reset(seed=5)
    for a in obs_l:
        np.testing.assert_array_equal(obs_l[a], obs_r[a])  # one canonical side
    frame_l, frame_r = left.render(), right.render()
    assert not np.array_equal(frame_l, frame_r)
    np.testing.assert_array_equal(frame_l, frame_r[::-1])  # the world view is mirrored
    acts = corner_kick_v0.scripted_actions(obs_l, left.config)
    left.step(acts), right.step(acts)
    assert left.details["kicker"]["outcome"] == right.details["kicker"]["outcome"]
    obs, info = left.reset(seed=5, options={"side": -1})
    assert info["kicker"]["side"] == -1


def test_continuous_mode_plays_cycle_by_cycle():
    env = corner_kick_v0.parallel_env(mode="continuous")
    obs, _ = env.reset(seed=0)
    steps = 0
    while env.agents:
        obs, rewards, terms, truncs, infos = env.step({a: np.zeros(5) for a in env.agents})
        steps += 1
        if env.agents:
            assert rewards == {"crosser": 0.0, "kicker": 0.0}
        if env.agents:
            assert env.details["kicker"]["outcome"] is None  # the play is still on
    assert steps == 500 and all(truncs.values())  # 10 s of 20 ms cycles, nobody moved
    assert env.details["kicker"]["outcome"] == "timeout"


def test_continuous_kick_moves_the_ball():
    env, c = crosser_at_the_ball()  # behind the ball, facing the goal mouth: kick at half power
    sim = env._sim
    idle = {"kicker": np.zeros(5)}
    env.step({"crosser": np.array([0, 0, 0, 0, 0.5]), **idle})
    assert c.kicking
    for _ in range(int(env.config.cross_kick.setup_time / 0.02) + 1):
        env.step({"crosser": np.zeros(5), **idle})
    assert sim.referee.crossed and sim.ball[4] < -1.0  # the ball rolls toward the goal mouth


@pytest.mark.parametrize("max_time, seed", [(2.0, 2), (10.0, 0)])
def test_shaping_is_potential_based(max_time, seed):
    env = corner_kick_v0.parallel_env(mode="continuous", shaping=1.0, max_time=max_time)
    obs, _ = env.reset(seed=seed)
    start = env._potentials()
    rng = np.random.default_rng(0)
    shaping = collections.Counter()
    while env.agents:
        actions = corner_kick_v0.scripted_continuous_actions(obs, env.config)
        actions = {a: np.clip(v + rng.normal(0, 0.05, 5), -1, 1) for a, v in actions.items()}
        obs, rewards, terms, truncs, infos = env.step(actions)
        for a in rewards:  # every step's terms sum to its reward
            assert sum(env.details[a]["reward_terms"].values()) == pytest.approx(rewards[a], abs=1e-12)
            shaping[a] += env.details[a]["reward_terms"]["shaping"]
    # telescoping: the end's potential is 0 when the episode terminates (kept when truncated)
    end = (0.0, 0.0) if all(terms.values()) else env._potentials()
    for i, a in enumerate(("crosser", "kicker")):
        assert shaping[a] == pytest.approx(end[i] - start[i], abs=1e-9)
    assert {"goal_line", "posts", "shaping"} == set(env.details["kicker"]["reward_terms"])


def test_continuous_kick_power_sets_the_distance():
    env, _ = crosser_at_the_ball()
    sim = env._sim
    env.step({"crosser": np.array([0, 0, 0, 0, 0.25]), "kicker": np.zeros(5)})
    for _ in range(int(env.config.cross_kick.setup_time / 0.02) + 1):
        env.step({"crosser": np.zeros(5), "kicker": np.zeros(5)})
    kick = sim.referee.kicks[0]
    assert kick["planned_distance"] == pytest.approx(0.25 * env.config.cross_kick.max_distance)


def test_falls_end_macro_episodes_as_the_seed_resets():
    from soccerzoo.envs.engine.skills import PlayerSpec

    clumsy = PlayerSpec(run_fall_rate=200.0)
    env = corner_kick_v0.parallel_env(player=clumsy)
    _, rewards, terms, _, infos = play(env, 0)
    assert env.details["kicker"]["outcome"] == "fall" and all(terms.values())
    assert env.details["kicker"]["falls"]
    assert rewards["kicker"] == -0.5
    # in continuous mode a fall costs the get-up time instead
    env = corner_kick_v0.parallel_env(player=clumsy, mode="continuous")
    env.reset(seed=0)
    for _ in range(100):
        env.step({"crosser": np.array([1.0, 0, 0, 0, 0]), "kicker": np.array([1.0, 0, 0, 0, 0])})
        if env._sim.crosser.falls:
            break
    assert env._sim.crosser.falls and env.agents


def test_importing_the_envs_does_not_import_pybullet():
    code = "import sys\nimport soccerzoo.envs\nassert 'pybullet' not in sys.modules\n"
    subprocess.run([sys.executable, "-c", code], check=True)


def test_rgb_array_frame_shows_the_ball():
    env = corner_kick_v0.parallel_env(render_mode="rgb_array", goalkeeper=True, side=1)
    env.reset(seed=0)
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.ndim == 3
    col, row = env._renderer.canvas.to_pixel(*env.config.corner)
    assert tuple(frame[int(row), int(col)]) == (255, 255, 255)


def test_human_mode_opens_a_window_headlessly():
    env = corner_kick_v0.parallel_env(render_mode="human", mode="continuous")  # SDL dummy driver (conftest)
    env.reset(seed=0)
    assert env.render() is None
    env.step({a: np.zeros(5) for a in env.agents})
    env.close()
    env.close()  # closing twice is harmless


def test_regions_map_the_action_box_affinely():
    r = Regions()
    assert r.run.map(-1, -1) == (13.2, -3.0) and r.run.map(1, 1) == (14.9, 3.0)
    assert r.run.unmap(*r.run.map(0.3, -0.7)) == pytest.approx((0.3, -0.7))
    cross = r.cross(12.0)
    assert cross.map(-1, 0) == (12.0, 0.0) and cross.map(1, 1) == (14.9, 1.05)
