"""The trend test (hexapod_ga.report.statistics.trend), tested on made-up runs: with a planted
growth of the lead it says "grows"; with none it says so at most 5 % of the time, within a
stated Monte-Carlo tolerance.

Made-up runs: a run's fitness at level ``l`` is ``exp(mu_l + u + w (x_l - mean x) + e_l)``,
``mu_l`` growing with the level by itself (all fitness grows), ``u`` the run's own level
(s.d. 0.2), ``w`` its own rate (s.d. 0.05), ``e_l`` noise (s.d. 0.05); decentralized's runs get
``lead + growth (x_l - x_0)`` more. The budget's levels are the budget study's checkpoints, one
run's history read at each; the legs' levels are 2, 3 and 4 leg pairs, independent runs each.

The tolerance: over ``R`` replicates the observed rate of "p < 0.05" has a Monte-Carlo s.e. of
``sqrt(0.05 * 0.95 / R)``; the test asserts the rate is at most ``0.05 + 2.5 s.e.`` and
prints it with its 95 % Clopper-Pearson interval (docs/statistics.md gives the measured rates).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats as scipy_stats

from hexapod_ga.report.statistics import trend

BUDGET = np.log2([350, 750, 1250, 1500, 2500, 3750, 5000, 7500, 15000])
LEG_PAIRS = np.array([2.0, 3.0, 4.0])
REPLICATES = 500
SEEDS = 5
TOLERANCE = 0.05 + 2.5 * math.sqrt(0.05 * 0.95 / REPLICATES)  # 0.074


def histories(rng, x, n, lead=0.0, growth=0.0) -> np.ndarray:
    """``(n, levels)`` made-up runs' fitness (the module's docstring)."""
    mu = np.log(5.0) + 0.4 * (x - x[0])
    run = rng.normal(0, 0.2, (n, 1))
    rate = rng.normal(0, 0.05, (n, 1))
    noise = rng.normal(0, 0.05, (n, x.size))
    return np.exp(mu + run + rate * (x - x.mean()) + noise + lead + growth * (x - x[0]))


def budget_rate(lead: float, growth: float, seed: int) -> float:
    rng = np.random.default_rng(seed)
    hits = 0
    for _ in range(REPLICATES):
        a = histories(rng, BUDGET, SEEDS, lead, growth)
        b = histories(rng, BUDGET, SEEDS)
        hits += trend.shared_runs_trend(BUDGET, a, b).p < 0.05
    return hits / REPLICATES


def legs_rate(lead: float, growth: float, seed: int) -> float:
    rng = np.random.default_rng(seed)
    hits = 0
    for i in range(REPLICATES):
        # each leg count's runs are their own: one column of independent histories each
        a = [histories(rng, LEG_PAIRS, SEEDS, lead, growth)[:, k] for k in range(3)]
        b = [histories(rng, LEG_PAIRS, SEEDS)[:, k] for k in range(3)]
        found = trend.independent_levels_trend(LEG_PAIRS, a, b, seed=i, permutations=499)
        hits += found.p < 0.05
    return hits / REPLICATES


def interval(rate: float) -> str:
    k = round(rate * REPLICATES)
    low = scipy_stats.beta.ppf(0.025, k, REPLICATES - k + 1) if k else 0.0
    high = scipy_stats.beta.ppf(0.975, k + 1, REPLICATES - k) if k < REPLICATES else 1.0
    return f"{rate:.3f} [{low:.3f}, {high:.3f}] of {REPLICATES}"


@pytest.mark.parametrize(
    ("rate", "name"),
    [
        (budget_rate, "budget"),
        (legs_rate, "legs"),
    ],
)
def test_with_no_lead_the_test_says_grows_or_shrinks_at_most_five_percent_of_the_time(rate, name):
    found = rate(0.0, 0.0, seed=1)
    print(f"{name}, no lead: {interval(found)}")
    assert found <= TOLERANCE


def test_with_a_constant_lead_the_test_keeps_its_level():
    # a lead of 1.5x at every level: a lead, but none that grows
    found = budget_rate(math.log(1.5), 0.0, seed=2)
    print(f"budget, constant lead 1.5x: {interval(found)}")
    assert found <= TOLERANCE
    legs = legs_rate(math.log(1.5), 0.0, seed=5)
    print(f"legs, constant lead 1.5x: {interval(legs)}")
    assert legs <= TOLERANCE


def test_a_planted_growth_is_found():
    # the lead grows from 1.0x at 350 evaluations to 2.0x at 15,000 (0.128 per doubling)
    growth = math.log(2.0) / (BUDGET[-1] - BUDGET[0])
    found = budget_rate(0.0, growth, seed=3)
    print(f"budget, lead 1.0x to 2.0x: {interval(found)}")
    assert found >= 0.8
    # the legs: from 1.0x at 4 legs to 2.2x at 8 (its runs independent, their spread whole)
    legs = legs_rate(0.0, 0.4, seed=4)
    print(f"legs, lead 1.0x to 2.2x: {interval(legs)}")
    assert legs >= 0.8


def test_the_slope_uses_every_level_not_the_endpoints():
    x = np.array([2.0, 3.0, 4.0])
    flat_ends = np.array([0.0, 0.3, 0.0])
    assert trend.slopes(x, flat_ends) == pytest.approx(0.0)
    middle = np.array([0.0, 0.0, 0.3])
    shifted = np.array([0.0, 0.3, 0.3])
    assert trend.slopes(x, middle) == pytest.approx(trend.slopes(x, shifted))  # (x - mean x)
    assert trend.slopes(np.log2([1, 2, 4, 8]), [0.0, 0.1, 0.2, 0.3]) == pytest.approx(0.1)


def test_the_log_ratio_has_no_ceiling_where_a12_stops_at_one():
    # every run of a beats every run of b at both levels (A12 1.00 and 1.00), the lead still grows
    a = np.array([[2.0, 4.0], [2.1, 4.2], [2.2, 4.4], [2.3, 4.6], [2.4, 4.8]])
    b = np.ones((5, 2))
    found = trend.shared_runs_trend([0.0, 1.0], a, b)
    assert found.slope == pytest.approx(math.log(2.0))
    assert found.exact and found.permutations == math.comb(10, 5)
    assert found.p == pytest.approx(2 / 252)  # the observed split and its mirror


def test_shared_runs_move_whole_histories_and_the_p_value_is_seeded():
    rng = np.random.default_rng(0)
    a, b = histories(rng, BUDGET, 10, growth=0.1), histories(rng, BUDGET, 10)
    drawn = trend.shared_runs_trend(BUDGET, a, b)
    assert not drawn.exact and drawn.permutations == trend.PERMUTATIONS + 1
    assert trend.shared_runs_trend(BUDGET, a, b).p == drawn.p
    assert drawn.p >= 1 / (trend.PERMUTATIONS + 1)


def test_a_mean_that_is_not_positive_gives_no_p_value():
    found = trend.shared_runs_trend([0.0, 1.0], np.array([[1.0, 0.0]] * 5), np.ones((5, 2)))
    assert np.isnan(found.p)


@pytest.mark.parametrize(
    ("slope", "p_holm", "verdict"),
    [
        (0.1, 0.01, "grows"),
        (-0.1, 0.01, "shrinks"),
        (0.1, 0.2, "cannot tell"),
        (0.1, float("nan"), "cannot tell"),
    ],
)
def test_the_verdict_names_a_direction_only_below_the_level(slope, p_holm, verdict):
    assert trend.trend_verdict(slope, p_holm, ("grows", "shrinks", "cannot tell"), 0.05) == verdict
