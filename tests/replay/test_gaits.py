"""Gait measures (hexapod_ga.replay.gait_measures) and the gaits report
(hexapod_ga.report.gait_summary)."""

from __future__ import annotations

import shutil
import subprocess

import numpy as np
import pandas as pd
import pytest
from support.gaits import (
    DT,
    TRIPOD_PHASES,
    F,
    W,
    contacts_of,
    fabricate_gaits,
    fall_measures,
    upright_body,
)

from hexapod_ga.config import robot
from hexapod_ga.config.settings import Engine
from hexapod_ga.replay import best_gait, gait_measures
from hexapod_ga.report import footfalls
from hexapod_ga.report import gait_summary as report_gaits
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


@pytest.fixture()
def fake_sweep(tmp_path):
    """2 strategies x 2 conditions x 2 seeds of synthetic gaits, with a known tripod shift."""
    return fabricate_gaits(tmp_path)


def test_gaits_table_holds_mean_and_sd_over_seeds(fake_sweep, tmp_path):
    frame, _ = report_gaits.read_runs(fake_sweep)
    table = report_gaits.write_table(frame, tmp_path / "gaits.tex", tmp_path / "gaits.parquet")
    back = pd.read_parquet(tmp_path / "gaits.parquet")
    pd.testing.assert_frame_equal(back, table)
    assert list(zip(back["ablate"], back["strategy"], strict=True)) == [
        ("none", "decentralized"),
        ("none", "coev"),
        ("2", "decentralized"),
        ("2", "coev"),
    ]
    for strategy in ("decentralized", "coev"):
        runs = frame[(frame.strategy == strategy) & (frame.ablate == "none")]
        row = back[(back.strategy == strategy) & (back.ablate == "none")].iloc[0]
        assert row["tripod_index_mean"] == pytest.approx(runs["tripod_index"].mean())
        assert row["tripod_index_sd"] == pytest.approx(runs["tripod_index"].std(ddof=1))
        assert row["tripod_index_n"] == 2
    # a smaller tripod shift is further from the tripod
    assert back.loc[0, "tripod_index_mean"] > back.loc[1, "tripod_index_mean"]


