"""The scripted attacker: the sanity check that the task is solvable."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from soccerzoo.envs import vsss_v0
from soccerzoo.envs.vsss import scripted_attacker


def goal_rates(difficulty: float, worlds: int = 256, seed: int = 0) -> tuple[float, float]:
    """Fraction of first episodes (one per world) the attacker wins and loses.

    256 worlds cost about what 64 do (the batched step's overhead dominates) and keep the
    rates' standard error near 0.01, so the bars below hold on any CPU: other float kernels
    send some worlds down other trajectories. Measured (AMD EPYC; seeds 0-2; also with
    NumPy's AVX2 paths and torch's vector kernels disabled): 0.97-0.98 won at difficulty 0
    (64 worlds gave 0.95, close to the 0.9 bar); 0.52-0.55 won, 0.08-0.14 lost at difficulty 1.
    """
    env = vsss_v0.batched_env(worlds, difficulty=difficulty)
    obs, _ = env.reset(seed=seed)
    result = torch.zeros(worlds)
    over = torch.zeros(worlds, dtype=torch.bool)
    while not over.all():
        obs, _, term, trunc, info = env.step(scripted_attacker(obs))
        new = (term | trunc) & ~over
        result[new] = info["goal"][new]
        over |= term | trunc
    return float((result > 0).float().mean()), float((result < 0).float().mean())


def test_scores_in_most_episodes_at_difficulty_0():
    won, lost = goal_rates(0.0)
    assert won >= 0.9
    assert lost == 0.0


def test_scores_often_at_difficulty_1():
    won, lost = goal_rates(1.0)
    assert won >= 0.3
    assert won > lost


def test_is_a_function_of_the_observation_on_numpy_and_torch():
    env = vsss_v0.parallel_env(difficulty=0.0)
    obs, _ = env.reset(seed=0)
    one = scripted_attacker(obs["blue_0"])
    assert isinstance(one, np.ndarray) and one.shape == (2,)
    assert np.all(np.abs(one) <= 1.0)
    batch = torch.as_tensor(np.stack([obs["blue_0"]] * 3))
    many = scripted_attacker(batch)
    assert isinstance(many, torch.Tensor) and many.shape == (3, 2)
    np.testing.assert_allclose(many[0].numpy(), one, atol=1e-5)


def test_plays_the_parallel_env_to_a_goal():
    env = vsss_v0.parallel_env(difficulty=0.0)
    obs, _ = env.reset(seed=3)
    while env.agents:
        obs, _, term, _, infos = env.step({"blue_0": scripted_attacker(obs["blue_0"])})
    assert term["blue_0"] and infos["blue_0"]["scored"] == 1.0


def test_refuses_other_observations():
    with pytest.raises(ValueError, match="egocentric observations with 21 features"):
        scripted_attacker(np.zeros(40, dtype=np.float32))
