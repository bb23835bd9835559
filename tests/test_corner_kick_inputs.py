"""corner_kick_v0: bad input gives clear errors and leaves no trace; same seed, same episode."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from soccerzoo.envs import corner_kick_v0
from soccerzoo.envs.engine.skills import PlayerSpec

GOOD = {"crosser": np.zeros(2, dtype=np.float32), "kicker": np.zeros(5, dtype=np.float32)}


def summary(env, _step=None):
    """The kicker's episode record after ``env.step(...)`` (passed as ``_step``, so that the step
    runs first), from ``env.details``: the infos keep numbers only."""
    info = env.details["kicker"]
    return json.dumps({k: info[k] for k in ("outcome", "time", "cross", "ball", "kicks", "events")}, sort_keys=True)


@pytest.mark.parametrize(
    "actions, message",
    [
        ({"crosser": np.zeros(3), "kicker": np.zeros(5)}, r"'crosser' has shape \(3,\), expected \(2,\)"),
        ({"crosser": np.zeros(2), "kicker": np.zeros((5, 1))}, r"'kicker' has shape \(5, 1\)"),
        ({"crosser": [np.nan, 0.0], "kicker": np.zeros(5)}, r"'crosser' contains NaN or infinite"),
        ({"crosser": np.zeros(2), "kicker": [0, 0, np.inf, 0, 0]}, r"'kicker' contains NaN or infinite"),
        ({"crosser": np.zeros(2)}, r"no action given for agents \['kicker'\]"),
        ({**GOOD, "goalkeeper": np.zeros(5)}, r"unknown or finished agents \['goalkeeper'\]"),
        ({"crosser": "left", "kicker": np.zeros(5)}, r"'crosser' is not numeric"),
        ([np.zeros(2), np.zeros(5)], r"must be a dict"),
    ],
)
def test_bad_actions_raise_and_leave_the_episode_intact(actions, message):
    env = corner_kick_v0.parallel_env()
    env.reset(seed=4)
    with pytest.raises(ValueError, match=message):
        env.step(actions)
    after_error = summary(env, env.step(GOOD))
    fresh = corner_kick_v0.parallel_env()
    fresh.reset(seed=4)
    assert after_error == summary(fresh, fresh.step(GOOD))


def test_out_of_range_actions_are_clipped():
    a, b = corner_kick_v0.parallel_env(), corner_kick_v0.parallel_env()
    a.reset(seed=1)
    b.reset(seed=1)
    wild = {"crosser": np.array([7.0, -3.0]), "kicker": np.array([2.0, -9.0, 1.5, 4.0, -4.0])}
    clipped = {a_: np.clip(v, -1, 1) for a_, v in wild.items()}
    assert summary(a, a.step(wild)) == summary(b, b.step(clipped))


def test_step_after_the_end_or_before_reset_raises():
    env = corner_kick_v0.parallel_env()
    with pytest.raises(RuntimeError, match="reset"):
        env.step(GOOD)
    env.reset(seed=0)
    env.step(GOOD)
    with pytest.raises(RuntimeError, match="finished episode"):
        env.step(GOOD)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"mode": "turbo"}, r"mode must be one of \['macro', 'continuous'\]"),
        ({"finish": "header"}, r"finish must be one of"),
        ({"n_defenders": 5}, r"n_defenders must be an integer in 0..4"),
        ({"n_defenders": 1.5}, r"n_defenders"),
        ({"n_defenders": 2.0}, r"n_defenders must be an integer in 0..4, got 2.0"),
        ({"side": True}, r"side must be one of \[None, 1, -1\], got True"),
        ({"side": 1.0}, r"side must be one of"),
        ({"physics_substeps": 1}, r"physics_substeps must be an integer in 2..16"),
        ({"physics_substeps": 2.0}, r"physics_substeps must be an integer in 2..16"),
        ({"goalkeeper": 1}, r"goalkeeper must be True or False"),
        ({"difficulty": 1.5}, r"difficulty must lie in \[0, 1\]"),
        ({"difficulty": float("nan")}, r"difficulty must be finite"),
        ({"side": 0}, r"side must be one of \[None, 1, -1\]"),
        ({"post_reward": -1}, r"post_reward \(K\) must not be negative"),
        ({"max_time": 0}, r"max_time must be positive"),
        ({"physics_substeps": 0}, r"physics_substeps must be an integer in 2..16"),
        ({"shaping": 1.0}, r"shaping applies to mode='continuous' only"),
        ({"player": "nao"}, r"player must be a PlayerSpec"),
        ({"pitch": None}, r"pitch must be a Pitch"),
        ({"render_mode": "video"}, r"render_mode must be one of"),
    ],
)
def test_bad_parameters_raise_value_error(kwargs, message):
    with pytest.raises(ValueError, match=message):
        corner_kick_v0.parallel_env(**kwargs)


def test_a_failed_reset_changes_nothing():
    a, b = corner_kick_v0.parallel_env(), corner_kick_v0.parallel_env()
    a.reset(seed=1)
    b.reset(seed=1)
    with pytest.raises(ValueError, match="side must be one of"):
        a.reset(seed=4, options={"side": 2})
    assert summary(a, a.step(GOOD)) == summary(b, b.step(GOOD))  # the live episode is untouched
    a.reset()
    b.reset()  # and the next unseeded episodes still come from seed 1's stream
    assert summary(a, a.step(GOOD)) == summary(b, b.step(GOOD))


def test_state_before_reset_and_reset_after_close_raise_clearly():
    env = corner_kick_v0.parallel_env()
    with pytest.raises(RuntimeError, match="before reset"):
        env.state()
    env.close()
    with pytest.raises(RuntimeError, match="closed"):
        env.reset(seed=0)


def test_huge_finite_actions_are_clipped_not_rejected():
    a, b = corner_kick_v0.parallel_env(), corner_kick_v0.parallel_env()
    a.reset(seed=2)
    b.reset(seed=2)
    huge = {"crosser": np.array([1e300, -1e300]), "kicker": np.array([1e39, 0, 0, -1e39, 0])}
    clipped = {"crosser": np.array([1.0, -1.0]), "kicker": np.array([1.0, 0, 0, -1.0, 0])}
    assert summary(a, a.step(huge)) == summary(b, b.step(clipped))


def test_bad_specs_and_unknown_arguments():
    with pytest.raises(ValueError, match=r"PlayerSpec.run_speed must be positive"):
        PlayerSpec(run_speed=-1.0)
    with pytest.raises(TypeError, match=r"unexpected keyword argument 'defenders'"):
        corner_kick_v0.parallel_env(defenders=2)
    env = corner_kick_v0.parallel_env()
    with pytest.raises(ValueError, match=r"side must be one of"):
        env.reset(seed=0, options={"side": 2})


def episodes(env, seeds, policy_seed=0):
    rng = np.random.default_rng(policy_seed)
    out = []
    for seed in seeds:
        obs, _ = env.reset(seed=seed)
        acts = corner_kick_v0.random_actions(env, rng)
        o, r, *_, infos = env.step(acts)
        out.append((summary(env), {a: v.tolist() for a, v in o.items()}, r))
    return out


def test_same_seed_same_episode_whatever_came_before():
    env_a = corner_kick_v0.parallel_env(goalkeeper=True, n_defenders=2)
    env_b = corner_kick_v0.parallel_env(goalkeeper=True, n_defenders=2)
    first = episodes(env_a, range(25))
    assert first == episodes(env_b, range(25))
    # replaying one seed after a different history gives the same episode (no solver state carries over)
    episodes(env_b, [99, 98])
    rng = np.random.default_rng(0)
    for _ in range(10):
        corner_kick_v0.random_actions(env_b, rng)
    assert episodes(env_b, [0]) == first[:1]
    outcomes = {json.loads(s)["outcome"] for s, _, _ in first}
    assert len(outcomes) >= 3  # the check covers varied episodes, not one repeated outcome


def chase_ball(obs, rng):
    """Walk at the ball and kick it when close, with noise (from the observation alone)."""
    x, y, c, s = obs[0] * 15, obs[1] * 10, obs[2], obs[3]
    bx, by = obs[16] * 15, obs[17] * 10
    off = np.arctan2(by - y, bx - x) - np.arctan2(s, c)
    off = np.arctan2(np.sin(off), np.cos(off))
    near = np.hypot(bx - x, by - y) < 0.35
    action = np.array([0.6, 0.0, np.clip(2 * off, -1, 1), 0.0, 0.8 if near else -1.0])
    return np.clip(action + rng.normal(0, 0.2, 5), -1, 1)


def continuous_trace(steps=600):
    env = corner_kick_v0.parallel_env(mode="continuous", goalkeeper=True, n_defenders=1, max_time=4.0)
    rng = np.random.default_rng(3)
    obs, _ = env.reset(seed=11)
    trace = []
    for _ in range(steps):
        if not env.agents:
            obs, _ = env.reset()
        acts = {a: chase_ball(obs[a], rng) for a in env.agents}
        obs, r, te, tr, _ = env.step(acts)
        o = obs
        trace.append(np.concatenate([o["crosser"], o["kicker"], [r["crosser"], r["kicker"]]]))
    return np.array(trace)


def test_continuous_mode_is_deterministic_over_many_steps():
    a, b = continuous_trace(), continuous_trace()
    assert np.array_equal(a, b)
    assert np.ptp(a[:, 16]) > 0  # the ball moved (x column of the ball block)


def test_same_seed_same_episode_across_processes():
    code = (
        "import json, numpy as np\n"
        "from soccerzoo.envs import corner_kick_v0\n"
        "env = corner_kick_v0.parallel_env(goalkeeper=True)\n"
        "rng = np.random.default_rng(0)\n"
        "out = []\n"
        "for seed in range(8):\n"
        "    env.reset(seed=seed)\n"
        "    env.step(corner_kick_v0.random_actions(env, rng))\n"
        "    out.append(env.details['kicker']['ball']['final'])\n"
        "print(json.dumps(out))\n"
    )
    runs = [subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True).stdout
            for _ in range(2)]  # fmt: skip
    env = corner_kick_v0.parallel_env(goalkeeper=True)
    rng = np.random.default_rng(0)
    here = []
    for seed in range(8):
        env.reset(seed=seed)
        env.step(corner_kick_v0.random_actions(env, rng))
        here.append(list(env.details["kicker"]["ball"]["final"]))
    assert json.loads(runs[0]) == json.loads(runs[1]) == here
