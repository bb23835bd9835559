"""The full 11 v 11 match (``full_match_v0``): simulation, referee, built-in teams, per-player
control and set-play selection.

Layout: :mod:`.config` (play modes, levels, formations, arguments), :mod:`.state` (the
batched match state and player intents), :mod:`.physics` (players and the 2.5-D ball),
:mod:`.referee` (the league's rules), :mod:`.team` (the built-in team), :mod:`.actions`
(agents' actions as intents), :mod:`.observations`, :mod:`.simulation` (one cycle of all
of it), :mod:`.full_match` (the PettingZoo environment), :mod:`.batched` (many matches on
torch tensors), :mod:`.rendering`, :mod:`.setplays` (set plays: language, files, the
synthetic demonstrations, the two-level fuzzy clustering, case-based choice, execution) and
:mod:`.selection` (the set-play selection environment and the seed's reward).
"""

from .setplays.reward import setplay_reward

__all__ = ["setplay_reward"]
