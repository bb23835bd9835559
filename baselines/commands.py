"""``soccerzoo train`` and ``soccerzoo evaluate``.

    soccerzoo train --env ENV --algo ALGO [--env-arg KEY=VALUE ...] [--config FILE]
                    [--set SECTION.KEY=VALUE ...] [--seed N] [--steps N] [--device cpu|cuda]
                    [--out DIR] [--resume] [--print-config] [--no-progress]
                    [--logger csv|tensorboard|wandb|mlflow ...]
    soccerzoo evaluate CHECKPOINT [--track TRACK] [--episodes N] [--opponent LEVEL] [--seed N] [--json]
                       [--no-progress]
    soccerzoo evaluate --policy random|scripted (--env ENV | --track TRACK) [--env-arg KEY=VALUE ...] ...

``train`` reads the shipped config of (ENV, ALGO) unless ``--config`` names another, applies
the overrides (``--seed``, ``--steps`` and ``--device`` are shorthands for ``--set
train.seed=...`` and so on) and trains into ``--out`` (default ``runs/<env>_<algo>_seed<N>``).
``evaluate`` plays held-out episodes (seeds from 1,000,000 unless ``--seed``) and prints the
standard metrics, after a line on standard error naming the environment arguments it plays.
A checkpoint plays what its run evaluated on (training's arguments with the curriculum's
evaluation difficulty); ``--track`` plays the leaderboard track's evaluation arguments for
the checkpoint's algorithm (or the reference policy) instead, with the standard suite's
number of episodes unless ``--episodes``; ``--env-arg`` goes on top of either.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from soccerzoo.envs import catalog

from .registry import ALGORITHMS

# the choices of --logger (soccerzoo.baselines.common.run_log's; written out so that the parser needs no torch)
LOGGERS = ("csv", "tensorboard", "wandb", "mlflow")
DEFAULT_LOGGERS = ("csv", "tensorboard")

__all__ = ["add_parsers", "run"]

OPPONENT_ENVS = tuple(e.name for e in catalog.ENVIRONMENTS if e.opponent_levels)
OPPONENT_LEVELS = "; ".join(", ".join(e.opponent_levels) for e in catalog.ENVIRONMENTS if e.opponent_levels)


def add_parsers(commands: Any) -> None:
    """Add ``train`` and ``evaluate`` to the ``soccerzoo`` command's subparsers."""
    train = commands.add_parser("train", help="train a baseline (dqn, ddpg, td3, sac, ppo) on an environment")
    train.add_argument("--env", choices=catalog.NAMES, help="the environment")
    train.add_argument("--algo", choices=ALGORITHMS, help="the algorithm")
    train.add_argument("--config", help="a config file (default: the shipped one of --env and --algo)")
    train.add_argument("--env-arg", action="append", default=[], metavar="KEY=VALUE", help="an environment argument")
    train.add_argument(
        "--set", action="append", default=[], metavar="SECTION.KEY=VALUE", help="override a config value"
    )
    train.add_argument("--seed", type=int, help="shorthand for --set train.seed=N")
    train.add_argument("--steps", type=int, help="environment steps (shorthand for --set train.steps=N)")
    train.add_argument("--device", help="cpu or cuda (shorthand for --set train.device=...)")
    train.add_argument("--out", help="the run's folder (default runs/<env>_<algo>_seed<N>)")
    train.add_argument("--resume", action="store_true", help="carry on the run in --out from its last checkpoint")
    train.add_argument("--print-config", action="store_true", help="print the resolved config and exit")
    train.add_argument("--no-progress", action="store_true", help="no progress bar")
    train.add_argument("--logger", action="append", choices=LOGGERS, metavar="{" + ",".join(LOGGERS) + "}",
                       help="where the scalars go besides log.jsonl and scalars.csv, through TorchRL's loggers; "
                            f"repeat for several (default: {' and '.join(DEFAULT_LOGGERS)})")  # fmt: skip

    evaluate = commands.add_parser("evaluate", help="standard metrics of a checkpoint or a reference policy")
    evaluate.add_argument("checkpoint", nargs="?", help="a checkpoint written by soccerzoo train")
    evaluate.add_argument("--policy", choices=("random", "scripted"), help="a reference policy instead of a checkpoint")
    evaluate.add_argument("--env", choices=catalog.NAMES, help="with --policy: the environment")
    evaluate.add_argument("--env-arg", action="append", default=[], metavar="KEY=VALUE")
    evaluate.add_argument(
        "--track", help="play a leaderboard track's evaluation arguments (soccerzoo leaderboard tracks lists them)"
    )
    evaluate.add_argument(
        "--episodes", type=int, default=None, help="episodes (default 10; with --track the standard suite's)"
    )
    evaluate.add_argument("--opponent", help=f"{', '.join(OPPONENT_ENVS)}: the opponent's level ({OPPONENT_LEVELS})")
    evaluate.add_argument("--seed", type=int, default=1_000_000, help="seed of the first episode (held out)")
    evaluate.add_argument("--json", action="store_true", help="print the metrics as JSON")
    evaluate.add_argument("--no-progress", action="store_true", help="no progress bar")


