"""
# Full match (11 v 11)

| Import | `from soccerzoo.envs import full_match_v0` |
|---|---|
| Creation | `make("parallel", "soccerzoo/full-match-v0")` (after `import soccerzoo.envs`) |
| Actions | Discrete (default) or continuous |
| Parallel API | Yes |
| Manual Control | No |
| Agents | `agents= ['left_0', ..., 'left_10']` (parameter `controlled`: `"left"`, `"right"`, `"all"`, names) |
| Agents | 11 (1 to 22) |
| Action Shape | () discrete, (6,) continuous |
| Action Values | Discrete(16); [-1, 1] |
| Observation Shape | (66,) (42 + 6 `k_nearest`) |
| Observation Values | [-1, 1] |
| State Shape | (185,) |
| State Values | [-1, 1] |
| Batched API | `full_match_v0.batched_env(num_envs, num_threads=...)`: torch tensors, CPU threads |

A full match in the style of the RoboCup 3D Soccer Simulation league: the environment in
which the BahiaRT team of *Learning by Demonstration of Coordinated Plans in Multiagent
Systems* played its 100-match series, with its built-in opponents at three strengths. Eleven
NAO-class humanoids per side play two halves of `half_time_s` (300 s) on the league's
30 x 20 m pitch in 20 ms cycles (30,000 per match); the teams change ends at half time (as in
football; rcssserver3d keeps them on their sides, which on the symmetric pitch differs only
in the picture). Players stay within 1 m of the touch and goal lines.

Players are modelled at skill level, as a RoboCup team's behaviour layer sees them (the
same parameters as `corner_kick_v0`, `soccerzoo.envs.engine.skills`, and the same rules, the
humanoid rule book `soccerzoo.envs.engine.humanoid`): an
omnidirectional walk (NAO: 0.7 m/s forward without risk, runs up to 1.2 m/s with a growing
chance of falling, 0.4 m/s sideways and backward, 1.5 m/s^2, 2 rad/s; each level scales the
speeds), a dribble that keeps the ball at the feet at up to 60% of the walk speed, kicks of a
ball within reach in front of the player, low and slower than 2 m/s, set up standing still
for a setup time, with errors that grow with distance
(short pass along the ground, lofted long pass, shot; at most 14 m), falls from kicks, runs
and hard contacts (1.5 s on the ground, a get-up may fail), contacts between players (pushed
apart) and between players and the ball (restitution 0.8). The ball is 2.5-D: on the ground
it follows the league's rolling law (FC Portugal's measured `dv/dt = -(v + 0.01 v^2)`); kicked
up it flies with drag, lands and bounces (restitution 0.8, friction on the skid); it moves in
two 10 ms steps per cycle of the rule book's ball step (`engine.ball`), the same step the pybullet corner kick gives
its ball, so the same kick ends in the same place in both (tested: within 5 mm along the
ground, 2 cm for lofted kicks after all their bounces). It bounces off posts, crossbars and
players, tested along its path so that a fast ball cannot pass through them.
Each side's players take their level's parameters (see *Built-in teams*); learning players
take their side's (`team` for the left, `opponent` for the right).

### The referee

Every play mode the league uses, with rcssserver3d 0.7.3's rules and numbers: BeforeKickOff,
KickOff (coin toss; the other team kicks off the second half and the conceding team after a
goal), PlayOn, KickIn, CornerKick, GoalKick, FreeKick, Goal (3 s pause) and GameOver, for
each side (`env.details[agent]["play_mode"]` gives the league's name). A goal needs the whole ball over
the line between the posts and under the bar. Over a touch line: kick-in for the other team
where the ball left. Over a goal line: corner kick (from the league's spot, 14.958 x 5.483)
or goal kick (from 14 x 0, play on once the ball leaves the area). Kick-offs, kick-ins and
free kicks are indirect (a goal from them without another touch gives a goal kick instead);
at a kick-off everybody stays in their half and the other team outside the centre circle; at
the other set plays the ball is held for 1 s and opponents closer than 2 m are moved to
2.5 m (out of the area at a goal kick). The taker may not touch the ball again before
another player (free kick to the opponents); a corner or goal kick sent straight into the
taker's own goal is no goal (a corner for the other team); a set play still on after 15 s is
a drop ball; a team with more than 3 players in its own penalty area has the ones who
entered moved out (a field player, if the goalkeeper was the one too many); a player lying
longer than 15 s (goalkeeper 30 s) is beamed off the pitch. Offside and the
optional pass mode are off, as in the league. Each rule is a function in
`soccerzoo.envs.full_match.referee`; every event is counted in `infos`.

### Built-in teams

Non-learning players are driven by a scripted team in the spirit of BahiaRT's Tactical
Intelligence Center (`soccerzoo.envs.full_match.team`): static roles by number (goalkeeper,
four defenders, three midfielders, three forwards), formation positions that shift with the
ball, the two players nearest the ball chasing it (`PositionBallGoal`), the ball carrier
shooting in range, passing to a better-placed free teammate or dribbling, defenders guarding
their sector and marking, forwards running toward the end line in possession, and a
goalkeeper that stands across from the ball and dives. `opponent="weak" | "medium" |
"strong"` sets the right team's level, `team` the left team's: levels differ in speed, kick
accuracy and setup time, reaction time (decisions every 10, 4 or 1 cycles), fall and get-up
rates, shooting range and decisions (only the strong team passes in open play; every team
passes from its set plays).

Measured strength: `python -m soccerzoo.benchmark.full_match_levels` plays 200 full matches of
2 x 300 s per pairing, the medium team on the left (about a minute a pairing on one core); the
committed table (`benchmark/results/full_match_levels.json`, with its commit and date) is on
this environment's documentation page, next to the seed's Table 1 (BahiaRT before learning
against a weaker, a similar and a stronger team). It reproduces the table's shape: medium wins
most matches against weak and concedes almost nothing, draws about half against its equal with
under half a goal a side, and loses nearly every match against strong by several goals. Most
goals come from long lofted kicks and clearances rather than from close-range shots (about one
shot a match per side between medium teams). The levels' parameters are in
`soccerzoo.envs.full_match.config.LEVELS`: weak players move at 0.5 of NAO's speeds with
3 x the kick errors and 3.6 x the kick setup time, decide every 10 cycles and do not pass;
medium at 0.6, 3 x, 1.5 x, every 4 cycles, no open-play passes; strong at 1.4, 0.6 x, 0.6 x,
every cycle, passing, with a 9 m shooting range.

### Observations

Egocentric per agent, in its team's frame (attacking `+x`), scaled into [-1, 1]: its own
position, heading, velocity and state (8); the ball relative and absolute, its height,
velocity and whether it is within kicking reach (8); the `k_nearest` nearest teammates and
opponents (relative position, standing; 3 each); the play mode from the team's point of view
(15 categories, one-hot); match time, half and time in the mode (3); the score (3); role and
number (5). The full table is in `soccerzoo.envs.full_match.observations`. `state()` is the
global state (ball, all 22 players, play mode, time, score: 185 floats) for centralised
critics.

### Actions

`action_type="discrete"` (default), `Discrete(16)`: `idle`, `move_e` ... `move_se` (walk
toward one of 8 compass directions of the team frame, `e` toward the opponent goal),
`chase_ball`, `dribble`, `short_pass` (along the ground to the nearest teammate more than
2.5 m away), `long_pass` (lofted, to the most advanced teammate within 14 m), `shoot` (at the
side of the goal away from the keeper), `mark` (goal-side of the nearest opponent),
`formation` (the built-in team's home position). The kick skills need the ball within reach
and the right to play it; `infos[agent]["action_mask"]` says when they are available (a
masked kick skill walks to the ball instead).

`action_type="continuous"`, `Box(-1, 1, (6,))`: forward, sideways and turning velocity as
fractions of the player's fastest, a kick trigger (> 0), the kick's direction relative to the
heading (times pi) and its power (-1..1 for a 0..14 m roll along the ground). Finite values
outside [-1, 1] are clipped, however large; NaN, infinities, bools, complex numbers, strings,
a wrong shape or type, an out-of-range skill (or a float or bool for a skill) or an action for
an unknown or finished agent raise `ValueError`. Seeds are `None` or integers in 0..2**63-1
(Python or NumPy); `state()` before `reset()` raises `RuntimeError`.

Each environment step is `cycles_per_step` cycles (default 1, 20 ms) with the same actions.

### Rewards

Per agent, `goal_reward` (1) for each goal its team scores and minus that for each one it
concedes, plus `shaping` (default 0) times the ball's progress toward the goal it attacks (in
pitch lengths; jumps at restarts are not counted). `env.details[agent]["reward_terms"]` has both
terms.

### Episodes, infos and details

A match ends (`terminations` all True) at GameOver, after two halves; `max_cycles=N` (PettingZoo's
limit on steps) truncates it after N steps instead. Every step (and at `reset`),
`infos[agent]` holds numbers only, under the same keys, so that clients which build specs from
the first infos (TorchRL's `PettingZooWrapper`, Gymnasium's vector envs) work: `play_mode_id`
(the play mode's code: `full_match_v0.MODE_NAMES[id]` is the league's name), `score` (ours,
theirs; int64), `rule_events` (how many of each rule event the step had, in the order of
`full_match_v0.EVENTS`), the reward terms `reward_goal` and `reward_ball_progress` and, for
discrete actions, `action_mask`.

`env.details[agent]` has the same information by name: `reward_terms`, `play_mode`, `score`,
`events` (the rule events of the step, e.g. `["kick_in"]`) and `action_mask`; at the end of a
match (or at its truncation) it also holds `match`: goals, possession, shots, passes and event
counts of both teams, and `ball_positions`, the ball's (x, y) every 0.1 s in the left team's
attacking frame, for heat maps like the seed's Figure 6. The batched API reports each step's
rule events and, for matches that end, their statistics in `info["final"]` (see
`soccerzoo.envs.full_match.batched`).

### Arguments

``` python
full_match_v0.parallel_env(controlled="left", action_type="discrete", opponent="medium",
                           team="medium", half_time_s=300.0, k_nearest=4, shaping=0.0,
                           goal_reward=1.0, cycles_per_step=1, max_cycles=None,
                           render_mode=None)
```

`control="players"` (the default) gives this environment; `control="setplay"` the set-play
selection environment of the seed's section 3.3 (one selector per team picks clusters of an
organised set-play library), documented in `soccerzoo.envs.full_match.selection`.

### Speed

`python -m soccerzoo.benchmark.throughput full_match` measures the ParallelEnv (22 agents,
random skills or continuous actions), the batched API at several batch sizes and a 10-minute
match of built-in teams; the committed measurements, with their machine, are the
documentation's *Measured performance* page (`benchmark/results/throughput_full_match.json`).
The match runs on the compiled engine under `vsss_v0`: every cycle of every world (the built-in
teams, the agents' actions, physics, referee, rewards, observations and masks) is Numba kernel
code (`cycle.py`), one call per step for one world or a batch shared out over CPU threads.

### Version History

* v0: first release.
"""

