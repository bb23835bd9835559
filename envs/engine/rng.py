"""Counter-based random numbers for the compiled kernels: one Philox4x32-10 stream per world.

A world's generator is three words in the world arrays (``rng[w]``, int64, every value below
2**63 so that it reads as the same uint64): the two 32-bit halves of its key and a counter.
Draw ``n`` of a world is Philox4x32-10 (Salmon et al., *Parallel random numbers: as easy as
1, 2, 3*, SC 2011; PyTorch's CUDA generator and NumPy's ``Philox``) applied to the
counter ``n``: it depends on nothing but the key and ``n``, so a world gives the same
numbers alone or in a batch, serial or threaded, on the CPU or on a GPU.

World ``i`` of a batch seeded ``s`` is keyed with ``mix(mix(s) + i)``, ``mix`` being SplitMix64's
output function (a bijection of 64-bit words): every world of every seed has its own key, and
batches seeded ``s`` and ``s + 1`` share no world (with Gymnasium's ``s + i`` convention they
would share all but one). Everything in a kernel works on values below 2**32
held in ``uint64``, so no product overflows and the same functions run as plain Python
(``NUMBA_DISABLE_JIT=1``, the CUDA simulator) without overflow warnings.
"""

from __future__ import annotations

import math

import numpy as np
from numba.extending import register_jitable

__all__ = ["RNG_WORDS", "new_rng_state", "seeded_state", "uniform", "normal", "random_seed"]

RNG_WORDS = 3  # key low half, key high half, counter

_M0 = np.uint64(0xD2511F53)
_M1 = np.uint64(0xCD9E8D57)
_W0 = np.uint64(0x9E3779B9)
_W1 = np.uint64(0xBB67AE85)
_LOW = np.uint64(0xFFFFFFFF)
_HALF = np.uint64(32)
_ONE = np.uint64(1)
_ZERO = np.uint64(0)
_FIVE = np.uint64(5)
_SIX = np.uint64(6)


@register_jitable
def uniform(rng, w):
    """A uniform number in [0, 1) with 53 random bits from world ``w``'s stream (advances it)."""
    k0 = np.uint64(rng[w, 0])
    k1 = np.uint64(rng[w, 1])
    counter = np.uint64(rng[w, 2])
    rng[w, 2] = counter + _ONE
    c0 = counter & _LOW
    c1 = counter >> _HALF
    c2 = _ZERO
    c3 = _ZERO
    for _ in range(10):
        p0 = _M0 * c0
        p1 = _M1 * c2
        c0, c1, c2, c3 = (p1 >> _HALF) ^ c1 ^ k0, p1 & _LOW, (p0 >> _HALF) ^ c3 ^ k1, p0 & _LOW
        k0 = (k0 + _W0) & _LOW
        k1 = (k1 + _W1) & _LOW
    # NumPy's construction of a double from two 32-bit words
    return ((c0 >> _FIVE) * 67108864.0 + (c1 >> _SIX)) * (1.0 / 9007199254740992.0)


@register_jitable
def normal(rng, w):
    """A standard normal number from world ``w``'s stream (Box-Muller on two uniforms; advances it by 2)."""
    u1 = 1.0 - uniform(rng, w)  # in (0, 1]: the logarithm is finite
    u2 = uniform(rng, w)
    return math.sqrt(-2.0 * math.log(u1)) * math.cos(2.0 * math.pi * u2)


def new_rng_state(num_worlds: int) -> np.ndarray:
    """Generators of ``num_worlds`` worlds, unseeded (all zero): ``(num_worlds, RNG_WORDS)`` int64."""
    return np.zeros((num_worlds, RNG_WORDS), dtype=np.int64)


def _splitmix64(x: np.ndarray) -> np.ndarray:
    """SplitMix64's output function over a uint64 array (array arithmetic wraps silently)."""
    x = x + np.uint64(0x9E3779B97F4A7C15)
    x = (x ^ (x >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    x = (x ^ (x >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return x ^ (x >> np.uint64(31))


def seeded_state(seed: int, num_worlds: int, first_world: int = 0) -> np.ndarray:
    """Generators of ``num_worlds`` worlds: those of worlds ``first_world``, ``first_world + 1``,
    ... of a batch seeded ``seed``, counters at 0."""
    index = np.arange(first_world, first_world + num_worlds, dtype=np.uint64)
    keys = _splitmix64(_splitmix64(np.array([seed], dtype=np.uint64)) + index)
    rng = new_rng_state(num_worlds)
    rng[:, 0] = keys & np.uint64(0xFFFFFFFF)
    rng[:, 1] = keys >> np.uint64(32)
    return rng


def random_seed() -> int:
    """A seed from the operating system's entropy, for ``reset(seed=None)`` (0..2**63-1)."""
    return int(np.random.SeedSequence().generate_state(1, np.uint64)[0]) >> 1
