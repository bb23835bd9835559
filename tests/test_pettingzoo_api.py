"""PettingZoo's own conformance checks on vsss_v0, in several configurations."""

from __future__ import annotations

import pettingzoo
import pytest
from pettingzoo.test import api_test, max_cycles_test, parallel_api_test, parallel_seed_test, render_test, seed_test

from soccerzoo.envs import vsss_v0

# PettingZoo's API tests pass reset options no environment knows; vsss_v0 warns and goes on
pytestmark = pytest.mark.filterwarnings("ignore:.*ignores reset options")

CONFIGS = [
    {},
    {"difficulty": 0.0},
    {"controlled": ("blue_0", "blue_1", "blue_2", "yellow_0", "yellow_1", "yellow_2")},
    {"controlled": ("yellow_2",), "obs": "rsoccer"},
]


@pytest.mark.parametrize("kwargs", CONFIGS)
def test_parallel_api(kwargs):
    parallel_api_test(vsss_v0.parallel_env(**kwargs), num_cycles=1500)


@pytest.mark.parametrize("kwargs", CONFIGS)
def test_aec_api(kwargs):
    api_test(vsss_v0.env(**kwargs), num_cycles=300)


def test_render():
    render_test(lambda render_mode=None: vsss_v0.env(render_mode=render_mode))


def test_max_cycles():
    max_cycles_test(vsss_v0)


def test_seed_aec():
    seed_test(lambda: vsss_v0.env(controlled=("blue_0", "yellow_0")), num_cycles=300)


def test_seed_parallel():
    parallel_seed_test(lambda: vsss_v0.parallel_env(controlled=("blue_0", "yellow_1")), num_cycles=300)


def test_registry():
    par = pettingzoo.make("parallel", "soccerzoo/vsss-v0", difficulty=0.25)
    assert isinstance(par, vsss_v0.VSSSParallelEnv)
    assert par.difficulty == 0.25
    aec = pettingzoo.make("aec", "soccerzoo/vsss-v0", max_cycles=7)
    assert aec.unwrapped.config.max_cycles == 7


def test_spaces_are_cached_and_documented_shapes():
    env = vsss_v0.parallel_env(controlled=("blue_0", "yellow_1"))
    for agent in env.possible_agents:
        assert env.observation_space(agent) is env.observation_space(agent)
        assert env.action_space(agent) is env.action_space(agent)
        assert env.observation_space(agent).shape == (21,)
        assert env.action_space(agent).shape == (2,)
    assert env.state_space.shape == (47,)
    assert vsss_v0.parallel_env(obs="rsoccer").observation_space("blue_0").shape == (40,)


def test_docstring_opens_with_the_table():
    doc = vsss_v0.VSSSParallelEnv.__module__
    module = __import__(doc, fromlist=["_"])
    lines = [line for line in module.__doc__.strip().splitlines() if line.strip()]
    assert lines[0].startswith("# ")
    table = [line for line in lines[1:20] if line.startswith("|")]
    for row in ("Actions", "Parallel API", "Agents", "Action Shape", "Observation Shape", "State Shape"):
        assert any(line.startswith(f"| {row} |") for line in table), row
    for section in ("### Observations", "### Actions", "### Rewards", "### Arguments", "### Version History"):
        assert section in module.__doc__
