"""Code shared by every SoccerZoo environment.

* :mod:`.backend`: one array vocabulary for NumPy, torch and single floats (simulators are written once),
* :mod:`.geometry`: pitch definitions (VSSS 3v3, RoboCup 3D),
* :mod:`.league`: RoboCup 3D Soccer Simulation rules as predicates (corner spot, goal, out),
* :mod:`.ball`: the league's ball and its rolling model,
* :mod:`.skills`: humanoid players at skill level (walk, kicks, falls),
* :mod:`.physics2d`: batched 2-D physics of discs and a ball,
* :mod:`.render`: dependency-free rasteriser and the optional pygame window,
* :mod:`.validation`: checks of actions and parameters with clear errors.
"""
