"""Physical parameters: every constructor and config parameter has a documented range, values
outside it are refused at construction with a ``ValueError`` naming the parameter, and the
environments still run meaningfully (finite rewards, observations inside their spaces) at
the corners of the ranges."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from soccerzoo.envs import corner_kick_v0, full_match_v0, vsss_v0
from soccerzoo.envs.corner_kick.config import Regions
from soccerzoo.envs.engine.ball import BallModel
from soccerzoo.envs.engine.geometry import ROBOCUP_3D, VSSS_3V3
from soccerzoo.envs.engine.skills import MAX_LAUNCH_SPEED, NAO, SHORT_KICK, KickSpec, PlayerSpec
from soccerzoo.envs.full_match.config import LEVELS, FullMatchConfig, TeamLevel
from soccerzoo.envs.full_match.simulation import FullMatchSimulation
from soccerzoo.envs.vsss.config import MAX_WHEEL_SPEED, BallSpec, RewardWeights, RobotSpec, VSSSConfig
from soccerzoo.envs.vsss.simulation import VSSSSimulation

STEPS = 300


# -- the cases of the issue ---------------------------------------------------------------------
def test_huge_energy_weight_is_refused():
    with pytest.raises(ValueError, match=r"RewardWeights\.energy must lie in \[0, 1000\], got 1e\+308"):
        vsss_v0.parallel_env(reward_weights={"energy": 1e308})


def test_huge_run_speed_is_refused():
    with pytest.raises(ValueError, match=r"PlayerSpec\.run_speed must lie in \[0\.01, 5\], got 1e\+300"):
        PlayerSpec(run_speed=1e300)


def test_an_integer_too_large_for_a_float_is_refused_as_not_finite():
    # float(10**400) raises OverflowError; the check must turn that into the parameter's ValueError
    with pytest.raises(ValueError, match=r"RewardWeights\.goal must be finite, got 1000.*\(401 characters\)"):
        vsss_v0.parallel_env(reward_weights={"goal": 10**400})
    with pytest.raises(ValueError, match=r"half_time_s must be finite"):
        full_match_v0.parallel_env(half_time_s=10**400)


def test_a_level_that_speeds_players_beyond_their_range_is_refused():
    fast = PlayerSpec(walk_speed=3.0, run_speed=4.0)  # in range, but the strong level runs 1.4 times faster
    with pytest.raises(ValueError, match=r"level 'strong' .*PlayerSpec\.run_speed must lie in \[0\.01, 5\], got 5\.6"):
        FullMatchConfig(player=fast, opponent="strong")
    FullMatchConfig(player=fast, team="medium", opponent="medium")  # 0.6 times: fine


def test_robots_that_overlap_at_kickoff_are_refused():
    with pytest.raises(ValueError, match=r"RobotSpec\.radius must lie in \[0\.01, 0\.05\], got 0\.5"):
        vsss_v0.parallel_env(robot=RobotSpec(radius=0.5))  # 1 m across
    with pytest.raises(ValueError, match=r"BallSpec\.radius must lie in \[0\.005, 0\.05\], got 0\.0501"):
        vsss_v0.parallel_env(robot=RobotSpec(radius=0.05), ball=BallSpec(radius=0.0501))  # in the 0.1 m start gap
    with pytest.raises(ValueError, match=r"body_radius must lie in \[0\.05, 0\.35\], got 0\.4"):
        FullMatchConfig(body_radius=0.4)  # the kick-off's nearest players stand 0.7 m apart
    with pytest.raises(ValueError, match=r"kick-off taker would start touching the ball"):
        FullMatchConfig(body_radius=0.3, lying_radius=0.3, ball=BallModel(radius=0.1))
    with pytest.raises(ValueError, match=r"lying_radius 0\.1 m must not be below body_radius 0\.2 m"):
        FullMatchConfig(body_radius=0.2, lying_radius=0.1)


def test_the_largest_bodies_fit_the_start_gap():
    from soccerzoo.envs.vsss.world import MIN_START_GAP

    largest_robot, largest_ball = RobotSpec.BOUNDS["radius"][1], BallSpec.BOUNDS["radius"][1]
    assert 2 * largest_robot <= MIN_START_GAP and largest_robot + largest_ball <= MIN_START_GAP


def test_robots_touching_at_the_start_gap_are_accepted():
    env = vsss_v0.parallel_env(robot=RobotSpec(radius=0.05), ball=BallSpec(radius=0.05), substeps=4)
    env.reset(seed=0)
    s = env._sim.state
    xs = np.concatenate([s.rx[:, 0], [s.bx[0]]])
    ys = np.concatenate([s.ry[:, 0], [s.by[0]]])
    gaps = np.hypot(xs[:, None] - xs[None, :], ys[:, None] - ys[None, :]) + np.eye(7)
    assert gaps.min() >= 0.1 - 1e-9  # no two bodies start overlapping


def test_a_crosser_starting_inside_the_ball_is_refused():
    with pytest.raises(ValueError, match=r"the crosser may start 0\.1 m from the ball"):
        corner_kick_v0.parallel_env(regions=Regions(crosser_start_dx=(-2.5, -0.1)))


def test_a_ball_that_does_not_fit_the_goal_is_refused():
    shallow = dataclasses.replace(VSSS_3V3, goal_depth=0.03)
    with pytest.raises(ValueError, match=r"the ball must fit the goal"):
        VSSSConfig(pitch=shallow, ball=BallSpec(radius=0.04))
    low_bar = dataclasses.replace(ROBOCUP_3D, goal_height=0.2)
    with pytest.raises(ValueError, match=r"BallModel.radius 0\.11 m: the ball must fit the goal"):
        corner_kick_v0.parallel_env(pitch=low_bar, ball=BallModel(radius=0.11))
    with pytest.raises(ValueError, match=r"the ball must fit the goal"):
        FullMatchConfig(pitch=low_bar, ball=BallModel(radius=0.11), body_radius=0.12)


def test_bodies_too_small_to_fit_the_arena_start_are_refused():
    narrow = dataclasses.replace(VSSS_3V3, width=1.12)  # the start box reaches |y| = 0.55
    with pytest.raises(ValueError, match=r"do not fit the pitch at their start positions"):
        VSSSConfig(pitch=narrow)


def test_kicks_that_launch_the_ball_too_fast_are_refused():
    sticky = BallModel(roll_linear=10.0, roll_quadratic=0.1)  # 14 m take 306 m/s
    with pytest.raises(ValueError, match=r"KickSpec 'short': rolling the ball 14 m takes a launch speed of 306 m/s"):
        corner_kick_v0.parallel_env(ball=sticky)
    with pytest.raises(ValueError, match=r"more than 30 m/s"):
        FullMatchConfig(ball=sticky)
    far = dataclasses.replace(SHORT_KICK, max_distance=20.0)
    corner_kick_v0.parallel_env(cross_kick=far)  # 22 m/s with the league's ball: fine


def test_physics_steps_too_long_for_the_bodies_are_refused():
    with pytest.raises(ValueError, match=r"bodies would pass through each other; raise substeps"):
        vsss_v0.parallel_env(substeps=1)  # a struck ball and a robot close 9 cm in 25 ms, more than 5.9 cm
    with pytest.raises(ValueError, match=r"control_dt must lie in \[0\.001, 0\.1\], got 1\.0"):
        VSSSConfig(control_dt=1.0)
    with pytest.raises(ValueError, match=r"rim speed of 12 m/s, more than 3\.59 m/s"):
        vsss_v0.parallel_env(robot=RobotSpec(max_rpm=4400.0))


def test_counts_and_times_are_bounded():
    with pytest.raises(ValueError, match=r"max_cycles must be a positive integer \(at most 2\*\*31 - 1\)"):
        vsss_v0.parallel_env(max_cycles=2**31)
    with pytest.raises(ValueError, match=r"max_in_own_area must be an integer in 1\.\.11, got 0"):
        FullMatchConfig(max_in_own_area=0)
    with pytest.raises(ValueError, match=r"max_time must lie in \[0\.02, 600\], got 1000000000\.0"):
        corner_kick_v0.parallel_env(max_time=1e9)
    with pytest.raises(ValueError, match=r"drop_ball_s must lie in \[1, 150\], got 1000000\.0"):
        FullMatchConfig(drop_ball_s=1e6)
    assert VSSSConfig(max_cycles=2**31 - 1).max_cycles == 2**31 - 1


def test_reward_weights_are_bounded_everywhere():
    with pytest.raises(ValueError, match=r"goal_reward must lie in \[0, 1000\], got 1e\+308"):
        full_match_v0.parallel_env(goal_reward=1e308)
    with pytest.raises(ValueError, match=r"shaping must lie in \[0, 1000\], got 1e\+200"):
        full_match_v0.parallel_env(shaping=1e200)
    with pytest.raises(ValueError, match=r"post_reward must lie in \[0, 1000\], got 1e\+300"):
        corner_kick_v0.parallel_env(post_reward=1e300)
    with pytest.raises(ValueError, match=r"shaping must lie in \[0, 1000\], got 5000\.0"):
        corner_kick_v0.parallel_env(mode="continuous", shaping=5000.0)


@pytest.mark.parametrize(
    "make",
    [
        lambda: dataclasses.replace(SHORT_KICK, name="short\x00"),
        lambda: dataclasses.replace(SHORT_KICK, name="two\nlines"),
        lambda: dataclasses.replace(SHORT_KICK, name=""),
        lambda: dataclasses.replace(SHORT_KICK, name="k" * 65),
        lambda: dataclasses.replace(LEVELS["weak"], name="weak\x1b[2J"),
        lambda: FullMatchConfig(levels={"medium\n": LEVELS["medium"]}, team="medium\n", opponent="medium\n"),
    ],
    ids=["nul", "newline", "empty", "too-long", "escape", "level-key"],
)
def test_labels_refuse_control_characters(make):
    with pytest.raises(ValueError, match=r"must be 1 to 64 printable characters"):
        make()


def test_error_messages_quote_a_short_excerpt_of_the_value():
    with pytest.raises(ValueError) as caught:
        vsss_v0.parallel_env(reward_weights={"goal": "9" * 10**6})
    assert "RewardWeights.goal" in str(caught.value) and len(str(caught.value)) < 300
    with pytest.raises(ValueError) as caught:
        dataclasses.replace(SHORT_KICK, name="x" * 10**6)
    assert len(str(caught.value)) < 300


def test_team_level_flags_must_be_bools():
    with pytest.raises(ValueError, match=r"TeamLevel 'weak' passes must be True or False, got 'yes'"):
        dataclasses.replace(LEVELS["weak"], passes="yes")


# -- every range, at both ends ----------------------------------------------------------------------
def bounded_fields():
    """``(default instance, field, low, high)`` for every field of a dataclass with a range."""
    defaults = [RobotSpec(), BallSpec(), RewardWeights(), NAO, SHORT_KICK, BallModel(), LEVELS["medium"]]
    for obj in defaults:
        for name, (low, high) in type(obj).BOUNDS.items():
            yield pytest.param(obj, name, low, high, id=f"{type(obj).__name__}.{name}")


def construct(obj, **change):
    """``obj`` with ``change``, validated as its environment validates it."""
    new = dataclasses.replace(obj, **change)
    if isinstance(new, (RobotSpec, BallSpec, RewardWeights)):
        new.check()  # the VSSS specs are checked when a VSSSConfig takes them
    return new


@pytest.mark.parametrize("obj, name, low, high", list(bounded_fields()))
def test_values_just_outside_a_range_are_refused_naming_the_field(obj, name, low, high):
    assert low <= getattr(obj, name) <= high  # the default lies inside
    below = low - max(abs(low), 1.0) * 1e-3
    above = high + max(abs(high), 1.0) * 1e-3
    for bad in (below, above, math.nan, 1e308):
        with pytest.raises(ValueError, match=name):
            construct(obj, **{name: bad})


@pytest.mark.parametrize("name", list(FullMatchConfig.BOUNDS))
def test_full_match_config_refuses_values_just_outside_a_range(name):
    low, high = FullMatchConfig.BOUNDS[name]
    for bad in (low - 1e-3, high + 1e-3):
        with pytest.raises(ValueError, match=name):
            FullMatchConfig(**{name: bad})


@pytest.mark.parametrize(
    "name, low, high",
    [("difficulty", 0.0, 1.0), ("post_reward", 0.0, 1e3), ("max_time", 0.02, 600.0), ("kicker_reach", 0.1, 30.0)],
)
def test_corner_kick_refuses_values_just_outside_a_range(name, low, high):
    corner_kick_v0.parallel_env(mode="continuous", **{name: high})  # the ends are accepted
    for bad in (low - 1e-3, high * 1.001):
        with pytest.raises(ValueError, match=name):
            corner_kick_v0.parallel_env(**{name: bad})


# -- the corners of the ranges: everything still runs -------------------------------------------------
def sample_action(space, rng, k):
    """Uniform actions, with every third step at the box's corners (the extremes of the drive)."""
    if hasattr(space, "n"):
        return int(rng.integers(space.n))
    if k % 3 == 0:
        return np.where(rng.random(space.shape) < 0.5, space.low, space.high).astype(np.float32)
    return rng.uniform(space.low, space.high).astype(np.float32)


