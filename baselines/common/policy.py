"""A trained network as a PettingZoo policy, and back from a checkpoint.

:class:`Spaces` records what a run's networks were built for (it goes into every checkpoint);
:class:`TorchPolicy` turns a TorchRL policy module into ``(obs, infos) -> actions`` over the
PettingZoo environment (deterministic: the mean of SAC's Gaussian, no exploration noise,
greedy Q-values), which is how evaluation plays.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
import torch
from torchrl.envs.utils import ExplorationType, set_exploration_type

from soccerzoo.envs.engine.validation import excerpt

from .torchrl_env import GROUP

__all__ = ["Spaces", "spaces_of", "TorchPolicy", "load_policy", "SPACES_LIMITS"]

# What a checkpoint's spaces may describe (the largest environment has 22 players and a few
# hundred features; set-play selection a few hundred actions): a file cannot make the loader
# build networks of any size.
SPACES_LIMITS = {"agents": 22, "obs_size": 100_000, "action_size": 10_000}


@dataclass(frozen=True)
class Spaces:
    """The shapes a run's networks take and give (stored in checkpoints)."""

    agents: list[str]
    obs_size: int
    discrete: bool
    action_size: int  # continuous: the (padded) action size; discrete: the number of actions
    agent_action_sizes: list[int]  # continuous: each agent's own size (<= action_size)

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Spaces:
        """The inverse of :meth:`to_dict`; ``ValueError`` naming the field that is missing,
        unknown, of the wrong type or outside :data:`SPACES_LIMITS`."""
        fields = ("agents", "obs_size", "discrete", "action_size", "agent_action_sizes")
        if not isinstance(data, dict) or set(data) != set(fields):
            got = sorted(map(str, data)) if isinstance(data, dict) else type(data).__name__
            raise ValueError(f"spaces must hold exactly {list(fields)}, got {excerpt(got)}")
        agents, sizes = data["agents"], data["agent_action_sizes"]
        if not isinstance(agents, list) or not 1 <= len(agents) <= SPACES_LIMITS["agents"] \
                or not all(isinstance(a, str) and a for a in agents) or len(set(agents)) != len(agents):  # fmt: skip
            raise ValueError(
                f"spaces.agents must be 1 to {SPACES_LIMITS['agents']} distinct names, got {excerpt(agents)}"
            )
        obs_size = _count("obs_size", data["obs_size"], SPACES_LIMITS["obs_size"])
        action_size = _count("action_size", data["action_size"], SPACES_LIMITS["action_size"])
        if not isinstance(data["discrete"], bool):
            raise ValueError(f"spaces.discrete must be true or false, got {excerpt(data['discrete'])}")
        if not isinstance(sizes, list) or len(sizes) != len(agents):
            raise ValueError(f"spaces.agent_action_sizes must be one size per agent, got {excerpt(sizes)}")
        sizes = [_count("agent_action_sizes", size, action_size) for size in sizes]
        return cls(list(agents), obs_size, data["discrete"], action_size, sizes)


