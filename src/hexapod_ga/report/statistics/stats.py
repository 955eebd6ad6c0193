"""The statistics of the report, as pure functions of arrays.

=====================================  ===========================================================
function                               what
=====================================  ===========================================================
:func:`mean_confidence_interval`       mean over seeds with a two-sided t-based confidence band
:func:`mann_whitney_u`                 two-sided exact Mann-Whitney U test of two samples, ties too
:func:`holm`                           Holm's step-down correction of a family of p-values
:func:`vargha_delaney_a12`             Vargha-Delaney A12 effect size, P(a > b) + P(a = b) / 2
:func:`brown_forsythe`                 Brown-Forsythe test of equal variances (Levene's, median)
:func:`location_tests`                 Mann-Whitney U over a family, Holm-corrected, gated
:func:`spread_tests`                   Brown-Forsythe over a family, Holm-corrected, gated
:func:`generations_to_fraction`        first x at which a curve reaches a fraction of its end
=====================================  ===========================================================

A test that its data cannot support gives no p-value. :func:`location_tests` and
:func:`spread_tests` check each comparison's preconditions before testing it and give, instead of
a p-value, the reason it was not tested (:data:`TOO_FEW_SEEDS`, :data:`CANNOT_BE_TESTED`):

- Mann-Whitney U: the smallest two-sided p that samples of ``n_a`` and ``n_b`` untied values
  allow is ``2 / C(n_a + n_b, n_a)``; Holm multiplies the smallest p of ``m`` comparisons by
  ``m``. A comparison whose ``m * 2 / C(n_a + n_b, n_a)`` is not below ``alpha`` can never be
  significant: too few seeds (2 against 2: 0.33; 5 against 5 over 2 conditions: 0.016). All
  values tied: cannot be tested.
- Brown-Forsythe: at fewer than :data:`MIN_SPREAD_SEEDS` values per sample it does not measure
  what it claims (2 per sample: the deviations from the median are equal, the statistic is
  infinite and p is 0; 3: a structural zero caps F at 4, below the 5 % point 7.71 of F(1, 4);
  4: it rejects 6.6 % of equal-variance normal pairs at the 5 % level, docs/statistics.md):
  too few seeds. Deviations constant within both samples: cannot be tested.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from hexapod_ga.report.statistics import u_distribution

ALPHA = 0.05
# Brown-Forsythe's smallest sample (see the module's docstring).
MIN_SPREAD_SEEDS = 5
# Why a comparison has no p-value.
TOO_FEW_SEEDS = "too few seeds"
CANNOT_BE_TESTED = "cannot be tested"


def _scipy_stats():
    """``scipy.stats``, imported on first use (about 1 s of start-up): the commands that import
    this module only to read or join summaries compute no test."""
    from scipy import stats

    return stats


@dataclass(frozen=True)
class ConfidenceBand:
    """Mean and t-based confidence band per point, each of shape ``(points,)``.

    ``n`` counts the finite values behind each point; ``low`` and ``high`` are NaN where
    ``n < 2`` (one seed gives no spread).
    """

    mean: np.ndarray
    low: np.ndarray
    high: np.ndarray
    n: np.ndarray


def mean_confidence_interval(values: np.ndarray, confidence: float = 0.95) -> ConfidenceBand:
    """Mean over the first axis with a two-sided Student-t confidence interval.

    Args:
        values: shape ``(seeds, points)``; NaN marks a seed without a value at a point.
        confidence: the interval's coverage, e.g. 0.95.

    Returns:
        The band: ``mean +- t_{(1+confidence)/2, n-1} * s / sqrt(n)``, with ``s`` the sample
        standard deviation (``ddof=1``) over the seeds present at each point.
    """
    values = np.atleast_2d(np.asarray(values, dtype=float))
    finite = np.isfinite(values)
    n = finite.sum(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        total = np.where(finite, values, 0.0).sum(axis=0)
        mean = np.where(n > 0, total / np.maximum(n, 1), np.nan)
        squares = np.where(finite, (values - mean) ** 2, 0.0).sum(axis=0)
        sd = np.sqrt(squares / (n - 1))
        half = _scipy_stats().t.ppf(0.5 + confidence / 2.0, n - 1) * sd / np.sqrt(n)
    half = np.where(n >= 2, half, np.nan)
    return ConfidenceBand(mean=mean, low=mean - half, high=mean + half, n=n)


def mann_whitney_u(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    """Two-sided exact Mann-Whitney U test (:func:`u_distribution.exact_test`: exact at every
    sample size, ties included; never the normal approximation).

    Args:
        a, b: the two samples, shape ``(n_a,)`` and ``(n_b,)``; NaNs are dropped.

    Returns:
        ``(U, p)``: U of sample ``a`` and the two-sided p-value; ``(nan, nan)`` if either sample
        is empty, ``(U, 1.0)`` if all values are tied (no evidence of a difference).
    """
    a = _finite(a)
    b = _finite(b)
    if a.size == 0 or b.size == 0:
        return float("nan"), float("nan")
    if np.unique(np.concatenate([a, b])).size == 1:
        return a.size * b.size / 2.0, 1.0
    return u_distribution.exact_test(a, b)


def holm(p_values: np.ndarray) -> np.ndarray:
    """Holm's step-down adjustment of a family of p-values.

    The ``i``-th smallest of ``m`` p-values becomes ``max_{j<=i} min(1, (m - j) * p_(j))``
    (0-based ``j``), which controls the family-wise error rate.

    Args:
        p_values: shape ``(m,)``; NaN entries (tests that could not be done) are left NaN and do
            not count towards ``m``.

    Returns:
        The adjusted p-values, shape ``(m,)``, in the input's order.
    """
    p = np.asarray(p_values, dtype=float)
    adjusted = np.full_like(p, np.nan)
    present = np.flatnonzero(np.isfinite(p))
    m = present.size
    if m == 0:
        return adjusted
    order = present[np.argsort(p[present], kind="stable")]
    stepped = np.minimum(1.0, (m - np.arange(m)) * p[order])
    adjusted[order] = np.maximum.accumulate(stepped)
    return adjusted


def vargha_delaney_a12(a: np.ndarray, b: np.ndarray) -> float:
    """Vargha-Delaney A12: the probability that a value of ``a`` beats one of ``b``, ties half.

    ``A12 = (#{a_i > b_j} + 0.5 * #{a_i = b_j}) / (n_a * n_b)``; 0.5 means no effect, 1 that
    every value of ``a`` is larger. NaNs are dropped; NaN if either sample is empty.
    """
    a = _finite(a)
    b = _finite(b)
    if a.size == 0 or b.size == 0:
        return float("nan")
    greater = (a[:, None] > b[None, :]).sum()
    ties = (a[:, None] == b[None, :]).sum()
    return float((greater + 0.5 * ties) / (a.size * b.size))


def generations_to_fraction(x: np.ndarray, y: np.ndarray, fraction: float = 0.9) -> float:
    """The first ``x`` at which the curve ``y`` reaches ``fraction`` of its last value.

    Args:
        x: shape ``(points,)``, increasing (e.g. effective generations).
        y: shape ``(points,)``, the curve (e.g. the mean best-so-far fitness over seeds).
        fraction: of the last value, e.g. 0.9.

    Returns:
        ``x[i]`` for the smallest ``i`` with ``y[i] >= fraction * y[-1]``; NaN when the curve is
        empty or its last value is not positive (a fraction of it means nothing then).
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if y.size == 0 or not np.isfinite(y[-1]) or y[-1] <= 0:
        return float("nan")
    reached = np.flatnonzero(y >= fraction * y[-1])
    return float(x[reached[0]])


def brown_forsythe(a: np.ndarray, b: np.ndarray) -> float:
    """The p-value of the Brown-Forsythe test of equal variances (Levene's test about the
    median, robust to the skewed fitness of failed runs); NaNs dropped.

    Ungated: :func:`spread_tests` decides whether the samples can support it.
    """
    return float(_scipy_stats().levene(_finite(a), _finite(b), center="median").pvalue)


def smallest_mann_whitney_p(n_a: int, n_b: int) -> float:
    """The smallest two-sided p-value of the exact Mann-Whitney U test of untied samples of
    ``n_a`` and ``n_b`` values: both extreme orderings, ``2 / C(n_a + n_b, n_a)``, at most 1."""
    if n_a == 0 or n_b == 0:
        return 1.0
    return min(1.0, 2.0 / math.comb(n_a + n_b, n_a))


@dataclass(frozen=True)
class FamilyTests:
    """A family of two-sample comparisons, each of shape ``(comparisons,)``.

    ``p`` and ``p_holm`` (Holm over the tested comparisons) are NaN where a comparison was not
    tested; ``untested`` then says why (:data:`TOO_FEW_SEEDS`, :data:`CANNOT_BE_TESTED`) and is
    ``""`` where it was.
    """

    p: np.ndarray
    p_holm: np.ndarray
    untested: list[str]

    def columns(self) -> dict[str, np.ndarray | list[str]]:
        """The table columns ``p``, ``p_holm`` and ``untested``, one row per comparison."""
        return {"p": self.p, "p_holm": self.p_holm, "untested": self.untested}


def location_tests(
    pairs: Sequence[tuple[np.ndarray, np.ndarray]], alpha: float = ALPHA
) -> FamilyTests:
    """Two-sided Mann-Whitney U tests of each pair ``(a, b)``, Holm-corrected, each done only
    where its seeds could give ``p_Holm < alpha`` and its values are not all tied."""
    samples = [(_finite(a), _finite(b)) for a, b in pairs]
    family = sum(a.size > 0 and b.size > 0 for a, b in samples)

    def reason(a: np.ndarray, b: np.ndarray) -> str:
        if family * smallest_mann_whitney_p(a.size, b.size) >= alpha:
            return TOO_FEW_SEEDS
        if np.unique(np.concatenate([a, b])).size == 1:
            return CANNOT_BE_TESTED
        return ""

    return _family(samples, reason, lambda a, b: mann_whitney_u(a, b)[1])


def spread_tests(pairs: Sequence[tuple[np.ndarray, np.ndarray]]) -> FamilyTests:
    """Brown-Forsythe tests of equal variances of each pair ``(a, b)``, Holm-corrected, each done
    only with :data:`MIN_SPREAD_SEEDS` values per sample and deviations from the median that
    vary within a sample (its p is continuous: a gated comparison can reach any level)."""

    def reason(a: np.ndarray, b: np.ndarray) -> str:
        if min(a.size, b.size) < MIN_SPREAD_SEEDS:
            return TOO_FEW_SEEDS
        deviations = [np.abs(x - np.median(x)) for x in (a, b)]
        if all(np.ptp(d) == 0 for d in deviations):
            return CANNOT_BE_TESTED
        return ""

    samples = [(_finite(a), _finite(b)) for a, b in pairs]
    return _family(samples, reason, brown_forsythe)


def _family(samples, reason, test) -> FamilyTests:
    """Test the samples whose ``reason`` is empty, and Holm-correct their p-values."""
    untested = [reason(a, b) for a, b in samples]
    p = np.array(
        [test(a, b) if not why else np.nan for (a, b), why in zip(samples, untested, strict=True)],
        dtype=float,
    )
    return FamilyTests(p=p, p_holm=holm(p), untested=untested)


def _finite(values: np.ndarray) -> np.ndarray:
    values = np.asarray(values, dtype=float).ravel()
    return values[np.isfinite(values)]
