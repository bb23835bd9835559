"""The reference policies of set-play selection against each built-in level: the seed's Tables 1 and 2.

    python -m soccerzoo.benchmark.setplay_selection [--policies random case_based builtin] [--matches 100]
                                                    [--half-time-s 300] [--opponents weak medium strong]
                                                    [--seed 0] [--workers 2] [--setplays FILE] [--json FILE]
                                                    [--ideas]

Plays ``--matches`` matches of ``full_match_v0.parallel_env(control="setplay")`` (the medium
team on the left, its selector choosing set plays from the organised library) against each
opponent level, for each reference policy: ``random`` (a uniformly random valid cluster at
every decision) and ``case_based`` (case-based reasoning over the whole library, without
clusters). ``builtin`` plays the same medium team without set plays (the full match's compiled
simulation, one world per match, seeded as ``full_match_levels``): the team the set plays must
not make weaker, and the seed's team before learning (its Table 1; the environment's
``selection="builtin"``, the leaderboard's ``scripted`` reference on ``full_match/setplay``). Prints wins, draws and
losses, average goals scored and conceded (the seed's Tables 1 and 2) with the standard error
of the mean goal difference, and the set plays' decisions, successes and failures and mean
reward; ``--ideas`` adds a table per play idea: plays started, succeeded, failed and
interrupted, their mean steps done and ball progress, and the commonest reasons they ended.
Matches run in ``--workers`` processes; match ``k`` uses seed ``seed + k`` whatever the number
of workers, so results do not depend on it.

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
import math  # noqa: E402
import time  # noqa: E402
from collections import Counter  # noqa: E402
from concurrent.futures import ProcessPoolExecutor  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import numpy as np  # noqa: E402

__all__ = ["SEED_TABLE_2", "play_match", "play_builtin", "summarise", "idea_table", "main"]

POLICIES = ("random", "case_based", "builtin")
OUTCOMES = ("succeeded", "failed", "interrupted")
# what each play's record keeps (from the environment's details[agent]["setplays"])
PLAY_FIELDS = ("idea", "outcome", "reason", "steps_done", "duration_s", "delta_x", "similarity", "goal_scored",
               "goal_conceded")  # fmt: skip
# the seed's Table 2 (after learning): opponent strength -> (team, W, D, L, goals scored, conceded)
SEED_TABLE_2 = {
    "weak": ("WITS-FC", 67, 33, 0, 1.03, 0.00),
    "medium": ("ITAndroids", 26, 53, 21, 0.45, 0.28),
    "strong": ("magmaOffenburg", 0, 0, 100, 0.01, 5.14),
}


def play_match(policy: str, opponent: str, half_time_s: float, seed: int, setplays: str | None) -> dict[str, Any]:
    """One match of set-play selection with a reference policy: the result and every play's record."""
    from soccerzoo.envs import full_match_v0

    env = full_match_v0.parallel_env(control="setplay", setplays=setplays, opponent=opponent,
                                     half_time_s=half_time_s,
                                     selection="case_based" if policy == "case_based" else "policy")  # fmt: skip
    rng = np.random.default_rng(seed)
    _, infos = env.reset(seed=seed)
    plays: list[dict[str, Any]] = []
    while env.agents:
        mask = infos["left_selector"]["action_mask"]
        action = int(rng.choice(np.flatnonzero(mask))) if mask.any() else 0
        _, _, _, _, infos = env.step({"left_selector": action})
        plays.extend(env.details["left_selector"]["setplays"])
    match = env.details["left_selector"]["match"]
    return {
        "result": match["result"],
        "goals_for": match["goals"]["left"],
        "goals_against": match["goals"]["right"],
        "setplays": {k: v for k, v in match["setplay_stats"].items() if k != "cluster_uses"},
        "plays": [{k: p[k] for k in PLAY_FIELDS} for p in plays],
    }


def play_builtin(opponent: str, half_time_s: float, seed: int, matches: int) -> list[dict[str, Any]]:
    """``matches`` matches of the medium team without set plays (one batched simulation, world
    ``k`` has the ``k``-th random stream of ``seed``), in :func:`play_match`'s form."""
    from soccerzoo.envs.full_match.config import FullMatchConfig
    from soccerzoo.envs.full_match.simulation import FullMatchSimulation

    cfg = FullMatchConfig(controlled=(), half_time_s=half_time_s, team="medium", opponent=opponent)
    sim = FullMatchSimulation(cfg, matches)
    sim.seed(seed)
    sim.reset()
    while not sim.step().done.min() > 0:  # a finished match stays over (no automatic restarts)
        pass
    out = []
    for gf, ga in zip(sim.state.score_left.tolist(), sim.state.score_right.tolist()):
        result = "win" if gf > ga else ("loss" if gf < ga else "draw")
        out.append({"result": result, "goals_for": int(gf), "goals_against": int(ga), "setplays": {}, "plays": []})
    return out


