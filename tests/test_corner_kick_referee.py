"""The corner kick's referee: each outcome from a constructed situation, and what it pays."""

from __future__ import annotations

import math

import numpy as np
import pytest

from soccerzoo.envs import corner_kick_v0
from soccerzoo.envs.corner_kick.simulation import STAND_STILL

R = 0.042


def situation(ball, velocity, *, crossed=True, kicker_acted=True, **kwargs):
    """An env whose ball is at ``ball`` moving at ``velocity``, after the cross (and the shot)."""
    env = corner_kick_v0.parallel_env(mode="continuous", side=1, **kwargs)
    env.reset(seed=0)
    sim = env._sim
    ref = sim.referee
    ref.crossed = crossed
    ref.cross_over = crossed
    ref.cross_end = {"x": 14.0, "y": 0.0, "time": 0.0, "distance_to_kicker": 1.25}
    ref.kicker_acted = kicker_acted
    ref.last_touch = "kicker" if kicker_acted else "crosser"
    sim.kicker.x, sim.kicker.y = 12.0, -3.0  # out of the ball's way
    sim.crosser.x, sim.crosser.y = 12.0, 8.0
    sim.scene.set_ball(ball, velocity, (0.0, 0.0, 0.0))
    sim._settled = False
    return env


def play_out(env, limit=400):
    for _ in range(limit):
        obs, rewards, terms, truncs, infos = env.step({a: np.zeros(5) for a in env.agents})
        if not env.agents:
            return rewards, infos
    raise AssertionError("the episode did not end")


@pytest.mark.parametrize(
    "ball, velocity, outcome, kicker_reward",
    [
        ((14.5, 0.3, R), (6.0, 0.0, 0.0), "goal", 1.5),
        ((14.5, 0.0, 0.9), (6.0, 0.0, 1.0), "over", 0.5),  # above the bar
        ((14.5, 2.0, R), (6.0, 0.0, 0.0), "wide", 0.5),  # beside the post
        ((14.5, 1.25, R), (6.0, 0.0, 0.0), "wide", 0.5),  # just past the side net, not stopped by it
        ((14.0, 9.0, R), (0.0, 6.0, 0.0), "wide", -0.5),  # over the touch line after the shot
        ((13.0, 0.0, R), (1.0, 0.0, 0.0), "short", -0.5),  # stops in the field
    ],
)
def test_outcomes_after_the_kickers_action(ball, velocity, outcome, kicker_reward):
    env = situation(ball, velocity)
    rewards, infos = play_out(env)
    assert env.details["kicker"]["outcome"] == outcome
    assert rewards["kicker"] == pytest.approx(kicker_reward)
    assert rewards["crosser"] == pytest.approx(-1.25)


def test_a_cross_that_leaves_the_field_is_out_and_pays_no_goal_line():
    env = situation((14.9, 3.0, R), (3.0, 0.0, 0.0), kicker_acted=False)
    rewards, infos = play_out(env)
    assert env.details["kicker"]["outcome"] == "out"
    assert env.details["kicker"]["reward_terms"] == {"goal_line": 0.0, "posts": -0.5}


def test_a_cross_straight_into_the_goal_counts():
    env = situation((14.5, 0.0, R), (6.0, 0.0, 0.0), kicker_acted=False)
    play_out(env)
    assert env.details["kicker"]["outcome"] == "goal"  # corners are direct (the league's rule)


def test_the_crosser_may_not_touch_the_ball_twice():
    env = situation((13.0, 5.0, R), (0.0, 0.0, 0.0), kicker_acted=False)
    sim = env._sim
    sim.referee.last_touch = "crosser"
    sim.referee.cross_over = False
    sim.crosser.x, sim.crosser.y, sim.crosser.h = 12.6, 5.0, 0.0
    for _ in range(100):
        env.step({"crosser": np.array([0.5, 0, 0, 0, 0]), "kicker": np.zeros(5)})
        if not env.agents:
            break
    assert sim.referee.outcome == "foul"


def test_an_opponent_touch_is_a_save_unless_the_ball_goes_in():
    env = situation((13.0, 0.0, R), (5.0, 0.0, 0.0), goalkeeper=True)
    keeper = env._sim.opponents[0]
    keeper.x, keeper.y, keeper.h = 14.0, 0.0, math.pi  # in the ball's path
    rewards, infos = play_out(env)
    assert env.details["kicker"]["outcome"] == "saved"
    assert any(e.get("player") == "goalkeeper" for e in env.details["kicker"]["events"])


def test_time_limit_truncates():
    env = situation((10.0, 0.0, R), (0.0, 0.0, 0.0), kicker_acted=False, max_time=0.5)
    rewards, infos = play_out(env)
    assert env.details["kicker"]["outcome"] == "timeout"
    assert STAND_STILL.kick is None
