"""The simulation engine: what every SoccerZoo environment is built on.

The compiled engine, on which ``vsss_v0`` and ``full_match_v0`` run (state as flat arrays, each
step one call into Numba kernels that serve one world or thousands, on CPU threads or a CUDA GPU):

* :mod:`.discs`: 2-D physics of differential-drive discs and a ball in a walled pitch, as
  functions that compile for the CPU and CUDA and run as plain Python,
* :mod:`.humanoid`: the humanoid rule book (walking, turning, dribbling, kick conditions, kick
  errors, falls and get-ups) as scalar functions that the full match compiles and the corner
  kick calls,
* :mod:`.rng`: counter-based random numbers, one stream per world (Philox4x32-10),
* :mod:`.launch`: CPU threads for the kernels and which loop to call.

The kernels are compiled on first use and cached (``cache=True``, in ``__pycache__``). Numba
checks a cached kernel against its own source file only: after editing a file it calls into
(``discs.py``, ``rng.py``, ``humanoid.py``, ``ball.py``; the full match's ``cycle.py`` inlines
every kernel module of ``envs/full_match``), delete the caches (``find . -name '*.nb[ic]' -delete``) or the
kernels keep the old code.

Shared by every environment:

* :mod:`.geometry`: pitch definitions (VSSS 3v3, RoboCup 3D),
* :mod:`.league`: RoboCup 3D Soccer Simulation rules as predicates (corner spot, goal, out),
* :mod:`.ball`: the league's ball and its rolling model,
* :mod:`.skills`: the humanoid's parameters at skill level (the NAO, its kicks),
* :mod:`.render`: dependency-free rasteriser and the optional pygame window,
* :mod:`.validation`: checks of actions and parameters with clear errors,
* :mod:`.batched`, :mod:`.parallel`: the batched and PettingZoo environments' common plumbing.

:mod:`.backend` (one array vocabulary for NumPy and torch) serves the batched environments'
checks of actions given as arrays or tensors.
"""
