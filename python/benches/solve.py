"""Speed of Scene.solve against the Rust library's own time for the same work.

    python python/benches/solve.py [N] [REPEATS]

Solves N random positions of P (default 100,000) over the default scene's workspace at
δt = 20 N with both statics models and Approach 2, REPEATS times (default 3), and prints the
median wall time of `cableloop::study::solve_points` (the library alone, answers dropped) and
of `Scene.solve` (the same solves, plus the arrays and their hand-over to NumPy), and their
ratio. The issue's target: ratio ≤ 1.5.
"""

import pathlib
import statistics
import sys
import time

import numpy as np

import cableloop
from cableloop import _cableloop

n = int(sys.argv[1]) if len(sys.argv) > 1 else 100_000
repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 3
scene = cableloop.Scene.load(pathlib.Path(__file__).resolve().parents[2] / "scenes" / "cirp2018.toml")
rng = np.random.default_rng(7)
points = np.column_stack([rng.uniform(-1.2, 1.2, n), rng.uniform(0.2, 1.8, n)])

rust, python = [], []
for _ in range(repeats):
    rust.append(_cableloop.rust_solve_seconds(scene, points, 20.0))
    start = time.perf_counter()
    result = scene.solve(points, delta_t=20.0)
    python.append(time.perf_counter() - start)
assert result["theta1_deg"].shape == (n, 1)
r, p = statistics.median(rust), statistics.median(python)
print(f"{n} points, δt = 20 N, both contact models, median of {repeats}:")
print(f"  Rust library (study::solve_points): {r:.3f} s ({r / n * 1e6:.1f} µs per point)")
print(f"  Python Scene.solve:                 {p:.3f} s ({p / n * 1e6:.1f} µs per point)")
print(f"  ratio Python / Rust: {p / r:.3f} (target ≤ 1.5)")
