"""Registration of SoccerZoo's environments in PettingZoo's registry (``pettingzoo.make``)."""

from __future__ import annotations

import warnings

__all__ = ["ENVIRONMENTS", "register_all"]

# id -> module (relative to soccerzoo.envs) providing parallel_env and env
ENVIRONMENTS = {
    "soccerzoo/vsss-v0": "soccerzoo.envs.vsss_v0",
    "soccerzoo/corner-kick-v0": "soccerzoo.envs.corner_kick_v0",
    "soccerzoo/full-match-v0": "soccerzoo.envs.full_match_v0",
}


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
