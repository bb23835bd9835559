"""Running a suite: plan the runs, execute each once, on local processes or as Ray tasks.

A run is one (track, method, seed). Its result file is written atomically when it finishes,
and nothing else counts as finished, so:

- rerunning a suite skips the runs whose result file is there and valid for the same
  protocol (a file from another suite's protocol is redone);
- a run is locked while it runs (``OUT/locks/<track-slug>-<method>-seed<N>.lock``), and the
  whole output folder while a ``soccerzoo leaderboard`` works in it (``OUT/.leaderboard.lock``,
  :func:`output_lock`): a second process on the same run or folder is refused, naming it and
  the holder's pid (:mod:`soccerzoo.leaderboards.locks`);
- pool workers die with the leaderboard process that started them (on Linux the kernel kills
  them; everywhere, a worker checks its parent before each run and before writing a result),
  so a killed leaderboard leaves no worker writing results behind it;
- a baseline killed midway resumes from its last checkpoint (``runs/<track>/<algo>/seed<N>/resume.pt``,
  the same exact resume as ``soccerzoo train --resume``) or, with none yet, starts again from
  nothing; a half-written result cannot exist, so no run is counted twice or half.

A baseline trains with its shipped config plus the track's and the suite's overrides, seeds
``0 .. seeds-1``; the learning curve's evaluations use a quarter of the protocol's episodes
(at least one), and the reported metrics come from one final evaluation of the final policy
on the protocol: its episodes, on seeds from 1,000,000 (never trained on). The reference
policies are evaluated once (seed 0): they do not train. The output folder::

    OUT/results/<track-slug>/<method>/seed<N>.json   the result files (soccerzoo.leaderboards.results)
    OUT/runs/<track-slug>/<algo>/seed<N>/            training runs (logs, checkpoints; see soccerzoo train)
    OUT/leaderboard.json                              the last invocation that ran anything: suite, wall time
"""

from __future__ import annotations

import contextlib
import logging
import os
import platform
import shutil
import signal
import sys
import time
import warnings
from collections.abc import Callable, Iterable
from dataclasses import asdict, dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from .locks import FolderLockedError, folder_lock
from .results import ResultError, load_result, result_path, track_score, write_result
from .suites import Suite, get_suite
from .tracks import EVAL_SEED, TRACKS, Track, get_track

__all__ = [
    "RunSpec",
    "plan",
    "execute",
    "run_suite",
    "output_lock",
    "hardware",
    "protocol_of",
    "baseline_config",
    "is_finished",
]


MAX_SEEDS = 1000  # seeds per baseline: the full suite has 10; more is a typo, not a plan
MAX_WORKERS = 1024  # runs at once


@dataclass(frozen=True)
class RunSpec:
    """One run of a suite: picklable, so that it can travel to a process or a Ray worker."""

    suite: str
    track: str
    method: str
    seed: int
    out: str

    @property
    def kind(self) -> str:
        return "reference" if self.method in get_track(self.track).references else "baseline"

    @property
    def label(self) -> str:
        return f"{self.track} {self.method} seed{self.seed}"

    @property
    def result_file(self) -> Path:
        return result_path(self.out, self.track, self.method, self.seed)

    @property
    def run_dir(self) -> Path:
        return Path(self.out) / "runs" / self.track.replace("/", "-") / self.method / f"seed{self.seed}"

    @property
    def lock_file(self) -> Path:
        """Held while the run runs; outside ``run_dir``, which a restarted run deletes."""
        return Path(self.out) / "locks" / f"{self.track.replace('/', '-')}-{self.method}-seed{self.seed}.lock"


