"""One training run: its folder, training env, log, evaluations, checkpoints and resuming.

Every algorithm module builds its networks and loss, then hands them to a :class:`Run`,
which owns everything that is the same for all of them. A run's folder::

    OUT/config.toml           the resolved config (every hyperparameter)
    OUT/log.jsonl, scalars.csv   scalars (see run_log), and the loggers': csv/, tensorboard/, ...
    OUT/checkpoints/step_000050000.pt, final.pt   policy checkpoints (weights_only loadable)
    OUT/resume.pt             the whole training state at the last checkpoint (for --resume; plain data, see resume)
    OUT/result.json           final metrics, learning curve, wall time, versions (written last)

**Resuming.** Checkpoints are taken between collector batches. ``resume.pt`` holds the
networks, optimisers, target networks, the replay buffer, the random number generators, the
curriculum and the step counters, and for batched environments the worlds themselves and the
collector's current observation. ``--resume`` loads it, cuts the logs back to that step and
carries on, so a killed run ends where an uninterrupted one would, with the same weights on
batched environments (tested). The file holds plain data only and is read with
``torch.load(weights_only=True)`` (:mod:`.resume`): a crafted ``resume.pt`` cannot run code,
and a damaged one raises :class:`~.resume.ResumeError` naming it. The PettingZoo-only
environments (corner kick, set-play selection) cannot save their worlds mid-episode; there
the episodes in progress when the run was saved start again after a resume (same budget and
schedule, different samples).
"""

from __future__ import annotations

import contextlib
import json
import os
import platform
import random
import time
import warnings
from collections import deque
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torchrl.collectors import Collector
from torchrl.data import LazyTensorStorage, TensorDictReplayBuffer

from soccerzoo.envs import catalog
from soccerzoo.envs.engine.atomic import atomic_write_text
from soccerzoo.envs.engine.validation import excerpt

from .checkpoint import git_commit, package_versions, save_checkpoint
from .config import ConfigError, RunConfig, to_toml
from .envs import check_applicable, make_parallel_env, make_train_env
from .evaluation import evaluate
from .machine import cpu_model
from .policy import TorchPolicy, spaces_of
from .resume import (
    MESSAGE_CHARS,
    ResumeError,
    read_resume,
    rng_state,
    set_rng_state,
    tensordict_from_state,
    tensordict_state,
    write_resume,
)
from .run_log import DEFAULT_LOGGERS, RunLog, check_loggers
from .text import plural
from .torchrl_env import GROUP, BatchedTorchRLEnv

__all__ = ["Run", "Interrupted", "RESULT_VERSION", "ResumeError", "rng_state", "set_rng_state"]

RESULT_VERSION = 1
RETURN_WINDOW = 100  # training episodes in the logged moving average without a curriculum (the seed's Figs. 5-6)
TRAINING_POINTS = 200  # at most this many points of the training curve in result.json
# what the training curve keeps of a batch's scalars, under the names it keeps them by
TRAINING_CURVE_KEYS = {"train/return_window_mean": "return_window_mean", "train/difficulty": "difficulty",
                       "loss/alpha": "alpha", "loss/entropy": "entropy"}  # fmt: skip


class Interrupted(RuntimeError):
    """Raised by ``stop_after`` (tests): the run stops as if killed, after its last checkpoint."""


@dataclass
class _Progress:
    steps: int = 0
    batches: int = 0
    updates: int = 0
    next_eval: int = 0
    next_checkpoint: int = 0