def run(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    from .common.checkpoint import CheckpointError
    from .common.config import ConfigError

    try:
        if args.command == "train":
            return _train(args, parser)
        return _evaluate(args, parser)
    except (ConfigError, CheckpointError) as err:
        print(f"soccerzoo {args.command}: error: {err}", file=sys.stderr)
        return 2


def _train(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    from .common.config import ConfigError, load_config, parse_env_args, to_toml
    from .common.envs import check_applicable
    from .common.run import Interrupted
    from .train import train

    if args.config is None and (args.env is None or args.algo is None):
        parser.error("train needs --env and --algo (or --config FILE)")
    overrides = list(args.set)
    for name in ("seed", "steps", "device"):
        value = getattr(args, name)
        if value is not None:
            overrides.append(f"train.{name}={value!r}" if name != "device" else f'train.device="{value}"')
    try:
        config = load_config(args.config, env=args.env, algo=args.algo, overrides=overrides, env_args=args.env_arg)
    except ConfigError:
        if args.config is None:  # no shipped config: say which algorithms fit, if that is why
            check_applicable(args.env, args.algo, parse_env_args(args.env_arg))
        raise
    check_applicable(config.env, config.algo, config.env_args)
    if args.print_config:
        print(to_toml(config), end="")
        return 0
    out = args.out or f"runs/{config.env}_{config.algo}_seed{config.train.seed}"
    _quiet_torchrl()
    try:
        result = train(config, out, resume=args.resume, progress=not args.no_progress,
                       loggers=args.logger or DEFAULT_LOGGERS)  # fmt: skip
    except Interrupted as err:  # pragma: no cover - only with stop_after
        print(err, file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"\ninterrupted: carry on with soccerzoo train ... --out {out} --resume", file=sys.stderr)
        return 130
    print(_format(result["metrics"], f"{config.algo} on {config.env}, {result['steps']} steps, {out}"))
    return 0


def _quiet_torchrl() -> None:
    """TorchRL logs at INFO to stdout ("Initialized LazyTensorStorage with ..."), into the
    command's output; it keeps its warnings. ``RL_LOGGING_LEVEL`` (TorchRL's own variable) wins."""
    import logging
    import os

    if "RL_LOGGING_LEVEL" not in os.environ:
        logging.getLogger("torchrl").setLevel(logging.WARNING)


def _evaluate(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    from .common.config import parse_env_args
    from .common.envs import make_parallel_env
    from .common.evaluation import evaluate, resolve_policy

    if args.episodes is not None and args.episodes < 1:
        parser.error("--episodes must be at least 1")
    if (args.checkpoint is None) == (args.policy is None):
        parser.error("evaluate takes a CHECKPOINT or --policy random|scripted (one of them)")
    track = _track(args.track, parser) if args.track is not None else None
    env = args.env if track is None or args.env is not None else track.env
    if args.policy is not None and env is None:
        parser.error("--policy needs --env or --track")
    cli_args = parse_env_args(args.env_arg)
    source = resolve_policy(env, checkpoint=args.checkpoint, policy=args.policy, env_args=cli_args)
    env_args = dict(source.env_args)
    episodes = args.episodes or 10
    if track is not None:
        if track.env != source.env:
            parser.error(f"--track {track.name} is a {track.env} track; the policy plays {source.env}")
        method = source.method
        env_args = {**track.env_args_for(method, evaluation=True), **cli_args}
        episodes = args.episodes or _standard_episodes(track)
    if args.opponent is not None:
        if source.env not in OPPONENT_ENVS:
            parser.error(f"--opponent applies to {', '.join(OPPONENT_ENVS)} only")
        env_args["opponent"] = args.opponent
    make_parallel_env(source.env, env_args).close()  # arguments the environment refuses: their error, first
    print(f"soccerzoo evaluate: {source.label}: {episodes} episodes of {source.env} with env args "
          f"{json.dumps(env_args, sort_keys=True)}", file=sys.stderr)  # fmt: skip
    try:
        metrics = evaluate(source.env, env_args, source.make_policy, episodes=episodes, seed=args.seed,
                           progress=None if args.no_progress else f"evaluate {source.label}")  # fmt: skip
    except (TypeError, ValueError) as err:
        print(f"soccerzoo evaluate: error: {err}", file=sys.stderr)
        return 2
    print(json.dumps(metrics, indent=2) if args.json else _format(metrics, source.label))
    return 0


def _track(name: str, parser: argparse.ArgumentParser) -> Any:
    from soccerzoo.leaderboards.tracks import get_track

    try:
        return get_track(name)
    except ValueError as err:
        parser.error(str(err))


def _standard_episodes(track: Any) -> int:
    from soccerzoo.leaderboards.suites import get_suite

    return get_suite("standard").episodes(track)


def _format(metrics: dict[str, Any], title: str) -> str:
    lines = [title]
    for key, value in metrics.items():
        if key == "step":
            continue
        shown = f"{value:.4g}" if isinstance(value, float) else str(value)
        lines.append(f"  {key:<20} {shown}")
    return "\n".join(lines)
