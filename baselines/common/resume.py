"""The resume file (``OUT/resume.pt``): a run's whole training state as plain data.

It is written with ``torch.save`` and read with ``torch.load(weights_only=True)`` only, so
reading one never runs code, whoever wrote it: it holds tensors, numbers, strings, ``None``
and lists, tuples and dicts of them. What would otherwise be objects is saved as their own
plain state: random generators as their states (Python's tuple of ints, NumPy's legacy
``MT19937`` key as a list of ints, torch's uint8 tensor), the curriculum, replay buffers and
TensorDicts through their ``state_dict``, the batched environments through
:meth:`~soccerzoo.envs.engine.batched.BatchedEnvBase.state_dict`.

:func:`read_resume` checks the header and the run's own fields before anything is used; the
parts a loop restores later (networks, optimisers, buffer, worlds) are checked where they are
put back (:meth:`Run.restoring`). Anything that does not fit raises :class:`ResumeError`
naming the file.
"""

from __future__ import annotations

import io
import math
import random
from pathlib import Path
from typing import Any

import numpy as np
import torch

from soccerzoo.envs.engine.atomic import atomic_write_bytes
from soccerzoo.envs.engine.validation import excerpt

from .config import ConfigError

__all__ = [
    "RESUME_FORMAT",
    "RESUME_VERSION",
    "ResumeError",
    "write_resume",
    "read_resume",
    "rng_state",
    "set_rng_state",
    "tensordict_state",
    "tensordict_from_state",
    "check_plain",
]

RESUME_FORMAT = "soccerzoo-resume"
RESUME_VERSION = 2  # 1: the pickled states of SoccerZoo before this format (never read: it could run code)
PROGRESS_KEYS = ("steps", "batches", "updates", "next_eval", "next_checkpoint")
MESSAGE_CHARS = 200  # how much of an underlying error a message quotes


class ResumeError(ConfigError):
    """A resume file that cannot be used; the message names the file and the problem."""


# -- the file --------------------------------------------------------------------------------------
def write_resume(path: str | Path, state: dict[str, Any]) -> None:
    """Write ``state`` (plain data, checked by :func:`check_plain`) atomically, with the header."""
    payload = {"format": RESUME_FORMAT, "version": RESUME_VERSION, **state}
    check_plain(payload)
    data = io.BytesIO()
    torch.save(payload, data)
    atomic_write_bytes(path, data.getvalue())


def read_resume(path: str | Path) -> dict[str, Any]:
    """The state in ``path``, read with ``weights_only=True``; its header and the run's own
    fields (config, progress, random generators, curriculum, curves, recent returns, wall time) checked.

    Raises :class:`ResumeError` naming the file for an empty, truncated or damaged file, one
    that holds anything but plain data (refused unread: it could run code), another format or
    version, or fields of the wrong type or range.
    """
    path = Path(path)
    try:
        state = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as err:  # torch raises many kinds for an empty, cut or foreign file
        raise ResumeError(
            f"{path} cannot be read as a resume file: it is damaged or truncated, or holds something other than "
            f"tensors and plain data, which is refused rather than unpickled (as are the pickled resume files "
            f"of SoccerZoo before version {RESUME_VERSION}: start such a run again) ({type(err).__name__}: "
            f"{excerpt(str(err), MESSAGE_CHARS)})"
        ) from None
    if not isinstance(state, dict) or state.get("format") != RESUME_FORMAT:
        raise ResumeError(f"{path} is not a SoccerZoo resume file (no {RESUME_FORMAT!r} header)")
    if state.get("version") != RESUME_VERSION:
        raise ResumeError(f"{path} has resume version {excerpt(state.get('version'))}; this SoccerZoo reads "
                          f"{RESUME_VERSION} (start the run again)")  # fmt: skip
    problem = _run_fields_problem(state)
    if problem:
        raise ResumeError(f"{path}: {problem}")
    return state


def _run_fields_problem(state: dict[str, Any]) -> str | None:
    """What is wrong with the fields every run saves, or ``None``."""
    for key, kind in (("config", dict), ("progress", dict), ("rng", dict), ("curve", list), ("modules", dict)):
        if not isinstance(state.get(key), kind):
            return f"{key!r} must be a {kind.__name__}, got {excerpt(state.get(key))}"
    progress = state["progress"]
    if set(progress) != set(PROGRESS_KEYS) or not all(_count(v) for v in progress.values()):
        return f"'progress' must hold the counts {list(PROGRESS_KEYS)} (non-negative ints), got {excerpt(progress)}"
    wall = state.get("wall")
    if isinstance(wall, bool) or not isinstance(wall, (int, float)) or not math.isfinite(wall) or wall < 0:
        return f"'wall' must be a finite number of seconds >= 0, got {excerpt(wall)}"
    if not all(isinstance(point, dict) for point in state["curve"]):
        return "'curve' must be a list of tables"
    training = state.get("training_curve", [])  # optional: resume files from before it was kept lack both
    if not isinstance(training, list) or not all(isinstance(point, dict) and _count(point.get("step"))
                                                 for point in training):  # fmt: skip
        return f"'training_curve' must be a list of tables with a step, got {excerpt(training)}"
    recent = state.get("recent_returns", [])
    if not isinstance(recent, list) or not all(_finite(v) for v in recent):
        return f"'recent_returns' must be a list of finite numbers, got {excerpt(recent)}"
    curriculum = state.get("curriculum")
    if curriculum is not None and not _is_curriculum_state(curriculum):
        return f"'curriculum' must be None or {{'returns': [numbers], 'best': number, 'episodes': int}}, " \
               f"got {excerpt(curriculum)}"  # fmt: skip
    return None


