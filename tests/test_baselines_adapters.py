"""The TorchRL adapters the baselines train on: BatchedTorchRLEnv, make_train_env and TrainingView."""

from __future__ import annotations

import numpy as np
import pytest

torch = pytest.importorskip("torch")
pytest.importorskip("torchrl")

from torchrl.envs.utils import check_env_specs  # noqa: E402

from soccerzoo.baselines.common.envs import TrainingView, make_parallel_env, make_train_env  # noqa: E402
from soccerzoo.baselines.common.torchrl_env import GROUP, BatchedTorchRLEnv  # noqa: E402
from soccerzoo.envs import corner_kick_v0, full_match_v0, vsss_v0  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore:PettingZoo in TorchRL is tested")

TWO = ("blue_0", "yellow_1")


def batched(env: str, num_envs: int, return_state: bool = False, **kwargs) -> BatchedTorchRLEnv:
    module = {"vsss": vsss_v0, "full_match": full_match_v0}[env]
    return BatchedTorchRLEnv(module.batched_env(num_envs, "cpu", **kwargs), return_state=return_state)


SPEC_CASES = {
    "vsss-1": lambda: batched("vsss", 3, max_cycles=20),
    "vsss-1-state": lambda: batched("vsss", 3, True, max_cycles=20),
    "vsss-2": lambda: batched("vsss", 2, controlled=TWO, max_cycles=20),
    "vsss-2-state": lambda: batched("vsss", 2, True, controlled=TWO, max_cycles=20),
    "full_match-discrete": lambda: batched("full_match", 2, half_time_s=1.0, controlled="left"),
    "full_match-continuous": lambda: batched(
        "full_match", 2, True, half_time_s=1.0, controlled="left", action_type="continuous"
    ),
    "corner_kick-macro": lambda: make_train_env("corner_kick", {"mode": "macro"}, num_envs=1, device="cpu", seed=0),
    "corner_kick-macro-serial": lambda: make_train_env(
        "corner_kick", {"mode": "macro"}, num_envs=2, device="cpu", seed=0
    ),
    "corner_kick-continuous": lambda: make_train_env(
        "corner_kick", {"mode": "continuous"}, num_envs=1, device="cpu", seed=0
    ),
    "setplay": lambda: make_train_env(
        "full_match", {"control": "setplay", "half_time_s": 20.0}, num_envs=1, device="cpu", seed=0
    ),
}


@pytest.mark.parametrize("name", list(SPEC_CASES))
def test_check_env_specs(name):
    env = SPEC_CASES[name]()
    env.set_seed(0)
    check_env_specs(env)
    obs = env.observation_spec
    assert (GROUP, "observation") in obs.keys(True) and (GROUP, "episode_reward") in obs.keys(True)
    if name.startswith("full_match-discrete"):
        mask = obs[GROUP, "action_mask"]
        assert mask.dtype == torch.bool and mask.shape == (2, 11, 16)
        assert env.full_action_spec[GROUP, "action"].shape == (2, 11)
    if name.endswith("state"):
        assert "state" in obs.keys(True)
    if name.startswith("corner_kick-macro"):
        assert env.full_action_spec[GROUP, "action"].shape[-2:] == (2, 5)  # both agents get the kicker's box
    env.close()


def test_batched_specs_hold_across_automatic_resets():
    env = batched("vsss", 3, True, controlled=TWO, max_cycles=10)
    env.set_seed(1)
    data = env.rollout(35, break_when_any_done=False)
    assert data.batch_size == (3, 35)
    assert int(data["next", "done"].sum()) >= 9  # every world ended three times
    assert env.observation_spec.is_in(data[:, -1].select(*env.observation_spec.keys(True, True)))
    assert data["next", GROUP, "reward"].shape == (3, 35, 2, 1)
    assert data["next", "state"].shape == (3, 35, 47)
    assert torch.equal(data["next", GROUP, "done"][..., 0, 0], data["next", "done"][..., 0])


# -- the batched adapter plays the PettingZoo env's episodes --------------------------------------
def random_action(spec, gen: torch.Generator) -> torch.Tensor:
    if spec.dtype.is_floating_point:
        return torch.rand(spec.shape, generator=gen) * 2 - 1
    return torch.randint(int(spec.space.n), spec.shape, generator=gen)


