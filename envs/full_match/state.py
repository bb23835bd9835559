"""The state of many matches at once, and the intents players act on.

Arrays are laid out batch last (see :mod:`soccerzoo.envs.engine.backend`): a player quantity
has shape ``(22, B)`` (players 0-10 the left team, 11-21 the right team, in the simulation
frame where the left team attacks ``+x``), a ball or match quantity ``(B,)``.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

from ..engine.backend import ArrayOps

__all__ = ["MatchState", "Intents", "EVENTS", "NUM_PLAYERS"]

Array = Any
NUM_PLAYERS = 22

# rule events, counted per world in MatchState.events and reported in infos
EVENTS = (
    "kick_off",
    "goal",
    "no_goal_indirect",  # the ball went in straight from an indirect set play: goal kick instead
    "no_goal_own",  # straight from a direct set play into the taker's own goal: corner kick instead
    "kick_in",
    "corner_kick",
    "goal_kick",
    "free_kick",  # the set-play taker touched the ball twice
    "drop_ball",  # no touch within drop_ball_s of a set play
    "illegal_defence",  # players moved out of their own penalty area
    "fallen_foul",  # players beamed off the pitch after lying too long
    "half_time",
    "game_over",
)


@dataclass
class MatchState:
    """Positions, velocities, timers, play mode, score and statistics of ``B`` matches."""

    # players (22, B)
    x: Array
    y: Array
    h: Array  # heading, rad
    vx: Array
    vy: Array
    down: Array  # seconds until a fallen player is up again (0: standing)
    down_time: Array  # seconds lying without a break (the incapable-player foul)
    kick_left: Array  # seconds of kick setup left (0: not kicking)
    kick_kind: Array  # code of the kick being set up (0 none, 1 short, 2 long, 3 shot)
    kick_dir: Array
    kick_dist: Array
    in_area: Array  # 1 where the player was inside its own penalty area last cycle
    # ball (B,)
    bx: Array
    by: Array
    bz: Array
    bvx: Array
    bvy: Array
    bvz: Array
    bwx: Array  # spin, rad/s (matters for the skid of a landing ball)
    bwy: Array
    # rules (B,)
    mode: Array  # PlayMode code (int)
    mode_time: Array  # seconds since the play mode began
    spot_x: Array  # where a set play's ball is held while it is pinned
    spot_y: Array
    time: Array  # match seconds played (play_cycles x 20 ms, so that float32 sums do not drift)
    play_cycles: Array  # cycles of the match clock (int)
    second_half: Array  # 1 in the second half (the world is turned by 180 degrees)
    first_kick_off: Array  # +1 or -1: the team that kicked off the first half
    score_left: Array
    score_right: Array
    last_team: Array  # +1 left, -1 right, 0 nobody: who touched the ball last
    last_player: Array  # index of the last toucher (-1 nobody)
    taker: Array  # the set-play taker, who may not touch again before someone else (-1 none)
    indirect: Array  # 1 while a goal would not count (indirect set play, taker only so far)
    since_touch: Array  # seconds since the ball was last touched
    cycles: Array  # cycles played (int)
    # statistics (B,) per team (left, right)
    possession_left: Array  # seconds with the left team the last to touch
    possession_right: Array
    shots_left: Array
    shots_right: Array
    passes_left: Array
    passes_right: Array
    events: dict  # event name -> (B,) count

    @classmethod
    def zeros(cls, ops: ArrayOps, num_worlds: int) -> MatchState:
        players = (NUM_PLAYERS, num_worlds)
        values: dict[str, Any] = {}
        int_fields = ("mode", "last_player", "taker", "cycles", "play_cycles")
        for f in fields(cls):
            if f.name == "events":
                values[f.name] = {e: ops.zeros((num_worlds,)) for e in EVENTS}
            elif f.name in int_fields:
                values[f.name] = ops.zeros((num_worlds,), dtype=ops.xp.int64)
            else:
                values[f.name] = ops.zeros(players if f.name in _PLAYER_FIELDS else (num_worlds,))
        return cls(**values)

    def copy_from(self, other: MatchState, worlds: Array) -> None:
        """Overwrite worlds ``worlds`` with ``other``'s (whose batch is ``len(worlds)``)."""
        for f in fields(self):
            if f.name == "events":
                for e in EVENTS:
                    self.events[e][worlds] = other.events[e]
                continue
            mine, theirs = getattr(self, f.name), getattr(other, f.name)
            mine[..., worlds] = theirs

    def world(self, w: int) -> dict[str, Any]:
        """World ``w`` as a dict of NumPy arrays and numbers (for rendering, recording and tests)."""
        out: dict[str, Any] = {}
        for f in fields(self):
            if f.name == "events":
                out["events"] = {e: float(v[w]) for e, v in self.events.items()}
                continue
            v = getattr(self, f.name)
            v = v[..., w]
            out[f.name] = v.cpu().numpy() if hasattr(v, "cpu") else v.copy()
        return out


_PLAYER_FIELDS = frozenset(
    ("x", "y", "h", "vx", "vy", "down", "down_time", "kick_left", "kick_kind", "kick_dir", "kick_dist", "in_area")
)


@dataclass
class Intents:
    """What every player wants this cycle, ``(22, B)`` each: from the built-in team or an agent.

    A player walks to ``(tx, ty)`` and turns to ``th`` at up to ``speed`` m/s, unless
    ``direct`` is 1, in which case ``forward``, ``side`` and ``turn`` are its body-frame
    velocity command. ``dribble`` 1 keeps the ball at its feet while it walks. ``kick`` > 0
    asks for a kick of that kind (1 short, 2 long, 3 shot) toward ``kick_dir`` (rad, world)
    meant to roll ``kick_dist`` m; it starts when the ball is within reach.
    """

    tx: Array
    ty: Array
    th: Array
    speed: Array
    direct: Array
    forward: Array
    side: Array
    turn: Array
    dribble: Array
    kick: Array
    kick_dir: Array
    kick_dist: Array

    @classmethod
    def idle(cls, ops: ArrayOps, state: MatchState) -> Intents:
        """Stand still where each player is."""
        zeros = [ops.zeros(state.x.shape) for _ in range(9)]  # separate arrays: rows are written in place
        return cls(ops.copy(state.x), ops.copy(state.y), ops.copy(state.h), *zeros)
