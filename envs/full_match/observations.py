"""What the learning players observe and what ``state()`` holds: the layout, sizes and play-mode categories.

The kernels that write them are :func:`~.agents.observe` and :func:`~.agents.global_state`.

Every agent sees the match in its team's frame (attacking ``+x``; the right team's view is
the world turned by 180 degrees), scaled into [-1, 1]:

====================  ======  ====================================================================
block                 floats  contents
====================  ======  ====================================================================
self                  8       x / 15, y / 10, cos and sin of the heading, vx and vy / 1.5 m/s,
                              standing (1/0), setting up a kick (1/0)
ball                  8       relative x / 30 and y / 20, x / 15, y / 10, height / 2,
                              velocity x and y / 15 m/s, kickable (within reach, in front, low,
                              slower than 2 m/s: the rule book's kick condition; 1/0)
teammates             3k      the k nearest: relative x / 30, y / 20, standing (1/0)
opponents             3k      the k nearest, as teammates
play mode             15      one-hot: before kick-off, play on, then ours/theirs for kick-off,
                              kick-in, corner kick, goal kick, free kick, goal (scored/conceded),
                              game over
time                  3       match time / full time, second half (1/0), time in the mode / 15 s
score                 3       ours / 5, theirs / 5, difference / 5 (clipped)
role                  5       one-hot goalkeeper/defender/midfielder/forward, number / 10
====================  ======  ====================================================================

``k = k_nearest`` (default 4): 42 + 6k floats, 66 by default.

The global state (``state()``) is in the simulation frame: ball x / 15, y / 10, height / 2,
velocity / 15 (3); per player (left 0-10, right 0-10) x / 15, y / 10, cos, sin, vx and vy / 1.5,
standing; the play mode one-hot (21 league codes); match time / full time, second half;
score left / 5, right / 5: 6 + 154 + 21 + 2 + 2 = 185 floats.
"""

from __future__ import annotations

from .config import NUM_MODES, PlayMode

__all__ = ["observation_size", "STATE_SIZE", "RELATIVE_MODES", "relative_table"]

STATE_SIZE = 6 + 7 * 22 + NUM_MODES + 4  # 22 players
# team-relative play-mode categories: (name, mode for the left team's view) pairs built below
RELATIVE_MODES = (
    "before_kick_off",
    "play_on",
    "our_kick_off",
    "their_kick_off",
    "our_kick_in",
    "their_kick_in",
    "our_corner_kick",
    "their_corner_kick",
    "our_goal_kick",
    "their_goal_kick",
    "our_free_kick",
    "their_free_kick",
    "goal_scored",
    "goal_conceded",
    "game_over",
)
_PAIRS = (
    ("KICK_OFF", "kick_off"),
    ("KICK_IN", "kick_in"),
    ("CORNER_KICK", "corner_kick"),
    ("GOAL_KICK", "goal_kick"),
    ("FREE_KICK", "free_kick"),
)


def observation_size(k: int) -> int:
    return 8 + 8 + 6 * k + len(RELATIVE_MODES) + 3 + 3 + 5


def relative_table(left_view: bool) -> list[int]:
    """League mode code -> team-relative category, for the left (True) or the right team."""
    table = [RELATIVE_MODES.index("play_on")] * NUM_MODES
    table[PlayMode.BEFORE_KICK_OFF] = RELATIVE_MODES.index("before_kick_off")
    table[PlayMode.GAME_OVER] = RELATIVE_MODES.index("game_over")
    for upper, lower in _PAIRS:
        ours, theirs = (f"{upper}_LEFT", f"{upper}_RIGHT") if left_view else (f"{upper}_RIGHT", f"{upper}_LEFT")
        table[PlayMode[ours]] = RELATIVE_MODES.index(f"our_{lower}")
        table[PlayMode[theirs]] = RELATIVE_MODES.index(f"their_{lower}")
    scored, conceded = ("GOAL_LEFT", "GOAL_RIGHT") if left_view else ("GOAL_RIGHT", "GOAL_LEFT")
    table[PlayMode[scored]] = RELATIVE_MODES.index("goal_scored")
    table[PlayMode[conceded]] = RELATIVE_MODES.index("goal_conceded")
    return table
