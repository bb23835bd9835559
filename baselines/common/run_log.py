"""A run's scalars: TensorBoard, a JSONL file, a CSV file and a live progress bar.

Each :meth:`RunLog.log` call writes one record ``{"step": N, "time": s, key: value, ...}``
(keys such as ``train/episode_return``, ``eval/return_mean``, ``loss/qvalue``,
``speed/frames_per_s``) to ``log.jsonl``, the same scalars as rows ``step,key,value`` to
``scalars.csv``, and to TensorBoard under ``tensorboard/``. Lines are flushed as they are
written, so a killed run keeps everything up to its last line; on resume the files are cut
back to the step the run resumes from, so nothing is counted twice.
"""

from __future__ import annotations

import json
import math
import time
from pathlib import Path
from typing import Any

__all__ = ["RunLog", "read_log"]


class RunLog:
    """Scalars of one run in ``out`` (see the module docs)."""

    def __init__(self, out: Path, total_steps: int, *, resume_step: int = 0, progress: bool = True,
                 tensorboard: bool = True, label: str = "train"):  # fmt: skip
        self.out = Path(out)
        self.out.mkdir(parents=True, exist_ok=True)
        self.jsonl = self.out / "log.jsonl"
        self.csv = self.out / "scalars.csv"
        self.start = time.perf_counter()
        self._cut(resume_step)
        self._jsonl = self.jsonl.open("a", encoding="utf-8")
        new_csv = not self.csv.exists() or self.csv.stat().st_size == 0
        self._csv = self.csv.open("a", encoding="utf-8")
        if new_csv:
            self._csv.write("step,key,value\n")
        self._writer = None
        if tensorboard:
            try:
                from torch.utils.tensorboard import SummaryWriter

                self._writer = SummaryWriter(str(self.out / "tensorboard"), purge_step=resume_step or None)
            except ImportError:  # tensorboard is optional: JSONL and CSV are always written
                self._writer = None
        self._bar = None
        if progress:
            from .progress import progress_bar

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
        if self._writer is not None:
            for k, v in clean.items():
                self._writer.add_scalar(k, v, step)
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
        if self._writer is not None:
            self._writer.close()
        self.finish_training()

    def _cut(self, step: int) -> None:
        """Drop what a killed run logged after the checkpoint it resumes from (``step`` 0: start anew)."""
        for path, keep in ((self.jsonl, _jsonl_before), (self.csv, _csv_before)):
            if not path.exists():
                continue
            if step == 0:
                path.unlink()
                continue
            lines = path.read_text(encoding="utf-8").splitlines(keepends=True)
            path.write_text("".join(line for line in lines if keep(line, step)), encoding="utf-8")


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
