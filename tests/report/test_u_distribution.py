"""The exact Mann-Whitney test (hexapod_ga.report.statistics.u_distribution) against an
enumeration of every split that shares no code with it: U counted pair by pair, ties a half."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy import stats as scipy_stats

from hexapod_ga.report.statistics import u_distribution


def enumerated_p(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    """U of ``a`` and the two-sided p over every split of the pooled values, by brute force."""

    def u_of(x: np.ndarray, y: np.ndarray) -> float:
        return float((x[:, None] > y[None, :]).sum() + 0.5 * (x[:, None] == y[None, :]).sum())

    pooled = np.concatenate([a, b])
    everyone = set(range(pooled.size))
    us = []
    for chosen in itertools.combinations(range(pooled.size), a.size):
        rest = sorted(everyone - set(chosen))
        us.append(u_of(pooled[list(chosen)], pooled[rest]))
    us = np.array(us)
    observed = u_of(a, b)
    lower, upper = np.mean(us <= observed + 1e-9), np.mean(us >= observed - 1e-9)
    return observed, min(1.0, 2 * min(lower, upper))


@pytest.mark.parametrize(
    ("a", "b"),
    [
        ([1.0, 2.0, 2.0, 5.0], [2.0, 3.0, 4.0, 4.0, 6.0]),  # ties across the samples
        ([0.5, 0.5, 0.5, 1.0, 2.0], [0.5, 1.0, 1.0, 3.0, 3.0]),  # many ties
        ([1.0, 1.0, 1.0], [1.0, 1.0, 2.0]),  # nearly all tied
        ([3.0, 4.0, 5.0, 6.0, 7.0], [1.0, 2.0, 3.0, 3.0, 3.5]),
    ],
)
def test_tied_samples_are_tested_by_the_split_count(a, b):
    a, b = np.array(a), np.array(b)
    expected_u, expected_p = enumerated_p(a, b)
    u, p = u_distribution.exact_test(a, b)
    assert u == expected_u
    assert p == pytest.approx(expected_p, rel=1e-12)


def test_untied_samples_get_scipys_exact_test_and_the_enumeration_agrees():
    rng = np.random.default_rng(4)
    for n_a, n_b in [(3, 4), (5, 5), (6, 4)]:
        a, b = rng.normal(size=n_a), rng.normal(0.8, 1, size=n_b)
        exact = scipy_stats.mannwhitneyu(a, b, method="exact")
        u, p = u_distribution.exact_test(a, b)
        assert (u, p) == (exact.statistic, exact.pvalue)
        assert p == pytest.approx(enumerated_p(a, b)[1], rel=1e-12)
        assert u_distribution.tied_test(a, b)[1] == pytest.approx(p, rel=1e-12)


def test_ten_against_ten_is_exact_where_scipys_auto_would_approximate():
    # A12 0.83 (U 83 of 100): the exact p is 0.0115, 0.046 after Holm over 4 conditions;
    # scipy's "auto" (both samples above 8) gives the normal approximation, 0.056 after Holm.
    b = np.arange(10.0)
    a = np.array([100.0 + i for i in range(8)] + [1.5, 0.5])  # beats 8 x 10 + 2 + 1 values
    u, p = u_distribution.exact_test(a, b)
    assert u == 83
    assert 4 * p == pytest.approx(0.04598, abs=1e-5)
    auto = scipy_stats.mannwhitneyu(a, b, method="auto").pvalue
    assert 4 * auto == pytest.approx(0.05608, abs=1e-5)


def test_the_untied_distribution_has_the_extreme_splits_at_two_over_c_20_10():
    p = u_distribution.untied_two_sided_p(10, 10)
    assert p[0] == p[-1] == pytest.approx(2 / 184_756)  # 1.1e-5
    assert u_distribution.untied_u_probabilities(5, 5).sum() == pytest.approx(1.0)


def test_the_reports_tests_are_the_exact_test_at_ten_against_ten_and_with_ties():
    # every Mann-Whitney p the report prints comes from stats.mann_whitney_u: the exact test,
    # where scipy's automatic method would approximate (both samples above 8) or ignore ties
    from hexapod_ga.report.statistics import stats

    a, b = np.arange(10) + 4.5, np.arange(10.0)  # untied, U = 85 of 100
    exact = scipy_stats.mannwhitneyu(a, b, method="exact").pvalue
    approximated = scipy_stats.mannwhitneyu(a, b, method="auto").pvalue
    assert abs(exact - approximated) > 0.05 * exact  # the two differ here
    assert stats.mann_whitney_u(a, b)[1] == exact
    assert stats.location_tests([(a, b)]).p[0] == exact
    tied_a, tied_b = np.floor(a), b  # five values tied across the samples
    assert stats.mann_whitney_u(tied_a, tied_b) == u_distribution.tied_test(tied_a, tied_b)
