"""The VSSS physics: unit checks against closed forms, and invariants under abuse."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from soccerzoo.envs import vsss_v0
from soccerzoo.envs.engine import discs
from soccerzoo.envs.engine.geometry import VSSS_3V3
from soccerzoo.envs.vsss.config import BallSpec, RobotSpec, VSSSConfig
from soccerzoo.envs.vsss.simulation import VSSSSimulation

CFG = VSSSConfig(difficulty=0.0, controlled=("blue_0", "blue_1", "blue_2", "yellow_0", "yellow_1", "yellow_2"))
R = CFG.robot.radius
RB = CFG.ball.radius
PITCH = VSSS_3V3
# parking spots far from the action
PARK = [(-0.55, 0.45), (-0.55, -0.45), (-0.2, 0.5), (0.2, -0.5), (0.35, 0.5), (0.35, -0.5)]


def world(robots=None, ball=(0.0, 0.0), ball_velocity=(0.0, 0.0), headings=None, cfg=CFG):
    """A one-world simulation with robots at ``robots`` (default: parked) and the ball given."""
    sim = VSSSSimulation(cfg, 1)
    sim.seed(0)
    sim.set_next_difficulty(0.0)
    sim.reset()
    s = sim.state
    robots = robots or PARK
    headings = headings or [0.0] * 6
    for i, ((x, y), h) in enumerate(zip(robots, headings)):
        s.rx[i, 0], s.ry[i, 0] = x, y
        s.hc[i, 0], s.hs[i, 0] = math.cos(h), math.sin(h)
    s.bx[0], s.by[0] = ball
    s.bvx[0], s.bvy[0] = ball_velocity
    s.potential = 0.0
    return sim


def step(sim, wheels=None):
    """One control step; ``wheels`` maps robot index to (left, right) fractions."""
    actions = np.zeros((1, sim.num_agents, 2), dtype=np.float32)
    for i, (lw, rw) in (wheels or {}).items():
        actions[0, i] = lw, rw
    return sim.step(actions)


def confine_ball(x, y, vx, vy, radius, restitution, pitch=PITCH):
    """The engine's wall contact of one ball (the compiled function, called as Python)."""
    return discs.confine_ball(x, y, vx, vy, radius, restitution, pitch.half_length, pitch.half_width, pitch.half_goal,
                              pitch.goal_depth, pitch.corner_leg, pitch.corner_line)  # fmt: skip


def speed(sim):
    s = sim.state
    return math.hypot(float(s.bvx[0]), float(s.bvy[0]))


# -- the ball ------------------------------------------------------------------------------
def test_ball_rolls_out_as_damping_and_rolling_friction_predict():
    sim = world(ball=(-0.6, 0.0), ball_velocity=(1.0, 0.0))
    k = CFG.ball.damping
    mu_g = CFG.ball.rolling_friction * 9.81
    for _ in range(40):  # one second
        step(sim)
    expected = (1.0 + mu_g / k) * math.exp(-k * 1.0) - mu_g / k
    assert speed(sim) == pytest.approx(expected, rel=0.01)
    for _ in range(400):
        step(sim)
    assert speed(sim) == 0.0  # stopped below the stop speed, and stays
    x_stop = float(sim.state.bx[0])
    step(sim)
    assert float(sim.state.bx[0]) == x_stop


def test_ball_bounces_off_a_wall_with_its_restitution():
    x, y, vx, vy = confine_ball(0.1, 0.64, 0.2, 1.0, RB, 0.5)
    assert y == pytest.approx(PITCH.half_width - RB)
    assert vy == pytest.approx(-0.5)
    assert vx == pytest.approx(0.2)  # no friction along the wall
    # a ball moving away from a wall it touches keeps its velocity
    _, _, _, vy = confine_ball(0.1, 0.64, 0.0, -1.0, RB, 0.5)
    assert vy == -1.0


