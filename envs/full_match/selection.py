"""
# Full match: set-play selection

| Import | `from soccerzoo.envs import full_match_v0` |
|---|---|
| Creation | `full_match_v0.parallel_env(control="setplay", setplays=FILE)` |
| Actions | Discrete |
| Parallel API | Yes |
| Manual Control | No |
| Agents | `agents= ['left_selector']` (`self_play=True`: also `'right_selector'`) |
| Agents | 1 (2 with self-play) |
| Action Shape | () |
| Action Values | Discrete(C*): the cluster id (C* = 48 for the shipped library) |
| Observation Shape | (71,) |
| Observation Values | [-1, 1] |

The learning problem of *Learning by Demonstration of Coordinated Plans in Multiagent
Systems* (the seed's section 3.3): a team's *selector* picks, at each decision point, one
cluster of the organised set-play library (the seed's Equation 1, `A = {1, ..., C*}`, here
numbered from 0); case-based reasoning then picks the set play of that cluster that best
fits the situation (`soccerzoo.envs.full_match.setplays.casebase`), and the team's built-in
players execute it (`soccerzoo.envs.full_match.setplays.executor`). Between decisions the
match runs with both teams built in (the full match of `full_match_v0`, same physics,
referee and levels).

The library is a clustering artefact (`setplays=FILE`, written by `soccerzoo setplays
cluster`); by default the shipped one, the organised synthetic dataset of 382
demonstrations (`soccerzoo.envs.full_match.setplays`: the thesis's demonstrations are not
public, so SoccerZoo generates spectators' demonstrations of 14 documented play ideas).

### Decision points

A selector decides when its team, with no set play of its own running:

* is awarded a restart (kick-off, kick-in, corner, goal kick, free kick): an offensive
  play of that mode;
* sees the other team awarded one: a defensive play of that mode;
* wins the ball in play (its team touches it after the other did, in play, and has it at a
  player's feet within 2 s): an offensive `play_on` play; loses it that way: a defensive
  `play_on` play; both at least `min_decision_interval_s` (3 s) after its last play ended or
  its last decision;

and only where some cluster holds an applicable play (of that kind and play mode) within
reach (every player the play would take stands near its role's first position:
`setplays.casebase.REACH`, 6 m at restarts, 3 m in open play): the cluster ids that do are
`infos[agent]["action_mask"]`. A step of the environment runs
from one decision of any selector to the next (or the end of the match).

### Actions

`Discrete(C*)`: the cluster. An id outside `[0, C*)`, or not an integer, raises
`ValueError`. A masked-out cluster (none of its plays applies) runs no play: the team plays
on built in and the step's reward is 0. With `self_play=True` both teams have a selector;
an agent that is not at a decision point in a step (`infos[agent]["deciding"]` False, an
all-zero `action_mask`) must still send a valid id, which is ignored. Two references ignore
the actions: with `selection="builtin"` the team plays the plain full match, without set plays
and without decisions (a match is then one step); with `selection="case_based"` case-based
reasoning chooses among the whole library, without clusters.

*The team before learning.* The seed compares BahiaRT after training with "the original team
before training" (*BahiaRT'old*, its Table 1): the team as it played before the learned
selection policy existed. SoccerZoo reads that as its medium built-in team playing without
learned set-play selection: `selection="builtin"`, the plain team whose strength was
calibrated on Table 1 (`benchmark/results/full_match_levels.json`). That is the leaderboards'
`scripted` reference on the set-play track; case-based choice over the whole library is kept
beside it as the `casebased` reference.

### Opponents

`opponent` is a level name (every match against it) or a list or tuple of them, a rotation:
the seed trains one Q-network on 100 matches against each of three opponents, "alternating
the opponents to avoid overfitting", and evaluates it on 100 matches against each. Match `k`
is against `opponent[k % len(opponent)]`, where `reset(seed=s)` makes the match number `s`
and `reset()` without a seed the next one: seeds `s, s + 1, ...` (evaluation) and one seed
then plain resets (training) both alternate, and the opponent is a function of the seed. Each
level has its own simulation (its own random stream: world `j` of a batch seeded `s` for the
`j`-th level of the rotation). An unknown level, an empty list or a non-string raises
`ValueError`. `env.opponent` is the current match's level, `env.opponents` the rotation.

### Observations

In the selector's team frame (attacking `+x`), scaled into [-1, 1], as the seed lists them:
the positions of our 11 and their 11 players (x / 16 m, y / 11 m; 44), the ball's position
(2), the play mode (11, one-hot: our or their kick-off, kick-in, corner, goal kick, free kick,
or play on), the ball's field zone (the toolkit's 6 horizontal and 6 vertical bands, one-hot
each; 12), and the kind of decision (offensive, defensive; 2).

### Rewards

The seed's Equation 2, for each set play when it ends, to the selector that chose it:

`r = dx/|dx| x 2^|dx| x [1 + 10 (GS + GC) + 3 SS + FS / 2]`

with `dx` the ball's x (m, the team attacking `+x`) at the end of the play minus at the
decision (0 gives 0), GS / GC whether the team scored / conceded during the play, SS / FS
whether the play succeeded / failed (`soccerzoo.envs.full_match.setplay_reward`). Returns
range over many orders of magnitude (2^30 for a 30 m move); `reward_dx_scale` multiplies
`dx` before the formula (e.g. 0.2: a 30 m move gives 2^6), 1.0 (the default) is the seed's
exact form. Each step's reward sums the plays of that selector that ended in the step. The
seed's training episodes are single set plays; here the PettingZoo episode is the match and
each step one decision, so a discount of 0 reproduces the seed's setting.

A play *succeeds* when its last step's transition fires, its team scores or (defensive) its
team wins a restart; it *fails* on its abort condition, a step's abort time, 30 s, a goal
against or a new restart for the other team, and when it has lost the ball (an offensive
play whose ball the other team won or that has not had it for 1 s; a defensive play the ball
has escaped); half time, the end of the match and (an offensive play) a new restart of its
own team interrupt it (neither flag), and so does the executor abandoning a play that keeps
the ball but can no longer go on (its pass not on, its carrier pressed): the team plays on
without it. `dx` is taken
where play left the ball in the cycle the play ended, before the referee placed it for a
restart. See `soccerzoo.envs.full_match.setplays.executor`.

### Episodes, infos and details

One match (two halves of `half_time_s`), terminated at GameOver; `max_cycles=N` (PettingZoo's
limit on steps) truncates it after N decisions' steps. Every step (and at `reset`),
`infos[agent]` holds numbers only, under the same keys: `action_mask`, `deciding` (whether the
agent's action of this step is used), `decision_kind` (-1 none, else the index in
`DECISION_KINDS`: offensive, defensive), `decision_mode` (-1 none, else the index in
`DECISION_MODES`: the restart, or `play_on`), `play_mode_id` (see `full_match_v0.MODE_NAMES`),
`opponent` (the current match's index in `env.opponents`),
`score` (ours, theirs), `setplays_ended` and `setplays_succeeded` (the selector's plays that
ended in the step, and how many of them succeeded).

`env.details[agent]` holds the same by name: `action_mask`, `deciding`, `decision` (kind and
play mode, or None), `play_mode`, `opponent` (the level's name), `score` and `setplays`: the plays of that selector that
ended in the step, each a dict with `decision_step` (the step whose action chose it: in
self-play a play can end in a later step than the one it was chosen in), `name`, `idea`,
`cluster`, `similarity` (case-based reasoning's match of the play to the situation it started
in), `outcome` (`succeeded`, `failed`, `interrupted`), `reason`, `duration_s`,
`steps_done`, `delta_x`, `goal_scored`, `goal_conceded` and `reward`. At the end (or the
truncation), `match` holds the full match's statistics (goals, possession, shots, passes,
events, ball positions every 0.1 s for the seed's Figure 6 heat maps), the `result` (win,
draw, loss), the `opponent` level and `setplay_stats` (decisions, plays started, succeeded, failed, interrupted,
uses per cluster).

### Reference policies, measured

`python -m soccerzoo.benchmark.setplay_selection --seed 1000 --matches 150 --ideas` (2 x 300
s, the medium team with its selector on the left, the shipped library, seeds 1000-1149; 60
matches for the random cluster, 40 against strong; a 2-core AMD EPYC, shared), next to the
medium team without set plays (`full_match_levels --matches 200`, seed 1; `--policies
builtin` gives the same matches with standard errors; the environment plays this team with
`selection="builtin"`) and the seed's Table 1 (BahiaRT before learning):

| medium against | random cluster | case-based, whole library | no set plays | seed's Table 1 |
|---|---|---|---|---|
| weak | W32 D26 L2, 0.97 - 0.13 | W102 D46 L2, 1.11 - 0.08 | W134 D61 L5, 1.14 - 0.10 | W59 D41 L0, 0.87 - 0.00 |
| medium | W7 D36 L17, 0.42 - 0.58 | W26 D86 L38, 0.32 - 0.42 | W56 D104 L40, 0.43 - 0.39 | W16 D58 L26, 0.31 - 0.41 |
| strong | | W0 D0 L40, 0.10 - 7.90 | W0 D0 L100, 0.20 - 6.75 (seed 1000) | W0 D0 L100, 0.01 - 5.64 |

Mean goal difference a match and its standard error: against weak +0.83 +- 0.13 (random),
+1.03 +- 0.08 (case-based), +1.03 +- 0.07 (no set plays); against medium -0.17 +- 0.11,
-0.10 +- 0.07, +0.04 +- 0.07; against strong -7.80 +- 0.37 (case-based), -6.55 +- 0.23 (no
set plays, 100 matches).

About 19 (weak) to 23 (medium) plays a match start. Against the weak team case-based choice
over the whole library is as strong as the team without set plays; against the medium team
it is still weaker (by 0.14 +- 0.10 goals a match; 0.19 +- 0.09 against another 200 matches
without set plays, seed 0), against the strong one clearly. The defensive plays mostly
succeed (pressing 74-88%, zonal block 29-59%); the offensive ones rarely reach their last
step (0-3%): with the medium team's players (0.6 of NAO's speed, 3 x the kick errors) the
synthetic plays' later passes go to receivers that are still far from where the play wants
them or into space an opponent covers, so the executor hands the ball back to the team
(`no_pass`, `pressed`) instead of losing it. A selector has to learn which clusters help
where: there is room between the reference rows and the built-in team.

### Speed

`python -m soccerzoo.benchmark.throughput setplays` measures a match with set-play selection
(decisions/s), organising, generating and loading the library; the committed measurements,
with their machine, are the documentation's *Measured performance* page
(`benchmark/results/`).

### Arguments

``` python
full_match_v0.parallel_env(control="setplay", setplays=None, opponent="medium", team="medium",
                           half_time_s=300.0, selection="policy", self_play=False,
                           min_decision_interval_s=3.0, reward_dx_scale=1.0,
                           keep_case_history=False, max_cycles=None, render_mode=None)
```

`keep_case_history=True` keeps the case base's success histories from one match to the next
(the default starts every match afresh, so that `reset(seed)` replays exactly).

### Version History

* v0: first release.
"""

