"""The exact two-sided Mann-Whitney U test, ties included.

Under the null hypothesis that both samples come from one distribution, the ``n_a + n_b`` pooled
values are exchangeable: each of the ``C(n_a + n_b, n_a)`` ways of splitting them into a sample
of ``n_a`` and one of ``n_b`` is equally likely. The exact test counts the splits whose U is as
far from its centre as the observed one, or further.

- **Untied values**: scipy's ``mannwhitneyu(..., method="exact")``, the distribution of U over
  the splits of the ranks 1..N (:func:`exact_test`). scipy's ``method="auto"`` would switch to
  the normal approximation once both samples exceed 8 values, which at 10 against 10 is off by a
  fifth (an A12 of 0.83 gives p 0.0115 exact, 0.0140 approximated).
- **Tied values**: scipy's exact method makes no correction for ties (its documentation says so:
  it uses the untied distribution whatever the data). Here tied values get their midranks and
  the distribution is that of the rank sum over the splits of these midranks, the permutation
  distribution of U given the values (:func:`rank_sum_counts`, counted by dynamic programming,
  exact for any sample size the report meets).

The two-sided p-value is ``min(1, 2 min(P(U <= u), P(U >= u)))``, scipy's definition.
"""

from __future__ import annotations

import numpy as np


def doubled_midranks(values: np.ndarray) -> np.ndarray:
    """Twice the midranks of ``values`` (shape ``(n,)``), as integers: midranks are whole or half
    numbers, so twice them are whole and the rank sums can index an array."""
    from scipy import stats

    return np.rint(2 * stats.rankdata(values)).astype(np.int64)


def rank_sum_counts(scores: np.ndarray, n_a: int) -> np.ndarray:
    """How many subsets of ``n_a`` of the ``scores`` have each sum.

    Args:
        scores: shape ``(n,)``, non-negative integers (:func:`doubled_midranks`).
        n_a: the size of the subsets.

    Returns:
        ``counts``, shape ``(scores.sum() + 1,)``: ``counts[s]`` subsets sum to ``s`` (as floats:
        ``C(80, 40)`` is 1.1e23, exact to float64's 16 digits).
    """
    scores = np.asarray(scores, dtype=np.int64)
    total = int(scores.sum())
    # counts[k, s]: subsets of k of the scores seen so far with sum s
    counts = np.zeros((n_a + 1, total + 1))
    counts[0, 0] = 1.0
    for score in scores:
        counts[1:, score:] = counts[1:, score:] + counts[:-1, : total + 1 - score]
    return counts[n_a]


def tied_test(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    """``(U, p)``: U of ``a`` and the two-sided p-value from the permutation distribution of the
    rank sum of ``a`` given the pooled values (their midranks); both samples non-empty."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    scores = doubled_midranks(np.concatenate([a, b]))
    counts = rank_sum_counts(scores, a.size)
    probabilities = counts / counts.sum()
    observed = int(scores[: a.size].sum())
    lower, upper = probabilities[: observed + 1].sum(), probabilities[observed:].sum()
    u = observed / 2 - a.size * (a.size + 1) / 2
    return float(u), float(min(1.0, 2 * min(lower, upper)))


def exact_test(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    """The exact two-sided Mann-Whitney U test of samples ``a`` and ``b`` (finite values, both
    non-empty): scipy's exact test where no value is tied, :func:`tied_test` where some are.

    Returns:
        ``(U, p)``: U of ``a`` (``#{a_i > b_j} + #{a_i = b_j} / 2``) and the two-sided p-value.
    """
    from scipy import stats

    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if np.unique(np.concatenate([a, b])).size < a.size + b.size:
        return tied_test(a, b)
    result = stats.mannwhitneyu(a, b, alternative="two-sided", method="exact")
    return float(result.statistic), float(result.pvalue)


def untied_u_probabilities(n_a: int, n_b: int) -> np.ndarray:
    """``P(U = u)`` for ``u = 0 .. n_a n_b`` under the null, untied samples: shape
    ``(n_a n_b + 1,)``."""
    scores = 2 * np.arange(1, n_a + n_b + 1)
    counts = rank_sum_counts(scores, n_a)
    # rank sums of n_a untied ranks run from n_a(n_a+1)/2 in steps of 1 (2 in doubled ranks)
    lowest = n_a * (n_a + 1)
    by_u = counts[lowest : lowest + 2 * n_a * n_b + 1 : 2]
    return by_u / by_u.sum()


def untied_two_sided_p(n_a: int, n_b: int) -> np.ndarray:
    """The exact two-sided p-value of each ``u = 0 .. n_a n_b``, untied samples."""
    probabilities = untied_u_probabilities(n_a, n_b)
    lower = np.cumsum(probabilities)
    upper = np.cumsum(probabilities[::-1])[::-1]
    return np.minimum(1.0, 2 * np.minimum(lower, upper))
