"""Checkpoints: a trained policy's weights with everything needed to rebuild and trust it.

A checkpoint is one ``torch.save`` file that loads with ``torch.load(weights_only=True)``
(tensors and plain containers only, so loading never runs code):

* ``format``: :data:`FORMAT` (``"soccerzoo-checkpoint"``) and ``version``;
* ``metadata``: environment name and PettingZoo id, environment arguments, the resolved run
  config (:meth:`RunConfig.to_dict`), the spaces the networks were built for, the
  environment steps trained, seed, package versions, the git commit (when the package runs
  from a checkout) and the time it was written;
* ``state``: state dicts by name (``policy`` is the one evaluation needs).

Files are written atomically. A missing, truncated or foreign file, or one whose metadata is
incomplete or does not match what the caller expects, raises :class:`CheckpointError` naming
the problem.
"""

from __future__ import annotations

import datetime
import io
import platform
import subprocess
from importlib import metadata as importlib_metadata
from pathlib import Path
from typing import Any

import torch

from soccerzoo.envs.core.atomic import atomic_write_bytes

__all__ = [
    "FORMAT",
    "VERSION",
    "CheckpointError",
    "save_checkpoint",
    "load_checkpoint",
    "package_versions",
    "git_commit",
]

FORMAT = "soccerzoo-checkpoint"
VERSION = 1
REQUIRED_METADATA = ("env", "env_id", "env_args", "config", "spaces", "steps", "seed", "versions", "commit")
PACKAGES = ("soccerzoo", "torch", "torchrl", "tensordict", "pettingzoo", "gymnasium", "numpy", "rsl-rl-lib")


class CheckpointError(ValueError):
    """A checkpoint that cannot be used; the message says why."""


def package_versions() -> dict[str, str]:
    """Versions of Python and the packages a result depends on (``"missing"`` if not installed)."""
    versions = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            versions[name] = importlib_metadata.version(name)
        except importlib_metadata.PackageNotFoundError:
            versions[name] = "missing"
    return versions


def git_commit() -> str:
    """The commit of the checkout SoccerZoo runs from, with ``+dirty`` for local changes; ``"unknown"`` otherwise."""
    root = Path(__file__).resolve().parents[2]
    try:
        commit = subprocess.run(
            ["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True, text=True, timeout=5, check=True
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=5,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return commit + ("+dirty" if dirty else "") if commit else "unknown"


def save_checkpoint(path: str | Path, state: dict[str, dict[str, torch.Tensor]], metadata: dict[str, Any]) -> None:
    """Write a checkpoint atomically (``metadata`` must hold :data:`REQUIRED_METADATA`)."""
    missing = [k for k in REQUIRED_METADATA if k not in metadata]
    if missing:
        raise CheckpointError(f"checkpoint metadata lacks {missing}")
    payload = {
        "format": FORMAT,
        "version": VERSION,
        "metadata": {**metadata, "written": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds")},
        "state": {name: {k: v.detach().cpu() for k, v in sd.items()} for name, sd in state.items()},
    }
    buffer = io.BytesIO()
    torch.save(payload, buffer)
    atomic_write_bytes(path, buffer.getvalue())


def load_checkpoint(path: str | Path, *, env: str | None = None, algo: str | None = None) -> dict[str, Any]:
    """Read a checkpoint with ``weights_only=True`` and check it; ``env``/``algo`` must match if given."""
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"checkpoint {str(path)!r} does not exist")
    try:
        payload = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as err:  # torch raises many kinds for a truncated or foreign file
        raise CheckpointError(f"{path} is not a readable checkpoint ({type(err).__name__}: {err})") from None
    if not isinstance(payload, dict) or payload.get("format") != FORMAT:
        raise CheckpointError(f"{path} is not a SoccerZoo checkpoint (no '{FORMAT}' header)")
    if payload.get("version") != VERSION:
        raise CheckpointError(
            f"{path} has checkpoint version {payload.get('version')!r}; this SoccerZoo reads {VERSION}"
        )
    meta = payload.get("metadata")
    if not isinstance(meta, dict):
        raise CheckpointError(f"{path} has no metadata")
    missing = [k for k in REQUIRED_METADATA if k not in meta]
    if missing:
        raise CheckpointError(f"{path}: metadata lacks {missing}")
    for key in ("config", "spaces", "env_args"):
        if not isinstance(meta[key], dict):
            raise CheckpointError(f"{path}: metadata {key!r} must be a table, got {type(meta[key]).__name__}")
    state = payload.get("state")
    if not isinstance(state, dict) or not isinstance(state.get("policy"), dict):
        raise CheckpointError(f"{path} holds no policy weights (a state dict under state/policy)")
    if env is not None and meta["env"] != env:
        raise CheckpointError(f"{path} was trained on {meta['env']!r}, not {env!r}")
    if algo is not None and meta["config"].get("algo") != algo:
        raise CheckpointError(f"{path} was trained with {meta['config'].get('algo')!r}, not {algo!r}")
    return payload