def run_corner(env, steps=STEPS, seed=0):
    """Step ``env`` (a ParallelEnv) ``steps`` times with random actions, resetting at episode
    ends; assert finite rewards and observations and states inside their spaces. Returns the
    largest absolute reward seen."""
    rng = np.random.default_rng(seed)
    obs, _ = env.reset(seed=seed)
    largest = 0.0
    for k in range(steps):
        actions = {a: sample_action(env.action_space(a), rng, k) for a in env.agents}
        obs, rewards, terms, truncs, _ = env.step(actions)
        for a, o in obs.items():
            assert np.isfinite(o).all() and env.observation_space(a).contains(o), (a, k)
        assert all(math.isfinite(r) for r in rewards.values()), rewards
        largest = max([largest] + [abs(r) for r in rewards.values()])
        if not env.agents:
            obs, _ = env.reset()
        state = env.state()
        assert np.isfinite(state).all() and env.state_space.contains(state.astype(np.float32))
    env.close()
    return largest


ALL_ROBOTS = ("blue_0", "blue_1", "blue_2", "yellow_0", "yellow_1", "yellow_2")


def vsss_corners():
    """The VSSS at the ends of its ranges, each a valid whole: smallest and slowest; largest,
    fastest and heaviest with the longest control step the sub-steps allow; smallest and
    fastest (the pass-through bound at its tightest); the largest reward weights."""
    low = {name: lo for name, (lo, _) in RobotSpec.BOUNDS.items()}
    high = {name: hi for name, (_, hi) in RobotSpec.BOUNDS.items()}
    top_rpm = MAX_WHEEL_SPEED / (2 * math.pi * 0.05) * 60 * (1 - 1e-9)
    ball_low = {name: lo for name, (lo, _) in BallSpec.BOUNDS.items()}
    ball_high = {name: hi for name, (_, hi) in BallSpec.BOUNDS.items()}
    heaviest = RewardWeights(**{name: hi for name, (_, hi) in RewardWeights.BOUNDS.items()})
    return {
        "small-slow": dict(robot=RobotSpec(**low), ball=BallSpec(**ball_low), substeps=1,
                           reward_weights=RewardWeights(0, 0, 0, 0), difficulty=0.0),
        "large-fast": dict(robot=RobotSpec(**{**high, "max_rpm": top_rpm}), ball=BallSpec(**ball_high),
                           substeps=3, reward_weights=heaviest, difficulty=1.0, controlled=ALL_ROBOTS),
        "small-fast": dict(robot=RobotSpec(**{**low, "wheel_radius": 0.05, "max_rpm": top_rpm,
                                              "acceleration": 80.0}),
                           ball=BallSpec(**{**ball_low, "restitution_wall": 1.0, "restitution_robot": 1.0}),
                           substeps=20, reward_weights=heaviest, obs="rsoccer", controlled=ALL_ROBOTS[:3]),
    }  # fmt: skip