from __future__ import annotations

import numbers
from typing import Any

import numpy as np
from gymnasium import spaces

from ..engine.batched import check_keywords
from ..engine.parallel import SoccerParallelEnv, aec_constructors
from ..engine.validation import (
    check_action_keys,
    check_choice,
    check_max_cycles,
    check_seed,
    check_started,
    named_actions,
    plain_int,
)
from .agents import STATE_SIZE
from .config import AGENTS, SKILLS, TEAM_SIZE, FullMatchConfig, PlayMode
from .simulation import CONTINUOUS_SIZE, NUM_SKILLS, FullMatchSimulation
from .state import EVENTS

__all__ = [
    "FullMatchParallelEnv",
    "parallel_env",
    "raw_env",
    "env",
    "make_config",
    "check_arguments",
    "resolve_controlled",
    "RENDER_FPS",
    "MODE_NAMES",
]

RENDER_FPS = 50
BALL_SAMPLE_CYCLES = 5  # ball positions for heat maps every 0.1 s
_MODE_NAMES = {
    PlayMode.BEFORE_KICK_OFF: "BeforeKickOff",
    PlayMode.KICK_OFF_LEFT: "KickOff_Left",
    PlayMode.KICK_OFF_RIGHT: "KickOff_Right",
    PlayMode.PLAY_ON: "PlayOn",
    PlayMode.KICK_IN_LEFT: "KickIn_Left",
    PlayMode.KICK_IN_RIGHT: "KickIn_Right",
    PlayMode.CORNER_KICK_LEFT: "corner_kick_left",
    PlayMode.CORNER_KICK_RIGHT: "corner_kick_right",
    PlayMode.GOAL_KICK_LEFT: "goal_kick_left",
    PlayMode.GOAL_KICK_RIGHT: "goal_kick_right",
    PlayMode.OFFSIDE_LEFT: "offside_left",
    PlayMode.OFFSIDE_RIGHT: "offside_right",
    PlayMode.GAME_OVER: "GameOver",
    PlayMode.GOAL_LEFT: "Goal_Left",
    PlayMode.GOAL_RIGHT: "Goal_Right",
    PlayMode.FREE_KICK_LEFT: "free_kick_left",
    PlayMode.FREE_KICK_RIGHT: "free_kick_right",
    PlayMode.DIRECT_FREE_KICK_LEFT: "direct_free_kick_left",
    PlayMode.DIRECT_FREE_KICK_RIGHT: "direct_free_kick_right",
    PlayMode.PASS_LEFT: "pass_left",
    PlayMode.PASS_RIGHT: "pass_right",
}
MODE_NAMES = tuple(_MODE_NAMES[m] for m in sorted(PlayMode))  # the league's wire names by code


