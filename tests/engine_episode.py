"""A short VSSS run on the engine, written to an .npz file: the reference that the tests of
tests/test_engine.py compare across ways of running the same kernels.

    python tests/engine_episode.py OUT.npz [cpu|cuda]

run under ``NUMBA_DISABLE_JIT=1`` (the kernels as plain Python) or ``NUMBA_ENABLE_CUDASIM=1``
(the CUDA kernels on Numba's simulator) by the tests.
"""

from __future__ import annotations

import sys

import numpy as np

from soccerzoo.envs.vsss import kernels as K
from soccerzoo.envs.vsss.config import VSSSConfig
from soccerzoo.envs.vsss.simulation import VSSSSimulation

WORLDS = 4
STEPS = 40
AGENTS = ("blue_0", "yellow_1", "yellow_2")


def chase(obs: np.ndarray, noise: np.ndarray) -> np.ndarray:
    """Wheels that turn each agent toward the ball (egocentric bearing ``obs[..., 1]``, over pi)
    while driving forward, plus ``noise``: agents that touch the ball, some of the time."""
    turn = np.clip(3.0 * obs[..., 1], -1.0, 1.0)
    return np.clip(np.stack([0.6 - turn, 0.6 + turn], axis=-1) + noise, -1.0, 1.0).astype(np.float32)


def run(device: str = "cpu") -> dict[str, np.ndarray]:
    """Every output of ``STEPS`` steps of ``WORLDS`` worlds (episodes of 25 steps restart on their
    own), the agents chasing the ball: ``touched`` is the step's ``O_TOUCHED`` column."""
    cfg = VSSSConfig(controlled=AGENTS, difficulty=1.0, max_cycles=25)
    sim = VSSSSimulation(cfg, WORLDS, autoreset=True, device=device)
    sim.seed(123)
    obs = np.asarray(sim.reset())
    trace = {"reset": obs}
    noise = np.random.default_rng(0).uniform(-0.4, 0.4, (STEPS, WORLDS, len(AGENTS), 2))
    outs, flags = [], []
    for t in range(STEPS):
        out, flag, _ = sim.step_arrays(chase(obs, noise[t]))
        out = np.asarray(out)
        obs = out[..., : sim.observation_size]
        outs.append(out)
        flags.append(np.asarray(flag))
    trace["out"] = np.stack(outs)
    trace["flags"] = np.stack(flags)
    trace["touched"] = trace["out"][..., int(sim.ip[K.I_REWARD_COLUMN]) + K.O_TOUCHED]
    trace["robots"] = np.asarray(sim.robots)
    trace["state"] = np.asarray(sim.global_state())
    return trace


if __name__ == "__main__":
    import numba

    trace = run(sys.argv[2] if len(sys.argv) > 2 else "cpu")
    # how it ran: the tests check that the variable they set took effect
    trace["how"] = np.array([numba.config.DISABLE_JIT, numba.config.ENABLE_CUDASIM])
    np.savez(sys.argv[1], **trace)