from __future__ import annotations

import copy
import numbers
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from gymnasium import spaces

from ..engine.batched import check_keywords
from ..engine.parallel import SoccerParallelEnv
from ..engine.validation import (
    check_action_keys,
    check_choice,
    check_finite_number,
    check_max_cycles,
    check_seed,
    excerpt,
)
from .agents import STATE_SIZE
from .config import LEVELS, TEAM_SIZE, FullMatchConfig, PlayMode
from .full_match import BALL_SAMPLE_CYCLES, MODE_NAMES, MatchViews, trace_capacity
from .setplays.artefact import SetplayClustering, load_clustering
from .setplays.casebase import REACH, CaseBase, Decision
from .setplays.executor import OWNER_RADIUS, Outcome, SetplayExecutor, mode_name, situation
from .setplays.language import HORIZONTAL_ZONES, VERTICAL_ZONES, field_zone
from .setplays.reward import setplay_reward
from .simulation import FullMatchSimulation

__all__ = [
    "SetplaySelectionEnv",
    "setplay_reward",
    "SELECTION_ARGUMENTS",
    "OBSERVATION_SIZE",
    "DECISION_KINDS",
    "DECISION_MODES",
    "SELECTIONS",
    "opponent_schedule",
]

_RESTARTS = ("kick_off", "kick_in", "corner", "goal_kick", "free_kick")
DECISION_KINDS = ("offensive", "defensive")  # infos' decision_kind
DECISION_MODES = (*_RESTARTS, "play_on")  # infos' decision_mode
OBSERVATION_SIZE = 4 * TEAM_SIZE + 2 + 2 * len(_RESTARTS) + 1 + len(HORIZONTAL_ZONES) + len(VERTICAL_ZONES) + 2
_GAME_OVER = int(PlayMode.GAME_OVER)
_PLAY_ON = int(PlayMode.PLAY_ON)
WIN_WAIT_S = 2.0  # s: how long a team that won the ball in play has to bring it under control
SELECTIONS = ("policy", "case_based", "builtin")


