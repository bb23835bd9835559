"""Which environments the baselines train on, and how each is presented to TorchRL.

The environments are :mod:`soccerzoo.envs.catalog`'s, by the names ``soccerzoo train --env``
takes; their ``env_args`` are the keyword arguments of the environment's ``parallel_env``, and
the catalogue's training variants say which algorithms fit which:

| env | training env (TorchRL) | action space | algorithms |
|---|---|---|---|
| `vsss` | batched (:class:`BatchedTorchRLEnv`) | continuous (2) | ddpg, td3, sac, ppo |
| `corner_kick` | ParallelEnv through `PettingZooWrapper` | continuous (macro 2 / 5, continuous 5) | ddpg, td3, sac |
| `full_match` (`control="players"`) | batched | discrete (16) or continuous (6) | dqn; ddpg, td3, sac, ppo |
| `full_match` (`control="setplay"`) | ParallelEnv through `PettingZooWrapper` | discrete (C*) | dqn |

Evaluation always runs the PettingZoo ParallelEnv (the reference implementation of every
environment), one episode per held-out seed, so training adapters and evaluation cannot
disagree about what an episode is.

The macro corner kick's agents have different action sizes (crosser 2, kicker 5). TorchRL
stacks a group's actions, so :class:`TrainingView` gives every agent the largest box and
passes each agent the first components it takes: the crosser's last three outputs are
ignored (its critic learns they do not matter). This is documented in the configs that use it.
"""

from __future__ import annotations

import importlib
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from soccerzoo.envs import catalog

from .config import ConfigError

__all__ = [
    "ENVS",
    "EnvInfo",
    "env_info",
    "check_applicable",
    "make_parallel_env",
    "make_train_env",
    "TrainingView",
]


@dataclass(frozen=True)
class EnvInfo:
    """What the baselines need to know about one configuration of an environment."""

    name: str  # vsss | corner_kick | full_match
    env_id: str  # PettingZoo registry id
    module: str
    discrete: bool
    batched: bool  # has a batched API (the fast TorchRL path and rsl-rl)
    algorithms: tuple[str, ...]
    kind: str  # what the episodes are: "attacker", "corner", "match", "setplay"
    switch: str = ""  # the --env-arg under which the other algorithms apply ("": none)


# name -> (PettingZoo id, module), from the catalogue
ENVS = {e.name: (e.pettingzoo_id, e.module) for e in catalog.ENVIRONMENTS}


def env_info(env: str, env_args: dict[str, Any]) -> EnvInfo:
    """The :class:`EnvInfo` of ``env`` with ``env_args`` (``ConfigError`` for an unknown env)."""
    if env not in ENVS:
        raise ConfigError(f"env must be one of {list(ENVS)}, got {env!r}")
    entry = catalog.get(env)
    variant = entry.variant(env_args)
    return EnvInfo(env, entry.pettingzoo_id, entry.module, variant.discrete, variant.batched, variant.algorithms,
                   variant.kind, variant.switch)  # fmt: skip


def check_applicable(env: str, algo: str, env_args: dict[str, Any]) -> EnvInfo:
    """``ConfigError`` unless ``algo`` fits the action space of ``env`` with ``env_args``."""
    info = env_info(env, env_args)
    if algo not in info.algorithms:
        space = "discrete" if info.discrete else "continuous"
        hint = f"; with --env-arg {info.switch} the others apply" if info.switch else ""
        raise ConfigError(
            f"{algo} does not fit {env} with these arguments ({space} actions): "
            f"use one of {', '.join(info.algorithms)}{hint}"
        )
    return info


def make_parallel_env(env: str, env_args: dict[str, Any], **extra: Any) -> ParallelEnv:
    """The environment's PettingZoo ParallelEnv (for evaluation and the PettingZoo path).

    Arguments the environment refuses (an unknown keyword, a value out of range) raise
    :class:`ConfigError` with the environment's message: ``soccerzoo train``, ``evaluate`` and
    the leaderboard report it as an input error (exit code 2), not a traceback."""
    module = importlib.import_module(catalog.get(env).module)
    try:
        return module.parallel_env(**env_args, **extra)
    except TypeError as err:  # unknown keyword: say it is an env argument
        raise ConfigError(f"bad --env-arg for {env}: {err}") from None
    except ValueError as err:  # a value the environment refuses (it names it)
        raise ConfigError(f"{env}: {err}") from None


def _kernel_threads(device: str, threads: int) -> dict[str, int]:
    """The batched environment's ``num_threads`` on the CPU (a GPU's kernels take none)."""
    return {"num_threads": threads} if str(device).startswith("cpu") else {}


