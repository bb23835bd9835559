"""Same seed, same actions: bit-identical trajectories, over many steps and episodes."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from soccerzoo.envs import vsss_v0


def rollout(env, seed: int, steps: int, action_seed: int = 7):
    """Every output of ``steps`` steps with random actions; episodes restart unseeded."""
    rng = np.random.default_rng(action_seed)
    obs, infos = env.reset(seed=seed)
    trace = [(obs, infos)]
    for _ in range(steps):
        if not env.agents:
            trace.append(env.reset())
        actions = {a: rng.uniform(-1.2, 1.2, 2) for a in env.agents}
        trace.append(env.step(actions))
        trace.append(env.state())
    return trace


def assert_identical(a, b):
    if isinstance(a, dict):
        assert a.keys() == b.keys()
        for k in a:
            assert_identical(a[k], b[k])
    elif isinstance(a, (tuple, list)):
        assert len(a) == len(b)
        for x, y in zip(a, b):
            assert_identical(x, y)
    elif isinstance(a, np.ndarray):
        assert a.dtype == b.dtype and a.shape == b.shape
        assert np.array_equal(a, b), "arrays differ"
    elif isinstance(a, torch.Tensor):
        assert a.dtype == b.dtype and a.shape == b.shape
        assert torch.equal(a, b), "tensors differ"
    else:
        assert a == b


@pytest.mark.parametrize(
    "kwargs",
    [{}, {"difficulty": 0.0, "max_cycles": 300}, {"controlled": ("blue_0", "yellow_0", "yellow_2"), "max_cycles": 400}],
)
def test_parallel_env_is_deterministic_over_many_steps(kwargs):
    a = rollout(vsss_v0.parallel_env(**kwargs), seed=11, steps=3000)
    b = rollout(vsss_v0.parallel_env(**kwargs), seed=11, steps=3000)
    assert_identical(a, b)
    # the run crossed several episodes, so unseeded resets were compared too
    assert sum(1 for step in a if isinstance(step, tuple) and len(step) == 2) >= 3


def test_different_seeds_differ():
    a = vsss_v0.parallel_env().reset(seed=1)[0]["blue_0"]
    b = vsss_v0.parallel_env().reset(seed=2)[0]["blue_0"]
    assert not np.array_equal(a, b)


def test_reseeding_restarts_the_same_episode():
    env = vsss_v0.parallel_env()
    first = env.reset(seed=5)[0]["blue_0"]
    for _ in range(20):
        env.step({"blue_0": np.array([0.5, 1.0])})
    assert np.array_equal(env.reset(seed=5)[0]["blue_0"], first)


@pytest.mark.parametrize("num_threads", [1, 2])
def test_batched_env_is_deterministic_over_many_steps(num_threads):
    def run():
        env = vsss_v0.batched_env(64, num_threads=num_threads, controlled=("blue_0", "yellow_1"), max_cycles=150)
        gen = torch.Generator().manual_seed(3)
        outs = [env.reset(seed=9)]
        for _ in range(600):
            actions = torch.rand(64, 2, 2, generator=gen) * 2.4 - 1.2
            outs.append(env.step(actions))
            outs.append(env.state())
        return outs

    a, b = run(), run()
    assert_identical(a, b)
    # episodes ended and restarted along the way
    assert sum(int((step[2] | step[3]).sum()) for step in a if isinstance(step, tuple) and len(step) == 5) > 32
