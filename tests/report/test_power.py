"""The smallest effects the planned seeds can detect (hexapod_ga.report.statistics.power)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from hexapod_ga.report.statistics import power


@pytest.mark.parametrize(
    ("family", "a12"), [(1, 0.77), (2, 0.80), (4, 0.83), (8, 0.86), (12, 0.87), (24, 0.90)]
)
def test_the_best_comparison_of_a_family_passes_holm_only_from_this_a12_at_ten_seeds(family, a12):
    found, p = power.smallest_a12(10, 10, family)
    assert found == pytest.approx(a12)
    assert family * p < 0.05
    # one run fewer beaten and it no longer passes
    below, _ = power.smallest_a12(10, 10, family, alpha=family * p)  # its own p as the level
    assert below > found


def test_five_seeds_reach_only_complete_separation_in_a_family_of_four_and_none_of_eight():
    assert power.smallest_a12(5, 5, 1)[0] == pytest.approx(0.92)
    assert power.smallest_a12(5, 5, 4) == pytest.approx((1.0, 2 / math.comb(10, 5)))
    assert all(np.isnan(power.smallest_a12(5, 5, 8)))
    assert power.smallest_a12(4, 4, 1)[1] == pytest.approx(2 / 70)  # 0.029


def test_the_simulated_power_grows_with_the_lead_and_falls_with_the_family():
    sd = 0.2
    assert power.pass_rate(1.0, sd, 10, 4) < 0.05
    assert power.pass_rate(1.4, sd, 10, 4) > power.pass_rate(1.2, sd, 10, 4)
    assert power.detectable_ratio(sd, 10, 8) > power.detectable_ratio(sd, 10, 4)
    assert power.pass_rate(1.3, sd, 10, 4) == power.pass_rate(1.3, sd, 10, 4)  # seeded


def test_log_spread_pools_the_cells_around_their_own_means():
    values = np.exp([0.0, 0.2, 5.0, 5.2])
    assert power.log_spread(values, np.array(["a", "a", "b", "b"])) == pytest.approx(
        np.sqrt(0.02 * 2 / 2)
    )


def test_the_vectorised_brown_forsythe_is_scipys():
    from scipy import stats as scipy_stats

    rng = np.random.default_rng(1)
    a, b = rng.normal(size=(20, 5)), rng.normal(0, 3, size=(20, 5))
    expected = [scipy_stats.levene(x, y, center="median").pvalue for x, y in zip(a, b, strict=True)]
    np.testing.assert_allclose(power.brown_forsythe_p(a, b), expected, rtol=1e-10)


def test_the_window_studys_planned_families_detect_the_ratios_docs_statistics_gives():
    # docs/statistics.md's power table: the spread of the window study's first 30 runs (seeds
    # 0-4, its first three pieces), with which its 10 seeds were planned before they ran
    import pandas as pd

    from hexapod_ga.report.statistics import plan

    repo = Path(__file__).resolve().parents[2]
    pieces = repo / "docs/results/window/pieces"
    finals = pd.concat(
        pd.read_parquet(pieces / name / "data/summary/pybullet/walking/window/finals.parquet")
        for name in ("seeds-0", "seeds-1-2", "seeds-3-4")
    )
    assert sorted(finals["seed"].unique()) == [0, 1, 2, 3, 4]
    sd = power.log_spread(finals["best_fitness_common"], finals["strategy"] + finals["ablate"])
    assert sd == pytest.approx(0.244, abs=5e-4)
    window = plan.study_of("window", (6,))
    found = [
        power.detectable_ratio(sd, window.seeds, window.family_size(k)) for k in ("final", "early")
    ]
    assert found == [1.51, 1.58]
    text = (repo / "docs/statistics.md").read_text()
    assert (
        "| window (`window`) | **10** | all legs, legs 0, 1, 2 | 0.244 | 4, **0.83**, 1.51 |"
        in text
    )
