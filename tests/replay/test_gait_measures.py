"""Gait measures (hexapod_ga.replay.gait_measures): duty factor, stride frequency, touchdowns,
phases and the tripod index of made-up contacts, and of simulated gaits with their footfall
diagram."""

from __future__ import annotations

import numpy as np
import pytest
from support.gaits import DT, TRIPOD_PHASES, F, W, contacts_of, upright_body

from hexapod_ga.config import robot
from hexapod_ga.config.settings import Engine
from hexapod_ga.replay import best_gait, gait_measures
from hexapod_ga.report.figures import footfalls
from hexapod_ga.report.tables import gait_summary as report_gaits
from hexapod_ga.runfolder import atomic


# -- duty factor, stride frequency, touchdowns, phases ---------------------------------------
def test_duty_factor_is_the_fraction_of_steps_on_the_ground():
    contacts = contacts_of(TRIPOD_PHASES, duty=[0.5, 0.6, 0.7, 0.3, 0.5, 0.9])
    expected = [0.5, 0.6, 0.7, 0.3, 0.5, 0.9]
    np.testing.assert_allclose(gait_measures.duty_factor(contacts), expected, atol=1.5 / 62.5)
    assert gait_measures.duty_factor(np.ones((7, 6), bool)).tolist() == [1.0] * 6


@pytest.mark.parametrize("frequency", [0.5, 0.8])
def test_stride_frequency_comes_from_touchdown_intervals(frequency):
    contacts = contacts_of(TRIPOD_PHASES, frequency=frequency)
    m = gait_measures.analyse_gait(contacts, DT, F)
    # touchdowns fall on whole steps: the median interval is within one step of 1/frequency
    period = 1 / m.stride_frequency
    assert np.all(np.abs(period - 1 / frequency) <= DT)
    assert m.gait_stride_frequency == pytest.approx(frequency, abs=0.03)


def test_a_foot_that_never_lifts_has_no_stride_no_phase_and_no_rhythm():
    contacts = contacts_of([0.0, np.nan, 0.0, 0.5, 0.0, 0.5])
    m = gait_measures.analyse_gait(contacts, DT, F)
    assert m.touchdowns[1] == 0 and m.duty_factor[1] == 1.0
    assert np.isnan(m.stride_frequency[1]) and np.isnan(m.phase[1])
    assert m.rhythmicity[1] == 0.0
    assert np.all(np.isfinite(m.stride_frequency[[0, 2, 3, 4, 5]]))


def test_touchdown_phases_are_recovered_relative_to_leg_0():
    phases = [0.3, 0.8, 0.3, 0.05, 0.55, 0.9]
    m = gait_measures.analyse_gait(contacts_of(phases), DT, F)
    expected = np.mod(np.array(phases) - phases[0], 1.0)
    error = np.angle(np.exp(2j * np.pi * (m.relative_phase - expected))) / (2 * np.pi)
    assert np.all(np.abs(error) <= F * DT + 1e-9)  # within one control step
    assert m.phase_reference == 0
    np.testing.assert_allclose(m.rhythmicity, 1.0, atol=1e-3)  # touchdowns on whole steps
    assert np.all((m.relative_phase >= 0) & (m.relative_phase < 1))


def test_bounces_and_scuffs_do_not_count_as_touchdowns():
    x = np.zeros((40, 6), bool)
    x[5:15, 0] = True
    x[9, 0] = False  # a one-step bounce inside a stance
    x[25, 0] = True  # a one-step scuff during the swing
    x[30:38, 0] = True
    cleaned = gait_measures.clean_contacts(x, min_steps=3)
    assert cleaned[5:15, 0].all() and not cleaned[25, 0]
    assert gait_measures.touchdown_steps(x, 3)[0].tolist() == [5, 30]
    assert gait_measures.touchdown_steps(x, 1)[0].tolist() == [5, 10, 25, 30]
    assert gait_measures.min_swing_steps(F, DT) == 3


def test_a_foot_down_at_the_window_start_has_not_touched_down():
    x = np.zeros((20, 6), bool)
    x[:5, 0] = True
    x[10:15, 0] = True
    assert gait_measures.touchdown_steps(x, 1)[0].tolist() == [10]