def trace_capacity(cfg: FullMatchConfig) -> int:
    """Ball samples a whole match holds: one every :data:`BALL_SAMPLE_CYCLES` cycles of the
    clock, and slack for the cycles before each half's kick-off, which the clock does not count."""
    return (2 * cfg.half_cycles) // BALL_SAMPLE_CYCLES + 16


def resolve_controlled(controlled: Any) -> tuple[str, ...]:
    """The learning players named by ``controlled`` (``"left"``, ``"right"``, ``"all"``, a name or a list)."""
    groups = {"left": AGENTS[:TEAM_SIZE], "right": AGENTS[TEAM_SIZE:], "all": AGENTS}
    if isinstance(controlled, str):
        return tuple(groups.get(controlled, (controlled,)))
    try:
        names = tuple(controlled)
    except TypeError as err:
        raise ValueError(
            f"controlled must be 'left', 'right', 'all' or a list of player names, got {controlled!r}"
        ) from err
    bad = [n for n in names if not isinstance(n, str)]
    if bad:
        raise ValueError(f"controlled must list player names (strings), got {bad}")
    return names


def make_config(
    *,
    controlled: Any = "left",
    action_type: str = "discrete",
    opponent: str = "medium",
    team: str = "medium",
    half_time_s: float = 300.0,
    k_nearest: int = 4,
    shaping: float = 0.0,
    goal_reward: float = 1.0,
    cycles_per_step: int = 1,
) -> FullMatchConfig:
    """Validated :class:`FullMatchConfig` from the environment's keyword arguments."""
    names = resolve_controlled(controlled)
    if not names:
        raise ValueError("controlled must name at least one player")
    return FullMatchConfig(
        controlled=names,
        action_type=action_type,
        opponent=opponent,
        team=team,
        half_time_s=half_time_s,
        k_nearest=plain_int(k_nearest),
        shaping=shaping,
        goal_reward=goal_reward,
        cycles_per_step=plain_int(cycles_per_step),
    )