def summarise(policy: str, opponent: str, matches: list[dict[str, Any]]) -> dict[str, Any]:
    n = len(matches)
    stats = {k: sum(m["setplays"].get(k, 0) for m in matches) for k in ("decisions", "started", "succeeded",
                                                                      "failed", "reward")}  # fmt: skip
    diff = np.asarray([m["goals_for"] - m["goals_against"] for m in matches], dtype=float)
    return {
        "policy": policy,
        "opponent": opponent,
        "matches": n,
        "wins": sum(m["result"] == "win" for m in matches),
        "draws": sum(m["result"] == "draw" for m in matches),
        "losses": sum(m["result"] == "loss" for m in matches),
        "goals_for": sum(m["goals_for"] for m in matches) / n,
        "goals_against": sum(m["goals_against"] for m in matches) / n,
        "goal_difference": float(diff.mean()),
        "goal_difference_se": float(diff.std(ddof=1) / math.sqrt(n)) if n > 1 else float("nan"),
        "decisions_per_match": stats["decisions"] / n,
        "setplays_per_match": stats["started"] / n,
        "success_rate": stats["succeeded"] / max(stats["started"], 1),
        "failure_rate": stats["failed"] / max(stats["started"], 1),
        "mean_reward_per_setplay": stats["reward"] / max(stats["started"], 1),
        "ideas": idea_table([p for m in matches for p in m["plays"]]),
    }


def idea_table(plays: list[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """Per play idea: plays started, how many succeeded, failed, were interrupted, their mean
    steps done and ball progress (m), and the three commonest reasons they ended."""
    table: dict[str, dict[str, Any]] = {}
    for idea in sorted({p["idea"] for p in plays}):
        mine = [p for p in plays if p["idea"] == idea]
        counts = Counter(p["outcome"] for p in mine)
        reasons = Counter(f"{p['outcome'][0]}:{p['reason']}" for p in mine)
        table[idea] = {
            "started": len(mine),
            **{o: counts.get(o, 0) for o in OUTCOMES},
            "steps_done": sum(p["steps_done"] for p in mine) / len(mine),
            "delta_x": sum(p["delta_x"] for p in mine) / len(mine),
            "reasons": dict(reasons.most_common(3)),
        }
    return table


def _print_ideas(row: dict[str, Any], matches: int) -> None:
    print(f"\n{row['policy']} v {row['opponent']}, {matches} matches: set plays per idea")
    print("| idea | started | succeeded | failed | interrupted | success rate | steps done | ball dx (m) | reasons |")
    print("|---|---|---|---|---|---|---|---|---|")
    for idea, r in row["ideas"].items():
        reasons = ", ".join(f"{k} {v}" for k, v in r["reasons"].items())
        rate = r["succeeded"] / r["started"]
        print(f"| {idea} | {r['started']} | {r['succeeded']} | {r['failed']} | {r['interrupted']} | {rate:.0%} | "
              f"{r['steps_done']:.2f} | {r['delta_x']:+.1f} | {reasons} |")  # fmt: skip
    print()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m soccerzoo.benchmark.setplay_selection",
                                     description=__doc__.splitlines()[0])  # fmt: skip
    parser.add_argument("--policies", "--policy", nargs="+", default=["random", "case_based"], choices=POLICIES)
    parser.add_argument("--matches", type=int, default=100)
    parser.add_argument("--half-time-s", type=float, default=300.0)
    parser.add_argument("--opponents", nargs="+", default=["weak", "medium", "strong"],
                        choices=["weak", "medium", "strong"])  # fmt: skip
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--setplays", type=str, default=None, help="a clustering artefact (default: the shipped one)")
    parser.add_argument("--ideas", action="store_true", help="also print the set plays' outcomes per play idea")
    parser.add_argument("--json", type=Path, help="also write the results to this JSON file")
    args = parser.parse_args(argv)
    if args.matches < 1 or args.workers < 1 or not args.half_time_s > 0 or args.seed < 0:
        parser.error("--matches, --workers and --half-time-s must be positive, --seed not negative")
    rows = []
    start = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        for policy in args.policies:
            for opponent in args.opponents:
                if policy == "builtin":
                    results = play_builtin(opponent, args.half_time_s, args.seed, args.matches)
                else:
                    jobs = [pool.submit(play_match, policy, opponent, args.half_time_s, args.seed + k, args.setplays)
                            for k in range(args.matches)]  # fmt: skip
                    results = [j.result() for j in jobs]
                row = summarise(policy, opponent, results)
                rows.append(row)
                print(
                    f"{policy:>10} v {opponent:<6}  W{row['wins']:>3} D{row['draws']:>3} L{row['losses']:>3}  "
                    f"{row['goals_for']:.2f} - {row['goals_against']:.2f}  goal difference "
                    f"{row['goal_difference']:+.2f} +- {row['goal_difference_se']:.2f}  set plays/match "
                    f"{row['setplays_per_match']:.1f}, succeeded {row['success_rate']:.0%}, "
                    f"failed {row['failure_rate']:.0%}, reward/play {row['mean_reward_per_setplay']:.3g}",
                    flush=True,
                )
                if args.ideas and row["ideas"]:
                    _print_ideas(row, args.matches)
    took = time.perf_counter() - start
    print(f"{len(rows) * args.matches} matches of 2 x {args.half_time_s:g} s in {took:.0f} s ({args.workers} workers)")
    if args.json:
        from soccerzoo.envs.engine.atomic import atomic_write_text

        doc = {"matches": args.matches, "half_time_s": args.half_time_s, "seed": args.seed, "results": rows}
        atomic_write_text(args.json, json.dumps(doc, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