@pytest.mark.parametrize("name", list(vsss_corners()))
def test_vsss_runs_at_the_corners_of_its_ranges(name):
    kwargs = vsss_corners()[name]
    env = vsss_v0.parallel_env(max_cycles=120, **kwargs)
    largest = run_corner(env)
    w, shaft_speed = env.config.rewards, env.config.robot.max_wheel_angular_speed
    # the documented per-step bound: gradient and move clipped to 5, energy twice the shaft speed, the goal
    bound = 5 * w.ball_potential + 5 * w.move + 2 * shaft_speed * w.energy + w.goal
    assert largest <= bound + 1e-6


def test_vsss_runs_with_the_longest_control_step():
    # the environments take no control_dt: the simulation is stepped straight from a config
    cfg = VSSSConfig(controlled=ALL_ROBOTS, control_dt=0.1, substeps=8, contact_iterations=20)
    sim = VSSSSimulation(cfg, 4)
    sim.seed(0)
    sim.set_next_difficulty(1.0)
    sim.reset()
    actions = np.random.default_rng(1).uniform(-1, 1, (STEPS, 4, 6, 2)).astype(np.float32)
    for k in range(STEPS):
        sim.step(actions[k])
        s = sim.state
        for arr in (s.rx, s.ry, s.bx, s.by, s.rvx, s.bvx):
            assert np.isfinite(arr).all()
        assert (np.abs(s.rx) <= cfg.pitch.half_length).all() and (np.abs(s.ry) <= cfg.pitch.half_width).all()
        obs = sim.observe()
        assert np.isfinite(obs).all() and (np.abs(obs) <= 1).all()


