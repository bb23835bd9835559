"""The networks of the baselines, all built on TorchRL's ``MultiAgentMLP``.

Every network maps per-agent inputs ``(*B, A, in)`` to per-agent outputs ``(*B, A, out)``.
With one agent this is a plain MLP; with several, ``share_params`` chooses one set of weights
for all agents or one per agent, and ``centralised`` (critics only) lets every agent's output
see all agents' inputs (MADDPG / MATD3 / MASAC); see
:class:`~soccerzoo.baselines.common.config.MultiAgentSettings`.
"""

from __future__ import annotations

import torch
from tensordict.nn import NormalParamExtractor, TensorDictModule, TensorDictSequential
from torch import nn
from torchrl.modules import MLP, AdditiveGaussianModule, MultiAgentMLP, ProbabilisticActor, TanhDelta, TanhNormal

from .config import MultiAgentSettings, NetworkSettings
from .torchrl_env import GROUP

__all__ = ["mlp", "deterministic_actor", "gaussian_noise", "gaussian_actor", "q_critic", "q_network", "ACTIVATIONS"]

ACTIVATIONS = {"relu": nn.ReLU, "tanh": nn.Tanh, "elu": nn.ELU}

OBS = (GROUP, "observation")
ACTION = (GROUP, "action")


def mlp(n_in: int, n_out: int, n_agents: int, net: NetworkSettings, *, share: bool, centralised: bool) -> nn.Module:
    """``MultiAgentMLP`` with the run's hidden layers.

    Shared weights without centralisation (and any single agent) need nothing of
    ``MultiAgentMLP``'s: TorchRL's plain ``MLP`` applies to the last dimension of ``(*B, A, in)``
    the same way and is measured 7% faster in a SAC update (benchmark.training).
    """
    if (share or n_agents == 1) and not centralised:
        return MLP(in_features=n_in, out_features=n_out, num_cells=list(net.hidden),
                   activation_class=ACTIVATIONS[net.activation])  # fmt: skip
    return MultiAgentMLP(
        n_agent_inputs=n_in,
        n_agent_outputs=n_out,
        n_agents=n_agents,
        centralized=centralised,
        share_params=share,
        num_cells=list(net.hidden),
        activation_class=ACTIVATIONS[net.activation],
    )


def deterministic_actor(
    obs_size: int, action_size: int, n_agents: int, net: NetworkSettings, ma: MultiAgentSettings, action_spec
) -> ProbabilisticActor:
    """DDPG/TD3's actor: ``tanh`` of an MLP, so actions lie in [-1, 1] (TorchRL's ``TanhDelta``)."""
    body = TensorDictModule(
        mlp(obs_size, action_size, n_agents, net, share=ma.share_params, centralised=False),
        in_keys=[OBS],
        out_keys=[(GROUP, "param")],
    )
    return ProbabilisticActor(
        body,
        spec=action_spec,
        in_keys=[(GROUP, "param")],
        out_keys=[ACTION],
        distribution_class=TanhDelta,
        distribution_kwargs={"low": -1.0, "high": 1.0},
        return_log_prob=False,
    )


def gaussian_noise(action_spec, sigma: float) -> AdditiveGaussianModule:
    """DDPG/TD3's exploration: constant Gaussian noise of std ``sigma`` on the actions, clipped to the box."""
    return AdditiveGaussianModule(spec=action_spec, sigma_init=sigma, sigma_end=sigma, action_key=ACTION)


def gaussian_actor(
    obs_size: int, action_size: int, n_agents: int, net: NetworkSettings, ma: MultiAgentSettings, action_spec
) -> ProbabilisticActor:
    """SAC's actor: a ``TanhNormal`` whose mean and scale come from one MLP."""
    body = TensorDictModule(
        nn.Sequential(
            mlp(obs_size, 2 * action_size, n_agents, net, share=ma.share_params, centralised=False),
            NormalParamExtractor(),  # splits the output into loc and a positive scale
        ),
        in_keys=[OBS],
        out_keys=[(GROUP, "loc"), (GROUP, "scale")],
    )
    return ProbabilisticActor(
        body,
        spec=action_spec,
        in_keys=[(GROUP, "loc"), (GROUP, "scale")],
        out_keys=[ACTION],
        distribution_class=TanhNormal,
        distribution_kwargs={"low": -1.0, "high": 1.0},
        return_log_prob=True,
        log_prob_key=(GROUP, "action_log_prob"),
    )


class _Concat(nn.Module):
    """Observation and action side by side: a critic's input."""

    def forward(self, observation: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        return torch.cat([observation, action], dim=-1)


def q_critic(
    obs_size: int, action_size: int, n_agents: int, net: NetworkSettings, ma: MultiAgentSettings
) -> TensorDictSequential:
    """``Q(s, a)`` per agent, independent or centralised (``ma.critic``)."""
    return TensorDictSequential(
        TensorDictModule(_Concat(), in_keys=[OBS, ACTION], out_keys=[(GROUP, "obs_action")]),
        TensorDictModule(
            mlp(
                obs_size + action_size,
                1,
                n_agents,
                net,
                share=ma.share_params,
                centralised=ma.critic == "centralised",
            ),
            in_keys=[(GROUP, "obs_action")],
            out_keys=[(GROUP, "state_action_value")],
        ),
    )


def q_network(
    obs_size: int, num_actions: int, n_agents: int, net: NetworkSettings, ma: MultiAgentSettings
) -> nn.Module:
    """DQN's ``Q(s, .)``: one value per discrete action (independent learners: IQL)."""
    return mlp(obs_size, num_actions, n_agents, net, share=ma.share_params, centralised=False)