ARGUMENTS = tuple(make_config.__kwdefaults__)


def check_arguments(kwargs: dict[str, Any], extra: tuple[str, ...] = ("render_mode",)) -> None:
    """``TypeError`` naming any keyword that is not an argument of the environment."""
    check_keywords("full_match_v0", kwargs, ARGUMENTS, extra)


def action_space(cfg: FullMatchConfig) -> spaces.Space:
    if cfg.action_type == "discrete":
        return spaces.Discrete(NUM_SKILLS)
    return spaces.Box(-1.0, 1.0, (CONTINUOUS_SIZE,), np.float32)


def skill_index(agent: str, action: Any) -> int:
    """A discrete action as an ``int`` in ``[0, 16)``, or ``ValueError`` naming the agent."""
    if isinstance(action, np.ndarray) and action.shape == ():
        action = action.item()
    if isinstance(action, (bool, np.bool_)) or not isinstance(action, numbers.Integral):
        raise ValueError(
            f"action for agent {agent!r} must be an integer skill index in [0, {NUM_SKILLS}), got {action!r}"
        )
    if not 0 <= int(action) < NUM_SKILLS:
        raise ValueError(
            f"action for agent {agent!r} must be in [0, {NUM_SKILLS}) (skills {list(SKILLS)}), got {action!r}"
        )
    return int(action)


