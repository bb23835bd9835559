"""Clients nobody here wrote, unmodified, on every environment.

TorchRL's ``PettingZooWrapper`` (rollouts of every raw ParallelEnv) and ``GymEnv``, Gymnasium's
``make_vec`` on every id (both its ``SyncVectorEnv`` and the batched vector entry point),
PettingZoo's ``state_test`` and ``max_cycles_test``, and Stable-Baselines3's ``SubprocVecEnv``
in a fresh process (each installed by the ``test`` extra). The infos contract they rely on is
checked directly too: numbers and fixed-shape arrays only, the same keys at reset and at every
step.
"""

from __future__ import annotations

import functools
import numbers
import subprocess
import sys
import types
import warnings

import gymnasium
import numpy as np
import pytest
from pettingzoo.test import max_cycles_test, state_test

from soccerzoo.envs import corner_kick_v0, full_match_v0, vsss_v0
from soccerzoo.envs.registration import GYMNASIUM_ENTRY_POINTS, GYMNASIUM_MODULE_PREFIX

SHORT_MATCH = {"half_time_s": 10.0}
SHORT_SETPLAY = {"control": "setplay", "half_time_s": 30.0}

# (name, constructor, whether it has action masks): every raw ParallelEnv configuration
PARALLEL_ENVS = [
    ("vsss", functools.partial(vsss_v0.parallel_env), False),
    ("vsss-two-teams", functools.partial(vsss_v0.parallel_env, controlled=("blue_0", "blue_1", "yellow_0")), False),
    ("corner_kick-macro", functools.partial(corner_kick_v0.parallel_env), False),
    ("corner_kick-continuous", functools.partial(corner_kick_v0.parallel_env, mode="continuous", shaping=1.0), False),
    ("full_match", functools.partial(full_match_v0.parallel_env, **SHORT_MATCH), True),
    (
        "full_match-continuous",
        functools.partial(full_match_v0.parallel_env, controlled="all", action_type="continuous", **SHORT_MATCH),
        False,
    ),
    ("setplay", functools.partial(full_match_v0.parallel_env, **SHORT_SETPLAY), True),
]
IDS = [name for name, _, _ in PARALLEL_ENVS]


def _is_numeric(value) -> bool:
    if isinstance(value, (bool, np.bool_, numbers.Real)):
        return True
    return isinstance(value, np.ndarray) and (np.issubdtype(value.dtype, np.number) or value.dtype == bool)


def _sample(env, agent, infos):
    mask = infos[agent].get("action_mask")
    if mask is not None and not np.any(mask):
        return 0  # a selector with no decision: its action is unused
    return env.action_space(agent).sample(mask=mask) if mask is not None else env.action_space(agent).sample()


@pytest.mark.parametrize("name, make, masked", PARALLEL_ENVS, ids=IDS)
def test_infos_are_numbers_with_the_same_keys_at_reset_and_every_step(name, make, masked):
    env = make()
    obs, infos = env.reset(seed=0)
    keys = {a: set(info) for a, info in infos.items()}
    shapes = {a: {k: np.shape(v) for k, v in info.items()} for a, info in infos.items()}
    steps = 0
    while env.agents and steps < 300:
        for agent, info in infos.items():
            bad = {k: type(v).__name__ for k, v in info.items() if not _is_numeric(v)}
            assert not bad, f"{name}: infos[{agent!r}] holds non-numbers {bad}"
            assert set(info) == keys[agent], f"{name}: infos[{agent!r}] keys changed at step {steps}"
            assert {k: np.shape(v) for k, v in info.items()} == shapes[agent]
        obs, rewards, terms, truncs, infos = env.step({a: _sample(env, a, infos) for a in env.agents})
        steps += 1
    assert set(env.details) >= set(infos)  # the rich details of the same agents
    env.close()


@pytest.mark.parametrize("name, make, masked", PARALLEL_ENVS, ids=IDS)
def test_torchrl_pettingzoo_wrapper_rolls_out(name, make, masked):
    from torchrl.envs.libs.pettingzoo import PettingZooWrapper

    raw = make()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # TorchRL: "tested with PettingZoo 1.24.3"
        env = PettingZooWrapper(env=raw, use_mask=masked, return_state=True)
    td = env.rollout(6, break_when_any_done=True)
    assert td.batch_size[0] >= 1
    group = next(iter(env.group_map))
    assert ("next", group, "reward") in td.keys(True, True)
    assert ("next", "state") in td.keys(True, True)
    if masked:
        assert (group, "action_mask") in td.keys(True, True)
    info_keys = {k[-1] for k in td.keys(True, True) if len(k) == 3 and k[1] == "info"}
    assert info_keys, "the infos reach the tensordict"
    env.close()