def test_corner_walls_reflect_along_their_normal():
    # a ball moving diagonally into the corner wall comes straight back at half speed
    c = PITCH.corner_line
    leg = PITCH.corner_leg
    mid_x, mid_y = PITCH.half_length - leg / 2, PITCH.half_width - leg / 2  # middle of the corner wall
    inset = (RB - 0.003) / math.sqrt(2)  # 3 mm into the wall along its normal
    x, y, vx, vy = confine_ball(mid_x - inset, mid_y - inset, 0.5, 0.5, RB, 0.5)
    assert x + y <= c - RB * math.sqrt(2) + 1e-12
    assert vx == pytest.approx(-0.25) and vy == pytest.approx(-0.25)


@pytest.mark.parametrize("y, scores", [(0.0, 1.0), (0.15, 1.0), (-0.15, 1.0), (0.3, 0.0), (-0.45, 0.0)])
def test_goal_only_between_the_posts(y, scores):
    sim = world(ball=(0.55, y), ball_velocity=(1.5, 0.0))
    goals = [float(step(sim).goal[0]) for _ in range(30)]
    assert max(goals) == scores
    if not scores:
        assert float(sim.state.bvx[0]) < 0  # it bounced off the end wall
        assert abs(float(sim.state.bx[0])) <= PITCH.half_length - RB + 1e-9


def test_own_goal_counts_for_the_other_team():
    sim = world(ball=(-0.55, 0.05), ball_velocity=(-1.5, 0.0))
    assert min(float(step(sim).goal[0]) for _ in range(30)) == -1.0


def test_a_ball_in_the_goal_stays_in_the_goal_box():
    sim = world(ball=(0.55, 0.1), ball_velocity=(2.0, 0.6))
    for _ in range(80):
        step(sim)
        bx, by = float(sim.state.bx[0]), float(sim.state.by[0])
        if bx > PITCH.half_length:
            assert bx <= PITCH.half_length + PITCH.goal_depth - RB + 1e-9
            assert abs(by) <= PITCH.half_goal - RB + 1e-9


def test_the_post_deflects_a_ball_aimed_at_it():
    sim = world(ball=(0.5, PITCH.half_goal), ball_velocity=(1.0, 0.0))
    for _ in range(20):
        assert float(step(sim).goal[0]) == 0.0
    assert float(sim.state.bvx[0]) < 0


# -- the robots ------------------------------------------------------------------------------
def test_equal_wheels_drive_straight_at_the_rim_speed():
    sim = world(robots=[(-0.6, -0.1), *PARK[1:]])
    for _ in range(20):
        step(sim, {0: (1.0, 1.0)})
    s = sim.state
    assert float(s.rvx[0, 0]) == pytest.approx(CFG.robot.max_wheel_speed, rel=1e-6)
    assert abs(float(s.ry[0, 0]) + 0.1) < 1e-9
    assert float(s.hc[0, 0]) == pytest.approx(1.0)


def test_opposite_wheels_spin_in_place():
    sim = world(robots=[(0.0, -0.2), *PARK[1:]])
    for _ in range(20):
        step(sim, {0: (-1.0, 1.0)})
    s = sim.state
    assert math.hypot(float(s.rx[0, 0]), float(s.ry[0, 0]) + 0.2) < 1e-9
    assert float(s.spin[0, 0]) == pytest.approx(CFG.robot.max_angular_speed, rel=1e-6)


def test_wheels_accelerate_at_the_traction_limit_and_ignore_tiny_commands():
    sim = world(robots=[(-0.6, -0.1), *PARK[1:]])
    step(sim, {0: (1.0, 1.0)})
    assert float(sim.state.wl[0, 0]) == pytest.approx(CFG.robot.acceleration * CFG.control_dt)
    sim = world(robots=[(-0.6, -0.1), *PARK[1:]])
    tiny = 0.9 * CFG.robot.dead_zone / CFG.robot.max_wheel_speed
    for _ in range(10):
        step(sim, {0: (tiny, tiny)})
    assert float(sim.state.rx[0, 0]) == -0.6


