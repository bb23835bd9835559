"""Every baseline trains a tiny budget on every environment it fits, and what it writes is usable."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

torch = pytest.importorskip("torch")
pytest.importorskip("torchrl")

from soccerzoo.baselines.common.config import NetworkSettings, load_config  # noqa: E402
from soccerzoo.baselines.common.evaluation import evaluate  # noqa: E402
from soccerzoo.baselines.common.networks import q_critic  # noqa: E402
from soccerzoo.baselines.common.policy import load_policy  # noqa: E402
from soccerzoo.baselines.common.run_log import read_log  # noqa: E402
from soccerzoo.baselines.train import train  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore:PettingZoo in TorchRL is tested")

VSSS = ["max_cycles=50"]
MATCH = ["half_time_s=2.0"]
SETPLAY = ["control=setplay", "half_time_s=20.0"]


def tiny(algo: str, *, steps: int, num_envs: int, frames: int, extra: tuple[str, ...] = ()) -> list[str]:
    """Overrides for a run of a few seconds."""
    out = [
        f"train.steps={steps}",
        f"train.num_envs={num_envs}",
        f"train.frames_per_batch={frames}",
        f"train.init_random_frames={frames}",
        "train.updates_per_batch=2",
        "train.eval_episodes=1",
        "train.eval_every=0",
        "train.checkpoint_every=0",
        "network.hidden=[16, 16]",
    ]
    if algo == "ppo":
        out += [f"ppo.num_steps_per_env={frames // num_envs}", "ppo.num_learning_epochs=1", "ppo.num_mini_batches=1"]
    else:
        out += [f"{algo}.buffer_size=1000", f"{algo}.batch_size=16"]
    return out + list(extra)


# (env, algo, env_args, steps, num_envs, frames_per_batch): steps are not whole batches on purpose
CASES = [
    *[("vsss", algo, VSSS, 300, 4, 64 if algo != "ppo" else 32) for algo in ("ddpg", "td3", "sac", "ppo")],
    *[("corner_kick", algo, ["mode=macro"], 20, 1, 8) for algo in ("ddpg", "td3", "sac")],
    *[("corner_kick", algo, ["mode=continuous"], 40, 1, 32) for algo in ("ddpg", "td3", "sac")],
    ("full_match", "dqn", [*MATCH, "action_type=discrete"], 300, 4, 64),
    *[
        ("full_match", algo, [*MATCH, "action_type=continuous"], 300, 4, 64 if algo != "ppo" else 32)
        for algo in ("ddpg", "td3", "sac", "ppo")
    ],
    ("full_match", "dqn", SETPLAY, 12, 1, 8),
]


def case_id(case) -> str:
    env, algo, args = case[:3]
    kind = next((a.split("=")[1] for a in args if a.startswith(("mode=", "action_type=", "control="))), "")
    return "-".join(filter(None, (env, kind, algo)))


def finite_numbers(metrics: dict) -> dict:
    return {k: v for k, v in metrics.items() if isinstance(v, (int, float)) and not isinstance(v, bool)}


def check_run(out, config, result, frames: int) -> tuple:
    """What every finished run must leave behind; returns the loaded policy and metadata."""
    budget = -(-config.train.steps // frames) * frames
    assert result["steps"] == budget
    assert result["updates"] > 0  # it learnt, not only collected
    saved = json.loads((out / "result.json").read_text())
    assert saved["steps"] == budget and saved["env"] == config.env and saved["algo"] == config.algo
    metrics = saved["metrics"]
    assert metrics["episodes"] == config.train.eval_episodes
    assert math.isfinite(metrics["return_mean"])
    assert saved["learning_curve"][-1]["step"] == budget
    assert saved["config"] == config.to_dict()
    # the checkpoint is plain tensors and containers, and rebuilds into a policy
    payload = torch.load(out / "checkpoints" / "final.pt", weights_only=True)
    assert payload["metadata"]["steps"] == budget
    policy, meta = load_policy(str(out / "checkpoints" / "final.pt"))
    assert meta["env"] == config.env
    replay = evaluate(config.env, config.env_args, lambda env: policy, episodes=1, seed=123)
    assert replay["episodes"] == 1
    assert all(math.isfinite(v) for v in finite_numbers(replay).values() if v is not None)
    # the log: one record per batch (steps grow), then the final evaluation at the last step
    steps = [r["step"] for r in read_log(out)]
    assert steps[-1] == budget and steps[-2] == budget
    assert all(a < b for a, b in zip(steps[:-1], steps[1:-1])), steps
    assert "eval/return_mean" in read_log(out)[-1]
    # the saved config is the run's config
    assert load_config(out / "config.toml").to_dict() == config.to_dict()
    return policy, meta


@pytest.mark.parametrize("case", CASES, ids=case_id)
def test_tiny_run(tmp_path, case):
    env, algo, args, steps, num_envs, frames = case
    config = load_config(
        env=env, algo=algo, overrides=tiny(algo, steps=steps, num_envs=num_envs, frames=frames), env_args=args
    )
    out = tmp_path / "run"
    result = train(config, out, progress=False)
    policy, meta = check_run(out, config, result, frames)
    if env == "corner_kick" and config.env_args["mode"] == "macro":
        from soccerzoo.envs import corner_kick_v0

        game = corner_kick_v0.parallel_env(mode="macro")
        obs, infos = game.reset(seed=5)
        actions = policy(obs, infos)
        assert actions["crosser"].shape == (2,) and actions["kicker"].shape == (5,)
        assert meta["spaces"]["agent_action_sizes"] == [2, 5] and meta["spaces"]["action_size"] == 5
        game.close()


@pytest.mark.parametrize("algo", ["sac", "td3", "ddpg"])
def test_multi_agent_centralised_critics_with_own_weights(tmp_path, algo):
    """MASAC / MATD3 / MADDPG: two VSSS robots, one critic seeing both, one weight set each."""
    overrides = tiny(
        algo, steps=256, num_envs=4, frames=64, extra=("multiagent.critic=centralised", "multiagent.share_params=false")
    )
    config = load_config(
        env="vsss", algo=algo, overrides=overrides, env_args=[*VSSS, 'controlled=["blue_0", "blue_1"]']
    )
    out = tmp_path / "run"
    result = train(config, out, progress=False)
    policy, meta = check_run(out, config, result, 64)
    assert meta["spaces"]["agents"] == ["blue_0", "blue_1"]
    weights = torch.load(out / "checkpoints" / "final.pt", weights_only=True)["state"]["policy"]
    stacked = [v for k, v in weights.items() if k.endswith("weight")]
    assert stacked and all(v.shape[0] == 2 for v in stacked)  # share_params=false: one set per agent
    obs = {a: np.zeros(21, np.float32) for a in ("blue_0", "blue_1")}
    actions = policy(obs, {})
    assert set(actions) == {"blue_0", "blue_1"} and all(a.shape == (2,) for a in actions.values())


@pytest.mark.parametrize("critic", ["centralised", "independent"])
def test_centralised_critic_sees_the_other_agent(critic):
    from tensordict import TensorDict

    from soccerzoo.baselines.common.config import MultiAgentSettings

    torch.manual_seed(0)
    net = q_critic(5, 2, 2, NetworkSettings([8]), MultiAgentSettings(critic=critic, share_params=False))
    obs, act = torch.randn(3, 2, 5), torch.randn(3, 2, 2)

    def q(o):
        td = TensorDict({"agents": TensorDict({"observation": o, "action": act}, batch_size=(3, 2))}, batch_size=(3,))
        return net(td)["agents", "state_action_value"]

    other = obs.clone()
    other[:, 1] += 1.0  # only agent 1's observation changes
    changed = not torch.allclose(q(obs)[:, 0], q(other)[:, 0])
    assert changed == (critic == "centralised")
