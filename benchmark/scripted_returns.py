"""Returns of the scripted attacker per difficulty: the basis of the curriculum's lambda.

    python -m soccerzoo.benchmark.scripted_returns [--episodes 1000] [--seed 0]

For each difficulty, plays ``--episodes`` independent episodes (one per batched world)
with :func:`~soccerzoo.envs.vsss.control.scripted_attacker` under the default reward
weights, and prints the goal rates, the mean return and the best mean over 100
consecutive episodes, the statistic the seed's Eq. 5 divides by lambda. The default lambda
(:data:`soccerzoo.envs.vsss.curriculum.DEFAULT_LAMBDA`) is that best mean at difficulty 0,
rounded.
"""

from __future__ import annotations

import argparse

import numpy as np

from .demo import play_episodes_detailed

__all__ = ["main"]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m soccerzoo.benchmark.scripted_returns")
    parser.add_argument("--episodes", type=int, default=1000)
    parser.add_argument("--difficulties", type=float, nargs="+", default=[0.0, 0.1, 0.25, 0.55, 1.0])
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    if args.episodes < 100:
        parser.error("--episodes must be at least 100 (one curriculum window)")
    print(f"scripted attacker, {args.episodes} episodes per difficulty, default reward weights")
    print(f"{'difficulty':>10} {'scored':>7} {'conceded':>8} {'mean return':>12} {'best 100-ep mean':>17}")
    for d in args.difficulties:
        outcome, returns, *_ = play_episodes_detailed("scripted", d, args.episodes, args.seed)
        windows = np.convolve(returns, np.ones(100) / 100, mode="valid")
        print(
            f"{d:>10.2f} {np.mean(outcome > 0):>7.1%} {np.mean(outcome < 0):>8.1%} "
            f"{returns.mean():>12.2f} {windows.max():>17.2f}"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
