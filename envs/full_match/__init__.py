"""The full 11 v 11 match (``full_match_v0``): simulation, referee, built-in teams, per-player
control and set-play selection.

Layout: :mod:`.config` (play modes, levels, formations, arguments), :mod:`.state` (the world
arrays' layout and parameter vectors), the kernels (:mod:`.physics`: players and the 2.5-D
ball; :mod:`.referee`: the league's rules; :mod:`.team`: the built-in team; :mod:`.agents`:
agents' actions, masks and observations; :mod:`.cycle`: a cycle and a step of one world, and
the compiled loops), :mod:`.observations` (the documented layouts), :mod:`.simulation` (the
world arrays and the kernel calls), :mod:`.full_match` (the PettingZoo environment),
:mod:`.batched` (many matches, torch tensors), :mod:`.rendering`, :mod:`.setplays` (set plays:
language, files, the synthetic demonstrations, the two-level fuzzy clustering, case-based
choice, execution) and :mod:`.selection` (the set-play selection environment and the seed's
reward).
"""

from .setplays.reward import setplay_reward

__all__ = ["setplay_reward"]