def make_train_env(
    env: str, env_args: dict[str, Any], *, num_envs: int, device: str, seed: int, threads: int = 1
) -> Any:
    """The TorchRL environment a baseline collects from, seeded with ``seed``.

    Batched environments become a :class:`BatchedTorchRLEnv` of ``num_envs`` worlds whose
    kernels run on ``threads`` CPU threads (the run's ``train.threads``, torch's too: on every
    core instead, Numba's waiting workers take the cores the gradient updates need, 2.5-8 times
    slower on a busy machine, ``benchmark/results/training_env_threads_default.json``); the
    others a ``PettingZooWrapper`` over :class:`TrainingView` (``num_envs`` copies in a
    ``SerialEnv`` when more than one). Both give the group ``"agents"`` and an
    ``("agents", "episode_reward")`` running return.
    """
    from torchrl.envs import RewardSum, SerialEnv, TransformedEnv
    from torchrl.envs.libs.pettingzoo import PettingZooWrapper

    from .torchrl_env import GROUP, BatchedTorchRLEnv

    info = env_info(env, env_args)
    if info.batched:
        module = importlib.import_module(info.module)
        try:
            batched = module.batched_env(num_envs, device, **{**_kernel_threads(device, threads), **env_args})
        except TypeError as err:
            raise ConfigError(f"bad --env-arg for {env}: {err}") from None
        except ValueError as err:  # a value the environment refuses (it names it), as make_parallel_env
            raise ConfigError(f"{env}: {err}") from None
        train_env = BatchedTorchRLEnv(batched)
    else:
        if device != "cpu":
            raise ConfigError(f"{env} with these arguments runs on the CPU only (no batched API); use --device cpu")

        def one() -> Any:
            view = TrainingView(make_parallel_env(env, env_args))
            with warnings.catch_warnings():
                # TorchRL names the one PettingZoo version it was tested with; SoccerZoo tests the
                # wrapper on its own environments (tests/test_clients.py), so the notice is noise
                warnings.filterwarnings("ignore", message="PettingZoo in TorchRL is tested", category=UserWarning)
                return PettingZooWrapper(
                    view, group_map={GROUP: list(view.possible_agents)}, categorical_actions=True, use_mask=False
                )

        base = one() if num_envs == 1 else SerialEnv(num_envs, one)
        train_env = TransformedEnv(base, RewardSum(in_keys=[(GROUP, "reward")], out_keys=[(GROUP, "episode_reward")]))
    train_env.set_seed(seed)
    return train_env


class TrainingView(ParallelEnv):
    """A ParallelEnv as training sees it: one action box for all agents, numeric infos only.

    ``PettingZooWrapper`` turns infos into tensors and stacks a group's spaces, so this view
    keeps only ``action_mask`` in the infos (the rest are strings, lists and nested
    statistics that evaluation reads from the environment itself) and pads smaller action
    boxes to the largest (the extra components are dropped before the environment sees them).
    """

    def __init__(self, env: ParallelEnv):
        self.env = env
        self.possible_agents = list(env.possible_agents)
        self.metadata = getattr(env, "metadata", {})
        self.render_mode = None
        boxes = [env.action_space(a) for a in self.possible_agents]
        self._sizes: dict[str, int] | None = None
        if all(isinstance(b, spaces.Box) for b in boxes) and len({b.shape for b in boxes}) > 1:
            width = max(b.shape[0] for b in boxes)
            self._sizes = {a: b.shape[0] for a, b in zip(self.possible_agents, boxes)}
            self._padded = spaces.Box(-1.0, 1.0, (width,), np.float32)
        self._mask_size = {}

    @property
    def agents(self) -> list[str]:
        return self.env.agents

    def observation_space(self, agent: str) -> spaces.Space:
        return self.env.observation_space(agent)

    def action_space(self, agent: str) -> spaces.Space:
        return self._padded if self._sizes is not None else self.env.action_space(agent)

    def reset(self, seed: int | None = None, options: dict | None = None) -> tuple[dict, dict]:
        obs, infos = self.env.reset(seed=seed, options=options)
        return obs, self._infos(infos)

    def step(self, actions: dict[str, Any]) -> tuple[dict, dict, dict, dict, dict]:
        if self._sizes is not None:
            actions = {a: np.asarray(act)[: self._sizes[a]] for a, act in actions.items()}
        obs, rewards, terminations, truncations, infos = self.env.step(actions)
        return obs, rewards, terminations, truncations, self._infos(infos)

    def state(self) -> np.ndarray:
        return self.env.state()

    def close(self) -> None:
        self.env.close()

    def _infos(self, infos: dict[str, dict]) -> dict[str, dict]:
        out = {}
        for agent, info in infos.items():
            mask = info.get("action_mask") if isinstance(info, dict) else None
            out[agent] = {} if mask is None else {"action_mask": np.asarray(mask, dtype=np.int8)}
        return out


PolicyFn = Callable[[dict[str, np.ndarray], dict[str, dict]], dict[str, Any]]