def test_a_robot_kicks_the_ball_as_the_mass_ratio_and_restitution_say():
    sim = world(robots=[(-0.3, 0.0), *PARK[1:]], ball=(-0.1, 0.0))
    s = sim.state
    s.wl[0, 0] = s.wr[0, 0] = CFG.robot.max_wheel_speed  # already at full speed
    top = 0.0
    for _ in range(12):
        step(sim, {0: (1.0, 1.0)})
        top = max(top, float(s.bvx[0]))
    m_r, m_b, e = CFG.robot.mass, CFG.ball.mass, CFG.ball.restitution_robot
    expected = (1 + e) * m_r / (m_r + m_b) * CFG.robot.max_wheel_speed
    assert top == pytest.approx(expected, rel=0.03)


def test_robots_stay_on_the_field_and_out_of_the_goals():
    # every robot drives flat out toward a goal or a corner
    robots = [(0.5, 0.0), (-0.5, 0.05), (0.5, 0.5), (-0.5, -0.5), (0.0, 0.55), (0.6, -0.3)]
    headings = [0.0, math.pi, math.pi / 4, -3 * math.pi / 4, math.pi / 2, -math.pi / 4]
    sim = world(robots=robots, headings=headings, ball=(0.0, 0.0))
    for _ in range(120):
        step(sim, {i: (1.0, 1.0) for i in range(6)})
        s = sim.state
        ax, ay = np.abs(s.rx[:, 0]), np.abs(s.ry[:, 0])
        assert (ax <= PITCH.half_length - R + 1e-9).all()
        assert (ay <= PITCH.half_width - R + 1e-9).all()
        assert (ax + ay <= PITCH.corner_line - R * math.sqrt(2) + 1e-9).all()


def test_a_robot_pushing_another_into_a_wall_stalls():
    sim = world(robots=[(0.5, 0.0), (0.5 + 2 * R + 0.01, 0.0), *PARK[2:]])
    for _ in range(60):
        step(sim, {0: (1.0, 1.0)})
    s = sim.state
    gap = float(s.rx[1, 0] - s.rx[0, 0])
    assert gap >= 2 * R - 0.002  # at most 2 mm of overlap while pushing
    assert float(s.rx[1, 0]) <= PITCH.half_length - R + 1e-9
    assert abs(float(s.wl[0, 0])) < 0.3  # its wheels stalled


# -- invariants under random and adversarial play ----------------------------------------------
ALL = ("blue_0", "blue_1", "blue_2", "yellow_0", "yellow_1", "yellow_2")
ROBOT_OVERLAP_TOLERANCE = 0.02  # documented in the vsss_v0 docs (worst case in pile-ups)
BALL_OVERLAP_TOLERANCE = 0.008