def _count(name: str, value: Any, limit: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or not 1 <= value <= limit:
        raise ValueError(f"spaces.{name} must be an integer in [1, {limit}], got {excerpt(value)}")
    return value


def spaces_of(train_env: Any, parallel_env: Any) -> Spaces:
    """The :class:`Spaces` of a TorchRL training env (and the ParallelEnv it presents)."""
    obs_spec = train_env.observation_spec[GROUP, "observation"]
    action_spec = train_env.full_action_spec[GROUP, "action"]
    agents = list(parallel_env.possible_agents)
    discrete = not action_spec.dtype.is_floating_point
    if discrete:
        size = int(action_spec.space.n)
        own = [size] * len(agents)
    else:
        size = int(action_spec.shape[-1])
        own = [int(parallel_env.action_space(a).shape[0]) for a in agents]
    return Spaces(agents, int(obs_spec.shape[-1]), discrete, size, own)


class TorchPolicy:
    """``(obs, infos) -> actions`` of a TorchRL policy module over the PettingZoo env."""

    def __init__(self, module: Any, spaces: Spaces, device: str | torch.device = "cpu"):
        self.module = module
        self.spaces = spaces
        self.device = torch.device(device)

    def __call__(self, obs: dict[str, np.ndarray], infos: dict[str, dict]) -> dict[str, Any]:
        agents = self.spaces.agents
        missing = [a for a in obs if a not in agents]
        if missing:
            raise ValueError(f"the policy was trained for agents {agents}, not {missing}")
        for agent, value in obs.items():
            if np.shape(value) != (self.spaces.obs_size,):
                raise ValueError(
                    f"the policy was trained on observations of shape ({self.spaces.obs_size},); "
                    f"{agent}'s has shape {np.shape(value)} (different environment arguments?)"
                )
        stacked = np.stack([np.asarray(obs.get(a, np.zeros(self.spaces.obs_size)), np.float32) for a in agents])
        group = {"observation": torch.as_tensor(stacked, device=self.device).unsqueeze(0)}
        if self.spaces.discrete:
            masks = [infos.get(a, {}).get("action_mask") for a in agents]
            mask = np.stack([np.ones(self.spaces.action_size) if m is None or not np.any(m) else m for m in masks])
            group["action_mask"] = torch.as_tensor(mask > 0, device=self.device).unsqueeze(0)
        from tensordict import TensorDict

        td = TensorDict({GROUP: TensorDict(group, batch_size=(1, len(agents)))}, batch_size=(1,))
        with torch.no_grad(), set_exploration_type(ExplorationType.DETERMINISTIC):
            td = self.module(td)
        action = td.get((GROUP, "action"))[0].cpu().numpy()
        out = {}
        for i, agent in enumerate(agents):
            if agent not in obs:
                continue
            if self.spaces.discrete:
                out[agent] = int(action[i])
            else:
                out[agent] = action[i, : self.spaces.agent_action_sizes[i]].astype(np.float32)
        return out


def load_policy(path: str, *, env: str | None = None) -> tuple[TorchPolicy, dict[str, Any]]:
    """The policy of a checkpoint, rebuilt by its algorithm, and the checkpoint's metadata."""
    from ..registry import algorithm_module
    from .checkpoint import CheckpointError, load_checkpoint
    from .config import ConfigError, RunConfig

    payload = load_checkpoint(path, env=env)
    meta = payload["metadata"]
    try:
        config = RunConfig.from_dict(meta["config"], source=f"{path} (metadata)")
        spaces = Spaces.from_dict(meta["spaces"])
    except (ConfigError, TypeError, ValueError, AttributeError) as err:
        raise CheckpointError(
            f"{path}: its metadata does not describe a run this SoccerZoo can rebuild: {err}"
        ) from None
    weights = payload["state"]["policy"]
    needed, held = _least_weights(spaces, config.network.hidden), sum(t.numel() for t in weights.values())
    if needed > held:  # refused before building: a file cannot make the loader allocate a huge network
        raise CheckpointError(f"{path}: the policy weights do not fit the network its config describes "
                              f"(at least {needed} weights; the file holds {held})")  # fmt: skip
    module = algorithm_module(config.algo).build_policy(spaces, config)
    try:
        module.load_state_dict(weights)
    except (RuntimeError, KeyError, TypeError, AttributeError) as err:
        raise CheckpointError(
            f"{path}: the policy weights do not fit the network its config describes: {err}"
        ) from None
    module.eval()
    return TorchPolicy(module, spaces), meta


def _least_weights(spaces: Spaces, hidden: list[int]) -> int:
    """A lower bound on the weights of any policy network with these hidden layers: the
    input layer, the hidden-to-hidden matrices and one output per last unit."""
    return spaces.obs_size * hidden[0] + sum(a * b for a, b in zip(hidden, hidden[1:])) + hidden[-1]
