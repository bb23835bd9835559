"""The ``soccerzoo`` command (also ``python -m soccerzoo``).

    soccerzoo --version                               (the installed version and the commit it came from)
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
import importlib
import sys

__all__ = ["build_parser", "main"]

# command -> module (under soccerzoo) whose run(args, parser) carries it out; "demo" is below
RUNNERS = {
    "setplays": "envs.full_match.setplays.commands",
    "train": "baselines.commands",
    "evaluate": "baselines.commands",
    "leaderboard": "leaderboards.commands",
    "watch": "benchmark.watch",
    "replay": "benchmark.watch",
    "heatmap": "benchmark.watch",
}


class _VersionAction(argparse.Action):
    """``--version``: the installed version and commit, looked up only when asked for."""

    def __init__(self, option_strings: list[str], dest: str = argparse.SUPPRESS, **kwargs: object):
        super().__init__(option_strings, dest, nargs=0, default=argparse.SUPPRESS, **kwargs)

    def __call__(self, parser: argparse.ArgumentParser, namespace: object, values: object, option: object = None):
        from .baselines.common.provenance import describe

        print(describe())
        parser.exit()


# A package the commands import, by top-level module name -> the extra that installs it. torch
# alone is the torch extra for ``demo`` (the batched simulators) and the rl extra for the others.
EXTRAS = {
    "torch": "rl",
    "torchrl": "rl",
    "tensordict": "rl",
    "rsl_rl": "rl",
    "scipy": "rl",
    "tqdm": "rl",
    "tensorboard": "rl",
    "pybullet": "corner-kick",
    "rerun": "viz",
    "moviepy": "viz",
    "imageio": "viz",
    "imageio_ffmpeg": "viz",
    "matplotlib": "plots",
    "pygame": "render",
    "ray": "ray",
}


def missing_extra(command: str, err: ImportError) -> str | None:
    """What to tell a user whose ``command`` failed on ``err`` for want of an optional package:
    which extra to install. ``None`` when ``err`` is no such case (a bug, to be shown as one)."""
    if "pip install 'soccerzoo[" in str(err):  # import_optional's message names the extra already
        return str(err)
    name = (getattr(err, "name", None) or "").split(".")[0]
    extra = "torch" if command == "demo" and name == "torch" else EXTRAS.get(name)
    if extra is None:
        return None
    return f"it needs {name}, which is not installed; install it with: pip install 'soccerzoo[{extra}]'"


def build_parser() -> argparse.ArgumentParser:
    """The ``soccerzoo`` command's parser, every subcommand's arguments included."""
    from .baselines import commands as baselines
    from .benchmark import watch
    from .envs.full_match.setplays import commands as setplays
    from .leaderboards import commands as leaderboard

    parser = argparse.ArgumentParser(prog="soccerzoo", description="SoccerZoo: robot-soccer benchmark environments")
    parser.add_argument("--version", action=_VersionAction, help="print the version and the commit it came from")
    commands = parser.add_subparsers(dest="command", required=True)
    demo = commands.add_parser("demo", help="scripted and random policies on vsss_v0 and corner_kick_v0: goal rates")
    demo.add_argument("--worlds", type=int, default=100, help="episodes per row (policy and difficulty or defence)")
    demo.add_argument("--difficulties", type=float, nargs="+", default=[0.0, 0.25, 0.55, 1.0])
    demo.add_argument("--seed", type=int, default=0)
    setplays.add_parser(commands)
    baselines.add_parsers(commands)
    leaderboard.add_parser(commands)
    watch.add_parsers(commands)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return _run(args, parser)
    except ImportError as err:  # an extra that is not installed: say which, without a traceback
        message = missing_extra(args.command, err)
        if message is None:
            raise
        print(f"soccerzoo {args.command}: error: {message}", file=sys.stderr)
        return 2


def _run(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    if args.command != "demo":
        return importlib.import_module(f"{__package__}.{RUNNERS[args.command]}").run(args, parser)
    from .benchmark.demo import run_demo

    if args.worlds < 1:
        parser.error("--worlds must be positive")
    try:
        run_demo(args.worlds, args.difficulties, args.seed)
    except ValueError as err:  # a bad difficulty, named by the environment
        parser.error(str(err))
    return 0
