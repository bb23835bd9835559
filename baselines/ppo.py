"""Proximal Policy Optimisation (Schulman et al., 2017) through rsl-rl-lib's ``OnPolicyRunner``.

Read top to bottom: the hyperparameters, the environment adapter, the runner (rsl-rl builds
the actor, the critic, the rollout storage and PPO's loss from ``train_cfg``), the loop. The
batched environment is presented as rsl-rl's ``VecEnv``
(:class:`~soccerzoo.baselines.common.rsl_rl_env.RslRlVecEnv`) with the agents folded into the
batch, so all agents share one policy (parameter sharing). rsl-rl-lib 5.x has continuous
action distributions only: PPO runs on the VSSS attacker and continuous full-match control.

Between chunks of learning iterations the run evaluates the deterministic policy (the
Gaussian's mean, clipped to [-1, 1]) on the held-out seeds and checkpoints it like every
other baseline. rsl-rl writes no log of its own (no ``log_dir``: no second TensorBoard folder,
no model files, no console tables): its losses, learning rate and action std reach the run's
loggers as ``loss/...`` and ``train/...`` scalars, averaged over each chunk. One iteration collects
``num_steps_per_env`` steps in every world; the budget ``train.steps`` counts world steps.
"""

from __future__ import annotations

import copy
import math
import time
from dataclasses import dataclass
from typing import Any

import torch
from tensordict import TensorDict
from tensordict.nn import TensorDictModule
from torch import nn

from .common.config import ConfigError, RunConfig
from .common.policy import Spaces
from .common.run import Run, set_rng_state
from .common.torchrl_env import GROUP

__all__ = ["Config", "build_policy", "train"]


@dataclass
class Config:
    """PPO's hyperparameters (the ``[ppo]`` table; rsl-rl-lib 5.5.1's defaults unless noted)."""

    num_steps_per_env: int = 24  # rollout length per world and iteration
    num_learning_epochs: int = 5
    num_mini_batches: int = 4
    clip_param: float = 0.2
    gamma: float = 0.99
    lam: float = 0.95
    value_loss_coef: float = 1.0
    entropy_coef: float = 0.01
    learning_rate: float = 1e-3
    max_grad_norm: float = 1.0
    schedule: str = "adaptive"  # "adaptive" (KL-driven learning rate) or "fixed"
    desired_kl: float = 0.01
    init_std: float = 1.0  # initial std of the Gaussian policy
    critic_state: bool = False  # give the critic the global state too (centralised value function)


def _train_cfg(cfg: Config, config: RunConfig) -> dict[str, Any]:
    from .common.rsl_rl_env import make_train_cfg

    hidden, activation = list(config.network.hidden), config.network.activation
    return make_train_cfg(
        num_steps_per_env=cfg.num_steps_per_env,
        save_interval=10**9,  # SoccerZoo checkpoints itself (with metadata)
        algorithm={
            "num_learning_epochs": cfg.num_learning_epochs,
            "num_mini_batches": cfg.num_mini_batches,
            "clip_param": cfg.clip_param,
            "gamma": cfg.gamma,
            "lam": cfg.lam,
            "value_loss_coef": cfg.value_loss_coef,
            "entropy_coef": cfg.entropy_coef,
            "learning_rate": cfg.learning_rate,
            "max_grad_norm": cfg.max_grad_norm,
            "schedule": cfg.schedule,
            "desired_kl": cfg.desired_kl,
        },
        actor={"hidden_dims": hidden, "activation": activation,
               "distribution_cfg": {"class_name": "GaussianDistribution", "init_std": cfg.init_std}},
        critic={"hidden_dims": hidden, "activation": activation},
    )  # fmt: skip


class _DeterministicActor(nn.Module):
    """rsl-rl's actor as a plain module: observations ``(*B, A, D)`` to the mean action in [-1, 1]."""

    def __init__(self, model: nn.Module):
        super().__init__()
        self.model = model

    def forward(self, observation: torch.Tensor) -> torch.Tensor:
        flat = observation.reshape(-1, observation.shape[-1])
        mean = self.model(TensorDict({"policy": flat}, batch_size=flat.shape[:1]), stochastic_output=False)
        return mean.clamp(-1.0, 1.0).reshape(*observation.shape[:-1], -1)


def _policy_module(model: nn.Module) -> TensorDictModule:
    return TensorDictModule(_DeterministicActor(model), in_keys=[(GROUP, "observation")], out_keys=[(GROUP, "action")])


def build_policy(spaces: Spaces, config: RunConfig) -> TensorDictModule:
    """The actor rsl-rl builds for this run (rebuilt here to load a checkpoint)."""
    from rsl_rl.models import MLPModel

    actor_cfg = copy.deepcopy(_train_cfg(config.algo_config, config)["actor"])
    actor_cfg.pop("class_name")
    obs = TensorDict({"policy": torch.zeros(1, spaces.obs_size)}, batch_size=(1,))
    model = MLPModel(obs, {"actor": ["policy"]}, "actor", spaces.action_size, **actor_cfg)
    return _policy_module(model)


