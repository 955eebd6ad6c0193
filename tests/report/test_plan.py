"""The analysis plan (hexapod_ga.report.statistics.plan): its families, its words, its studies."""

from __future__ import annotations

import numpy as np
import pytest

from hexapod_ga.report.statistics import plan, power


def test_a_verdict_names_a_direction_only_below_the_level_and_never_says_equal():
    words = plan.FINAL.words
    assert words.verdict(0.3, 0.01, "coev") == "decentralized ahead"
    assert words.verdict(-0.3, 0.01, "coev") == "coev ahead"
    assert words.verdict(0.3, 0.05, "coev") == "cannot tell"
    assert words.verdict(0.3, np.nan, "coev") == "cannot tell"
    assert words.verdict(0.0, 0.01, "coev") == "cannot tell"
    for claim in plan.CLAIMS.values():
        said = {claim.words.positive, claim.words.negative, claim.words.undecided}
        assert not any("equal" in w or "level" in w or "no difference" in w for w in said)


def test_early_checkpoints_are_a_family_of_their_own_over_checkpoints_and_conditions():
    assert plan.EARLY.family == (plan.CHECKPOINT, plan.CONDITION)
    assert plan.FINAL.family == (plan.CONDITION,)
    window = plan.study_of("window", (6,))
    assert window.seeds == 10 and window.conditions == ("none", "0", "1", "2")
    assert (window.family_size("final"), window.family_size("early")) == (4, 8)


@pytest.mark.parametrize(
    ("name", "final", "early"),
    [("study", 0.96, 1.00), ("window", 0.83, 0.86), ("budget", 0.92, 0.96), ("legs", 0.92, 0.96)],
)
def test_each_studys_families_can_reach_a_verdict_with_its_planned_seeds(name, final, early):
    study = next(s for s in plan.STUDIES if s.name == name)
    n = study.seeds
    assert power.smallest_a12(n, n, study.family_size("final"))[0] == pytest.approx(final)
    assert power.smallest_a12(n, n, study.family_size("early"))[0] == pytest.approx(early)


def test_the_studies_are_found_by_scale_and_leg_counts_and_say_what_runs_they_share():
    assert plan.study_of("study", (6,)).name == "study"
    assert plan.study_of("study", (8, 4, 6)).name == "legs"
    assert plan.study_of("demo", (6,)) is None
    (shared,) = plan.study_of("budget", (6,)).shares
    assert (shared.study, shared.up_to_evaluations) == ("study", 1500)
    assert plan.claims_of(None) == tuple(plan.CLAIMS[k] for k in plan.DEFAULT_CLAIMS)
    assert "budget trend" in plan.study_of("budget", (6,)).claims
    assert "legs trend" in plan.study_of("study", (4, 6, 8)).claims


def test_the_damage_study_is_its_own_and_its_recovery_family_spans_measures_and_opponents():
    assert plan.study_of("window", (6,)).name == "window"  # no leg fails mid-run
    damage = plan.study_of("window", (6,), damage="1@600")
    assert damage.name == "damage" and damage.claims == ("recovery",)
    assert damage.family_size("recovery") == 2 * 3  # two measures x coev, centralized, CMA-ES
    # ten seeds: the best of six comparisons passes Holm from A12 0.85 on
    assert power.smallest_a12(10, 10, damage.family_size("recovery"))[0] == pytest.approx(0.85)
    words = plan.CLAIMS["recovery"].words
    assert words.verdict(+1, 0.01, "coev") == "decentralized recovers faster"
    assert words.verdict(-1, 0.01, "coev") == "coev recovers faster"
    assert words.verdict(+1, 0.2, "coev") == plan.UNDECIDED
