"""A run's scalars: its own JSONL and CSV files, TorchRL's loggers and a live progress bar.

Each :meth:`RunLog.log` call writes one record ``{"step": N, "time": s, key: value, ...}``
(keys such as ``train/episode_return``, ``eval/return_mean``, ``loss/qvalue``,
``speed/frames_per_s``) to ``log.jsonl`` and the same scalars as rows ``step,key,value`` to
``scalars.csv``: the run's own record, always written. The scalars also go, by environment
step, to the loggers chosen (``soccerzoo train --logger``, :data:`DEFAULT_LOGGERS` unless
told), TorchRL's (``torchrl.record.loggers``):

| logger | TorchRL's | where |
|---|---|---|
| `csv` | `CSVLogger` | `OUT/csv/scalars/<key>.csv` (rows `step,value`) |
| `tensorboard` | `TensorboardLogger` | `OUT/tensorboard/` (one folder per run, PPO's included) |
| `wandb` | `WandbLogger` | a W&B run named after the folder, files in `OUT/wandb/` (`pip install wandb`) |
| `mlflow` | `MLFlowLogger` | an MLflow run in `OUT/mlruns/` (`pip install mlflow`) |

Lines are flushed as they are written, so a killed run keeps everything up to its last line;
on resume the JSONL and CSV files (``csv``'s included) are cut back to the step the run
resumes from and TensorBoard purges the events after it, so nothing is counted twice.
"""

from __future__ import annotations

import json
import math
import time
from pathlib import Path
from typing import Any

__all__ = ["RunLog", "read_log", "LOGGERS", "DEFAULT_LOGGERS", "check_loggers", "make_logger"]

LOGGERS = ("csv", "tensorboard", "wandb", "mlflow")
DEFAULT_LOGGERS = ("csv", "tensorboard")  # what a run wrote before --logger existed
# logger -> (the module it needs, what installs it)
NEEDS = {
    "tensorboard": ("tensorboard", "pip install tensorboard (it comes with soccerzoo[rl])"),
    "wandb": ("wandb", "pip install wandb"),
    "mlflow": ("mlflow", "pip install mlflow"),
}


def check_loggers(names: Any) -> tuple[str, ...]:
    """``names`` as a tuple of known loggers, each once; ``ConfigError`` naming an unknown one or
    the package a chosen one needs when it is not installed (before the run starts)."""
    import importlib.util

    from .config import ConfigError

    chosen = tuple(dict.fromkeys(names))
    unknown = [n for n in chosen if n not in LOGGERS]
    if unknown:
        raise ConfigError(f"unknown logger(s) {unknown}; choose from {list(LOGGERS)}")
    for name in chosen:
        if name in NEEDS and importlib.util.find_spec(NEEDS[name][0]) is None:
            raise ConfigError(f"--logger {name} needs {NEEDS[name][0]}, which is not installed: {NEEDS[name][1]}")
    return chosen


def make_logger(name: str, out: Path, resume_step: int = 0) -> Any:
    """TorchRL's logger ``name`` for the run in ``out`` (see the module docs)."""
    from torchrl.record import loggers

    out = Path(out)
    if name == "csv":
        return loggers.CSVLogger(exp_name="csv", log_dir=str(out))
    if name == "tensorboard":
        return _tensorboard_logger(out, resume_step)
    if name == "wandb":
        (out / "wandb").mkdir(parents=True, exist_ok=True)
        return loggers.WandbLogger(exp_name=out.resolve().name, save_dir=str(out / "wandb"), project="soccerzoo")
    if name == "mlflow":
        return loggers.MLFlowLogger(exp_name=out.resolve().name, tracking_uri=(out / "mlruns").resolve().as_uri())
    raise ValueError(f"unknown logger {name!r}; choose from {list(LOGGERS)}")


def _tensorboard_logger(out: Path, resume_step: int) -> Any:
    """TorchRL's ``TensorboardLogger`` on ``OUT/tensorboard``, whose writer drops the events a
    killed run wrote after ``resume_step`` (TensorBoard's ``purge_step``)."""
    from torchrl.record.loggers import TensorboardLogger

    class _Resuming(TensorboardLogger):
        def _create_experiment(self) -> Any:
            from torch.utils.tensorboard import SummaryWriter

            return SummaryWriter(log_dir=str(Path(self.log_dir) / self.exp_name), purge_step=resume_step or None)

    return _Resuming(exp_name="tensorboard", log_dir=str(out))


