"""Deep Q-Networks (Mnih et al., 2015) on TorchRL: DQN and independent Q-learners (IQL).

Read top to bottom: the hyperparameters, the network, the loss, the exploration, the
collector, the replay buffer, the loop. TorchRL provides the greedy policy over Q-values with
action masks (``QValueModule``), the loss (``DQNLoss``, optionally double DQN), the target
network update (``HardUpdate`` every ``target_update_interval`` updates, or ``SoftUpdate``),
epsilon-greedy exploration (``EGreedyModule``, masked), the collector and the buffer.

Where it runs: set-play selection (``full_match`` with ``control="setplay"``: the seed's DQN
picks one of the C* clusters at each decision; a masked cluster is never chosen) and
full-match discrete per-player control (16 skills, masked kicks).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import torch
from tensordict.nn import TensorDictModule, TensorDictSequential
from torchrl.data import Categorical
from torchrl.modules import EGreedyModule, QValueModule
from torchrl.objectives import DQNLoss, HardUpdate, SoftUpdate, ValueEstimators

from .common.config import ConfigError, RunConfig
from .common.networks import q_network
from .common.policy import Spaces
from .common.run import Run
from .common.torchrl_env import GROUP, group_keys

__all__ = ["Config", "build_policy", "train"]


@dataclass
class Config:
    """DQN's hyperparameters (the ``[dqn]`` table of a config file)."""

    lr: float = 2.5e-4
    batch_size: int = 128
    buffer_size: int = 100_000
    gamma: float = 0.99
    double_dqn: bool = True
    target_update: str = "hard"  # "hard": copy every target_update_interval updates; "soft": SoftUpdate(eps)
    target_update_interval: int = 500
    target_update_eps: float = 0.995
    eps_init: float = 1.0  # epsilon-greedy, annealed linearly over eps_steps environment steps
    eps_end: float = 0.05
    eps_steps: int = 50_000
    max_grad_norm: float = 10.0  # 0: no clipping


def build_policy(spaces: Spaces, config: RunConfig) -> Any:
    """The Q-network and its greedy policy over the allowed actions (``action_mask``)."""
    n = len(spaces.agents)
    net = q_network(spaces.obs_size, spaces.action_size, n, config.network, config.multiagent)
    return TensorDictSequential(
        TensorDictModule(net, in_keys=[(GROUP, "observation")], out_keys=[(GROUP, "action_value")]),
        QValueModule(
            action_space="categorical",
            action_value_key=(GROUP, "action_value"),
            action_mask_key=(GROUP, "action_mask"),
            out_keys=[(GROUP, "action"), (GROUP, "action_value"), (GROUP, "chosen_action_value")],
            spec=Categorical(spaces.action_size),  # per agent: the agents are a batch dimension here
        ),
    )


def train(run: Run) -> dict[str, Any]:
    cfg: Config = run.config.algo_config
    if cfg.target_update not in ("hard", "soft"):
        raise ConfigError(f"dqn.target_update must be 'hard' or 'soft', got {cfg.target_update!r}")
    action_spec = run.env.full_action_spec[GROUP, "action"]

    # -- network: Q-values of every action, greedy over the allowed ones ---------------------
    policy = build_policy(run.spaces, run.config).to(run.device)

    # -- loss and target network -----------------------------------------------------------
    loss = DQNLoss(policy, action_space=action_spec, delay_value=True, double_dqn=cfg.double_dqn, loss_function="l2")
    loss.set_keys(
        value=(GROUP, "chosen_action_value"),
        **group_keys("action_value", "action", "reward", "done", "terminated"),
    )
    loss.make_value_estimator(ValueEstimators.TD0, gamma=cfg.gamma)
    if cfg.target_update == "hard":
        target = HardUpdate(loss, value_network_update_interval=cfg.target_update_interval)
    else:
        target = SoftUpdate(loss, eps=cfg.target_update_eps)
    optimiser = torch.optim.Adam(loss.parameters(), lr=cfg.lr, fused=True)

    # -- exploration: epsilon-greedy over the allowed actions --------------------------------
    greedy = EGreedyModule(
        spec=action_spec,
        eps_init=cfg.eps_init,
        eps_end=cfg.eps_end,
        annealing_num_steps=cfg.eps_steps,
        action_key=(GROUP, "action"),
        action_mask_key=(GROUP, "action_mask"),
    )
    explore = TensorDictSequential(policy, greedy)

    # -- collector and replay buffer -------------------------------------------------------
    collector = run.collector(explore)
    buffer = run.replay_buffer(cfg.buffer_size, cfg.batch_size)

    # -- one gradient update -----------------------------------------------------------------
    def update(sample: Any) -> dict[str, float]:
        sample = sample.to(run.device)
        value_loss = loss(sample)["loss"]
        optimiser.zero_grad()
        value_loss.backward()
        if cfg.max_grad_norm > 0:
            torch.nn.utils.clip_grad_norm_(loss.parameters(), cfg.max_grad_norm)
        optimiser.step()
        target.step()
        return {"q": value_loss.item(), "epsilon": float(greedy.eps)}

    # -- the loop ---------------------------------------------------------------------------
    modules = {"loss": loss, "optim": optimiser, "greedy": greedy, "target": _UpdaterState(target)}
    return run.train_off_policy(collector, buffer, update, policy=policy, modules=modules, explore=greedy)


class _UpdaterState:
    """HardUpdate's step counter as a state dict, so a resumed run copies on the same steps."""

    def __init__(self, updater: Any):
        self.updater = updater

    def state_dict(self) -> dict[str, int]:
        return {"counter": int(getattr(self.updater, "counter", 0))}

    def load_state_dict(self, state: dict[str, int]) -> None:
        if hasattr(self.updater, "counter"):
            self.updater.counter = int(state["counter"])
