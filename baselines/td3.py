"""Twin Delayed DDPG (Fujimoto et al., 2018) on TorchRL, single- and multi-agent (ITD3, MATD3).

Read top to bottom: the hyperparameters, the networks, the loss, the exploration, the
collector, the replay buffer, the loop. TorchRL provides the loss (``TD3Loss``: twin
Q-networks, clipped double-Q targets, target policy smoothing), the target update
(``SoftUpdate``), the exploration noise (``AdditiveGaussianModule``), the collector and the
buffer; TD3's delayed actor update (every ``policy_delay`` critic updates, with the target
update) is the one thing written here.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import torch
from tensordict.nn import TensorDictSequential
from torchrl.objectives import SoftUpdate, TD3Loss, ValueEstimators

from .common.config import RunConfig
from .common.networks import deterministic_actor, gaussian_noise, q_critic
from .common.policy import Spaces
from .common.run import Run
from .common.torchrl_env import GROUP, group_keys

__all__ = ["Config", "build_policy", "train"]


@dataclass
class Config:
    """TD3's hyperparameters (the ``[td3]`` table of a config file)."""

    actor_lr: float = 3e-4
    critic_lr: float = 3e-4
    batch_size: int = 256
    buffer_size: int = 1_000_000
    gamma: float = 0.99
    target_update: float = 0.995  # SoftUpdate eps (tau = 0.005, Fujimoto et al.)
    exploration_noise: float = 0.1  # std of the Gaussian added to actions while collecting
    policy_noise: float = 0.2  # target policy smoothing
    noise_clip: float = 0.5
    policy_delay: int = 2  # critic updates per actor (and target) update


def build_policy(spaces: Spaces, config: RunConfig) -> Any:
    """The deterministic actor (``tanh`` of an MLP)."""
    from torchrl.data import Bounded

    n = len(spaces.agents)
    spec = Bounded(-1.0, 1.0, (n, spaces.action_size))
    return deterministic_actor(spaces.obs_size, spaces.action_size, n, config.network, config.multiagent, spec)


def train(run: Run) -> dict[str, Any]:
    cfg: Config = run.config.algo_config
    spaces, n = run.spaces, len(run.spaces.agents)
    action_spec = run.env.full_action_spec[GROUP, "action"]

    # -- networks ----------------------------------------------------------------------------
    actor = build_policy(spaces, run.config).to(run.device)
    critic = q_critic(spaces.obs_size, spaces.action_size, n, run.config.network, run.config.multiagent).to(run.device)

    # -- loss and target networks ----------------------------------------------------------
    loss = TD3Loss(
        actor_network=actor,
        qvalue_network=critic,
        bounds=(-1.0, 1.0),  # every SoccerZoo action box
        num_qvalue_nets=2,
        policy_noise=cfg.policy_noise,
        noise_clip=cfg.noise_clip,
        loss_function="l2",
    )
    # the nested action key must be set too (else TD3Loss fails in its target noise)
    loss.set_keys(**group_keys("state_action_value", "action", "reward", "done", "terminated"))
    loss.make_value_estimator(ValueEstimators.TD0, gamma=cfg.gamma)
    target = SoftUpdate(loss, eps=cfg.target_update)
    actor_optim = torch.optim.Adam(loss.actor_network_params.flatten_keys().values(), lr=cfg.actor_lr, fused=True)
    critic_optim = torch.optim.Adam(loss.qvalue_network_params.flatten_keys().values(), lr=cfg.critic_lr, fused=True)

    # -- exploration: constant Gaussian noise, clipped to the action box ----------------------
    noise = gaussian_noise(action_spec, cfg.exploration_noise)
    explore = TensorDictSequential(actor, noise)

    # -- collector and replay buffer -------------------------------------------------------
    collector = run.collector(explore)
    buffer = run.replay_buffer(cfg.buffer_size, cfg.batch_size)

    # -- one gradient update (the actor and the targets every policy_delay of them) ----------
    counter = {"updates": run.progress.updates}  # carried over a resume, so the delay keeps its phase

    def update(sample: Any) -> dict[str, float]:
        sample = sample.to(run.device)
        value_loss, _ = loss.value_loss(sample)
        critic_optim.zero_grad()
        value_loss.backward()
        critic_optim.step()
        out = {"qvalue": value_loss.item()}
        counter["updates"] += 1
        if counter["updates"] % cfg.policy_delay == 0:
            actor_loss, _ = loss.actor_loss(sample)
            actor_optim.zero_grad()
            actor_loss.backward()
            actor_optim.step()
            target.step()
            out["actor"] = actor_loss.item()
        return out

    # -- the loop ---------------------------------------------------------------------------
    modules = {"loss": loss, "optim_actor": actor_optim, "optim_critic": critic_optim, "noise": noise}
    return run.train_off_policy(collector, buffer, update, policy=actor, modules=modules, explore=noise)
