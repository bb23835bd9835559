"""Checkpoints: a trained policy's weights with everything needed to rebuild and trust it.

A checkpoint is one ``torch.save`` file that loads with ``torch.load(weights_only=True)``
(tensors and plain containers only, so loading never runs code):

* ``format``: :data:`FORMAT` (``"soccerzoo-checkpoint"``) and ``version``;
* ``metadata``: environment name and PettingZoo id, environment arguments, the resolved run
  config (:meth:`RunConfig.to_dict`), the spaces the networks were built for, the
  environment steps trained, seed, package versions, the git commit (when the package runs
  from a checkout) and the time it was written;
* ``state``: state dicts by name (``policy`` is the one evaluation needs);
* ``sha256``: :func:`checkpoint_digest` of the metadata and the state, checked on load, so a
  damaged file (a flipped bit, a cut) is refused instead of evaluated. It guards against
  damage, not against someone who rewrites the file on purpose: that is what
  ``weights_only=True`` and the checks of every field are for.

Files are written atomically. A missing, truncated, damaged or foreign file, one of another
version (version 1, before the digest, included), or one whose metadata is incomplete, of the
wrong types, beyond :data:`EPISODE_LIMITS` or does not match what the caller expects, raises
:class:`CheckpointError` naming the file and the problem.
"""

from __future__ import annotations

import datetime
import hashlib
import hmac
import io
import json
import math
import platform
from importlib import metadata as importlib_metadata
from pathlib import Path
from typing import Any

import torch

from soccerzoo.envs import catalog
from soccerzoo.envs.engine.atomic import atomic_write_bytes
from soccerzoo.envs.engine.validation import excerpt

__all__ = [
    "FORMAT",
    "VERSION",
    "CheckpointError",
    "save_checkpoint",
    "load_checkpoint",
    "checkpoint_digest",
    "EPISODE_LIMITS",
    "package_versions",
    "git_commit",
]

FORMAT = "soccerzoo-checkpoint"
VERSION = 2  # 1 had no digest: such files are refused (a damaged one could not be told apart)
REQUIRED_METADATA = ("env", "env_id", "env_args", "config", "spaces", "steps", "seed", "versions", "commit")
# The longest episodes a checkpoint's env_args may ask evaluation (and watch) to play: beyond
# these a file would hold the machine for hours. Each is far above the environment's default
# (the catalogue's episode_limits).
EPISODE_LIMITS = {e.name: dict(e.episode_limits) for e in catalog.ENVIRONMENTS}
ENV_ARGS_DEPTH = 4  # env_args values are numbers, strings or small lists and tables of them
PACKAGES = ("soccerzoo", "torch", "torchrl", "tensordict", "pettingzoo", "gymnasium", "numpy", "rsl-rl-lib")


class CheckpointError(ValueError):
    """A checkpoint that cannot be used; the message says why."""


def package_versions() -> dict[str, str]:
    """Versions of Python and the packages a result depends on (``"missing"`` if not installed)."""
    versions = {"python": platform.python_version()}
    for name in PACKAGES:
        if name == "soccerzoo":
            from .provenance import version

            installed = version()  # the distribution the commit comes from (see .provenance)
            versions[name] = "missing" if installed == "unknown" else installed
            continue
        try:
            versions[name] = importlib_metadata.version(name)
        except importlib_metadata.PackageNotFoundError:
            versions[name] = "missing"
    return versions


def git_commit() -> str:
    """The commit SoccerZoo was installed from, as its installed metadata records it (PEP 610's
    ``direct_url.json``; see :mod:`.provenance`): never the commit of a repository that merely
    surrounds the installation. ``"unknown"`` where it is not known."""
    from .provenance import commit

    return commit()


