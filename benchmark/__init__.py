"""Scripts that measure SoccerZoo: throughput benchmarks and the command-line entry point.

* ``python -m soccerzoo.benchmark.throughput vsss``: steps per second of the environments;
* ``python -m soccerzoo.benchmark.curriculum_calibration``: returns, goal rates and reward
  terms of the scripted, random and standing VSSS attackers per difficulty, and how each
  climbs the curriculum (the basis of its lambda and window);
* ``python -m soccerzoo.benchmark.contact_overlap``: how far bodies overlap in contact (the
  documented tolerance);
* ``python -m soccerzoo.benchmark.training``: frames/s and updates/s of every baseline (DQN on
  the full match; DDPG, TD3, SAC and PPO on the VSSS attacker) at its config's scale and at
  more worlds, side by side with Stable-Baselines3's SAC;
* ``soccerzoo demo``: the short VSSS demo of the README; ``soccerzoo train`` / ``evaluate``:
  the baselines (:mod:`soccerzoo.baselines.commands`).
"""
