"""
# Corner kick

| Import | `from soccerzoo.envs import corner_kick_v0` |
|---|---|
| Creation | `make("parallel", "soccerzoo/corner-kick-v0")` (after `import soccerzoo.envs`) |
| Actions | Continuous |
| Parallel API | Yes |
| Manual Control | No |
| Agents | `agents= ['crosser', 'kicker']` |
| Agents | 2 |
| Action Shape | macro: crosser (2,), kicker (5,); continuous: (5,) each |
| Action Values | [-1, 1] |
| Observation Shape | (23 + 5 x opponents,): (23,) without opponents, up to (48,) |
| Observation Values | [-2, 2] |
| State Shape | as the observation |
| State Values | [-2, 2] |
| Needs | `pip install 'soccerzoo[corner-kick]'` (pybullet) |

The FC Portugal corner kick of Pereira, *FCPortugal Multi-Robot Action Learning* (MSc thesis,
FEUP 2020, chapter 3), on the RoboCup 3D Soccer Simulation league's pitch with the ball in
3-D: a *crosser* standing near the ball at the corner spot crosses it into the box, and a
*kicker* runs into the box, waits for the ball and scores. Both are NAO-class humanoids of
the attacking team, modelled at the level of their skills (walk and run, kicks, falls), as
the seed's agents use FC Portugal's skills rather than joints.

### World

The league's pitch (30 x 20 m; goals 2.1 m wide, 0.8 m high, 0.6 m deep; penalty area 1.8 m
deep and 6 m wide) and ball (radius 0.042 m, 0.026 kg), 20 ms cycles. The ball starts at rest
on the league's corner spot (x = 14.958, y = +-5.483, the seed's [15, 6]).

Physics is pybullet's, headless (`DIRECT`), two 10 ms steps per cycle: a ground plane; posts
and crossbar as cylinders of radius 0.05 m (the ball bounces off them); nets as boxes with no
bounce (a ball that enters the goal stays in it; the back net is thick so that no shot
tunnels through it); the ball with its rolling resistance on the ground following the league's
measured model `dv/dt = -(v + 0.01 v^2)` (it rolls about `v0` metres from `v0` m/s; applied
exactly per step) and a light drag in the air. Its impacts on the ground are the ball model's
(:meth:`~soccerzoo.envs.engine.ball.BallModel.ground_impact`), solved at the moment of contact
rather than by Bullet (which resolves them a step late and returns up to 40% more height): it
bounces with the league's restitution 0.8 (a bounce reaches 0.61 of the drop height at 10 ms
steps, 0.64 in continuous time), lands for good when it comes down slower than 0.5 m/s, and
friction (0.5) works against any skid. A ground kick leaves the ball rolling; a lofted one
leaves it without spin, so that it skids where it lands. While it bounces the ball feels only
the air drag (the league's rolling law covers rolling), so a lofted kick carries further than
the same kick along the ground: launched at (10, 0, 1.5) m/s it comes to rest 10.9 m away,
against 9.5 m along the ground. Players are upright boxes of a NAO's size and mass (0.574 m
tall, 0.275 m wide, 0.20 m deep, 5.2 kg), driven kinematically: before each physics step a
player near the ball gets its position and velocity, so the ball meets moving bodies with the
right relative speed (a player walking into it pushes it on, a ball hitting a player bounces
off). Players pass through one another and through the goal frame; fallen players lie flat.

While the ball rolls on open ground with nobody within reach of it and away from the goal
frame, pybullet is not called: the same rolling model and the same integrator step it in
Python (the result matches pybullet's to within 5 mm over a 12 m roll; tested). Flight,
bounces and every contact go through pybullet. A ball at rest with nobody near costs nothing.

Skills (the parameters of :mod:`soccerzoo.envs.engine.skills`, the rules of the humanoid rule
book :mod:`soccerzoo.envs.engine.humanoid`, both shared with the full-match environment): an
omnidirectional walk (forward up to 0.7 m/s without risk, run up to 1.2 m/s; 0.4 m/s
sideways or backward; acceleration 1.5 m/s^2; turns up to 2 rad/s). Running faster than the
walk makes a player fall at up to 0.02 falls per second (quadratic in the excess speed); a
fallen player needs 1.5 s to get up, and an attempt fails with chance `get_up_failure`
(default 0), which costs another 1.5 s. A kick may start on a ball within the kick's reach
(0.35 m) of the player's centre, in front of it (within 90 degrees of its heading), low (its
centre at most 0.15 m above rolling height) and slower than 2 m/s; the player then stands
still for the setup time, and the kick meets the ball if it still lies within 0.45 m, in front
and low (else it misses). It sends the ball toward a target with errors that grow with the
distance (direction sigma 3-4 degrees, distance sigma 8-10%): the *short kick* (crosses,
clearances) rolls the ball to a point up to 14 m away after 0.4 s, falling in 5% of kicks; the
*controlled kick* (shots) aims 4 m past its target so that the ball arrives with pace, lifted
8 +- 6 degrees (it can go over the bar), after a 1.0 s setup, falling in 10% of kicks. A
*tap-in* is a walk (0.7 m/s) through the ball toward the target: the ball is pushed, not
kicked. Kick falls come after the contact.

### Agents and actions (`mode="macro"`, the seed's)

Each agent acts once; one `step` simulates the whole set play and ends the episode. Actions
map affinely from [-1, 1] onto these regions (canonical frame, see *Sides*):

* crosser `Box(2)`: the point it crosses to, between the kicker's start and the goal line
  (x from the kicker's start x to 14.9) and between the posts (|y| <= 1.05), as the seed
  constrains it. It walks to the ball, places itself behind it and plays a short kick.
* kicker `Box(5)`: where to run (inside the penalty area, x in [13.2, 14.9], |y| <= 3, never
  beyond the goal line), the orientation of the run (`pi * a`), and the kick target (or,
  with `finish="tap_in"`, where to walk the ball), x in [15.0, 15.6] (goal line to the back
  of the net), |y| <= 3. It runs to its point while the crosser walks to the ball, waits for
  the cross to settle (slower than 0.2 m/s), walks round behind the ball if need be and
  shoots with a controlled kick (or taps it in). A cross that settles more than
  `kicker_reach` (1.5 m) from the kicker is out of its "area of action": the set play failed.

### Agents and actions (`mode="continuous"`)

The same scene controlled every 20 ms cycle, up to 10 s. Each agent's `Box(5)`: forward
speed (a fraction of the run speed forward, of the backward speed backward), sideways speed,
turn rate, kick direction (within 45 degrees of the heading) and kick power; a positive power
starts a kick (the crosser's short kick, the kicker's controlled kick) meant to roll the ball
`power x 14 m`, if the rule book lets it start (the ball within 0.35 m, in front of the player,
low and slower than 2 m/s; see *World*).
While a kick is set up the player stands still. The crosser's first touch is its cross; a
second one before anyone else touches the ball is a foul (the league's double-touch rule).

### Observations

Per agent (canonical frame, normalised; values clipped to [-2, 2]): its own block and its
teammate's (x / 15, y / 10, cos and sin of the heading, vx and vy / 1.2 m/s, fallen, has
acted: crossed for the crosser, kicked or tapped for the kicker), the ball (x / 15, y / 10,
z / 0.8, velocity / 15 m/s), each opponent (goalkeeper first: x / 15, y / 10, cos, sin,
fallen) and the elapsed fraction of the time limit. In macro mode the reset observation is
what the agents decide on. `state()` is the crosser's view (crosser, kicker, ball, opponents,
time): the same information, globally.

### Rewards (the seed's)

At the end of the episode: crosser `-dist`, the distance from the ball to the kicker when the
cross was over (the ball settled, reached the kicker or an opponent, or left the pitch);
kicker `goalLine + posts`, where goalLine is 1 if the ball's centre crossed the goal line
(x > 15) after the kicker's action (or went into the goal), and posts is `+K` for a goal (in between the posts and
under the bar, by the league's rule) and `-K` otherwise (`post_reward`, K = 0.5). A goal is
worth 1.5, a shot wide or over 0.5, anything else -0.5; the seed's 1.42 is about nine goals
in ten. `env.details[agent]["reward_terms"]` holds the terms (they sum to the reward). In
continuous mode the same rewards come on the last step; with `shaping > 0` every step also
pays `shaping x (Phi(s') - Phi(s))` (the term `shaping` in `reward_terms`) with `Phi` =
-distance(ball, kicker) / 10 for the crosser (frozen when the cross is over) and
-distance(ball, goal centre) / 10 for the kicker, and `Phi = 0` in a terminal state (kept as it
is at a truncation): potential-based (Ng et al., 1999), so the best policy does not change.

### Episode end, `infos` and `details`

The episode ends on a goal, the ball leaving the pitch, the ball at rest after the kicker's
action, an opponent clearing the ball, a cross out of the kicker's reach (macro mode), a fall
before an agent's action (the seed's resets: the crosser before its kick, the kicker before its
shot; `end_on_fall`, on by default in macro mode only), or the time limit (20 s macro, 10 s
continuous: a truncation).

`infos[agent]` holds numbers only, with the same keys at `reset` and at every step (clients
such as TorchRL's `PettingZooWrapper` build their specs from the first infos): `side` (+1 or
-1), `outcome_id` (-1 until the episode ends, then the index of its outcome in
`corner_kick_v0.OUTCOMES`), `goal` (1.0 on a goal, else 0.0), `time` (simulated s) and
the agent's reward terms as `reward_<term>` (they sum to the reward: `reward_cross_distance`
for the crosser, `reward_goal_line` and `reward_posts` for the kicker, and `reward_shaping`
with `shaping > 0`; 0 until they are paid).

`env.details[agent]`, after each `reset` and `step`, holds everything about the episode,
numbers or not: `mode` and `side`, and on the last step `outcome` (one of `goal`,
`saved`, `wide`, `over`, `short`, `out`, `fall`, `foul`, `timeout`), `side`, `time`, `cross`
(where the cross ended and its distance to the kicker), `ball` (final position, greatest
height, path length, where it crossed the goal line after the kicker's action, last touch),
`kicks` (every kick: player, planned and executed direction, distance, elevation, speed),
`events` (kicks, missed kicks, touches, falls, get-ups and failed get-up attempts, the end),
`falls` and `touches` (per player),
`reward_terms` and, in macro mode, `action` (where the agent's action sent it: cross target;
run point, orientation, kick or tap target). Positions are canonical. Before the last step
`details[agent]["outcome"]` is `None`.

### Opponents

`goalkeeper=True` and `n_defenders` (0-4) add scripted opponents (:mod:`.opponents`); their
`difficulty` in [0, 1] sets their speed (`(0.4 + 0.6 d)` x the run speed) and how long after
a kick they react (`0.7 - 0.6 d` s). The goalkeeper keeps between ball and goal, dives at
shots within its reach and comes out for balls that settle near it; the first defender marks
the kicker, the others hold the near post, the penalty spot and the far post and clear balls
that stop in their zone. They start at least 2 m from the ball (the league's set-play
clearance). None by default, as in the seed.

### Sides

The corner is taken from either side, at random per episode (`side=None`) or fixed (`side=1`
or `-1`, also `reset(options={"side": ...})`). The scene is symmetric, so the episode is
simulated in the canonical frame (attacking +x, corner on the +y side) and only the picture
is mirrored: observations, actions and `infos` are canonical, `render()` shows the world.

### Reference policies and figures

`corner_kick_v0.scripted_actions(obs)`: the kicker runs to (13.7, 0.5) turned toward the far
post, the crosser crosses to (14.3, 0.4), just in front of it, the kicker shoots inside the
far post. `corner_kick_v0.scripted_continuous_actions(obs, cfg)` plays the same plan cycle by
cycle in continuous mode, from the observations (the plan takes 7-10 s, so a few episodes
reach the time limit). `corner_kick_v0.random_actions(env, rng)`: uniform actions. Over 500 episodes each
(`python -m soccerzoo.benchmark.corner_kick_reference`), goal rate [95% CI], mean kicker and
crosser reward:

| scene | scripted | random |
|---|---|---|
| no opponents | 93.2% [90.6, 95.1], 1.37, -1.01 | 14.0% [11.2, 17.3], -0.09, -2.29 |
| no opponents, tap-in | 90.6% [87.7, 92.9], 1.31, -1.01 | 11.0% [8.5, 14.0], -0.14, -2.29 |
| goalkeeper, d = 0.5 | 18.2% [15.1, 21.8], -0.13, -1.00 | 5.0% [3.4, 7.3], -0.32, -2.27 |
| goalkeeper + 2 defenders, d = 0.5 | 1.0% [0.4, 2.3], -0.48, -1.51 | 1.2% [0.6, 2.6], -0.46, -2.40 |
| goalkeeper + 4 defenders, d = 1 | 0.8% [0.3, 2.0], -0.48, -1.54 | 1.6% [0.8, 3.1], -0.45, -2.41 |
| continuous mode, no opponents | 94.6% [92.3, 96.3], 1.39, -0.75 | 0.0% [0.0, 0.8], -0.50, -5.75 |

The scripted set play does not try to beat a goalkeeper (who claims its cross); a defended
corner is for learners. Falls end 5-7% of macro episodes.

Speed: `python -m soccerzoo.benchmark.throughput corner_kick` measures macro episodes/s (random,
scripted, tap-in, defended) and continuous steps/s; the committed measurements, with their
machine, are the documentation's *Measured performance* page
(`benchmark/results/throughput_corner_kick.json`). A macro episode has 350-460 cycles of 20
ms; pybullet's `stepSimulation` is a small share of its time (the ball rolling on open ground
is stepped by the same model without it), the skills and rules in Python the rest (the walk
through the rule book's compiled twin, the same numbers at a third of the cost; the first
environment of a process loads it, about a second).

### Arguments

``` python
corner_kick_v0.parallel_env(mode="macro", finish="kick", side=None, n_defenders=0,
                            goalkeeper=False, difficulty=0.5, post_reward=0.5,
                            max_time=None, max_cycles=None, shaping=0.0, end_on_fall=None,
                            kicker_reach=1.5, physics_substeps=2, get_up_failure=0.0, render_mode=None,
                            pitch=ROBOCUP_3D, ball=ROBOCUP_BALL, player=NAO,
                            cross_kick=SHORT_KICK, shot=CONTROLLED_KICK, regions=Regions())
```

`mode`: `"macro"` (one decision per agent, the seed's) or `"continuous"` (every cycle).

`finish`: `"kick"` (controlled kick) or `"tap_in"` (walk the ball in), macro mode.

`side`: `None` (random per episode), `1` or `-1`.

`n_defenders`, `goalkeeper`, `difficulty`: scripted opponents (see above).

`post_reward`: K of the kicker's reward.

`max_time`: time limit in simulated seconds (default 20 macro, 10 continuous), rounded up to
whole 20 ms cycles.

`max_cycles`: PettingZoo's limit on steps (`pettingzoo.make(..., max_cycles=N)`): a
continuous episode is truncated after `max_cycles` 20 ms steps (or `max_time`, whichever comes
first); a macro episode is one step, which any `max_cycles` lets finish.

`shaping`: weight of the potential-based shaping (continuous mode).

`end_on_fall`: end the episode when an agent falls before its action (default: in macro mode).

`kicker_reach`: the kicker's area of action around its position, m.

`physics_substeps`: pybullet steps per 20 ms cycle, 2 to 16 (2: 10 ms steps; one 20 ms step
would let fast shots tunnel through the posts).

`get_up_failure`: chance that a fallen player's attempt to get up fails (it lies another get-up
time), 0 to 0.9; 0, FC Portugal's, by default (the full match sets it per team level).

`render_mode`: `None`, `"rgb_array"` (a top-down image of the attacking third) or `"human"`.

`pitch`, `ball`, `player`, `cross_kick`, `shot`, `regions`: the constants above, as
dataclasses (:class:`~soccerzoo.envs.engine.geometry.Pitch`,
:class:`~soccerzoo.envs.engine.ball.BallModel`, :class:`~soccerzoo.envs.engine.skills.PlayerSpec`,
:class:`~soccerzoo.envs.engine.skills.KickSpec`, :class:`~soccerzoo.envs.corner_kick.Regions`).

Bad input: a wrong shape, NaN or infinity in an action, a value that is not a real number
(a bool, a complex number, a string), or an action for an unknown or missing agent raises
`ValueError` naming the agent; finite values outside [-1, 1] are clipped; bad parameters raise
`ValueError` naming them, unknown keywords `TypeError`; seeds are `None` or integers in
0..2**63-1. `state()` before `reset()` raises `RuntimeError`; after `close()` (which
disconnects pybullet) `reset()` and `step()` raise `RuntimeError`.
The same seed and actions give bit-identical episodes, across runs and processes (tested).

### Version History

* v0: Initial release (SoccerZoo 0.1.0).
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import fields
from typing import Any

import numpy as np
from gymnasium import spaces

from ..engine.batched import check_keywords
from ..engine.league import FREE_KICK_DISTANCE, FREE_KICK_MOVE_DISTANCE
from ..engine.parallel import SoccerParallelEnv, aec_constructors
from ..engine.skills import KickSpec
from ..engine.validation import check_seed, check_started, named_actions, plain_int
from .config import AGENTS, OUTCOMES, CornerKickConfig, check_side
from .controllers import CrosserSkill, KickerSkill
from .observations import OBS_BOUND, global_state, obs_size, observe
from .opponents import GOALKEEPER_START, ZONES, OpponentTeam
from .simulation import Command, CornerKickSimulation

__all__ = [
    "CornerKickParallelEnv",
    "parallel_env",
    "raw_env",
    "env",
    "make_config",
    "macro_targets",
    "continuous_command",
    "RENDER_FPS",
]

RENDER_FPS = 50  # one frame per 20 ms cycle
ARGUMENTS = tuple(f.name for f in fields(CornerKickConfig))
ACTION_SIZE = {"macro": {"crosser": 2, "kicker": 5}, "continuous": {"crosser": 5, "kicker": 5}}
KICK_ANGLE = math.pi / 4  # continuous mode: kick directions within 45 degrees of the heading


def make_config(**kwargs: Any) -> CornerKickConfig:
    """Validated :class:`CornerKickConfig`; ``TypeError`` naming any unknown keyword."""
    check_keywords("corner_kick_v0", kwargs, ARGUMENTS, ())
    return CornerKickConfig(**{name: plain_int(value) for name, value in kwargs.items()})


def macro_targets(cfg: CornerKickConfig, agent: str, action: np.ndarray, kicker_start_x: float) -> dict[str, Any]:
    """Where a macro action sends its agent and the ball (canonical frame)."""
    reg = cfg.regions
    if agent == "crosser":
        return {"cross_target": reg.cross(kicker_start_x).map(float(action[0]), float(action[1]))}
    return {
        "run_point": reg.run.map(float(action[0]), float(action[1])),
        "orientation": math.pi * float(action[2]),
        ("kick_target" if cfg.finish == "kick" else "tap_target"): reg.kick.map(float(action[3]), float(action[4])),
    }


def continuous_command(cfg: CornerKickConfig, agent: str, heading: float, action: np.ndarray) -> Command:
    """A continuous-mode action as a :class:`Command`: forward, side, turn, kick direction, kick power."""
    spec = cfg.player
    a0, a1, a2, a3, a4 = (float(v) for v in action)
    forward = a0 * (spec.run_speed if a0 >= 0 else spec.back_speed)
    kick = None
    if a4 > 0:
        # the agent picks the power itself: no overshoot (the kick rolls power x max_distance m)
        kick_spec = _without_overshoot(cfg.cross_kick if agent == "crosser" else cfg.shot)
        kick = (heading + a3 * KICK_ANGLE, a4 * kick_spec.max_distance, kick_spec)
    return Command(forward, a1 * spec.side_speed, a2 * spec.turn_rate, kick)


@functools.lru_cache(maxsize=16)
def _without_overshoot(kick: KickSpec) -> KickSpec:
    return dataclasses.replace(kick, overshoot=0.0)


def sample_starts(cfg: CornerKickConfig, rng: np.random.Generator) -> dict[str, tuple[float, float, float]]:
    """Start positions and headings (canonical frame) for an episode."""
    reg, (bx, by) = cfg.regions, cfg.corner
    u = rng.random(8)
    cx = bx + reg.crosser_start_dx[0] + u[0] * (reg.crosser_start_dx[1] - reg.crosser_start_dx[0])
    cy = by + reg.crosser_start_dy[0] + u[1] * (reg.crosser_start_dy[1] - reg.crosser_start_dy[0])
    cy = min(cy, cfg.pitch.half_width - 0.3)
    kx, ky = reg.kicker_start.map(2 * u[2] - 1, 2 * u[3] - 1)
    starts = {
        "crosser": (cx, cy, math.atan2(by - cy, bx - cx)),
        "kicker": (kx, ky, math.atan2(by - ky, bx - kx)),
    }
    if cfg.goalkeeper:
        gx, gy = GOALKEEPER_START
        starts["goalkeeper"] = (gx, gy + 0.4 * (u[4] - 0.5), math.pi)
    for i in range(cfg.n_defenders):
        j = rng.random(2) - 0.5
        if i == 0:  # the marker starts goal-side of the kicker
            gx, gy = cfg.pitch.half_length - kx, -ky
            d = math.hypot(gx, gy) or 1.0
            x, y = kx + 0.8 * gx / d, ky + 0.8 * gy / d
        else:
            x, y = ZONES[i - 1][0] + 0.6 * j[0], ZONES[i - 1][1] + 0.6 * j[1]
        d = math.hypot(x - bx, y - by)
        if d < FREE_KICK_DISTANCE:  # the league's set-play rule: opponents within 2 m go to 2.5 m
            push = FREE_KICK_MOVE_DISTANCE / max(d, 1e-9)
            x, y = bx + (x - bx) * push, by + (y - by) * push
        starts[f"defender_{i}"] = (x, y, math.atan2(by - y, bx - x))
    return starts


class CornerKickParallelEnv(SoccerParallelEnv):
    """The two-agent corner kick (PettingZoo Parallel API); see the module docs."""

    metadata = {
        "name": "corner_kick_v0",
        "render_modes": ["human", "rgb_array"],
        "render_fps": RENDER_FPS,
        "is_parallelizable": True,
    }

    def __init__(self, render_mode: str | None = None, **kwargs: Any):
        super().__init__(render_mode)
        self.config = cfg = make_config(**kwargs)
        self._sim = CornerKickSimulation(cfg)
        self._rng: np.random.Generator | None = None
        self.possible_agents = list(AGENTS)
        self.agents: list[str] = []
        self._side = 1
        shaping = ("shaping",) if cfg.shaping else ()
        self._reward_terms = {"crosser": ("cross_distance", *shaping), "kicker": ("goal_line", "posts", *shaping)}
        box = spaces.Box(-OBS_BOUND, OBS_BOUND, (obs_size(cfg),), np.float32)
        self.observation_spaces = dict.fromkeys(AGENTS, box)
        self.action_spaces = {
            a: spaces.Box(-1.0, 1.0, (ACTION_SIZE[cfg.mode][a],), np.float32) for a in self.possible_agents
        }
        self.state_space = box
        self._side = 1
        self._team: OpponentTeam | None = None
        self._potential = (0.0, 0.0)
        self._renderer = None

    # -- PettingZoo API -----------------------------------------------------------------------
    def reset(self, seed: int | None = None, options: dict | None = None):
        self._check_open()
        seed = check_seed(seed)
        options = self._reset_options(options, ("side",))
        side = check_side(plain_int(options.get("side", self.config.side)))  # before anything changes
        if seed is not None or self._rng is None:
            self._rng = np.random.Generator(np.random.PCG64(seed))
        cfg, rng = self.config, self._rng
        self._side = int(side) if side is not None else (1 if rng.random() < 0.5 else -1)
        self._sim.reset(rng, sample_starts(cfg, rng))
        self._team = OpponentTeam(self._sim, cfg.difficulty)
        self._potential = self._potentials()
        self.agents = list(self.possible_agents)
        obs = observe(self._sim)
        self._details = {a: {"side": self._side, "mode": cfg.mode, "outcome": None} for a in self.agents}
        infos = {a: self._numeric_info(a, {}) for a in self.agents}
        if self.render_mode == "human":
            self.render()
        return dict(zip(self.agents, obs)), infos

    def step(self, actions: dict[str, Any]):
        self._check_open()
        if not self.agents:
            raise RuntimeError("step() called on a finished episode (or before reset()); call reset() first")
        cfg, sim = self.config, self._sim
        act = named_actions(actions, self.agents, {a: self.action_spaces[a].shape for a in self.agents})
        if cfg.mode == "macro":
            targets = self._run_macro(act)
        else:
            targets = {}
            commands = [continuous_command(cfg, a, p.h, act[a]) for a, p in zip(AGENTS, sim.players[:2])]
            sim.cycle(commands + self._team.commands())
        done = sim.done
        rewards = dict.fromkeys(AGENTS, 0.0)
        details: dict[str, dict[str, Any]] = {
            a: {"side": self._side, "mode": cfg.mode, "outcome": None} for a in AGENTS
        }
        shaping = dict.fromkeys(AGENTS, 0.0)
        if cfg.shaping:
            # potential-based: the potential of a terminal state is 0 (Ng et al. 1999), so the
            # shaping of an episode sums to a constant and cannot change the best policy
            terminal = done and sim.referee.outcome != "timeout"
            new = (0.0, 0.0) if terminal else self._potentials()
            shaping = {a: cfg.shaping * (n - o) for a, n, o in zip(AGENTS, new, self._potential)}
            self._potential = new
            for a in AGENTS:
                rewards[a] = shaping[a]
                details[a]["reward_terms"] = {"shaping": shaping[a]}
        if done:
            terms = self._final_rewards()
            for a in AGENTS:
                rewards[a] += sum(terms[a].values())
                if cfg.shaping:
                    terms[a]["shaping"] = shaping[a]
            summary = self._summary()
            for a in AGENTS:
                details[a].update(summary)
                details[a]["reward_terms"] = terms[a]
                if a in targets:
                    details[a]["action"] = targets[a]
        self._details = details
        infos = {a: self._numeric_info(a, details[a].get("reward_terms", {})) for a in AGENTS}
        obs = dict(zip(AGENTS, observe(sim)))
        truncated = done and sim.referee.outcome == "timeout"
        terminations = dict.fromkeys(AGENTS, done and not truncated)
        truncations = dict.fromkeys(AGENTS, truncated)
        if done:
            self.agents = []
        if self.render_mode == "human":
            self.render()
        return obs, rewards, terminations, truncations, infos

    def state(self) -> np.ndarray:
        """The global state (see the module docs); ``RuntimeError`` before :meth:`reset`. After
        :meth:`close` it still gives the last state (it does not need pybullet)."""
        check_started(bool(self._sim.players), "state")
        return global_state(self._sim)

    def _numeric_info(self, agent: str, terms: dict[str, float]) -> dict[str, float]:
        """``infos[agent]``: the same numeric keys at every step (see the module docs)."""
        outcome = self._sim.referee.outcome
        info = {
            "side": self._side,
            "outcome_id": -1 if outcome is None else OUTCOMES.index(outcome),
            "goal": 1.0 if outcome == "goal" else 0.0,
            "time": round(self._sim.t, 4),
        }
        for term in self._reward_terms[agent]:
            info[f"reward_{term}"] = terms.get(term, 0.0)
        return info

    def _check_open(self) -> None:
        """``RuntimeError`` once :meth:`close` has disconnected the pybullet client."""
        if self._sim.scene.cid is None:
            raise RuntimeError("corner_kick_v0 was closed; create a new environment")

    # -- internals ------------------------------------------------------------------------------
    def _run_macro(self, act: dict[str, np.ndarray]) -> dict[str, dict[str, Any]]:
        cfg, sim = self.config, self._sim
        kicker_x = sim.kicker_start[0]
        targets = {a: macro_targets(cfg, a, act[a], kicker_x) for a in AGENTS}
        crosser = CrosserSkill(sim, targets["crosser"]["cross_target"])
        kt = targets["kicker"]
        kicker = KickerSkill(sim, kt["run_point"], kt["orientation"], kt.get("kick_target", kt.get("tap_target")),
                             cfg.finish)  # fmt: skip
        c, k = sim.crosser, sim.kicker
        cross, kick, defend, cycle, ref = crosser.command, kicker.command, self._team.commands, sim.cycle, sim.referee
        if sim.opponents:
            while ref.outcome is None:
                cycle([cross(c), kick(k), *defend()])
        else:
            while ref.outcome is None:
                cycle([cross(c), kick(k)])
        return targets

    def _potentials(self) -> tuple[float, float]:
        sim = self._sim
        s, k = sim.ball, sim.kicker
        ref = sim.referee
        if ref.cross_end is not None:
            crosser = -ref.cross_end["distance_to_kicker"]
        else:
            crosser = -math.hypot(s[0] - k.x, s[1] - k.y)
        kicker = -math.hypot(s[0] - self.config.pitch.half_length, s[1])
        return crosser / 10.0, kicker / 10.0

    def _final_rewards(self) -> dict[str, dict[str, float]]:
        ref, K = self._sim.referee, self.config.post_reward
        # the seed's goalLine: the ball crossed the line after the kicker's action (or went in)
        goal_line = 1.0 if ref.crossed_goal_line else 0.0
        posts = K if ref.outcome == "goal" else -K
        return {
            "crosser": {"cross_distance": -ref.cross_end["distance_to_kicker"]},
            "kicker": {"goal_line": goal_line, "posts": posts},
        }

    def _summary(self) -> dict[str, Any]:
        sim = self._sim
        ref = sim.referee
        s = sim.ball
        return {
            "outcome": ref.outcome,
            "time": round(sim.t, 4),
            "cross": dict(ref.cross_end) if ref.cross_end else None,
            "ball": {
                "final": (s[0], s[1], s[2]),
                "max_height": ref.max_height,
                "path_length": ref.path_length,
                "goal_line_crossing": ref.goal_line_crossing,
                "last_touch": ref.last_touch,
            },
            "kicks": [dict(k) for k in ref.kicks],
            "events": [dict(e) for e in ref.events],
            "falls": {p.name: p.falls for p in sim.players if p.falls},
            "touches": {p.name: p.touches for p in sim.players if p.touches},
        }

    # -- rendering ------------------------------------------------------------------------------
    def _frame(self) -> np.ndarray:
        if self._renderer is None:
            from .rendering import CornerRenderer

            self._renderer = CornerRenderer(self.config)
        return self._renderer.frame(self._sim, self._side)

    def close(self) -> None:
        """Close the window and disconnect pybullet; ``reset()`` and ``step()`` then raise
        ``RuntimeError`` (closing twice is harmless)."""
        super().close()
        self._sim.close()
        self.agents = []


def parallel_env(**kwargs: Any) -> CornerKickParallelEnv:
    """The PettingZoo Parallel environment (see the module docs for the arguments)."""
    return CornerKickParallelEnv(**kwargs)


raw_env, env = aec_constructors(parallel_env)
