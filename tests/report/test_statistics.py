"""The report's tests check their own preconditions (hexapod_ga.report.statistics.stats): a
comparison its seeds cannot support gets "too few seeds" or "cannot be tested", never a p-value or a
verdict.

Each statistic the report prints is put to 2 seeds per strategy (the demo's) and to 5 (a
study's); tests/report/test_findings.py puts findings.md and results.tex to the same seeds.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats as scipy_stats

from hexapod_ga.report.statistics import stats
from hexapod_ga.report.statistics.power import brown_forsythe_p

SEPARATED_5 = ([5.0, 6, 7, 8, 9], [1.0, 2, 3, 4, 4.5])
SEPARATED_2 = ([6.15, 7.01], [4.0, 8.7])  # a demo's 2 seeds per strategy


def test_smallest_mann_whitney_p_is_both_extreme_orderings():
    assert stats.smallest_mann_whitney_p(2, 2) == pytest.approx(2 / 6)
    assert stats.smallest_mann_whitney_p(5, 5) == pytest.approx(2 / 252)
    # scipy's exact test reaches it on separated samples
    exact = scipy_stats.mannwhitneyu([1, 2, 3, 4], [5, 6, 7, 8], method="exact").pvalue
    assert exact == pytest.approx(stats.smallest_mann_whitney_p(4, 4))


def test_two_seeds_give_no_location_p_value():
    result = stats.location_tests([tuple(map(np.array, SEPARATED_2))])
    assert result.untested == [stats.TOO_FEW_SEEDS]
    assert np.isnan(result.p).all() and np.isnan(result.p_holm).all()


def test_five_seeds_are_tested_but_not_over_seven_conditions():
    pair = tuple(map(np.array, SEPARATED_5))
    two = stats.location_tests([pair, pair])  # 2 x 2/252 = 0.016 < 0.05
    assert two.untested == ["", ""]
    np.testing.assert_allclose(two.p_holm, 4 / 252)
    seven = stats.location_tests([pair] * 7)  # 7 x 2/252 = 0.056: no outcome is significant
    assert seven.untested == [stats.TOO_FEW_SEEDS] * 7
    assert np.isnan(seven.p_holm).all()


def test_all_tied_values_cannot_be_tested():
    result = stats.location_tests([(np.full(5, 3.0), np.full(5, 3.0))])
    assert result.untested == [stats.CANNOT_BE_TESTED] and np.isnan(result.p[0])


def test_brown_forsythe_is_levenes_test_about_the_median():
    rng = np.random.default_rng(3)
    a, b = rng.normal(0, 1, 5), rng.normal(0, 4, 5)
    expected = scipy_stats.levene(a, b, center="median").pvalue
    assert stats.brown_forsythe(a, b) == pytest.approx(expected, rel=1e-12)


# scipy's own statistic divides by the zero within-group spread of two values: the warning is
# the degenerate case this test shows
@pytest.mark.filterwarnings("ignore:divide by zero encountered:RuntimeWarning")
def test_two_seeds_give_no_spread_p_value_where_brown_forsythe_says_zero():
    a, b = map(np.array, SEPARATED_2)
    # the statistic that lied: equal deviations from the median, infinite F, p = 0
    assert scipy_stats.levene(a, b, center="median").pvalue == 0.0
    result = stats.spread_tests([(a, b)])
    assert result.untested == [stats.TOO_FEW_SEEDS] and np.isnan(result.p_holm[0])


def test_three_seeds_cannot_reach_five_percent_in_brown_forsythe():
    # with a structural zero in each sample, F over (1, 4) degrees of freedom is at most 4
    rng = np.random.default_rng(0)
    largest = max(
        scipy_stats.levene(rng.normal(0, 1, 3), rng.normal(0, s, 3), center="median").statistic
        for s in np.geomspace(1e-3, 1e3, 4000)
    )
    assert largest <= 4.0 + 1e-9
    assert largest < scipy_stats.f.ppf(0.95, 1, 4)  # 7.71
    assert stats.MIN_SPREAD_SEEDS > 3


def test_four_seeds_reject_equal_variances_too_often():
    # Under equal variances, Brown-Forsythe at 4 per sample rejects at the 5 % level about
    # 6.6 % of the time (200,000 pairs: 6.6 +- 0.06 %), at 5 about 0.6 %: 5 is the smallest
    # sample at which it does not claim more than it may.
    rng = np.random.default_rng(0)

    def rejection_rate(n: int, pairs: int = 200_000) -> float:
        a, b = rng.normal(size=(pairs, n)), rng.normal(size=(pairs, n))
        return float(np.mean(brown_forsythe_p(a, b) < 0.05))

    four, five = rejection_rate(4), rejection_rate(5)
    assert 0.062 < four < 0.068
    assert five < 0.05
    assert stats.MIN_SPREAD_SEEDS == 5


def test_constant_deviations_cannot_be_tested():
    a = np.array([0.0, 2.0, 0.0, 2.0, 0.0, 2.0])  # every deviation from the median 1 is 1
    b = np.array([5.0, 7.0, 5.0, 7.0, 5.0, 7.0])
    assert stats.spread_tests([(a, b)]).untested == [stats.CANNOT_BE_TESTED]
