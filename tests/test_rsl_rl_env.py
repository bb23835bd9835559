"""The rsl-rl-lib adapter (baselines/common/rsl_rl_env.py): layout, dones, checks, OnPolicyRunner."""

from __future__ import annotations

import copy
import math

import pytest

torch = pytest.importorskip("torch")
pytest.importorskip("rsl_rl")
pytest.importorskip("tensordict")

from rsl_rl.runners import OnPolicyRunner  # noqa: E402

from soccerzoo.baselines.common.rsl_rl_env import RslRlVecEnv, make_train_cfg  # noqa: E402
from soccerzoo.envs import full_match_v0, vsss_v0  # noqa: E402

torch.set_num_threads(1)

TWO_BLUE = ("blue_0", "blue_1")


def vsss(num_worlds=4, controlled=TWO_BLUE, **kwargs):
    return vsss_v0.batched_env(num_worlds, "cpu", controlled=controlled, **kwargs)


def full_match(num_worlds=2, **kwargs):
    kwargs = {"controlled": "left", "half_time_s": 1.0, "cycles_per_step": 5, **kwargs}
    return full_match_v0.batched_env(num_worlds, "cpu", action_type="continuous", **kwargs)


def record_steps(batched):
    """Wrap ``batched.step`` to keep what it was given and what it returned."""
    calls = []
    step = batched.step

    def recording(actions):
        out = step(actions)
        obs, reward, terminated, truncated, info = out
        calls.append(
            {
                "actions": torch.as_tensor(actions).clone(),
                "obs": obs.clone(),
                "reward": reward.clone(),
                "terminated": terminated.clone(),
                "truncated": truncated.clone(),
                "state": batched.state().clone(),
            }
        )
        return out

    batched.step = recording
    return calls


def random_actions(env, generator):
    return torch.randn(env.num_envs, env.num_actions, generator=generator) * 2.0


@pytest.mark.parametrize("controlled", [("blue_0",), TWO_BLUE])
def test_vsss_shapes_and_dtypes(controlled):
    batched = vsss(3, controlled)
    env = RslRlVecEnv(batched, seed=0)
    A = len(controlled)
    assert (env.num_envs, env.num_actions, env.max_episode_length) == (3 * A, 2, 1200)
    assert env.device == torch.device("cpu") and env.cfg.to_dict()["agents"] == controlled
    obs = env.get_observations()
    assert obs.batch_size == torch.Size([3 * A])
    for group in ("policy", "critic"):
        assert obs[group].shape == (3 * A, batched.observation_size)
        assert obs[group].dtype == torch.float32 and obs[group].is_contiguous()
    out, rewards, dones, extras = env.step(torch.zeros(3 * A, 2))
    assert out["policy"].shape == (3 * A, 21) and out["policy"].is_contiguous()
    assert rewards.shape == (3 * A,) and rewards.dtype == torch.float32
    assert dones.shape == (3 * A,) and dones.dtype == torch.int64
    assert extras["time_outs"].shape == (3 * A,) and extras["time_outs"].dtype == torch.bool
    assert env.episode_length_buf.shape == (3 * A,) and env.episode_length_buf.tolist() == [1] * (3 * A)


def test_full_match_shapes_and_length():
    batched = full_match(2, cycles_per_step=2)
    env = RslRlVecEnv(batched, seed=0, critic_state=True)
    # 2 x 50 cycles of clock plus the BeforeKickOff cycle, 2 cycles per step
    assert env.max_episode_length == math.ceil(101 / 2) == 51
    assert (env.num_envs, env.num_actions) == (22, 6)
    obs = env.get_observations()
    assert obs["policy"].shape == (22, batched.observation_size)
    assert obs["critic"].shape == (22, batched.observation_size + batched.state_size)
    zeros = torch.zeros(22, 6)
    for t in range(1, 52):
        obs, rewards, dones, extras = env.step(zeros)
        assert rewards.shape == (22,) and obs["critic"].dtype == torch.float32
        assert not extras["time_outs"].any()  # full time is a terminal state the observation shows
        if t < 51:
            assert not dones.any() and "log" not in extras
            assert env.episode_length_buf.tolist() == [t] * 22
    assert dones.all() and env.episode_length_buf.tolist() == [0] * 22
    log = extras["log"]
    assert all(k.startswith("/") for k in log)
    assert log["/episode/length_mean"] == 51
    assert {"/episode/goals_for", "/episode/goals_against", "/episode/win_rate"} <= set(log)


