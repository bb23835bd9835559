"""Calibration of the VSSS curriculum (the seed's Eq. 5) on SoccerZoo's reward.

    python -m soccerzoo.benchmark.curriculum_calibration [--episodes 1000] [--climb-episodes 400]
        [--worlds 16] [--seed 0] [--json benchmark/results/vsss_curriculum.json]

Two measurements with the default reward weights
(:class:`~soccerzoo.envs.vsss.config.RewardWeights`):

1. **Returns per difficulty** of three reference policies: the scripted attacker
   (:func:`~soccerzoo.envs.vsss.control.scripted_attacker`), uniform random wheels, and a
   robot that stands still. ``--episodes`` independent episodes (one per batched world) per
   level: goal rates, mean return with its standard error, and the mean of each reward term.
   Lambda (:data:`~soccerzoo.envs.vsss.curriculum.DEFAULT_LAMBDA`) is the scripted attacker's
   mean return at the curriculum's first level, rounded to 10.
2. **The climb**: each policy plays ``--climb-episodes`` episodes in ``--worlds`` worlds that
   reset automatically, as a training run collects them, with a
   :class:`~soccerzoo.envs.vsss.Curriculum` (the default lambda and window) fed each finished
   episode's return and setting the difficulty of the episodes that start after it. Printed:
   the episode at which each level was first reached and the final difficulty. The scripted
   attacker must reach the top level and the random and standing policies must stay at the
   first (``tests/test_curriculum.py`` checks the same with fewer episodes).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import time
from pathlib import Path
from typing import Any

import numpy as np

from soccerzoo.envs import vsss_v0
from soccerzoo.envs.engine.atomic import atomic_write_text
from soccerzoo.envs.vsss.config import RewardWeights
from soccerzoo.envs.vsss.control import scripted_attacker
from soccerzoo.envs.vsss.curriculum import DEFAULT_LAMBDA, DEFAULT_WINDOW, LEVELS, Curriculum
from soccerzoo.envs.vsss.rewards import TERMS

__all__ = ["POLICIES", "returns_per_difficulty", "climb", "main"]

POLICIES = ("scripted", "random", "still")


def _actions(policy: str, obs: Any, gen: Any) -> Any:
    import torch

    if policy == "scripted":
        return scripted_attacker(obs)
    if policy == "random":
        return torch.rand(obs.shape[0], 1, 2, generator=gen) * 2 - 1
    if policy == "still":
        return torch.zeros(obs.shape[0], 1, 2)
    raise ValueError(f"policy must be one of {POLICIES}, got {policy!r}")


def returns_per_difficulty(policy: str, difficulty: float, episodes: int, seed: int = 0) -> dict[str, Any]:
    """One episode in each of ``episodes`` worlds: goal rates, return (mean, standard error) and term means."""
    import torch

    env = vsss_v0.batched_env(episodes, difficulty=difficulty)
    obs, _ = env.reset(seed=seed)
    gen = torch.Generator().manual_seed(seed)
    over = torch.zeros(episodes, dtype=torch.bool)
    goal, returns, lengths = torch.zeros(episodes), torch.zeros(episodes), torch.zeros(episodes)
    terms = torch.zeros(episodes, len(TERMS), dtype=torch.float64)
    while not over.all():
        obs, _, terminated, truncated, info = env.step(_actions(policy, obs, gen))
        running = (~over).to(torch.float64)
        for k, name in enumerate(TERMS):
            terms[:, k] += info["reward_terms"][name][:, 0].to(torch.float64) * running
        new = (terminated | truncated) & ~over
        goal[new] = info["goal"][new].float()
        returns[new] = info["episode_return"][new, 0]
        lengths[new] = info["episode_length"][new].float()
        over |= new
    r = returns.numpy().astype(np.float64)
    return {
        "policy": policy,
        "difficulty": difficulty,
        "episodes": episodes,
        "scored": float(np.mean(goal.numpy() > 0)),
        "conceded": float(np.mean(goal.numpy() < 0)),
        "return_mean": float(r.mean()),
        "return_se": float(r.std(ddof=1) / math.sqrt(episodes)),
        "length_mean": float(lengths.mean()),
        "terms": {name: float(terms[:, k].mean()) for k, name in enumerate(TERMS)},
    }


def climb(policy: str, episodes: int, worlds: int = 16, seed: int = 0, **curriculum: Any) -> dict[str, Any]:
    """``episodes`` episodes in ``worlds`` autoresetting worlds under a :class:`Curriculum`
    (keyword arguments: its ``lam``, ``window``): when each level was first reached."""
    import torch

    schedule = Curriculum(**curriculum)
    env = vsss_v0.batched_env(worlds, difficulty=schedule.difficulty)
    obs, _ = env.reset(seed=seed)
    gen = torch.Generator().manual_seed(seed)
    reached = {schedule.difficulty: 0}
    frames = {schedule.difficulty: 0}
    steps = 0
    returns: list[float] = []
    while schedule.episodes < episodes:
        obs, _, terminated, truncated, info = env.step(_actions(policy, obs, gen))
        steps += worlds
        done = (terminated | truncated).nonzero().flatten().tolist()
        for w in done:  # in world order, as the training loop feeds them
            returns.append(float(info["episode_return"][w, 0]))
            level = schedule.update(returns[-1])
            reached.setdefault(level, schedule.episodes)
            frames.setdefault(level, steps)
        if done:
            env.set_difficulty(schedule.difficulty)
    return {
        "policy": policy,
        "episodes": schedule.episodes,
        "worlds": worlds,
        "lam": schedule.lam,
        "window": schedule.window,
        "final_difficulty": schedule.difficulty,
        "best_window_mean": schedule.best_mean if math.isfinite(schedule.best_mean) else None,
        "first_episode_at_level": {str(k): v for k, v in sorted(reached.items())},
        "first_frame_at_level": {str(k): v for k, v in sorted(frames.items())},
        "return_mean": float(np.mean(returns)),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m soccerzoo.benchmark.curriculum_calibration")
    parser.add_argument("--episodes", type=int, default=1000, help="episodes per policy and difficulty")
    parser.add_argument("--difficulties", type=float, nargs="+", default=[0.0, *LEVELS])
    parser.add_argument("--climb-episodes", type=int, default=400)
    parser.add_argument("--worlds", type=int, default=16, help="worlds of the climb (a training run's num_envs)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", type=Path, default=None, help="also write the figures here (atomically)")
    args = parser.parse_args(argv)
    if args.episodes < 2 or args.climb_episodes < 1 or args.worlds < 1:
        parser.error("--episodes must be at least 2, --climb-episodes and --worlds at least 1")
    started = time.perf_counter()
    weights = dataclasses.asdict(RewardWeights())
    print(f"VSSS reward weights {weights}; lambda {DEFAULT_LAMBDA:g}, window {DEFAULT_WINDOW}")
    header = f"{'policy':<9} {'difficulty':>10} {'scored':>7} {'conceded':>8} {'return':>16}"
    print(f"\n{header}  term means ({', '.join(TERMS)})")
    levels = []
    for policy in POLICIES:
        for d in args.difficulties:
            row = returns_per_difficulty(policy, d, args.episodes, args.seed)
            levels.append(row)
            terms = " ".join(f"{v:7.1f}" for v in row["terms"].values())
            print(f"{policy:<9} {d:>10.2f} {row['scored']:>7.1%} {row['conceded']:>8.1%} "
                  f"{row['return_mean']:>8.1f} +- {row['return_se']:<5.1f}  {terms}")  # fmt: skip
    print(f"\nthe climb: {args.climb_episodes} episodes in {args.worlds} worlds, Eq. 5 with lambda "
          f"{DEFAULT_LAMBDA:g} and a {DEFAULT_WINDOW}-episode window")  # fmt: skip
    climbs = []
    for policy in POLICIES:
        row = climb(policy, args.climb_episodes, args.worlds, args.seed)
        climbs.append(row)
        at = ", ".join(f"{k} at episode {v} (frame {row['first_frame_at_level'][k]})"
                       for k, v in row["first_episode_at_level"].items())  # fmt: skip
        print(f"{policy:<9} final difficulty {row['final_difficulty']:g}; reached {at}")
    if args.json is not None:
        doc = {"command": "python -m soccerzoo.benchmark.curriculum_calibration " + " ".join(argv or []),
               "reward_weights": weights, "lam": DEFAULT_LAMBDA, "window": DEFAULT_WINDOW,
               "levels": levels, "climbs": climbs, "seconds": round(time.perf_counter() - started, 1),
               **_provenance()}  # fmt: skip
        atomic_write_text(args.json, json.dumps(doc, indent=2) + "\n")
    return 0


def _provenance() -> dict[str, Any]:
    from soccerzoo.baselines.common.checkpoint import git_commit
    from soccerzoo.baselines.common.machine import cpu_model

    return {"commit": git_commit(), "machine": cpu_model()}


if __name__ == "__main__":
    raise SystemExit(main())
