"""cableloop: a testbed for cable-driven parallel robots with cable loops, from Python.

The same Rust crate as the ``cableloop`` command line (Lessanibahri, Cardou & Caro, *Parasitic
Inclinations in Cable-Driven Parallel Robots using Cable Loops*, CIRP Design 2018), with NumPy
arrays in and out::

    import numpy as np, cableloop
    scene = cableloop.Scene.load("scenes/cirp2018.toml")
    grid = np.stack(np.meshgrid(np.linspace(-1, 1, 201), [0.65, 1.0]), -1).reshape(-1, 2)
    r = scene.solve(grid, delta_t=[0, 20])
    r["thetap1_wrap_deg"][:, 1]      # parasitic inclination on the drum at δt = 20 N [deg]

Frames: points of the fixed frame b and of the platform frame p are (x, y) rows [m]; angles
are in degrees in every result, as in the CLI's files. Errors: ``SceneError`` (a ``ValueError``
naming the scene field), ``InputError`` (other bad input, a ``ValueError``), ``Error`` (the
work failed, a ``RuntimeError``).
"""

from ._cableloop import (
    Equilibrium,
    Error,
    InputError,
    Scene,
    SceneError,
    __version__,
    equilibria,
)

__all__ = [
    "Equilibrium",
    "Error",
    "InputError",
    "Scene",
    "SceneError",
    "__version__",
    "equilibria",
]
