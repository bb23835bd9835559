"""Training throughput: SoccerZoo's SAC and PPO against Stable-Baselines3's SAC, side by side.

    python -m soccerzoo.benchmark.training [--steps 4096] [--ppo-steps 24576]
                                           [--updates-per-frame 0.25] [--random-frames 10000]
                                           [--rows soccerzoo-sac sb3-sac ...] [--json [FILE]]

Every row trains on the VSSS attacker at ``difficulty=0.0`` (no curriculum) on the CPU, in a
fresh process of its own (so torch's thread setting of one row cannot leak into the next):

| row | what trains | threads |
|---|---|---|
| ``soccerzoo-sac`` | SoccerZoo's SAC (TorchRL ``SACLoss``) via ``train()``, batched env, 16 worlds [1] | 1 |
| ``soccerzoo-sac-2threads`` | the same with ``--set train.threads=2`` | 2 |
| ``ppo`` | SoccerZoo's PPO through rsl-rl-lib via ``train()``, 64 worlds x 24 steps [2] | 1 |
| ``sb3-sac`` | Stable-Baselines3's SAC on ``gymnasium.make(GYM_ID, difficulty=0.0)``, one env [3] | 1 |
| ``sb3-sac-vec16`` | the same on a ``DummyVecEnv`` of 16 such envs | 1 |

[1] ``soccerzoo.baselines.train.train`` on ``BatchedTorchRLEnv``, ``configs/vsss_sac.toml``.
[2] ``configs/vsss_ppo.toml``: 1536 frames per iteration, 5 epochs x 4 mini-batches.
[3] ``GYM_ID = "soccerzoo/VSSSAttacker-v0"``; one env is what the seeds trained with.

Both SACs have the same networks (two hidden layers of 256, ReLU, for the actor and each of
the two Q-networks), batch 256, replay 5e5, learning rate 2.5e-5, discount 0.99, soft update
0.001, a learned temperature starting at 1 with target entropy -2, the same number of random
frames before learning starts (``learning_starts`` = SoccerZoo's ``init_random_frames``) and
the same gradient updates per frame (``--updates-per-frame``, by default SoccerZoo's 64
updates per 256-frame batch = 0.25; SB3 gets ``gradient_steps / train_freq`` equal to it:
``train_freq=4, gradient_steps=1`` with one env, ``train_freq=1, gradient_steps=4`` with 16).

**What is timed.** Only the steady state: the random-action phase and a warm-up are
excluded (the first batch followed by updates, 256 frames and 64 updates, in SoccerZoo's
SAC; the first 256 frames after ``learning_starts`` in SB3's; PPO's first iteration). A *frame* is
one environment step of one world (agents not multiplied), the same unit in every row.
SoccerZoo rows: the run's own ``speed/frames_per_s`` and ``speed/updates_per_s`` records in
``OUT/log.jsonl`` (a temporary folder), each batch's collection, storage and updates, summed
over the timed batches. SB3 rows: a callback takes the clock, frames and update count at
the start of the first rollout past the warm-up (just after the previous rollout's updates)
and at the end of training, so whole rollouts are timed; ``SAC.train`` is timed on its own
for ms/update (the time inside gradient updates, replay sampling included, in both SACs).
PPO's updates are its mini-batch gradient steps (epochs x mini-batches per iteration, of
1536 / 4 = 384 samples each), not comparable one for one with SAC's updates of 256.

**The target** (the project's issue): SoccerZoo's SAC on one thread at least twice the
frames/s of SB3's SAC with one env (row ``sb3-sac``, what the seeds trained with), at equal
updates per frame. ``sb3-sac-vec16`` is shown as the fairer comparison for collection (16
envs per step, like SoccerZoo's 16 worlds); the verdict line names the target's ratio.
Where updates per frame are as high as 0.25, both SACs spend almost all their time in
gradient updates, so frames/s is close to ``1 / (updates/frame x s/update)``.

Measure on an otherwise idle machine: the start prints ``os.cpu_count()`` and the load
average, and warns when the machine is busy. Stable-Baselines3 is optional
(``pip install 'soccerzoo[bench]'``); without it its rows are skipped.

Measured on a 2-core AMD EPYC VM (torch 2.14.1 CPU, torchrl 0.15.0, rsl-rl-lib 5.5.2,
stable-baselines3 2.9.2), 2026-12-21, ``python -m soccerzoo.benchmark.training`` (defaults),
twice in a row after vsss moved to its compiled engine (1-minute load 0.6 and 1.0 at the
starts, from the shared host):

| row | threads | updates/frame | frames/s | updates/s | ms/update |
|---|---|---|---|---|---|
| soccerzoo-sac | 1 | 0.25 | 131 / 146 | 32.8 / 36.5 | 29.7 / 26.8 |
| soccerzoo-sac-2threads | 2 | 0.25 | 161 / 170 | 40.3 / 42.4 | 24.2 / 22.9 |
| ppo | 1 | 0.013 | 2,445 / 3,380 | 31.8 / 44.0 | - |
| sb3-sac | 1 | 0.25 | 146 / 182 | 36.6 / 45.5 | 23.5 / 18.9 |
| sb3-sac-vec16 | 1 | 0.25 | 143 / 195 | 35.7 / 48.6 | 27.4 / 20.1 |

SoccerZoo SAC / SB3 SAC frames/s: 0.90x and 0.80x on one thread (1.10x and 0.93x with two):
the 2x target is **not met** (on 2026-12-15, before the engine, the same benchmark gave 1.06x).
At 0.25 updates per frame both SACs spend almost all their time in gradient updates, and
TorchRL's ``SACLoss`` update (27-30 ms here at batch 256 and 256 x 256 networks, one thread) is
slower than SB3's (19-24 ms) by its fixed overhead (tensordict parameter swapping and ``vmap``
over the two Q-networks); collection, which the engine made cheaper, is a small part of a frame.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import contextlib  # noqa: E402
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
from collections.abc import Callable  # noqa: E402
from concurrent.futures import ProcessPoolExecutor  # noqa: E402
from fractions import Fraction  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

__all__ = [
    "ROWS",
    "SB3_MISSING",
    "sac_settings",
    "sb3_schedule",
    "run_row",
    "run_benchmark",
    "format_table",
    "machine_info",
    "main",
]

ROWS = {
    "soccerzoo-sac": "SoccerZoo SAC, batched env (16 worlds)",
    "soccerzoo-sac-2threads": "SoccerZoo SAC, batched env (16 worlds)",
    "ppo": "SoccerZoo PPO (rsl-rl), 64 worlds x 24 steps",
    "sb3-sac": "SB3 SAC, gymnasium.make, 1 env",
    "sb3-sac-vec16": "SB3 SAC, DummyVecEnv of 16",
}
THREADS = {"soccerzoo-sac-2threads": 2}  # every other row: one torch thread
SB3_ROWS = ("sb3-sac", "sb3-sac-vec16")
SB3_MISSING = "stable-baselines3 is not installed: pip install 'soccerzoo[bench]' to add its rows"
GYM_ID = "soccerzoo/VSSSAttacker-v0"
DIFFICULTY = 0.0
TARGET = 2.0  # SoccerZoo SAC (1 thread) / SB3 SAC (1 env) frames/s, at equal updates per frame
_UNTIMED = ("train.eval_every=0", "train.eval_episodes=1", "curriculum.enabled=false", "env_args.difficulty=0.0")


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


# -- one row, in this process ----------------------------------------------------------------
def run_row(
    name: str,
    *,
    steps: int = 4096,
    ppo_steps: int = 24_576,
    updates_per_frame: float | None = None,
    random_frames: int | None = None,
) -> dict[str, Any]:
    """Train row ``name`` (see :data:`ROWS`) in this process and return its steady-state figures.

    ``steps``: frames timed after learning starts and one warm-up batch (SAC rows);
    ``ppo_steps``: frames timed after one warm-up iteration (PPO, whole iterations);
    ``updates_per_frame`` (default: SoccerZoo's config, 0.25) and ``random_frames`` (random
    actions before learning, default SoccerZoo's ``init_random_frames``) apply to both SACs.
    Sets torch's thread count for the row and puts the previous one back afterwards.
    """
    import torch

    if name not in ROWS:
        raise ValueError(f"unknown row {name!r}; rows are {list(ROWS)}")
    defaults = sac_settings()
    upf = defaults["updates_per_frame"] if updates_per_frame is None else float(updates_per_frame)
    random = defaults["init_random_frames"] if random_frames is None else int(random_frames)
    if steps < 1 or ppo_steps < 1 or random < 0 or not upf > 0:
        raise ValueError("steps and ppo_steps must be positive, random_frames not negative, updates_per_frame > 0")
    threads = THREADS.get(name, 1)
    previous = torch.get_num_threads()
    torch.set_num_threads(threads)
    quiet = io.StringIO()  # rsl-rl prints a report per iteration
    try:
        with warnings.catch_warnings(), contextlib.redirect_stdout(quiet):
            warnings.simplefilter("ignore")
            if name == "ppo":
                result = _ppo(ppo_steps, threads)
            elif name in SB3_ROWS:
                result = _sb3_sac(defaults, steps, upf, random, num_envs=16 if name == "sb3-sac-vec16" else 1)
            else:
                result = _soccerzoo_sac(defaults, steps, upf, random, threads)
    finally:
        torch.set_num_threads(previous)
    return {"name": name, "what": ROWS[name], "threads": threads, **result}


def _soccerzoo_sac(defaults: dict[str, Any], steps: int, upf: float, random: int, threads: int) -> dict[str, Any]:
    from soccerzoo.baselines.common.config import load_config
    from soccerzoo.baselines.train import train

    fpb = defaults["frames_per_batch"]
    upb = upf * fpb
    if abs(upb - round(upb)) > 1e-9:
        raise ValueError(f"updates per frame {upf} x {fpb} frames per batch is not a whole number of updates")
    upb = round(upb)
    first = math.ceil(max(random, defaults["batch_size"]) / fpb)  # the first batch followed by updates
    warmup, timed = 1, math.ceil(steps / fpb)
    total = (first + warmup + timed - 1) * fpb
    overrides = [*_UNTIMED, f"train.steps={total}", f"train.threads={threads}", f"train.init_random_frames={random}",
                 f"train.updates_per_batch={upb}", "train.checkpoint_every=0"]  # fmt: skip
    config = load_config(env="vsss", algo="sac", overrides=overrides)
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
    return _figures(frames, seconds, updates, update_seconds, config={"frames_per_batch": fpb, "updates_per_batch": upb,
                    "num_envs": config.train.num_envs, "init_random_frames": random})  # fmt: skip


def _ppo(steps: int, threads: int) -> dict[str, Any]:
    from soccerzoo.baselines.common.config import load_config
    from soccerzoo.baselines.train import train

    base = load_config(env="vsss", algo="ppo")
    ppo = base.algo_config
    per_iteration = base.train.num_envs * ppo.num_steps_per_env
    warmup, timed = 1, math.ceil(steps / per_iteration)
    total = (warmup + timed) * per_iteration
    # a checkpoint after every iteration makes PPO log every iteration (checkpoints are not timed)
    overrides = [*_UNTIMED, f"train.steps={total}", f"train.threads={threads}",
                 f"train.checkpoint_every={per_iteration}"]  # fmt: skip
    config = load_config(env="vsss", algo="ppo", overrides=overrides)
    with tempfile.TemporaryDirectory(prefix="soccerzoo-bench-") as out:
        train(config, out, progress=False)
        records = _records(Path(out))
    iterations = [r for r in records if "speed/frames_per_s" in r][warmup:]
    per_update = ppo.num_learning_epochs * ppo.num_mini_batches
    frames = per_iteration * len(iterations)
    seconds = sum(per_iteration / r["speed/frames_per_s"] for r in iterations)
    return _figures(frames, seconds, per_update * len(iterations), None,
                    config={"num_envs": config.train.num_envs, "frames_per_iteration": per_iteration,
                            "updates_per_iteration": per_update})  # fmt: skip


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
    return {
        "frames": int(frames),
        "seconds": seconds,
        "frames_per_s": frames / seconds,
        "updates": int(updates),
        "updates_per_s": updates / seconds,
        "updates_per_frame": updates / frames,
        "ms_per_update": 1e3 * update_seconds / updates if update_seconds and updates else None,
        "config": config,
    }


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
    """CPU, cores, load average and the versions of what is measured."""
    from importlib import metadata

    from soccerzoo.baselines.common.machine import cpu_model

    info: dict[str, Any] = {"cpu": cpu_model(), "cores": os.cpu_count(), "python": platform.python_version()}
    with contextlib.suppress(OSError, AttributeError):
        info["load_average"] = [round(x, 2) for x in os.getloadavg()]
    for package in ("torch", "torchrl", "tensordict", "rsl-rl-lib", "stable-baselines3", "gymnasium"):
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
    isolate: bool = True,
    log: Callable[[str], None] = print,
) -> dict[str, Any]:
    """Run ``rows`` (default: all) and return the report: machine, settings, rows, comparison.

    ``isolate``: each row in a fresh spawned process (the command does this); ``False`` runs
    them here one after another, torch's thread count put back after each. SB3's rows are
    skipped, with :data:`SB3_MISSING`, when Stable-Baselines3 is not installed.
    """
    rows = list(ROWS) if rows is None else list(rows)
    unknown = [r for r in rows if r not in ROWS]
    if unknown:
        raise ValueError(f"unknown rows {unknown}; rows are {list(ROWS)}")
    defaults = sac_settings()
    upf = defaults["updates_per_frame"] if updates_per_frame is None else float(updates_per_frame)
    random = defaults["init_random_frames"] if random_frames is None else int(random_frames)
    upb = upf * defaults["frames_per_batch"]
    if not upf > 0 or abs(upb - round(upb)) > 1e-9:
        raise ValueError(f"updates per frame must be a positive multiple of 1/{defaults['frames_per_batch']} "
                         f"(whole updates per SoccerZoo batch), got {upf}")  # fmt: skip
    kwargs = {"steps": steps, "ppo_steps": ppo_steps, "updates_per_frame": upf, "random_frames": random}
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
    return {"settings": {**kwargs, "sac": defaults}, "results": results, "comparison": _compare(results)}


def _compare(results: list[dict[str, Any]]) -> dict[str, Any]:
    done = {r["name"]: r for r in results if "frames_per_s" in r}
    out: dict[str, Any] = {"target": TARGET}
    for ours, theirs in (("soccerzoo-sac", "sb3-sac"), ("soccerzoo-sac", "sb3-sac-vec16"),
                         ("soccerzoo-sac-2threads", "sb3-sac")):  # fmt: skip
        if ours in done and theirs in done:
            a, b = done[ours], done[theirs]
            out[f"{ours} / {theirs}"] = {
                "frames_per_s": a["frames_per_s"] / b["frames_per_s"],
                "equal_updates_per_frame": math.isclose(a["updates_per_frame"], b["updates_per_frame"], rel_tol=0.02),
            }
    key = "soccerzoo-sac / sb3-sac"
    if key in out:
        out["target_met"] = out[key]["frames_per_s"] >= TARGET and out[key]["equal_updates_per_frame"]
    return out


def format_table(report: dict[str, Any]) -> str:
    """The report as the printed table and the verdict line."""
    head = ("row", "what", "threads", "frames", "updates/frame", "frames/s", "updates/s", "ms/update")
    lines = []
    body = []
    for r in report["results"]:
        if "skipped" in r:
            body.append((r["name"], r["what"], str(r["threads"]), "skipped", "", "", "", ""))
            continue
        ms = f"{r['ms_per_update']:.1f}" if r.get("ms_per_update") else "-"
        body.append((r["name"], r["what"], str(r["threads"]), str(r["frames"]), f"{r['updates_per_frame']:.3f}",
                     f"{r['frames_per_s']:,.1f}", f"{r['updates_per_s']:,.1f}", ms))  # fmt: skip
    widths = [max(len(row[i]) for row in [head, *body]) for i in range(len(head))]
    for row in [head, *body]:
        lines.append("  ".join(c.ljust(w) if i < 2 else c.rjust(w) for i, (c, w) in enumerate(zip(row, widths))))
    comparison = report["comparison"]
    for key, value in comparison.items():
        if isinstance(value, dict):
            note = "" if value["equal_updates_per_frame"] else "  (updates per frame differ: not comparable)"
            lines.append(f"{key}: {value['frames_per_s']:.2f}x frames/s{note}")
    if "target_met" in comparison:
        ratio = comparison["soccerzoo-sac / sb3-sac"]["frames_per_s"]
        verdict = "met" if comparison["target_met"] else "NOT met"
        lines.append(f"target: SoccerZoo SAC (1 thread) >= {TARGET:g}x SB3 SAC (1 env) frames/s at equal "
                     f"updates per frame: {verdict} ({ratio:.2f}x)")  # fmt: skip
    else:
        lines.append("target: not evaluated (needs rows soccerzoo-sac and sb3-sac)")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m soccerzoo.benchmark.training", description=__doc__.splitlines()[0])
    parser.add_argument(
        "--steps", type=int, default=4096, help="SAC rows: frames timed after learning starts and a 256-frame warm-up"
    )
    parser.add_argument(
        "--ppo-steps", type=int, default=24_576, help="PPO: frames timed after one warm-up iteration (whole iterations)"
    )
    parser.add_argument(
        "--updates-per-frame",
        type=float,
        default=None,
        help="gradient updates per frame of both SACs (default: SoccerZoo's config, 64 / 256 = 0.25)",
    )
    parser.add_argument(
        "--random-frames",
        type=int,
        default=None,
        help="random-action frames before learning starts, both SACs (default: SoccerZoo's 10000)",
    )
    parser.add_argument("--rows", nargs="+", choices=list(ROWS), default=list(ROWS), help="rows to run (default all)")
    parser.add_argument(
        "--json",
        nargs="?",
        const="-",
        metavar="FILE",
        help="machine-readable results: written to FILE, or with no FILE printed instead of the table",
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
    say(f"machine: {machine}")
    load = machine.get("load_average")
    say(f"cores: {os.cpu_count()}, load average (1, 5, 15 min): {load}")
    if load and load[0] > 0.5:
        say(f"warning: the machine is not idle (1-minute load {load[0]}): the figures will be noisy")
    try:
        report = run_benchmark(args.rows, steps=args.steps, ppo_steps=args.ppo_steps,
                               updates_per_frame=args.updates_per_frame, random_frames=args.random_frames,
                               isolate=not args.in_process, log=say)  # fmt: skip
    except ValueError as err:
        parser.error(str(err))
    report = {"machine": machine, **report}
    if to_stdout:
        print(format_table(report), file=sys.stderr)
        print(json.dumps(report, indent=2))
    else:
        print(format_table(report))
        if args.json:
            path = Path(args.json)
            tmp = path.with_suffix(path.suffix + ".tmp")
            tmp.write_text(json.dumps(report, indent=2))
            tmp.replace(path)  # atomic: a crash never leaves half a file
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