@pytest.mark.parametrize("controlled", [("blue_0",), TWO], ids=["one", "two"])
def test_batched_adapter_matches_the_parallel_env(controlled):
    kwargs = {"controlled": controlled, "max_cycles": 30, "difficulty": 0.6}
    env = batched("vsss", 1, **kwargs)
    env.set_seed(11)
    game = vsss_v0.parallel_env(**kwargs)
    obs, _ = game.reset(seed=11)
    agents = list(controlled)
    td = env.reset()
    stack = lambda o: np.stack([o[a] for a in agents])  # noqa: E731
    np.testing.assert_allclose(td[GROUP, "observation"][0].numpy(), stack(obs), atol=1e-4)
    gen = torch.Generator().manual_seed(0)
    ends = 0
    for t in range(100):
        action = random_action(env.full_action_spec[GROUP, "action"], gen)
        td.set((GROUP, "action"), action)
        td, root = env.step_and_maybe_reset(td)
        obs, rewards, terms, truncs, _ = game.step({a: action[0, i].numpy() for i, a in enumerate(agents)})
        nxt = td["next"]
        # the observation the episode ended on (not the next episode's first one) is in "next"
        np.testing.assert_allclose(nxt[GROUP, "observation"][0].numpy(), stack(obs), atol=1e-4, err_msg=f"step {t}")
        np.testing.assert_allclose(nxt[GROUP, "reward"][0, :, 0].numpy(), [rewards[a] for a in agents], atol=1e-4)
        assert bool(nxt["terminated"][0]) == terms[agents[0]] and bool(nxt["truncated"][0]) == truncs[agents[0]]
        assert nxt[GROUP, "done"][0, :, 0].tolist() == [terms[a] or truncs[a] for a in agents]
        if terms[agents[0]] or truncs[agents[0]]:
            ends += 1
            obs, _ = game.reset()  # the episode after: the same random stream in both
            np.testing.assert_allclose(root[GROUP, "observation"][0].numpy(), stack(obs), atol=1e-4)
            assert not np.allclose(root[GROUP, "observation"][0].numpy(), nxt[GROUP, "observation"][0].numpy())
            assert torch.all(root[GROUP, "episode_reward"] == 0)
        td = root
    assert ends >= 3


# -- TrainingView -----------------------------------------------------------------------------
class Spy:
    """Records what the wrapped environment's step receives."""

    def __init__(self, env):
        self.env, self.seen = env, []
        original = env.step

        def step(actions):
            self.seen.append({a: np.array(v, copy=True) for a, v in actions.items()})
            return original(actions)

        env.step = step


def test_training_view_pads_the_crosser_and_drops_the_padding():
    game = corner_kick_v0.parallel_env(mode="macro")
    spy = Spy(game)
    view = TrainingView(game)
    assert [view.action_space(a).shape for a in view.possible_agents] == [(5,), (5,)]
    assert [game.action_space(a).shape for a in game.possible_agents] == [(2,), (5,)]
    assert view.observation_space("crosser") == game.observation_space("crosser")
    _, infos = view.reset(seed=3)
    assert infos == {"crosser": {}, "kicker": {}}
    padded = {
        "crosser": np.array([0.1, -0.2, 0.9, 0.9, 0.9], np.float32),
        "kicker": np.array([0.3, 0.4, -0.5, 0.6, 0.0], np.float32),
    }
    obs, rewards, terms, truncs, infos = view.step(padded)
    seen = spy.seen[-1]
    assert seen["crosser"].shape == (2,) and seen["kicker"].shape == (5,)
    np.testing.assert_array_equal(seen["crosser"], padded["crosser"][:2])
    np.testing.assert_array_equal(seen["kicker"], padded["kicker"])
    assert infos == {"crosser": {}, "kicker": {}}  # strings, lists and statistics are left out
    assert all(terms.values()) or all(truncs.values())
    # padding does not change the episode: the same as the env with the crosser's two values
    twin = corner_kick_v0.parallel_env(mode="macro")
    twin.reset(seed=3)
    _, twin_rewards, *_ = twin.step({"crosser": padded["crosser"][:2], "kicker": padded["kicker"]})
    assert twin_rewards == rewards


def test_training_view_leaves_equal_boxes_alone():
    game = corner_kick_v0.parallel_env(mode="continuous")
    view = TrainingView(game)
    assert view._sizes is None
    assert all(view.action_space(a) == game.action_space(a) for a in game.possible_agents)