def opponent_schedule(opponent: Any) -> tuple[str, ...]:
    """The opponent levels ``opponent`` names, in the order the matches meet them: one level
    name (``"medium"``: every match) or a non-empty list or tuple of them (a rotation).
    ``ValueError`` naming the problem otherwise (an unknown level lists the known ones)."""
    if isinstance(opponent, str):
        return (check_choice("opponent", opponent, tuple(LEVELS)),)
    if not isinstance(opponent, (list, tuple)) or not opponent:
        raise ValueError(f"opponent must be a level name or a non-empty list of them, got {excerpt(opponent)}")
    for i, level in enumerate(opponent):
        if not isinstance(level, str):
            raise ValueError(f"opponent[{i}] must be a level name (one of {list(LEVELS)}), got {excerpt(level)}")
        check_choice(f"opponent[{i}]", level, tuple(LEVELS))
    return tuple(opponent)


@dataclass
class _Selector:
    """One side's selector: its pending decision, running play and statistics."""

    side: int
    agent: str | None  # None: the side has no selector
    decision: Decision | None = None
    mask: np.ndarray | None = None
    running: dict | None = None  # the play in progress: index, cluster, ball_x0, ...
    last_end_cycle: int = -(10**9)
    ended: list = field(default_factory=list)  # the plays that ended in the current step


