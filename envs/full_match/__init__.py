"""The full 11 v 11 match (``full_match_v0``): simulation, referee, built-in teams, per-player control.

Layout: :mod:`.config` (play modes, levels, formations, arguments), :mod:`.state` (the
batched match state and player intents), :mod:`.physics` (players and the 2.5-D ball),
:mod:`.referee` (the league's rules), :mod:`.team` (the built-in team), :mod:`.actions`
(agents' actions as intents), :mod:`.observations`, :mod:`.simulation` (one cycle of all
of it), :mod:`.full_match` (the PettingZoo environment), :mod:`.batched` (many matches on
torch tensors), :mod:`.rendering`.
"""
