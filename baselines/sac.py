"""Soft Actor-Critic (Haarnoja et al., 2018) on TorchRL, single- and multi-agent (ISAC, MASAC).

Read top to bottom: the hyperparameters, the networks, the loss, the collector, the replay
buffer, the loop. TorchRL provides the loss (``SACLoss``: two Q-networks, the clipped double-Q
target, the entropy temperature learned toward ``-|A|``), the target update (``SoftUpdate``),
the collector and the buffer; the loop is :meth:`~soccerzoo.baselines.common.run.Run.train_off_policy`.

Defaults are the VSSS seed's Table II (learning rate 2.5e-5, batch 256, replay 5e5, discount
0.99, soft update 0.999, i.e. ``target <- 0.999 target + 0.001 online``) for the networks; each
environment's config file (``configs/<env>_sac.toml``) holds its own values.

**The temperature has a learning rate of its own** (``alpha_lr``). Table II gives one rate, for
the networks; learned at that rate (2.5e-5) the temperature cannot do its job: from
``alpha_init = 1`` it was still 0.91 after 17k frames, the policy's entropy at that of a uniform
action, and over a 200k-frame budget ``log alpha`` can move by at most ``lr`` per update
(Adam's step), so alpha cannot fall below about 0.3 and the entropy bonus outweighs the task
reward. The seed is silent on the temperature, so SoccerZoo takes SAC's standard values
(Haarnoja et al., 2018, "Soft Actor-Critic Algorithms and Applications"; Stable-Baselines3's
defaults): ``alpha_init = 1``, ``alpha_lr = 3e-4``, target entropy ``-|A|``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import torch
from torchrl.objectives import SACLoss, SoftUpdate, ValueEstimators

from .common.config import RunConfig
from .common.networks import gaussian_actor, q_critic
from .common.policy import Spaces
from .common.run import Run
from .common.torchrl_env import GROUP, group_keys

__all__ = ["Config", "build_policy", "train"]


@dataclass
class Config:
    """SAC's hyperparameters (the ``[sac]`` table of a config file)."""

    lr: float = 2.5e-5  # actor and critics (seed's Table II)
    alpha_lr: float = 3e-4  # the temperature's (SAC's standard value; the seed gives none, see the module docs)
    batch_size: int = 256
    buffer_size: int = 500_000
    gamma: float = 0.99
    target_update: float = 0.999  # SoftUpdate eps: target <- eps * target + (1 - eps) * online
    alpha_init: float = 1.0  # initial entropy temperature
    fixed_alpha: bool = False
    target_entropy: str | float = "auto"  # "auto": -(one agent's action size), the usual -|A|
    max_grad_norm: float = 0.0  # 0: no clipping


def build_policy(spaces: Spaces, config: RunConfig) -> Any:
    """The actor: a tanh-squashed Gaussian over every agent's action (deterministic = its mode)."""
    from torchrl.data import Bounded

    n = len(spaces.agents)
    spec = Bounded(-1.0, 1.0, (n, spaces.action_size))
    return gaussian_actor(spaces.obs_size, spaces.action_size, n, config.network, config.multiagent, spec)


def train(run: Run) -> dict[str, Any]:
    cfg: Config = run.config.algo_config
    spaces, n = run.spaces, len(run.spaces.agents)
    net, ma = run.config.network, run.config.multiagent

    # -- networks: the actor and two Q-networks (SACLoss copies the critic for the pair) --------
    actor = build_policy(spaces, run.config).to(run.device)
    critic = q_critic(spaces.obs_size, spaces.action_size, n, net, ma).to(run.device)
    with torch.no_grad():  # initialise lazy shapes once on a fake batch
        actor(run.env.fake_tensordict().to(run.device))

    # -- loss and target networks ----------------------------------------------------------
    loss = SACLoss(
        actor_network=actor,
        qvalue_network=critic,
        num_qvalue_nets=2,
        alpha_init=cfg.alpha_init,
        fixed_alpha=cfg.fixed_alpha,
        # per agent: log-probabilities are per agent, so "auto" is -(one agent's action size)
        target_entropy=-float(spaces.action_size) if cfg.target_entropy == "auto" else float(cfg.target_entropy),
    )
    loss.set_keys(
        log_prob=(GROUP, "action_log_prob"),
        **group_keys("state_action_value", "action", "reward", "done", "terminated"),
    )
    loss.make_value_estimator(ValueEstimators.TD0, gamma=cfg.gamma)
    target = SoftUpdate(loss, eps=cfg.target_update)
    optimisers = {
        "actor": torch.optim.Adam(loss.actor_network_params.flatten_keys().values(), lr=cfg.lr, fused=True),
        "qvalue": torch.optim.Adam(loss.qvalue_network_params.flatten_keys().values(), lr=cfg.lr, fused=True),
        "alpha": torch.optim.Adam([loss.log_alpha], lr=cfg.alpha_lr, fused=True),
    }

    # -- collector and replay buffer -------------------------------------------------------
    collector = run.collector(actor)
    buffer = run.replay_buffer(cfg.buffer_size, cfg.batch_size)

    # -- one gradient update -----------------------------------------------------------------
    def update(sample: Any) -> dict[str, float]:
        sample = sample.to(run.device)
        out = loss(sample)
        for optimiser in optimisers.values():
            optimiser.zero_grad()
        (out["loss_actor"] + out["loss_qvalue"] + out["loss_alpha"]).backward()
        if cfg.max_grad_norm > 0:
            torch.nn.utils.clip_grad_norm_(loss.parameters(), cfg.max_grad_norm)
        for optimiser in optimisers.values():
            optimiser.step()
        target.step()
        return {
            "actor": out["loss_actor"].item(),
            "qvalue": out["loss_qvalue"].item(),
            "alpha": out["alpha"].item(),
            "entropy": out["entropy"].item(),
        }

    # -- the loop ---------------------------------------------------------------------------
    modules = {"loss": loss, **{f"optim_{k}": v for k, v in optimisers.items()}}
    return run.train_off_policy(collector, buffer, update, policy=actor, modules=modules)