def test_stance_intervals_are_the_runs_on_the_ground_in_seconds():
    x = np.zeros((10, 6), bool)
    x[2:5, 3] = True
    x[8:, 3] = True
    bars = gait_measures.stance_intervals(x, 0.5)
    assert bars[3] == [(1.0, 1.5), (4.0, 1.0)]
    assert bars[0] == []


# -- tripod index -----------------------------------------------------------------------------
def test_exact_alternating_tripod_has_index_1():
    assert gait_measures.analyse_gait(contacts_of(TRIPOD_PHASES), DT, F).alternation_index > 0.99


def test_all_legs_in_phase_has_index_0():
    m = gait_measures.analyse_gait(contacts_of([0.2] * 6), DT, F)
    assert np.allclose(m.rhythmicity, 1.0, atol=1e-3)  # rhythmic legs in phase: no tripod
    assert m.alternation_index < 0.3
    assert (
        gait_measures.alternation_index(np.full(6, 0.2), np.ones(6)) == 0.0
    )  # (6 - 9) / 15 < 0 -> 0


def test_tripod_index_follows_its_formula_for_tripods_a_little_off_half_a_cycle():
    phase = np.array([0.0, 0.4, 0.0, 0.4, 0.0, 0.4])
    expected = (6 + 9 * np.cos(2 * np.pi * 0.1)) / 15
    assert gait_measures.alternation_index(phase, np.ones(6)) == pytest.approx(expected)
    # weights: halving one leg's rhythm scales its 5 pairs
    rhythm = np.ones(6)
    rhythm[0] = 0.5
    pairs0 = 2 * 1 + 3 * np.cos(2 * np.pi * 0.1)  # leg 0: 2 within, 3 across
    assert gait_measures.alternation_index(phase, rhythm) == pytest.approx(
        expected - 0.5 * pairs0 / 15
    )


def test_legs_that_never_lift_pull_the_index_to_0():
    assert gait_measures.analyse_gait(np.ones((W, 6), bool), DT, F).alternation_index == 0.0


def test_a_disabled_leg_is_left_out_of_the_index_and_the_means():
    contacts = contacts_of(TRIPOD_PHASES)
    contacts[:, 2] = True  # a locked leg standing all the time
    with_leg = gait_measures.analyse_gait(contacts, DT, F)
    without = gait_measures.analyse_gait(contacts, DT, F, disabled=2)
    assert with_leg.alternation_index < 0.75
    assert without.alternation_index > 0.99
    assert without.duty_factor[2] == 1.0  # still reported
    assert without.mean_duty_factor == pytest.approx(np.mean(without.duty_factor[[0, 1, 3, 4, 5]]))


def test_phases_are_relative_to_the_first_working_leg_when_leg_0_is_disabled():
    m = gait_measures.analyse_gait(contacts_of([0.1, 0.6, 0.1, 0.6, 0.1, 0.6]), DT, F, disabled=0)
    assert m.phase_reference == 1
    assert m.relative_phase[1] == 0.0
    assert m.relative_phase[2] == pytest.approx(0.5, abs=F * DT)
    assert m.alternation_index > 0.99


def test_a_window_shorter_than_two_cycles_has_no_tripod_index():
    m = gait_measures.analyse_gait(
        contacts_of(TRIPOD_PHASES, steps=100), DT, F
    )  # 3.2 s: 1.6 cycles
    assert np.isnan(m.alternation_index)
    assert np.isfinite(m.mean_duty_factor)


def test_bad_input_is_refused_with_a_message():
    with pytest.raises(ValueError, match="expected"):
        gait_measures.analyse_gait(np.ones((10, 5), bool), DT, F)
    with pytest.raises(ValueError, match="not a leg"):
        gait_measures.analyse_gait(np.ones((10, 6), bool), DT, F, disabled=6)


