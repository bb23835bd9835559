"""The full match as one simulation of ``B`` worlds: the code both APIs run.

:class:`FullMatchSimulation` owns a :class:`~.state.MatchState` and steps it one 20 ms
cycle at a time: the built-in teams decide (every ``reaction_cycles`` of their level), the
learning players' actions replace the intents of their rows, the physics moves players and
ball (:mod:`.physics`), and the referee applies the rules (:mod:`.referee`). The
PettingZoo environment runs it with ``B = 1`` on NumPy; the batched environment with many
worlds on NumPy or torch.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ..engine.backend import ArrayOps
from .actions import AgentFrames, action_masks, continuous_intents, discrete_intents
from .config import AGENTS, TEAM_SIZE, FullMatchConfig, PlayMode
from .observations import Observer, global_state
from .physics import LOW_BALL_CLEARANCE, CycleDraws, Indices, kick_table, move_ball, move_players, player_params
from .referee import RuleTables, ball_free, kick_off, referee_cycle
from .state import EVENTS, NUM_PLAYERS, Intents, MatchState
from .team import BuiltinTeam

__all__ = ["FullMatchSimulation", "StepResult", "REWARD_TERMS"]

Array = Any
_BEFORE_KICK_OFF = int(PlayMode.BEFORE_KICK_OFF)
_GAME_OVER = int(PlayMode.GAME_OVER)
_PLAY_ON = int(PlayMode.PLAY_ON)
REWARD_TERMS = ("goal", "ball_progress")


@dataclass
class StepResult:
    """What a step did, ``(B,)`` per world unless noted."""

    reward: Array  # (A, B)
    terms: dict[str, Array]  # term -> (A, B)
    scored: Array  # goals this step: + left, - right
    events: dict[str, Array]  # event name -> count this step
    done: Array  # 1 where the match is over


class FullMatchSimulation:
    """``num_worlds`` matches stepped together (see the module docs)."""

    def __init__(self, ops: ArrayOps, cfg: FullMatchConfig, num_worlds: int):
        self.ops, self.cfg, self.num_worlds = ops, cfg, num_worlds
        self.pp = player_params(ops, cfg)
        self.kicks = kick_table(ops)
        self.tables = RuleTables(ops)
        self.idx = Indices.build(ops, num_worlds)
        learning = tuple(AGENTS.index(a) for a in cfg.controlled)
        self.teams = (
            BuiltinTeam(ops, 1, cfg.levels[cfg.team], self.pp, cfg, learning),
            BuiltinTeam(ops, -1, cfg.levels[cfg.opponent], self.pp, cfg, learning),
        )
        self.rows = list(learning)
        # whether a side has built-in players at all (else its team never decides)
        self._builtin = {t.side: any(r not in learning for r in range(t.rows.start, t.rows.stop)) for t in self.teams}
        self.frames = AgentFrames(ops, self.rows) if self.rows else None
        self.observer = Observer(ops, self.rows, cfg, self.kicks.reach) if self.rows else None
        eye = ops.zeros((len(PlayMode), len(PlayMode)))
        for i in range(len(PlayMode)):
            eye[i, i] = 1.0
        self._mode_onehot = eye
        self.state = MatchState.zeros(ops, num_worlds)
        self.intents = Intents.idle(ops, self.state)
        self.cycle = 0
        # one world's ball positions every trace_every cycles (the PettingZoo env's heat-map data)
        self.trace_every = 0
        self.ball_trace: list[tuple[float, float]] = []
        # called every cycle after the built-in teams decided, before the physics: set plays
        # (setplays.executor) rewrite the intents of the players in a play here
        self.intent_hooks: list[Callable[[FullMatchSimulation], None]] = []
        self.ball_before_referee: tuple[Array, Array] | None = None  # (bx, by) of the last cycle, before the rules
        self._team_sign_rows = ops.asarray([1.0 if r < TEAM_SIZE else -1.0 for r in self.rows]).reshape(-1, 1)

    # -- episodes -------------------------------------------------------------------------------
    def reset(self, rng: Any, worlds: Array | None = None) -> None:
        """New matches in ``worlds`` (all if ``None``): kick-off formation, BeforeKickOff, the
        kick-off team by coin toss."""
        ops = self.ops
        n = self.num_worlds if worlds is None else int(worlds.shape[0])
        fresh = MatchState.zeros(ops, n)
        fresh.bz = fresh.bz + self.cfg.ball.radius
        fresh.last_player = fresh.last_player - 1
        fresh.taker = fresh.taker - 1
        toss = ops.uniform(rng, (n,), 0.0, 1.0)
        fresh.first_kick_off = ops.where(toss <= 0.5, 1.0, -1.0) + fresh.bx
        all_worlds = fresh.bx * 0.0 + 1.0
        kick_off(ops, fresh, self.tables, all_worlds, fresh.first_kick_off, self.cfg.ball.radius)
        fresh.mode = fresh.mode * 0 + _BEFORE_KICK_OFF
        if worlds is None:
            self.state = fresh
            self.intents = Intents.idle(ops, self.state)
            self.cycle = 0  # the built-in teams' decision phase: a reset match replays exactly
            self.ball_trace = []
        else:
            self.state.copy_from(fresh, worlds)
            # the finished matches' players start without the intents of the old match
            idle = Intents.idle(ops, fresh)
            for name in Intents.__dataclass_fields__:
                getattr(self.intents, name)[..., worlds] = getattr(idle, name)

    # -- one step -------------------------------------------------------------------------------
    def step(self, rng: Any, actions: Array | None = None) -> StepResult:
        """``cycles_per_step`` cycles with the learning players' ``actions``: ``(A, B)`` skill
        indices (discrete) or ``(A, 6, B)`` (continuous); ``None`` when nobody learns."""
        ops, s, cfg = self.ops, self.state, self.cfg
        n_agents = len(self.rows)
        scored_total = ops.zeros((self.num_worlds,))
        events_total = {e: ops.zeros((self.num_worlds,)) for e in EVENTS}
        progress = ops.zeros((max(n_agents, 1), self.num_worlds))
        for _ in range(cfg.cycles_per_step):
            ball_x = s.bx
            scored, events = self._cycle(rng, actions)
            s = self.state
            scored_total = scored_total + scored
            for e in EVENTS:
                events_total[e] = events_total[e] + events[e]
            if n_agents and cfg.shaping:
                # ball progress toward the goal each agent attacks; none across a restart
                moved = (s.bx - ball_x) * ops.to_float(ops.abs(s.bx - ball_x) < 1.0)
                progress = progress + moved * self._team_sign_rows * (1.0 / cfg.pitch.length)
        terms = {}
        if n_agents:
            terms["goal"] = scored_total * self._team_sign_rows * cfg.goal_reward
            terms["ball_progress"] = progress * cfg.shaping
            reward = terms["goal"] + terms["ball_progress"]
        else:
            reward = progress
        done = ops.to_float(s.mode == _GAME_OVER)
        return StepResult(reward, terms, scored_total, events_total, done)

    def _cycle(self, rng: Any, actions: Array | None) -> tuple[Array, dict[str, Array]]:
        ops, s, cfg, t, k = self.ops, self.state, self.cfg, self.tables, self.idx
        it = self.intents
        for team in self.teams:
            if self.cycle % team.level.reaction_cycles == 0 and self._builtin[team.side]:
                dive = team.decide(s, t, it)
                keeper = team.rows.start
                if keeper not in self.rows and ops.any_positive(ops.abs(dive)):  # a learning keeper dives itself
                    diving = ops.to_float(ops.abs(dive) > 0.0)
                    s.y[keeper] = s.y[keeper] + dive
                    s.down[keeper] = s.down[keeper] + diving * (self.pp.get_up_time[keeper, 0] - s.down[keeper])
                    s.vx[keeper] = s.vx[keeper] * (1.0 - diving)
                    s.vy[keeper] = s.vy[keeper] * (1.0 - diving)
                    s.kick_left[keeper] = s.kick_left[keeper] * (1.0 - diving)
        for hook in self.intent_hooks:
            hook(self)
        self.cycle += 1
        if self.trace_every and self.cycle % self.trace_every == 0:
            self.ball_trace.append((float(s.bx[0]), float(s.by[0])))
        free, may_kick = self._may_kick()
        if self.rows and actions is not None:
            if cfg.action_type == "discrete":
                discrete_intents(ops, s, self.frames, actions, self.teams, self.pp, cfg, it)
            else:
                continuous_intents(ops, s, self.frames, actions, self.pp, self.kicks, it)
        draws = CycleDraws(ops.uniform(rng, (NUM_PLAYERS, self.num_worlds), 0.0, 1.0),
                           tuple(ops.normal(rng, (3, self.num_worlds))))  # fmt: skip
        kicker, vel, fired, kind = move_players(ops, s, it, self.pp, self.kicks, draws, free, may_kick, k, cfg)
        if ops.any_positive(fired):
            self._count_kick(kicker, vel, fired, kind)
        toucher = move_ball(ops, s, it, kicker, vel, fired, free, k, cfg)
        # where the ball is before the referee may place it for a restart (set plays' rewards)
        self.ball_before_referee = (ops.copy(s.bx), ops.copy(s.by))
        return referee_cycle(ops, s, t, toucher, cfg)

    def _count_kick(self, kicker: Array, vel: tuple, fired: Array, kind: Array) -> None:
        """Shots (kicks of kind shot, or aimed between the posts from within 12 m) and passes."""
        ops, s, pitch = self.ops, self.state, self.cfg.pitch
        team = self.tables.team[kicker * (kicker >= 0)] * fired
        # where the kick's line meets the goal line the kicker attacks
        vx = vel[0] * team
        ahead = ops.to_float(vx > 1e-6)
        reach = ops.clamp_min(pitch.half_length - s.bx * team, 0.0)
        t_line = reach / ops.clamp_min(vx, 1e-6)
        y_line = s.by + vel[1] * t_line
        aimed = ahead * ops.to_float(ops.abs(y_line) < pitch.half_goal) * ops.to_float(reach < 12.0)
        shot = ops.clamp_max(ops.to_float(kind == 3.0) + aimed, 1.0) * fired
        passed = fired * (1.0 - shot)
        left, right = ops.to_float(team > 0), ops.to_float(team < 0)
        s.shots_left, s.shots_right = s.shots_left + shot * left, s.shots_right + shot * right
        s.passes_left, s.passes_right = s.passes_left + passed * left, s.passes_right + passed * right

    # -- views ----------------------------------------------------------------------------------
    def observe(self, worlds: Array | None = None) -> Array:
        """``(A, D, B)`` observations of the learning players."""
        return self.observer.observe(self.state, worlds)

    def _may_kick(self) -> tuple[Array, Array]:
        """``(ball_free (B,), may_kick (22, B))``: a player may start a kick in play, or at its
        own team's set play once the ball is no longer pinned."""
        ops, s, t = self.ops, self.state, self.tables
        free = ball_free(ops, s, t, self.cfg)
        mode_team = t.mode_team[s.mode]
        own_set_play = t.is_set_play[s.mode] * ops.to_float(t.team_col * mode_team > 0)
        return free, free * (ops.to_float(s.mode == _PLAY_ON) + own_set_play)

    def masks(self) -> Array:
        """``(A, NUM_SKILLS, B)`` action masks of the learning players."""
        low = self.cfg.ball.radius + LOW_BALL_CLEARANCE
        return action_masks(self.ops, self.state, self.rows, self._may_kick()[1], self.kicks.reach, low)

    def global_state(self) -> Array:
        return global_state(self.ops, self.state, self.cfg, self._mode_onehot)

    def statistics(self, w: int) -> dict[str, Any]:
        """Match statistics of world ``w`` (goals, possession, shots, passes, rule events)."""
        s = self.state
        possession = float(s.possession_left[w] + s.possession_right[w])
        share = float(s.possession_left[w]) / possession if possession > 0 else 0.5
        return {
            "goals": {"left": int(s.score_left[w]), "right": int(s.score_right[w])},
            "possession": {"left": share, "right": 1.0 - share},
            "shots": {"left": int(s.shots_left[w]), "right": int(s.shots_right[w])},
            "passes": {"left": int(s.passes_left[w]), "right": int(s.passes_right[w])},
            "events": {e: int(v[w]) for e, v in s.events.items()},
            "time": float(s.time[w]),
        }