PLAYER_LOW = {name: lo for name, (lo, _) in PlayerSpec.BOUNDS.items()}
PLAYER_HIGH = {name: hi for name, (_, hi) in PlayerSpec.BOUNDS.items()}
BALL_LOW = {name: lo for name, (lo, _) in BallModel.BOUNDS.items()}
BALL_HIGH = {name: hi for name, (_, hi) in BallModel.BOUNDS.items()}
# the fastest ball a 20 m kick may ask for: 30 m/s with a linear rolling law
FAST_BALL = BallModel(**{**BALL_HIGH, "roll_linear": MAX_LAUNCH_SPEED / 20.0, "roll_quadratic": 0.0})
FAST_BALL_FOR_14M = BallModel(**{**BALL_HIGH, "roll_linear": MAX_LAUNCH_SPEED / 14.0, "roll_quadratic": 0.0})
SLOW_BALL = BallModel(**{**BALL_LOW, "roll_quadratic": 0.1})
KICK_HIGH = {name: hi for name, (_, hi) in KickSpec.BOUNDS.items()}
KICK_LOW = {name: lo for name, (lo, _) in KickSpec.BOUNDS.items()}


def corner_kick_corners():
    """The corner kick at the ends of its ranges: the biggest, fastest players and ball with
    the longest, wildest kicks and every opponent; the smallest, slowest ones with the
    shortest kicks and time limit."""
    big = PlayerSpec(**PLAYER_HIGH)
    small = PlayerSpec(**PLAYER_LOW)
    wild = {**KICK_HIGH, "setup_time": 0.0}
    return {
        "big-fast": dict(player=big, ball=FAST_BALL, cross_kick=KickSpec(name="wild_cross", **wild),
                         shot=KickSpec(name="wild_shot", **wild), post_reward=1e3, shaping=1e3, kicker_reach=30.0,
                         goalkeeper=True, n_defenders=4, difficulty=1.0, max_time=600.0),
        "small-slow": dict(player=small, ball=SLOW_BALL, cross_kick=KickSpec(name="tiny_cross", **KICK_LOW),
                           shot=KickSpec(name="tiny_shot", **KICK_LOW), post_reward=0.0, kicker_reach=0.1,
                           physics_substeps=16, difficulty=0.0, max_time=0.02, end_on_fall=True),
    }  # fmt: skip


