"""``soccerzoo leaderboard``: run a suite into result files and tables.

    soccerzoo leaderboard [--suite smoke|standard|full] [--tracks T ...] [--algos A ...] [--seeds N]
                          [--backend local|ray] [--workers N] [--address ADDR] [--out DIR]
    soccerzoo leaderboard add FILE [--suite S] [--out DIR] [--force]
                                                             an external submission, validated first
    soccerzoo leaderboard validate FILE ...                  check result files against the schema
    soccerzoo leaderboard tables [--suite S] [--out DIR]     rewrite the tables from the result files
    soccerzoo leaderboard record TRACK METHOD [--seed N] [--episodes N] [--save FILE.rrd] [--suite S] [--out DIR]
                                                             record a run's evaluation episodes (rerun)

The first form plans every (track, method, seed) of the suite, skips the finished ones, runs
the rest with an overall progress bar and a status line per run, then writes the tables and
plots into ``--out`` (default ``runs/leaderboard/<suite>``): ``README.md``, one page per track,
``seeds.md`` and ``plots/``. ``leaderboards/`` in the repository holds the committed ones. While
it runs it holds the output folder: a second ``soccerzoo leaderboard`` on the same folder is
refused with a message naming the folder and the first one's pid.

``add`` accepts an external result only if its evaluation protocol (environment arguments,
evaluation episodes, held-out seeds) is the ``--suite``'s for its track, and says how it
differs otherwise; ``tables`` ranks only such results and lists any other apart.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
import time
from pathlib import Path
from typing import Any

from soccerzoo.baselines.common.text import plural

__all__ = ["add_parser", "run"]

MAX_RECORDED_EPISODES = 1000  # a protocol has 100 at most


def add_parser(commands: Any) -> None:
    """Add ``leaderboard`` to the ``soccerzoo`` command's subparsers."""
    p = commands.add_parser("leaderboard", help="run the baselines on the tracks of a suite and write leaderboards")
    p.add_argument("action", nargs="?", default="run", choices=("run", "add", "validate", "tables", "record"),
                   help="run (default), add an external result, validate files, rewrite the tables")  # fmt: skip
    p.add_argument("files", nargs="*", help="result files (add, validate); TRACK METHOD (record)")
    p.add_argument("--suite", default="smoke", help="smoke (default), standard or full")
    p.add_argument("--tracks", nargs="+", metavar="TRACK", help="only these tracks (default all)")
    p.add_argument("--algos", nargs="+", metavar="ALGO", help="only these baselines (references always run)")
    p.add_argument("--seeds", type=int, help="seeds per baseline (default: the suite's)")
    p.add_argument("--backend", default="local", choices=("local", "ray"), help="local processes or Ray tasks")
    p.add_argument("--workers", type=int, default=1, help="runs at once (local processes or Ray CPUs)")
    p.add_argument("--address", help="with --backend ray: the address of an existing Ray cluster")
    p.add_argument("--out", help="output folder (default runs/leaderboard/<suite>)")
    p.add_argument("--force", action="store_true", help="add: replace an existing result of the same method and seed")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--seed", type=int, default=0, help="record: the run's training seed")
    p.add_argument("--episodes", type=int, help="record: episodes (default: the protocol's)")
    p.add_argument("--save", help="record: the .rrd file (default OUT/recordings/<track>-<method>-seed<N>.rrd)")


