"""``soccerzoo setplays``: generate, organise and check set-play files.

    soccerzoo setplays generate [--n 382] [--seed 0] --out DIR [--force]
    soccerzoo setplays cluster DIR --out FILE [--figures DIR] [--seed 0] [--restarts 10] [--m 2] [--alpha 1]
                               [--no-mirror]
    soccerzoo setplays check FILE_OR_DIR ...

``generate`` writes the synthetic demonstrations (:mod:`.generator`) as one JSON file per set
play (:mod:`.files`); ``cluster`` runs the seed's two-level fuzzy clustering (:mod:`.organise`)
on a folder (or library file) of set plays, prints C* and the silhouette and agreement figures,
writes the clustering artefact the environment loads
(``full_match_v0.parallel_env(control="setplay", setplays=FILE)``) and the data (and, with
matplotlib, the PNG plots) of the seed's Figures 4 and 5; ``check`` validates files and says
what is wrong and where.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from .language import SetplayError

__all__ = ["add_parser", "run"]


def add_parser(commands: argparse._SubParsersAction) -> None:
    """Add ``setplays`` and its subcommands to the ``soccerzoo`` command."""
    sp = commands.add_parser("setplays", help="generate, organise (two-level fuzzy clustering) and check set plays")
    sub = sp.add_subparsers(dest="setplays_command", required=True)
    gen = sub.add_parser("generate", help="write the synthetic demonstration dataset as set-play files")
    gen.add_argument("--n", type=int, default=382, help="number of demonstrations (the thesis had 382)")
    gen.add_argument("--seed", type=int, default=0)
    gen.add_argument("--out", type=Path, required=True, help="folder for the files (one per set play)")
    gen.add_argument("--force", action="store_true", help="write into a folder that already holds set-play files")
    cl = sub.add_parser("cluster", help="organise a folder of set plays: two-level fuzzy C-means, C* and silhouettes")
    cl.add_argument("path", type=Path, help="a folder of *.json / *.sexp set plays, or a library file")
    cl.add_argument("--out", type=Path, required=True, help="the clustering artefact to write (JSON)")
    cl.add_argument("--figures", type=Path, default=None,
                    help="folder for the Figures 4 and 5 data and plots (default: next to --out)")  # fmt: skip
    cl.add_argument("--seed", type=int, default=0)
    cl.add_argument("--restarts", type=int, default=10, help="random starts per number of clusters (seed: 10)")
    cl.add_argument("--no-progress", action="store_true", help="no progress bars (they show only on a terminal)")
    cl.add_argument("--m", type=float, default=2.0, help="fuzzifier")
    cl.add_argument("--alpha", type=float, default=1.0, help="Fuzzy Silhouette exponent")
    cl.add_argument("--no-mirror", action="store_true", help="compare plays as drawn, not up to their mirror image")
    ck = sub.add_parser("check", help="validate set-play files (or folders of them)")
    ck.add_argument("paths", type=Path, nargs="+")


def run(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    """Run the ``setplays`` subcommand in ``args``; returns the exit status."""
    try:
        if args.setplays_command == "generate":
            return _generate(args, parser)
        if args.setplays_command == "cluster":
            return _cluster(args, parser)
        return _check(args)
    except SetplayError as err:
        print(f"error: {err}")
        return 1


def _generate(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    from .files import write_setplay
    from .generator import generate_demonstrations

    try:
        setplays = generate_demonstrations(args.n, args.seed)
    except ValueError as err:
        parser.error(str(err))
    out: Path = args.out
    if out.exists() and not out.is_dir():
        parser.error(f"--out {out} exists and is not a folder")
    if out.is_dir() and (any(out.glob("*.json")) or any(out.glob("*.sexp"))) and not args.force:
        parser.error(f"--out {out} already holds set-play files; pass --force to write into it")
    for sp in setplays:
        write_setplay(sp, out / f"{sp.name}.json")
    print(f"wrote {len(setplays)} synthetic demonstrations (seed {args.seed}) to {out}")
    return 0


def _cluster(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    from .artefact import save_clustering
    from .distances import DistanceParams
    from .files import read_setplays
    from .organise import OrganiseConfig, organise, summary, write_figures

    try:
        config = OrganiseConfig(m=args.m, restarts=args.restarts, seed=args.seed, alpha=args.alpha,
                                distances=DistanceParams(mirror=not args.no_mirror))  # fmt: skip
    except ValueError as err:
        parser.error(str(err))
    setplays = read_setplays(args.path, max_bytes=64 * 1024 * 1024)
    if len(setplays) < 3:
        parser.error(f"{args.path} holds {len(setplays)} set plays; organising needs at least 3")
    bars = _SearchBars(enabled=not args.no_progress)
    try:
        clustering = organise(setplays, config, progress=bars.write, searches=bars.start)
    except ValueError as err:  # e.g. too few distinct plays
        print(f"error: {err}")
        return 1
    finally:
        bars.close()
    save_clustering(clustering, args.out)
    figures = args.figures or args.out.with_name(args.out.stem + "_figures")
    written = write_figures(clustering, figures)
    print(summary(clustering))
    print(f"wrote {args.out} and {len(written)} figure files to {figures}")
    return 0


class _SearchBars:
    """A labelled progress bar per search over C (``organise``'s ``searches``), one at a time."""

    def __init__(self, enabled: bool):
        self.enabled, self.bar = enabled, None

    def start(self, label: str, runs: int):
        from ....progress import progress_bar

        self.close()
        self.bar = progress_bar(runs, label, unit="run", enabled=self.enabled)
        return self.bar.update

    def write(self, line: str) -> None:
        """A line of the clustering's report, printed above any bar."""
        self.close()
        print(line)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None


def _check(args: argparse.Namespace) -> int:
    from .files import _is_folder, read_setplays

    bad = 0
    files: list[Path] = []
    for path in args.paths:  # a folder's files one by one, so that every bad file is named
        try:
            inside = sorted(p for p in path.iterdir() if p.suffix in (".json", ".sexp")) if _is_folder(path) else []
        except OSError as err:
            raise SetplayError("", f"cannot list the folder: {err.strerror or err}", str(path)) from None
        files.extend(inside or [path])
    for path in files:
        try:
            setplays = read_setplays(path)
        except SetplayError as err:
            print(f"invalid: {err}")
            bad += 1
            continue
        print(f"ok: {path} ({len(setplays)} set play{'s' if len(setplays) != 1 else ''})")
    print(f"{len(files) - bad} of {len(files)} files valid")
    return 1 if bad else 0
