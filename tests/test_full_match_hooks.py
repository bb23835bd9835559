"""Intent hooks (set plays) and automatic restarts do not mix: a clear error, not a silent restart."""

from __future__ import annotations

import pytest

from soccerzoo.envs.full_match.config import FullMatchConfig
from soccerzoo.envs.full_match.simulation import FullMatchSimulation


def test_a_hook_on_an_autoresetting_simulation_is_refused_saying_why():
    sim = FullMatchSimulation(FullMatchConfig(controlled=()), 1, autoreset=True)
    sim.seed(0)
    sim.reset()
    sim.intent_hooks.append(lambda s: None)
    before = sim.match.copy()
    with pytest.raises(ValueError, match="automatic restarts"):
        sim.step()
    assert (sim.match == before).all()  # nothing ran
