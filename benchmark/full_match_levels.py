"""The built-in teams' strength: the medium team against each level, as the seed's Table 1.

    python -m soccerzoo.benchmark.full_match_levels [--matches 200] [--half-time-s 300]
                                                    [--opponents weak medium strong] [--seed 1]
                                                    [--threads N] [--json FILE]

Plays ``--matches`` full matches of the built-in medium team (left) against each opponent
level, all matches of a pairing at once in one batched simulation (the compiled kernels,
``--threads`` CPU threads; match ``i`` has world ``i``'s random stream of the seed), and
prints wins, draws and losses of the medium team, its average goals scored and conceded, and
the matches' average shots, passes, possession and rule events. The seed's Table 1 (BahiaRT
before learning, 100 matches each): against a weaker team W59 D41 L0, 0.87 - 0.00; a similar
one W16 D58 L26, 0.31 - 0.41; a stronger one W0 D0 L100, 0.01 - 5.64.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import datetime  # noqa: E402
import json  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import numpy as np  # noqa: E402

from ..baselines.common.provenance import commit  # noqa: E402

__all__ = ["SEED_TABLE_1", "play_pairing", "main"]

# the seed's Table 1: opponent strength -> (wins, draws, losses, goals scored, goals conceded)
SEED_TABLE_1 = {
    "weak": ("WITS-FC", 59, 41, 0, 0.87, 0.00),
    "medium": ("ITAndroids", 16, 58, 26, 0.31, 0.41),
    "strong": ("magmaOffenburg", 0, 0, 100, 0.01, 5.64),
}


def play_pairing(opponent: str, matches: int, half_time_s: float, seed: int, threads: int = 1) -> dict[str, Any]:
    """``matches`` matches of the medium team against ``opponent``: results and averages."""
    from soccerzoo.envs.full_match.config import FullMatchConfig
    from soccerzoo.envs.full_match.simulation import FullMatchSimulation

    cfg = FullMatchConfig(controlled=(), half_time_s=half_time_s, team="medium", opponent=opponent)
    sim = FullMatchSimulation(cfg, matches, num_threads=threads)
    sim.seed(seed)
    sim.reset()
    start = time.perf_counter()
    while not sim.step().done.min() > 0:  # a finished match stays over (no automatic restarts)
        pass
    took = time.perf_counter() - start
    s = sim.state
    scored, conceded = s.score_left, s.score_right
    possession = s.possession_left / np.maximum(s.possession_left + s.possession_right, 1e-9)
    return {
        "opponent": opponent,
        "matches": matches,
        "wins": int((scored > conceded).sum()),
        "draws": int((scored == conceded).sum()),
        "losses": int((scored < conceded).sum()),
        "goals_scored": float(scored.mean()),
        "goals_conceded": float(conceded.mean()),
        "shots": [float(s.shots_left.mean()), float(s.shots_right.mean())],
        "passes": [float(s.passes_left.mean()), float(s.passes_right.mean())],
        "possession": float(possession.mean()),
        "events": {e: float(v.mean()) for e, v in s.events.items()},
        "seconds": took,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m soccerzoo.benchmark.full_match_levels", description=__doc__.splitlines()[0]
    )
    parser.add_argument("--matches", type=int, default=200, help="matches per pairing (default 200)")
    parser.add_argument("--half-time-s", type=float, default=300.0, help="length of each half (default 300)")
    parser.add_argument("--opponents", nargs="+", default=["weak", "medium", "strong"],
                        choices=["weak", "medium", "strong"])  # fmt: skip
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--threads", type=int, default=1, help="CPU threads sharing a pairing's matches (default 1)")
    parser.add_argument("--json", type=Path, help="also write the results to this JSON file")
    args = parser.parse_args(argv)
    if args.matches < 1 or not args.half_time_s > 0 or args.threads < 1:
        parser.error("--matches, --half-time-s and --threads must be positive")
    rows = [play_pairing(o, args.matches, args.half_time_s, args.seed, args.threads) for o in args.opponents]
    print(f"medium team against each level, {args.matches} matches of 2 x {args.half_time_s:g} s (seed {args.seed})")
    print("| opponent | W | D | L | goals scored | goals conceded | shots | passes | possession | seed's Table 1 |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        name, w, d, lo, gs, gc = SEED_TABLE_1[r["opponent"]]
        print(f"| {r['opponent']} | {r['wins']} | {r['draws']} | {r['losses']} | {r['goals_scored']:.2f} | "
              f"{r['goals_conceded']:.2f} | {r['shots'][0]:.1f} - {r['shots'][1]:.1f} | "
              f"{r['passes'][0]:.1f} - {r['passes'][1]:.1f} | {r['possession']:.2f} | "
              f"{name}: W{w} D{d} L{lo}, {gs:.2f} - {gc:.2f} |")  # fmt: skip
    for r in rows:
        events = ", ".join(f"{k} {v:.2f}" for k, v in r["events"].items())
        print(f"{r['opponent']}: {r['seconds']:.1f} s; events per match: {events}")
    if args.json:
        tmp = args.json.with_suffix(args.json.suffix + ".tmp")
        report = {"benchmark": "soccerzoo.benchmark.full_match_levels", "commit": commit(),
                  "date": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
                  "command": " ".join(["python -m soccerzoo.benchmark.full_match_levels", *(argv or sys.argv[1:])]),
                  "matches": args.matches, "half_time_s": args.half_time_s, "seed": args.seed,
                  "seed_table_1": SEED_TABLE_1, "results": rows}  # fmt: skip
        tmp.write_text(json.dumps(report, indent=2) + "\n")
        tmp.replace(args.json)  # atomic: a crash never leaves half a file
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
