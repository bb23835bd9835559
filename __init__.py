"""SoccerZoo: robot-soccer benchmark environments for multi-agent reinforcement learning.

* :mod:`soccerzoo.envs`: the environments (PettingZoo and Gymnasium), their catalogue and engine.
* :mod:`soccerzoo.baselines`: the reference learners, their configs, training and evaluation.
* :mod:`soccerzoo.benchmark`: throughput, training and set-play measurements, ``watch`` and ``demo``.
* :mod:`soccerzoo.leaderboards`: the standard suites, their results and tables.
* :mod:`soccerzoo.cli`: the ``soccerzoo`` command.

Importing this package imports none of them.
"""
