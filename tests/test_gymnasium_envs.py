"""The single-agent Gymnasium environments (soccerzoo.envs.gymnasium_envs) and their registration."""

from __future__ import annotations

import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from soccerzoo.envs import full_match_v0, vsss_v0
from soccerzoo.envs.gymnasium_envs import GYMNASIUM_IDS, SingleAgentEnv, register_gymnasium

VSSS = "soccerzoo/VSSSAttacker-v0"
PLAYER = "soccerzoo/FullMatchPlayer-v0"
SETPLAY = "soccerzoo/SetplaySelection-v0"
SHORT_MATCH = {"half_time_s": 30.0}  # set-play selection: a short match keeps a step under a few seconds


def test_ids_are_registered():
    assert GYMNASIUM_IDS == (VSSS, PLAYER, SETPLAY)
    for env_id in GYMNASIUM_IDS:
        spec = gymnasium.spec(env_id)
        assert spec.entry_point.startswith("soccerzoo.envs.gymnasium_envs:make_")
        assert spec.max_episode_steps is None  # the environments end their episodes themselves


def test_register_gymnasium_is_idempotent():
    before = {env_id: gymnasium.registry[env_id] for env_id in GYMNASIUM_IDS}
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # Gymnasium warns when an id is registered again
        register_gymnasium()
        register_gymnasium()
    assert all(gymnasium.registry[env_id] is spec for env_id, spec in before.items())


@pytest.mark.parametrize(
    ("env_id", "kwargs", "obs_shape", "action_space"),
    [
        (VSSS, {}, (21,), gymnasium.spaces.Box(-1.0, 1.0, (2,), np.float32)),
        (VSSS, {"obs": "rsoccer"}, (40,), gymnasium.spaces.Box(-1.0, 1.0, (2,), np.float32)),
        (PLAYER, {}, (66,), gymnasium.spaces.Discrete(16)),
        (PLAYER, {"action_type": "continuous", "k_nearest": 2}, (54,), gymnasium.spaces.Box(-1, 1, (6,), np.float32)),
    ],
)
def test_make_spaces_and_check_env(env_id, kwargs, obs_shape, action_space):
    env = gymnasium.make(env_id, **kwargs)
    assert env.observation_space.shape == obs_shape
    assert env.action_space == action_space
    with warnings.catch_warnings():
        warnings.filterwarnings("error", category=UserWarning)  # the checker's complaints are warnings
        check_env(env.unwrapped)  # also makes it with render_mode "human" and "rgb_array"
        env.reset(seed=3)  # the passive checker of gymnasium.make's wrappers
        for _ in range(3):
            env.step(env.action_space.sample())
    env.close()


def test_make_defaults():
    vsss = gymnasium.make(VSSS).unwrapped
    assert vsss.agent == "blue_0"
    assert isinstance(vsss.unwrapped_parallel, vsss_v0.VSSSParallelEnv)
    assert vsss.difficulty == 1.0
    assert vsss.metadata["render_fps"] == 40
    player = gymnasium.make(PLAYER, opponent="weak").unwrapped
    assert player.agent == "left_9"  # the centre forward
    assert player.unwrapped_parallel.config.opponent == "weak"
    assert gymnasium.make(PLAYER, controlled="right_10").unwrapped.agent == "right_10"


def test_vsss_truncates_itself_without_time_limit():
    env = gymnasium.make(VSSS, max_cycles=5, difficulty=0.0)
    env.reset(seed=0)
    ends = [env.step(np.zeros(2, np.float32))[2:4] for _ in range(5)]
    assert ends[-1] == (False, True) and all(e == (False, False) for e in ends[:-1])


def _rollout(step, reset, steps: int, seed: int) -> list:
    """(obs, reward, terminated, truncated) over ``steps`` steps of fixed random actions, resetting at episode ends."""
    actions = np.random.default_rng(seed).uniform(-1, 1, (steps, 2)).astype(np.float32)
    out = [(reset(seed), 0.0, False, False)]
    for a in actions:
        obs, reward, terminated, truncated = step(a)
        out.append((obs, reward, terminated, truncated))
        if terminated or truncated:
            out.append((reset(None), 0.0, False, False))
    return out


def _same(a: list, b: list) -> None:
    assert len(a) == len(b)
    for (oa, ra, ta, ua), (ob, rb, tb, ub) in zip(a, b):
        assert oa.dtype == ob.dtype and np.array_equal(oa, ob)
        assert ra == rb and ta == tb and ua == ub


def test_vsss_same_seed_same_trajectory_as_pettingzoo():
    def gym_rollout(env):
        return _rollout(lambda a: env.step(a)[:4], lambda s: env.reset(seed=s)[0], 200, seed=7)

    first = gym_rollout(gymnasium.make(VSSS, max_cycles=150))
    again = gym_rollout(gymnasium.make(VSSS, max_cycles=150))
    _same(first, again)

    par = vsss_v0.parallel_env(controlled=("blue_0",), max_cycles=150)

    def par_step(a):
        obs, rew, term, trunc, _ = par.step({"blue_0": a})
        return obs["blue_0"], rew["blue_0"], term["blue_0"], trunc["blue_0"]

    _same(first, _rollout(par_step, lambda s: par.reset(seed=s)[0]["blue_0"], 200, seed=7))
    assert any(t or u for _, _, t, u in first)  # the episode end and the reset without a seed are covered