def plan(
    suite: Suite,
    out: str | os.PathLike[str],
    *,
    tracks: Iterable[str] | None = None,
    algos: Iterable[str] | None = None,
    seeds: int | None = None,
) -> list[RunSpec]:
    """The runs of ``suite`` on ``tracks`` (default all) for ``algos`` (default all that apply).

    The reference policies of every chosen track are always included: the tables normalise
    by them. ``seeds`` overrides the suite's number of seeds.
    """
    chosen = [get_track(name) for name in (tracks if tracks is not None else TRACKS)]
    wanted = None if algos is None else set(algos)
    if wanted is not None:
        known = {a for t in TRACKS.values() for a in t.algos}
        unknown = sorted(wanted - known)
        if unknown:
            raise ValueError(f"unknown algorithm(s) {unknown}; baselines are {sorted(known)}")
    out = Path(out).resolve()  # absolute: Ray workers and pool processes may start elsewhere
    n_seeds = suite.seeds if seeds is None else seeds
    if not 1 <= n_seeds <= MAX_SEEDS:
        raise ValueError(f"seeds must be within 1..{MAX_SEEDS}, got {n_seeds}")
    specs = []
    for track in chosen:
        specs += [RunSpec(suite.name, track.name, method, 0, str(out)) for method in track.references]
        for algo in track.algos:
            if wanted is None or algo in wanted:
                specs += [RunSpec(suite.name, track.name, algo, seed, str(out)) for seed in range(n_seeds)]
    return specs


def protocol_of(suite: Suite, track: Track, method: str) -> dict[str, Any]:
    """The evaluation protocol of ``method`` on ``track`` in ``suite`` (:meth:`Suite.protocol`)."""
    return suite.protocol(track, method)


def is_finished(spec: RunSpec) -> bool:
    """Whether a valid result of this run, for this suite's protocol, is already written."""
    suite, track = get_suite(spec.suite), get_track(spec.track)
    if not spec.result_file.exists():
        return False
    try:
        data = load_result(spec.result_file, protocol=protocol_of(suite, track, spec.method))
    except ResultError:
        return False  # another protocol, or a file that does not validate: the run is redone
    return data["suite"] == spec.suite


def output_lock(out: str | os.PathLike[str]) -> contextlib.AbstractContextManager[None]:
    """Hold the output folder ``out`` for one leaderboard invocation (``with output_lock(out): ...``);
    :class:`~soccerzoo.leaderboards.locks.FolderLockedError` naming it and the holder's pid if another holds it."""
    return folder_lock(Path(out) / ".leaderboard.lock", out, "another soccerzoo leaderboard")


def execute(spec: RunSpec, progress: bool = False) -> dict[str, Any]:
    """Run ``spec`` unless it has finished; returns ``{"spec", "status", "wall_time_s", "score"}``.

    ``status`` is ``"skipped"`` (a valid result was there), ``"done"``, or ``"failed"`` with
    the error's message in ``"error"`` (a failed run writes no result). The run holds its lock
    (``spec.lock_file``) throughout: if another process holds it, the run fails at once with
    a message naming the run's folder and that process.
    """
    _exit_if_orphaned()
    folder = spec.run_dir if spec.kind == "baseline" else spec.result_file
    try:
        with folder_lock(spec.lock_file, folder, f"another run of {spec.label}"):
            return _execute_locked(spec, progress)
    except FolderLockedError as err:
        return {"spec": asdict(spec), "status": "failed", "wall_time_s": 0.0, "score": None, "error": str(err)}


def _execute_locked(spec: RunSpec, progress: bool) -> dict[str, Any]:
    if is_finished(spec):
        return {"spec": asdict(spec), "status": "skipped", "wall_time_s": 0.0, "score": None}
    started = time.perf_counter()
    try:
        with warnings.catch_warnings():  # keep the status lines readable: TorchRL's notices, not the run's
            warnings.filterwarnings("ignore", message="PettingZoo in TorchRL is tested")
            warnings.filterwarnings("ignore", message="init_random_frames")
            data = _run_reference(spec) if spec.kind == "reference" else _run_baseline(spec, progress)
    except Exception as err:  # one broken run must not take the suite down; it is reported and not counted
        return {"spec": asdict(spec), "status": "failed", "wall_time_s": time.perf_counter() - started,
                "score": None, "error": f"{type(err).__name__}: {err}"}  # fmt: skip
    _exit_if_orphaned()  # the leaderboard was killed during the run: write nothing
    write_result(spec.result_file, data)
    score = data["metrics"]["score"]
    return {"spec": asdict(spec), "status": "done", "wall_time_s": data["wall_time_s"], "score": score}


