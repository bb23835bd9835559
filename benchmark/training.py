"""Training throughput: frames/s and updates/s of every SoccerZoo baseline, at several scales,
beside Stable-Baselines3's SAC.

    python -m soccerzoo.benchmark.training [--steps 4096] [--ppo-steps 24576]
                                           [--updates-per-frame U] [--random-frames N]
                                           [--env-threads {row,default}]
                                           [--rows sac sb3-sac ...] [--json FILE]

Every row trains on the CPU through ``soccerzoo.baselines.train.train`` (SoccerZoo's rows) or
Stable-Baselines3 (``sb3-*``), in a fresh process of its own (so torch's thread setting of one
row cannot leak into the next). SoccerZoo's rows train the shipped ``configs/ENV_ALGO.toml``
on the batched environment (``BatchedTorchRLEnv``; PPO through rsl-rl's ``VecEnv``), with
evaluation, checkpoints and the curriculum switched off (the VSSS attacker at
``difficulty=0.0``) and the worlds of the row:

| row | what trains | worlds | threads |
|---|---|---|---|
| ``dqn`` | DQN on the full match [1], ``configs/full_match_dqn.toml`` | 16 | 1 |
| ``dqn-256worlds`` | the same | 256 | 1 |
| ``ddpg`` | DDPG on the VSSS attacker, ``configs/vsss_ddpg.toml`` | 16 | 1 |
| ``ddpg-256worlds`` | the same | 256 | 1 |
| ``td3`` | TD3 on the VSSS attacker, ``configs/vsss_td3.toml`` | 16 | 1 |
| ``td3-256worlds`` | the same | 256 | 1 |
| ``sac`` | SAC (TorchRL ``SACLoss``) on the VSSS attacker, ``configs/vsss_sac.toml`` | 16 | 1 |
| ``sac-2threads`` | the same with ``--set train.threads=2`` | 16 | 2 |
| ``sac-256worlds`` | the same as ``sac`` | 256 | 1 |
| ``ppo`` | PPO through rsl-rl-lib on the VSSS attacker, ``configs/vsss_ppo.toml`` [2] | 64 | 1 |
| ``ppo-4096worlds`` | the same (rsl-rl's usual scale: 98,304 frames per iteration) | 4096 | 1 |
| ``sb3-sac`` | Stable-Baselines3's SAC on ``gymnasium.make(GYM_ID, difficulty=0.0)`` [3] | 1 env | 1 |
| ``sb3-sac-vec16`` | the same on a ``DummyVecEnv`` of 16 such envs | 16 envs | 1 |

[1] ``full_match`` with ``control="players"``, ``action_type="discrete"``: the 11 left players
(one shared Q-network) against the medium team.
[2] 24 steps per world and iteration, 5 epochs x 4 mini-batches.
[3] ``GYM_ID = "soccerzoo/VSSSAttacker-v0"``; one env is what the seeds trained with.

**Scale.** The off-policy rows keep their config's batch at every scale: 256 frames and the
config's updates after each (64 for DDPG, TD3 and SAC, 16 for DQN), so the learner's schedule
and updates per frame are the same at 16 worlds (16 steps of each world per batch) and at 256
(one step of each); only where the frames come from changes. PPO's iteration is
``num_steps_per_env`` (24) steps of every world (``train.frames_per_batch`` set to worlds x
24): 1,536 frames at 64 worlds, 98,304 at 4096, each learned on for the same 5 epochs x 4
mini-batches (so 64 times the samples per gradient step at 4096 worlds, and 1/64 the
updates per frame).

**Threads.** A row's ``threads`` are torch's (``train.threads``) and the batched
environment's kernels', as ``soccerzoo train`` runs them (``--env-threads row``, the default).
``--env-threads default`` leaves the environment on its own default instead, every core once it
has 64 worlds or more, as ``soccerzoo train`` did before it passed ``train.threads`` on: Numba's
OpenMP workers then wait for the next step spinning on the cores torch's updates need
(``benchmark/results/training_env_threads_default.json`` is such a run of the rows it affects,
2.5-8 times slower on a busy machine). Each row records the environment's threads as
``env_threads``.

Both SACs have the same networks (two hidden layers of 256, ReLU, for the actor and each of
the two Q-networks), batch 256, replay 5e5, learning rate 2.5e-5, discount 0.99, soft update
0.001, a learned temperature starting at 1 with target entropy -2, the same number of random
frames before learning starts (``learning_starts`` = SoccerZoo's ``init_random_frames``) and
the same gradient updates per frame (SoccerZoo's 64 updates per 256-frame batch = 0.25; SB3
gets ``gradient_steps / train_freq`` equal to it: ``train_freq=4, gradient_steps=1`` with one
env, ``train_freq=1, gradient_steps=4`` with 16). ``--updates-per-frame`` and
``--random-frames`` set every off-policy row's (default: each row's config; SB3's rows take
SoccerZoo SAC's).

**What is timed.** Only the steady state: the random-action phase and a warm-up are
excluded (the first batch followed by updates, 256 frames, in SoccerZoo's off-policy rows;
the first 256 frames after ``learning_starts`` in SB3's; PPO's first iteration). A
*frame* is one environment step of one world (agents not multiplied: a DQN frame is a step
of a match, with 11 players' transitions), the same unit in every row. SoccerZoo rows: the
run's own ``speed/frames_per_s`` and ``speed/updates_per_s`` records in ``OUT/log.jsonl``
(a temporary folder), summed over the timed batches: ``frames_per_s`` over each batch's
collection, storage and updates, ``ms_per_update`` over the updates alone (replay sampling
included; PPO: rsl-rl's learning time, returns and advantages included), and
``collect_frames_per_s`` over what is left (stepping the worlds, the policy's actions,
storing). SB3 rows: a callback takes the clock, frames and update count at the start of the
first rollout past the warm-up (just after the previous rollout's updates) and at the end of
training, so whole rollouts are timed; ``SAC.train`` is timed on its own for ms/update. PPO's
updates are its mini-batch gradient steps (epochs x mini-batches per iteration, of a quarter
of the iteration's frames each), not comparable one for one with the off-policy updates of
a fixed batch (128 for DQN, 256 otherwise).

**The report.** ``comparison``: SoccerZoo's SAC against SB3's at equal updates per frame,
and **the target** (the project's issue): SoccerZoo's SAC on one thread at least twice the
frames/s of SB3's SAC with one env (row ``sb3-sac``, what the seeds trained with).
``sb3-sac-vec16`` is shown as the fairer comparison for collection (16 envs per step, like
SoccerZoo's 16 worlds). ``scaling``: each large-scale row against its config's scale
(``ALGO-256worlds / ALGO``, ``ppo-4096worlds / ppo``), the ratios of frames/s, updates/s and
collection frames/s. Where updates per frame are as high as 0.25, the off-policy learners
spend almost all their time in gradient updates, so frames/s is close to
``1 / (updates/frame x s/update)`` whatever the number of worlds.

**Measured figures** are not kept here: ``--json FILE`` writes the report (machine, cores,
load average at the start, versions, date, commit, the command, settings, every row) and the
committed one is ``benchmark/results/training.json``, which the documentation's *Measured
performance* page renders (``docs/hooks.py``, ``training_results``). Measure on an otherwise
idle machine: the start prints ``os.cpu_count()`` and the load average, and warns when the
machine is busy. Stable-Baselines3 is optional (``pip install 'soccerzoo[bench]'``); without
it its rows are skipped.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import contextlib  # noqa: E402
import datetime  # noqa: E402
import importlib.util  # noqa: E402
import io  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import multiprocessing  # noqa: E402
import platform  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
import warnings  # noqa: E402
from collections.abc import Callable, Iterator  # noqa: E402
from concurrent.futures import ProcessPoolExecutor  # noqa: E402
from dataclasses import dataclass  # noqa: E402
from fractions import Fraction  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

__all__ = [
    "ROWS",
    "SB3_MISSING",
    "ENV_THREADS",
    "sac_settings",
    "sb3_schedule",
    "run_row",
    "run_benchmark",
    "format_table",
    "check_report",
    "machine_info",
    "main",
]

ROWS = {
    "dqn": "SoccerZoo DQN, full match (11 players, discrete), 16 worlds",
    "dqn-256worlds": "SoccerZoo DQN, full match (11 players, discrete), 256 worlds",
    "ddpg": "SoccerZoo DDPG, VSSS attacker, 16 worlds",
    "ddpg-256worlds": "SoccerZoo DDPG, VSSS attacker, 256 worlds",
    "td3": "SoccerZoo TD3, VSSS attacker, 16 worlds",
    "td3-256worlds": "SoccerZoo TD3, VSSS attacker, 256 worlds",
    "sac": "SoccerZoo SAC, VSSS attacker, 16 worlds",
    "sac-2threads": "SoccerZoo SAC, VSSS attacker, 16 worlds",
    "sac-256worlds": "SoccerZoo SAC, VSSS attacker, 256 worlds",
    "ppo": "SoccerZoo PPO (rsl-rl), VSSS attacker, 64 worlds x 24 steps",
    "ppo-4096worlds": "SoccerZoo PPO (rsl-rl), VSSS attacker, 4096 worlds x 24 steps",
    "sb3-sac": "SB3 SAC, gymnasium.make, 1 env",
    "sb3-sac-vec16": "SB3 SAC, DummyVecEnv of 16",
}


@dataclass(frozen=True)
class _Spec:
    """What a SoccerZoo row trains: ``configs/{env}_{algo}.toml`` at ``worlds`` (``None``: the config's)."""

    env: str
    algo: str
    worlds: int | None = None
    threads: int = 1


SPECS = {
    "dqn": _Spec("full_match", "dqn"),
    "dqn-256worlds": _Spec("full_match", "dqn", 256),
    "ddpg": _Spec("vsss", "ddpg"),
    "ddpg-256worlds": _Spec("vsss", "ddpg", 256),
    "td3": _Spec("vsss", "td3"),
    "td3-256worlds": _Spec("vsss", "td3", 256),
    "sac": _Spec("vsss", "sac"),
    "sac-2threads": _Spec("vsss", "sac", threads=2),
    "sac-256worlds": _Spec("vsss", "sac", 256),
    "ppo": _Spec("vsss", "ppo"),
    "ppo-4096worlds": _Spec("vsss", "ppo", 4096),
}
SB3_ROWS = ("sb3-sac", "sb3-sac-vec16")
SB3_MISSING = "stable-baselines3 is not installed: pip install 'soccerzoo[bench]' to add its rows"
ENV_THREADS = ("row", "default")  # the batched env's kernels on the row's threads, or on the env's default
GYM_ID = "soccerzoo/VSSSAttacker-v0"
DIFFICULTY = 0.0
TARGET = 2.0  # SoccerZoo SAC (1 thread) / SB3 SAC (1 env) frames/s, at equal updates per frame
# each large-scale row against its config's scale
SCALING = (("dqn-256worlds", "dqn"), ("ddpg-256worlds", "ddpg"), ("td3-256worlds", "td3"),
           ("sac-256worlds", "sac"), ("ppo-4096worlds", "ppo"))  # fmt: skip
_UNTIMED = ("train.eval_every=0", "train.eval_episodes=1", "curriculum.enabled=false", "train.checkpoint_every=0")


def sac_settings() -> dict[str, Any]:
    """SoccerZoo SAC's shipped VSSS config: the numbers both SAC rows share."""
    from soccerzoo.baselines.common.config import load_config

    cfg = load_config(env="vsss", algo="sac")
    train, sac = cfg.train, cfg.algo_config
    return {
        "frames_per_batch": train.frames_per_batch,
        "updates_per_batch": train.updates_per_batch,
        "updates_per_frame": train.updates_per_batch / train.frames_per_batch,
        "init_random_frames": train.init_random_frames,
        "num_envs": train.num_envs,
        "batch_size": sac.batch_size,
        "buffer_size": sac.buffer_size,
        "lr": sac.lr,
        "gamma": sac.gamma,
        "tau": 1.0 - sac.target_update,
        "alpha_init": sac.alpha_init,
        "hidden": list(cfg.network.hidden),
        "activation": cfg.network.activation,
        "seed": train.seed,
    }


def sb3_schedule(updates_per_frame: float, num_envs: int = 1) -> tuple[int, int]:
    """SB3's ``(train_freq, gradient_steps)`` giving ``updates_per_frame`` updates per frame with
    ``num_envs`` envs (SB3's ``train_freq`` counts vector-env steps of ``num_envs`` frames each)."""
    ratio = Fraction(updates_per_frame).limit_denominator(4096) * num_envs
    if ratio <= 0:
        raise ValueError(f"updates per frame must be positive, got {updates_per_frame}")
    return ratio.denominator, ratio.numerator


def _check_updates_per_frame(name: str, upf: float) -> None:
    """``ValueError`` unless ``upf`` makes whole updates per batch of row ``name``'s config."""
    from soccerzoo.baselines.common.config import load_config

    spec = SPECS.get(name, SPECS["sac"])  # SB3's rows follow SoccerZoo's SAC batch
    fpb = load_config(env=spec.env, algo=spec.algo).train.frames_per_batch
    upb = upf * fpb
    if not upf > 0 or abs(upb - round(upb)) > 1e-9:
        raise ValueError(f"{name}: updates per frame must be a positive multiple of 1/{fpb} "
                         f"(whole updates per batch of {fpb} frames), got {upf}")  # fmt: skip


@contextlib.contextmanager
def _env_threads(threads: int | None) -> Iterator[None]:
    """With ``threads`` ``None``, batched environments built inside step on their own default
    (every core from 64 worlds on) instead of the run's ``train.threads``, as ``soccerzoo train``
    ran them before it passed its threads on; with a number, as ``soccerzoo train`` does."""
    from soccerzoo.baselines.common import envs

    if threads is not None:
        yield
        return
    saved = envs._kernel_threads
    envs._kernel_threads = lambda device, threads: {}  # the environment's own default
    try:
        yield
    finally:
        envs._kernel_threads = saved


def _kernel_threads(worlds: int, env_threads: int | None) -> int:
    """The threads a batched environment of ``worlds`` worlds steps on (see ``engine.launch``)."""
    from soccerzoo.envs.engine import launch

    threads = launch.default_num_threads() if env_threads is None else env_threads
    return 1 if worlds < launch.PARALLEL_MIN_WORLDS else threads


# -- one row, in this process ----------------------------------------------------------------
def run_row(
    name: str,
    *,
    steps: int = 4096,
    ppo_steps: int = 24_576,
    updates_per_frame: float | None = None,
    random_frames: int | None = None,
    env_threads: str = "row",
) -> dict[str, Any]:
    """Train row ``name`` (see :data:`ROWS`) in this process and return its steady-state figures.

    ``steps``: frames timed after learning starts and one warm-up batch (off-policy rows);
    ``ppo_steps``: frames timed after one warm-up iteration (PPO rows, whole iterations);
    ``updates_per_frame`` and ``random_frames`` (random actions before learning) apply to every
    off-policy row (default: the row's config; SB3's rows: SoccerZoo SAC's); ``env_threads``
    (:data:`ENV_THREADS`): ``"row"`` steps the batched environment on the row's threads,
    ``"default"`` on its own default. Sets torch's thread count for the row and puts the
    previous one back afterwards.
    """
    import torch

    if name not in ROWS:
        raise ValueError(f"unknown row {name!r}; rows are {list(ROWS)}")
    if env_threads not in ENV_THREADS:
        raise ValueError(f"env_threads must be one of {ENV_THREADS}, got {env_threads!r}")
    if steps < 1 or ppo_steps < 1 or (random_frames is not None and random_frames < 0):
        raise ValueError("steps and ppo_steps must be positive, random_frames not negative")
    spec = SPECS.get(name)
    if updates_per_frame is not None and (spec is None or spec.algo != "ppo"):
        _check_updates_per_frame(name, float(updates_per_frame))
    threads = spec.threads if spec is not None else 1
    kernel = threads if env_threads == "row" else None
    previous = torch.get_num_threads()
    torch.set_num_threads(threads)
    quiet = io.StringIO()  # rsl-rl prints a report per iteration
    try:
        with warnings.catch_warnings(), contextlib.redirect_stdout(quiet), _env_threads(kernel):
            warnings.simplefilter("ignore")
            if spec is None:
                defaults = sac_settings()
                upf = defaults["updates_per_frame"] if updates_per_frame is None else float(updates_per_frame)
                random = defaults["init_random_frames"] if random_frames is None else int(random_frames)
                result = _sb3_sac(defaults, steps, upf, random, num_envs=16 if name == "sb3-sac-vec16" else 1)
            elif spec.algo == "ppo":
                result = _ppo(spec, ppo_steps, kernel)
            else:
                result = _off_policy(spec, steps, updates_per_frame, random_frames, kernel)
    finally:
        torch.set_num_threads(previous)
    return {"name": name, "what": ROWS[name], "threads": threads, **result}


def _overrides(spec: _Spec, worlds: int) -> list[str]:
    vsss = ["env_args.difficulty=0.0"] if spec.env == "vsss" else []
    return [*_UNTIMED, *vsss, f"train.threads={spec.threads}", f"train.num_envs={worlds}"]


def _off_policy(spec: _Spec, steps: int, updates_per_frame: float | None, random_frames: int | None,
                env_threads: int | None) -> dict[str, Any]:  # fmt: skip
    from soccerzoo.baselines.common.config import load_config
    from soccerzoo.baselines.train import train

    base = load_config(env=spec.env, algo=spec.algo)
    fpb, worlds = base.train.frames_per_batch, spec.worlds or base.train.num_envs
    if fpb % worlds:
        raise ValueError(f"{spec.algo}: {worlds} worlds do not divide the batch of {fpb} frames")
    upf = base.train.updates_per_batch / fpb if updates_per_frame is None else float(updates_per_frame)
    random = base.train.init_random_frames if random_frames is None else int(random_frames)
    upb = round(upf * fpb)
    first = math.ceil(max(random, base.algo_config.batch_size) / fpb)  # the first batch followed by updates
    warmup, timed = 1, math.ceil(steps / fpb)
    total = (first + warmup + timed - 1) * fpb
    overrides = [*_overrides(spec, worlds), f"train.steps={total}", f"train.init_random_frames={random}",
                 f"train.updates_per_batch={upb}"]  # fmt: skip
    config = load_config(env=spec.env, algo=spec.algo, overrides=overrides)
    with tempfile.TemporaryDirectory(prefix="soccerzoo-bench-") as out:
        train(config, out, progress=False)
        records = _records(Path(out))
    learning = [r for r in records if "speed/updates_per_s" in r][warmup:]
    frames = seconds = updates = update_seconds = 0.0
    for r in learning:
        frames += fpb
        seconds += fpb / r["speed/frames_per_s"]
        updates += upb
        update_seconds += upb / r["speed/updates_per_s"]
    return _figures(frames, seconds, updates, update_seconds,
                    config={"env": spec.env, "algo": spec.algo, "num_envs": worlds, "frames_per_batch": fpb,
                            "updates_per_batch": upb, "batch_size": base.algo_config.batch_size,
                            "init_random_frames": random,
                            "env_threads": _kernel_threads(worlds, env_threads)})  # fmt: skip


def _ppo(spec: _Spec, steps: int, env_threads: int | None) -> dict[str, Any]:
    from soccerzoo.baselines.common.config import load_config
    from soccerzoo.baselines.train import train

    base = load_config(env=spec.env, algo=spec.algo)
    ppo, worlds = base.algo_config, spec.worlds or base.train.num_envs
    per_iteration = worlds * ppo.num_steps_per_env  # rsl-rl's rollout: every world, num_steps_per_env steps
    warmup, timed = 1, math.ceil(steps / per_iteration)
    total = (warmup + timed) * per_iteration
    # a checkpoint after every iteration makes PPO log every iteration (checkpoints are not timed)
    overrides = [*_overrides(spec, worlds), f"train.steps={total}", f"train.frames_per_batch={per_iteration}",
                 f"train.checkpoint_every={per_iteration}"]  # fmt: skip
    config = load_config(env=spec.env, algo=spec.algo, overrides=overrides)
    with tempfile.TemporaryDirectory(prefix="soccerzoo-bench-") as out:
        train(config, out, progress=False)
        records = _records(Path(out))
    iterations = [r for r in records if "speed/frames_per_s" in r][warmup:]
    per_update = ppo.num_learning_epochs * ppo.num_mini_batches
    frames = per_iteration * len(iterations)
    seconds = sum(per_iteration / r["speed/frames_per_s"] for r in iterations)
    update_seconds = sum(per_update / r["speed/updates_per_s"] for r in iterations)
    return _figures(frames, seconds, per_update * len(iterations), update_seconds,
                    config={"env": spec.env, "algo": spec.algo, "num_envs": worlds,
                            "frames_per_iteration": per_iteration, "updates_per_iteration": per_update,
                            "mini_batch": per_iteration // ppo.num_mini_batches,
                            "env_threads": _kernel_threads(worlds, env_threads)})  # fmt: skip


def _sb3_sac(defaults: dict[str, Any], steps: int, upf: float, random: int, num_envs: int) -> dict[str, Any]:
    import gymnasium
    import torch
    from stable_baselines3 import SAC
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import DummyVecEnv

    import soccerzoo.envs  # noqa: F401  (registers the Gymnasium ids)

    class TimedSAC(SAC):
        update_seconds = 0.0

        def train(self, gradient_steps: int, batch_size: int = 64) -> None:
            start = time.perf_counter()
            super().train(gradient_steps, batch_size)
            self.update_seconds += time.perf_counter() - start

    class Clock(BaseCallback):
        """The clock, frames and updates once ``start`` frames are collected and trained on, and at the end.

        SB3 collects ``train_freq`` steps (a rollout), then trains: the start of a rollout is
        just after the previous one's updates, so the interval holds whole rollouts."""

        def __init__(self, start: int):
            super().__init__()
            self.start, self.first, self.last = start, None, None

        def _mark(self) -> tuple[float, int, int, float]:
            return time.perf_counter(), self.num_timesteps, self.model._n_updates, self.model.update_seconds

        def _on_rollout_start(self) -> None:
            if self.first is None and self.num_timesteps >= self.start:
                self.first = self._mark()

        def _on_step(self) -> bool:
            return True

        def _on_training_end(self) -> None:
            self.last = self._mark()

    train_freq, gradient_steps = sb3_schedule(upf, num_envs)
    if num_envs == 1:
        env = gymnasium.make(GYM_ID, difficulty=DIFFICULTY)
    else:
        env = make_vec_env(GYM_ID, n_envs=num_envs, seed=defaults["seed"], vec_env_cls=DummyVecEnv,
                           env_kwargs={"difficulty": DIFFICULTY})  # fmt: skip
    activation = {"relu": "ReLU", "tanh": "Tanh", "elu": "ELU"}[defaults["activation"]]
    model = TimedSAC(
        "MlpPolicy",
        env,
        learning_rate=defaults["lr"],
        buffer_size=defaults["buffer_size"],
        learning_starts=random,
        batch_size=defaults["batch_size"],
        tau=defaults["tau"],
        gamma=defaults["gamma"],
        train_freq=(train_freq, "step"),
        gradient_steps=gradient_steps,
        ent_coef=f"auto_{defaults['alpha_init']}",
        target_entropy="auto",
        policy_kwargs={"net_arch": list(defaults["hidden"]), "activation_fn": getattr(torch.nn, activation)},
        device="cpu",
        seed=defaults["seed"],
        verbose=0,
    )
    start = random + defaults["frames_per_batch"]  # the same warm-up as SoccerZoo's: one batch of frames
    clock = Clock(start)
    model.learn(total_timesteps=start + steps, callback=clock)
    env.close()
    (t0, f0, u0, s0), (t1, f1, u1, s1) = clock.first, clock.last
    return _figures(f1 - f0, t1 - t0, u1 - u0, s1 - s0,
                    config={"num_envs": num_envs, "train_freq": train_freq, "gradient_steps": gradient_steps,
                            "learning_starts": random})  # fmt: skip


def _records(out: Path) -> list[dict[str, Any]]:
    lines = (out / "log.jsonl").read_text(encoding="utf-8").splitlines()
    return [r for r in map(json.loads, lines) if not any(k.startswith("eval/") for k in r)]


def _figures(frames: float, seconds: float, updates: float, update_seconds: float | None,
             config: dict[str, Any]) -> dict[str, Any]:  # fmt: skip
    if frames <= 0 or seconds <= 0:
        raise RuntimeError("nothing was timed: give more --steps")
    collect = seconds - update_seconds if update_seconds else None  # what the batches spent besides updating
    return {
        "frames": int(frames),
        "seconds": seconds,
        "frames_per_s": frames / seconds,
        "updates": int(updates),
        "updates_per_s": updates / seconds,
        "updates_per_frame": updates / frames,
        "ms_per_update": 1e3 * update_seconds / updates if update_seconds and updates else None,
        "collect_frames_per_s": frames / collect if collect and collect > 0 else None,
        "config": config,
    }


def check_report(report: Any) -> None:
    """``ValueError`` naming the place unless ``report`` is a whole report as ``--json`` writes it:
    its provenance (benchmark, date, commit, command, machine with cores and load average),
    settings, and rows of :data:`ROWS` with finite positive figures (or a ``skipped`` reason)."""

    def fail(where: str, what: str) -> None:
        raise ValueError(f"training report: {where}: {what}")

    def positive(where: str, value: Any, kind: type = float) -> None:
        if isinstance(value, bool) or not isinstance(value, (int, float) if kind is float else int):
            fail(where, f"must be a {kind.__name__}, got {value!r}")
        if not (math.isfinite(value) and value > 0):
            fail(where, f"must be finite and positive, got {value!r}")

    if not isinstance(report, dict):
        fail("the report", f"must be an object, got {type(report).__name__}")
    for key, kind in (("benchmark", str), ("date", str), ("commit", str), ("command", str), ("machine", dict),
                      ("settings", dict), ("results", list), ("comparison", dict), ("scaling", dict)):  # fmt: skip
        if not isinstance(report.get(key), kind):
            fail(key, f"must be a {kind.__name__}, got {report.get(key)!r}")
    if report["benchmark"] != "soccerzoo.benchmark.training":
        fail("benchmark", f"is {report['benchmark']!r}, not soccerzoo.benchmark.training")
    datetime.datetime.fromisoformat(report["date"])  # ValueError names the bad date
    positive("took_s", report.get("took_s"))
    machine = report["machine"]
    positive("machine.cores", machine.get("cores"), int)
    load = machine.get("load_average")
    if not (isinstance(load, list) and len(load) == 3 and all(isinstance(x, (int, float)) and x >= 0 for x in load)):
        fail("machine.load_average", f"must be three loads (1, 5, 15 min), got {load!r}")
    if not report["results"]:
        fail("results", "no rows")
    for i, row in enumerate(report["results"]):
        where = f"results[{i}]"
        if not isinstance(row, dict) or row.get("name") not in ROWS:
            fail(where, f"must be a row of {list(ROWS)}, got {row!r}"[:300])
        where = f"results[{i}] ({row['name']})"
        positive(f"{where}.threads", row.get("threads"), int)
        if "skipped" in row:
            if not isinstance(row["skipped"], str):
                fail(f"{where}.skipped", "must be the reason, a string")
            continue
        positive(f"{where}.frames", row.get("frames"), int)
        positive(f"{where}.updates", row.get("updates"), int)
        for key in ("seconds", "frames_per_s", "updates_per_s", "updates_per_frame"):
            positive(f"{where}.{key}", row.get(key))
        for key in ("ms_per_update", "collect_frames_per_s"):
            if row.get(key) is not None:
                positive(f"{where}.{key}", row[key])
        config = row.get("config")
        if not isinstance(config, dict):
            fail(f"{where}.config", "must be an object")
        positive(f"{where}.config.num_envs", config.get("num_envs"), int)
        if row["name"] in SPECS:
            positive(f"{where}.config.env_threads", config.get("env_threads"), int)


# -- the whole benchmark ---------------------------------------------------------------------
def _isolated(name: str, kwargs: dict[str, Any]) -> dict[str, Any]:
    """:func:`run_row` in a fresh process of its own (spawned: nothing is inherited)."""
    from soccerzoo.benchmark import training  # a reference the child can import (not __main__)

    with ProcessPoolExecutor(max_workers=1, mp_context=multiprocessing.get_context("spawn")) as pool:
        return pool.submit(training._child, name, kwargs).result()


def _child(name: str, kwargs: dict[str, Any]) -> dict[str, Any]:
    import logging

    import torchrl  # noqa: F401  (configures its logger on import: quieten it afterwards)

    logging.getLogger("torchrl").setLevel(logging.WARNING)
    return run_row(name, **kwargs)


def machine_info() -> dict[str, Any]:
    """CPU, cores, platform, load average and the versions of what is measured."""
    from importlib import metadata

    from soccerzoo.baselines.common.machine import cpu_model

    info: dict[str, Any] = {"cpu": cpu_model(), "cores": os.cpu_count(), "platform": platform.platform(),
                            "python": platform.python_version()}  # fmt: skip
    with contextlib.suppress(OSError, AttributeError):
        info["load_average"] = [round(x, 2) for x in os.getloadavg()]
    for package in ("numpy", "numba", "torch", "torchrl", "tensordict", "rsl-rl-lib", "stable-baselines3", "gymnasium"):
        with contextlib.suppress(metadata.PackageNotFoundError):
            info[package] = metadata.version(package)
    return info


def run_benchmark(
    rows: list[str] | None = None,
    *,
    steps: int = 4096,
    ppo_steps: int = 24_576,
    updates_per_frame: float | None = None,
    random_frames: int | None = None,
    env_threads: str = "row",
    isolate: bool = True,
    log: Callable[[str], None] = print,
) -> dict[str, Any]:
    """Run ``rows`` (default: all) and return the report: settings, rows, comparison, scaling.

    ``isolate``: each row in a fresh spawned process (the command does this); ``False`` runs
    them here one after another, torch's thread count put back after each. SB3's rows are
    skipped, with :data:`SB3_MISSING`, when Stable-Baselines3 is not installed. The other
    arguments are :func:`run_row`'s; bad ones raise ``ValueError`` before any row runs.
    """
    rows = list(ROWS) if rows is None else list(rows)
    unknown = [r for r in rows if r not in ROWS]
    if unknown:
        raise ValueError(f"unknown rows {unknown}; rows are {list(ROWS)}")
    if env_threads not in ENV_THREADS:
        raise ValueError(f"env_threads must be one of {ENV_THREADS}, got {env_threads!r}")
    if steps < 1 or ppo_steps < 1 or (random_frames is not None and random_frames < 0):
        raise ValueError("steps and ppo_steps must be positive, random_frames not negative")
    if updates_per_frame is not None:
        for name in rows:
            if name not in SPECS or SPECS[name].algo != "ppo":
                _check_updates_per_frame(name, float(updates_per_frame))
    kwargs = {"steps": steps, "ppo_steps": ppo_steps, "updates_per_frame": updates_per_frame,
              "random_frames": random_frames, "env_threads": env_threads}  # fmt: skip
    have_sb3 = importlib.util.find_spec("stable_baselines3") is not None
    if not have_sb3 and any(r in SB3_ROWS for r in rows):
        log(SB3_MISSING)
    results = []
    for name in rows:
        if name in SB3_ROWS and not have_sb3:
            results.append({"name": name, "what": ROWS[name], "threads": 1, "skipped": SB3_MISSING})
            continue
        log(f"running {name} ...")
        started = time.perf_counter()
        result = _isolated(name, kwargs) if isolate else run_row(name, **kwargs)
        result["row_wall_s"] = time.perf_counter() - started
        results.append(result)
    return {"settings": {**kwargs, "sac": sac_settings()}, "results": results, "comparison": _compare(results),
            "scaling": _scaling(results)}  # fmt: skip


def _compare(results: list[dict[str, Any]]) -> dict[str, Any]:
    done = {r["name"]: r for r in results if "frames_per_s" in r}
    out: dict[str, Any] = {"target": TARGET}
    for ours, theirs in (("sac", "sb3-sac"), ("sac", "sb3-sac-vec16"), ("sac-2threads", "sb3-sac")):
        if ours in done and theirs in done:
            a, b = done[ours], done[theirs]
            out[f"{ours} / {theirs}"] = {
                "frames_per_s": a["frames_per_s"] / b["frames_per_s"],
                "equal_updates_per_frame": math.isclose(a["updates_per_frame"], b["updates_per_frame"], rel_tol=0.02),
            }
    key = "sac / sb3-sac"
    if key in out:
        out["target_met"] = out[key]["frames_per_s"] >= TARGET and out[key]["equal_updates_per_frame"]
    return out


def _scaling(results: list[dict[str, Any]]) -> dict[str, Any]:
    """Each large-scale row's figures over its config-scale row's (both measured)."""
    done = {r["name"]: r for r in results if "frames_per_s" in r}
    out: dict[str, Any] = {}
    for large, small in SCALING:
        if large in done and small in done:
            a, b = done[large], done[small]
            ratio = {k: a[k] / b[k] if a.get(k) and b.get(k) else None
                     for k in ("frames_per_s", "updates_per_s", "collect_frames_per_s")}  # fmt: skip
            out[f"{large} / {small}"] = {
                **ratio,
                "worlds": [a["config"]["num_envs"], b["config"]["num_envs"]],
                "updates_per_frame": [a["updates_per_frame"], b["updates_per_frame"]],
                "equal_updates_per_frame": math.isclose(a["updates_per_frame"], b["updates_per_frame"], rel_tol=0.02),
            }
    return out


def _cell(value: float | None, digits: int = 1) -> str:
    return "-" if value is None else f"{value:,.{digits}f}"


def format_table(report: dict[str, Any]) -> str:
    """The report as the printed table, the comparisons and the verdict line."""
    head = ("row", "what", "threads", "worlds", "frames", "updates/frame", "frames/s", "updates/s", "ms/update",
            "collect frames/s")  # fmt: skip
    lines = []
    body = []
    for r in report["results"]:
        if "skipped" in r:
            body.append((r["name"], r["what"], str(r["threads"]), "", "skipped", *[""] * 5))
            continue
        body.append((r["name"], r["what"], str(r["threads"]), str(r["config"]["num_envs"]), str(r["frames"]),
                     f"{r['updates_per_frame']:.4f}", _cell(r["frames_per_s"]), _cell(r["updates_per_s"]),
                     _cell(r.get("ms_per_update")), _cell(r.get("collect_frames_per_s"), 0)))  # fmt: skip
    widths = [max(len(row[i]) for row in [head, *body]) for i in range(len(head))]
    for row in [head, *body]:
        lines.append("  ".join(c.ljust(w) if i < 2 else c.rjust(w) for i, (c, w) in enumerate(zip(row, widths))))
    comparison = report["comparison"]
    for key, value in comparison.items():
        if isinstance(value, dict):
            note = "" if value["equal_updates_per_frame"] else "  (updates per frame differ: not comparable)"
            lines.append(f"{key}: {value['frames_per_s']:.2f}x frames/s{note}")
    for key, value in report.get("scaling", {}).items():
        labels = (("frames_per_s", "frames/s"), ("updates_per_s", "updates/s"),
                  ("collect_frames_per_s", "collection frames/s"))  # fmt: skip
        words = [f"{value[k]:.2f}x {label}" for k, label in labels if value[k] is not None]
        upf = "equal updates per frame" if value["equal_updates_per_frame"] else \
            "updates per frame {:.4f} v {:.4f}".format(*value["updates_per_frame"])  # fmt: skip
        lines.append(f"{key} ({value['worlds'][0]} v {value['worlds'][1]} worlds, {upf}): {', '.join(words)}")
    if "target_met" in comparison:
        ratio = comparison["sac / sb3-sac"]["frames_per_s"]
        verdict = "met" if comparison["target_met"] else "NOT met"
        lines.append(f"target: SoccerZoo SAC (1 thread) >= {TARGET:g}x SB3 SAC (1 env) frames/s at equal "
                     f"updates per frame: {verdict} ({ratio:.2f}x)")  # fmt: skip
    else:
        lines.append("target: not evaluated (needs rows sac and sb3-sac)")
    return "\n".join(lines)


def _commit() -> str:
    """The commit of the code that ran: HEAD of the repository whose top level is the package
    folder (``+dirty`` with local changes; a checkout or worktree), else the installed one's."""
    from soccerzoo.baselines.common import provenance

    here = provenance._git_commit(Path(__file__).resolve().parents[1])
    return here if here != provenance.UNKNOWN else provenance.commit()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m soccerzoo.benchmark.training", description=__doc__.splitlines()[0])
    parser.add_argument(
        "--steps", type=int, default=4096, help="off-policy rows: frames timed after learning starts and one batch"
    )
    parser.add_argument(
        "--ppo-steps", type=int, default=24_576, help="PPO rows: frames timed after one warm-up iteration "
        "(whole iterations: at least one)"
    )  # fmt: skip
    parser.add_argument(
        "--updates-per-frame",
        type=float,
        default=None,
        help="gradient updates per frame of every off-policy row (default: each row's config; SB3: SAC's 0.25)",
    )
    parser.add_argument(
        "--random-frames",
        type=int,
        default=None,
        help="random-action frames before learning starts, every off-policy row (default: each row's config)",
    )
    parser.add_argument(
        "--env-threads",
        choices=ENV_THREADS,
        default="row",
        help="the batched environment's kernel threads: the row's (default) or the environment's default",
    )
    parser.add_argument("--rows", nargs="+", choices=list(ROWS), default=list(ROWS), help="rows to run (default all)")
    parser.add_argument(
        "--json",
        nargs="?",
        const="-",
        metavar="FILE",
        help="machine-readable report: written to FILE (atomically), or with no FILE printed instead of the table",
    )
    parser.add_argument(
        "--in-process", action="store_true", help="run the rows in this process instead of a fresh process each"
    )
    args = parser.parse_args(argv)
    if args.steps < 1 or args.ppo_steps < 1:
        parser.error("--steps and --ppo-steps must be positive")
    if args.updates_per_frame is not None and not args.updates_per_frame > 0:
        parser.error("--updates-per-frame must be positive")
    if args.random_frames is not None and args.random_frames < 0:
        parser.error("--random-frames must not be negative")
    to_stdout = args.json == "-"
    say = (lambda text: print(text, file=sys.stderr, flush=True)) if to_stdout else (lambda t: print(t, flush=True))

    machine = machine_info()
    started, commit = datetime.datetime.now(datetime.UTC), _commit()  # the code as the rows start
    say(f"machine: {machine}")
    load = machine.get("load_average")
    say(f"cores: {os.cpu_count()}, load average (1, 5, 15 min): {load}")
    if load and load[0] > 0.5:
        say(f"warning: the machine is not idle (1-minute load {load[0]}): the figures will be noisy")
    try:
        report = run_benchmark(args.rows, steps=args.steps, ppo_steps=args.ppo_steps,
                               updates_per_frame=args.updates_per_frame, random_frames=args.random_frames,
                               env_threads=args.env_threads, isolate=not args.in_process, log=say)  # fmt: skip
    except ValueError as err:
        parser.error(str(err))
    report = {
        "benchmark": "soccerzoo.benchmark.training",
        "date": started.isoformat(timespec="seconds"),
        "took_s": round((datetime.datetime.now(datetime.UTC) - started).total_seconds(), 1),
        "commit": commit,
        "command": " ".join(["python -m soccerzoo.benchmark.training", *(sys.argv[1:] if argv is None else argv)]),
        "machine": machine,
        **report,
    }
    if to_stdout:
        print(format_table(report), file=sys.stderr)
        print(json.dumps(report, indent=2))
    else:
        print(format_table(report))
        if args.json:
            from soccerzoo.envs.engine.atomic import atomic_write_text

            atomic_write_text(args.json, json.dumps(report, indent=2) + "\n")  # a crash never leaves half a file
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
