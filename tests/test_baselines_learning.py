"""Learning tests with small budgets: the baselines learn, not only run.

* SAC and TD3 on the VSSS attacker at difficulty 0 (the still opponents of the seed's first
  curriculum level, 400-step episodes) end well above the random policy on the held-out
  evaluation seeds, over two training runs (different seeds and torch thread counts).
* DQN finds the best cluster of a constructed set-play-selection case: the set-play
  selection's spaces, action masks and reward (the seed's Equation 2, ``setplay_reward``),
  with each cluster's outcome drawn from a known distribution, so the best choice is known
  and a decision costs microseconds instead of a simulated match.

**Why two runs, pooled.** A training run is a chaotic function of the last bits of its
floating-point arithmetic: another CPU (AVX-512 against AVX2 kernels in MKL and NumPy),
another torch thread count or another seed sends the same config down another trajectory,
and after a 20k-step budget the off-policy learners end in one of a few outcomes. Their
evaluation is noisy too: a learned policy scores in some episodes (return about +100) and
not in others (about 0), so its per-episode std is 35-55 and a 10-episode mean swings by
+-15. Measured after 20k steps (10 evaluation episodes unless said): random -2.7 (std 5.3;
-3.9 over 20); TD3 45 (Intel Xeon, seed 0), 5.25 (an AMD EPYC, seed 0: the run that failed
the former single-run bar of random + 25), and on a 2-core AMD EPYC Zen 3 (AVX2) 29.1 for
seed 0 on one thread and for seed 1 on two (over 20 episodes 32.1 and 35.9, scoring in 20%
and 15% of them); SAC 51 (Intel Xeon), and on the AMD EPYC Zen 3 32.4 for seed 0 on one
thread and 93.8 for seed 1 on two (over 20, 44.2 and 78.8, scoring in 25% and 40%). So no
single run or short evaluation is asserted on: each test trains twice and evaluates each run
on 20 episodes, and the 40 episodes pooled must beat random's mean by 10 (a third or less of
the usual learned margin, about three standard errors of the pooled mean below it; it still
holds when one run ends in the worst outcome measured, +7.9, and the other in a usual one)
and score in at least 1 in 20 of them (random never scores; the
learned runs measured score in 15-40%).

Each test trains twice, 90-180 s a run on 2 busy cores: TD3's runs in CI, SAC's is marked
slow (``pytest -m slow``) to keep the default run within its budget.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import torch
from gymnasium import spaces
from pettingzoo import ParallelEnv

from soccerzoo.baselines.common import envs as baseline_envs
from soccerzoo.baselines.common import evaluation, run
from soccerzoo.baselines.common.config import load_config
from soccerzoo.baselines.common.evaluation import evaluate, random_policy
from soccerzoo.baselines.common.policy import load_policy
from soccerzoo.baselines.train import train
from soccerzoo.envs.full_match.setplays.reward import setplay_reward
from soccerzoo.envs.vsss.config import RewardWeights

pytestmark = pytest.mark.filterwarnings("ignore::FutureWarning", "ignore::UserWarning")

# rSoccer's reward weights: the figures of the module docs (and so the margins) were measured with them
RSOCCER_WEIGHTS = "{" + ", ".join(f"{k} = {v!r}" for k, v in dataclasses.asdict(RewardWeights.rsoccer()).items()) + "}"
VSSS_EASY = ["difficulty=0.0", "max_cycles=400", f"reward_weights={RSOCCER_WEIGHTS}"]
# (train.seed, train.threads) of the runs of each off-policy test: two seeds and two thread
# counts, so the test itself goes down two float-kernel paths (see the module docs)
RUNS = ((0, 1), (1, 2))
EVAL_EPISODES = 20  # per run, and for the random policy
MEAN_MARGIN = 10.0  # the pooled mean return above random's (see the module docs)
SCORING = 0.05  # the pooled fraction of evaluation episodes in which the attacker scores


@pytest.fixture
def restore_torch_threads():
    """``train.threads`` sets torch's global thread count: give the next tests theirs back."""
    threads = torch.get_num_threads()
    yield
    torch.set_num_threads(threads)


def _vsss_run(algo: str, out, overrides: list[str]) -> dict:
    config = load_config(env="vsss", algo=algo, env_args=VSSS_EASY, overrides=[
        "train.steps=20000", "train.num_envs=16", "train.frames_per_batch=256", "train.init_random_frames=2048",
        "train.updates_per_batch=64", "train.eval_every=0", "train.checkpoint_every=0", "network.hidden=[64, 64]",
        "curriculum.enabled=false", f"train.eval_episodes={EVAL_EPISODES}", *overrides,
    ])  # fmt: skip
    return train(config, out, progress=False)


def _seed_and_threads(seed: int, threads: int) -> list[str]:
    return [f"train.seed={seed}", f"train.threads={threads}"]


def _random_return(episodes: int = EVAL_EPISODES) -> float:
    args = {"difficulty": 0.0, "max_cycles": 400, "reward_weights": dataclasses.asdict(RewardWeights.rsoccer())}
    return evaluate("vsss", args, random_policy, episodes=episodes, seed=1_000_000)["return_mean"]


