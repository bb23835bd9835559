"""The batched API: shapes, automatic resets, and one simulation shared with the ParallelEnv."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from soccerzoo.envs import vsss_v0
from soccerzoo.envs.engine.backend import numpy_ops, torch_ops
from soccerzoo.envs.vsss.config import VSSSConfig
from soccerzoo.envs.vsss.simulation import VSSSSimulation
from soccerzoo.envs.vsss.world import VSSSState

AGENTS = ("blue_0", "blue_2", "yellow_1")


@pytest.mark.parametrize("backend", ["numpy", "torch"])
def test_shapes_and_types(backend):
    env = vsss_v0.batched_env(16, backend=backend, controlled=AGENTS)
    obs, info = env.reset(seed=0)
    assert obs.shape == (16, 3, 21) and obs.dtype == torch.float32 and info == {}
    obs, reward, term, trunc, info = env.step(torch.zeros(16, 3, 2))
    assert obs.shape == (16, 3, 21) and reward.shape == (16, 3)
    assert term.shape == trunc.shape == (16,) and term.dtype == torch.bool
    assert info["final_obs"].shape == (16, 3, 21)
    assert set(info["reward_terms"]) == {"ball_potential", "move", "energy", "goal"}
    assert all(v.shape == (16, 3) for v in info["reward_terms"].values())
    assert env.state().shape == (16, 47)
    assert env.render(3).shape[2] == 3
    rs = vsss_v0.batched_env(4, backend=backend, obs="rsoccer")
    assert rs.reset(seed=0)[0].shape == (4, 1, 40)


@pytest.mark.parametrize("backend", ["numpy", "torch"])
def test_finished_worlds_restart_in_the_same_step(backend):
    env = vsss_v0.batched_env(8, backend=backend, max_cycles=25, difficulty=0.0)
    obs, _ = env.reset(seed=1)
    gen = torch.Generator().manual_seed(0)
    returns = torch.zeros(8, 1)
    for _ in range(80):
        obs, reward, term, trunc, info = env.step(torch.rand(8, 1, 2, generator=gen) * 2 - 1)
        returns += reward
        done = term | trunc
        ended = info["episode_length"]
        if done.any():
            torch.testing.assert_close(info["episode_return"][done], returns[done])
            assert torch.all(ended[done] <= 25)
            assert torch.all(trunc[done] == (ended[done] == 25))
            # the returned observation is the new episode's; the final one is kept apart
            assert not torch.equal(obs[done], info["final_obs"][done])
            returns[done] = 0.0
        assert torch.equal(obs[~done], info["final_obs"][~done])
    assert env._sim.state.steps.max() < 25


def test_one_simulation_for_both_apis():
    """World 0 of a batch follows the PettingZoo env's trajectory from the same state."""
    single = vsss_v0.parallel_env(controlled=AGENTS, difficulty=0.7)
    single.reset(seed=4)
    for backend in ("numpy", "torch"):
        batch = vsss_v0.batched_env(5, backend=backend, controlled=AGENTS, difficulty=0.7)
        batch.reset(seed=9)
        src, dst = single._sim.state, batch._sim.state
        ops = batch._ops
        for name in VSSSState.ROBOT_FIELDS + ("bx", "by", "bvx", "bvy", "potential", "steps", "difficulty"):
            column = getattr(dst, name)
            column[..., 0] = ops.asarray(getattr(src, name)[..., 0])
        twin = vsss_v0.parallel_env(controlled=AGENTS, difficulty=0.7)
        twin.reset(seed=4)
        gen = np.random.default_rng(3)
        for _ in range(40):
            act = gen.uniform(-1, 1, (3, 2))
            o1, r1, *_ = twin.step(dict(zip(AGENTS, act)))
            full = np.zeros((5, 3, 2), dtype=np.float32)
            full[0] = act
            o2, r2, *_ = batch.step(torch.as_tensor(full))
            np.testing.assert_allclose(np.stack([o1[a] for a in AGENTS]), o2[0].numpy(), atol=2e-4)
            np.testing.assert_allclose([r1[a] for a in AGENTS], r2[0].numpy(), atol=2e-3)


def test_numpy_and_torch_backends_agree_in_double_precision():
    cfg = VSSSConfig(controlled=AGENTS, difficulty=1.0)
    sims = [VSSSSimulation(numpy_ops(np.float64), cfg, 32), VSSSSimulation(torch_ops("cpu", torch.float64), cfg, 32)]
    sims[0].reset(sims[0].ops.make_rng(0), None, 1.0)
    state = sims[0].state
    for name in VSSSState.ROBOT_FIELDS + ("bx", "by", "bvx", "bvy", "potential", "steps", "difficulty"):
        setattr(sims[1].state, name, torch.as_tensor(getattr(state, name)).clone())
    gen = np.random.default_rng(0)
    for _ in range(30):
        a = gen.uniform(-1, 1, (2, 3, 32))
        ra = sims[0].step(a[0], a[1])
        rb = sims[1].step(torch.as_tensor(a[0]), torch.as_tensor(a[1]))
        np.testing.assert_allclose(ra.reward, rb.reward.numpy(), atol=1e-9)
    np.testing.assert_allclose(sims[0].observe(), sims[1].observe().numpy(), atol=1e-9)


def test_per_world_difficulty_and_state_of_a_subset():
    env = vsss_v0.batched_env(4, difficulty=0.0)
    env.set_difficulty(1.0)
    assert env.difficulty.tolist() == [1.0] * 4
    env.reset(seed=0)
    sub = env._sim.state.take(np.array([1, 3]))
    assert sub.rx.shape == (6, 2)


@pytest.mark.skipif(not torch.cuda.is_available(), reason="needs a CUDA device")  # CI machines have none
def test_runs_on_cuda():
    env = vsss_v0.batched_env(64, device="cuda")
    obs, _ = env.reset(seed=0)
    assert obs.device.type == "cuda"
    obs, reward, *_ = env.step(torch.zeros(64, 1, 2, device="cuda"))
    assert reward.device.type == "cuda"
