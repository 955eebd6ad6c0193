"""Shared pieces of the benchmark scripts: the fixed set of gaits they all evaluate.

The benchmarks are scripts (``python benchmarks/NAME.py``), not a package: Python puts a script's
own folder first on ``sys.path``, so they import this module as ``common`` from any directory.
"""

from __future__ import annotations

import numpy as np

from hexapod_ga.config import robot
from hexapod_ga.config.settings import InitConfig
from hexapod_ga.evolve.operators import random_chromosomes


def benchmark_gaits(n_random: int = 20, seed: int = 2024) -> list[tuple[str, np.ndarray]]:
    """The reference tripod and ``n_random`` seeded random genomes, drawn as the GA draws them."""
    rng = np.random.default_rng(seed)
    gaits = [("tripod", robot.mantis().reference_gait())]
    for i, genome in enumerate(
        random_chromosomes((n_random, robot.mantis().legs), InitConfig(), rng)
    ):
        gaits.append((f"random-{i:02d}", genome))
    return gaits
