"""The batched API: shapes, automatic resets, and one simulation shared with the ParallelEnv
(vsss_v0 and full_match_v0)."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from soccerzoo.envs import full_match_v0, vsss_v0
from soccerzoo.envs.full_match.simulation import FullMatchSimulation
from soccerzoo.envs.full_match.state import EVENTS

AGENTS = ("blue_0", "blue_2", "yellow_1")


def test_shapes_and_types():
    env = vsss_v0.batched_env(16, controlled=AGENTS)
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
    rs = vsss_v0.batched_env(4, obs="rsoccer")
    assert rs.reset(seed=0)[0].shape == (4, 1, 40)


def test_finished_worlds_restart_in_the_same_step():
    env = vsss_v0.batched_env(8, max_cycles=25, difficulty=0.0)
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


@pytest.mark.parametrize("world", [0, 3])
def test_world_i_of_a_batch_is_the_parallel_env_reset_as_that_world(world):
    """Same seeds, same actions: world ``i`` of a batch seeded ``s`` and a ParallelEnv reset with
    ``seed=s, options={"world": i}`` (reset without a seed after each episode) give
    bit-identical outputs."""
    num, seed = 5, 40
    batch = vsss_v0.batched_env(num, controlled=AGENTS, difficulty=0.7, max_cycles=60)
    single = vsss_v0.parallel_env(controlled=AGENTS, difficulty=0.7, max_cycles=60)
    obs_b, _ = batch.reset(seed=seed)
    obs_s, _ = single.reset(seed=seed, options={"world": world})
    np.testing.assert_array_equal(np.stack([obs_s[a] for a in AGENTS]), obs_b[world].numpy())
    gen = np.random.default_rng(3)
    episodes = 0
    for _ in range(200):
        act = gen.uniform(-1.1, 1.1, (num, 3, 2)).astype(np.float32)
        obs_b, rew_b, term_b, trunc_b, info = batch.step(torch.as_tensor(act))
        o, r, term, trunc, _ = single.step(dict(zip(AGENTS, act[world])))
        assert [r[a] for a in AGENTS] == rew_b[world].tolist()
        assert term["blue_0"] == bool(term_b[world]) and trunc["blue_0"] == bool(trunc_b[world])
        np.testing.assert_array_equal(np.stack([o[a] for a in AGENTS]), info["final_obs"][world].numpy())
        if not single.agents:
            episodes += 1
            o, _ = single.reset()
            np.testing.assert_array_equal(np.stack([o[a] for a in AGENTS]), obs_b[world].numpy())
        np.testing.assert_array_equal(single.state(), batch.state()[world].numpy())
    assert episodes >= 3


FM_AGENTS = ("left_9", "left_0", "right_4")
FM_ARGS = {"controlled": FM_AGENTS, "half_time_s": 1.0, "shaping": 0.5}  # 101 steps a match


def test_full_match_world_0_of_a_batch_is_the_parallel_env_with_the_same_seed():
    """World 0 of a batch seeded ``s`` has the stream of a one-world match seeded ``s``: the
    full match's ParallelEnv reset with ``seed=s`` (and without a seed after each match, as
    the batch restarts its worlds) gives bit-identical outputs."""
    num, seed = 4, 40
    batch = full_match_v0.batched_env(num, **FM_ARGS)
    single = full_match_v0.parallel_env(**FM_ARGS)
    obs_b, _ = batch.reset(seed=seed)
    obs_s, _ = single.reset(seed=seed)
    np.testing.assert_array_equal(np.stack([obs_s[a] for a in FM_AGENTS]), obs_b[0].numpy())
    gen = np.random.default_rng(3)
    matches = 0
    for _ in range(260):
        act = gen.integers(0, 16, (num, len(FM_AGENTS)))
        obs_b, rew_b, term_b, trunc_b, info = batch.step(torch.as_tensor(act))
        o, r, term, trunc, infos = single.step(dict(zip(FM_AGENTS, act[0].tolist())))
        assert [r[a] for a in FM_AGENTS] == rew_b[0].tolist()
        assert term["left_9"] == bool(term_b[0]) and trunc["left_9"] == bool(trunc_b[0])
        np.testing.assert_array_equal(np.stack([o[a] for a in FM_AGENTS]), info["final_obs"][0].numpy())
        np.testing.assert_array_equal(np.stack([infos[a]["action_mask"] for a in FM_AGENTS]),
                                      info["action_mask"][0].numpy())  # fmt: skip
        if not single.agents:
            matches += 1
            assert single.details["left_9"]["match"]["goals"]["left"] == info["final"]["goals_left"][0]
            o, _ = single.reset()
            np.testing.assert_array_equal(np.stack([o[a] for a in FM_AGENTS]), obs_b[0].numpy())
        np.testing.assert_array_equal(single.state(), batch.state()[0].numpy())
    assert matches >= 2


@pytest.mark.parametrize("world", [1, 3])
def test_full_match_world_i_of_a_batch_is_a_one_world_simulation_seeded_as_world_i(world):
    """World ``i`` of a batch seeded ``s`` plays exactly what a one-world simulation seeded as
    world ``i`` of a batch seeded ``s`` plays alone (``FullMatchSimulation.seed(s, first_world=i)``;
    the full match's ParallelEnv has no reset option to pick a world's stream), restarts included."""
    num, seed = 5, 40
    batch = full_match_v0.batched_env(num, **FM_ARGS)
    single = FullMatchSimulation(batch.config, 1)
    obs_b, _ = batch.reset(seed=seed)
    single.seed(seed, first_world=world)
    np.testing.assert_array_equal(single.reset()[0], obs_b[world].numpy())
    gen = np.random.default_rng(4)
    matches = 0
    apart = False  # with the same actions everywhere, world i still plays its own match, not world 0's
    for _ in range(260):
        act = np.repeat(gen.integers(0, 16, (1, len(FM_AGENTS))), num, axis=0)
        obs_b, rew_b, term_b, _, info = batch.step(torch.as_tensor(act))
        res = single.step(np.ascontiguousarray(act[world : world + 1], dtype=np.int64))
        np.testing.assert_array_equal(res.reward[0], rew_b[world].numpy())
        np.testing.assert_array_equal(res.obs[0], info["final_obs"][world].numpy())
        np.testing.assert_array_equal(res.events[0], np.array([info["events"][e][world] for e in EVENTS]))
        assert bool(res.done[0]) == bool(term_b[world])
        if res.done[0]:
            matches += 1
            obs = single.reset()
            np.testing.assert_array_equal(obs[0], obs_b[world].numpy())
        np.testing.assert_array_equal(single.global_state()[0], batch.state()[world].numpy())
        np.testing.assert_array_equal(single.masks()[0], batch.action_mask()[world].numpy())
        apart = apart or not torch.equal(obs_b[world], obs_b[0])
    assert matches >= 2 and apart
    assert single.statistics(0) == batch.statistics(world)


def test_batches_of_neighbouring_seeds_share_no_world():
    starts = [vsss_v0.batched_env(64).reset(seed=s)[0][:, 0, :4].numpy() for s in (5, 6)]
    for row in starts[1]:
        assert not (np.abs(starts[0] - row).max(1) == 0).any()


def test_the_world_option_needs_a_seed_and_a_world_index():
    env = vsss_v0.parallel_env()
    with pytest.raises(ValueError, match="pass the seed too"):
        env.reset(options={"world": 2})
    for bad in (-1, 2**24, 1.5, True, "3"):
        with pytest.raises(ValueError, match="world"):
            env.reset(seed=0, options={"world": bad})
    first = env.reset(seed=3, options={"world": 0})[0]["blue_0"]
    np.testing.assert_array_equal(first, env.reset(seed=3)[0]["blue_0"])  # world 0 is the default


def test_threaded_and_serial_steps_are_bit_identical():
    """``prange`` over worlds changes nothing: each world's numbers come from its own stream."""
    envs = [vsss_v0.batched_env(96, num_threads=n, controlled=AGENTS, max_cycles=40) for n in (1, 2)]
    outs = [env.reset(seed=1)[0] for env in envs]
    torch.testing.assert_close(outs[0], outs[1], rtol=0, atol=0)
    gen = torch.Generator().manual_seed(0)
    for _ in range(120):
        act = torch.rand(96, 3, 2, generator=gen) * 2 - 1
        a, b = (env.step(act) for env in envs)
        for x, y in zip(a[:4], b[:4]):
            torch.testing.assert_close(x, y, rtol=0, atol=0)
        torch.testing.assert_close(a[4]["final_obs"], b[4]["final_obs"], rtol=0, atol=0)


