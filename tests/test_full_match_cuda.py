"""The full match's CUDA path: the kernels of ``envs/full_match/cuda.py`` on Numba's CUDA
simulator give the CPU kernels' trajectory, and on a GPU (where there is one) the batched env.

The simulator runs in a subprocess (``NUMBA_ENABLE_CUDASIM=1`` is read when Numba is imported,
and would turn every CUDA test of this process into a simulated one): this file is also the
script it runs,

    python tests/test_full_match_cuda.py OUT.npz [cpu|cuda|hooks]

writing every output of a short run (or, for ``hooks``, how a GPU simulation refuses intent
hooks) to an ``.npz`` file. The simulator runs each thread as Python: the runs are small.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from soccerzoo.envs.full_match.config import FullMatchConfig
from soccerzoo.envs.full_match.simulation import FullMatchSimulation

HERE = Path(__file__)
AGENTS = ("left_9", "left_0", "right_4")
WORLDS = 3
STEPS = 13  # half_time_s=1 and 10 cycles a step: a match ends at step 10 (a world restarted by hand, later)
RESTART_AT = 3  # world 1 starts a new match by hand before this step


def host(x: Any) -> np.ndarray:
    return np.array(x.detach().cpu().numpy() if hasattr(x, "detach") else x, copy=True)


def _run_discrete(device: str) -> dict[str, np.ndarray]:
    """Skills, automatic restarts, a world restarted by hand, the ball trace and every view."""
    cfg = FullMatchConfig(controlled=AGENTS, half_time_s=1.0, cycles_per_step=10, shaping=0.5)
    sim = FullMatchSimulation(cfg, WORLDS, autoreset=True, trace_every=5, trace_capacity=12, device=device)
    sim.seed(11)
    trace = {"reset": host(sim.reset()), "reset_masks": host(sim.last_masks)}
    actions = np.random.default_rng(0).integers(0, 16, (STEPS, WORLDS, len(AGENTS)))
    fields = ("obs", "final_obs", "reward", "scored", "done", "events", "masks", "final")
    steps: dict[str, list[np.ndarray]] = {name: [] for name in (*fields, "goal", "ball_progress")}
    for t in range(STEPS):
        if t == RESTART_AT:
            trace["restart"] = host(sim.reset(np.array([1])))
        res = sim.step(actions[t])
        for name in fields:
            steps[name].append(host(getattr(res, name)))
        for name, values in res.terms.items():
            steps[name].append(host(values))
    trace.update({f"step_{name}": np.stack(values) for name, values in steps.items()})
    for name in FullMatchSimulation.ARRAYS:
        trace[f"world_{name}"] = host(getattr(sim, name))
    trace["global_state"] = host(sim.global_state())
    trace["observe"] = host(sim.observe())
    trace["masks_now"] = host(sim.masks())
    trace["cycle"] = np.array(sim.cycle)
    trace["state_x"] = host(sim.state.x)
    for w in range(WORLDS):
        trace[f"ball_trace_{w}"] = sim.ball_trace(w)
        trace[f"statistics_{w}"] = np.array(json.dumps(sim.statistics(w), sort_keys=True))
        world = sim.state.world(w)
        trace[f"world_view_{w}"] = np.concatenate([np.ravel(world[k]) for k in sorted(world) if k != "events"])
    sim.state.bx = 1.25  # writes go through to the world arrays, on the device too
    trace["ball_written"] = host(sim.ball)
    return trace


def _run_continuous(device: str) -> dict[str, np.ndarray]:
    """Continuous commands, no automatic restarts."""
    cfg = FullMatchConfig(controlled=AGENTS[:2], action_type="continuous", half_time_s=1.0, cycles_per_step=5)
    sim = FullMatchSimulation(cfg, 2, device=device)
    sim.seed(5)
    trace = {"reset": host(sim.reset())}
    actions = np.random.default_rng(1).uniform(-1.0, 1.0, (4, 2, 2, 6))
    for t in range(len(actions)):
        res = sim.step(actions[t])
        trace[f"obs_{t}"] = host(res.obs)
        trace[f"reward_{t}"] = host(res.reward)
        assert res.final_obs is None and res.masks is None
    trace["players"] = host(sim.players)
    return trace


def run(device: str = "cpu") -> dict[str, np.ndarray]:
    """Every output of the two short runs on ``device``."""
    out = {f"discrete_{k}": v for k, v in _run_discrete(device).items()}
    out.update({f"continuous_{k}": v for k, v in _run_continuous(device).items()})
    return out


def hooks() -> dict[str, np.ndarray]:
    """How a GPU simulation refuses intent hooks: the messages of registering one and of
    ``advance_cycle``, and that nothing was registered."""
    cfg = FullMatchConfig(controlled=AGENTS, half_time_s=1.0)
    sim = FullMatchSimulation(cfg, 2, device="cuda")
    sim.seed(0)
    sim.reset()
    messages = []
    for attempt in (lambda: sim.intent_hooks.append(lambda s: None), sim.advance_cycle):
        try:
            attempt()
        except ValueError as err:
            messages.append(str(err))
        else:
            messages.append("")
    return {"messages": np.array(messages), "registered": np.array(len(sim.intent_hooks))}


def _forbid_cpu_loops() -> None:
    """Make the CPU loops fail: a run on the CUDA path must not reach them."""
    from soccerzoo.envs.full_match import cycle, simulation

    def forbidden(*args: Any) -> None:
        raise AssertionError("a CUDA simulation called a CPU loop")

    for name in ("step_range", "step_parallel", "start_range", "start_parallel", "views_range", "decide_range",
                 "move_range"):  # fmt: skip
        setattr(cycle, name, forbidden)
    simulation.global_state = forbidden


def run_simulated(tmp_path: Path, mode: str) -> dict[str, np.ndarray]:
    out = tmp_path / f"{mode}.npz"
    subprocess.run([sys.executable, str(HERE), str(out), mode], check=True, timeout=300,
                   env={**os.environ, "NUMBA_ENABLE_CUDASIM": "1"})  # fmt: skip
    with np.load(out) as data:
        return dict(data)


@pytest.fixture(scope="module")
def compiled() -> dict[str, np.ndarray]:
    return run("cpu")


def test_the_cuda_kernels_on_the_simulator_give_the_cpu_trajectory(tmp_path, compiled):
    """3 matches of skills and 2 of continuous commands, one thread per world on the simulator:
    the outputs of every step (automatic restarts and a restart by hand included), the world
    arrays, views, statistics and ball traces are the compiled CPU kernels' own."""
    # Numba 0.68 ships the CUDA target and its simulator; later Numbas move them to numba-cuda
    pytest.importorskip("numba.cuda", reason="this Numba has no CUDA target (pip install 'soccerzoo[cuda]')")
    simulated = run_simulated(tmp_path, "cuda")
    assert simulated.pop("how").tolist() == [1, 1]  # the simulator ran, and no CPU loop did
    assert compiled["discrete_step_done"].sum(axis=0).tolist() == [1, 0, 1]  # world 1 was restarted by hand
    assert compiled["discrete_step_events"].any() and (compiled["discrete_step_final"] != 0).any()
    assert compiled.keys() == simulated.keys()
    for name, expected in compiled.items():
        if expected.dtype.kind in "fi":
            np.testing.assert_allclose(simulated[name], expected, rtol=0, atol=1e-9, err_msg=name)
        else:
            np.testing.assert_array_equal(simulated[name], expected, err_msg=name)


