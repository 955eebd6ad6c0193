"""The smallest effect a family can detect with the planned seeds.

Two views of it, both for the best comparison of a family of ``m`` (Holm multiplies the smallest
p-value by ``m``, so it is the first that can pass, and only where ``m p < 0.05``):

- :func:`smallest_a12`: the smallest A12 whose exact two-sided Mann-Whitney p-value, times
  ``m``, is below 0.05 (untied samples). At 10 seeds against 10: 0.83 for a family of 4, 0.86
  of 8, 0.87 of 12, 0.90 of 24; at 5 against 5, 1.00 for any family of 2 to 6.
- :func:`detectable_ratio`: by simulation, the smallest ratio of mean fitness at which the
  comparison passes in at least 80 % of repetitions, the runs drawn log-normal with the spread
  of a committed study's runs (the s.d. of log fitness over seeds within each strategy and
  condition, pooled: :func:`log_spread`).
- :func:`detectable_sd_ratio`: the same for Brown-Forsythe, the ratio of s.d. (normal runs).
"""

from __future__ import annotations

import numpy as np

from hexapod_ga.report.statistics import u_distribution

ALPHA = 0.05
POWER = 0.8
REPETITIONS = 4000
SEED = 0


def smallest_a12(n_a: int, n_b: int, family: int, alpha: float = ALPHA) -> tuple[float, float]:
    """``(A12, p)``: the smallest A12 above 0.5 whose exact two-sided p (untied samples of
    ``n_a`` and ``n_b``) times ``family`` is below ``alpha``, and that p; ``(nan, nan)`` where
    none is."""
    p = u_distribution.untied_two_sided_p(n_a, n_b)
    u = np.arange(p.size)
    passing = np.flatnonzero((family * p < alpha) & (2 * u > n_a * n_b))
    if passing.size == 0:
        return float("nan"), float("nan")
    first = passing[0]
    return float(first / (n_a * n_b)), float(p[first])


def u_statistics(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """U of ``a`` against ``b`` for each row: shapes ``(rows, n_a)`` and ``(rows, n_b)``."""
    greater = (a[:, :, None] > b[:, None, :]).sum(axis=(1, 2))
    ties = (a[:, :, None] == b[:, None, :]).sum(axis=(1, 2))
    return greater + 0.5 * ties


def log_spread(values: np.ndarray, cells: np.ndarray) -> float:
    """The pooled within-cell s.d. of ``log(values)``: ``values`` shape ``(runs,)``, ``cells``
    the runs' cell labels (strategy and condition), each cell's mean removed."""
    logs = np.log(np.asarray(values, dtype=float))
    cells = np.asarray(cells)
    squares, freedom = 0.0, 0
    for cell in np.unique(cells):
        one = logs[cells == cell]
        squares += ((one - one.mean()) ** 2).sum()
        freedom += one.size - 1
    return float(np.sqrt(squares / freedom))


def pass_rate(
    ratio: float, sd: float, n: int, family: int, repetitions: int = REPETITIONS, seed: int = SEED
) -> float:
    """How often the exact Mann-Whitney test of ``n`` log-normal runs (log s.d. ``sd``) whose
    mean is ``ratio`` times that of ``n`` others gives ``family * p < ALPHA``."""
    rng = np.random.default_rng(seed)
    a = rng.normal(np.log(ratio), sd, (repetitions, n))
    b = rng.normal(0.0, sd, (repetitions, n))
    p = u_distribution.untied_two_sided_p(n, n)
    u = u_statistics(a, b).astype(int)  # continuous draws: no ties
    return float(np.mean(family * p[u] < ALPHA))


def detectable_ratio(sd: float, n: int, family: int, power: float = POWER) -> float:
    """The smallest ratio of means (on a grid of 0.01) that :func:`pass_rate` passes at least
    ``power`` of the time; NaN where even 4.0 does not (too few seeds for the family)."""
    for ratio in np.arange(1.01, 4.0, 0.01):
        if pass_rate(float(ratio), sd, n, family) >= power:
            return float(round(ratio, 2))
    return float("nan")


def brown_forsythe_p(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Brown-Forsythe p-values of many pairs at once, shape ``(pairs, n)`` each: the one-way
    ANOVA of the absolute deviations from each sample's median (Levene's test about the
    median), vectorised."""
    from scipy import stats

    z = [np.abs(x - np.median(x, axis=1, keepdims=True)) for x in (a, b)]
    n = a.shape[1]
    means = [d.mean(axis=1) for d in z]
    grand = (means[0] + means[1]) / 2
    between = n * ((means[0] - grand) ** 2 + (means[1] - grand) ** 2)
    within = sum(((d - m[:, None]) ** 2).sum(axis=1) for d, m in zip(z, means, strict=True))
    f = between / (within / (2 * n - 2))
    return stats.f.sf(f, 1, 2 * n - 2)


def detectable_sd_ratio(n: int, family: int, power: float = POWER, seed: int = SEED) -> float:
    """The smallest ratio of s.d. (grid of 0.1, normal runs) at which Brown-Forsythe of ``n``
    against ``n`` gives ``family * p < ALPHA`` at least ``power`` of the time."""
    rng = np.random.default_rng(seed)
    base = rng.normal(size=(2, REPETITIONS, n))
    for ratio in np.arange(1.1, 20.0, 0.1):
        if np.mean(family * brown_forsythe_p(ratio * base[0], base[1]) < ALPHA) >= power:
            return float(round(ratio, 1))
    return float("nan")
