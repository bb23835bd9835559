"""One array vocabulary for NumPy and PyTorch, so that each simulator is written once.

SoccerZoo's simulators are pure functions over arrays. The same function runs on
NumPy for a single-world PettingZoo environment (where per-call overhead rules and
NumPy's is several times lower than torch's) and on torch for thousands of worlds at
once, on CPU or CUDA. Operators (``+ - * /``, comparisons, ``&``, indexing,
``x.sum(axis)``) are spelled the same in both libraries; the few functions whose names
or signatures differ go through an :class:`ArrayOps` object.

Arrays are laid out *batch last*: a quantity of shape ``(..., B)`` has the world index
as its last, contiguous axis. Broadcasting over bodies (pairwise contacts) then runs
over contiguous memory, which measured several times faster than batch-first layouts
with a trailing axis of size 2 in both libraries.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np

__all__ = ["ArrayOps", "numpy_ops", "torch_ops", "ops_for"]

Array = Any  # numpy.ndarray or torch.Tensor


@dataclass(frozen=True, eq=False)
class ArrayOps(ABC):
    """The backend-specific functions used by the simulators.

    Build one with :func:`numpy_ops` or :func:`torch_ops`; do not instantiate directly.
    """

    name: str
    xp: Any  # the numpy or torch module
    dtype: Any
    device: Any
    sqrt: Any
    sin: Any
    cos: Any
    atan2: Any
    exp: Any
    abs: Any
    minimum: Any
    maximum: Any
    where: Any
    copysign: Any
    sign: Any
    _clip: Any
    _clamp_min: Any
    _clamp_max: Any
    _stack: Any
    _concat: Any

    # -- elementwise helpers whose spelling differs between the libraries ---------------
    def clip(self, x: Array, lo: float, hi: float) -> Array:
        return self._clip(x, lo, hi)

    def clamp_min(self, x: Array, lo: float) -> Array:
        return self._clamp_min(x, lo)

    def clamp_max(self, x: Array, hi: float) -> Array:
        return self._clamp_max(x, hi)

    def stack(self, arrays: list[Array] | tuple[Array, ...], axis: int = 0) -> Array:
        return self._stack(arrays, axis)

    def concat(self, arrays: list[Array] | tuple[Array, ...], axis: int = 0) -> Array:
        return self._concat(arrays, axis)

    @abstractmethod
    def unit_sign(self, x: Array) -> Array:
        """+1 or -1 with the sign of ``x`` (+1 at +0.0), never 0."""

    @abstractmethod
    def positive(self, x: Array) -> Array:
        """1.0 where ``x > 0``, else 0.0, in the backend's float dtype (a mask to multiply by)."""

    @abstractmethod
    def any_positive(self, x: Array) -> bool:
        """Whether a block that does nothing where ``x <= 0`` must run.

        NumPy answers ``(x > 0).any()``, cheaper than running a block for nothing on small
        arrays; torch always answers True, so no device synchronisation ever happens.
        """

    # -- construction (one implementation per backend) -----------------------------------
    @abstractmethod
    def zeros(self, shape: tuple[int, ...], dtype: Any = None) -> Array: ...

    @abstractmethod
    def full(self, shape: tuple[int, ...], value: float, dtype: Any = None) -> Array: ...

    @abstractmethod
    def asarray(self, x: Any, dtype: Any = None) -> Array: ...

    @abstractmethod
    def arange(self, n: int) -> Array: ...

    @abstractmethod
    def copy(self, x: Array) -> Array: ...

    @abstractmethod
    def to_float(self, x: Array) -> Array: ...

    @abstractmethod
    def to_numpy(self, x: Array) -> np.ndarray: ...

    # -- random numbers: generators are created and owned by the caller ------------------
    @abstractmethod
    def make_rng(self, seed: int | None) -> Any: ...

    @abstractmethod
    def uniform(self, rng: Any, shape: tuple[int, ...], low: float, high: float) -> Array: ...


class _NumpyOps(ArrayOps):
    def unit_sign(self, x):
        return np.copysign(1.0, x).astype(x.dtype, copy=False)

    def positive(self, x):
        return (x > 0).astype(x.dtype)

    def any_positive(self, x):
        # a large batch nearly always has a world where the block matters: skip the check
        return x.size > 4096 or bool(x.max() > 0)

    def zeros(self, shape, dtype=None):
        return np.zeros(shape, dtype=self.dtype if dtype is None else dtype)

    def full(self, shape, value, dtype=None):
        return np.full(shape, value, dtype=self.dtype if dtype is None else dtype)

    def asarray(self, x, dtype=None):
        return np.asarray(x, dtype=self.dtype if dtype is None else dtype)

    def arange(self, n):
        return np.arange(n)

    def copy(self, x):
        return x.copy()

    def to_float(self, x):
        return x.astype(self.dtype)

    def to_numpy(self, x):
        return np.asarray(x)

    def make_rng(self, seed):
        return np.random.Generator(np.random.PCG64(seed))

    def uniform(self, rng, shape, low, high):
        # float64 draws cast once: the same seed gives the same numbers on every platform
        return (rng.random(shape) * (high - low) + low).astype(self.dtype)


