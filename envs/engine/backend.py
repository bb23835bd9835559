"""One array vocabulary for NumPy and PyTorch, so that each simulator is written once.

SoccerZoo's simulators are pure functions over arrays. The same function runs on NumPy for
a single-world PettingZoo environment (where per-call overhead rules and NumPy's is several
times lower than torch's) and on NumPy or torch for thousands of worlds at once, on CPU or
CUDA. Operators (``+ - * / @``, comparisons, indexing, ``x.sum(axis)``) are spelled the same
in both libraries; the functions whose names or signatures differ are the fields of an
:class:`ArrayOps`, each bound straight to the library's own function where one exists.

Arrays are laid out *batch last*: a quantity of shape ``(..., B)`` has the world index as
its last, contiguous axis. Broadcasting over bodies (pairwise contacts) then runs over
contiguous memory, which measured several times faster than batch-first layouts with a
trailing axis of size 2 in both libraries.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cache, lru_cache
from typing import Any

import numpy as np

__all__ = ["ArrayOps", "numpy_ops", "torch_ops", "scalar_ops", "ops_for"]

Array = Any  # numpy.ndarray or torch.Tensor


@dataclass(frozen=True, eq=False)
class ArrayOps:
    """The backend-specific functions the simulators use. Build with :func:`numpy_ops` or :func:`torch_ops`."""

    name: str  # "numpy", "torch" or "scalar"
    xp: Any  # the numpy or torch module
    dtype: Any
    device: Any
    # elementwise functions, as in NumPy
    sqrt: Callable
    expm1: Callable
    sin: Callable
    cos: Callable
    atan2: Callable
    abs: Callable
    where: Callable  # where(mask, a, b), as np.where
    minimum: Callable  # of two arrays
    maximum: Callable
    copysign: Callable  # of two arrays
    clip: Callable  # clip(x, lo, hi) with numbers for bounds
    clamp_min: Callable  # clamp_min(x, lo)
    clamp_max: Callable  # clamp_max(x, hi)
    unit_sign: Callable  # +1 or -1 with the sign of x (+1 at +0.0), never 0
    positive: Callable  # mask that is 1 where x > 0 and 0 elsewhere (bool or float), to multiply by
    # any_positive(x): whether a block that does nothing where x <= 0 must run. NumPy checks on
    # small arrays, where the check is cheaper than the block; on large batches (some world
    # always needs it) and on torch (no device synchronisation) the answer is always True.
    any_positive: Callable
    take_along: Callable  # take_along(values, index, axis), as np.take_along_axis
    nonzero: Callable  # nonzero(mask): tuple of index arrays, as np.nonzero
    scatter_add: Callable  # scatter_add(target, indices, values): target[indices] += values, repeats summed, in place
    stack: Callable  # stack(arrays, axis)
    concat: Callable  # concat(arrays, axis)
    # construction
    zeros: Callable  # zeros(shape, dtype=None)
    full: Callable  # full(shape, value, dtype=None)
    asarray: Callable  # asarray(x, dtype=None)
    copy: Callable
    to_float: Callable  # bool mask to the float dtype
    # random numbers: make_rng(seed) builds a generator the caller owns; uniform(rng, shape, low, high)
    make_rng: Callable
    uniform: Callable
    normal: Callable  # normal(rng, shape): standard normal draws

    def __reduce__(self) -> tuple:
        # pickled as the call that builds it (the functions and modules cannot be pickled),
        # so a simulation can be handed to another process (resume files hold plain state instead)
        if self.name == "numpy":
            return numpy_ops, (self.dtype,)
        if self.name == "torch":
            return torch_ops, (str(self.device), self.dtype)
        return scalar_ops, ()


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


@cache
def numpy_ops(dtype: Any = np.float64) -> ArrayOps:
    """Backend for NumPy arrays (single worlds, and large CPU batches; no torch needed).

    float64 by default: NumPy combines float64 arrays with Python floats faster than float32
    ones, and per-call cost is what matters for one world.
    """
    dt = np.dtype(dtype)
    # the clip ufunc is ~4x faster than np.clip, and than np.maximum with a scalar on large arrays
    clip = getattr(np, "_core", np).umath.clip
    inf = np.inf

    def uniform(rng: np.random.Generator, shape: tuple[int, ...], low: float, high: float) -> np.ndarray:
        # float64 draws cast once: the same seed gives the same numbers for every dtype
        return (rng.random(shape) * (high - low) + low).astype(dt)

    return ArrayOps(
        name="numpy",
        xp=np,
        dtype=dt,
        device="cpu",
        sqrt=np.sqrt,
        expm1=np.expm1,
        sin=np.sin,
        cos=np.cos,
        atan2=_numpy_atan2,
        abs=np.abs,
        where=np.where,
        minimum=np.minimum,
        maximum=np.maximum,
        copysign=np.copysign,
        clip=clip,
        clamp_min=lambda x, lo: clip(x, lo, inf),
        clamp_max=lambda x, hi: clip(x, -inf, hi),
        unit_sign=lambda x: np.copysign(1.0, x),
        positive=lambda x: (x > 0).astype(x.dtype),  # float: a bool mask times a Python float is float64
        any_positive=_numpy_any_positive,
        take_along=_numpy_take_along,
        nonzero=np.nonzero,
        scatter_add=np.add.at,
        stack=np.stack,
        concat=np.concatenate,
        zeros=lambda shape, dtype=None: np.zeros(shape, dtype=dtype or dt),
        full=lambda shape, value, dtype=None: np.full(shape, value, dtype=dtype or dt),
        asarray=lambda x, dtype=None: np.asarray(x, dtype=dtype or dt),
        copy=np.copy,
        to_float=lambda x: x.astype(dt),
        make_rng=lambda seed: np.random.Generator(np.random.PCG64(seed)),
        uniform=uniform,
        normal=lambda rng, shape: rng.standard_normal(shape).astype(dt, copy=False),
    )


def _numpy_any_positive(x: np.ndarray) -> bool:
    """Whether some element is > 0 (always True for large arrays; see ``ArrayOps.any_positive``).

    A one-world quantity is a single number: reading it costs a tenth of a reduction.
    """
    if x.size == 1:
        return x.item() > 0
    return x.size > 4096 or bool(x.max() > 0)


@lru_cache(maxsize=64)
def _aranges(n: int, ndim: int, axis: int) -> np.ndarray:
    """``arange(n)`` shaped to broadcast along ``axis`` of an ``ndim``-D array (cached)."""
    shape = [1] * ndim
    shape[axis] = n
    return np.arange(n).reshape(shape)


def _numpy_take_along(values: np.ndarray, index: np.ndarray, axis: int) -> np.ndarray:
    """``np.take_along_axis`` by plain fancy indexing for the 2-D and 3-D cases the simulators
    use: several times cheaper on small arrays (no index grids are built)."""
    shape = values.shape
    if values.ndim == 2 and axis == 0:
        return values[index, _aranges(shape[1], 1, 0)]
    if values.ndim == 3 and axis == 0:
        return values[index, _aranges(shape[1], 2, 0), _aranges(shape[2], 2, 1)]
    if values.ndim == 3 and axis == 1:
        return values[_aranges(shape[0], 3, 0), index, _aranges(shape[2], 3, 2)]
    return np.take_along_axis(values, index, axis)


def _unsupported(name: str) -> Callable:
    def fail(*args: Any, **kwargs: Any) -> Any:
        raise TypeError(f"scalar_ops has no {name}: it works on single Python floats")

    return fail


@cache
def scalar_ops() -> ArrayOps:
    """Backend for single Python floats (one body at a time, as in the pybullet environments).

    The elementwise functions come from :mod:`math`, about ten times cheaper per call than
    NumPy's on 0-d arrays; functions that build or combine arrays are not available.
    """
    import math

    return ArrayOps(
        name="scalar",
        xp=math,
        dtype=float,
        device="cpu",
        sqrt=math.sqrt,
        expm1=math.expm1,
        sin=math.sin,
        cos=math.cos,
        atan2=math.atan2,
        abs=abs,
        where=lambda mask, a, b: a if mask else b,
        minimum=min,
        maximum=max,
        copysign=math.copysign,
        clip=lambda x, lo, hi: lo if x < lo else (hi if x > hi else x),
        clamp_min=lambda x, lo: lo if x < lo else x,
        clamp_max=lambda x, hi: hi if x > hi else x,
        unit_sign=lambda x: math.copysign(1.0, x),
        positive=lambda x: 1.0 if x > 0 else 0.0,
        any_positive=lambda x: x > 0,
        take_along=_unsupported("take_along"),
        nonzero=_unsupported("nonzero"),
        scatter_add=_unsupported("scatter_add"),
        stack=_unsupported("stack"),
        concat=_unsupported("concat"),
        zeros=_unsupported("zeros"),
        full=_unsupported("full"),
        asarray=_unsupported("asarray"),
        copy=lambda x: x,
        to_float=float,
        make_rng=lambda seed: np.random.Generator(np.random.PCG64(seed)),
        uniform=lambda rng, shape, low, high: float(rng.random() * (high - low) + low),
        normal=lambda rng, shape: float(rng.standard_normal()),
    )


def torch_ops(device: Any = "cpu", dtype: Any = None) -> ArrayOps:
    """Backend for torch tensors on ``device`` (imports torch)."""
    return _torch_ops(str(device), dtype)


@cache
def _torch_ops(device: str, dtype: Any) -> ArrayOps:
    from .parallel import import_optional

    torch = import_optional("torch", "torch", "the batched SoccerZoo simulators")
    dev = torch.device(device)
    dt = torch.float32 if dtype is None else dtype
    one = torch.ones((), dtype=dt, device=dev)

    def make_rng(seed: int | None) -> torch.Generator:
        gen = torch.Generator(device=dev)
        if seed is None:
            gen.seed()
        else:
            gen.manual_seed(int(seed))
        return gen

    def uniform(rng: torch.Generator, shape: tuple[int, ...], low: float, high: float) -> torch.Tensor:
        return torch.rand(shape, generator=rng, dtype=dt, device=dev) * (high - low) + low

    return ArrayOps(
        name="torch",
        xp=torch,
        dtype=dt,
        device=dev,
        sqrt=torch.sqrt,
        expm1=torch.expm1,
        sin=torch.sin,
        cos=torch.cos,
        atan2=torch.atan2,
        abs=torch.abs,
        where=torch.where,
        minimum=torch.minimum,
        maximum=torch.maximum,
        copysign=torch.copysign,
        clip=torch.clamp,
        clamp_min=lambda x, lo: torch.clamp(x, min=lo),
        clamp_max=lambda x, hi: torch.clamp(x, max=hi),
        unit_sign=lambda x: torch.copysign(one.to(x.dtype), x),
        positive=lambda x: (x > 0).to(x.dtype),
        any_positive=lambda x: True,
        take_along=lambda values, index, axis: torch.gather(values, axis, index),
        nonzero=lambda mask: torch.nonzero(mask, as_tuple=True),
        scatter_add=lambda target, indices, values: target.index_put_(indices, values, accumulate=True),
        stack=lambda arrays, axis=0: torch.stack(arrays, dim=axis),
        concat=lambda arrays, axis=0: torch.cat(arrays, dim=axis),
        zeros=lambda shape, dtype=None: torch.zeros(shape, dtype=dtype or dt, device=dev),
        full=lambda shape, value, dtype=None: torch.full(shape, value, dtype=dtype or dt, device=dev),
        asarray=lambda x, dtype=None: torch.as_tensor(x, dtype=dtype or dt, device=dev),
        copy=torch.clone,
        to_float=lambda x: x.to(dt),
        make_rng=make_rng,
        uniform=uniform,
        normal=lambda rng, shape: torch.randn(shape, generator=rng, dtype=dt, device=dev),
    )


def ops_for(x: Any) -> ArrayOps:
    """The backend of an array: NumPy for ndarrays, torch (on the tensor's device) otherwise."""
    if isinstance(x, np.ndarray):
        return numpy_ops(x.dtype if x.dtype.kind == "f" else np.float32)
    if type(x).__module__.startswith("torch"):
        return torch_ops(x.device, x.dtype if x.is_floating_point() else None)
    raise TypeError(f"expected a numpy array or a torch tensor, got {type(x).__name__}")
