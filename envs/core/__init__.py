"""Code shared by every SoccerZoo environment.

* :mod:`.backend`: one array vocabulary for NumPy and torch (simulators are written once),
* :mod:`.geometry`: pitch definitions,
* :mod:`.physics2d`: batched 2-D physics of discs and a ball,
* :mod:`.render`: dependency-free rasteriser and the optional pygame window,
* :mod:`.validation`: checks of actions and parameters with clear errors.
"""