def test_measures_flatten_to_one_record_with_a_column_per_leg():
    row = gait_measures.analyse_gait(contacts_of(TRIPOD_PHASES), DT, F, disabled=3).to_row()
    assert row["disabled"] == "3" and row["steps"] == W
    assert row["duration"] == pytest.approx(20.0)
    for name in ("duty_factor", "touchdowns", "stride_frequency", "phase", "rhythmicity"):
        assert [f"{name}_{leg}" in row for leg in robot.mantis().leg_names] == [True] * 6


# -- simulated gaits ----------------------------------------------------------------------
@pytest.fixture(scope="session")
def reference_tripod(evaluator):
    """The Webots sample tripod, 20 s with the default settings, with traces."""
    fitness, rollout = evaluator.rollout(robot.mantis().reference_gait(), record=True)
    return fitness, rollout


@pytest.mark.slow
def test_reference_tripod_has_tripod_index_above_0_9(reference_tripod, evaluator):
    _, rollout = reference_tripod
    s = evaluator.settings
    m = gait_measures.analyse_gait(
        rollout.traces.foot_contact, s.sim.control_step, s.controller.frequency
    )
    assert m.steps == 625
    assert m.alternation_index >= 0.9, m
    assert m.gait_stride_frequency == pytest.approx(s.controller.frequency, rel=0.05)
    assert np.all((m.duty_factor > 0.35) & (m.duty_factor < 0.65))


@pytest.mark.slow
def test_a_gait_with_all_legs_in_phase_gets_a_low_index(evaluator):
    genome = robot.mantis().reference_gait()
    for leg in robot.mantis().alternating_sets[1]:  # tripod B moves as tripod A does
        genome[leg, :, robot.PHASE] = np.mod(genome[leg, :, robot.PHASE] + np.pi, 2 * np.pi)
    _, rollout = evaluator.rollout(genome, record=True)
    s = evaluator.settings
    m = gait_measures.analyse_gait(
        rollout.traces.foot_contact, s.sim.control_step, s.controller.frequency
    )
    assert m.alternation_index < 0.3, m


@pytest.mark.slow
def test_footfall_diagram_of_the_reference_tripod_shows_the_tripods_alternating(
    reference_tripod, evaluator, tmp_path
):
    fitness, rollout = reference_tripod
    run = tmp_path / "run"
    run.mkdir()
    engine = Engine(evaluator.settings.sim.engine).value  # the session's evaluator, per engine
    identity = {
        "engine": engine,
        "scale": "paper",
        "strategy": "decentralized",
        "ablate": "none",
        "seed": 0,
    }
    measures = gait_measures.analyse_gait(rollout.traces.foot_contact, DT, F)
    body = upright_body(rollout.traces.foot_contact)
    atomic.atomic_write_parquet(
        run / best_gait.GAIT_PARQUET, best_gait.gait_frame(identity, fitness, measures, body)
    )
    atomic.atomic_write_parquet(run / best_gait.CONTACTS, best_gait.contacts_frame(rollout.traces))

    frame, contacts = report_gaits.read_runs([run])
    stem = f"footfall_{engine}_paper_paper_decentralized_ablate-none_seed-0"  # fitness, scale
    bars = footfalls.footfall_bars(contacts[stem], float(frame.loc[0, "control_step"]))
    # rasterise the bars the diagram draws, at 10 ms
    t = np.arange(0, 20.0, 0.01)
    down = np.array([[any(s <= x < s + d for s, d in bars[leg]) for x in t] for leg in range(6)])
    tripod = [down[list(legs)].mean(axis=0) for legs in robot.mantis().alternating_sets]
    assert np.corrcoef(tripod[0], tripod[1])[0, 1] < -0.8  # the tripods alternate
    for legs in robot.mantis().alternating_sets:  # and the legs of a tripod step together
        for i in legs[1:]:
            assert np.corrcoef(down[legs[0]], down[i])[0, 1] > 0.7

    written = footfalls.write_footfall_figures(frame, contacts, tmp_path / "figures")
    assert sorted(p.name for p in written) == [f"{stem}.pdf", f"{stem}.png"]
    assert written[0].read_bytes().startswith(b"%PDF")
    assert written[1].read_bytes().startswith(b"\x89PNG")
