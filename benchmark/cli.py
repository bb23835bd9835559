"""The ``soccerzoo`` command.

    soccerzoo demo [--worlds N] [--difficulties D ...] [--seed S]
    soccerzoo setplays generate|cluster|check ...   (see soccerzoo.envs.full_match.setplays.commands)
    soccerzoo train --env ENV --algo ALGO ...        (see soccerzoo.baselines.commands)
    soccerzoo evaluate CHECKPOINT | --policy random|scripted --env ENV ...
    soccerzoo leaderboard [--suite S] [--tracks ...] [--algos ...] ...   (see soccerzoo.leaderboards.commands)
    soccerzoo watch --env ENV [--checkpoint FILE | --policy random|scripted] [--save FILE.rrd] ...
    soccerzoo replay FILE.rrd [--summary]
    soccerzoo heatmap SOURCE [SOURCE] [--env ENV] [--out FILE.png] ...   (see soccerzoo.benchmark.watch)

``demo`` runs the VSSS attacker with the scripted attacker and with uniformly random
actions at several difficulties, and the corner kick's scripted set play and random actions
with and without defenders (when pybullet is installed), and prints how often each scores.
It trains nothing.
"""

from __future__ import annotations

import argparse
import sys

__all__ = ["main"]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="soccerzoo", description="SoccerZoo: robot-soccer benchmark environments")
    commands = parser.add_subparsers(dest="command", required=True)
    demo = commands.add_parser("demo", help="scripted and random policies on vsss_v0 and corner_kick_v0: goal rates")
    demo.add_argument("--worlds", type=int, default=100, help="episodes per row (policy and difficulty or defence)")
    demo.add_argument("--difficulties", type=float, nargs="+", default=[0.0, 0.25, 0.55, 1.0])
    demo.add_argument("--seed", type=int, default=0)
    from ..envs.full_match.setplays import commands as setplays

    setplays.add_parser(commands)
    from ..baselines import commands as baselines

    baselines.add_parsers(commands)
    from ..leaderboards import commands as leaderboard

    leaderboard.add_parser(commands)
    from . import watch

    watch.add_parsers(commands)
    args = parser.parse_args(argv)
    if args.command == "setplays":
        return setplays.run(args, parser)
    if args.command in ("train", "evaluate"):
        return baselines.run(args, parser)
    if args.command == "leaderboard":
        return leaderboard.run(args, parser)
    if args.command in ("watch", "replay", "heatmap"):
        return watch.run(args, parser)
    if args.command == "demo":
        from .demo import run_demo

        if args.worlds < 1:
            parser.error("--worlds must be positive")
        try:
            run_demo(args.worlds, args.difficulties, args.seed)
        except ValueError as err:  # a bad difficulty, named by the environment
            parser.error(str(err))
    return 0


if __name__ == "__main__":
    sys.exit(main())
