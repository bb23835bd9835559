"""Outcomes and rewards of the corner kick's reference policies (scripted set play and random).

    python -m soccerzoo.benchmark.corner_kick_reference [--episodes 500] [--seed 0] [--json FILE]

For each scene (open goal, tap-in finish, goalkeeper, goalkeeper and two defenders, the full
defence of goalkeeper and four defenders, at difficulty 0.5 and 1; and the open goal in
continuous mode) plays ``--episodes`` episodes of the scripted set play and of uniformly random
actions, and prints the goal
rate with its 95% Wilson interval, every outcome's share and both agents' mean rewards (the
seed reports kicker 1.42 and crosser about -3.3 for its trained TD3 policy).
"""

from __future__ import annotations

import argparse
import collections
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["SCENES", "wilson", "evaluate", "main"]

SCENES = {
    "open goal": {},
    "open goal, tap-in": {"finish": "tap_in"},
    "goalkeeper d=0.5": {"goalkeeper": True},
    "goalkeeper + 2 defenders d=0.5": {"goalkeeper": True, "n_defenders": 2},
    "goalkeeper + 4 defenders d=0.5": {"goalkeeper": True, "n_defenders": 4},
    "goalkeeper + 4 defenders d=1": {"goalkeeper": True, "n_defenders": 4, "difficulty": 1.0},
    "continuous mode, open goal": {"mode": "continuous"},
}


def wilson(successes: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """95% Wilson score interval of a rate."""
    if n == 0:
        return 0.0, 1.0
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return max(centre - half, 0.0), min(centre + half, 1.0)


def evaluate(kwargs: dict[str, Any], policy: str, episodes: int, seed: int) -> dict[str, Any]:
    from soccerzoo.envs import corner_kick_v0

    env = corner_kick_v0.parallel_env(**kwargs)
    rng = np.random.default_rng(seed)
    outcomes: collections.Counter[str] = collections.Counter()
    rewards = {"crosser": 0.0, "kicker": 0.0}
    for i in range(episodes):
        obs, _ = env.reset(seed=seed + i)
        while env.agents:  # one step in macro mode, up to 500 in continuous mode
            if policy == "random":
                actions = corner_kick_v0.random_actions(env, rng)
            elif env.config.mode == "macro":
                actions = corner_kick_v0.scripted_actions(obs, env.config)
            else:
                actions = corner_kick_v0.scripted_continuous_actions(obs, env.config)
            obs, r, _, _, infos = env.step(actions)
            for a in rewards:
                rewards[a] += r[a] / episodes
        outcomes[env.details["kicker"]["outcome"]] += 1
    env.close()
    goals = outcomes["goal"]
    return {
        "goal_rate": goals / episodes,
        "goal_rate_ci95": wilson(goals, episodes),
        "outcomes": {k: v / episodes for k, v in sorted(outcomes.items())},
        "mean_reward": rewards,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m soccerzoo.benchmark.corner_kick_reference")
    parser.add_argument("--episodes", type=int, default=500)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", type=Path, help="also write the results to this JSON file")
    args = parser.parse_args(argv)
    if args.episodes < 1:
        parser.error("--episodes must be positive")
    rows = []
    print(f"corner_kick_v0, {args.episodes} episodes per row, seeds {args.seed}..")
    print(f"{'scene':<32} {'policy':<9} {'goals':>6} {'95% CI':>14} {'kicker':>7} {'crosser':>8}  outcomes")
    for scene, kwargs in SCENES.items():
        for policy in ("scripted", "random"):
            res = evaluate(kwargs, policy, args.episodes, args.seed)
            lo, hi = res["goal_rate_ci95"]
            shares = ", ".join(f"{k} {v:.1%}" for k, v in res["outcomes"].items())
            print(
                f"{scene:<32} {policy:<9} {res['goal_rate']:>6.1%} {f'[{lo:.1%}, {hi:.1%}]':>14} "
                f"{res['mean_reward']['kicker']:>7.2f} {res['mean_reward']['crosser']:>8.2f}  {shares}"
            )
            rows.append({"scene": scene, "kwargs": kwargs, "policy": policy, **res})
    if args.json:
        tmp = args.json.with_suffix(args.json.suffix + ".tmp")
        tmp.write_text(json.dumps({"episodes": args.episodes, "seed": args.seed, "results": rows}, indent=2))
        tmp.replace(args.json)  # atomic: a crash never leaves half a file
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
