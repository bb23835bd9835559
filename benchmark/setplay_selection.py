"""The reference policies of set-play selection against each built-in level: the seed's Tables 1 and 2.

    python -m soccerzoo.benchmark.setplay_selection [--policies random case_based] [--matches 100]
                                                    [--half-time-s 300] [--opponents weak medium strong]
                                                    [--seed 0] [--workers 2] [--setplays FILE] [--json FILE]

Plays ``--matches`` matches of ``full_match_v0.parallel_env(control="setplay")`` (the medium
team on the left, its selector choosing set plays from the organised library) against each
opponent level, for each reference policy: ``random`` (a uniformly random valid cluster at
every decision) and ``case_based`` (case-based reasoning over the whole library, without
clusters: the seed's team before learning). Prints wins, draws and losses, average goals
scored and conceded (the seed's Tables 1 and 2), and the set plays' decisions, successes and
failures and mean reward. Matches run in ``--workers`` processes; match ``k`` uses seed
``seed + k`` whatever the number of workers, so results do not depend on it.

For comparison, the seed reports BahiaRT before learning (Table 1): W59 D41 L0, 0.87 - 0.00
against a weaker team; W16 D58 L26, 0.31 - 0.41 against a similar one; W0 D0 L100,
0.01 - 5.64 against a stronger one; and after learning (Table 2): W67 D33 L0, 1.03 - 0;
W26 D53 L21, 0.45 - 0.28; W0 D0 L100, 0.01 - 5.14.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import json  # noqa: E402
import time  # noqa: E402
from concurrent.futures import ProcessPoolExecutor  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import numpy as np  # noqa: E402

__all__ = ["SEED_TABLE_2", "play_match", "summarise", "main"]

POLICIES = ("random", "case_based")
# the seed's Table 2 (after learning): opponent strength -> (team, W, D, L, goals scored, conceded)
SEED_TABLE_2 = {
    "weak": ("WITS-FC", 67, 33, 0, 1.03, 0.00),
    "medium": ("ITAndroids", 26, 53, 21, 0.45, 0.28),
    "strong": ("magmaOffenburg", 0, 0, 100, 0.01, 5.14),
}


def play_match(policy: str, opponent: str, half_time_s: float, seed: int, setplays: str | None) -> dict[str, Any]:
    """One match of set-play selection with a reference policy: the final ``match`` info."""
    from soccerzoo.envs import full_match_v0

    env = full_match_v0.parallel_env(control="setplay", setplays=setplays, opponent=opponent,
                                     half_time_s=half_time_s,
                                     selection="case_based" if policy == "case_based" else "policy")  # fmt: skip
    rng = np.random.default_rng(seed)
    _, infos = env.reset(seed=seed)
    while env.agents:
        mask = infos["left_selector"]["action_mask"]
        action = int(rng.choice(np.flatnonzero(mask))) if mask.any() else 0
        _, _, _, _, infos = env.step({"left_selector": action})
    match = env.details["left_selector"]["match"]
    return {
        "result": match["result"],
        "goals_for": match["goals"]["left"],
        "goals_against": match["goals"]["right"],
        "setplays": {k: v for k, v in match["setplay_stats"].items() if k != "cluster_uses"},
    }


def summarise(policy: str, opponent: str, matches: list[dict[str, Any]]) -> dict[str, Any]:
    n = len(matches)
    stats = {k: sum(m["setplays"][k] for m in matches) for k in matches[0]["setplays"]}
    return {
        "policy": policy,
        "opponent": opponent,
        "matches": n,
        "wins": sum(m["result"] == "win" for m in matches),
        "draws": sum(m["result"] == "draw" for m in matches),
        "losses": sum(m["result"] == "loss" for m in matches),
        "goals_for": sum(m["goals_for"] for m in matches) / n,
        "goals_against": sum(m["goals_against"] for m in matches) / n,
        "decisions_per_match": stats["decisions"] / n,
        "setplays_per_match": stats["started"] / n,
        "success_rate": stats["succeeded"] / max(stats["started"], 1),
        "failure_rate": stats["failed"] / max(stats["started"], 1),
        "mean_reward_per_setplay": stats["reward"] / max(stats["started"], 1),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m soccerzoo.benchmark.setplay_selection",
                                     description=__doc__.splitlines()[0])  # fmt: skip
    parser.add_argument("--policies", nargs="+", default=list(POLICIES), choices=POLICIES)
    parser.add_argument("--matches", type=int, default=100)
    parser.add_argument("--half-time-s", type=float, default=300.0)
    parser.add_argument("--opponents", nargs="+", default=["weak", "medium", "strong"],
                        choices=["weak", "medium", "strong"])  # fmt: skip
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--setplays", type=str, default=None, help="a clustering artefact (default: the shipped one)")
    parser.add_argument("--json", type=Path, help="also write the results to this JSON file")
    args = parser.parse_args(argv)
    if args.matches < 1 or args.workers < 1 or not args.half_time_s > 0 or args.seed < 0:
        parser.error("--matches, --workers and --half-time-s must be positive, --seed not negative")
    rows = []
    start = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        for policy in args.policies:
            for opponent in args.opponents:
                jobs = [pool.submit(play_match, policy, opponent, args.half_time_s, args.seed + k, args.setplays)
                        for k in range(args.matches)]  # fmt: skip
                row = summarise(policy, opponent, [j.result() for j in jobs])
                rows.append(row)
                print(
                    f"{policy:>10} v {opponent:<6}  W{row['wins']:>3} D{row['draws']:>3} L{row['losses']:>3}  "
                    f"{row['goals_for']:.2f} - {row['goals_against']:.2f}  set plays/match "
                    f"{row['setplays_per_match']:.1f}, succeeded {row['success_rate']:.0%}, "
                    f"failed {row['failure_rate']:.0%}, reward/play {row['mean_reward_per_setplay']:.3g}",
                    flush=True,
                )
    took = time.perf_counter() - start
    print(f"{len(rows) * args.matches} matches of 2 x {args.half_time_s:g} s in {took:.0f} s ({args.workers} workers)")
    if args.json:
        from soccerzoo.envs.engine.atomic import atomic_write_text

        doc = {"matches": args.matches, "half_time_s": args.half_time_s, "seed": args.seed, "results": rows}
        atomic_write_text(args.json, json.dumps(doc, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