class _TorchOps(ArrayOps):
    def unit_sign(self, x):
        return self.xp.copysign(self.xp.ones((), dtype=x.dtype, device=x.device), x)

    def positive(self, x):
        return (x > 0).to(x.dtype)

    def any_positive(self, x):
        return True

    def zeros(self, shape, dtype=None):
        return self.xp.zeros(shape, dtype=self.dtype if dtype is None else dtype, device=self.device)

    def full(self, shape, value, dtype=None):
        return self.xp.full(shape, value, dtype=self.dtype if dtype is None else dtype, device=self.device)

    def asarray(self, x, dtype=None):
        return self.xp.as_tensor(x, dtype=self.dtype if dtype is None else dtype, device=self.device)

    def arange(self, n):
        return self.xp.arange(n, device=self.device)

    def copy(self, x):
        return x.clone()

    def to_float(self, x):
        return x.to(self.dtype)

    def to_numpy(self, x):
        return x.detach().cpu().numpy()

    def make_rng(self, seed):
        gen = self.xp.Generator(device=self.device)
        if seed is None:
            gen.seed()
        else:
            gen.manual_seed(int(seed))
        return gen

    def uniform(self, rng, shape, low, high):
        return self.xp.rand(shape, generator=rng, dtype=self.dtype, device=self.device) * (high - low) + low


def _numpy_atan2(y: np.ndarray, x: np.ndarray) -> np.ndarray:
    """``np.arctan2``, or torch's on the same memory for large arrays when torch is installed.

    NumPy's ``arctan2`` is not vectorised: 820 us for 7 x 4096 float32 values here, against
    95 us for torch's (SLEEF) kernel. Small arrays, as in one-world environments, stay on NumPy.
    """
    if y.size >= 1024 and _torch_available():
        import torch

        return torch.atan2(torch.from_numpy(np.ascontiguousarray(y)), torch.from_numpy(np.ascontiguousarray(x))).numpy()
    return np.arctan2(y, x)


@lru_cache(maxsize=1)
def _torch_available() -> bool:
    try:
        import torch  # noqa: F401
    except ImportError:
        return False
    return True


@lru_cache(maxsize=None)
def numpy_ops(dtype: Any = np.float64) -> ArrayOps:
    """Backend for NumPy arrays (single worlds, no torch needed).

    float64 by default: NumPy combines float64 arrays with Python floats faster than
    float32 ones, and per-call cost is what matters for one world.
    """
    # the clip ufunc is ~4x faster than np.clip, and than np.maximum with a scalar on large arrays
    umath_clip = getattr(getattr(np, "_core", np), "umath").clip
    inf = np.inf
    return _NumpyOps(
        name="numpy",
        xp=np,
        dtype=np.dtype(dtype),
        device="cpu",
        sqrt=np.sqrt,
        sin=np.sin,
        cos=np.cos,
        atan2=_numpy_atan2,
        exp=np.exp,
        abs=np.abs,
        minimum=np.minimum,
        maximum=np.maximum,
        where=np.where,
        copysign=np.copysign,
        sign=np.sign,
        _clip=umath_clip,
        _clamp_min=lambda x, lo: umath_clip(x, lo, inf),
        _clamp_max=lambda x, hi: umath_clip(x, -inf, hi),
        _stack=np.stack,
        _concat=np.concatenate,
    )


def torch_ops(device: Any = "cpu", dtype: Any = None) -> ArrayOps:
    """Backend for torch tensors on ``device`` (imports torch)."""
    return _torch_ops(str(device), dtype)


@lru_cache(maxsize=None)
def _torch_ops(device: str, dtype: Any) -> ArrayOps:
    try:
        import torch
    except ImportError as err:  # pragma: no cover - depends on the installation
        raise ImportError(
            "the batched SoccerZoo simulators run on torch, which is not installed; "
            "install it with: pip install 'soccerzoo[torch]'"
        ) from err
    dev = torch.device(device)
    return _TorchOps(
        name="torch",
        xp=torch,
        dtype=torch.float32 if dtype is None else dtype,
        device=dev,
        sqrt=torch.sqrt,
        sin=torch.sin,
        cos=torch.cos,
        atan2=torch.atan2,
        exp=torch.exp,
        abs=torch.abs,
        minimum=torch.minimum,
        maximum=torch.maximum,
        where=torch.where,
        copysign=torch.copysign,
        sign=torch.sign,
        _clip=torch.clamp,
        _clamp_min=lambda x, lo: torch.clamp(x, min=lo),
        _clamp_max=lambda x, hi: torch.clamp(x, max=hi),
        _stack=lambda arrays, axis: torch.stack(arrays, dim=axis),
        _concat=lambda arrays, axis: torch.cat(arrays, dim=axis),
    )



def ops_for(x: Any) -> ArrayOps:
    """The backend of an array: NumPy for ndarrays, torch (on the tensor's device) otherwise."""
    if isinstance(x, np.ndarray):
        return numpy_ops(x.dtype if x.dtype.kind == "f" else np.float32)
    if type(x).__module__.startswith("torch"):
        return torch_ops(x.device, x.dtype if x.is_floating_point() else None)
    raise TypeError(f"expected a numpy array or a torch tensor, got {type(x).__name__}")