class SetplaySelectionEnv(MatchViews, SoccerParallelEnv):
    """Set-play selection in the full match (PettingZoo Parallel API); see the module docs."""

    metadata = {"name": "full_match_setplay_v0", "render_modes": ["human", "rgb_array"], "render_fps": 50,
                "is_parallelizable": True}  # fmt: skip

    def __init__(
        self,
        render_mode: str | None = None,
        *,
        control: str = "setplay",
        setplays: Any = None,
        opponent: str | tuple[str, ...] | list[str] = "medium",
        team: str = "medium",
        half_time_s: float = 300.0,
        selection: str = "policy",
        self_play: bool = False,
        min_decision_interval_s: float = 3.0,
        reward_dx_scale: float = 1.0,
        keep_case_history: bool = False,
        max_cycles: int | None = None,
    ):
        super().__init__(render_mode)
        self.max_cycles = check_max_cycles(max_cycles)
        check_choice("control", control, ("setplay",))
        check_choice("selection", selection, SELECTIONS)
        for name, value in (("self_play", self_play), ("keep_case_history", keep_case_history)):
            if not isinstance(value, bool):
                raise ValueError(f"{name} must be True or False, got {value!r}")
        self.min_interval = check_finite_number("min_decision_interval_s", min_decision_interval_s)
        if not 0.0 <= self.min_interval <= 600.0:
            raise ValueError(f"min_decision_interval_s must lie in [0, 600], got {min_decision_interval_s!r}")
        self.dx_scale = check_finite_number("reward_dx_scale", reward_dx_scale)
        if not 0.0 < self.dx_scale <= 10.0:
            raise ValueError(f"reward_dx_scale must lie in (0, 10], got {reward_dx_scale!r}")
        self.selection, self.self_play, self.keep_case_history = selection, self_play, keep_case_history
        self.clustering: SetplayClustering = (
            setplays if isinstance(setplays, SetplayClustering) else load_clustering(setplays)
        )
        self.num_clusters = self.clustering.num_clusters
        self.opponents = opponent_schedule(opponent)
        self._levels = tuple(dict.fromkeys(self.opponents))  # each level once: one simulation each
        self._configs = {level: FullMatchConfig(controlled=(), opponent=level, team=team, half_time_s=half_time_s)
                         for level in self._levels}  # fmt: skip
        self._sims = {level: FullMatchSimulation(cfg, 1, trace_every=BALL_SAMPLE_CYCLES,
                                                 trace_capacity=trace_capacity(cfg))
                      for level, cfg in self._configs.items()}  # fmt: skip
        self._match_index = 0  # which match of the rotation the current one is (reset(seed) sets it to seed)
        self.opponent = self.opponents[0]  # the current match's opponent level
        self.config = self._configs[self.opponent]
        self._sim = self._sims[self.opponent]
        self._members = self.clustering.all_members()  # one pass: members(c) for every c is C x n
        self._labels = np.asarray(self.clustering.clusters)
        self._selectors = [_Selector(1, "left_selector"), _Selector(-1, "right_selector" if self_play else None)]
        self._case_bases = {sel.side: CaseBase(self.clustering.setplays, reach=REACH)
                            for sel in self._selectors if sel.agent}  # fmt: skip
        # the built-in team plays without set plays: no executor hooks, exactly the plain full match
        sides = () if selection == "builtin" else tuple(self._case_bases)
        self._executors_of = {level: {side: SetplayExecutor(sim, side).attach() for side in sides}
                              for level, sim in self._sims.items()}  # fmt: skip
        self._executors = self._executors_of[self.opponent]
        self.possible_agents = [sel.agent for sel in self._selectors if sel.agent]
        self.agents: list[str] = []
        box = spaces.Box(-1.0, 1.0, (OBSERVATION_SIZE,), np.float32)
        self.observation_spaces = {a: box for a in self.possible_agents}
        self.action_spaces = {a: spaces.Discrete(self.num_clusters) for a in self.possible_agents}
        self.state_space = spaces.Box(-1.0, 1.0, (STATE_SIZE,), np.float32)  # MatchViews.state()
        self._started = False
        self._renderer = None
        self._stats: dict[str, dict] = {}
        self._prev_last_team = 0.0
        self._won: tuple[int, int] | None = None  # (team, cycle) that won the ball in play, until it controls it
        self._steps = 0

    # -- PettingZoo API -----------------------------------------------------------------------
    def reset(self, seed: int | None = None, options: dict | None = None):
        seed = check_seed(seed)
        self._reset_options(options, ())
        if seed is not None:
            self._match_index = seed
        elif self._started:
            self._match_index += 1
        if seed is not None or not self._started:
            # every level's simulation: a later match without a seed continues its own stream
            for j, sim in enumerate(self._sims.values()):
                sim.seed(seed, first_world=j)
        self.opponent = self.opponents[self._match_index % len(self.opponents)]
        self.config, self._sim = self._configs[self.opponent], self._sims[self.opponent]
        self._executors = self._executors_of[self.opponent]
        self._sim.reset()
        self._started = True
        for side, ex in self._executors.items():
            ex.clear()
            if not self.keep_case_history:
                self._case_bases[side].reset_history()
        for sel in self._selectors:
            sel.decision, sel.mask, sel.running, sel.ended = None, None, None, []
            sel.last_end_cycle = -(10**9)
        self._stats = {a: _empty_stats(self.num_clusters) for a in self.possible_agents}
        self._prev_mode = int(self._sim.state.mode[0])
        self._prev_last_team = float(self._sim.state.last_team[0])
        self._won, self._steps = None, 0
        self.agents = list(self.possible_agents)
        done = self._advance()
        return self._observations(), self._infos(done)

    def step(self, actions: dict[str, Any]):
        if not self.agents:
            raise RuntimeError("step() called on a finished episode (or before reset()); call reset() first")
        check_action_keys(actions, self.agents)
        chosen = {a: self._cluster(a, actions[a]) for a in self.agents}
        for sel in self._selectors:
            if sel.agent is None or sel.decision is None:
                continue
            self._stats[sel.agent]["decisions"] += 1
            self._start(sel, chosen[sel.agent])
            sel.decision, sel.mask = None, None
        for sel in self._selectors:
            sel.ended = []
        self._steps += 1
        done = self._advance()
        rewards = {a: 0.0 for a in self.agents}
        for sel in self._selectors:
            if sel.agent is not None:
                rewards[sel.agent] = float(sum(e["reward"] for e in sel.ended))
        cut = not done and self.max_cycles is not None and self._steps >= self.max_cycles
        observations = self._observations()
        infos = self._infos(done, final=done or cut)
        terminations = dict.fromkeys(self.agents, done)
        truncations = dict.fromkeys(self.agents, cut)
        if done or cut:
            self.agents = []
        if self.render_mode == "human":
            self.render()
        return observations, rewards, terminations, truncations, infos

    # -- decisions -----------------------------------------------------------------------------
    def _cluster(self, agent: str, action: Any) -> int:
        if isinstance(action, np.ndarray) and action.shape == ():
            action = action.item()
        if isinstance(action, (bool, np.bool_)) or not isinstance(action, numbers.Integral):
            raise ValueError(f"action for agent {agent!r} must be an integer cluster id, got {action!r}")
        if not 0 <= int(action) < self.num_clusters:
            raise ValueError(
                f"action for agent {agent!r} must be a cluster id in [0, {self.num_clusters}), got {action!r}"
            )
        return int(action)

    def _start(self, sel: _Selector, cluster: int) -> None:
        """Start the play case-based reasoning picks in ``cluster`` (or the whole library)."""
        sit = situation(self._sim.state, sel.side)
        cases = self._case_bases[sel.side]
        if self.selection == "case_based":
            choice = cases.choose(sel.decision, sit)
        elif sel.mask[cluster]:
            choice = cases.choose(sel.decision, sit, self._members[cluster])
        else:
            choice = None  # a masked-out cluster: no play, the team plays on
        if choice is None:
            self._stats[sel.agent]["no_play"] += 1
            return
        self._executors[sel.side].start(choice.oriented)
        sp = choice.oriented.setplay
        sel.running = {
            "decision_step": self._steps,
            "index": choice.index,
            "cluster": int(self._labels[choice.index]),
            "name": sp.name,
            "idea": sp.idea,
            "ball_x0": sit.ball[0],
            "similarity": choice.similarity,
        }
        stats = self._stats[sel.agent]
        stats["started"] += 1
        stats["cluster_uses"][sel.running["cluster"]] += 1

    def _advance(self) -> bool:
        """Run cycles until a selector has a decision to make or the match is over; ``True`` at the end."""
        sim = self._sim
        s = sim.state
        while True:
            if int(s.mode[0]) == _GAME_OVER:
                return True
            sim.advance_cycle()
            s = sim.state
            for sel in self._selectors:
                if sel.agent is not None and sel.running is not None:
                    outcome = self._executors[sel.side].update()
                    if outcome is not None:
                        self._finish(sel, outcome)
            pending = self._detect_decisions()
            if pending or int(s.mode[0]) == _GAME_OVER:
                if int(s.mode[0]) == _GAME_OVER:  # plays still running end with the match
                    for sel in self._selectors:
                        if sel.running is not None:
                            outcome = self._executors[sel.side].update()
                            if outcome is not None:
                                self._finish(sel, outcome)
                    return True
                return False

    def _finish(self, sel: _Selector, outcome: Outcome) -> None:
        run, sel.running = sel.running, None
        # the ball where play left it this cycle, before the referee placed it for a restart
        ball_x = float(self._sim.ball_before_referee[0][0]) * sel.side
        dx = ball_x - run["ball_x0"]
        reward = setplay_reward(dx, outcome.goal_scored, outcome.goal_conceded, outcome.succeeded, outcome.failed,
                                dx_scale=self.dx_scale)  # fmt: skip
        self._case_bases[sel.side].record(run["index"], outcome.succeeded, outcome.failed)
        sel.last_end_cycle = self._sim.cycle
        entry = {
            "decision_step": run["decision_step"],
            "name": run["name"],
            "idea": run["idea"],
            "cluster": run["cluster"],
            "similarity": run["similarity"],
            "outcome": outcome.result,
            "reason": outcome.reason,
            "duration_s": outcome.duration_s,
            "steps_done": outcome.steps_done,
            "delta_x": dx,
            "goal_scored": outcome.goal_scored,
            "goal_conceded": outcome.goal_conceded,
            "reward": reward,
        }
        sel.ended.append(entry)
        stats = self._stats[sel.agent]
        stats[outcome.result] += 1
        stats["reward"] += reward

    def _detect_decisions(self) -> bool:
        """Mark the selectors at a decision point this cycle (see the module docs)."""
        if self.selection == "builtin":  # the team before learning: no set plays, no decisions
            return False
        s = self._sim.state
        mode = int(s.mode[0])
        last_team = float(s.last_team[0])
        new_mode = mode != self._prev_mode
        # the ball changes hands in play: a touch by the other team than the last one, in a cycle
        # that was already in play (not the taking of a restart); the decision waits until the
        # new team controls the ball (a low, slow ball at a player's feet), at most WIN_WAIT_S
        if mode != _PLAY_ON or new_mode:
            self._won = None
        elif last_team != 0.0 and self._prev_last_team != 0.0 and last_team != self._prev_last_team:
            self._won = (int(last_team), self._sim.cycle)
        won_by = 0
        if self._won is not None:
            team, since = self._won
            if last_team != team or self._sim.cycle - since > round(WIN_WAIT_S / 0.02):
                self._won = None
            elif _controls(s, team):
                won_by, self._won = team, None
        self._prev_mode, self._prev_last_team = mode, last_team
        name, team = mode_name(mode)
        pending = False
        interval = round(self.min_interval / 0.02)
        for sel in self._selectors:
            if sel.agent is None or sel.running is not None:
                continue
            decision = None
            if new_mode and name in _RESTARTS:
                decision = Decision("offensive" if team == sel.side else "defensive", name)
            elif won_by and self._sim.cycle - sel.last_end_cycle >= interval:
                decision = Decision("offensive" if won_by == sel.side else "defensive", "play_on")
            if decision is None:
                continue
            applicable = self._case_bases[sel.side].available(decision, situation(s, sel.side))
            mask = np.zeros(self.num_clusters, dtype=np.int8)
            mask[np.unique(self._labels[applicable])] = 1
            if not mask.any():
                continue
            sel.decision, sel.mask = decision, mask
            sel.last_end_cycle = self._sim.cycle  # the interval also runs from a decision
            pending = True
        return pending

    # -- observations and infos ----------------------------------------------------------------
    def _observations(self) -> dict[str, np.ndarray]:
        return {sel.agent: self._observe(sel) for sel in self._selectors if sel.agent is not None}

    def _observe(self, sel: _Selector) -> np.ndarray:
        sit = situation(self._sim.state, sel.side)
        obs = np.zeros(OBSERVATION_SIZE, dtype=np.float32)
        scale = np.asarray([16.0, 11.0])
        k = 0
        obs[k : k + 22] = (sit.ours / scale).ravel()
        k += 22
        obs[k : k + 22] = (sit.theirs / scale).ravel()
        k += 22
        obs[k : k + 2] = np.asarray(sit.ball) / scale
        k += 2
        if sit.mode in _RESTARTS:
            obs[k + _RESTARTS.index(sit.mode) + (0 if sit.mode_team > 0 else len(_RESTARTS))] = 1.0
        elif sit.mode == "play_on":
            obs[k + 2 * len(_RESTARTS)] = 1.0
        k += 2 * len(_RESTARTS) + 1
        h, v = field_zone(*sit.ball)
        obs[k + h] = 1.0
        obs[k + len(HORIZONTAL_ZONES) + v] = 1.0
        k += len(HORIZONTAL_ZONES) + len(VERTICAL_ZONES)
        if sel.decision is not None:
            obs[k + (0 if sel.decision.kind == "offensive" else 1)] = 1.0
        return np.clip(obs, -1.0, 1.0)

    def _infos(self, done: bool, final: bool | None = None) -> dict[str, dict]:
        """The step's numeric ``infos``; the full information goes to :attr:`details`.
        ``final`` (the match's statistics): at its end or its truncation (default ``done``)."""
        s = self._sim.state
        code = int(s.mode[0])
        left, right = int(s.score_left[0]), int(s.score_right[0])
        infos, self._details = {}, {}
        for sel in self._selectors:
            if sel.agent is None:
                continue
            ours, theirs = (left, right) if sel.side > 0 else (right, left)
            # a copy: the selector's own mask decides what the next step may start
            mask = sel.mask.copy() if sel.mask is not None else np.zeros(self.num_clusters, dtype=np.int8)
            decision = sel.decision
            infos[sel.agent] = {
                "action_mask": mask,
                "deciding": decision is not None,
                "decision_kind": -1 if decision is None else DECISION_KINDS.index(decision.kind),
                "decision_mode": -1 if decision is None else DECISION_MODES.index(decision.mode),
                "play_mode_id": code,
                "opponent": self._match_index % len(self.opponents),
                "score": np.array((ours, theirs), np.int64),
                "setplays_ended": len(sel.ended),
                "setplays_succeeded": sum(e["outcome"] == "succeeded" for e in sel.ended),
            }
            detail: dict[str, Any] = {
                "action_mask": mask,
                "deciding": decision is not None,
                "decision": None if decision is None else {"kind": decision.kind, "mode": decision.mode},
                "play_mode": MODE_NAMES[code],
                "opponent": self.opponent,
                "score": (ours, theirs),
                "setplays": [dict(entry) for entry in sel.ended],
            }
            if done if final is None else final:
                match = self._sim.statistics(0)
                match["ball_positions"] = self._sim.ball_trace(0)
                match["result"] = "win" if ours > theirs else ("loss" if ours < theirs else "draw")
                match["opponent"] = self.opponent
                match["setplay_stats"] = copy.deepcopy(self._stats[sel.agent])
                detail["match"] = match
            self._details[sel.agent] = detail
        return infos


