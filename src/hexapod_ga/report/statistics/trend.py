"""Does decentralized's lead grow with a level (the budget, the number of legs)?

**The measure.** At each level ``l`` the log ratio of the two strategies' mean fitness over
their runs, ``r_l = log(mean_a(l) / mean_b(l))``. A ratio, not a difference: a difference in
metres grows whenever all fitness grows (a longer budget, a longer robot), a ratio only when one
strategy's grows faster. A log, so that a lead and the same lead the other way are ``+r`` and
``-r``. And no ceiling: the A12 stops at 1 once every run of one strategy beats every run of the
other, where a lead can still grow.

**The statistic.** The least-squares slope of ``r_l`` against the levels' positions ``x_l``
over every level, not the endpoints alone (the budget: ``x = log2(evaluations)``, the checkpoints
being roughly geometric; the legs: ``x`` = leg pairs).

**The null hypothesis and what it makes exchangeable.** The null is that the two strategies'
runs are alike; then no lead, hence none that grows. What may be exchanged follows from how the
levels were measured:

- *Levels from the same runs* (:func:`shared_runs_trend`, the budget): the counts are one run's
  history read at different times, not independent samples, so the unit is the run's whole
  history. Under the null the ``n_a + n_b`` histories are exchangeable between the strategies:
  a permutation gives ``n_a`` whole histories to one strategy and the rest to the other, the
  same split at every level. All ``C(n_a + n_b, n_a)`` splits are enumerated where there are at
  most :data:`EXACT_LIMIT` (5 seeds against 5: 252), else :data:`PERMUTATIONS` are drawn.
- *Independent levels* (:func:`independent_levels_trend`, the legs): each level's runs are runs
  of their own. Under the null the labels are exchangeable within each level, independently of
  the other levels: each permutation splits each level's pooled runs afresh.

The two-sided p-value is the fraction of permutations (the observed labelling among them) whose
slope is at least as far from 0 as the observed one. "grows" only where the p-value, Holm-corrected
over the plan's family, is below 0.05 and the slope is positive (:func:`trend_verdict`).

What the test of the test measured (``tests/report/test_trend.py``, ``docs/statistics.md``): on
made-up runs with no lead it says "grows" or "shrinks" at most 5 % of the time within its
Monte-Carlo tolerance, and it finds a planted growth.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

EXACT_LIMIT = 20_000  # splits enumerated whole up to this many (8 seeds against 8: 12,870)
PERMUTATIONS = 9_999  # drawn beyond it, and for independent levels
SEED = 0  # of the permutations drawn: the same p-value on every machine
# a permuted slope equal to the observed one up to rounding counts as at least as far
_TOLERANCE = 1e-9


@dataclass(frozen=True)
class Trend:
    """A trend test's result.

    Attributes:
        x: the levels' positions, shape ``(levels,)``.
        log_ratios: ``log(mean_a / mean_b)`` at each level, shape ``(levels,)``.
        slope: the least-squares slope of ``log_ratios`` against ``x``.
        p: the two-sided permutation p-value (NaN where not tested).
        permutations: how many labellings the p-value counts over.
        exact: whether they are every split (not a random draw).
    """

    x: np.ndarray
    log_ratios: np.ndarray
    slope: float
    p: float
    permutations: int
    exact: bool


def slopes(x: np.ndarray, log_ratios: np.ndarray) -> np.ndarray:
    """Least-squares slopes of ``log_ratios`` (shape ``(..., levels)``) against ``x``."""
    x = np.asarray(x, dtype=float)
    centred = x - x.mean()
    return (np.asarray(log_ratios) * centred).sum(axis=-1) / (centred**2).sum()


def log_ratio(mean_a: np.ndarray, mean_b: np.ndarray) -> np.ndarray:
    """``log(mean_a / mean_b)``; NaN where a mean is not positive (a ratio means nothing)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.log(np.asarray(mean_a) / np.asarray(mean_b))
    positive = (np.asarray(mean_a) > 0) & (np.asarray(mean_b) > 0)
    return np.where(positive, ratio, np.nan)