def test_per_world_difficulty_and_state_of_a_subset():
    env = vsss_v0.batched_env(4, difficulty=0.0)
    env.set_difficulty(1.0)
    assert env.difficulty.tolist() == [1.0] * 4
    env.reset(seed=0)
    sub = env._sim.state.take(np.array([1, 3]))
    assert sub.rx.shape == (6, 2)


@pytest.mark.parametrize("device", ["meta", "mps"])
def test_a_device_the_kernels_cannot_run_on_is_refused_naming_it(device):
    with pytest.raises(ValueError, match=device):
        vsss_v0.batched_env(4, device=device)


# On a machine with a GPU "cuda" is a device the kernels run on (test_runs_on_cuda below checks
# it there); only without one must it be refused, which is the case on every CI machine.
@pytest.mark.skipif(torch.cuda.is_available(), reason="this machine has a CUDA GPU: cuda is a valid device here")
def test_cuda_without_a_gpu_is_refused_naming_the_device():
    with pytest.raises(ValueError, match="'cuda' needs a CUDA GPU"):
        vsss_v0.batched_env(4, device="cuda")


@pytest.mark.skipif(not torch.cuda.is_available(), reason="needs a CUDA device")  # CI machines have none
def test_runs_on_cuda():
    env = vsss_v0.batched_env(64, device="cuda")
    obs, _ = env.reset(seed=0)
    assert obs.device.type == "cuda"
    obs, reward, *_ = env.step(torch.zeros(64, 1, 2, device="cuda"))
    assert reward.device.type == "cuda"
