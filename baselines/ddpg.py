"""Deep Deterministic Policy Gradient (Lillicrap et al., 2016) on TorchRL: DDPG, IDDPG, MADDPG.

Read top to bottom: the hyperparameters, the networks, the loss, the exploration, the
collector, the replay buffer, the loop. TorchRL provides the loss (``DDPGLoss``: the critic's
TD(0) target through target networks, the actor's ``-Q(s, pi(s))``), the target update
(``SoftUpdate``), the exploration noise (``AdditiveGaussianModule``), the collector and the
buffer. The VSSS seed compares SAC with DDPG using Table II's values (learning rate 2.5e-5,
batch 256, replay 5e5, noise 0.1, discount 0.99, soft update 0.999), the defaults here.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import torch
from tensordict.nn import TensorDictSequential
from torchrl.objectives import DDPGLoss, SoftUpdate, ValueEstimators

from .common.config import RunConfig
from .common.networks import gaussian_noise, q_critic
from .common.policy import Spaces
from .common.run import Run
from .common.torchrl_env import GROUP, group_keys
from .td3 import build_policy as _deterministic_policy

__all__ = ["Config", "build_policy", "train"]


@dataclass
class Config:
    """DDPG's hyperparameters (the ``[ddpg]`` table of a config file)."""

    actor_lr: float = 2.5e-5
    critic_lr: float = 2.5e-5
    batch_size: int = 256
    buffer_size: int = 500_000
    gamma: float = 0.99
    target_update: float = 0.999  # SoftUpdate eps
    exploration_noise: float = 0.1  # std of the Gaussian added to actions while collecting


def build_policy(spaces: Spaces, config: RunConfig) -> Any:
    """The deterministic actor, the same network as TD3's."""
    return _deterministic_policy(spaces, config)


def train(run: Run) -> dict[str, Any]:
    cfg: Config = run.config.algo_config
    spaces, n = run.spaces, len(run.spaces.agents)
    action_spec = run.env.full_action_spec[GROUP, "action"]

    # -- networks ----------------------------------------------------------------------------
    actor = build_policy(spaces, run.config).to(run.device)
    critic = q_critic(spaces.obs_size, spaces.action_size, n, run.config.network, run.config.multiagent).to(run.device)

    # -- loss and target networks (DDPGLoss takes no action key: it reads the actor's) --------
    loss = DDPGLoss(actor_network=actor, value_network=critic, delay_actor=True, delay_value=True, loss_function="l2")
    loss.set_keys(**group_keys("state_action_value", "reward", "done", "terminated"))
    loss.make_value_estimator(ValueEstimators.TD0, gamma=cfg.gamma)
    target = SoftUpdate(loss, eps=cfg.target_update)
    actor_optim = torch.optim.Adam(loss.actor_network_params.flatten_keys().values(), lr=cfg.actor_lr, fused=True)
    critic_optim = torch.optim.Adam(loss.value_network_params.flatten_keys().values(), lr=cfg.critic_lr, fused=True)

    # -- exploration: constant Gaussian noise, clipped to the action box ----------------------
    noise = gaussian_noise(action_spec, cfg.exploration_noise)
    explore = TensorDictSequential(actor, noise)

    # -- collector and replay buffer -------------------------------------------------------
    collector = run.collector(explore)
    buffer = run.replay_buffer(cfg.buffer_size, cfg.batch_size)

    # -- one gradient update -----------------------------------------------------------------
    def update(sample: Any) -> dict[str, float]:
        sample = sample.to(run.device)
        out = loss(sample)
        critic_optim.zero_grad()
        actor_optim.zero_grad()
        (out["loss_value"] + out["loss_actor"]).backward()
        critic_optim.step()
        actor_optim.step()
        target.step()
        return {"actor": out["loss_actor"].item(), "value": out["loss_value"].item()}

    # -- the loop ---------------------------------------------------------------------------
    modules = {"loss": loss, "optim_actor": actor_optim, "optim_critic": critic_optim, "noise": noise}
    return run.train_off_policy(collector, buffer, update, policy=actor, modules=modules, explore=noise)