def run(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    from .locks import FolderLockedError
    from .results import ResultError
    from .suites import get_suite

    try:
        suite = get_suite(args.suite)
    except ValueError as err:
        parser.error(str(err))
    out = Path(args.out or f"runs/leaderboard/{suite.name}")
    try:
        if args.action == "validate":
            return _validate(args.files, parser)
        if args.action == "add":
            return _add(args.files, out, args.force, suite, parser)
        if args.action == "record":
            return _record(args, suite, out, parser)
        if args.files:
            parser.error(f"leaderboard {args.action} takes no files")
        if args.action == "tables":
            return 0 if _tables(out, suite.name) else 1
        return _run(args, suite, out, parser)
    except (ResultError, FolderLockedError) as err:
        print(f"soccerzoo leaderboard: error: {err}", file=sys.stderr)
        return 2


# What every run of a suite imports (the baselines' stack): checked before any run starts, so a
# core install hears which extra to install once (soccerzoo.cli reports the ImportError) instead
# of every run failing on it.
RUN_MODULES = ("torch", "torchrl", "tensordict", "rsl_rl", "scipy", "tqdm")


def _run(args: argparse.Namespace, suite: Any, out: Path, parser: argparse.ArgumentParser) -> int:
    import importlib

    from .runner import MAX_WORKERS, output_lock, plan

    for module in RUN_MODULES:
        importlib.import_module(module)

    if args.address and args.backend != "ray":
        parser.error("--address needs --backend ray")
    try:
        specs = plan(suite, out, tracks=args.tracks, algos=args.algos, seeds=args.seeds)
    except ValueError as err:
        parser.error(str(err))
    if not 1 <= args.workers <= MAX_WORKERS:
        parser.error(f"--workers must be within 1..{MAX_WORKERS}, got {args.workers}")
    with output_lock(out):  # FolderLockedError (another leaderboard works here) is reported by run()
        return _run_locked(args, suite, out, specs)


def _run_locked(args: argparse.Namespace, suite: Any, out: Path, specs: list[Any]) -> int:
    from .runner import hardware, run_suite

    print(f"suite {suite.name}: {plural(len(specs), 'run')} on {plural(len({s.track for s in specs}), 'track')} "
          f"into {out} ({args.backend}, {plural(args.workers, 'worker')}); expected: {suite.expected_wall_time}",
          flush=True)  # fmt: skip
    bar = _progress(len(specs), disabled=args.no_progress)
    counts = {"done": 0, "skipped": 0, "failed": 0}

    def on_status(status: dict[str, Any]) -> None:
        counts[status["status"]] += 1
        spec = status["spec"]
        score = "" if status["score"] is None else f"  score {status['score']:.4g}"
        error = f"  {status['error']}" if status["status"] == "failed" else ""
        line = f"{status['status']:<7} {spec['track']} {spec['method']} seed{spec['seed']}  " \
               f"{status['wall_time_s']:.1f} s{score}{error}"  # fmt: skip
        bar.write(line)
        sys.stdout.flush()  # status lines as they happen, also into a file
        bar.update(1)
        bar.set_postfix(counts)

    started = time.perf_counter()
    try:
        run_suite(specs, backend=args.backend, workers=args.workers, address=args.address, on_status=on_status)
    except KeyboardInterrupt:
        bar.close()
        print("\ninterrupted: rerun the same command to carry on (finished runs are kept)", file=sys.stderr)
        return 130
    bar.close()
    wall = time.perf_counter() - started
    machine = hardware()
    summary = {"suite": suite.name, "runs": len(specs), **counts, "wall_time_s": round(wall, 1),
               "backend": args.backend, "workers": args.workers, "hardware": machine}  # fmt: skip
    if counts["done"]:
        from soccerzoo.envs.engine.atomic import atomic_write_text

        atomic_write_text(out / "leaderboard.json", json.dumps(summary, indent=1) + "\n")
    # "5 run" as in "were run" (tests/test_leaderboard.py reads this line)
    print(f"{plural(counts['done'], 'run')} done, {counts['skipped']} already finished, {counts['failed']} failed "
          f"in {wall:.1f} s")  # fmt: skip
    if not _tables(out, suite.name):
        return 1
    return 1 if counts["failed"] else 0


def _progress(total: int, disabled: bool) -> Any:
    """The overall progress bar (tqdm; to stderr, so that status lines and results stay readable)."""
    from tqdm import tqdm

    return tqdm(total=total, desc="runs", unit="run", disable=disabled, dynamic_ncols=True)


def _tables(out: Path, suite_name: str) -> bool:
    """Write the tables and plots of ``suite_name``'s results (and external ones) under ``out``.

    Every result file goes through the validator, and only those that follow the suite's
    protocol are ranked and plotted; the others are listed apart in the tables.
    """
    from .plots import write_plots
    from .results import load_results, split_by_protocol
    from .suites import get_suite
    from .tables import write_tables

    results = [r for r in load_results(out) if r["suite"] in (suite_name, "external")]
    if not any(r["suite"] == suite_name for r in results):
        print(f"no results of suite {suite_name!r} in {out}/results: nothing to tabulate", file=sys.stderr)
        return False
    ranked, apart = split_by_protocol(results, get_suite(suite_name))
    wall, machine = _suite_record(out / "leaderboard.json", suite_name)
    written = write_tables(results, out, suite_name=suite_name, wall_time_s=wall, hardware=machine)
    written += write_plots(ranked, out)
    print(f"tables: {out / 'README.md'} and {len(written) - 1} more files")
    for data, problems in apart:
        print(f"not ranked: {data['track']} {data['method']} seed {data['seed']}: {'; '.join(problems)}",
              file=sys.stderr)  # fmt: skip
    return True


def _suite_record(path: Path, suite_name: str) -> tuple[float | None, str | None]:
    """The wall time and machine of the last invocation that ran the whole suite (``leaderboard.json``),
    or ``(None, None)`` if there is none, it is another suite's or it is malformed (said on stderr)."""
    from soccerzoo.envs.engine.validation import excerpt

    from .results import ResultError, read_json_file

    if not path.exists():
        return None, None
    try:
        summary = read_json_file(path, "leaderboard summary")
        if summary.get("suite") != suite_name or summary.get("done") != summary.get("runs"):
            return None, None  # only an invocation that ran the whole suite says how long it takes
        wall, hw = summary["wall_time_s"], summary["hardware"]
        if isinstance(wall, bool) or not isinstance(wall, (int, float)) or not math.isfinite(wall) or wall < 0:
            raise TypeError(f"wall_time_s is {excerpt(wall)}")
        machine = f"{hw['cpu']}, {hw['cpus']} cores; {summary['backend']} backend, {summary['workers']} workers"
    except ResultError as err:
        print(f"ignored: {err}", file=sys.stderr)
        return None, None
    except (AttributeError, KeyError, TypeError) as err:
        print(f"ignored: {path}: not a leaderboard summary ({type(err).__name__}: {excerpt(str(err))})",
              file=sys.stderr)  # fmt: skip
        return None, None
    return float(wall), machine  # the tables escape the machine's text


def _validate(files: list[str], parser: argparse.ArgumentParser) -> int:
    from .results import ResultError, load_result, matching_suites

    if not files:
        parser.error("leaderboard validate takes one or more result files")
    bad = 0
    for name in files:
        try:
            data = load_result(name)
        except ResultError as err:
            print(f"invalid: {err}")
            bad += 1
            continue
        suites = matching_suites(data)
        boards = f"{' and '.join(suites)} suite{'s' if len(suites) > 1 else ''}"
        print(f"valid:   {name} ({data['track']}, {data['method']}, seed {data['seed']}; ranked on the tables "
              f"of the {boards})")  # fmt: skip
    return 1 if bad else 0


def _add(files: list[str], out: Path, force: bool, suite: Any, parser: argparse.ArgumentParser) -> int:
    """Add one external result to the board of ``suite`` in ``out``: only if it follows that suite's protocol."""
    from .results import ResultError, load_result, matching_suites, protocol_problems, result_path, write_result

    if len(files) != 1:
        parser.error("leaderboard add takes one result file")
    data = load_result(files[0])
    if data["kind"] != "external":
        raise ResultError(f"{files[0]}: kind: an added result must be 'external' (built-in methods are run, not added)")
    problems = protocol_problems(data, suite)
    if problems:
        others = matching_suites(data)
        hint = ""
        if others:
            suites = f"{' and '.join(others)} suite{'s' if len(others) > 1 else ''}"
            hint = f" (it follows that of the {suites}: add it with --suite {others[0]})"
        raise ResultError(f"{files[0]}: protocol: not the {suite.name} suite's protocol for {data['track']}, so it "
                          f"would not compare with the board's results: {'; '.join(problems)}{hint}")  # fmt: skip
    target = result_path(out, data["track"], data["method"], data["seed"])
    if target.exists() and not force:
        raise ResultError(f"{target} exists: {data['method']} seed {data['seed']} is on the board (--force replaces)")
    write_result(target, data)  # what was validated, not the file again (it may have changed since)
    print(f"added {data['method']} (seed {data['seed']}) on {data['track']}: {target}")
    print(f"rewrite the tables with: soccerzoo leaderboard tables --suite {suite.name} --out {out}")
    return 0


def _record(args: argparse.Namespace, suite: Any, out: Path, parser: argparse.ArgumentParser) -> int:
    """Record the evaluation episodes of one run (its final policy, or a reference policy) with rerun."""
    from soccerzoo.envs.engine.validation import excerpt

    from .results import SEED_MAX
    from .runner import RunSpec, protocol_of
    from .tracks import get_track

    if len(args.files) != 2:
        parser.error("leaderboard record takes TRACK METHOD")
    name, method = args.files
    try:
        track = get_track(name)
    except ValueError as err:
        parser.error(str(err))
    if method not in track.methods:
        parser.error(f"{method!r} does not run on {name}; its methods are {list(track.methods)}")
    if not 0 <= args.seed <= SEED_MAX:
        parser.error(f"--seed must be within 0..{SEED_MAX}, got {excerpt(args.seed)}")
    spec = RunSpec(suite.name, name, method, args.seed, str(out.resolve()))
    protocol = protocol_of(suite, track, method)
    episodes = protocol["episodes"] if args.episodes is None else args.episodes
    if not 1 <= episodes <= MAX_RECORDED_EPISODES:
        parser.error(f"--episodes must be within 1..{MAX_RECORDED_EPISODES}, got {excerpt(episodes)}")
    from soccerzoo.baselines.common.evaluation import resolve_policy

    if spec.kind == "reference":
        source = resolve_policy(track.env, policy=method, env_args=protocol["env_args"])
    else:
        checkpoint = spec.run_dir / "checkpoints" / "final.pt"
        if not checkpoint.exists():
            print(f"soccerzoo leaderboard: error: {checkpoint} does not exist: run the suite first", file=sys.stderr)
            return 2
        source = resolve_policy(track.env, checkpoint=str(checkpoint))
        source = dataclasses.replace(source, env_args=protocol["env_args"])  # played on the protocol's env
    from soccerzoo.benchmark.watch import record_episodes

    save = Path(args.save) if args.save else out / "recordings" / f"{track.slug}-{method}-seed{args.seed}.rrd"
    path = record_episodes(source.env, source.env_args, source.make_policy, episodes=episodes,
                           seed=protocol["eval_seed"], path=save)  # fmt: skip
    print(f"recorded {plural(episodes, 'evaluation episode')} of {method} on {name}: {path} (soccerzoo replay {path})")
    return 0
