"""The strategies as legs are added: the figure and the findings of one engine and fitness at
several leg counts, from made-up summaries."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from hexapod_ga.report.figures import legs
from hexapod_ga.report.statistics import leg_counts, stats

SEEDS = range(5)
DECENTRALIZED = [10.0, 11.0, 12.0, 13.0, 14.0]
# coev: level with decentralized on four legs, further behind with each leg pair
COEV = {4: [10.5, 11.5, 12.5, 13.5, 9.5], 6: [9.0, 10.0, 11.0, 12.0, 13.0], 8: [5.0, 6, 7, 8, 9]}
CENTRALIZED = [1.0, 2.0, 3.0, 4.0, 5.0]  # behind by far at every leg count


def _summary(legs: int, conditions=("none", "2")) -> tuple[pd.DataFrame, pd.DataFrame, dict]:
    values = {"decentralized": DECENTRALIZED, "coev": COEV[legs], "centralized": CENTRALIZED}
    rows = [
        {"strategy": s, "ablate": a, "seed": seed, "best_fitness_common": v[seed] + (a != "none")}
        for s, v in values.items()
        for a in conditions
        for seed in SEEDS
    ]
    meta = {
        "engine": "pybullet",
        "fitness": "walking",
        "scale": "study",
        "seeds": list(SEEDS),
        "budget": 1600 if legs != 6 else 1500,
        "window": 4.16,
        "strategies": list(values),
        "conditions": list(conditions),
        **({} if legs == 6 else {"legs": legs}),
    }
    return pd.DataFrame(), pd.DataFrame(rows), meta


@pytest.fixture(scope="module")
def group():
    summaries = [_summary(8), _summary(4), _summary(6)]
    (found,) = leg_counts.leg_counts(summaries)
    return found


def test_the_summaries_of_one_setting_at_several_leg_counts_are_one_group_fewest_legs_first(group):
    assert group.legs == (4, 6, 8)
    assert group.strategies == ["decentralized", "coev", "centralized"]
    assert all(set(f["ablate"]) == {"none"} for f in group.finals)  # all legs working only
    assert leg_counts.leg_counts([_summary(6)]) == []  # one leg count: nothing to add
    assert leg_counts.to_markdown([]) == ""


def test_each_leg_count_compares_decentralized_with_holm_over_the_leg_counts(group):
    table = leg_counts.comparisons(group)
    coev = table[table["opponent"] == "coev"]
    assert list(coev["legs"]) == [4, 6, 8]
    expected = [
        stats.vargha_delaney_a12(np.array(DECENTRALIZED), np.array(COEV[n])) for n in (4, 6, 8)
    ]
    np.testing.assert_allclose(coev["a12"], expected)
    tests = stats.location_tests([(np.array(DECENTRALIZED), np.array(COEV[n])) for n in (4, 6, 8)])
    np.testing.assert_allclose(coev["p_holm"], tests.p_holm)
    centralized = table[table["opponent"] == "centralized"]
    assert (centralized["a12"] == 1.0).all() and (centralized["p_holm"] < 0.05).all()


def test_the_trend_is_the_slope_of_the_log_ratio_of_means_per_leg_pair(group):
    found = leg_counts.trend_of(group, "coev")
    ratios = [np.mean(DECENTRALIZED) / np.mean(COEV[n]) for n in (4, 6, 8)]
    np.testing.assert_allclose(found.log_ratios, np.log(ratios))
    assert found.slope == pytest.approx(np.polyfit([2, 3, 4], np.log(ratios), 1)[0], abs=1e-12)
    assert leg_counts.trend_of(group, "coev").p == found.p  # seeded: the same every time
    # a lead of 4x at every leg count, complete separation (A12 1.00) at each, does not grow
    flat = leg_counts.trend_of(group, "centralized")
    assert flat.slope == pytest.approx(0.0, abs=1e-12)


def test_findings_name_each_leg_count_and_the_trend_verdict(group):
    text = leg_counts.to_markdown([group])
    assert "## PyBullet, walking fitness: decentralized as legs are added (4, 6, 8 legs)" in text
    assert (
        "| centralized | 8 | 12.00 ± 1.58 | 3.00 ± 1.58 | 1.00 (0.024): decentralized ahead |"
        in text
    )
    trends = leg_counts.trend_table(leg_counts.comparisons(group))
    np.testing.assert_allclose(trends["p_holm"], stats.holm(trends["p"].to_numpy()))
    # coev falls further behind with each leg pair (1.04x, 1.09x, 1.71x): a planted growth
    coev = trends[trends["opponent"] == "coev"].iloc[0]
    assert coev["p_holm"] < 0.05 and coev["verdict"] == "grows"
    assert f"| coev | 1.04, 1.09, 1.71 | +0.248 | {coev['p_holm']:.3f} | grows |" in text
    assert "| centralized | 4.00, 4.00, 4.00 | +0.000 | 1.000 | cannot tell |" in text


def test_the_figure_has_a_line_per_strategy_and_a_dot_per_seed_at_each_leg_count(group):
    fig = legs.figure(group)
    ax = fig.axes[0]
    lines = [line for line in ax.get_lines() if line.get_label() in group.strategies]
    assert [line.get_label() for line in lines] == group.strategies
    assert all(len(line.get_xdata()) == 3 for line in lines)
    np.testing.assert_allclose(lines[1].get_ydata(), [np.mean(COEV[n]) for n in (4, 6, 8)])
    dots = sum(len(c.get_offsets()) for c in ax.collections)
    assert dots == 3 * 3 * len(SEEDS)
    assert [t.get_text() for t in ax.get_xticklabels()] == ["4 legs", "6 legs", "8 legs"]


def test_with_too_few_seeds_at_a_leg_count_no_trend_is_judged():
    summaries = [_summary(legs) for legs in (4, 6, 8)]
    _, finals, meta = summaries[2]
    summaries[2] = (pd.DataFrame(), finals[finals["seed"] < 2], {**meta, "seeds": [0, 1]})
    (group,) = leg_counts.leg_counts(summaries)
    text = leg_counts.to_markdown([group])
    assert "| coev | 8 | 10.50 ± 0.71 | 5.50 ± 0.71 | 1.00 (--): too few seeds |" in text
    assert "| -- | too few seeds |" in text
    assert "| grows |" not in text