def skill_indices(actions: dict[str, Any], agents: list[str]) -> np.ndarray:
    """The agents' discrete actions as a ``(1, A)`` int64 array (checked as :func:`skill_index`)."""
    values = [actions[a] for a in agents]
    common = all(type(v) is int or isinstance(v, np.integer) for v in values)  # checked at once
    if common and all(0 <= v < NUM_SKILLS for v in values):
        return np.asarray(values, dtype=np.int64).reshape(1, -1)
    return np.array([[skill_index(a, v) for a, v in zip(agents, values)]], dtype=np.int64)


class MatchViews:
    """The global state and the rendered frame of a one-world full match (``self._sim``,
    ``self.config``, ``self._renderer``; ``self._started`` is False until the first reset):
    shared by both full-match environments."""

    def state(self) -> np.ndarray:
        """The global state ``(185,)`` (see the module docs); ``RuntimeError`` before ``reset()``."""
        check_started(self._started, "state")
        return self._sim.global_state()[0]

    def _frame(self) -> np.ndarray:
        if self._renderer is None:
            from .rendering import MatchRenderer

            self._renderer = MatchRenderer(self.config)
        return self._renderer.frame(self._sim.state, 0)


class FullMatchParallelEnv(MatchViews, SoccerParallelEnv):
    """The full match (PettingZoo Parallel API); see the module docs."""

    metadata = {"name": "full_match_v0", "render_modes": ["human", "rgb_array"], "render_fps": RENDER_FPS,
                "is_parallelizable": True}  # fmt: skip

    def __init__(self, render_mode: str | None = None, max_cycles: int | None = None, **kwargs: Any):
        super().__init__(render_mode)
        check_arguments(kwargs, extra=("render_mode", "max_cycles"))
        self.max_cycles = check_max_cycles(max_cycles)
        self.config = make_config(**kwargs)
        self._steps = 0
        self._sim = FullMatchSimulation(self.config, 1, trace_every=BALL_SAMPLE_CYCLES,
                                        trace_capacity=trace_capacity(self.config))  # fmt: skip
        self._started = False
        self.possible_agents = list(self.config.controlled)
        self.agents: list[str] = []
        obs_box = spaces.Box(-1.0, 1.0, (self._sim.observation_size,), np.float32)
        self.observation_spaces = {a: obs_box for a in self.possible_agents}
        self.action_spaces = {a: action_space(self.config) for a in self.possible_agents}
        self.state_space = spaces.Box(-1.0, 1.0, (STATE_SIZE,), np.float32)
        self._discrete = self.config.action_type == "discrete"
        self._latest: tuple | None = None  # what the latest reset or step knows, for details
        self._sides = [1.0 if AGENTS.index(a) < TEAM_SIZE else -1.0 for a in self.possible_agents]
        self._renderer = None

    # -- PettingZoo API -----------------------------------------------------------------------
    def reset(self, seed: int | None = None, options: dict | None = None):
        seed = check_seed(seed)
        self._reset_options(options, ())
        if seed is not None or not self._started:
            self._sim.seed(seed)
        obs = self._sim.reset()[0]
        self._started = True
        self._steps = 0
        self.agents = list(self.possible_agents)
        observations = {a: obs[i] for i, a in enumerate(self.agents)}
        infos = self._infos(None, [], final=False)
        if self.render_mode == "human":
            self.render()
        return observations, infos

    def step(self, actions: dict[str, Any]):
        if not self.agents:
            raise RuntimeError("step() called on a finished episode (or before reset()); call reset() first")
        agents = self.agents
        if self._discrete:
            check_action_keys(actions, agents)
            act = skill_indices(actions, agents)
        else:
            checked = named_actions(actions, agents, dict.fromkeys(agents, (CONTINUOUS_SIZE,)))
            act = np.stack([checked[a] for a in agents]).astype(np.float64)[None]
        res = self._sim.step(act)
        self._steps += 1
        obs = res.obs[0]
        reward = res.reward[0].tolist()
        done = bool(res.done[0])
        cut = not done and self.max_cycles is not None and self._steps >= self.max_cycles
        events = [e for k, e in enumerate(EVENTS) if res.events[0, k] > 0]
        observations = {a: obs[i] for i, a in enumerate(agents)}
        rewards = {a: reward[i] for i, a in enumerate(agents)}
        infos = self._infos(res, events, final=done or cut)
        terminations = dict.fromkeys(agents, done)
        truncations = dict.fromkeys(agents, cut)
        if done or cut:
            self.agents = []
        if self.render_mode == "human":
            self.render()
        return observations, rewards, terminations, truncations, infos

    def _infos(self, res: Any, events: list[str], final: bool) -> dict[str, dict]:
        """The step's numeric ``infos``; what :attr:`details` holds is kept to be built when asked for."""
        s = self._sim.state
        code = int(s.mode[0])
        score = np.array((int(s.score_left[0]), int(s.score_right[0])), np.int64)
        scores = {1.0: score, -1.0: score[::-1].copy()}
        masks = self._sim.last_masks[0].astype(np.int8) if self._discrete else None
        if res is not None:
            goal, progress = res.terms["goal"][0].tolist(), res.terms["ball_progress"][0].tolist()
            counts = res.events[0].astype(np.int64)
        else:
            goal = progress = [0.0] * len(self.possible_agents)
            counts = np.zeros(len(EVENTS), np.int64)
        agents = self.possible_agents if res is None else self.agents
        infos = {}
        for i, a in enumerate(agents):
            info: dict[str, Any] = {"play_mode_id": code, "score": scores[self._sides[i]].copy(),
                                    "rule_events": counts.copy(), "reward_goal": goal[i],
                                    "reward_ball_progress": progress[i]}  # fmt: skip
            if masks is not None:
                info["action_mask"] = masks[i]
            infos[a] = info
        match = None
        if final:
            match = self._sim.statistics(0)
            match["ball_positions"] = self._sim.ball_trace(0)
        self._latest = (agents, code, events, goal, progress, masks, match)
        return infos

    @property
    def details(self) -> dict[str, dict[str, Any]]:
        """Per agent: ``reward_terms``, ``play_mode`` (the league's name), ``score`` (ours,
        theirs), ``events`` (this step's rule events by name), ``action_mask`` (discrete actions)
        and, on the last step, ``match`` (the match statistics and ball positions). Built when
        asked for, so a step that nobody reads the details of costs nothing more."""
        if self._latest is None:
            return {}
        agents, code, events, goal, progress, masks, match = self._latest
        s = self._sim.state
        left, right = int(s.score_left[0]), int(s.score_right[0])
        out = {}
        for i, a in enumerate(agents):
            detail: dict[str, Any] = {"reward_terms": {"goal": goal[i], "ball_progress": progress[i]},
                                      "play_mode": MODE_NAMES[code], "events": list(events),
                                      "score": (left, right) if self._sides[i] > 0 else (right, left)}  # fmt: skip
            if masks is not None:
                detail["action_mask"] = masks[i]
            if match is not None:
                detail["match"] = match
            out[a] = detail
        return out

    @property
    def play_mode(self) -> str:
        """The league's name of the current play mode."""
        return MODE_NAMES[int(self._sim.state.mode[0])]


def parallel_env(**kwargs: Any) -> SoccerParallelEnv:
    """The PettingZoo Parallel environment (see the module docs for the arguments).

    ``control="players"`` (the default) gives per-player control (:class:`FullMatchParallelEnv`);
    ``control="setplay"`` set-play selection (:class:`~.selection.SetplaySelectionEnv`).
    """
    control = kwargs.get("control", "players")
    check_choice("control", control, ("players", "setplay"))
    if control == "setplay":
        from .selection import SetplaySelectionEnv, check_selection_arguments

        check_selection_arguments(kwargs)
        return SetplaySelectionEnv(**kwargs)
    kwargs.pop("control", None)
    return FullMatchParallelEnv(**kwargs)


raw_env, env = aec_constructors(parallel_env)