@pytest.mark.parametrize(
    "algo, overrides",
    [
        # SAC's two runs take 5-6 minutes on 2 AMD EPYC cores beside the rest of the suite, which
        # would push the default run past its 10 minutes: slow. TD3, the learner whose single-run
        # test failed on an AMD machine, stays in the default run.
        pytest.param("sac", ["sac.lr=1e-3", "sac.target_update=0.995", "sac.buffer_size=100000"],
                     marks=pytest.mark.slow),
        ("td3", ["td3.actor_lr=1e-3", "td3.critic_lr=1e-3", "td3.buffer_size=100000"]),
    ],
)
def test_off_policy_learns_the_vsss_attacker(algo, overrides, tmp_path, restore_torch_threads):
    metrics = [_vsss_run(algo, tmp_path / f"seed{seed}", [*overrides, *_seed_and_threads(seed, threads)])["metrics"]
               for seed, threads in RUNS]  # fmt: skip
    random_return = _random_return()
    returns = [m["return_mean"] for m in metrics]  # equal episodes per run: their mean is the pooled one
    assert np.mean(returns) > random_return + MEAN_MARGIN, (returns, random_return)
    scored = [m["success_rate"] for m in metrics]
    assert np.mean(scored) >= SCORING, scored  # it scores, not only chases the ball


# -- a constructed set-play-selection case ----------------------------------------------------
CLUSTERS = 6
BEST = 4
# mean ball progress (m, after dx scaling) and success chance of each cluster's plays
OUTCOMES = {0: (-1.0, 0.2), 1: (0.5, 0.3), 2: (-0.5, 0.5), 3: (1.0, 0.4), 4: (3.0, 0.9), 5: (0.0, 0.5)}


class ConstructedSelection(ParallelEnv):
    """Set-play selection's interface with known outcomes: cluster ``BEST`` is clearly best.

    Each step is one decision: a random situation (71 values in [-1, 1], as the real
    observation), an action mask allowing a random subset of the clusters (always at least
    two), and the reward of Equation 2 for the chosen cluster's play. A match is 20 decisions.
    """

    metadata = {"name": "constructed_selection_v0", "render_modes": []}
    possible_agents = ["left_selector"]

    def __init__(self, **_: object):
        self.agents: list[str] = []
        self._obs_space = spaces.Box(-1.0, 1.0, (71,), np.float32)
        self._act_space = spaces.Discrete(CLUSTERS)
        self.render_mode = None

    def observation_space(self, agent: str) -> spaces.Space:
        return self._obs_space

    def action_space(self, agent: str) -> spaces.Space:
        return self._act_space

    def _situation(self) -> tuple[dict, dict]:
        obs = self._rng.uniform(-1, 1, 71).astype(np.float32)
        mask = np.zeros(CLUSTERS, np.int8)
        mask[self._rng.choice(CLUSTERS, size=int(self._rng.integers(2, CLUSTERS + 1)), replace=False)] = 1
        self._mask = mask
        return {"left_selector": obs}, {"left_selector": {"action_mask": mask}}

    def reset(self, seed=None, options=None):
        self._rng = np.random.default_rng(seed)
        self.agents, self._t = list(self.possible_agents), 0
        return self._situation()

    def step(self, actions):
        cluster = int(actions["left_selector"])
        reward = 0.0
        if self._mask[cluster]:  # a masked cluster runs no play, as in the real environment
            mean, p_success = OUTCOMES[cluster]
            success = bool(self._rng.random() < p_success)
            reward = setplay_reward(self._rng.normal(mean, 0.5), False, False, success, not success)
        self._t += 1
        obs, infos = self._situation()
        done = self._t >= 20
        infos["left_selector"]["score"] = (0, 0)
        result = (obs, {"left_selector": reward}, {"left_selector": done}, {"left_selector": False}, infos)
        if done:
            self.agents = []
        return result

    def close(self) -> None:
        pass


def test_dqn_finds_the_best_cluster(tmp_path, monkeypatch):
    def constructed(env, env_args, **extra):
        return ConstructedSelection()

    for module in (baseline_envs, evaluation, run):  # every place the baselines build a ParallelEnv
        monkeypatch.setattr(module, "make_parallel_env", constructed)
    config = load_config(env="full_match", algo="dqn", env_args=["control=setplay"], overrides=[
        "train.steps=3000", "train.frames_per_batch=20", "train.init_random_frames=200", "train.updates_per_batch=10",
        "train.eval_every=0", "train.eval_episodes=5", "train.checkpoint_every=0", "dqn.eps_steps=1500",
        "dqn.batch_size=64", "dqn.buffer_size=5000", "dqn.lr=1e-3", "network.hidden=[64, 64]",
    ])  # fmt: skip
    assert config.algo_config.gamma == 0.0  # the shipped set-play config: decisions are single set plays
    train(config, tmp_path / "dqn", progress=False)
    policy, _ = load_policy(tmp_path / "dqn" / "checkpoints" / "final.pt")

    env = ConstructedSelection()
    obs, infos = env.reset(seed=123)
    chose_best = allowed = 0
    for _ in range(20):
        action = policy(obs, infos)["left_selector"]
        assert infos["left_selector"]["action_mask"][action] == 1  # never a masked cluster
        if infos["left_selector"]["action_mask"][BEST]:
            allowed += 1
            chose_best += action == BEST
        obs, _, _, _, infos = env.step({"left_selector": action})
    assert allowed >= 5
    assert chose_best / allowed >= 0.9, (chose_best, allowed)