def test_training_view_keeps_only_the_action_mask():
    game = full_match_v0.parallel_env(half_time_s=1.0, controlled="left")
    view = TrainingView(game)
    _, raw = game.reset(seed=0)
    assert set(raw["left_0"]) > {"action_mask"}
    _, infos = view.reset(seed=0)
    assert set(infos) == set(game.possible_agents)
    for info in infos.values():
        assert set(info) == {"action_mask"}
        assert info["action_mask"].dtype == np.int8 and info["action_mask"].shape == (16,)
    actions = {a: 0 for a in view.agents}
    *_, infos = view.step(actions)
    assert all(set(info) == {"action_mask"} for info in infos.values())
    assert view.action_space("left_0") == game.action_space("left_0")


# -- reproducibility and running returns -------------------------------------------------------
def rollout(env, steps: int, gen: torch.Generator, seed: int) -> dict[str, torch.Tensor]:
    env.set_seed(seed)
    td = env.reset()
    spec = env.full_action_spec[GROUP, "action"]
    out = {k: [] for k in ("observation", "reward", "done", "episode_reward", "first")}
    for _ in range(steps):
        td.set((GROUP, "action"), random_action(spec, gen))
        td, root = env.step_and_maybe_reset(td)
        out["observation"].append(td["next", GROUP, "observation"].clone())
        out["reward"].append(td["next", GROUP, "reward"].clone())
        out["done"].append(td["next", "done"].clone())
        out["episode_reward"].append(td["next", GROUP, "episode_reward"].clone())
        out["first"].append(root[GROUP, "observation"].clone())
        td = root
    return {k: torch.stack(v) for k, v in out.items()}


TRAIN_ENVS = {
    "vsss": ("vsss", {"max_cycles": 50, "difficulty": 0.8, "controlled": list(TWO)}, 4, 300),
    "full_match-continuous": ("full_match", {"half_time_s": 1.0, "action_type": "continuous"}, 2, 300),
    "corner_kick-macro": ("corner_kick", {"mode": "macro"}, 1, 12),
    "corner_kick-continuous": ("corner_kick", {"mode": "continuous"}, 1, 80),
}


@pytest.mark.parametrize("name", list(TRAIN_ENVS))
def test_same_seed_same_rollout(name):
    env_name, args, num_envs, steps = TRAIN_ENVS[name]
    runs = []
    for seed in (5, 5, 6):
        env = make_train_env(env_name, args, num_envs=num_envs, device="cpu", seed=seed)
        runs.append(rollout(env, steps, torch.Generator().manual_seed(0), seed))
        env.close()
    for key in runs[0]:
        assert torch.equal(runs[0][key], runs[1][key]), key
    assert not torch.equal(runs[0]["observation"], runs[2]["observation"])  # another seed, other episodes
    if env_name != "corner_kick" or args["mode"] == "macro":
        assert bool(runs[0]["done"].any())  # the rollout crossed episode ends


@pytest.mark.parametrize("name", list(TRAIN_ENVS))
def test_episode_reward_is_the_return_so_far(name):
    env_name, args, num_envs, steps = TRAIN_ENVS[name]
    env = make_train_env(env_name, args, num_envs=num_envs, device="cpu", seed=2)
    data = rollout(env, min(steps, 150), torch.Generator().manual_seed(1), 2)
    env.close()
    running = torch.zeros_like(data["reward"][0])
    for t in range(data["reward"].shape[0]):
        running = running + data["reward"][t]
        torch.testing.assert_close(data["episode_reward"][t], running, rtol=1e-5, atol=1e-4)
        done = data["done"][t].reshape(*data["done"][t].shape[:-1], 1, 1)  # per world, over its agents
        running = torch.where(done, torch.zeros_like(running), running)


def test_partial_reset_continues_the_random_stream():
    """A second full reset (no seed) starts new episodes, not the seeded ones again."""
    env = batched("vsss", 2, max_cycles=20, difficulty=1.0)
    env.set_seed(4)
    first = env.reset()[GROUP, "observation"].clone()
    second = env.reset()[GROUP, "observation"].clone()
    assert not torch.equal(first, second)
    env.set_seed(4)
    assert torch.equal(env.reset()[GROUP, "observation"], first)


def test_make_parallel_env_reports_bad_env_args():
    from soccerzoo.baselines.common.config import ConfigError

    with pytest.raises(ConfigError, match="env-arg"):
        make_parallel_env("vsss", {"bogus": 1})
    with pytest.raises(ConfigError, match="env-arg"):
        make_train_env("vsss", {"bogus": 1}, num_envs=2, device="cpu", seed=0)
    with pytest.raises(ConfigError, match="CPU"):
        make_train_env("corner_kick", {}, num_envs=1, device="cuda", seed=0)