# -- one run ---------------------------------------------------------------------------------------------------------
def _evaluate(track: Track, protocol: dict[str, Any], make_policy: Callable[[Any], Any]) -> dict[str, Any]:
    """Play the protocol's episodes; the metrics, the episode returns and, for matches, the ball heat map."""
    import numpy as np

    from soccerzoo.baselines.common.evaluation import run_episodes
    from soccerzoo.baselines.metrics import summarise_episodes
    from soccerzoo.envs.engine.geometry import ROBOCUP_3D
    from soccerzoo.envs.engine.heatmap import ball_heatmap

    records = run_episodes(
        track.env,
        protocol["env_args"],
        make_policy,
        episodes=protocol["episodes"],
        seed=protocol["eval_seed"],
        keep_ball_positions=track.kind == "match",
    )
    metrics = summarise_episodes(records)
    if track.kind == "match":
        metrics["goal_difference"] = metrics["goals_for_mean"] - metrics["goals_against_mean"]
    if track.kind == "corner":  # the seed reports each agent's average reward
        for key in sorted(records[0].extra):
            if key.startswith("return_"):
                metrics[f"{key}_mean"] = float(np.mean([r.extra[key] for r in records]))
    metrics["score"] = track_score(track, metrics)

    def heat_of(some: list[Any]) -> list[list[float]] | None:
        positions = [np.reshape(r.extra["ball_positions"], (-1, 2)) for r in some if "ball_positions" in r.extra]
        return ball_heatmap(np.concatenate(positions), ROBOCUP_3D).tolist() if positions else None

    heat = heat_of(records) if track.kind == "match" else None
    evaluated = {"metrics": metrics, "episode_returns": [float(r.ret) for r in records], "ball_heatmap": heat}
    if track.opponents:  # the seed's Tables 1 and 2 and Figure 6 are per opponent
        against = lambda level: [r for r in records if r.extra.get("opponent") == level]
        evaluated["per_opponent"] = {level: _opponent_row(level, against(level), heat_of) for level in track.opponents}
    return evaluated


def _opponent_row(level: str, records: list[Any], heat_of: Callable[[list[Any]], Any]) -> dict[str, Any]:
    """One opponent's matches: W/D/L, each match's goals, their means and the ball heat map."""
    if not records:
        raise ValueError(f"no evaluation match was against {level!r}: the protocol's episodes must cover the rotation")
    gf = [int(r.goals_for) for r in records]
    ga = [int(r.goals_against) for r in records]
    return {
        "episodes": len(records),
        "wins": sum(f > a for f, a in zip(gf, ga)),
        "draws": sum(f == a for f, a in zip(gf, ga)),
        "losses": sum(f < a for f, a in zip(gf, ga)),
        "goals_for": gf,
        "goals_against": ga,
        "goals_for_mean": sum(gf) / len(gf),
        "goals_against_mean": sum(ga) / len(ga),
        "goal_difference": (sum(gf) - sum(ga)) / len(gf),
        "ball_heatmap": heat_of(records),
    }


def _run_reference(spec: RunSpec) -> dict[str, Any]:
    from soccerzoo.baselines.common.evaluation import reference_policy
    from soccerzoo.baselines.common.scripted import reference_env_args

    suite, track = get_suite(spec.suite), get_track(spec.track)
    started = time.perf_counter()
    protocol = protocol_of(suite, track, spec.method)
    played = dict(protocol)
    if spec.method != "random":  # e.g. the team before learning is an environment option of set-play selection
        played["env_args"] = reference_env_args(track.env, spec.method, protocol["env_args"])
    evaluated = _evaluate(track, played, reference_policy(spec.method))
    return _result(spec, {"policy": spec.method, "env_args": played["env_args"]}, protocol, evaluated,
                   curve=[], env_steps=0, wall=time.perf_counter() - started)  # fmt: skip


def baseline_config(spec: RunSpec) -> Any:
    """The run config of a baseline run: its shipped config, the track's and the suite's overrides,
    the seed, and evaluations on the held-out seeds (a quarter of the protocol's episodes)."""
    import json

    from soccerzoo.baselines.common.config import load_config

    suite, track = get_suite(spec.suite), get_track(spec.track)
    protocol = protocol_of(suite, track, spec.method)
    overrides = [f"env_args.{k}={json.dumps(v)}" for k, v in suite.env_args(track, spec.method).items()]
    overrides += suite.train_overrides(track, spec.method)
    overrides += [f"train.seed={spec.seed}", f"train.eval_seed={EVAL_SEED}",
                  f"train.eval_episodes={max(1, protocol['episodes'] // 4)}"]  # fmt: skip
    # the env's arguments also pick the shipped config (set-play selection has its own)
    picks = [f"{k}={json.dumps(v)}" for k, v in track.env_args_for(spec.method).items()]
    return load_config(env=track.env, algo=spec.method, overrides=overrides, env_args=picks)


