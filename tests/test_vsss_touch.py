"""VSSS ball touches: which learning robots touched the ball in the episode (``touched``), and the
evaluation's success, which counts a goal only where a learner of the scoring team touched it."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
import torch

from soccerzoo.baselines.common.evaluation import _record, run_episodes
from soccerzoo.baselines.metrics import summarise_episodes
from soccerzoo.envs import vsss_v0
from soccerzoo.leaderboards.tracks import EVAL_SEED

sys.path.insert(0, str(Path(__file__).parent))
from engine_episode import chase  # noqa: E402

AGENTS = ("blue_0", "blue_2", "yellow_1")
FORWARD = np.ones(2, np.float32)
STILL = np.zeros(2, np.float32)


def ball_ahead(state, world: int = 0) -> None:
    """blue_0 at (0, 0.3) facing +x, the ball 0.15 m ahead of it at rest: away from every robot of
    the difficulty-0 layout, so only blue_0 can reach it."""
    state.rx[0, world], state.ry[0, world] = 0.0, 0.3
    state.hc[0, world], state.hs[0, world] = 1.0, 0.0
    state.bx[world], state.by[world], state.bvx[world], state.bvy[world] = 0.15, 0.3, 0.0, 0.0


def test_a_robot_driven_into_the_ball_has_touched_it_until_the_episode_ends():
    env = vsss_v0.parallel_env(difficulty=0.0, max_cycles=60)
    _, infos = env.reset(seed=0)
    assert infos["blue_0"]["touched"] == 0.0
    ball_ahead(env.unwrapped.simulation.state)
    seen = []
    while env.agents:
        seen.append(env.step({"blue_0": FORWARD})[4]["blue_0"]["touched"])
    assert seen[0] == 0.0 and 1.0 in seen  # 0.09 m to go: not in the first 25 ms
    first = seen.index(1.0)
    assert set(seen[first:]) == {1.0}  # once touched, for the rest of the episode
    assert env.details["blue_0"]["touched"] == 1.0


def test_a_robot_that_never_moves_never_touches_the_ball_at_difficulty_0():
    """At difficulty 0 nothing else moves either, and every body starts 0.1 m from the others."""
    env = vsss_v0.parallel_env(controlled=AGENTS, difficulty=0.0)
    for seed in range(3):
        _, infos = env.reset(seed=seed)
        keys = {a: set(info) for a, info in infos.items()}
        steps = 0
        while env.agents:
            infos = env.step(dict.fromkeys(AGENTS, STILL))[4]
            steps += 1
            assert all(set(info) == keys[a] and info["touched"] == 0.0 for a, info in infos.items())
        assert steps == env.config.max_cycles
    batch = vsss_v0.batched_env(16, controlled=AGENTS, difficulty=0.0, max_cycles=300)
    batch.reset(seed=5)
    for _ in range(300):
        info = batch.step(torch.zeros(16, 3, 2))[4]
        assert info["touched"].shape == (16, 3) and not info["touched"].any()


def test_touched_is_0_again_in_the_next_episode():
    env = vsss_v0.parallel_env(difficulty=0.0, max_cycles=20)
    env.reset(seed=1)
    ball_ahead(env.unwrapped.simulation.state)
    while env.agents:
        infos = env.step({"blue_0": FORWARD})[4]
    assert infos["blue_0"]["touched"] == 1.0
    _, infos = env.reset()
    assert infos["blue_0"]["touched"] == 0.0 and env.details["blue_0"]["touched"] == 0.0
    assert env.step({"blue_0": STILL})[4]["blue_0"]["touched"] == 0.0

    # batched: the step that ends an episode reports the finished episode's, the next the new one's
    batch = vsss_v0.batched_env(4, difficulty=0.0, max_cycles=20)
    batch.reset(seed=1)
    ball_ahead(batch.simulation.state, world=2)
    for _ in range(19):
        _, _, _, trunc, info = batch.step(torch.ones(4, 1, 2))
    assert not trunc.any() and info["touched"][:, 0].tolist() == [0.0, 0.0, 1.0, 0.0]
    _, _, _, trunc, info = batch.step(torch.zeros(4, 1, 2))
    assert trunc.all() and info["touched"][:, 0].tolist() == [0.0, 0.0, 1.0, 0.0]
    assert not batch.simulation.state.touched.any()  # the worlds restarted in that step
    assert not batch.step(torch.zeros(4, 1, 2))[4]["touched"].any()


@pytest.mark.parametrize("world", [0, 3])
def test_world_i_of_a_batch_and_the_parallel_env_agree_on_touched(world):
    num, seed = 5, 41
    batch = vsss_v0.batched_env(num, controlled=AGENTS, difficulty=1.0, max_cycles=80)
    single = vsss_v0.parallel_env(controlled=AGENTS, difficulty=1.0, max_cycles=80)
    obs = batch.reset(seed=seed)[0].numpy()
    single.reset(seed=seed, options={"world": world})
    gen = np.random.default_rng(4)
    seen = set()
    for _ in range(240):
        act = chase(obs, gen.uniform(-0.4, 0.4, (num, 3, 2)))  # touches, and not always
        obs, _, _, _, info_b = batch.step(torch.as_tensor(act))
        obs = obs.numpy()
        infos = single.step(dict(zip(AGENTS, act[world])))[4]
        touched = [infos[a]["touched"] for a in AGENTS]
        assert touched == info_b["touched"][world].tolist()
        assert touched == [single.details[a]["touched"] for a in AGENTS]
        seen.update(touched)
        if not single.agents:
            single.reset()
    assert seen == {0.0, 1.0}


def test_touches_are_saved_and_restored_with_the_worlds():
    batch = vsss_v0.batched_env(2, difficulty=0.0, max_cycles=100)
    batch.reset(seed=2)
    ball_ahead(batch.simulation.state, world=1)
    for _ in range(10):
        batch.step(torch.ones(2, 1, 2))
    state = batch.state_dict()
    other = vsss_v0.batched_env(2, difficulty=0.0, max_cycles=100)
    other.load_state_dict(state)
    assert other.simulation.state.touched.tolist() == [0.0, 1.0]  # bit 0: blue_0
    assert other.step(torch.zeros(2, 1, 2))[4]["touched"][:, 0].tolist() == [0.0, 1.0]


# -- evaluation ------------------------------------------------------------------------------
def _still(env):
    return lambda obs, infos: {a: STILL for a in obs}


def test_a_policy_that_does_nothing_never_succeeds_though_its_team_scores():
    """The leaderboard's protocol (difficulty 1, seeds EVAL_SEED on): over its 50 episodes the
    built-in teammates of a robot that never moves score no goal; over 100 they score two
    (seeds EVAL_SEED + 50 and + 85), which the team's rate counts and success does not."""
    records = run_episodes("vsss", {"difficulty": 1.0}, _still, episodes=100, seed=EVAL_SEED)
    first = summarise_episodes(records[:50])
    assert first["success_rate"] == 0.0 and first["team_goal_rate"] == 0.0
    summary = summarise_episodes(records)
    assert summary["success_rate"] == 0.0 and summary["time_to_goal_mean"] is None
    assert summary["team_goal_rate"] > 0.0
    for r in records:
        assert r.success is False and r.time_to_goal is None and isinstance(r.team_goal, bool)


