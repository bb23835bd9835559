"""Bad input: clear errors naming the problem, and no corrupted state afterwards."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from soccerzoo.envs import vsss_v0
from soccerzoo.envs.vsss import RobotSpec


@pytest.fixture
def env():
    e = vsss_v0.parallel_env(controlled=("blue_0", "yellow_0"))
    e.reset(seed=0)
    return e


GOOD = np.array([0.3, -0.2], dtype=np.float32)


@pytest.mark.parametrize(
    "bad, message",
    [
        (np.zeros(3), r"'blue_0' has shape \(3,\), expected \(2,\)"),
        (np.zeros((2, 1)), r"'blue_0' has shape \(2, 1\)"),
        (0.5, r"'blue_0' has shape \(\)"),
        (np.array([np.nan, 0.0]), "'blue_0' contains NaN or infinite"),
        (np.array([0.0, np.inf]), "'blue_0' contains NaN or infinite"),
        (np.array([-np.inf, 0.0]), "'blue_0' contains NaN or infinite"),
        ("fast", "'blue_0' is not numeric"),
        ([None, 1.0], "'blue_0' contains NaN"),
    ],
)
def test_bad_action_values(env, bad, message):
    with pytest.raises(ValueError, match=message):
        env.step({"blue_0": bad, "yellow_0": GOOD})


def test_unknown_and_missing_agents(env):
    with pytest.raises(ValueError, match=r"unknown or finished agents \['blue_7'\]"):
        env.step({"blue_0": GOOD, "yellow_0": GOOD, "blue_7": GOOD})
    with pytest.raises(ValueError, match=r"no action given for agents \['yellow_0'\]"):
        env.step({"blue_0": GOOD})
    with pytest.raises(ValueError, match="must be a dict"):
        env.step([GOOD, GOOD])


def test_rejected_step_leaves_the_episode_untouched():
    twin_a = vsss_v0.parallel_env()
    twin_b = vsss_v0.parallel_env()
    twin_a.reset(seed=3)
    twin_b.reset(seed=3)
    for bad in (np.array([np.nan, 1.0]), np.zeros(5), "x"):
        with pytest.raises(ValueError):
            twin_a.step({"blue_0": bad})
    for _ in range(50):
        out_a = twin_a.step({"blue_0": GOOD})
        out_b = twin_b.step({"blue_0": GOOD})
        assert np.array_equal(out_a[0]["blue_0"], out_b[0]["blue_0"])
        assert out_a[1] == out_b[1]


def test_out_of_range_actions_are_clipped():
    a = vsss_v0.parallel_env()
    b = vsss_v0.parallel_env()
    a.reset(seed=4)
    b.reset(seed=4)
    for _ in range(30):
        oa = a.step({"blue_0": np.array([7.0, -3.0])})
        ob = b.step({"blue_0": np.array([1.0, -1.0])})
        assert np.array_equal(oa[0]["blue_0"], ob[0]["blue_0"])
        assert oa[1] == ob[1]


def test_step_after_the_episode_ended():
    env = vsss_v0.parallel_env(max_cycles=2)
    with pytest.raises(RuntimeError, match="call reset"):
        env.step({"blue_0": GOOD})
    env.reset(seed=0)
    env.step({"blue_0": GOOD})
    env.step({"blue_0": GOOD})
    assert env.agents == []
    with pytest.raises(RuntimeError, match="finished episode"):
        env.step({"blue_0": GOOD})


@pytest.mark.parametrize(
    "kwargs, error, message",
    [
        ({"difficulty": 1.5}, ValueError, r"difficulty must be in \[0, 1\], got 1.5"),
        ({"difficulty": -0.1}, ValueError, "difficulty must be in"),
        ({"difficulty": math.nan}, ValueError, "difficulty must be finite"),
        ({"difficulty": "hard"}, ValueError, "difficulty must be a number"),
        ({"difficulty": True}, ValueError, "difficulty must be a number"),
        ({"reward_weights": {"goal": -10.0}}, ValueError, "RewardWeights.goal must not be negative"),
        ({"reward_weights": {"move": math.inf}}, ValueError, "RewardWeights.move must be finite"),
        ({"reward_weights": {"speed": 1.0}}, ValueError, r"unknown reward weights \['speed'\]"),
        ({"controlled": ("blue_9",)}, ValueError, "unknown robot 'blue_9'"),
        ({"controlled": ("blue_0", "blue_0")}, ValueError, "names a robot twice"),
        ({"controlled": ()}, ValueError, "at least one robot"),
        ({"obs": "pixels"}, ValueError, r"obs must be one of \['egocentric', 'rsoccer'\]"),
        ({"max_cycles": 0}, ValueError, "max_cycles must be a positive integer"),
        ({"max_cycles": 10.5}, ValueError, "max_cycles must be a positive integer"),
        ({"substeps": 0}, ValueError, "substeps must be an integer"),
        ({"render_mode": "ascii"}, ValueError, "render_mode must be one of"),
        ({"robot": RobotSpec(radius=-1.0)}, ValueError, "RobotSpec.radius must not be negative"),
        ({"robot": {"radius": 1.0}}, ValueError, "robot must be a RobotSpec"),
        ({"difficulty_level": 0.5}, TypeError, r"unexpected keyword argument 'difficulty_level'"),
    ],
)
def test_bad_constructor_arguments(kwargs, error, message):
    with pytest.raises(error, match=message):
        vsss_v0.parallel_env(**kwargs)


def test_bad_difficulty_changes_are_refused_and_keep_the_old_value():
    env = vsss_v0.parallel_env(difficulty=0.3)
    for bad in (2.0, -1, math.nan, "x"):
        with pytest.raises(ValueError, match="difficulty"):
            env.set_difficulty(bad)
    assert env.difficulty == 0.3
    with pytest.warns(UserWarning, match=r"ignores reset options \['level'\]"):
        env.reset(options={"level": 1})
    with pytest.raises(ValueError, match="difficulty must be in"):
        env.reset(options={"difficulty": 3})
    assert env.difficulty == 0.3


def test_batched_bad_input():
    env = vsss_v0.batched_env(4, controlled=("blue_0", "yellow_2"))
    with pytest.raises(RuntimeError, match="before reset"):
        env.step(torch.zeros(4, 2, 2))
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"shape \(4, 1, 2\), expected \(4, 2, 2\)"):
        env.step(torch.zeros(4, 1, 2))
    bad = torch.zeros(4, 2, 2)
    bad[1, 1, 0] = float("nan")
    with pytest.raises(ValueError, match=r"agents \['yellow_2'\] contain NaN"):
        env.step(bad)
    with pytest.raises(ValueError, match=r"num_envs must be an integer in 1\.\.16777216, got 0"):
        vsss_v0.batched_env(0)
    with pytest.raises(ValueError, match="backend must be one of"):
        vsss_v0.batched_env(2, backend="jax")
    with pytest.raises(ValueError, match=r"difficulty must be a number or have shape \(4,\)"):
        env.set_difficulty(torch.zeros(3))
    with pytest.raises(ValueError, match="in \\[0, 1\\] for every world"):
        env.set_difficulty(torch.full((4,), 1.5))
    with pytest.raises(TypeError, match="unexpected keyword argument"):
        vsss_v0.batched_env(2, worlds=3)
    # out-of-range values are clipped, as in the PettingZoo environment
    a = vsss_v0.batched_env(4)
    b = vsss_v0.batched_env(4)
    a.reset(seed=1)
    b.reset(seed=1)
    ra = a.step(torch.full((4, 1, 2), 5.0))
    rb = b.step(torch.full((4, 1, 2), 1.0))
    assert torch.equal(ra[0], rb[0]) and torch.equal(ra[1], rb[1])