def train(run: Run) -> dict[str, Any]:
    from rsl_rl.runners import OnPolicyRunner

    from .common.rsl_rl_env import RslRlVecEnv

    cfg: Config = run.config.algo_config
    if cfg.schedule not in ("adaptive", "fixed"):
        raise ConfigError(f"ppo.schedule must be 'adaptive' or 'fixed', got {cfg.schedule!r}")
    if run.config.train.frames_per_batch != run.config.train.num_envs * cfg.num_steps_per_env:
        raise ConfigError(
            f"PPO collects num_envs x num_steps_per_env = {run.config.train.num_envs * cfg.num_steps_per_env} steps "
            f"per iteration: set train.frames_per_batch to that (it is {run.config.train.frames_per_batch})"
        )
    if run.curriculum is not None:
        raise ConfigError("PPO here does not drive the VSSS curriculum; set curriculum.enabled = false")

    # -- the environment as rsl-rl's VecEnv (agents folded into the batch) ---------------------
    resume = run.resume_state
    if resume is None:
        vec_env = RslRlVecEnv(run.env.batched, critic_state=cfg.critic_state, seed=run.config.train.seed)
    else:  # the worlds built from the config, put back where the run was saved
        with run.restoring("the environment"):
            run.env.batched.load_state_dict(resume["env"]["batched"])
            vec_env = RslRlVecEnv(run.env.batched, critic_state=cfg.critic_state, restore=resume["vec_env"])

    # -- the runner: rsl-rl builds actor, critic, storage and PPO from train_cfg ---------------
    # no log_dir: the run's own log (and loggers) get rsl-rl's numbers through _IterationLog
    runner = OnPolicyRunner(vec_env, copy.deepcopy(_train_cfg(cfg, run.config)), log_dir=None, device=str(run.device))
    iterations = _IterationLog()
    runner.logger.log = iterations  # what rsl-rl hands its logger each iteration, kept for ours
    policy = _policy_module(runner.alg.actor)
    if resume is not None:
        with run.restoring("PPO's networks and optimiser"):
            runner.alg.load(resume["modules"]["ppo"], load_cfg=None, strict=True)
        runner.current_learning_iteration = resume["progress"]["updates"]
        with run.restoring("the random generators"):
            set_rng_state(resume["rng"])

    # -- the loop: learning iterations in chunks, evaluation and checkpoints between them ------
    train_cfg, progress = run.config.train, run.progress
    per_iteration = vec_env.num_worlds * cfg.num_steps_per_env
    per_update = cfg.num_learning_epochs * cfg.num_mini_batches  # gradient steps per iteration
    total_iterations = math.ceil(run.total_steps / per_iteration)
    chunk = max(1, min(train_cfg.eval_every or 10**12, train_cfg.checkpoint_every or 10**12) // per_iteration)
    run.start_clock()
    try:
        while progress.updates < total_iterations:
            n = min(chunk, total_iterations - progress.updates)
            chunk_start = time.perf_counter()
            runner.learn(num_learning_iterations=n)
            progress.updates += n
            progress.batches += n
            progress.steps = min(progress.updates * per_iteration, run.total_steps)
            scalars = {
                **iterations.scalars(),
                "speed/frames_per_s": n * per_iteration / max(time.perf_counter() - chunk_start, 1e-9),
                # mini-batch gradient steps per second of rsl-rl's learning time (returns included),
                # the off-policy loop's speed/updates_per_s for PPO
                "speed/updates_per_s": n * per_update / max(iterations.pop_learn_s(), 1e-9),
                "train/updates": progress.updates,
            }
            run.after_batch(scalars, policy, lambda: _resume_state(runner, vec_env))
    finally:
        run.stop_clock()
    return run.finish(policy, {})


class _IterationLog:
    """Stands in for rsl-rl's ``Logger.log``: keeps each iteration's losses, learning rate and
    action std; :meth:`scalars` gives their means since the last call, as the run logs them, and
    :meth:`pop_learn_s` the seconds rsl-rl spent learning (not collecting) since its last call."""

    def __init__(self) -> None:
        self._rows: list[dict[str, float]] = []
        self._learn_s = 0.0

    def __call__(self, *, loss_dict: dict[str, Any], learning_rate: float, action_std: Any, learn_time: float = 0.0,
                 **_: Any) -> None:  # fmt: skip
        row = {f"loss/{k}": float(v) for k, v in loss_dict.items()}
        row["train/learning_rate"] = float(learning_rate)
        row["train/action_std"] = float(torch.as_tensor(action_std).detach().float().mean())
        self._rows.append(row)
        self._learn_s += float(learn_time)

    def pop_learn_s(self) -> float:
        seconds, self._learn_s = self._learn_s, 0.0
        return seconds

    def scalars(self) -> dict[str, float]:
        rows, self._rows = self._rows, []
        names = sorted({k for row in rows for k in row})
        return {k: sum(r[k] for r in rows if k in r) / sum(1 for r in rows if k in r) for k in names}


def _resume_state(runner: Any, vec_env: Any) -> dict[str, Any]:
    """What resuming needs beyond the run's own state: PPO's networks and optimiser, the worlds."""
    return {
        "modules": {"ppo": runner.alg.save()},
        "env": {"batched": vec_env.batched.state_dict()},
        "vec_env": vec_env.snapshot(),
    }