def test_a_free_goal_at_difficulty_a_quarter_is_a_team_goal_only():
    records = run_episodes("vsss", {"difficulty": 0.25}, _still, episodes=1, seed=EVAL_SEED + 48)
    assert records[0].team_goal is True and records[0].success is False and records[0].time_to_goal is None


def _goal_infos(scored: dict[str, float], touched: dict[str, float]) -> dict[str, dict]:
    return {a: {"scored": scored[a], "touched": touched[a], "difficulty": 1.0} for a in scored}


@pytest.mark.parametrize(
    "scored, touched, success",
    [
        ({"blue_0": 1.0}, {"blue_0": 1.0}, True),
        ({"blue_0": 1.0}, {"blue_0": 0.0}, False),  # a built-in teammate scored alone
        ({"blue_0": 1.0, "blue_1": 1.0}, {"blue_0": 0.0, "blue_1": 1.0}, True),  # any learner of the team
        # a yellow learner's touch is no part of blue's goal (the first agent's team scored)
        ({"blue_0": 1.0, "yellow_0": -1.0}, {"blue_0": 0.0, "yellow_0": 1.0}, False),
    ],
)
def test_a_team_goal_is_a_success_only_where_a_learner_of_the_team_touched_the_ball(scored, touched, success):
    agents = list(scored)
    record = _record("attacker", agents, dict.fromkeys(agents, 1.0), 40, 1.0, _goal_infos(scored, touched), False)
    assert record.team_goal is True and record.success is success
    assert record.time_to_goal == (1.0 if success else None)


def test_no_goal_is_neither_success_nor_team_goal():
    infos = _goal_infos({"blue_0": 0.0}, {"blue_0": 1.0})
    record = _record("attacker", ["blue_0"], {"blue_0": 1.0}, 1200, None, infos, False)
    assert record.team_goal is False and record.success is False and record.time_to_goal is None
