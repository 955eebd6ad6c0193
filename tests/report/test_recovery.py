"""The recovery measures of a run whose leg fails mid-way (hexapod_ga.report.summaries.recovery):
on made-up curves with the answers planted, and on a real damaged run."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
from support.commands import evolve

from hexapod_ga.report.statistics import stats
from hexapod_ga.report.summaries import recovery
from hexapod_ga.report.summaries.recovery import Damage


def curve(points: dict[int, float]) -> pd.DataFrame:
    return pd.DataFrame({"evaluations": list(points), "best_so_far": list(points.values())})


# before 1.0 at 600, 0.4 with the leg failed; the best so far climbs back in steps
CLIMB = curve({300: 0.8, 600: 1.0, 650: 0.4, 900: 0.7, 1000: 0.85, 1200: 0.95, 1500: 0.95})
DAMAGE = Damage(at=600, before=1.0, after=0.4, budget=1500, generation=50)


def test_the_best_is_read_at_the_last_point_at_or_before_each_offset():
    row = recovery.recovery(CLIMB, DAMAGE)
    assert row["best_after_300"] == 0.7  # at 900
    assert row["best_after_600"] == 0.95  # at 1,200
    assert row["best_after_900"] == 0.95  # at 1,500
    assert [row[f"generations_after_{k}"] for k in (300, 600, 900)] == [6, 12, 18]
    assert row["kept_at_damage"] == pytest.approx(0.4)
    assert row["kept_after_300"] == pytest.approx(0.7)
    assert row["regained_after_300"] == pytest.approx((0.7 - 0.4) / 0.6)
    assert row["regained_after_900"] == pytest.approx((0.95 - 0.4) / 0.6)


def test_evaluations_to_90_percent_is_the_first_point_that_reaches_it():
    row = recovery.recovery(CLIMB, DAMAGE)
    assert row["evaluations_to_90"] == 600 and not row["censored_90"]  # 0.95 first at 1,200


def test_a_run_that_never_regains_90_percent_is_censored_at_the_evaluations_it_had_left():
    flat = curve({600: 1.0, 650: 0.4, 1500: 0.89})
    row = recovery.recovery(flat, DAMAGE)
    assert row["censored_90"] and row["evaluations_to_90"] == 900


def test_a_damage_that_costs_little_needs_no_evaluations_and_one_that_costs_nothing_no_share():
    assert recovery.evaluations_to(CLIMB, Damage(600, 1.0, 0.92, 1500, 50)) == (0, False)
    row = recovery.recovery(curve({600: 1.0, 650: 1.1}), Damage(600, 1.0, 1.1, 1500, 50))
    assert np.isnan(row["regained_after_300"])  # nothing was lost: no share of it to regain


def test_offsets_past_the_budget_are_not_read_and_coev_counts_its_own_generations():
    late = Damage(at=1200, before=1.0, after=0.4, budget=1500, generation=300)
    row = recovery.recovery(CLIMB, late)
    assert row["best_after_300"] == 0.95 and row["generations_after_300"] == 1
    assert np.isnan(row["best_after_600"]) and row["generations_after_600"] == -1


def test_censored_runs_rank_above_every_observed_one_and_a_rank_test_sees_it():
    values = np.array([100, 300, 900, 900])
    ranked = recovery.ranked_evaluations_to(values, np.array([False, False, False, True]))
    assert ranked[3] > ranked[2] == 900  # reached at the last evaluation < never
    # ten runs that regain fast against ten that never do: the test finds it; a censored
    # sample against itself finds nothing
    fast = recovery.ranked_evaluations_to(np.full(10, 150), np.zeros(10, bool))
    never = recovery.ranked_evaluations_to(np.full(10, 900), np.ones(10, bool))
    both = np.concatenate([fast, never])
    ranked_both = recovery.ranked_evaluations_to(both, np.r_[np.zeros(10), np.ones(10)])
    _, p = stats.mann_whitney_u(ranked_both[:10], ranked_both[10:])
    assert p < 1e-3
    assert stats.mann_whitney_u(never, never)[1] == 1.0


@pytest.mark.sim
def test_a_real_damaged_run_restarts_its_curve_from_the_rescored_best(tmp_path):
    """The measures read what the run loop wrote: at the first damaged point the best so far is
    the rescored best of best.json, and it never falls after it."""
    out = tmp_path / "run"
    evolve(
        "scale=smoke", "strategy=coev", "damage.leg=1", "damage.at=600", f"out={out}", cwd=tmp_path
    )
    generations = pd.read_parquet(out / "generations.parquet")
    damage = json.loads((out / "best.json").read_text())["damage"]
    after = damage["rescored"]["fitness"]
    damaged = generations[generations["damaged"]]
    assert damaged["evaluations"].iloc[0] == 650
    assert damaged["best_so_far"].iloc[0] >= after  # from the rescored best, or past it
    assert np.all(np.diff(damaged["best_so_far"].to_numpy()) >= 0)
    # exactly the rescored best or a gait evaluated since the damage, never the intact best
    evaluations = pd.read_parquet(out / "evaluations.parquet", columns=["evaluation", "fitness"])
    since = evaluations[evaluations["evaluation"] >= 600]
    expected = [
        max(after, since[since["evaluation"] < n]["fitness"].max()) for n in damaged["evaluations"]
    ]
    assert damaged["best_so_far"].tolist() == expected
    row = recovery.recovery(generations, Damage(600, damage["before"]["fitness"], after, 1500, 300))
    assert row["before"] == damage["before"]["fitness"]
    assert row["best_after_900"] == generations["best_so_far"].iloc[-1]
    assert row["generations_after_300"] == 1 and row["generations_after_900"] == 3
