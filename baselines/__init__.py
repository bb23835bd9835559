"""SoccerZoo's reference learners (DQN, DDPG, TD3, SAC on TorchRL; PPO through rsl-rl-lib).

This subpackage holds no algorithm yet: the baselines are the subject of a later issue.
"""
