"""Scaffolding while the full match moves onto kernels: the NumPy MatchState <-> kernel arrays.

Used only by the equivalence tests that compare each kernel with the NumPy function it
replaces; removed with the NumPy simulation.
"""

from __future__ import annotations

import numpy as np

from ..state import EVENTS as NUMPY_EVENTS
from ..state import Intents, MatchState
from . import layout as L


def pack(s: MatchState, it: Intents | None = None) -> dict[str, np.ndarray]:
    """Kernel arrays (float64, batch first) holding the NumPy state ``s`` (and intents ``it``)."""
    b = s.bx.shape[0]
    out = L.empty_worlds(b)
    for f, name in enumerate(L.PLAYER_FIELDS):
        out["players"][:, :, f] = np.asarray(getattr(s, name), dtype=np.float64).T
    for f, name in enumerate(L.BALL_FIELDS):
        out["ball"][:, f] = getattr(s, name)
    for f, name in enumerate(L.MATCH_FIELDS):
        if hasattr(s, name):
            out["match"][:, f] = getattr(s, name)
    for e, name in enumerate(L.EVENTS):
        out["match"][:, L.M_EVENTS + e] = s.events[name]
    if it is not None:
        for f, name in enumerate(L.INTENT_FIELDS):
            if hasattr(it, name):
                out["intents"][:, :, f] = np.asarray(getattr(it, name), dtype=np.float64).T
    return out


def unpack(arrays: dict[str, np.ndarray], s: MatchState, it: Intents | None = None) -> None:
    """Write the kernel arrays back into the NumPy state ``s`` (and intents ``it``)."""
    for f, name in enumerate(L.PLAYER_FIELDS):
        setattr(s, name, arrays["players"][:, :, f].T.copy())
    for f, name in enumerate(L.BALL_FIELDS):
        setattr(s, name, arrays["ball"][:, f].copy())
    ints = ("mode", "last_player", "taker", "cycles", "play_cycles")
    for f, name in enumerate(L.MATCH_FIELDS):
        if hasattr(s, name):
            v = arrays["match"][:, f].copy()
            setattr(s, name, v.astype(np.int64) if name in ints else v)
    for e, name in enumerate(L.EVENTS):
        s.events[name] = arrays["match"][:, L.M_EVENTS + e].copy()
    if it is not None:
        for f, name in enumerate(L.INTENT_FIELDS):
            if hasattr(it, name):
                setattr(it, name, arrays["intents"][:, :, f].T.copy())


assert tuple(NUMPY_EVENTS) == L.EVENTS
