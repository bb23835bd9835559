"""Curriculum: the seed's Eq. 5 scheduler, and what each difficulty does to the world."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from soccerzoo.benchmark.curriculum_calibration import climb, returns_per_difficulty
from soccerzoo.envs import vsss_v0
from soccerzoo.envs.vsss import Curriculum
from soccerzoo.envs.vsss.curriculum import DEFAULT_LAMBDA, DEFAULT_WINDOW, LEVELS, THRESHOLDS, difficulty_for
from soccerzoo.envs.vsss.world import FIXED_LAYOUT


@pytest.mark.parametrize(
    "r_m, level",
    [
        (-5.0, 0.1),
        (0.0, 0.1),
        (0.6, 0.1),
        (0.6001, 0.25),
        (0.7, 0.25),
        (0.75, 0.55),
        (0.8, 0.55),
        (0.81, 1.0),
        (3.0, 1.0),
    ],
)
def test_equation_5(r_m, level):
    assert difficulty_for(r_m) == level


def test_scheduler_uses_the_best_full_window_mean():
    cur = Curriculum(lam=100.0, window=10)
    assert cur.difficulty == 0.1 and cur.r_m == -math.inf
    for _ in range(9):
        assert cur.update(95.0) == 0.1  # the window is not full yet
    assert cur.update(95.0) == 1.0  # mean 95 / 100 > 0.8
    for _ in range(30):
        cur.update(0.0)  # a collapse does not lower the difficulty: r_m is a maximum
    assert cur.difficulty == 1.0
    assert cur.best_mean == pytest.approx(95.0)
    assert cur.episodes == 40


def test_scheduler_climbs_through_every_level():
    cur = Curriculum(lam=10.0, window=4)
    seen = []
    for value in [5] * 4 + [6.5] * 4 + [7.5] * 4 + [9] * 4:
        seen.append(cur.update(value))
    assert [seen[i] for i in (3, 7, 11, 15)] == [0.1, 0.25, 0.55, 1.0]


def test_scheduler_options_and_checkpoint():
    cur = Curriculum(lam=2.0, window=3, initial=0.0)
    assert cur.difficulty == 0.0
    cur.update_many(torch.tensor([1.0, 1.5, 1.4]))
    state = cur.state_dict()
    again = Curriculum(lam=2.0, window=3)
    again.load_state_dict(state)
    assert again.difficulty == cur.difficulty == 0.25  # mean 1.3 / lambda 2 = 0.65
    assert again.best_mean == cur.best_mean


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"lam": 0.0}, "lam must be positive"),
        ({"lam": math.nan}, "lam must be finite"),
        ({"window": 0}, "window must be a positive integer"),
        ({"levels": (0.1, 0.5)}, "one more entry than thresholds"),
        ({"levels": (0.5, 0.1, 0.6, 1.0)}, "increasing difficulties"),
        ({"thresholds": (0.8, 0.7, 0.9)}, "thresholds must be increasing"),
        ({"initial": 2.0}, r"initial must be in \[0, 1\]"),
    ],
)
def test_scheduler_rejects_bad_parameters(kwargs, message):
    with pytest.raises(ValueError, match=message):
        Curriculum(**kwargs)


def test_scheduler_rejects_bad_returns():
    cur = Curriculum()
    with pytest.raises(ValueError, match="episode_return must be finite"):
        cur.update(float("nan"))
    assert cur.episodes == 0


def test_default_lambda_is_the_scripted_attackers_return_at_the_first_level():
    row = returns_per_difficulty("scripted", LEVELS[0], episodes=200, seed=3)
    # rounded to 10 from 1,000 episodes (curriculum.py): 200 others agree within their noise
    assert abs(row["return_mean"] - DEFAULT_LAMBDA) < 5.0 + 3 * row["return_se"], row


@pytest.mark.parametrize("seed", [0, 1])
def test_the_scripted_attacker_climbs_to_the_top_and_random_and_still_policies_do_not(seed):
    """The calibration's claim (curriculum.py), with the default lambda and window, as training
    feeds the schedule: episodes of 16 autoresetting worlds, in the order they end."""
    episodes = 2 * DEFAULT_WINDOW
    scripted = climb("scripted", episodes, worlds=16, seed=seed)
    assert scripted["final_difficulty"] == LEVELS[-1], scripted
    assert scripted["first_episode_at_level"][str(LEVELS[-1])] <= episodes, scripted
    for policy in ("random", "still"):
        stays = climb(policy, episodes, worlds=16, seed=seed)
        assert stays["final_difficulty"] == LEVELS[0], stays
        assert stays["best_window_mean"] < THRESHOLDS[0] * DEFAULT_LAMBDA / 2, stays  # far below the first step


# -- what the difficulty does ------------------------------------------------------------------
def positions(env):
    s = env._sim.state
    return np.stack([s.rx[:, 0], s.ry[:, 0]], 1).copy()


def test_difficulty_zero_is_the_fixed_layout_of_immobile_robots(rng):
    env = vsss_v0.parallel_env(difficulty=0.0)
    starts = []
    for seed in range(5):
        env.reset(seed=seed)
        start = positions(env)
        starts.append(start)
        for _ in range(100):
            env.step({"blue_0": rng.uniform(-1, 1, 2)})
            if not env.agents:
                break
        # nobody but the agent moved (unless the agent pushed them)
        moved = np.linalg.norm(positions(env) - start, axis=1)
        s = env._sim.state
        assert np.all(s.wl[1:, 0] == 0) and np.all(s.wr[1:, 0] == 0)
        assert moved[1:].max() < 0.3
    for other in starts[1:]:
        np.testing.assert_array_equal(other[1:], starts[0][1:])  # the others always start alike
        assert not np.array_equal(other[0], starts[0][0])  # the agent starts anywhere
    x, y, _ = FIXED_LAYOUT[1]
    np.testing.assert_allclose(starts[0][4], [-x, -y])  # yellow's goalkeeper, in the world frame


def test_higher_difficulty_means_random_starts_and_faster_opponents():
    def opponent_speed(difficulty):
        env = vsss_v0.batched_env(64, difficulty=difficulty)
        env.reset(seed=0)
        total = 0.0
        for _ in range(60):
            env.step(torch.zeros(64, 1, 2))
            s = env._sim.state
            total += float(np.hypot(s.rvx[3:], s.rvy[3:]).mean())
        return total / 60

    speeds = [opponent_speed(d) for d in (0.0, 0.25, 1.0)]
    assert speeds[0] == 0.0
    assert 0.05 < speeds[1] < speeds[2]
    starts = []
    for seed in range(2):
        env = vsss_v0.parallel_env(difficulty=1.0)
        env.reset(seed=seed)
        starts.append(positions(env))
    assert np.abs(starts[0][1:] - starts[1][1:]).min() > 0  # every robot starts somewhere new


def test_start_positions_keep_their_distance():
    env = vsss_v0.batched_env(512, controlled=("blue_0", "yellow_0"), difficulty=0.6)
    env.reset(seed=4)
    s = env._sim.state
    xs = np.concatenate([s.rx, s.bx[None]], 0)
    ys = np.concatenate([s.ry, s.by[None]], 0)
    d = np.hypot(xs[:, None] - xs[None], ys[:, None] - ys[None]) + 9 * np.eye(7)[:, :, None]
    assert d.min() >= 0.1
    # learning robots (blue_0, yellow_0) and the ball start in rSoccer's box ...
    free = xs[[0, 3, 6]], ys[[0, 3, 6]]
    assert np.abs(free[0]).max() <= 0.65 + 1e-6 and np.abs(free[1]).max() <= 0.55 + 1e-6
    # ... the others between their fixed spot and that box
    assert np.abs(xs).max() <= 0.68 + 1e-6 and np.abs(ys).max() <= 0.55 + 1e-6


def test_set_difficulty_applies_from_the_next_episode():
    env = vsss_v0.parallel_env(difficulty=0.0)
    env.reset(seed=0)
    env.set_difficulty(1.0)
    assert env._sim.state.difficulty[0] == 0.0  # the running episode keeps its difficulty
    _, infos = env.reset()
    assert infos["blue_0"]["difficulty"] == 1.0 and env._sim.state.difficulty[0] == 1.0
    env.reset(options={"difficulty": 0.25})
    assert env.difficulty == 0.25
    batched = vsss_v0.batched_env(3, difficulty=0.0)
    batched.set_difficulty(torch.tensor([0.0, 0.5, 1.0]))
    batched.reset(seed=0)
    assert batched._sim.state.difficulty.tolist() == [0.0, 0.5, 1.0]