@pytest.mark.parametrize("mode", ["continuous", "macro"])
@pytest.mark.parametrize("name", list(corner_kick_corners()))
def test_corner_kick_runs_at_the_corners_of_its_ranges(name, mode):
    kwargs = dict(corner_kick_corners()[name])
    if mode == "macro":
        kwargs.pop("shaping", None)
    env = corner_kick_v0.parallel_env(mode=mode, **kwargs)
    largest = run_corner(env, steps=STEPS if mode == "continuous" else 20)
    assert largest <= 2 * 1e3 + 1e3 * 10  # goal line and posts, shaping of at most a few pitch lengths / 10


SPEEDS = ("walk_speed", "run_speed", "side_speed", "back_speed", "acceleration")


def player_for_level(ends, level_speed):
    """A :class:`PlayerSpec` at ``ends`` whose speeds, times a level's ``level_speed`` (as the
    full match plays them), land on the ends."""
    return PlayerSpec(**{**ends, **{name: ends[name] / level_speed for name in SPEEDS}})


def full_match_corners():
    """The full match at the ends of its ranges: the fastest, biggest players (levels at the
    top of theirs) and the fastest ball, all rules at their shortest; the slowest and
    smallest, rules at their longest."""
    top = TeamLevel(
        "top",
        speed=3.0,
        kick_error=10.0,
        kick_setup=10.0,
        reaction_cycles=1,
        fall=10.0,
        get_up_failure=0.99,
        shoot_range=30.0,
        passes=True,
        supporters=1,
        marks=True,
        dive_reach=3.0,
    )
    bottom = TeamLevel(
        "bottom",
        speed=0.1,
        kick_error=0.0,
        kick_setup=0.1,
        reaction_cycles=50,
        fall=0.0,
        get_up_failure=0.0,
        shoot_range=0.5,
        passes=False,
        supporters=0,
        marks=False,
        dive_reach=0.0,
    )
    fast_player = player_for_level(PLAYER_HIGH, top.speed)
    slow_player = player_for_level(PLAYER_LOW, bottom.speed)
    shortest = {name: lo for name, (lo, _) in FullMatchConfig.BOUNDS.items()}
    longest = {name: hi for name, (_, hi) in FullMatchConfig.BOUNDS.items()}
    return {
        "fast-big": FullMatchConfig(
            **{**longest, "half_time_s": 2.0, "goal_pause_s": 0.0, "set_play_pin_s": 0.0, "drop_ball_s": 1.0,
               "fallen_foul_s": 1.0, "goalie_fallen_foul_s": 1.0, "body_radius": 0.2, "lying_radius": 0.35},
            player=fast_player, ball=FAST_BALL_FOR_14M, levels={"top": top}, team="top", opponent="top",
            action_type="continuous", k_nearest=10, controlled=full_match_v0.parallel_env().possible_agents),
        "slow-small": FullMatchConfig(
            **{**shortest, "half_time_s": 3600.0}, player=slow_player, ball=SLOW_BALL, levels={"bottom": bottom},
            team="bottom", opponent="bottom", k_nearest=1, max_in_own_area=1, controlled=("left_0", "right_9")),
    }  # fmt: skip