def test_time_outs_at_truncation():
    batched = vsss(3, max_cycles=5)
    env = RslRlVecEnv(batched, seed=0)
    step = batched.step

    def goal_in_world_0_at_the_end(actions):  # a goal on the last step: terminated and truncated
        obs, reward, terminated, truncated, info = step(actions)
        if truncated.any():
            terminated = terminated.clone()
            terminated[0] = True
        return obs, reward, terminated, truncated, info

    batched.step = goal_in_world_0_at_the_end
    for t in range(1, 6):
        obs, rewards, dones, extras = env.step(torch.zeros(6, 2))
        if t < 5:
            assert not dones.any() and not extras["time_outs"].any()
    assert dones.tolist() == [1] * 6
    assert extras["time_outs"].tolist() == [False, False, True, True, True, True]
    assert env.episode_length_buf.tolist() == [0] * 6
    assert extras["log"]["/episode/length_mean"] == 5
    assert set(extras["log"]) >= {"/episode/return_mean", "/episode/goal_rate", "/episode/concede_rate"}
    env.step(torch.zeros(6, 2))
    assert env.episode_length_buf.tolist() == [1] * 6


@pytest.mark.parametrize("make", [vsss, full_match], ids=["vsss", "full_match"])
def test_folding_order(make):
    batched = make(3)
    env = RslRlVecEnv(batched, seed=0, critic_state=True)
    calls = record_steps(batched)
    B, A, D = batched.num_envs, batched.num_agents, batched.observation_size
    generator = torch.Generator().manual_seed(0)
    for _ in range(3):
        actions = random_actions(env, generator)
        obs, rewards, _, _ = env.step(actions)
        call = calls[-1]
        for b in range(B):
            for a in range(A):
                i = b * A + a
                assert torch.equal(obs["policy"][i], call["obs"][b, a])
                assert torch.equal(obs["critic"][i, :D], call["obs"][b, a])
                assert torch.equal(obs["critic"][i, D:], call["state"][b])
                assert rewards[i] == call["reward"][b, a]
                assert torch.allclose(call["actions"][b, a], actions[i].clamp(-1, 1))
    assert float(calls[-1]["actions"].abs().max()) <= 1.0  # clipped for the env


def test_observations_are_copies():
    batched = vsss(2)
    env = RslRlVecEnv(batched, seed=0)
    first = env.get_observations()
    kept = first["policy"].clone()
    for _ in range(3):
        env.step(torch.ones(4, 2))
    assert torch.equal(first["policy"], kept)


def test_bad_actions_rejected():
    env = RslRlVecEnv(vsss(2), seed=0)
    bad = torch.zeros(4, 2)
    bad[3, 1] = float("nan")
    with pytest.raises(ValueError, match="NaN or infinite.*row 3 \\(world 1, blue_1\\)"):
        env.step(bad)
    with pytest.raises(ValueError, match="shape"):
        env.step(torch.zeros(2, 2, 2))
    with pytest.raises(ValueError, match="shape"):
        env.step(torch.zeros(4, 3))
    fm = RslRlVecEnv(full_match(1), seed=0)
    with pytest.raises(ValueError, match="NaN"):
        fm.step(torch.full((11, 6), float("nan")))


def test_discrete_and_unknown_envs_rejected():
    with pytest.raises(ValueError, match="continuous"):
        RslRlVecEnv(full_match_v0.batched_env(1, "cpu", controlled="left", half_time_s=1.0))
    with pytest.raises(TypeError, match="batched_env"):
        RslRlVecEnv(object())