def adversarial_actions(t: int, obs: np.ndarray, gen: np.random.Generator) -> np.ndarray:
    """Phases of random, full-speed straight, spinning, and ball-ramming play."""
    b = obs.shape[0]
    phase = (t // 150) % 4
    if phase == 0:
        return gen.uniform(-1.5, 1.5, (b, 6, 2))
    if phase == 1:
        return np.ones((b, 6, 2)) * np.sign(gen.uniform(-1, 1, (b, 6, 1)))
    if phase == 2:
        return np.stack([np.ones((b, 6)), -np.ones((b, 6))], -1)
    angle = obs[..., 1]  # bearing of the ball / pi
    return np.clip(np.stack([1 - 3 * angle, 1 + 3 * angle], -1), -1, 1)


def check_invariants(s, prev_bx, prev_by):
    x, y, bx, by = s.rx, s.ry, s.bx, s.by
    for a in (x, y, s.hc, s.hs, s.rvx, s.rvy, s.spin, bx, by, s.bvx, s.bvy):
        assert np.isfinite(a).all(), "NaN or infinity in the state"
    d = np.sqrt((x[:, None] - x[None]) ** 2 + (y[:, None] - y[None]) ** 2) + 9 * np.eye(6)[:, :, None]
    assert (2 * R - d).max() <= ROBOT_OVERLAP_TOLERANCE
    db = np.sqrt((x - bx) ** 2 + (y - by) ** 2)
    assert (R + RB - db).max() <= BALL_OVERLAP_TOLERANCE
    eps = 1e-5
    assert (np.abs(x) <= PITCH.half_length - R + eps).all() and (np.abs(y) <= PITCH.half_width - R + eps).all()
    ax, ay = np.abs(bx), np.abs(by)
    in_goal = ax > PITCH.half_length
    assert (ax <= PITCH.half_length + PITCH.goal_depth - RB + eps).all()
    assert (ay[in_goal] <= PITCH.half_goal - RB + eps).all(), "ball in a goal box outside its walls"
    assert (ay[~in_goal] <= PITCH.half_width - RB + eps).all()
    assert (ax + ay <= PITCH.corner_line - RB * math.sqrt(2) + eps).all()
    # a ball that entered a goal box crossed the goal line between the posts
    entered = in_goal & (np.abs(prev_bx) <= PITCH.half_length)
    if entered.any():
        t = (PITCH.half_length - np.abs(prev_bx[entered])) / (ax[entered] - np.abs(prev_bx[entered]))
        y_cross = np.abs(prev_by[entered] + t * (by[entered] - prev_by[entered]))
        assert (y_cross <= PITCH.half_goal + eps).all(), "ball tunnelled through the end wall"


def run_invariants(num_envs: int, steps: int, seed: int) -> None:
    env = vsss_v0.batched_env(num_envs, controlled=ALL, max_cycles=300)
    obs, _ = env.reset(seed=seed)
    gen = np.random.default_rng(seed)
    s = env._sim.state
    for t in range(steps):
        prev_bx, prev_by = s.bx.copy(), s.by.copy()
        obs, _, term, trunc, _ = env.step(torch.as_tensor(adversarial_actions(t, obs.numpy(), gen)))
        s = env._sim.state
        # worlds that just restarted jumped: compare only the others
        keep = ~(term | trunc).numpy()
        prev_bx[~keep], prev_by[~keep] = s.bx[~keep], s.by[~keep]
        check_invariants(s, prev_bx, prev_by)


def test_invariants_under_random_and_adversarial_play():
    run_invariants(num_envs=32, steps=1200, seed=0)  # 38,400 world steps


@pytest.mark.slow
def test_invariants_over_100k_steps():
    run_invariants(num_envs=50, steps=2000, seed=1)  # 100,000 world steps
    single = vsss_v0.parallel_env(controlled=ALL)
    obs, _ = single.reset(seed=2)
    gen = np.random.default_rng(2)
    s = single._sim.state
    for t in range(100_000):
        if not single.agents:
            obs, _ = single.reset()
        stacked = np.stack([obs[a] for a in single.agents])[None]
        acts = adversarial_actions(t, stacked, gen)[0]
        prev_bx, prev_by = s.bx.copy(), s.by.copy()
        obs, _, term, trunc, _ = single.step(dict(zip(single.agents, acts)))
        if any(term.values()) or any(trunc.values()):
            prev_bx, prev_by = s.bx.copy(), s.by.copy()
        check_invariants(s, prev_bx, prev_by)


def test_custom_physical_constants_are_used():
    heavy = VSSSConfig(controlled=ALL, ball=BallSpec(restitution_robot=0.0), robot=RobotSpec(max_rpm=220.0))
    assert heavy.robot.max_wheel_speed == pytest.approx(CFG.robot.max_wheel_speed / 2)
    sim = world(robots=[(-0.3, 0.0), *PARK[1:]], ball=(-0.2, 0.0), cfg=heavy)
    for _ in range(30):
        step(sim, {0: (1.0, 1.0)})
    assert float(sim.state.rvx[0, 0]) <= heavy.robot.max_wheel_speed + 1e-9
    # with no restitution the ball leaves at the robot's speed, not faster
    assert float(sim.state.bvx[0]) <= heavy.robot.max_wheel_speed * 1.01