@pytest.mark.parametrize("name", list(full_match_corners()))
def test_full_match_runs_at_the_corners_of_its_ranges(name):
    cfg = full_match_corners()[name]
    sim = FullMatchSimulation(cfg, 3)
    sim.seed(0)
    sim.reset()
    draws = np.random.default_rng(1)
    n = len(cfg.controlled)
    for k in range(STEPS):
        if cfg.action_type == "continuous":  # (worlds, agents, 6) float64
            actions = draws.uniform(-1, 1, (3, n, 6)) if k % 3 else np.sign(draws.uniform(-1, 1, (3, n, 6)))
        else:  # (worlds, agents) int64 skills
            actions = draws.integers(0, 16, (3, n), dtype=np.int64)
        res = sim.step(actions)
        assert np.isfinite(res.reward).all()
        assert (np.abs(res.reward) <= cfg.goal_reward + cfg.shaping).all()  # a goal, a metre of progress
        obs, state = sim.observe(), sim.global_state()
        assert np.isfinite(obs).all() and (np.abs(obs) <= 1).all()
        assert np.isfinite(state).all() and (np.abs(state) <= 1).all()
        for arr in (sim.state.x, sim.state.y, sim.state.bx, sim.state.by):
            assert np.isfinite(arr).all()
        if bool(res.done.any()):
            sim.reset()