def _run_baseline(spec: RunSpec, progress: bool) -> dict[str, Any]:
    import json

    from soccerzoo.baselines.common.policy import load_policy
    from soccerzoo.baselines.train import train

    track = get_track(spec.track)
    protocol = protocol_of(get_suite(spec.suite), track, spec.method)
    config = baseline_config(spec)
    run_dir = spec.run_dir
    finished = run_dir / "result.json"
    trained = json.loads(finished.read_text(encoding="utf-8")) if finished.exists() else None
    if trained is not None and trained.get("config") != config.to_dict():
        trained = None  # trained under another suite's config: train again
    if trained is None:
        resume = (run_dir / "resume.pt").exists() and not finished.exists() and _same_config(run_dir, config)
        if run_dir.exists() and not resume:
            shutil.rmtree(run_dir)  # killed before its first checkpoint, or another config: nothing to keep
        run_dir.mkdir(parents=True, exist_ok=True)
        # what the learners print (rsl-rl's iteration tables, TorchRL's notices) goes to the run's folder
        with open(run_dir / "stdout.log", "a", encoding="utf-8") as log, contextlib.redirect_stdout(log):
            logging.getLogger("torchrl").setLevel(logging.WARNING)
            trained = train(config, run_dir, resume=resume, progress=progress)
    policy, _ = load_policy(str(run_dir / "checkpoints" / "final.pt"), env=track.env)
    evaluation_started = time.perf_counter()
    evaluated = _evaluate(track, protocol, lambda env: policy)
    final_difficulty = trained["learning_curve"][-1].get("final_difficulty") if trained["learning_curve"] else None
    if final_difficulty is not None:  # where the curriculum had got to when training ended
        evaluated["metrics"]["final_difficulty"] = final_difficulty
    curve = [{k: v for k, v in point.items() if v is None or isinstance(v, (int, float))}
             for point in trained["learning_curve"]]  # fmt: skip
    # training's own wall time (summed over resumed pieces) plus this final evaluation
    wall = float(trained["wall_time_s"]) + time.perf_counter() - evaluation_started
    steps = int(trained["steps"])
    result = _result(spec, trained["config"], protocol, evaluated, curve=curve, env_steps=steps, wall=wall)
    result["training_curve"] = list(trained.get("training_curve", []))
    return result


def _same_config(run_dir: Path, config: Any) -> bool:
    """Whether the interrupted run in ``run_dir`` was started with ``config`` (its saved config.toml)."""
    from soccerzoo.baselines.common.config import ConfigError, load_config

    try:
        return load_config(run_dir / "config.toml").to_dict() == config.to_dict()
    except ConfigError:
        return False


def _result(spec: RunSpec, config: dict[str, Any], protocol: dict[str, Any], evaluated: dict[str, Any], *,
            curve: list[dict[str, Any]], env_steps: int, wall: float) -> dict[str, Any]:  # fmt: skip
    from soccerzoo.baselines.common.checkpoint import git_commit, package_versions

    return {
        "format": "soccerzoo-leaderboard-result",
        "version": 1,
        "track": spec.track,
        "suite": spec.suite,
        "method": spec.method,
        "kind": spec.kind,
        "seed": spec.seed,
        "config": config,
        "protocol": protocol,
        "metrics": evaluated["metrics"],
        "episode_returns": evaluated["episode_returns"],
        "ball_heatmap": evaluated["ball_heatmap"],
        **({"per_opponent": evaluated["per_opponent"]} if "per_opponent" in evaluated else {}),
        "learning_curve": curve,
        "env_steps": env_steps,
        "wall_time_s": round(wall, 3),
        "hardware": hardware(),
        "versions": package_versions(),
        "commit": git_commit(),
        "created": datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
    }


def hardware() -> dict[str, Any]:
    """The machine a run ran on: CPU model, cores, accelerator."""
    from soccerzoo.baselines.common.machine import cpu_model

    return {"machine": platform.machine(), "cpu": cpu_model(), "cpus": os.cpu_count(), "device": "cpu", "threads": 1}


