"""
# VSSS attacker

| Import | `from soccerzoo.envs import vsss_v0` |
|---|---|
| Creation | `make("parallel", "soccerzoo/vsss-v0")` (after `import soccerzoo.envs`) |
| Actions | Continuous |
| Parallel API | Yes |
| Manual Control | No |
| Agents | `agents= ['blue_0']` (any subset of the six robots, parameter `controlled`) |
| Agents | 1 (1 to 6) |
| Action Shape | (2,) |
| Action Values | [-1, 1] |
| Observation Shape | (21,) (`obs="egocentric"`), (40,) (`obs="rsoccer"`) |
| Observation Values | [-1, 1] (egocentric), [-1.2, 1.2] (rsoccer) |
| State Shape | (47,) |
| State Values | [-1.2, 1.2] |
| Batched API | `vsss_v0.batched_env(num_envs, device, num_threads=None)`: torch tensors, CPU or CUDA |

An IEEE Very Small Size Soccer match on rSoccer's 3v3 field, set up as the attacker task
of *A comparison between deep reinforcement learning methods applied to the control of a
mobile robot in a Very Small Size Soccer environment* (SAC vs DDPG with curriculum
difficulty): a learning robot must score against built-in opponents whose strength grows
with a difficulty in [0, 1].

The arena is 1.50 x 1.30 m inside walls, with 45-degree corner walls, goals 0.40 m wide and
0.10 m deep, and 0.70 x 0.15 m goal areas. Six differential-drive robots (three blue,
attacking +x; three yellow, attacking -x) and a golf ball move in 2-D: robots are discs of
0.075 m diameter driven by two wheels (rim speed capped at 1.198 m/s by rSoccer's 440 rpm,
commands under 0.05 m/s ignored, traction-limited acceleration of 7.85 m/s^2); the ball
(radius 0.0215 m, 0.043 kg) rolls with viscous damping and rolling friction and bounces off
walls, posts and robots with restitution 0.5. A control step lasts 25 ms (two 12.5 ms
physics sub-steps). Robots and ball collide with each other and with the walls; nothing
leaves the arena except the ball into a goal. The episode *terminates* when the ball's centre
crosses a goal line between the posts and is *truncated* after `max_cycles` (1200) steps.

Physics (:mod:`soccerzoo.envs.engine.discs`, stepped by the compiled kernels of
:mod:`soccerzoo.envs.vsss.kernels`): contacts are resolved by moving bodies apart
(the ball takes the share its mass gives it, and gets a restitution impulse), in up to two
passes per sub-step; a robot held back by a contact loses the wheel speed it could not use,
so a robot pushing an immovable one stalls instead of forcing its way in. Walls are exact:
nothing crosses them at any speed. Bodies may overlap a little where several press on one
another. Measured over 768,000 world steps per set-up (256 worlds x 3000 steps, `python -m
soccerzoo.benchmark.contact_overlap`, seeds 0 and 1): robot-robot overlap stays under 7 mm in
the default task (99.9% of steps under 1.4 mm) and under 17 mm when all six robots ram the
ball at full speed (99% under 8 mm); robot-ball overlap stays under 5 mm.

Robots that are not learning agents are driven by the built-in team
(:mod:`soccerzoo.envs.vsss.control`): per team, robot 0 chases the ball toward the goal it
attacks, robot 1 keeps goal, robot 2 defends its half; their speed is the difficulty times a
role speed (chaser 0.55, goalkeeper 0.8, defender 0.55 of full speed).

### Observations

`obs="egocentric"` (default), the seed's Table I, 21 floats in the agent's own frame (x
along its heading): for the ball, the goal the agent attacks, its two teammates (by index)
and the three opponents (by index), the distance divided by the arena diagonal (2.14 m,
goal boxes included) and the bearing divided by pi (both in the order distance, angle);
then sine and cosine of the agent's heading, the ball's velocity x/y divided by 2.396 m/s,
the agent's velocity x/y divided by 1.198 m/s and its angular velocity divided by 31.9 rad/s
(spinning in place at full speed), clipped to [-1, 1]. Velocities and the heading are in
the team's frame: yellow sees the world turned by pi, so every agent attacks +x.

`obs="rsoccer"`: rSoccer VSS-v0's 40 floats, in the team's frame: ball x, y, vx, vy; the
agent then its teammates x, y, sin, cos, vx, vy, angular velocity; the opponents x, y, vx,
vy, angular velocity; positions / 0.9 m, velocities / 1.198 m/s, angular velocities /
1716 deg/s, clipped to [-1.2, 1.2].

`state()`: the world in absolute coordinates for centralised critics: ball x, y, vx, vy;
each robot (blue 0-2, yellow 0-2) x, y, sin, cos, vx, vy, angular velocity (scaled as
`rsoccer`); the fraction of `max_cycles` elapsed.

### Actions

`Box(-1, 1, (2,), float32)`: left and right wheel speed as a fraction of the maximum.
Finite values outside [-1, 1] are clipped, however large; NaN, infinities, values that are
not real numbers (bools, complex numbers, strings), a wrong shape, or an action for an
unknown or finished agent raise `ValueError`. Seeds are `None` or integers in 0..2**63-1
(Python or NumPy); `state()` before `reset()` raises `RuntimeError`.

### Rewards

Per agent, the seed's Eqs. 1-4 with rSoccer's constants
(:mod:`soccerzoo.envs.vsss.rewards`): `W_b` x ball-potential gradient (team frame) + `W_m` x
move-to-ball + `W_e` x energy, + `G_p` on a goal of the agent's team and - `G_p` on a goal
against it. Defaults (1.0, 0.2, 4e-4, 100) are SoccerZoo's, in the seed's direction: the seed
raised the goal, ball-gradient and energy weights over rSoccer's (0.8, 0.2, 2e-4, 10,
`RewardWeights.rsoccer()`) so that goals come first, and does not give its values
(:class:`~soccerzoo.envs.vsss.config.RewardWeights` says why these). `infos[agent]` holds the four
weighted terms of the step (`ball_potential`, `move`, `energy`, `goal`; they sum to the
reward), `scored` (+1 the agent's team scored this step, -1 it conceded, 0 otherwise),
`touched` (1 once the agent's robot has been in contact with the ball in the episode, in any
physics sub-step and whichever of the two moved, else 0: SoccerZoo's evaluation counts a goal
as the agent's success only where it is 1, since built-in teammates score too) and the
episode's `difficulty`: floats only, the same keys at `reset` (terms and `touched` 0) and at
every step, so that clients which build specs from the first infos (TorchRL's
`PettingZooWrapper`) work.
`env.details` holds the same (the other environments put their non-numeric details there).

### Seeding

`reset(seed=s)` keys the world's random generator (Philox4x32-10, :mod:`soccerzoo.envs.engine.rng`)
with `s`; `reset()` without a seed continues its stream, so the same seed and actions give the
same episodes, bit for bit. Every world of a batch (`batched_env`) reset with seed `s` has a
stream of its own (batches seeded `s` and `s + 1` share none), and
`reset(seed=s, options={"world": i})` plays world `i` of it: with the same actions, the
ParallelEnv follows that world exactly, episode after episode.

### Difficulty

`difficulty` in [0, 1]; `set_difficulty(d)` or `reset(options={"difficulty": d})` changes it
for the next episode. The ball and the learning robots always start uniformly in
|x| <= 0.65, |y| <= 0.55 (rSoccer's start), facing anywhere. Every other robot starts at
`fixed + d * (uniform - fixed)` from a fixed layout (chasers at -0.20, 0; keepers on the goal
line at -0.68, 0; defenders at -0.40, 0.20, in each team's frame) and moves at d times its
role speed:

| d | other robots start | other robots move |
|---|---|---|
| 0 | fixed layout | not at all (the seed's difficulty 0) |
| 0.1 | 10% of the way to a random start | at 10% of their role speed |
| 0.25 | 25% | 25% |
| 0.55 | 55% | 55% |
| 1 | rSoccer's random start | at full role speed |

All bodies start at least 0.1 m apart. :class:`soccerzoo.envs.vsss.Curriculum` implements
the seed's Eq. 5 schedule over these levels.

### Arguments

``` python
vsss_v0.parallel_env(controlled=("blue_0",), difficulty=1.0, obs="egocentric",
                     max_cycles=1200, reward_weights=None, render_mode=None,
                     substeps=2, robot=None, ball=None)
```

`controlled`: names of the learning robots (any non-empty subset of `blue_0..2`,
`yellow_0..2`; the others are built-in).

`difficulty`: curriculum difficulty in [0, 1] (see above).

`obs`: `"egocentric"` or `"rsoccer"`.

`max_cycles`: steps after which an episode is truncated.

`reward_weights`: dict with any of `ball_potential`, `move`, `energy`, `goal` (non-negative),
or a :class:`~soccerzoo.envs.vsss.config.RewardWeights` (`RewardWeights.rsoccer()` for rSoccer's).

`render_mode`: `None`, `"rgb_array"` (an image of the field) or `"human"` (a window; needs
pygame).

`substeps`: physics sub-steps per 25 ms control step.

`robot`, `ball`: a :class:`~soccerzoo.envs.vsss.config.RobotSpec` or
:class:`~soccerzoo.envs.vsss.config.BallSpec` to change physical constants.

### Version History

* v0: Initial release (SoccerZoo 0.1.0). Before the release the simulation moved to compiled
  kernels: the physics and rewards are unchanged, the random streams are new (per-world
  Philox), and `batched_env` takes `num_threads` instead of the NumPy/torch `backend`. Then
  the default reward weights moved from rSoccer's (0.8, 0.2, 2e-4, 10) to SoccerZoo's (1.0,
  0.2, 4e-4, 100), and the curriculum's lambda and window from 90 and 100 episodes to 180
  and 20 (:mod:`soccerzoo.envs.vsss.curriculum`).
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
from gymnasium import spaces

from ..engine.batched import MAX_NUM_ENVS, check_keywords
from ..engine.parallel import SoccerParallelEnv, aec_constructors
from ..engine.validation import check_int, check_seed, check_started, dict_actions, plain_int
from .config import BallSpec, RewardWeights, RobotSpec, VSSSConfig, check_difficulty
from .observations import EGO, RSOCCER_BOUND, RSOCCER_SIZE, STATE_SIZE
from .simulation import VSSSSimulation

__all__ = ["VSSSParallelEnv", "parallel_env", "raw_env", "env", "make_config", "check_arguments", "RENDER_FPS"]

RENDER_FPS = 40  # one frame per 25 ms control step
# infos hold the same keys at reset and at every step (TorchRL's PettingZooWrapper builds its specs from reset's)
_NO_REWARD_TERMS = {"ball_potential": 0.0, "move": 0.0, "energy": 0.0, "goal": 0.0, "scored": 0.0, "touched": 0.0}


def make_config(
    *,
    controlled: Any = ("blue_0",),
    difficulty: float = 1.0,
    obs: str = "egocentric",
    max_cycles: int = 1200,
    reward_weights: dict[str, float] | RewardWeights | None = None,
    substeps: int = 2,
    robot: RobotSpec | None = None,
    ball: BallSpec | None = None,
) -> VSSSConfig:
    """Validated :class:`VSSSConfig` from the environment's keyword arguments."""
    if isinstance(controlled, str):
        controlled = (controlled,)
    try:
        controlled = tuple(controlled)
    except TypeError as err:
        raise ValueError(f"controlled must be a sequence of robot names, got {controlled!r}") from err
    if reward_weights is None:
        weights = RewardWeights()
    elif isinstance(reward_weights, RewardWeights):
        weights = reward_weights
    elif isinstance(reward_weights, dict):
        valid = [f.name for f in dataclasses.fields(RewardWeights)]  # not the BOUNDS class variable
        unknown = [k for k in reward_weights if k not in valid]
        if unknown:
            raise ValueError(f"unknown reward weights {unknown}; weights are {list(valid)}")
        weights = RewardWeights(**reward_weights)
    else:
        raise ValueError(f"reward_weights must be a dict or RewardWeights, got {type(reward_weights).__name__}")
    for name, value, kind in (("robot", robot, RobotSpec), ("ball", ball, BallSpec)):
        if value is not None and not isinstance(value, kind):
            raise ValueError(f"{name} must be a {kind.__name__}, got {type(value).__name__}")
    return VSSSConfig(
        controlled=controlled,
        difficulty=difficulty,
        obs=obs,
        max_cycles=plain_int(max_cycles),
        rewards=weights,
        robot=robot or RobotSpec(),
        ball=ball or BallSpec(),
        substeps=plain_int(substeps),
    )


