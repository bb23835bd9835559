"""Registration of SoccerZoo's environments in PettingZoo's and Gymnasium's registries.

Both registries get entry points as strings (from :mod:`soccerzoo.envs.catalog`), so that
registering imports no environment: each is imported when it is first made.
"""

from __future__ import annotations

import warnings

from .catalog import ENVIRONMENTS as _CATALOG

__all__ = [
    "ENVIRONMENTS",
    "GYMNASIUM_ENTRY_POINTS",
    "GYMNASIUM_VECTOR_ENTRY_POINTS",
    "GYMNASIUM_MODULE_PREFIX",
    "register_all",
    "register_gymnasium",
]

# PettingZoo id -> module providing parallel_env and env
ENVIRONMENTS = {e.pettingzoo_id: e.module for e in _CATALOG}
# Gymnasium id -> "module:function"
GYMNASIUM_ENTRY_POINTS = {g.id: g.entry_point for e in _CATALOG for g in e.gymnasium}
# Gymnasium id -> "module:function" of its batched vector env (make_vec's vector_entry_point)
GYMNASIUM_VECTOR_ENTRY_POINTS = {
    g.id: g.vector_entry_point for e in _CATALOG for g in e.gymnasium if g.vector_entry_point
}
# What makes the ids known in a fresh process without an import of soccerzoo.envs first
# (Gymnasium >= 1.0 loads no plugins): gymnasium.make(PREFIX + id) imports this module itself.
GYMNASIUM_MODULE_PREFIX = "soccerzoo.envs:"


def register_all() -> None:
    """Register every environment as ``parallel`` and ``aec`` (a no-op where PettingZoo has no registry)."""
    try:
        from pettingzoo import aec_registry, parallel_registry, register
    except ImportError:  # PettingZoo without a registry: importing SoccerZoo still works
        warnings.warn(
            "this PettingZoo has no environment registry; import the environment modules "
            "(soccerzoo.envs.vsss_v0, ...) directly",
            stacklevel=2,
        )
        return
    for env_id, module in ENVIRONMENTS.items():
        if env_id not in parallel_registry:
            register("parallel", env_id, entry_point=f"{module}:parallel_env")
        if env_id not in aec_registry:
            register("aec", env_id, entry_point=f"{module}:env")


def register_gymnasium() -> None:
    """Register the single-agent configurations in Gymnasium's registry (ids already there are left alone)."""
    import gymnasium

    for env_id, entry_point in GYMNASIUM_ENTRY_POINTS.items():
        if env_id not in gymnasium.registry:
            gymnasium.register(id=env_id, entry_point=entry_point,
                               vector_entry_point=GYMNASIUM_VECTOR_ENTRY_POINTS.get(env_id))  # fmt: skip