class Run:
    """A training run in folder ``out`` (see the module docs).

    Args:
        config: the resolved run config.
        out: the run's folder (created).
        resume: carry on from ``out/resume.pt``.
        progress: show the progress bar.
        loggers: TorchRL's loggers the scalars go to besides the run's own files
            (:mod:`.run_log`: ``csv``, ``tensorboard``, ``wandb``, ``mlflow``).
        stop_after: stop (raise :class:`Interrupted`) once this many environment steps are
            done, without a final checkpoint: a stand-in for a killed run.
    """

    def __init__(self, config: RunConfig, out: str | Path, *, resume: bool = False, progress: bool = True,
                 stop_after: int | None = None, loggers: Any = DEFAULT_LOGGERS):  # fmt: skip
        self.config = config
        self.out = Path(out)
        self.info = check_applicable(config.env, config.algo, config.env_args)
        loggers = check_loggers(loggers)  # a logger whose package is missing: refused before anything runs
        train = config.train
        self.device = torch.device(train.device)
        if self.device.type == "cuda" and not torch.cuda.is_available():
            raise ConfigError("train.device is cuda but torch sees no CUDA device")
        torch.set_num_threads(train.threads)
        self.stop_after = stop_after
        self.resume_state: dict[str, Any] | None = None
        self.resume_path = self.out / "resume.pt"
        if resume:
            path = self.resume_path
            if not path.is_file():
                raise ConfigError(f"--resume: {path} does not exist (nothing to resume)")
            if (self.out / "result.json").exists():
                raise ConfigError(f"--resume: the run in {self.out} has finished (result.json); nothing to resume")
            self.resume_state = read_resume(path)
            with self.restoring("its config"):
                saved = RunConfig.from_dict(self.resume_state["config"], source=f"{path} (config)").to_dict()
            if saved != config.to_dict():
                raise ConfigError(f"--resume: {path} was saved by a run with another config; resume with the same one")
        elif (self.out / "resume.pt").exists() or (self.out / "result.json").exists():
            raise ConfigError(f"{self.out} already holds a run; use --resume to continue it or choose another --out")
        self.total_steps = -(-train.steps // train.frames_per_batch) * train.frames_per_batch  # whole batches
        self.progress = _Progress(next_eval=train.eval_every or self.total_steps,
                                  next_checkpoint=train.checkpoint_every or self.total_steps)  # fmt: skip
        if self.resume_state is not None:
            self.progress = _Progress(**self.resume_state["progress"])
            if self.progress.steps > self.total_steps:
                raise ResumeError(f"{self.resume_path}: it is at step {self.progress.steps}, beyond the run's "
                                  f"{self.total_steps}")  # fmt: skip
        _seed_everything(train.seed)
        env_args = dict(config.env_args)
        if self.curriculum_enabled:
            env_args.setdefault("difficulty", 0.0)
        reseed = train.seed + (self.progress.steps if self.resume_state is not None else 0)
        self.env = make_train_env(config.env, env_args, num_envs=train.num_envs, device=train.device, seed=reseed,
                                  threads=train.threads)  # fmt: skip
        probe = make_parallel_env(config.env, config.env_args)
        self.spaces = spaces_of(self.env, probe)
        probe.close()
        self.curriculum = self._make_curriculum()
        if self.resume_state is not None and self.curriculum is not None:
            with self.restoring("the curriculum"):
                self.curriculum.load_state_dict(self.resume_state["curriculum"])
            self.env.set_difficulty(self.curriculum.difficulty)
        self.out.mkdir(parents=True, exist_ok=True)
        atomic_write_text(self.out / "config.toml", to_toml(config))
        self.show_progress = progress
        self.log = RunLog(self.out, self.total_steps, resume_step=self.progress.steps, progress=progress,
                          loggers=loggers, label=f"train {config.algo} on {config.env}")  # fmt: skip
        self.curve: list[dict[str, Any]] = list(self.resume_state["curve"]) if self.resume_state else []
        # the training curve: the windowed mean of training returns, the difficulty and the
        # algorithm's own trajectories (SAC's temperature) at up to TRAINING_POINTS steps
        saved = self.resume_state or {}
        self.training_curve: list[dict[str, Any]] = list(saved.get("training_curve", []))
        window = config.curriculum.window if config.curriculum.enabled else RETURN_WINDOW
        self._recent_returns: deque[float] = deque(saved.get("recent_returns", []), maxlen=window)
        self.wall = float(self.resume_state["wall"]) if self.resume_state else 0.0  # training seconds so far
        self._clock: float | None = None  # when the running piece of training started

    # -- pieces the algorithms use ------------------------------------------------------------
    @property
    def curriculum_enabled(self) -> bool:
        return self.config.curriculum.enabled

    @contextlib.contextmanager
    def restoring(self, what: str) -> Iterator[None]:
        """Put back ``what`` from the resume file: any error becomes a :class:`ResumeError`
        that names the file (a file whose parts do not fit this run)."""
        try:
            yield
        except ResumeError:
            raise
        except (KeyError, TypeError, ValueError, RuntimeError, IndexError, AttributeError) as err:
            raise ResumeError(f"{self.resume_path}: cannot restore {what}: {type(err).__name__}: "
                              f"{excerpt(str(err), MESSAGE_CHARS)}") from None  # fmt: skip

    def collector(self, policy: Any) -> Collector:
        """TorchRL's ``Collector`` for the rest of the run's budget (random actions first)."""
        train = self.config.train
        if self.resume_state is not None and isinstance(self.env, BatchedTorchRLEnv):
            with self.restoring("the environment"):
                self.env.restore(self.resume_state["env"], self.resume_state["carrier"])
        done = self.progress.steps
        # random actions for whole batches, as the collector plays them (and as the budget is
        # rounded): a multiple of frames_per_batch, so TorchRL has nothing to warn about
        batch = train.frames_per_batch
        init_random = -(-train.init_random_frames // batch) * batch
        return Collector(
            self.env,
            policy,
            frames_per_batch=train.frames_per_batch,
            total_frames=self.total_steps - done,
            init_random_frames=max(0, init_random - done) or None,
            device=self.device,
            storing_device=self.device,
            trust_policy=True,
            auto_register_policy_transforms=False,  # our policies are stateless MLPs: no InitTracker needed
        )

    def replay_buffer(self, size: int, batch_size: int) -> TensorDictReplayBuffer:
        """A uniform replay buffer of ``size`` transitions, sampling ``batch_size``."""
        return TensorDictReplayBuffer(
            storage=LazyTensorStorage(size, device=self.device), batch_size=batch_size, prefetch=None
        )

    # -- the off-policy loop -----------------------------------------------------------------
    def train_off_policy(
        self,
        collector: Collector,
        buffer: TensorDictReplayBuffer,
        update: Callable[[Any], dict[str, float]],
        *,
        policy: Any,
        modules: dict[str, Any],
        explore: Any = None,
    ) -> dict[str, Any]:
        """Collect, store, update, evaluate and checkpoint until the budget is spent.

        ``update(sample)`` does one gradient update (and the target-network update that goes
        with it) and returns its losses; ``modules`` are everything with a ``state_dict`` that
        resuming must restore (networks, losses with their target networks, optimisers,
        exploration schedules); ``policy`` is the deterministic policy evaluation plays.
        """
        train, progress = self.config.train, self.progress
        self._warn_if_no_updates(buffer.batch_size)
        if self.resume_state is not None:
            self._load_resume(modules, buffer)
        self.start_clock()
        try:
            batch_start = time.perf_counter()
            for batch in collector:
                frames = batch.numel()
                progress.steps += frames
                progress.batches += 1
                buffer.extend(batch.reshape(-1))
                if explore is not None:
                    explore.step(frames)
                scalars = self._episode_scalars(batch)
                updates_start, losses = time.perf_counter(), []
                if len(buffer) >= max(train.init_random_frames, buffer.batch_size):
                    for _ in range(train.updates_per_batch):
                        losses.append(update(buffer.sample()))
                    progress.updates += train.updates_per_batch
                collector.update_policy_weights_()
                now = time.perf_counter()
                if losses:
                    names = sorted({k for d in losses for k in d})  # TD3's actor loss comes every other update
                    scalars.update({f"loss/{k}": float(np.mean([d[k] for d in losses if k in d])) for k in names})
                    scalars["speed/updates_per_s"] = len(losses) / max(now - updates_start, 1e-9)
                scalars["speed/frames_per_s"] = frames / max(now - batch_start, 1e-9)
                scalars["train/updates"] = progress.updates
                self.after_batch(scalars, policy, lambda: self._off_policy_state(modules, buffer, collector))
                batch_start = time.perf_counter()
        finally:
            self.stop_clock()
            collector.shutdown()
        return self.finish(policy, modules)

    def _warn_if_no_updates(self, batch_size: int) -> None:
        """Warn when the budget ends before the first update: the random frames that come
        first fill it (``soccerzoo train --steps 3000`` with 10,000 random frames trains nothing)."""
        train = self.config.train
        batch = train.frames_per_batch
        first_update = max(-(-train.init_random_frames // batch) * batch, -(-batch_size // batch) * batch, batch)
        if self.total_steps < first_update or train.updates_per_batch < 1:
            warnings.warn(
                f"{self.config.algo} on {self.config.env}: the budget of {self.total_steps} steps makes no "
                f"gradient update (updates start after {first_update} frames: train.init_random_frames="
                f"{train.init_random_frames}, batch size {batch_size}, train.updates_per_batch="
                f"{train.updates_per_batch}); the result is the untrained policy's. Raise train.steps or lower "
                "train.init_random_frames.",
                UserWarning,
                stacklevel=3,
            )

    # -- shared by every algorithm -------------------------------------------------------------
    def start_clock(self) -> None:
        """Training (this piece of it) starts: its seconds count into :attr:`elapsed`."""
        self._clock = time.perf_counter()

    def stop_clock(self) -> None:
        """Training stops (finished or interrupted): add this piece's seconds to ``wall``."""
        if self._clock is not None:
            self.wall += time.perf_counter() - self._clock
            self._clock = None

    @property
    def elapsed(self) -> float:
        """Training seconds so far, over every resumed piece and the running one."""
        return self.wall + (time.perf_counter() - self._clock if self._clock is not None else 0.0)

    def after_batch(self, scalars: dict[str, float], policy: Any, loop_state: Callable[[], dict[str, Any]]) -> None:
        """Evaluate, log and checkpoint as the schedule says; ``loop_state()`` is what the loop
        adds to the resume state (networks, optimisers, buffer, environment, ...)."""
        train, progress = self.config.train, self.progress
        if progress.steps >= progress.next_eval and progress.steps < self.total_steps:
            scalars.update(self.evaluate(policy))
            while progress.next_eval <= progress.steps:  # an interval shorter than a batch: once per batch
                progress.next_eval += train.eval_every or self.total_steps
        self._record_training(scalars)
        if progress.batches % train.log_every == 0 or any(k.startswith("eval/") for k in scalars):
            self.log.log(progress.steps, scalars)
        else:
            self.log.progress(progress.steps)
        if progress.steps >= progress.next_checkpoint and progress.steps < self.total_steps:
            while progress.next_checkpoint <= progress.steps:
                progress.next_checkpoint += train.checkpoint_every or self.total_steps
            self.checkpoint(policy, loop_state())
        if self.stop_after is not None and progress.steps >= self.stop_after:
            raise Interrupted(f"stopped after {progress.steps} steps (stop_after)")

    def _record_training(self, scalars: dict[str, float]) -> None:
        """Add this batch to the training curve, at most every ``total_steps / TRAINING_POINTS`` steps."""
        step = self.progress.steps
        if self.training_curve and step - self.training_curve[-1]["step"] < self.total_steps // TRAINING_POINTS:
            return
        point: dict[str, Any] = {"step": step}
        if self._recent_returns:
            point["return_window_mean"] = float(np.mean(self._recent_returns))
        if self.curriculum is not None:
            point["difficulty"] = float(self.curriculum.difficulty)
        point.update({name: float(scalars[key]) for key, name in TRAINING_CURVE_KEYS.items()
                      if key in scalars and name not in point})  # fmt: skip
        if len(point) > 1:
            self.training_curve.append(point)

    def _episode_scalars(self, batch: Any) -> dict[str, float]:
        """Returns of the episodes that ended in ``batch``; feeds the curriculum."""
        done = batch.get(("next", "done")).reshape(-1)
        if not bool(done.any()):
            return {}
        returns = batch.get(("next", GROUP, "episode_reward")).reshape(done.shape[0], -1)[done].mean(-1)
        values = [float(r) for r in returns]
        self._recent_returns.extend(values)
        scalars = {"train/episode_return": float(np.mean(values)), "train/episodes": len(values),
                   "train/return_window_mean": float(np.mean(self._recent_returns))}  # fmt: skip
        if self.curriculum is not None:
            for value in values:
                difficulty = self.curriculum.update(value)
            self.env.set_difficulty(difficulty)
            scalars["train/difficulty"] = difficulty
        return scalars

    def evaluate(self, policy: Any, *, final: bool = False) -> dict[str, float]:
        """The standard metrics of ``policy`` on the held-out seeds, as ``eval/...`` scalars.

        With the progress bar on, the evaluation has its own labelled bar under training's (the
        final one stays; the periodic ones disappear when done)."""
        train = self.config.train
        policy.eval()
        try:
            metrics = evaluate(
                self.config.env,
                self.eval_env_args,
                lambda env: TorchPolicy(policy, self.spaces, self.device),
                episodes=train.eval_episodes,
                seed=train.eval_seed,
                final_difficulty=self.curriculum.difficulty if self.curriculum is not None else None,
                progress=self._evaluation_label(final) if self.show_progress else None,
                leave=final,
            )
        finally:
            policy.train()
        entry = {"step": self.progress.steps, **{k: _plain(v) for k, v in metrics.items()}}
        self.curve.append(entry)
        return {f"eval/{k}": v for k, v in metrics.items() if isinstance(v, (int, float)) and not isinstance(v, bool)}

    @property
    def eval_env_args(self) -> dict[str, Any]:
        """The environment's arguments of the evaluation episodes: training's, with the
        curriculum's evaluation difficulty where a curriculum runs."""
        env_args = dict(self.config.env_args)
        if self.config.curriculum.enabled:
            env_args["difficulty"] = self.config.curriculum.eval_difficulty
        return env_args

    def _evaluation_label(self, final: bool) -> str:
        what = "final evaluation" if final else f"evaluation at step {self.progress.steps}"
        return f"{what} ({plural(self.config.train.eval_episodes, 'held-out episode')})"

    def metadata(self) -> dict[str, Any]:
        return {
            "env": self.config.env,
            "env_id": self.info.env_id,
            "env_args": self.config.env_args,  # training's
            "eval_env_args": self.eval_env_args,  # what the run's evaluations played (soccerzoo evaluate's default)
            "config": self.config.to_dict(),
            "spaces": self.spaces.to_dict(),
            "steps": self.progress.steps,
            "seed": self.config.train.seed,
            "versions": package_versions(),
            "commit": git_commit(),
        }

    def checkpoint(self, policy: Any, loop_state: dict[str, Any]) -> None:
        """A policy checkpoint at this step, and the resume state (``loop_state`` and the run's own)."""
        folder = self.out / "checkpoints"
        save_checkpoint(folder / f"step_{self.progress.steps:09d}.pt", {"policy": policy.state_dict()}, self.metadata())
        state = {
            "config": self.config.to_dict(),
            "progress": vars(self.progress).copy(),
            "rng": rng_state(),
            "curriculum": self.curriculum.state_dict() if self.curriculum is not None else None,
            "curve": list(self.curve),
            "training_curve": list(self.training_curve),
            "recent_returns": list(self._recent_returns),
            "wall": self.elapsed,  # with this piece's time so far: a resumed run keeps its whole wall time
            **loop_state,
        }
        write_resume(self.resume_path, state)

    def _off_policy_state(self, modules: dict[str, Any], buffer: Any, collector: Any) -> dict[str, Any]:
        batched = isinstance(self.env, BatchedTorchRLEnv)
        return {
            "modules": {name: m.state_dict() for name, m in modules.items()},
            "buffer": _buffer_state(buffer),
            "env": self.env.snapshot() if batched else None,
            "carrier": tensordict_state(collector._carrier) if batched else None,  # the collector's current observation
        }

    def _load_resume(self, modules: dict[str, Any], buffer: Any) -> None:
        state = self.resume_state
        for name, module in modules.items():
            with self.restoring(f"{name!r}"):
                module.load_state_dict(state["modules"][name])
        with self.restoring("the replay buffer"):
            _load_buffer_state(buffer, state["buffer"])
        with self.restoring("the random generators"):
            set_rng_state(state["rng"])

    def finish(self, policy: Any, modules: dict[str, Any]) -> dict[str, Any]:
        """Final evaluation, final checkpoint and ``result.json``; returns the result."""
        self.log.finish_training()  # training's bar closes at 100%; the evaluation gets its own
        scalars = self.evaluate(policy, final=True)
        self.log.log(self.progress.steps, scalars)
        self.log.close()
        save_checkpoint(self.out / "checkpoints" / "final.pt", {"policy": policy.state_dict()}, self.metadata())
        result = {
            "version": RESULT_VERSION,
            "env": self.config.env,
            "env_id": self.info.env_id,
            "algo": self.config.algo,
            "seed": self.config.train.seed,
            "steps": self.progress.steps,
            "updates": self.progress.updates,
            "config": self.config.to_dict(),
            "metrics": self.curve[-1],
            "learning_curve": self.curve,
            "training_curve": self.training_curve,
            "wall_time_s": round(self.wall, 3),
            "hardware": {"machine": platform.machine(), "processor": cpu_model(),
                         "cpus": os.cpu_count(), "device": str(self.device), "threads": self.config.train.threads},
            "versions": package_versions(),
            "commit": git_commit(),
        }  # fmt: skip
        atomic_write_text(self.out / "result.json", json.dumps(result, indent=2, default=_jsonable) + "\n")
        return result

    def _make_curriculum(self) -> Any:
        settings = self.config.curriculum
        if not settings.enabled:
            return None
        if not catalog.get(self.config.env).curriculum:
            raise ConfigError("the curriculum is the VSSS attacker's; set curriculum.enabled = false for other envs")
        from soccerzoo.envs.vsss import Curriculum

        curriculum = Curriculum(lam=settings.lam, window=settings.window)
        self.env.set_difficulty(curriculum.difficulty)
        return curriculum


def _buffer_state(buffer: TensorDictReplayBuffer) -> dict[str, Any]:
    """The filled part of the buffer (its TensorDict's ``state_dict``) and the write cursor.

    Not the buffer's own ``state_dict``: that holds the whole storage as allocated, which for
    a large buffer early in a run is mostly empty slots.
    """
    size = len(buffer)
    data = buffer.storage.get(torch.arange(size)).clone() if size else None
    return {"data": tensordict_state(data), "cursor": int(buffer._writer._cursor)}


def _load_buffer_state(buffer: TensorDictReplayBuffer, state: dict[str, Any]) -> None:
    """Put back a :func:`_buffer_state` into an empty buffer (``ValueError`` if it does not fit)."""
    if not isinstance(state, dict) or set(state) != {"data", "cursor"}:
        raise ValueError(f"the buffer's state must be {{'data': ..., 'cursor': int}}, got {excerpt(state)}")
    capacity, cursor = buffer.storage.max_size, state["cursor"]
    if isinstance(cursor, bool) or not isinstance(cursor, int) or not 0 <= cursor < capacity:
        raise ValueError(f"the buffer's cursor must be an int in [0, {capacity}), got {excerpt(cursor)}")
    data = tensordict_from_state(state["data"])
    if data is not None:
        if data.batch_dims != 1 or not 0 < data.batch_size[0] <= capacity:
            raise ValueError(f"the buffer's data has batch size {tuple(data.batch_size)}; it holds up to {capacity}")
        buffer.extend(data)  # written to slots 0..n-1, where they were
    buffer._writer._cursor = cursor


def _seed_everything(seed: int) -> None:
    random.seed(seed)
    np.random.seed(seed % 2**32)
    torch.manual_seed(seed)


def _plain(value: Any) -> Any:
    """NumPy scalars as Python numbers (the curve goes into the resume file and JSON)."""
    return value.item() if isinstance(value, np.generic) else value


def _jsonable(value: Any) -> Any:
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"cannot write {type(value).__name__} to JSON")