ARGUMENTS = tuple(make_config.__kwdefaults__)


def check_arguments(kwargs: dict[str, Any], extra: tuple[str, ...] = ("render_mode",)) -> None:
    """``TypeError`` naming any keyword that is not an argument of the environment."""
    check_keywords("vsss_v0", kwargs, ARGUMENTS, extra)


def observation_box(cfg: VSSSConfig) -> spaces.Box:
    if cfg.obs == "egocentric":
        return spaces.Box(-1.0, 1.0, (EGO.size,), np.float32)
    return spaces.Box(-RSOCCER_BOUND, RSOCCER_BOUND, (RSOCCER_SIZE,), np.float32)


class VSSSParallelEnv(SoccerParallelEnv):
    """The VSSS attacker environment (PettingZoo Parallel API); see the module docs."""

    metadata = {
        "name": "vsss_v0",
        "render_modes": ["human", "rgb_array"],
        "render_fps": RENDER_FPS,
        "is_parallelizable": True,
    }

    def __init__(self, render_mode: str | None = None, **kwargs: Any):
        super().__init__(render_mode)
        check_arguments(kwargs)
        self.config = make_config(**kwargs)
        self._sim = VSSSSimulation(self.config, 1)
        self._seeded = False
        self._infos: dict[str, dict[str, float]] = {}
        self._episode_difficulty = self.config.difficulty
        self.possible_agents = list(self.config.controlled)
        self.agents: list[str] = []
        box = observation_box(self.config)
        self.observation_spaces = {a: box for a in self.possible_agents}
        self.action_spaces = {a: spaces.Box(-1.0, 1.0, (2,), np.float32) for a in self.possible_agents}
        self.state_space = spaces.Box(-RSOCCER_BOUND, RSOCCER_BOUND, (STATE_SIZE,), np.float32)
        self._team_sign = self._sim.team_sign  # +1 blue, -1 yellow, per agent
        self._renderer = None

    # -- PettingZoo API -----------------------------------------------------------------------
    def reset(self, seed: int | None = None, options: dict | None = None):
        """Start an episode. ``seed`` keys the world's generator; without one, the episode
        continues its stream. Options: ``difficulty`` (see :meth:`set_difficulty`) and, with a
        seed, ``world``: play world ``world`` of a batch (``batched_env``) reset with that seed."""
        seed = check_seed(seed)
        options = self._reset_options(options, ("difficulty", "world"))
        world = 0
        if "world" in options:
            world = check_int("reset option 'world'", options["world"], 0, MAX_NUM_ENVS - 1)
            if seed is None:
                raise ValueError("reset option 'world' names a world of a batch reset with a seed: pass the seed too")
        if "difficulty" in options:
            self.set_difficulty(options["difficulty"])
        if seed is not None or not self._seeded:
            self._sim.seed(seed, first_world=world)
            self._seeded = True
        obs = self._sim.reset()[0]
        self.agents = list(self.possible_agents)
        self._episode_difficulty = self.difficulty
        infos = {a: {"difficulty": self._episode_difficulty, **_NO_REWARD_TERMS} for a in self.agents}
        self._infos = infos
        if self.render_mode == "human":
            self.render()
        return {a: obs[i] for i, a in enumerate(self.agents)}, infos

    def step(self, actions: dict[str, Any]):
        if not self.agents:
            raise RuntimeError("step() called on a finished episode (or before reset()); call reset() first")
        act = dict_actions(actions, self.agents, (2,))
        out, flags, _ = self._sim.step_arrays(act[None])
        terminated, truncated = flags[0].tolist()
        size = self._sim.observation_size
        c = size  # the reward column: no automatic reset here
        agents = self.agents
        difficulty = self._episode_difficulty
        observations, rewards, infos = {}, {}, {}
        for i, a in enumerate(agents):
            observations[a] = out[0, i, :size]
            reward, ball, move, energy, goal, _, scored, touched = out[0, i, c:].tolist()  # the kernels' O_* columns
            rewards[a] = reward
            infos[a] = {"difficulty": difficulty, "ball_potential": ball, "move": move, "energy": energy,
                        "goal": goal, "scored": scored * self._team_sign[i], "touched": touched}  # fmt: skip
        self._infos = infos
        terminations = dict.fromkeys(agents, terminated)
        truncations = dict.fromkeys(agents, truncated)
        if terminated or truncated:
            self.agents = []
        if self.render_mode == "human":
            self.render()
        return observations, rewards, terminations, truncations, infos

    @property
    def details(self) -> dict[str, dict[str, Any]]:
        """The latest infos, copied when asked for (a step copies nothing): everything the VSSS
        environment knows about a step is a number, so its details are its infos."""
        return {a: dict(info) for a, info in self._infos.items()}

    def state(self) -> np.ndarray:
        """The global state ``(47,)`` (see the module docs); ``RuntimeError`` before :meth:`reset`."""
        check_started(self._seeded, "state")
        return self._sim.global_state()[0]

    def _frame(self) -> np.ndarray:
        if self._renderer is None:
            from .rendering import FieldRenderer

            self._renderer = FieldRenderer(self.config)
        return self._renderer.frame(self._sim.state, 0)

    # -- curriculum -------------------------------------------------------------------------
    @property
    def difficulty(self) -> float:
        """Difficulty the next episode starts with."""
        return float(self._sim.next_difficulty[0])

    def set_difficulty(self, difficulty: float) -> None:
        """Set the difficulty in [0, 1] of the episodes that start from now on."""
        self._sim.set_next_difficulty(check_difficulty(difficulty))


def parallel_env(**kwargs: Any) -> VSSSParallelEnv:
    """The PettingZoo Parallel environment (see the module docs for the arguments)."""
    return VSSSParallelEnv(**kwargs)


raw_env, env = aec_constructors(parallel_env)
