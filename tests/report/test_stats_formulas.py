"""The report's statistics (hexapod_ga.report.statistics.stats) against their formulas worked by
hand: the confidence band, Holm's adjustment, Vargha and Delaney's A12, the Mann-Whitney U test and
the generations to a fraction of the final value."""

from __future__ import annotations

import numpy as np
import pytest

from hexapod_ga.report.statistics import stats


def test_confidence_interval_matches_the_t_formula_by_hand():
    band = stats.mean_confidence_interval(np.array([[1.0, 10.0], [2.0, np.nan], [3.0, 30.0]]))
    # column 0: mean 2, s = 1, n = 3, t(0.975, 2) = 4.302652729911275
    half = 4.302652729911275 / np.sqrt(3)
    assert band.mean[0] == pytest.approx(2.0)
    assert (band.low[0], band.high[0]) == pytest.approx((2.0 - half, 2.0 + half))
    # column 1: 10 and 30: mean 20, s = sqrt(200), n = 2, t(0.975, 1) = 12.706204736174707
    half = 12.706204736174707 * np.sqrt(200) / np.sqrt(2)
    assert band.mean[1] == pytest.approx(20.0)
    assert band.high[1] == pytest.approx(20.0 + half)
    assert band.n.tolist() == [3, 2]


def test_confidence_interval_of_one_seed_has_no_band():
    band = stats.mean_confidence_interval(np.array([[4.0, 5.0]]))
    assert band.mean.tolist() == [4.0, 5.0]
    assert np.isnan(band.low).all() and np.isnan(band.high).all()


def test_holm_adjusts_a_known_family():
    # sorted 0.005, 0.01, 0.03, 0.04 with m = 4: 4*0.005 = 0.02, 3*0.01 = 0.03,
    # 2*0.03 = 0.06, 1*0.04 = 0.04 -> monotone 0.06
    adjusted = stats.holm(np.array([0.01, 0.04, 0.03, 0.005]))
    assert adjusted == pytest.approx([0.03, 0.06, 0.06, 0.02])


def test_holm_caps_at_one_and_skips_missing_tests():
    adjusted = stats.holm(np.array([0.5, np.nan, 0.4]))
    # m = 2: 2*0.4 = 0.8, then max(0.8, 1*0.5) = 0.8
    assert adjusted[[0, 2]] == pytest.approx([0.8, 0.8])
    assert np.isnan(adjusted[1])
    assert stats.holm(np.array([0.6, 0.7])) == pytest.approx([1.0, 1.0])


def test_vargha_delaney_a12_of_known_samples():
    # a=[1,2,3] vs b=[1,1,1]: 3 ties (1.5) + 6 wins, over 9 pairs
    assert stats.vargha_delaney_a12(np.array([1, 2, 3]), np.array([1, 1, 1])) == pytest.approx(
        7.5 / 9
    )
    assert stats.vargha_delaney_a12(np.array([5, 6]), np.array([1, 2])) == 1.0
    assert stats.vargha_delaney_a12(np.array([1, 2]), np.array([5, 6])) == 0.0
    assert stats.vargha_delaney_a12(np.array([1, 2]), np.array([1, 2])) == 0.5


def test_mann_whitney_u_of_separated_samples_gives_the_exact_p():
    # 3 vs 3, all of a below b: U = 0; exact two-sided p = 2 / C(6, 3) = 0.1
    u, p = stats.mann_whitney_u(np.array([1.0, 2.0, 3.0]), np.array([4.0, 5.0, 6.0]))
    assert u == 0.0
    assert p == pytest.approx(0.1)


def test_mann_whitney_u_of_tied_or_empty_samples():
    assert stats.mann_whitney_u(np.array([2.0, 2.0]), np.array([2.0]))[1] == 1.0
    assert np.isnan(stats.mann_whitney_u(np.array([]), np.array([1.0]))[1])


def test_generations_to_fraction_finds_the_first_crossing():
    x = np.array([1.0, 2.0, 3.0, 4.0])
    assert stats.generations_to_fraction(x, np.array([1.0, 5.0, 9.0, 10.0])) == 3.0
    assert stats.generations_to_fraction(x, np.array([9.5, 9.6, 9.8, 10.0])) == 1.0
    assert np.isnan(stats.generations_to_fraction(x, np.zeros(4)))
