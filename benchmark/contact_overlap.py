"""How far bodies overlap in vsss_v0: the measurement behind the documented tolerance.

    python -m soccerzoo.benchmark.contact_overlap [--worlds 256] [--steps 3000]

Runs the batched environment in three set-ups and prints, over every world and step, the
largest and the 99.9th/99th percentile overlap between two robots and between a robot and
the ball:

* ``default task, random``: one learning attacker with uniformly random actions, the
  built-in team at difficulty 1;
* ``all six, random``: every robot a learning agent, random actions;
* ``all six, ramming``: every robot drives at full speed at the ball, steering by its
  observed bearing (the worst pile-ups).
"""

from __future__ import annotations

import argparse

import numpy as np

from soccerzoo.envs import vsss_v0

__all__ = ["measure", "main"]

ALL = ("blue_0", "blue_1", "blue_2", "yellow_0", "yellow_1", "yellow_2")


def measure(controlled: tuple[str, ...], policy: str, worlds: int, steps: int, seed: int = 0):
    """Per world and step, the largest robot-robot and robot-ball overlap (metres)."""
    import torch

    env = vsss_v0.batched_env(worlds, controlled=controlled, max_cycles=400)
    obs, _ = env.reset(seed=seed)
    gen = np.random.default_rng(seed)
    r, rb = env.config.robot.radius, env.config.ball.radius
    eye = 9.0 * np.eye(6)[:, :, None]
    robot_robot, robot_ball = [], []
    for _ in range(steps):
        if policy == "random":
            act = gen.uniform(-1.0, 1.0, (worlds, len(controlled), 2))
        else:  # full speed at the ball: turn by its bearing (feature 1, divided by pi)
            bearing = obs[..., 1].numpy()
            act = np.clip(np.stack([1 - 3 * bearing, 1 + 3 * bearing], -1), -1.0, 1.0)
        obs, *_ = env.step(torch.as_tensor(act))
        s = env._sim.state
        d = np.hypot(s.rx[:, None] - s.rx[None], s.ry[:, None] - s.ry[None]) + eye
        robot_robot.append((2 * r - d).max((0, 1)))
        robot_ball.append((r + rb - np.hypot(s.rx - s.bx, s.ry - s.by)).max(0))
    return np.clip(np.concatenate(robot_robot), 0, None), np.clip(np.concatenate(robot_ball), 0, None)


def _summary(values: np.ndarray) -> str:
    mm = 1000.0
    return (
        f"max {values.max() * mm:5.1f} mm, 99.9% {np.quantile(values, 0.999) * mm:5.2f} mm, "
        f"99% {np.quantile(values, 0.99) * mm:5.2f} mm"
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m soccerzoo.benchmark.contact_overlap")
    parser.add_argument("--worlds", type=int, default=256)
    parser.add_argument("--steps", type=int, default=3000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    if args.worlds < 1 or args.steps < 1:
        parser.error("--worlds and --steps must be positive")
    print(f"{args.worlds} worlds x {args.steps} steps per set-up")
    for label, controlled, policy in (
        ("default task, random", ("blue_0",), "random"),
        ("all six, random", ALL, "random"),
        ("all six, ramming", ALL, "ram"),
    ):
        rr, rb = measure(controlled, policy, args.worlds, args.steps, args.seed)
        print(f"{label:22s} robot-robot: {_summary(rr)} | robot-ball: {_summary(rb)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