class RunLog:
    """Scalars of one run in ``out`` (see the module docs)."""

    def __init__(self, out: Path, total_steps: int, *, resume_step: int = 0, progress: bool = True,
                 loggers: Any = DEFAULT_LOGGERS, label: str = "train"):  # fmt: skip
        self.out = Path(out)
        self.out.mkdir(parents=True, exist_ok=True)
        self.jsonl = self.out / "log.jsonl"
        self.csv = self.out / "scalars.csv"
        self.start = time.perf_counter()
        self.logger_names = check_loggers(loggers)
        self._cut(resume_step)
        self._jsonl = self.jsonl.open("a", encoding="utf-8")
        new_csv = not self.csv.exists() or self.csv.stat().st_size == 0
        self._csv = self.csv.open("a", encoding="utf-8")
        if new_csv:
            self._csv.write("step,key,value\n")
        self.loggers = {name: make_logger(name, self.out, resume_step) for name in self.logger_names}
        self._bar = None
        if progress:
            from ...progress import progress_bar

            self._bar = progress_bar(total_steps, label, unit="step", initial=resume_step)
        self._step = resume_step
        self.last_eval: dict[str, float] = {}

    def log(self, step: int, scalars: dict[str, float]) -> None:
        """Record ``scalars`` at environment step ``step``."""
        clean = {k: float(v) for k, v in scalars.items() if v is not None and math.isfinite(float(v))}
        record = {"step": int(step), "time": round(time.perf_counter() - self.start, 3), **clean}
        self._jsonl.write(json.dumps(record) + "\n")
        self._jsonl.flush()
        self._csv.writelines(f"{step},{k},{v!r}\n" for k, v in clean.items())
        self._csv.flush()
        for logger in self.loggers.values():
            for k, v in clean.items():
                logger.log_scalar(k, v, step=int(step))
        if any(k.startswith("eval/") for k in clean):
            self.last_eval = {k: v for k, v in clean.items() if k.startswith("eval/")}
        self.progress(step, clean)

    def progress(self, step: int, scalars: dict[str, float] | None = None) -> None:
        """Move the progress bar to ``step`` and show frames/s and the latest evaluation."""
        if self._bar is None:
            return
        self._bar.update(max(0, step - self._step))
        self._step = step
        shown = {}
        if scalars and "speed/frames_per_s" in scalars:
            shown["fps"] = f"{scalars['speed/frames_per_s']:.0f}"
        for key in ("eval/return_mean", "eval/success_rate", "eval/goals_for_mean"):
            if key in self.last_eval:
                shown[key.split("/")[1]] = f"{self.last_eval[key]:.3g}"
        if shown:
            self._bar.set_postfix(shown, refresh=False)

    def finish_training(self) -> None:
        """Training is over: close its progress bar (what follows, the final evaluation, has its own)."""
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def close(self) -> None:
        self._jsonl.close()
        self._csv.close()
        for name, logger in self.loggers.items():
            _close_logger(name, logger)
        self.loggers = {}
        self.finish_training()

    def _cut(self, step: int) -> None:
        """Drop what a killed run logged after the checkpoint it resumes from (``step`` 0: start anew)."""
        csv_logger = sorted((self.out / "csv" / "scalars").rglob("*.csv")) if (self.out / "csv").is_dir() else []
        files = [(self.jsonl, _jsonl_before), (self.csv, _csv_before), *((p, _csv_before) for p in csv_logger)]
        for path, keep in files:
            if not path.exists():
                continue
            if step == 0:
                path.unlink()
                continue
            lines = path.read_text(encoding="utf-8").splitlines(keepends=True)
            path.write_text("".join(line for line in lines if keep(line, step)), encoding="utf-8")


def _close_logger(name: str, logger: Any) -> None:
    """Flush and close one of TorchRL's loggers (their close methods differ)."""
    experiment = getattr(logger, "experiment", None)
    if name == "tensorboard" and experiment is not None:
        experiment.close()
    elif name == "csv" and experiment is not None:
        for handle in experiment.files.values():
            handle.close()
        experiment.files.clear()
    elif name == "wandb" and experiment is not None:
        experiment.finish()
    elif name == "mlflow":
        import mlflow

        mlflow.end_run()


def _jsonl_before(line: str, step: int) -> bool:
    try:
        return json.loads(line)["step"] <= step
    except (ValueError, KeyError, TypeError):
        return False  # a line cut short by the kill


def _csv_before(line: str, step: int) -> bool:
    if line.startswith("step,"):
        return True
    head = line.split(",", 1)[0]
    return head.isdigit() and int(head) <= step and line.endswith("\n")


def read_log(out: str | Path) -> list[dict[str, Any]]:
    """The records of a run's ``log.jsonl``."""
    path = Path(out) / "log.jsonl"
    return [json.loads(line) for line in path.read_text(encoding="utf-8").splitlines() if line.strip()]
