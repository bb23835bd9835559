"""The full match's scripted reference player (baselines.common.scripted.skill_policy)."""

from __future__ import annotations

import numpy as np

from soccerzoo.baselines.common.scripted import SKILL, skill_policy
from soccerzoo.envs.full_match.config import SKILLS


def observation(ball_rel=(0.1, 0.0), ball_x=0.0, mates=((0.5, 0.5, 1.0),) * 4) -> np.ndarray:
    obs = np.zeros(66, np.float32)
    obs[8], obs[9] = ball_rel[0] / 30.0, ball_rel[1] / 20.0
    obs[10] = ball_x / 15.0
    for n, (x, y, standing) in enumerate(mates):
        obs[16 + 3 * n : 19 + 3 * n] = (x / 30.0, y / 20.0, standing)
    return obs


def mask(kickable: bool) -> np.ndarray:
    m = np.ones(16, np.int8)
    m[10:14] = 1 if kickable else 0
    return m


def test_the_skill_table_is_the_environments():
    assert tuple(SKILL) == tuple(SKILLS)


def test_with_the_ball_it_shoots_near_goal_passes_long_at_home_and_dribbles_between():
    assert skill_policy(observation(ball_x=8.0), mask(True)) == SKILL["shoot"]
    assert skill_policy(observation(ball_x=-3.0), mask(True)) == SKILL["long_pass"]
    assert skill_policy(observation(ball_x=2.0), mask(True)) == SKILL["dribble"]


def test_the_nearest_standing_player_chases_and_the_others_keep_formation():
    far_mates = ((10.0, 10.0, 1.0),) * 4
    assert skill_policy(observation(ball_rel=(3.0, 0.0), mates=far_mates), mask(False)) == SKILL["chase_ball"]
    closer = ((3.0, 0.5, 1.0),) + far_mates[1:]  # a teammate 0.5 m from the ball, this player 3 m
    assert skill_policy(observation(ball_rel=(3.0, 0.0), mates=closer), mask(False)) == SKILL["formation"]
    lying = ((3.0, 0.5, 0.0),) + far_mates[1:]  # the same teammate lying: it cannot go
    assert skill_policy(observation(ball_rel=(3.0, 0.0), mates=lying), mask(False)) == SKILL["chase_ball"]
