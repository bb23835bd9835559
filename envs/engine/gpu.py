"""What every simulator's CUDA path shares: arrays on the GPU, launch grids, and the devices the
compiled kernels run on.

Each simulator compiles its per-world functions with ``numba.cuda.jit`` in a ``cuda`` module of
its own (:mod:`soccerzoo.envs.vsss.cuda`, :mod:`soccerzoo.envs.full_match.cuda`), one CUDA
thread per world. Its world arrays are torch CUDA tensors, handed to the kernels through
``__cuda_array_interface__`` without copies. Under Numba's CUDA simulator
(``NUMBA_ENABLE_CUDASIM=1``) the same kernels run as Python threads on NumPy arrays: that is
how the CUDA paths are tested without a GPU. This module imports neither ``numba.cuda`` nor
torch until it needs them.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import config

__all__ = ["THREADS_PER_BLOCK", "simulated", "empty", "zeros", "to_device", "to_host", "grid", "check_kernel_device"]

THREADS_PER_BLOCK = 128


def simulated() -> bool:
    """Whether Numba's CUDA simulator stands in for a GPU (arrays are then NumPy arrays)."""
    return bool(config.ENABLE_CUDASIM)


def _torch_dtype(dtype: Any) -> Any:
    import torch

    return torch.from_numpy(np.empty(0, dtype)).dtype


def empty(shape: tuple[int, ...], dtype: Any, device: Any) -> Any:
    """An uninitialised array on the GPU (a torch tensor; a NumPy array under the simulator)."""
    if simulated():
        return np.empty(shape, dtype=dtype)
    import torch

    return torch.empty(shape, dtype=_torch_dtype(dtype), device=device)


def zeros(shape: tuple[int, ...], dtype: Any, device: Any) -> Any:
    """A zeroed array on the GPU (a torch tensor; a NumPy array under the simulator)."""
    if simulated():
        return np.zeros(shape, dtype=dtype)
    import torch

    return torch.zeros(shape, dtype=_torch_dtype(dtype), device=device)


def to_device(values: Any, device: Any) -> Any:
    """A copy of an array on the GPU (a torch tensor; a NumPy copy under the simulator). A
    tensor keeps its dtype; a NumPy array keeps its own."""
    if simulated():
        return np.array(to_host(values), copy=True)
    import torch

    if isinstance(values, torch.Tensor):
        return values.to(device=device, copy=True)
    return torch.from_numpy(np.ascontiguousarray(values)).to(device)


def to_host(values: Any) -> np.ndarray:
    """``values`` as a NumPy array on the host: a NumPy array itself (no copy), a tensor copied
    to the CPU, anything else through ``np.asarray``."""
    if isinstance(values, np.ndarray):
        return values
    if hasattr(values, "detach"):  # a torch tensor
        return values.detach().cpu().numpy()
    return np.asarray(values)


def grid(n: int) -> tuple[int, int]:
    """Blocks and threads per block for ``n`` worlds (the simulator runs each thread as a
    Python thread: no more of them than there are worlds)."""
    threads = min(THREADS_PER_BLOCK, n) if simulated() else THREADS_PER_BLOCK
    return (n + threads - 1) // threads, threads


def check_kernel_device(device: Any, env_name: str = "vsss_v0") -> None:
    """``ValueError`` naming ``device`` (a ``torch.device``) unless the compiled kernels of
    ``env_name``'s batched env can run there: the CPU, or a CUDA GPU that torch finds."""
    import torch

    if device.type not in ("cpu", "cuda"):
        raise ValueError(f"{env_name} batched_env runs on a 'cpu' or 'cuda' device, not {device}")
    if device.type == "cuda" and not torch.cuda.is_available():
        raise ValueError(f"device {str(device)!r} needs a CUDA GPU and its driver; torch finds none")