def test_random_episode_lengths_refused():
    env = RslRlVecEnv(vsss(2), seed=0)
    env.episode_length_buf = env.episode_length_buf.clone()  # the same values: accepted
    with pytest.raises(ValueError, match="init_at_random_ep_len=False"):
        env.episode_length_buf = torch.randint_like(env.episode_length_buf, high=env.max_episode_length)


def test_make_train_cfg():
    cfg = make_train_cfg()
    assert cfg["num_steps_per_env"] == 24 and cfg["obs_groups"] == {"actor": ["policy"], "critic": ["critic"]}
    assert cfg["algorithm"]["class_name"] == "PPO" and cfg["actor"]["class_name"] == "MLPModel"
    assert cfg["actor"]["distribution_cfg"]["class_name"] == "GaussianDistribution"
    assert make_train_cfg() is not cfg and make_train_cfg()["algorithm"] is not cfg["algorithm"]
    tuned = make_train_cfg(algorithm={"learning_rate": 3e-4}, actor={"hidden_dims": [64, 64]})
    assert tuned["algorithm"]["learning_rate"] == 3e-4 and tuned["algorithm"]["gamma"] == 0.99
    assert tuned["actor"]["hidden_dims"] == [64, 64] and "distribution_cfg" in tuned["actor"]
    beta = make_train_cfg(actor={"distribution_cfg": {"class_name": "BetaDistribution"}})
    assert beta["actor"]["distribution_cfg"] == {"class_name": "BetaDistribution"}
    with pytest.raises(ValueError, match="num_step_per_env"):
        make_train_cfg(num_step_per_env=10)
    with pytest.raises(ValueError, match="learning_rte"):
        make_train_cfg(algorithm={"learning_rte": 1e-3})
    with pytest.raises(ValueError, match="init_sd"):
        make_train_cfg(actor={"distribution_cfg": {"init_sd": 0.5}})


def small_cfg(**overrides):
    return make_train_cfg(
        save_interval=1,
        actor={"hidden_dims": [32, 32]},
        critic={"hidden_dims": [32, 32]},
        **overrides,
    )


def learn_and_reload(env, tmp_path, iterations):
    cfg = small_cfg()
    runner = OnPolicyRunner(env, copy.deepcopy(cfg), log_dir=str(tmp_path), device="cpu")
    runner.learn(iterations)
    last = tmp_path / f"model_{iterations - 1}.pt"
    assert last.is_file() and (tmp_path / "model_0.pt").is_file()
    saved = torch.load(last, weights_only=True)
    fresh = OnPolicyRunner(env, copy.deepcopy(cfg), log_dir=None, device="cpu")
    fresh.load(str(last))
    assert fresh.current_learning_iteration == saved["iter"] == iterations - 1
    for key, value in runner.alg.get_policy().state_dict().items():
        assert torch.equal(fresh.alg.get_policy().state_dict()[key], value)
    policy = fresh.get_inference_policy()
    with torch.inference_mode():
        actions = policy(env.get_observations())
    assert actions.shape == (env.num_envs, env.num_actions) and torch.isfinite(actions).all()
    env.step(actions)


def test_runner_vsss(tmp_path):
    # short episodes, so the runner also logs the adapter's episode statistics
    env = RslRlVecEnv(vsss(4, max_cycles=10), seed=0, critic_state=True)
    assert env.num_envs == 8
    learn_and_reload(env, tmp_path, 2)


def test_runner_full_match(tmp_path):
    env = RslRlVecEnv(full_match(2), seed=0)  # 21-step matches: one ends in the first iteration
    learn_and_reload(env, tmp_path, 2)
    with pytest.raises(ValueError, match="init_at_random_ep_len"):
        OnPolicyRunner(env, small_cfg(), log_dir=None, device="cpu").learn(1, init_at_random_ep_len=True)