@pytest.mark.system  # pdflatex
def test_gaits_tex_compiles_with_pdflatex_in_a_minimal_document(fake_sweep, tmp_path):
    if shutil.which("pdflatex") is None:
        pytest.fail(
            "pdflatex is missing: apt-get install texlive-latex-base texlive-latex-recommended"
        )
    frame, _ = report_gaits.read_runs(fake_sweep)
    # both engines, all three strategies and seven conditions: the widest and longest table
    wide = pd.concat(
        [
            frame.assign(engine=e, strategy=s, ablate=a)
            for e in ("pybullet", "mujoco")
            for s in ("decentralized", "coev", "centralized")
            for a in ("none", "0", "1", "2", "3", "4", "5")
        ],
        ignore_index=True,
    )
    report_gaits.write_table(wide, tmp_path / "gaits.tex", tmp_path / "gaits.parquet")
    tex = (tmp_path / "gaits.tex").read_text()
    assert r"\toprule" in tex and "leg 2 (RA) disabled" in tex and r"\pm" in tex
    assert tex.count("leg 2 (RA) disabled") == 2 and r"\textbf{MuJoCo}" in tex
    (tmp_path / "doc.tex").write_text(
        "\\documentclass{article}\n\\usepackage{booktabs}\n\\begin{document}\n"
        "\\input{gaits.tex}\n\\end{document}\n"
    )
    result = subprocess.run(
        ["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "doc.tex"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert result.returncode == 0, result.stdout[-3000:]
    assert "Overfull \\hbox" not in result.stdout


def test_gaits_cli_reads_the_run_folders_from_a_list_file(fake_sweep, tmp_path):
    listing = tmp_path / "runs.txt"
    listing.write_text("\n".join(map(str, fake_sweep[:2])) + "\n")
    report_gaits.main(
        [
            "--runs-file",
            str(listing),
            "--figures",
            str(tmp_path / "f"),
            "--table",
            str(tmp_path / "t.tex"),
            "--parquet",
            str(tmp_path / "t.parquet"),
        ]
    )
    assert len(pd.read_parquet(tmp_path / "t.parquet")) == 1  # one condition, one strategy
    names = sorted(p.name for p in (tmp_path / "f").iterdir())
    stems = [
        f"footfall_pybullet_paper_demo_decentralized_ablate-none_seed-{seed}" for seed in (0, 1)
    ]
    assert names == sorted(f"{stem}.{fmt}" for stem in stems for fmt in ("pdf", "png"))


def test_gaits_cli_draws_only_the_parts_asked_for(fake_sweep, tmp_path, capsys):
    runs = ["--runs", str(fake_sweep[0])]
    report_gaits.main([*runs, "--figures", str(tmp_path / "f")])
    assert not list(tmp_path.glob("*.tex")) and len(list((tmp_path / "f").iterdir())) == 2
    report_gaits.main([*runs, "--table", str(tmp_path / "t.tex")])
    assert (tmp_path / "t.tex").is_file() and not (tmp_path / "t.p").exists()
    report_gaits.main([*runs, "--parquet", str(tmp_path / "t.p")])
    assert (tmp_path / "t.p").is_file() and len(list(tmp_path.glob("*.tex"))) == 1
    with pytest.raises(SystemExit):
        report_gaits.main(runs)
    assert "nothing to do" in capsys.readouterr().err


def test_a_run_folder_that_was_not_replayed_is_named(tmp_path):
    with pytest.raises(FileNotFoundError, match="python -m hexapod_ga.replay"):
        report_gaits.read_runs([tmp_path])


@pytest.mark.slow  # the gaits command on two engines, footfall diagrams and all: ~15 s
@pytest.mark.pipeline
def test_gaits_of_two_engines_get_a_block_each_and_footfalls_named_by_engine(tmp_path, capsys):
    summaries = []
    for engine, shift in (("mujoco", 0.1), ("pybullet", 0.0)):
        folders = fabricate_gaits(tmp_path / engine, engine, shift)
        out = [tmp_path / engine / "gait_runs.parquet", tmp_path / engine / "contacts.parquet"]
        numbers = tmp_path / engine / "gaits.parquet"
        report_gaits.main(
            ["--runs", *map(str, folders), "--summary-out", *map(str, out)]
            + ["--parquet", str(numbers)]
        )
        assert set(pd.read_parquet(numbers)["engine"]) == {engine}
        summaries += ["--summary-in", *map(str, out)]
    tex, figures = tmp_path / "gaits.tex", tmp_path / "figures"
    report_gaits.main([*summaries, "--table", str(tex), "--figures", str(figures)])
    stems = {p.stem for p in figures.iterdir()}
    assert len(stems) == 16 and {s.split("_")[1] for s in stems} == {"pybullet", "mujoco"}

    body = tex.read_text().split(r"\midrule", 1)[1].split(r"\bottomrule")[0].splitlines()
    headings = [i for i, line in enumerate(body) if line.startswith(r"\multicolumn")]
    assert [body[i] for i in headings] == [
        r"\multicolumn{7}{l}{\textbf{PyBullet}} \\",  # the reference first
        r"\multicolumn{7}{l}{\textbf{MuJoCo}} \\",
    ]
    frame, _ = report_gaits.read_summaries(
        [summaries[i + 1 : i + 3] for i in range(0, len(summaries), 3)]
    )
    for engine, start in zip(("pybullet", "mujoco"), headings, strict=True):
        row = body[start + 1].removesuffix(r" \\").split(" & ")
        runs = frame[
            (frame.engine == engine)
            & (frame.strategy == "decentralized")
            & (frame.ablate == "none")
        ]
        index = runs["tripod_index"]
        assert row[:2] == ["all legs working", f"${index.mean():.2f} \\pm {index.std(ddof=1):.2f}$"]
    caption = tex.read_text().split(r"\caption{")[1]
    assert "Engine pybullet and mujoco, fitness paper (one block of rows each)" in caption

    with pytest.raises(SystemExit):  # the same summary twice
        report_gaits.main([*summaries[:3], *summaries[:3], "--table", str(tex)])
    assert "repeats runs read before" in capsys.readouterr().err


# -- fitnesses and falls ----------------------------------------------------------------------
@pytest.mark.slow  # draws the footfall diagrams of two settings
@pytest.mark.pipeline
def test_gaits_of_two_fitnesses_get_a_block_each_and_footfalls_named_by_fitness(tmp_path):
    """The fitness comes from each run's manifest (gait.parquet's `fitness` is the metres)."""
    summaries = []
    for fitness, shift in (("walking", 0.1), ("paper", 0.0)):
        folders = fabricate_gaits(tmp_path / fitness, shift=shift, fitness=fitness)
        out = [tmp_path / fitness / "gait_runs.parquet", tmp_path / fitness / "contacts.parquet"]
        numbers = tmp_path / fitness / "gaits.parquet"
        report_gaits.main(
            ["--runs", *map(str, folders), "--summary-out", *map(str, out)]
            + ["--parquet", str(numbers)]
        )
        assert set(pd.read_parquet(numbers)["fitness_name"]) == {fitness}
        runs = pd.read_parquet(out[0])
        assert set(runs["fitness_name"]) == {fitness}
        assert runs["fitness"].dtype == float  # the replayed fitness, untouched
        summaries += ["--summary-in", *map(str, out)]
    tex, figures = tmp_path / "gaits.tex", tmp_path / "figures"
    report_gaits.main([*summaries, "--table", str(tex), "--figures", str(figures)])
    stems = {p.stem for p in figures.iterdir()}
    assert len(stems) == 16 and {s.split("_")[2] for s in stems} == {"paper", "walking"}
    text = tex.read_text()
    body = text.split(r"\midrule", 1)[1].split(r"\bottomrule")[0].splitlines()
    assert [line for line in body if line.startswith(r"\multicolumn")] == [
        r"\multicolumn{7}{l}{\textbf{paper fitness}} \\",  # the paper's first
        r"\multicolumn{7}{l}{\textbf{walking fitness}} \\",
    ]
    assert "fitness paper and walking (one block of rows each)" in text
    assert r"\textbf{PyBullet" not in text  # one engine: the blocks name the fitness only


@pytest.mark.system  # pdflatex
def test_fall_measures_are_tabulated_per_condition_and_strategy_where_replays_have_them(
    tmp_path,
):
    folders = fabricate_gaits(tmp_path, falls=True)
    frame, _ = report_gaits.read_runs(folders)
    tex, numbers = tmp_path / "gaits.tex", tmp_path / "gaits.parquet"
    table = report_gaits.write_table(frame, tex, numbers)
    for strategy in ("decentralized", "coev"):
        for ablate in ("none", "2"):
            made = [fall_measures(strategy, ablate, seed) for seed in (0, 1)]
            row = table[(table.strategy == strategy) & (table.ablate == ablate)].iloc[0]
            airborne = np.mean([m["airborne_fraction"] for m in made])
            assert row["airborne_fraction_mean"] == pytest.approx(airborne)
            assert row["max_tilt_deg_mean"] == pytest.approx(
                np.mean([m["max_tilt_deg"] for m in made])
            )
            assert row["fell_mean"] == pytest.approx(np.mean([m["fell"] for m in made]))
            assert row["fell_n"] == 2
    text = tex.read_text()
    # the second tabular: per strategy speed, air, tilt, fell; cells from the made-up replays
    falls = text.split(r"\par\medskip", 1)[1]
    assert r"m/s & air & tilt ($^\circ$) & fell" in falls
    rows = {
        line.split(" & ")[0]: line.removesuffix(r" \\").split(" & ")[1:]
        for line in falls.split(r"\midrule", 1)[1].split(r"\bottomrule")[0].strip().splitlines()
    }
    speeds = {
        (r.strategy, r.ablate): f"${r.speed_mean:.2f}$" for r in table.itertuples(index=False)
    }
    # decentralized never fell; coev fell with a leg disabled (both seeds), and seed 1 with all
    assert rows["all legs working"] == [
        *(speeds["decentralized", "none"], "$0.06$", "$25$", "0/2"),
        *(speeds["coev", "none"], "$0.16$", "$45$", "1/2"),
    ]
    assert rows["leg 2 (RA) disabled"] == [
        *(speeds["decentralized", "2"], "$0.06$", "$25$", "0/2"),
        *(speeds["coev", "2"], "$0.16$", "$65$", "2/2"),
    ]
    assert "largest tilt of the body from the vertical" in text
    compile_dir = tmp_path / "latex"
    compile_dir.mkdir()
    (compile_dir / "doc.tex").write_text(
        "\\documentclass{article}\n\\usepackage{booktabs}\n\\begin{document}\n"
        "\\input{gaits.tex}\n\\end{document}\n"
    )
    shutil.copy(tex, compile_dir / "gaits.tex")
    result = subprocess.run(
        ["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "doc.tex"],
        cwd=compile_dir,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert result.returncode == 0, result.stdout[-3000:]
    assert "Overfull \\hbox" not in result.stdout


def test_replays_without_fall_measures_get_no_fall_columns_and_older_ones_dashes(tmp_path):
    old = fabricate_gaits(tmp_path / "old")
    frame, _ = report_gaits.read_runs(old)
    table = report_gaits.write_table(frame, tmp_path / "old.tex")
    assert "fell_mean" not in table and r"\par\medskip" not in (tmp_path / "old.tex").read_text()
    # one condition's replays made before the fall measures, the other's after
    new = fabricate_gaits(tmp_path / "new", falls=True)
    mixed = [f for f in old if "ablate-none" in str(f)] + [f for f in new if "ablate-2" in str(f)]
    frame, _ = report_gaits.read_runs(mixed)
    table = report_gaits.write_table(frame, tmp_path / "mixed.tex")
    none = table[table.ablate == "none"]
    assert none["fell_n"].tolist() == [0, 0] and none["fell_mean"].isna().all()
    falls = (tmp_path / "mixed.tex").read_text().split(r"\par\medskip", 1)[1]
    # the older replays have a speed (fitness over duration) but no fall measures
    (row,) = [line for line in falls.splitlines() if line.startswith("all legs working &")]
    cells = row.removesuffix(r" \\").split(" & ")[1:]
    assert [cell == "--" for cell in cells] == [False, True, True, True] * 2
    speeds = none["speed_mean"].to_numpy()
    assert cells[0] == f"${speeds[0]:.2f}$" and np.all(speeds > 0)


def test_the_speed_is_the_fitness_over_the_time_it_was_scored_in(tmp_path):
    frame, _ = report_gaits.read_runs(fabricate_gaits(tmp_path, falls=True))
    # a gait that fell under the walking fitness was replayed only up to its fall
    frame["duration"] = np.where(np.arange(len(frame)) % 2 == 0, 20.0, 5.0)
    frame["fitness"] = np.linspace(1.0, 4.0, len(frame))
    table = report_gaits.summary(frame)
    for (ablate, strategy), runs in frame.groupby(["ablate", "strategy"]):
        (row,) = table[(table.ablate == ablate) & (table.strategy == strategy)].itertuples()
        speeds = runs["fitness"] / runs["duration"]
        assert row.speed_mean == pytest.approx(speeds.mean(), rel=1e-12)
        assert row.speed_sd == pytest.approx(speeds.std(ddof=1), rel=1e-12)
        assert row.speed_n == len(runs)
