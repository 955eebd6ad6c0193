"""Fitness terms, each a small pure function of the GPS trace of one evaluation window.

The paper: F = d, "the maximum distance traveled ... from its starting position", the GPS sampled
every control step, "the euclidean distance from the starting position" (ground plane). Options:
the forward (+x) displacement only, and a bonus for mean body height (the authors' code: 0.2).
"""

from __future__ import annotations

import numpy as np

from hexapod_ga.config.settings import DistanceKind, FitnessConfig

# The fitness of an evaluation whose simulation blew up: the lowest a distance can be, so that
# roulette selection never picks it (``hexapod_ga.evolve.operators.roulette``); the evaluation is
# marked
# ``unstable`` in the logs, so it is never mistaken for a gait that stood still.
FAILED_FITNESS = 0.0


def max_horizontal_distance(gps: np.ndarray) -> float:
    """Largest horizontal Euclidean distance (m) from the window's start, over the window.

    Args:
        gps: (W+1, 3) body centre of mass (m); row 0 is the start.
    """
    delta = gps[:, :2] - gps[0, :2]
    return float(np.sqrt(np.max(np.einsum("ij,ij->i", delta, delta))))


def max_forward_distance(gps: np.ndarray) -> float:
    """Largest displacement along +x (m) from the window's start, over the window (>= 0)."""
    return float(np.max(gps[:, 0] - gps[0, 0]))


def mean_height(gps: np.ndarray) -> float:
    """Mean height (m) of the body's centre of mass over the window's steps."""
    return float(np.mean(gps[1:, 2]))


def fitness(gps: np.ndarray, cfg: FitnessConfig) -> float:
    """The fitness of one evaluation (m): distance term + ``height_weight`` x mean height.

    ``gps`` holds the steps that were simulated: under the walking fitness the evaluation stops
    at the first fall, so this is the paper's distance up to the fall.
    """
    if cfg.distance is DistanceKind.euclidean:
        value = max_horizontal_distance(gps)
    else:
        value = max_forward_distance(gps)
    if cfg.height_weight:
        value += cfg.height_weight * mean_height(gps)
    return value