def test_a_gpu_simulation_refuses_intent_hooks_saying_why(tmp_path):
    pytest.importorskip("numba.cuda", reason="this Numba has no CUDA target (pip install 'soccerzoo[cuda]')")
    result = run_simulated(tmp_path, "hooks")
    for message in result["messages"].tolist():
        assert "intent hooks" in message and "CPU" in message and "'cuda'" in message
    assert int(result["registered"]) == 0


def _torch_cuda() -> bool:
    try:
        import torch
    except ImportError:
        return False
    return torch.cuda.is_available()


@pytest.mark.skipif(_torch_cuda(), reason="this machine has a CUDA GPU: cuda is a valid device here")
def test_the_batched_env_on_cuda_without_a_gpu_is_refused_naming_the_device():
    pytest.importorskip("torch")
    from soccerzoo.envs import full_match_v0

    with pytest.raises(ValueError, match="'cuda' needs a CUDA GPU"):
        full_match_v0.batched_env(2, device="cuda", controlled=AGENTS)


def test_the_batched_env_refuses_a_device_the_kernels_do_not_run_on():
    pytest.importorskip("torch")
    from soccerzoo.envs import full_match_v0

    with pytest.raises(ValueError, match="full_match_v0 batched_env runs on a 'cpu' or 'cuda' device, not meta"):
        full_match_v0.batched_env(2, device="meta", controlled=AGENTS)


@pytest.mark.skipif(not _torch_cuda(), reason="needs a CUDA GPU")
def test_the_batched_env_runs_on_cuda_and_follows_the_cpu():
    """On a GPU the batched env's tensors stay on it, and its first steps follow the CPU's (to
    float tolerance: the GPU's maths library and fused multiply-adds may round differently)."""
    import torch

    from soccerzoo.envs import full_match_v0

    args = {"controlled": AGENTS, "half_time_s": 1.0, "cycles_per_step": 2, "shaping": 0.5}
    gpu = full_match_v0.batched_env(8, device="cuda", **args)
    cpu = full_match_v0.batched_env(8, **args)
    obs_g, _ = gpu.reset(seed=3)
    obs_c, _ = cpu.reset(seed=3)
    assert obs_g.device.type == "cuda"
    np.testing.assert_allclose(obs_g.cpu().numpy(), obs_c.numpy(), atol=1e-5)
    actions = torch.as_tensor(np.random.default_rng(2).integers(0, 16, (3, 8, len(AGENTS))))
    for t in range(3):
        obs_g, rew_g, term_g, trunc_g, info_g = gpu.step(actions[t].cuda())
        obs_c, rew_c, *_ = cpu.step(actions[t])
        assert {x.device.type for x in (obs_g, rew_g, term_g, trunc_g, info_g["action_mask"])} == {"cuda"}
        np.testing.assert_allclose(obs_g.cpu().numpy(), obs_c.numpy(), atol=1e-4)
        np.testing.assert_allclose(rew_g.cpu().numpy(), rew_c.numpy(), atol=1e-5)
    assert gpu.state().device.type == "cuda" and gpu.action_mask().device.type == "cuda"
    assert gpu.statistics(0)["time"] == pytest.approx(cpu.statistics(0)["time"])
    assert gpu.render(0).shape == cpu.render(0).shape
    with pytest.raises(ValueError, match="intent hooks"):
        gpu.simulation.intent_hooks.append(lambda sim: None)
    saved = gpu.state_dict()
    gpu.step(actions[0].cuda())
    gpu.load_state_dict(saved)


if __name__ == "__main__":
    import numba

    mode = sys.argv[2] if len(sys.argv) > 2 else "cpu"
    if mode == "hooks":
        result = hooks()
    else:
        if mode != "cpu":
            _forbid_cpu_loops()
        result = run(mode)
        result["how"] = np.array([numba.config.ENABLE_CUDASIM, int(mode != "cpu")])  # CPU loops forbidden
    np.savez(sys.argv[1], **result)