def _count(value: Any) -> bool:
    return not isinstance(value, bool) and isinstance(value, int) and value >= 0


def _finite(value: Any) -> bool:
    return not isinstance(value, bool) and isinstance(value, (int, float)) and math.isfinite(value)


def _is_curriculum_state(value: Any) -> bool:
    def number(x: Any) -> bool:
        return not isinstance(x, bool) and isinstance(x, (int, float))

    return (
        isinstance(value, dict)
        and set(value) == {"returns", "best", "episodes"}
        and isinstance(value["returns"], list)
        and all(number(x) and math.isfinite(x) for x in value["returns"])
        and number(value["best"])
        and _count(value["episodes"])
    )


def check_plain(value: Any, where: str = "state") -> None:
    """``TypeError`` naming the first value in ``value`` that ``torch.load(weights_only=True)``
    would refuse (anything but tensors, numbers, strings, ``None``, lists, tuples and dicts):
    a save fails loudly rather than writing a file that cannot be resumed."""
    if value is None or isinstance(value, (bool, int, float, str, torch.Tensor)):
        return
    if isinstance(value, dict):
        for key, item in value.items():
            check_plain(key, f"{where} (a key)")
            check_plain(item, f"{where}/{key}")
        return
    if isinstance(value, (list, tuple)):
        for i, item in enumerate(value):
            check_plain(item, f"{where}[{i}]")
        return
    raise TypeError(f"{where}: a {type(value).__name__} cannot be saved in a resume file (plain data only)")


# -- random generators -----------------------------------------------------------------------------
def rng_state() -> dict[str, Any]:
    """The global generators of Python, NumPy and torch, as plain data."""
    numpy = np.random.get_state(legacy=False)
    return {
        "python": random.getstate(),
        "numpy": {
            "key": numpy["state"]["key"].tolist(),
            "pos": int(numpy["state"]["pos"]),
            "has_gauss": int(numpy["has_gauss"]),
            "gauss": float(numpy["gauss"]),
        },
        "torch": torch.get_rng_state(),
    }


def set_rng_state(state: dict[str, Any]) -> None:
    """Put back an :func:`rng_state`; ``ValueError`` if it is not one (nothing is changed then)."""
    try:
        python = state["python"]
        numpy = state["numpy"]
        key = np.asarray(numpy["key"], dtype=np.int64)
        if key.shape != (624,) or key.min() < 0 or key.max() >= 2**32:
            raise ValueError("NumPy's key must be 624 unsigned 32-bit ints")
        legacy = ("MT19937", key.astype(np.uint32), int(numpy["pos"]), int(numpy["has_gauss"]), float(numpy["gauss"]))
        generator = state["torch"]
        if (
            not isinstance(generator, torch.Tensor)
            or generator.dtype != torch.uint8
            or generator.shape != torch.get_rng_state().shape
        ):
            raise TypeError("torch's state must be a uint8 tensor like torch.get_rng_state()'s")
        check = random.Random()
        check.setstate(python)  # raises for a malformed state before the real one changes
        np.random.RandomState().set_state(legacy)
    except (KeyError, TypeError, ValueError, OverflowError) as err:
        raise ValueError(f"not a state of the random generators: {excerpt(str(err), MESSAGE_CHARS)}") from None
    random.setstate(python)
    np.random.set_state(legacy)
    try:
        torch.set_rng_state(generator)
    except RuntimeError as err:  # torch checks the contents too; the run stops here, so nothing is half-resumed
        raise ValueError(f"not a state of torch's generator: {excerpt(str(err), MESSAGE_CHARS)}") from None


# -- TensorDicts -----------------------------------------------------------------------------------
def tensordict_state(td: Any) -> dict[str, Any] | None:
    """A TensorDict as its own ``state_dict()`` (tensors; nested batch sizes in its metadata)."""
    return None if td is None else td.state_dict()


def tensordict_from_state(state: Any, batch_size: tuple[int, ...] | None = None) -> Any:
    """The TensorDict of a :func:`tensordict_state` (``None`` for ``None``); ``ValueError`` if
    ``state`` is not a table of tensors or the batch size is not ``batch_size`` (when given)."""
    from tensordict import TensorDict

    if state is None:
        return None
    if not isinstance(state, dict) or not all(isinstance(v, torch.Tensor) for v in state.values()):
        raise ValueError(f"a TensorDict's state must be a table of tensors, got {excerpt(state)}")
    try:
        td = TensorDict().load_state_dict(state, strict=False).clone()
    except (KeyError, TypeError, ValueError, RuntimeError, IndexError, AttributeError) as err:
        raise ValueError(f"not a TensorDict's state: {excerpt(str(err), MESSAGE_CHARS)}") from None
    if batch_size is not None and tuple(td.batch_size) != tuple(batch_size):
        raise ValueError(f"a TensorDict of batch size {tuple(td.batch_size)}, expected {tuple(batch_size)}")
    return td