def shared_runs_trend(x: Sequence[float], a: np.ndarray, b: np.ndarray, seed: int = SEED) -> Trend:
    """The trend of the lead of ``a`` over ``b`` where every level is read from the same runs.

    Args:
        x: the levels' positions, shape ``(levels,)``.
        a, b: each run's value at each level, shape ``(n_a, levels)`` and ``(n_b, levels)``:
            row ``i`` is one run's history.
        seed: of the permutations, where they are drawn rather than enumerated.
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    pooled = np.concatenate([a, b])  # (runs, levels)
    n_a, n = a.shape[0], pooled.shape[0]
    observed = log_ratio(a.mean(axis=0), b.mean(axis=0))
    exact = math.comb(n, n_a) <= EXACT_LIMIT
    if exact:
        members = np.array(list(itertools.combinations(range(n), n_a)))
    else:
        rng = np.random.default_rng(seed)
        order = rng.permuted(np.tile(np.arange(n), (PERMUTATIONS, 1)), axis=1)
        members = np.concatenate([np.arange(n_a)[None, :], order[:, :n_a]])
    sum_a = pooled[members].sum(axis=1)  # (permutations, levels)
    mean_a = sum_a / n_a
    mean_b = (pooled.sum(axis=0) - sum_a) / (n - n_a)
    return _trend(np.asarray(x, dtype=float), observed, log_ratio(mean_a, mean_b), exact)


def independent_levels_trend(
    x: Sequence[float],
    a: Sequence[np.ndarray],
    b: Sequence[np.ndarray],
    seed: int = SEED,
    permutations: int = PERMUTATIONS,
) -> Trend:
    """The trend of the lead of ``a`` over ``b`` where each level's runs are runs of their own.

    Args:
        x: the levels' positions, shape ``(levels,)``.
        a, b: for each level, its runs' values, shape ``(n_a_l,)`` and ``(n_b_l,)``.
        seed, permutations: the permutations drawn (each level split afresh in each).
    """
    rng = np.random.default_rng(seed)
    observed, permuted = [], []
    for level_a, level_b in zip(a, b, strict=True):
        level_a, level_b = np.asarray(level_a, dtype=float), np.asarray(level_b, dtype=float)
        pooled = np.concatenate([level_a, level_b])
        observed.append(log_ratio(level_a.mean(), level_b.mean()))
        order = rng.permuted(np.tile(np.arange(pooled.size), (permutations, 1)), axis=1)
        shuffled = pooled[order]
        permuted.append(
            log_ratio(
                shuffled[:, : level_a.size].mean(axis=1), shuffled[:, level_a.size :].mean(axis=1)
            )
        )
    permuted_ratios = np.concatenate(
        [np.array(observed)[None, :], np.stack(permuted, axis=1)]
    )  # the observed labelling counted among the permutations
    return _trend(np.asarray(x, dtype=float), np.array(observed), permuted_ratios, exact=False)


def _trend(x: np.ndarray, observed: np.ndarray, permuted: np.ndarray, exact: bool) -> Trend:
    """The slope of ``observed`` and its two-sided p-value among the ``permuted`` log ratios
    (shape ``(permutations, levels)``, the observed labelling among them)."""
    slope = float(slopes(x, observed))
    permuted_slopes = slopes(x, permuted)
    if not np.isfinite(slope) or not np.isfinite(permuted_slopes).all():
        p = float("nan")
    else:
        reach = np.abs(permuted_slopes) >= abs(slope) * (1 - _TOLERANCE) - _TOLERANCE
        p = float(reach.mean())
    return Trend(
        x=x, log_ratios=observed, slope=slope, p=p, permutations=len(permuted), exact=exact
    )


def smallest_p(n_a: int, n_b: int, independent_levels: bool = False) -> float:
    """The smallest p-value the test can give: 2 / C(n_a + n_b, n_a) for shared runs enumerated
    whole (the observed split and its mirror), 1 / (permutations + 1) where drawn."""
    if independent_levels or math.comb(n_a + n_b, n_a) > EXACT_LIMIT:
        return 1 / (PERMUTATIONS + 1)
    return 2 / math.comb(n_a + n_b, n_a)


def trend_verdict(slope: float, p_holm: float, words: tuple[str, str, str], alpha: float) -> str:
    """``words[0]`` (grows) where ``p_holm < alpha`` and the slope is positive, ``words[1]``
    (shrinks) where it is negative, else ``words[2]`` (cannot tell)."""
    if not (np.isfinite(p_holm) and p_holm < alpha) or slope == 0:
        return words[2]
    return words[0] if slope > 0 else words[1]