@pytest.mark.parametrize("env_id", sorted(GYMNASIUM_ENTRY_POINTS))
def test_torchrl_gym_env_rolls_out(env_id):
    from torchrl.envs import GymEnv

    kwargs = SHORT_MATCH if "VSSS" not in env_id else {}
    env = GymEnv(env_id, **kwargs)  # TorchRL first tries frameskip: our TypeError must say so its way
    td = env.rollout(5)
    assert td.batch_size[0] >= 1 and ("next", "reward") in td.keys(True, True)
    env.close()


@pytest.mark.parametrize("env_id", sorted(GYMNASIUM_ENTRY_POINTS))
def test_gymnasium_make_vec_sync_on_every_id(env_id):
    kwargs = SHORT_MATCH if "VSSS" not in env_id else {}
    envs = gymnasium.make_vec(env_id, num_envs=2, vectorization_mode="sync", **kwargs)
    obs, info = envs.reset(seed=0)
    assert obs.shape == (2, *envs.single_observation_space.shape)
    for _ in range(5):
        if "action_mask" in info:
            actions = np.array([np.flatnonzero(m)[0] if np.any(m) else 0 for m in info["action_mask"]])
        else:
            actions = envs.action_space.sample()
        obs, rewards, terminated, truncated, info = envs.step(actions)
    assert rewards.shape == (2,) and terminated.shape == (2,)
    envs.close()


@pytest.mark.parametrize("env_id", ["soccerzoo/VSSSAttacker-v0", "soccerzoo/FullMatchPlayer-v0"])
def test_gymnasium_make_vec_gives_the_batched_simulator(env_id):
    from soccerzoo.envs.gymnasium_vector import BatchedVectorEnv

    kwargs = SHORT_MATCH if "Full" in env_id else {"max_cycles": 20}
    envs = gymnasium.make_vec(env_id, num_envs=3, vectorization_mode="vector_entry_point", **kwargs)
    assert isinstance(envs, BatchedVectorEnv) and envs.metadata["autoreset_mode"].value == "SameStep"
    obs, info = envs.reset(seed=0)
    assert obs.shape == (3, *envs.single_observation_space.shape) and obs in envs.observation_space
    ended = np.zeros(3, bool)
    for _ in range(25):
        if "action_mask" in info:
            actions = np.array([np.flatnonzero(m)[0] for m in info["action_mask"]])
        else:
            actions = envs.action_space.sample()
        obs, rewards, terminated, truncated, info = envs.step(actions)
        assert rewards.shape == (3,) and terminated.dtype == bool and obs in envs.observation_space
        done = terminated | truncated
        np.testing.assert_array_equal(info["_final_obs"], done)
        ended |= done
    if "VSSS" in env_id:
        assert ended.all()  # max_cycles=20: every world was truncated and reset in the same step
    with pytest.raises(ValueError, match="shape"):
        envs.step(np.zeros((2, *envs.single_action_space.shape)))
    envs.close()


@pytest.mark.parametrize("name, make, masked", PARALLEL_ENVS, ids=IDS)
def test_pettingzoo_state_test(name, make, masked):
    from pettingzoo.utils.conversions import parallel_to_aec

    state_test(parallel_to_aec(make()), make(), num_cycles=5)


@pytest.mark.parametrize(
    "name, module",
    [
        ("vsss", vsss_v0),
        ("corner_kick-continuous", types.SimpleNamespace(
            parallel_env=functools.partial(corner_kick_v0.parallel_env, mode="continuous"),
            env=functools.partial(corner_kick_v0.env, mode="continuous"))),
        ("full_match", full_match_v0),
        ("setplay", types.SimpleNamespace(
            parallel_env=functools.partial(full_match_v0.parallel_env, control="setplay", half_time_s=120.0),
            env=functools.partial(full_match_v0.env, control="setplay", half_time_s=120.0))),
    ],
)  # fmt: skip
def test_pettingzoo_max_cycles_test(name, module):
    max_cycles_test(module)


def test_max_cycles_through_pettingzoo_make():
    import pettingzoo

    import soccerzoo.envs  # noqa: F401 (registers the ids)

    for env_id in ("soccerzoo/corner-kick-v0", "soccerzoo/full-match-v0", "soccerzoo/vsss-v0"):
        env = pettingzoo.make("parallel", env_id, max_cycles=3)
        env.reset(seed=0)
        steps = 0
        while env.agents:
            env.step({a: env.action_space(a).sample() for a in env.agents})
            steps += 1
        assert steps <= 3
        env.close()


def test_sb3_subprocvecenv_in_a_fresh_process():
    code = f"""
import numpy as np
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.vec_env import SubprocVecEnv

if __name__ == "__main__":
    venv = make_vec_env({GYMNASIUM_MODULE_PREFIX + "soccerzoo/VSSSAttacker-v0"!r}, n_envs=2, seed=0,
                        vec_env_cls=SubprocVecEnv, vec_env_kwargs={{"start_method": "spawn"}})
    obs = venv.reset()
    for _ in range(5):
        obs, rewards, dones, infos = venv.step(np.zeros((2, 2), np.float32))
    venv.close()
    print("ok", obs.shape)
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
    assert "ok (2, 21)" in out.stdout