def save_checkpoint(path: str | Path, state: dict[str, dict[str, torch.Tensor]], metadata: dict[str, Any]) -> None:
    """Write a checkpoint atomically (``metadata`` must hold :data:`REQUIRED_METADATA`)."""
    missing = [k for k in REQUIRED_METADATA if k not in metadata]
    if missing:
        raise CheckpointError(f"checkpoint metadata lacks {missing}")
    metadata = {**metadata, "written": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds")}
    weights = {name: {k: v.detach().cpu() for k, v in sd.items()} for name, sd in state.items()}
    payload = {
        "format": FORMAT,
        "version": VERSION,
        "metadata": metadata,
        "state": weights,
        "sha256": checkpoint_digest(metadata, weights),
    }
    buffer = io.BytesIO()
    torch.save(payload, buffer)
    atomic_write_bytes(path, buffer.getvalue())


def checkpoint_digest(metadata: dict[str, Any], state: dict[str, dict[str, torch.Tensor]]) -> str:
    """SHA-256 (hex) of ``metadata`` (canonical JSON: sorted keys, no spaces) and every tensor
    of ``state`` in sorted order (state name, key, dtype, shape, then its bytes).

    ``TypeError`` if the metadata is not plain JSON data or the state not tables of tensors.
    """
    digest = hashlib.sha256()

    def chunk(data: bytes) -> None:  # length-prefixed, so no two contents hash alike by concatenation
        digest.update(len(data).to_bytes(8, "little"))
        digest.update(data)

    chunk(json.dumps(metadata, sort_keys=True, separators=(",", ":"), allow_nan=True).encode())
    for name in sorted(state):
        if not isinstance(state[name], dict):
            raise TypeError(f"state {name} is a {type(state[name]).__name__}, not a table of tensors")
        for key in sorted(state[name]):
            tensor = state[name][key]
            if not isinstance(tensor, torch.Tensor):
                raise TypeError(f"state {name}/{key} is a {type(tensor).__name__}, not a tensor")
            chunk(json.dumps([name, key, str(tensor.dtype), list(tensor.shape)]).encode())
            chunk(tensor.detach().cpu().contiguous().reshape(-1).view(torch.uint8).numpy().tobytes())
    return digest.hexdigest()


def load_checkpoint(path: str | Path, *, env: str | None = None, algo: str | None = None) -> dict[str, Any]:
    """Read a checkpoint with ``weights_only=True`` and check it (see the module docs);
    ``env``/``algo`` must match if given."""
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"checkpoint {str(path)!r} does not exist")
    try:
        payload = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as err:  # torch raises many kinds for a truncated or foreign file
        raise CheckpointError(
            f"{path} is not a readable checkpoint ({type(err).__name__}: {excerpt(str(err), 200)})"
        ) from None
    if not isinstance(payload, dict) or payload.get("format") != FORMAT:
        raise CheckpointError(f"{path} is not a SoccerZoo checkpoint (no '{FORMAT}' header)")
    version = payload.get("version")
    if version == 1 and type(version) is int:
        raise CheckpointError(f"{path} has checkpoint version 1, written before checkpoints carried an integrity "
                              f"digest; this SoccerZoo reads {VERSION} (train the policy again)")  # fmt: skip
    if version != VERSION or type(version) is not int:
        raise CheckpointError(f"{path} has checkpoint version {excerpt(version)}; this SoccerZoo reads {VERSION}")
    meta, state = payload.get("metadata"), payload.get("state")
    if not isinstance(meta, dict):
        raise CheckpointError(f"{path} has no metadata")
    if not isinstance(state, dict) or not isinstance(state.get("policy"), dict):
        raise CheckpointError(f"{path} holds no policy weights (a state dict under state/policy)")
    _check_digest(path, payload)
    problem = _metadata_problem(meta)
    if problem:
        raise CheckpointError(f"{path}: {problem}")
    if env is not None and meta["env"] != env:
        raise CheckpointError(f"{path} was trained on {meta['env']!r}, not {env!r}")
    if algo is not None and meta["config"].get("algo") != algo:
        raise CheckpointError(f"{path} was trained with {excerpt(meta['config'].get('algo'))}, not {algo!r}")
    return payload