def _controls(s: Any, team: int) -> bool:
    """Whether a standing player of ``team`` (+1 left) has the ball at its feet (world 0):
    within the executor's owner radius of a low ball slower than 1.5 m/s (a player of the other
    team may be as close: a contested ball counts)."""
    if float(s.bz[0]) > 0.3 or float(s.bvx[0]) ** 2 + float(s.bvy[0]) ** 2 > 1.5**2:
        return False
    rows = slice(0, TEAM_SIZE) if team > 0 else slice(TEAM_SIZE, 2 * TEAM_SIZE)
    dx, dy = s.x[rows, 0] - s.bx[0], s.y[rows, 0] - s.by[0]
    near = (dx * dx + dy * dy <= OWNER_RADIUS**2) & (s.down[rows, 0] <= 0.0)
    return bool(near.any())


def _empty_stats(num_clusters: int) -> dict[str, Any]:
    return {
        "decisions": 0,
        "started": 0,
        "no_play": 0,
        "succeeded": 0,
        "failed": 0,
        "interrupted": 0,
        "reward": 0.0,
        "cluster_uses": [0] * num_clusters,
    }


# the environment's keyword arguments, as its constructor declares them
SELECTION_ARGUMENTS = tuple(SetplaySelectionEnv.__init__.__kwdefaults__)


def check_selection_arguments(kwargs: dict[str, Any]) -> None:
    """``TypeError`` naming any keyword the selection environment does not take."""
    check_keywords("full_match_v0 (control='setplay')", kwargs, SELECTION_ARGUMENTS + ("render_mode",), ())