def test_set_difficulty_is_forwarded():
    env = gymnasium.make(VSSS, difficulty=0.5)
    env.get_wrapper_attr("set_difficulty")(0.25)
    assert env.unwrapped.unwrapped_parallel.difficulty == 0.25
    env.unwrapped.set_difficulty(0.0)
    _, info = env.reset(seed=1)
    assert info["difficulty"] == 0.0 == env.unwrapped.difficulty
    _, info = env.reset(options={"difficulty": 0.75})
    assert info["difficulty"] == 0.75
    with pytest.raises(ValueError):
        env.unwrapped.set_difficulty(2.0)
    vec = gymnasium.vector.SyncVectorEnv([lambda: gymnasium.make(VSSS)] * 2)
    vec.call("set_difficulty", 0.1)
    assert vec.get_attr("difficulty") == (0.1, 0.1)
    # environments without a curriculum have none
    player = gymnasium.make(PLAYER).unwrapped
    assert not hasattr(player, "set_difficulty") and not hasattr(player, "difficulty")


def test_multi_agent_env_is_refused():
    with pytest.raises(ValueError, match=r"exactly one agent.*'blue_0', 'yellow_1'"):
        SingleAgentEnv(vsss_v0.parallel_env(controlled=("blue_0", "yellow_1")))
    with pytest.raises(ValueError, match="exactly one agent.*has 11"):
        gymnasium.make(PLAYER, controlled="left")
    with pytest.raises(TypeError, match="ParallelEnv"):
        SingleAgentEnv(vsss_v0.env())


def test_full_match_action_mask_in_info():
    env = gymnasium.make(PLAYER)
    obs, info = env.reset(seed=0)
    assert info["action_mask"].shape == (16,) and info["action_mask"].any()
    np.testing.assert_array_equal(env.unwrapped.action_masks(), info["action_mask"].astype(bool))
    rng = np.random.default_rng(0)
    for _ in range(200):
        allowed = np.flatnonzero(info["action_mask"])
        obs, reward, terminated, truncated, info = env.step(int(rng.choice(allowed)))
        assert info["action_mask"].shape == (16,) and info["action_mask"].any()
        assert not terminated and not truncated
    np.testing.assert_array_equal(env.unwrapped.action_masks(), info["action_mask"].astype(bool))
    continuous = gymnasium.make(PLAYER, action_type="continuous")
    _, info = continuous.reset(seed=0)
    assert "action_mask" not in info
    with pytest.raises(ValueError, match="no action masks"):
        continuous.unwrapped.action_masks()


def test_full_match_player_same_trajectory_as_pettingzoo():
    env = gymnasium.make(PLAYER, controlled="right_9", opponent="strong")
    par = full_match_v0.parallel_env(controlled=["right_9"], opponent="strong")
    obs, _ = env.reset(seed=5)
    pobs, _ = par.reset(seed=5)
    actions = np.random.default_rng(5).integers(0, 16, 300)
    for a in actions:
        np.testing.assert_array_equal(obs, pobs["right_9"])
        obs, reward, *_ = env.step(int(a))
        pobs, prew, *_ = par.step({"right_9": int(a)})
        assert reward == prew["right_9"]


def test_setplay_selection():
    env = gymnasium.make(SETPLAY, **SHORT_MATCH)
    assert env.observation_space.shape == (71,)
    assert isinstance(env.action_space, gymnasium.spaces.Discrete) and env.action_space.n == 48
    assert env.unwrapped.agent == "left_selector"
    obs, info = env.reset(seed=0)
    assert obs in env.observation_space
    assert info["deciding"] and info["action_mask"].shape == (48,) and info["action_mask"].any()
    for _ in range(2):
        action = int(np.flatnonzero(info["action_mask"])[0])
        obs, reward, terminated, truncated, info = env.step(action)
        assert obs in env.observation_space and isinstance(reward, float) and not truncated
        assert "action_mask" in info
        if terminated:
            assert "match" in env.unwrapped.details  # the statistics (infos keep numbers only)
            break
    env.close()


def test_setplay_selection_refuses_self_play_and_other_controls():
    with pytest.raises(ValueError, match="self_play=True has two agents"):
        gymnasium.make(SETPLAY, self_play=True)
    with pytest.raises(ValueError, match="control='setplay'"):
        gymnasium.make(SETPLAY, control="players")
    with pytest.raises(ValueError, match="SetplaySelection-v0"):
        gymnasium.make(PLAYER, control="setplay")


def test_render_rgb_array():
    env = gymnasium.make(VSSS, render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    assert frame.ndim == 3 and frame.shape[2] == 3 and frame.dtype == np.uint8
    env.close()
    frames = gymnasium.make(VSSS, render_mode="rgb_array_list")  # Gymnasium's RenderCollection
    frames.reset(seed=0)
    frames.step(np.zeros(2, np.float32))
    assert len(frames.render()) == 2


def test_stable_baselines3_checker():
    from stable_baselines3.common import env_checker as sb3_checker  # the test extra installs SB3

    for env_id in (VSSS, PLAYER):
        with warnings.catch_warnings():
            warnings.filterwarnings("error", category=UserWarning)
            sb3_checker.check_env(gymnasium.make(env_id))