def _check_digest(path: Path, payload: dict[str, Any]) -> None:
    saved = payload.get("sha256")
    if not isinstance(saved, str) or len(saved) != 64:
        raise CheckpointError(f"{path} has no integrity digest (a 64-digit 'sha256')")
    state = payload["state"]
    if not all(isinstance(sd, dict) and all(isinstance(k, str) for k in sd) for sd in state.values()):
        raise CheckpointError(f"{path}: 'state' must hold tables of tensors")
    try:
        actual = checkpoint_digest(payload["metadata"], state)
    except (TypeError, ValueError, RuntimeError) as err:
        raise CheckpointError(
            f"{path}: metadata and state must be plain data and tensors ({excerpt(str(err))})"
        ) from None
    if not hmac.compare_digest(actual, saved):
        raise CheckpointError(f"{path} is damaged: its contents do not match the digest it was saved with")


def _metadata_problem(meta: dict[str, Any]) -> str | None:
    """What is wrong with a checkpoint's metadata (types, ranges, limits), or ``None``."""
    missing = [k for k in REQUIRED_METADATA if k not in meta]
    if missing:
        return f"metadata lacks {missing}"
    for key in ("config", "spaces", "env_args", "versions"):
        if not isinstance(meta[key], dict):
            return f"metadata {key!r} must be a table, got {type(meta[key]).__name__}"
    for key in ("env", "env_id", "commit"):
        if not isinstance(meta[key], str):
            return f"metadata {key!r} must be a string, got {excerpt(meta[key])}"
    if meta["env"] not in EPISODE_LIMITS:
        return f"metadata 'env' must be one of {list(EPISODE_LIMITS)}, got {excerpt(meta['env'])}"
    for key in ("steps", "seed"):
        value = meta[key]
        if isinstance(value, bool) or not isinstance(value, int) or value < 0:
            return f"metadata {key!r} must be a non-negative integer, got {excerpt(value)}"
    if not all(isinstance(k, str) and isinstance(v, str) for k, v in meta["versions"].items()):
        return "metadata 'versions' must map package names to version strings"
    problem = _env_args_problem(meta["env"], meta["env_args"])
    if problem is None and meta["config"].get("env_args", meta["env_args"]) != meta["env_args"]:
        return "metadata 'env_args' differ from its config's env_args"
    if problem is None and "eval_env_args" in meta:  # optional: checkpoints before it was recorded lack it
        if not isinstance(meta["eval_env_args"], dict):
            return f"metadata 'eval_env_args' must be a table, got {type(meta['eval_env_args']).__name__}"
        problem = _env_args_problem(meta["env"], meta["eval_env_args"])
    return problem


def _env_args_problem(env: str, env_args: dict[str, Any]) -> str | None:
    """Keys must be names, values plain and shallow, and episode lengths within :data:`EPISODE_LIMITS`."""
    for key, value in env_args.items():
        if not isinstance(key, str) or not key.isidentifier():
            return f"env_args keys must be argument names, got {excerpt(key)}"
        if not _plain(value, ENV_ARGS_DEPTH):
            return f"env_args {key!r} must be a number, string or a small list or table of them, got {excerpt(value)}"
    for key, limit in EPISODE_LIMITS[env].items():
        value = env_args.get(key)
        if value is None:
            continue
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            return f"env_args {key!r} must be a finite number, got {excerpt(value)}"
        if not 0 < value <= limit:
            return (
                f"env_args {key}={excerpt(value)} is outside (0, {limit}], the longest episode a checkpoint may ask for"
            )
    return None


def _plain(value: Any, depth: int) -> bool:
    if value is None or isinstance(value, (bool, int, float, str)):
        return True
    if depth <= 0:
        return False
    if isinstance(value, (list, tuple)):
        return all(_plain(v, depth - 1) for v in value)
    if isinstance(value, dict):
        return all(isinstance(k, str) and _plain(v, depth - 1) for k, v in value.items())
    return False