# -- many runs -------------------------------------------------------------------------------------------------------
def run_suite(
    specs: list[RunSpec],
    *,
    backend: str = "local",
    workers: int = 1,
    address: str | None = None,
    on_status: Callable[[dict[str, Any]], None] | None = None,
) -> list[dict[str, Any]]:
    """Execute ``specs``: in this process (``workers=1``), in a pool of ``workers`` processes, or
    as Ray tasks (``backend="ray"``, a local instance of ``workers`` CPUs or the cluster at
    ``address``). ``on_status`` sees each run's status as it ends; returns all statuses in
    ``specs``' order."""
    if backend not in ("local", "ray"):
        raise ValueError(f"backend must be 'local' or 'ray', got {backend!r}")
    if not 1 <= workers <= MAX_WORKERS:
        raise ValueError(f"workers must be within 1..{MAX_WORKERS}, got {workers}")
    report = on_status or (lambda status: None)
    if backend == "ray":
        return _run_ray(specs, workers, address, report)
    if workers == 1:
        statuses = []
        for spec in specs:
            statuses.append(execute(spec))
            report(statuses[-1])
        return statuses
    from concurrent.futures import as_completed

    with _worker_pool(workers) as pool:
        futures = {pool.submit(execute, spec): i for i, spec in enumerate(specs)}
        statuses: list[Any] = [None] * len(specs)
        for future in as_completed(futures):
            statuses[futures[future]] = future.result()
            report(statuses[futures[future]])
    return statuses


# -- pool workers die with their leaderboard --------------------------------------------------------------------------
_PARENT_PID: int | None = None  # in a pool worker: the leaderboard process that started it; None elsewhere
_PR_SET_PDEATHSIG = 1  # from <linux/prctl.h>


def _worker_pool(workers: int) -> Any:
    """A ``ProcessPoolExecutor`` of ``workers`` spawned processes that die with this one (:func:`_die_with_parent`)."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    # spawn: torch and pybullet are not fork-safe once initialised
    return ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"),
                               initializer=_die_with_parent, initargs=(os.getpid(),))  # fmt: skip


def _die_with_parent(parent_pid: int) -> None:
    """Pool-worker initializer: this worker dies when ``parent_pid``, the leaderboard process, dies.

    On Linux the kernel sends it SIGKILL then (``PR_SET_PDEATHSIG``; strictly, when the thread
    that started it ends: the pool starts its workers from the thread that submits, here the
    main thread). If the parent died before the request took effect, this worker already has
    another parent: the check right after catches that. Without prctl (other systems),
    :func:`execute` still checks the parent before each run and before writing a result.
    """
    global _PARENT_PID
    _PARENT_PID = parent_pid
    _set_parent_death_signal(signal.SIGKILL)
    _exit_if_orphaned()


def _set_parent_death_signal(sig: int) -> bool:
    """Ask Linux to send ``sig`` to this process when its parent dies; False where that cannot be done."""
    if not sys.platform.startswith("linux"):
        return False
    import ctypes

    try:
        libc = ctypes.CDLL(None, use_errno=True)
        zero = ctypes.c_ulong(0)
        done = libc.prctl(ctypes.c_int(_PR_SET_PDEATHSIG), ctypes.c_ulong(int(sig)), zero, zero, zero)
    except (OSError, AttributeError):  # no libc with prctl (an unusual Linux build)
        return False
    return done == 0


def _exit_if_orphaned() -> None:
    """In a pool worker whose leaderboard process has died: exit at once, running and writing nothing more."""
    if _PARENT_PID is not None and os.getppid() != _PARENT_PID:
        os._exit(1)


def _run_ray(specs: list[RunSpec], workers: int, address: str | None, report) -> list[dict[str, Any]]:
    try:
        import ray
    except ImportError as err:
        raise ImportError("--backend ray needs Ray: pip install 'soccerzoo[ray]'") from err
    started_here = not ray.is_initialized()
    if started_here:
        if address:
            ray.init(address=address, log_to_driver=False)
        else:
            ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
    try:
        remote = ray.remote(num_cpus=1, max_retries=0)(execute)
        pending = {remote.remote(spec): i for i, spec in enumerate(specs)}
        statuses: list[Any] = [None] * len(specs)
        while pending:
            done, _ = ray.wait(list(pending), num_returns=1)
            i = pending.pop(done[0])
            statuses[i] = ray.get(done[0])
            report(statuses[i])
        return statuses
    finally:
        if started_here:
            ray.shutdown()
