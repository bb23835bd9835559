"""``soccerzoo watch``, ``soccerzoo replay`` and ``soccerzoo heatmap``: watching policies play.

    soccerzoo watch --env ENV [--checkpoint FILE | --policy random|scripted] [--env-arg KEY=VALUE ...]
                    [--episodes N] [--seed S] [--save FILE.rrd] [--connect URL] [--spawn] [--row-logging]
                    [--video FILE.mp4] [--no-progress]
    soccerzoo replay FILE.rrd [--summary]
    soccerzoo heatmap SOURCE [SOURCE] [--env ENV] [--env-arg KEY=VALUE ...] [--episodes N] [--seed S]
                      [--bins NX NY] [--labels A [B]] [--out FILE.png] [--save FILE.rrd] [--no-progress]

``watch`` records episodes of a trained policy (``--checkpoint``, its environment and
arguments come with it) or a reference policy (``--policy``, default ``scripted``, with
``--env``) with :mod:`soccerzoo.envs.recording`: to ``--save FILE.rrd`` (headless), to a
viewer at ``--connect URL``, or to a viewer it spawns (``--spawn``, the default when neither
is given; it needs a display), and with ``--video FILE.mp4`` to an MP4 video of the
environment's ``rgb_array`` frames (then no viewer unless ``--spawn``). Episode ``i`` has
seed ``--seed + i`` (default 1,000,000, the held-out seeds of ``soccerzoo evaluate``):
``watch`` shows the episodes ``evaluate`` scores. ``--row-logging`` logs every frame with ``rr.log`` instead of columns.

``replay`` opens a recording in the rerun viewer; ``--summary`` prints its episodes, entities
and frames instead (no display needed). A recording that is not a regular file (a FIFO, a
device, a folder), that rerun cannot read, that was cut short or that holds no recording is
refused with exit code 2 and a message naming the file, before any viewer starts.

``heatmap`` draws where the ball was (the seed's Figure 6, attack to the right) as a PNG,
side by side for two sources (before and after): each SOURCE is a checkpoint, ``random`` or
``scripted`` (evaluation episodes, ``--episodes`` of them from ``--seed``) or an ``.rrd``
recording. ``--save FILE.rrd`` also logs the picture and the maps to rerun.

:func:`record_episodes` is the recording the leaderboard saves of a run's evaluation episodes.

``python -m soccerzoo.benchmark.watch --measure`` times a 10-minute full match with and
without recording (the figures in :mod:`soccerzoo.envs.recording`).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from soccerzoo.baselines.common.text import plural
from soccerzoo.envs import catalog  # the registries and the list: no environment imported at start-up

__all__ = ["add_parsers", "run", "record_episodes", "heatmap_positions"]

EVAL_SEED = 1_000_000  # soccerzoo evaluate's first held-out seed


def record_episodes(
    env_name: str,
    env_args: dict[str, Any],
    make_policy: Callable[[Any], Any],
    *,
    episodes: int,
    seed: int,
    path: str | os.PathLike[str] | None,
    config: Any = None,
    progress: str | None = None,
    video: str | os.PathLike[str] | None = None,
) -> Path | None:
    """Record ``episodes`` episodes (seeds ``seed, seed + 1, ...``, as the evaluation plays them)
    of ``make_policy(env)`` on the ParallelEnv of ``env_name`` (``vsss``, ``corner_kick``,
    ``full_match``) with ``env_args``; one rerun recording per episode, all in the ``.rrd`` file
    ``path``. Returns the file's path (``None`` without one).

    ``config`` (a :class:`~soccerzoo.envs.recording.RecordingConfig`) replaces ``path`` to
    stream to a viewer or record differently (``columnar=False``, ...); its ``path`` is used.
    ``video``: also (or, with neither ``path`` nor ``config``, only) an MP4 video of the
    environment's ``rgb_array`` frames, one per step, every episode one after the other
    (:class:`~soccerzoo.envs.recording.video.VideoWriter`; no rerun needed for it alone).
    The outputs are checked before anything runs (bad paths and unwritable folders raise).
    ``progress``: a progress bar over the episodes with this label (and each one's steps).
    """
    from soccerzoo.baselines.common.envs import make_parallel_env
    from soccerzoo.progress import progress_bar, tick

    if isinstance(episodes, bool) or not isinstance(episodes, int) or episodes < 1:
        raise ValueError(f"episodes must be a positive integer, got {episodes!r}")
    if config is not None and path is not None:
        raise ValueError("give path or config, not both")
    rerun = config is not None or path is not None or video is None
    if rerun:
        from soccerzoo.envs.recording import RecordingConfig

        config = config if config is not None else RecordingConfig(path=path)
    writer = None
    if video is not None:
        from soccerzoo.envs.recording.video import check_video_path

        check_video_path(video)
    base = make_parallel_env(env_name, env_args, **({"render_mode": "rgb_array"} if video is not None else {}))
    if video is not None:
        from soccerzoo.envs.recording.video import VideoWriter

        writer = VideoWriter(video, fps=base.metadata.get("render_fps", 30))
    if rerun:
        from soccerzoo.envs.recording import RecordingWrapper

        try:
            env = RecordingWrapper(base, config, name=f"{env_name}")
        except BaseException:
            base.close()
            raise
    else:
        env = base
    bar = progress_bar(episodes, progress, unit="episode", enabled=progress is not None)
    try:
        policy = make_policy(env)
        for i in range(episodes):
            obs, infos = env.reset(seed=seed + i)
            if writer is not None:
                writer.append(base.render())
            steps = 0
            while env.agents:
                obs, _rewards, _terminations, _truncations, infos = env.step(policy(obs, infos))
                if writer is not None:
                    writer.append(base.render())
                steps += 1
                tick(bar, steps, i, episodes)
            bar.update(1)
        if writer is not None:
            writer.close()
    except BaseException:
        bar.close()
        if writer is not None:
            writer.abort()  # an old video at the path keeps its contents
        if rerun:
            env.abort()  # an old file at path keeps its contents
        else:
            env.close()
        raise
    bar.close()
    env.close()
    return env.path if rerun else None


# -- heat maps --------------------------------------------------------------------------------
def heatmap_positions(source: str, *, env: str | None, env_args: dict, episodes: int, seed: int,
                      progress: str | None = None) -> tuple:  # fmt: skip
    """``(ball positions (n, 2), pitch)`` of a heat-map SOURCE: an ``.rrd`` recording, a
    checkpoint, or ``random`` / ``scripted`` on ``env`` (evaluation episodes), home team
    attacking +x. ``progress``: a labelled progress bar over the episodes played."""
    from soccerzoo.envs.recording.reading import ball_positions, refuse_special_file

    if source.endswith(".rrd"):
        positions, pitch = ball_positions(source)
        if pitch is None:
            raise ValueError(f"{source!r} is not a SoccerZoo recording (it has no match/info)")
        return positions, pitch
    from soccerzoo.baselines.common.evaluation import resolve_policy

    if source in ("random", "scripted"):
        spec = resolve_policy(env, policy=source, env_args=env_args)
    else:
        refuse_special_file(source, "heat-map source")  # a FIFO: say so, not "does not exist"
        if not Path(source).exists():
            raise FileNotFoundError(f"heat-map source {source!r} is neither a checkpoint that exists, "
                                    "'random', 'scripted' nor an .rrd recording")  # fmt: skip
        spec = resolve_policy(env, checkpoint=source, env_args=env_args)
    if spec.env == "full_match":  # the match keeps its ball positions (every 0.1 s): no recording needed
        from soccerzoo.baselines.common.evaluation import run_episodes
        from soccerzoo.envs.engine.geometry import ROBOCUP_3D

        records = run_episodes(spec.env, spec.env_args, spec.make_policy, episodes=episodes, seed=seed,
                               keep_ball_positions=True, progress=progress)  # fmt: skip
        parts = [np.asarray(r.extra["ball_positions"], dtype=np.float64).reshape(-1, 2) for r in records]
        return np.concatenate(parts), ROBOCUP_3D
    with tempfile.TemporaryDirectory(prefix="soccerzoo-heatmap-") as tmp:
        path = record_episodes(spec.env, spec.env_args, spec.make_policy, episodes=episodes, seed=seed,
                               path=Path(tmp) / "episodes.rrd", progress=progress)  # fmt: skip
        return ball_positions(path)


# -- the commands -----------------------------------------------------------------------------
def add_parsers(commands: Any) -> None:
    """Add ``watch``, ``replay`` and ``heatmap`` to the ``soccerzoo`` command's subparsers."""
    watch = commands.add_parser("watch", help="record episodes of a policy to rerun (a file or a viewer)")
    watch.add_argument("--env", choices=catalog.NAMES, help="the environment (a checkpoint brings its own)")
    watch.add_argument("--checkpoint", help="a checkpoint written by soccerzoo train")
    watch.add_argument("--policy", choices=("random", "scripted"), help="a reference policy (default: scripted)")
    watch.add_argument("--env-arg", action="append", default=[], metavar="KEY=VALUE", help="an environment argument")
    watch.add_argument("--episodes", type=int, default=1)
    watch.add_argument("--seed", type=int, default=EVAL_SEED, help="seed of the first episode")
    watch.add_argument("--save", metavar="FILE.rrd", help="write the recording to this file")
    watch.add_argument("--connect", metavar="URL", help="stream to a viewer at rerun+http://HOST:PORT/proxy")
    watch.add_argument("--spawn", action="store_true", help="spawn a viewer (the default without --save/--connect)")
    watch.add_argument("--row-logging", action="store_true", help="log frame by frame instead of in columns")
    watch.add_argument("--video", metavar="FILE.mp4", help="write an MP4 video of the episodes (rgb_array frames)")
    watch.add_argument("--no-progress", action="store_true", help="no progress bar")

    replay = commands.add_parser("replay", help="open a recording (.rrd) in the rerun viewer")
    replay.add_argument("file", help="an .rrd file written by soccerzoo watch")
    replay.add_argument("--summary", action="store_true", help="print its episodes and entities instead")

    heat = commands.add_parser("heatmap", help="ball-position heat maps of policies or recordings (PNG)")
    heat.add_argument("sources", nargs="+", metavar="SOURCE",
                      help="a checkpoint, random, scripted or an .rrd recording; two: side by side")  # fmt: skip
    heat.add_argument("--env", choices=catalog.NAMES, help="the environment of random / scripted")
    heat.add_argument("--env-arg", action="append", default=[], metavar="KEY=VALUE")
    heat.add_argument("--episodes", type=int, default=5, help="evaluation episodes per policy")
    heat.add_argument("--seed", type=int, default=EVAL_SEED, help="seed of the first episode")
    heat.add_argument("--bins", type=int, nargs=2, metavar=("NX", "NY"), help="cells along and across the pitch")
    heat.add_argument("--labels", nargs="+", help="panel titles (default: the sources)")
    heat.add_argument("--out", default="heatmap.png", help="the PNG to write (default heatmap.png)")
    heat.add_argument("--save", metavar="FILE.rrd", help="also log the heat maps to this rerun recording")
    heat.add_argument("--no-progress", action="store_true", help="no progress bar")


def run(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    """Run ``watch``, ``replay`` or ``heatmap``; errors in the input are reported with exit code 2."""
    from soccerzoo.baselines.common.checkpoint import CheckpointError
    from soccerzoo.baselines.common.config import ConfigError

    try:
        if args.command == "watch":
            return _watch(args, parser)
        if args.command == "replay":
            return _replay(args)
        return _heatmap(args, parser)
    except (ConfigError, CheckpointError, ValueError, TypeError, OSError, RuntimeError) as err:
        print(f"soccerzoo {args.command}: error: {err}", file=sys.stderr)
        return 2


def _env_args(items: list[str]) -> dict[str, Any]:
    from soccerzoo.baselines.common.config import parse_env_args  # the --env-arg parsing of train and evaluate

    return parse_env_args(items)


def _watch(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    from soccerzoo.envs.recording import RecordingConfig, read_recording

    if args.episodes < 1:
        parser.error("--episodes must be at least 1")
    if args.checkpoint is None and args.env is None:
        parser.error("watch needs --env (or --checkpoint FILE, which brings its environment)")
    spawn = args.spawn or (args.save is None and args.connect is None and args.video is None)
    config = None
    if args.save is not None or args.connect is not None or spawn:  # a rerun recording (--video alone: none)
        config = RecordingConfig(path=args.save, spawn=spawn, connect=args.connect, columnar=not args.row_logging)
    from soccerzoo.baselines.common.evaluation import resolve_policy
    from soccerzoo.envs.recording.reading import refuse_special_file

    if args.checkpoint is not None:
        refuse_special_file(args.checkpoint, "checkpoint")
    spec = resolve_policy(args.env, checkpoint=args.checkpoint, policy=args.policy, env_args=_env_args(args.env_arg))
    start = time.perf_counter()
    label = None if args.no_progress else f"watch {spec.label}"
    path = record_episodes(spec.env, spec.env_args, spec.make_policy, episodes=args.episodes, seed=args.seed,
                           path=None, config=config, progress=label, video=args.video)  # fmt: skip
    seconds = time.perf_counter() - start
    where = []
    if args.video is not None:
        where.append(f"{args.video} ({os.path.getsize(args.video) / 1e6:.2f} MB video)")
    if path is not None:
        frames = sum(e.frames for e in read_recording(path))
        where.append(f"{path} ({os.path.getsize(path) / 1e6:.2f} MB, {frames} frames)")
    if config is not None and (config.connect or spawn):
        where.append(f"the viewer at {config.connect or f'port {config.port}'}")
    recorded = plural(args.episodes, "episode")
    print(f"recorded {recorded} of the {spec.label} in {seconds:.1f} s to {' and '.join(where)}")
    if path is not None:
        print(f"open it with: soccerzoo replay {path}")
    return 0


def _replay(args: argparse.Namespace) -> int:
    from soccerzoo.envs.recording import read_recording

    episodes = read_recording(args.file)  # FileNotFoundError / ValueError name the file
    if args.summary:
        print(f"{args.file}: {plural(len(episodes), 'episode')}")
        for e in episodes:
            print(f"  {e.name} [{e.env}]: {e.frames} frames, {e.duration:.2f} s")
            for entity in sorted(e.rows):
                print(f"    {entity:<44} {e.rows[entity]:>7} rows")
            print(f"    static: {', '.join(sorted(s for s in e.static if not s.startswith('__')))}")
        return 0
    return _launch_viewer(Path(args.file))


def _launch_viewer(path: Path) -> int:
    """The rerun viewer (shipped with rerun-sdk) on ``path``; its exit code."""
    from soccerzoo.envs.recording.recorder import _check_display

    _check_display(f"open {str(path)!r} in the rerun viewer",
                   "copy the file to a machine with a display and run `rerun FILE.rrd` there, "
                   "or look inside it here with soccerzoo replay FILE.rrd --summary")  # fmt: skip
    return subprocess.call([sys.executable, "-m", "rerun_cli", str(path)])


def _heatmap(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    from soccerzoo.envs.engine.heatmap import DEFAULT_BINS, ball_heatmap, save_heatmaps

    if len(args.sources) > 2:
        parser.error("heatmap takes one SOURCE, or two to compare side by side (before and after)")
    if args.episodes < 1:
        parser.error("--episodes must be at least 1")
    labels = args.labels or [Path(s).name if s.endswith(".rrd") or Path(s).exists() else s for s in args.sources]
    if len(labels) != len(args.sources):
        parser.error(f"--labels needs one title per SOURCE ({len(args.sources)})")
    if len(set(labels)) != len(labels):
        parser.error("the panels need different titles: give --labels")
    if Path(args.out).suffix.lower() != ".png":
        raise ValueError(f"--out must be a .png file, got {args.out!r}")
    env_args = _env_args(args.env_arg)
    bins = tuple(args.bins) if args.bins else DEFAULT_BINS
    maps, pitch = {}, None
    for source, label in zip(args.sources, labels):
        bar = None if args.no_progress or source.endswith(".rrd") else f"heatmap {label}"
        positions, p = heatmap_positions(source, env=args.env, env_args=env_args, episodes=args.episodes,
                                         seed=args.seed, progress=bar)  # fmt: skip
        if pitch is not None and p != pitch:
            raise ValueError("the two sources are on different pitches: their heat maps do not compare")
        pitch = p
        maps[f"{label} ({len(positions)} samples)"] = ball_heatmap(positions, pitch, bins)
    out = save_heatmaps(maps, pitch, args.out)
    print(f"wrote {out}")
    if args.save:
        from soccerzoo.envs.recording.heatmaps import log_heatmaps

        print(f"logged the heat maps to {log_heatmaps(out, maps, args.save)}")
    return 0


# -- the documented cost of recording a full match ----------------------------------------------
def measure(half_time_s: float = 300.0, seed: int = 1, out_dir: str | None = None) -> dict[str, Any]:
    """Time one full match (scripted left team against the medium built-in team) not recorded,
    recorded in columns and recorded row by row; sizes of the two files."""
    from soccerzoo.baselines.common.evaluation import scripted_policy
    from soccerzoo.envs import full_match_v0
    from soccerzoo.envs.recording import RecordingConfig, RecordingWrapper

    results: dict[str, Any] = {}
    folder = Path(out_dir or tempfile.mkdtemp(prefix="soccerzoo-measure-"))
    for mode in ("none", "columnar", "rows"):
        env = full_match_v0.parallel_env(half_time_s=half_time_s)
        path = folder / f"match_{mode}.rrd"
        if mode != "none":
            env = RecordingWrapper(env, RecordingConfig(path=path, columnar=mode == "columnar"))
        policy = scripted_policy(env)
        start = time.perf_counter()
        obs, infos = env.reset(seed=seed)
        steps = 0
        while env.agents:
            obs, _r, _te, _tr, infos = env.step(policy(obs, infos))
            steps += 1
        env.close()
        results[mode] = {"seconds": round(time.perf_counter() - start, 2), "steps": steps}
        if mode != "none":
            results[mode]["bytes"] = os.path.getsize(path)
        print(mode, results[mode], flush=True)
    return results


if __name__ == "__main__":
    cli = argparse.ArgumentParser(description="the cost of recording a full match")
    cli.add_argument("--measure", action="store_true", help="time a full match with and without recording")
    cli.add_argument("--half-time", type=float, default=300.0)
    cli.add_argument("--out-dir")
    a = cli.parse_args()
    if a.measure:
        measure(a.half_time, out_dir=a.out_dir)
