"""The compiled engine: the same kernels as plain Python, on the CUDA simulator, and its generators."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from soccerzoo.envs.engine.rng import seeded_state, uniform

sys.path.insert(0, str(Path(__file__).parent))
import engine_episode  # noqa: E402

HERE = Path(__file__).parent


def run_elsewhere(tmp_path: Path, env: dict[str, str], *args: str) -> dict[str, np.ndarray]:
    out = tmp_path / "trace.npz"
    subprocess.run([sys.executable, str(HERE / "engine_episode.py"), str(out), *args], check=True,
                   env={**os.environ, **env}, timeout=600)  # fmt: skip
    with np.load(out) as data:
        return dict(data)


def assert_same_trace(a: dict[str, np.ndarray], b: dict[str, np.ndarray], atol: float) -> None:
    assert a.keys() == b.keys()
    np.testing.assert_array_equal(a["flags"], b["flags"])  # the same episodes end at the same steps
    for name in a:
        np.testing.assert_allclose(a[name], b[name], rtol=0, atol=atol, err_msg=name)


@pytest.fixture(scope="module")
def compiled() -> dict[str, np.ndarray]:
    return engine_episode.run()


def test_the_kernels_as_plain_python_give_the_compiled_result(tmp_path, compiled):
    """``NUMBA_DISABLE_JIT=1`` runs the very functions the compiler sees: jit-only behaviour
    (a typing quirk, an integer wrap, an uninitialised value) would show up as a difference."""
    plain = run_elsewhere(tmp_path, {"NUMBA_DISABLE_JIT": "1"})
    assert plain.pop("how").tolist() == [1, 0]
    assert compiled["flags"].any()  # episodes ended (and restarted) within the run
    assert_same_trace(compiled, plain, atol=1e-9)


def test_the_cuda_kernels_on_the_simulator_give_the_cpu_result(tmp_path, compiled):
    """The CUDA path (one thread per world) through Numba's CUDA simulator, on a short run."""
    # Numba 0.68 (what CI installs) ships the CUDA target and its simulator; later Numbas move
    # them to numba-cuda, which a CPU install does not pull in: then there is nothing to test.
    pytest.importorskip("numba.cuda", reason="this Numba has no CUDA target (pip install 'soccerzoo[cuda]')")
    simulated = run_elsewhere(tmp_path, {"NUMBA_ENABLE_CUDASIM": "1"}, "cuda")
    assert simulated.pop("how").tolist() == [0, 1]
    assert set(np.unique(compiled["touched"])) == {0.0, 1.0}  # touches of the ball, and their absence, compared
    assert_same_trace(compiled, simulated, atol=1e-9)


def test_a_world_draws_the_same_numbers_alone_or_in_a_batch():
    batch = seeded_state(7, 5)
    alone = seeded_state(7, 1, first_world=3)
    assert [uniform(batch, 3) for _ in range(50)] == [uniform(alone, 0) for _ in range(50)]
    assert batch[3, 2] == alone[0, 2] == 50  # the counter advanced once per draw


def test_the_generator_is_uniform_and_neighbouring_seeds_are_unrelated():
    rng = seeded_state(0, 2)
    a = np.array([uniform(rng, 0) for _ in range(20000)])
    b = np.array([uniform(rng, 1) for _ in range(20000)])
    assert ((a >= 0) & (a < 1)).all()
    assert abs(a.mean() - 0.5) < 0.01 and abs(a.var() - 1 / 12) < 0.005
    counts = np.histogram(a, bins=10, range=(0, 1))[0]
    assert counts.min() > 1800 and counts.max() < 2200  # 2000 expected per bin
    assert abs(np.corrcoef(a, b)[0, 1]) < 0.03  # seeds 0 and 1
