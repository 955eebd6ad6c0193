"""The gaits report (hexapod_ga.report.tables.gait_summary) on made-up replays: the gaits table, its
command line, two engines and two fitnesses side by side, the fall measures and the speed."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from support.gaits import fabricate_gaits, fall_measures
from support.report import compile_together

from hexapod_ga.report.tables import gait_summary as report_gaits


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
    (tmp_path / "latex").mkdir()
    result = compile_together({"gaits.tex": tmp_path / "gaits.tex"}, tmp_path / "latex")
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
    result = compile_together({"gaits.tex": tex}, compile_dir)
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


def test_the_gaits_table_does_not_depend_on_the_order_its_runs_are_read(tmp_path):
    # 120 replayed best gaits (the window study's), read in two orders: a mean's last bits
    # depend on the order of its sum, so the rows are put in the runs' canonical order first
    from hexapod_ga.config import robot

    folder = robot.REPO_ROOT / "docs/results/window/data/summary/pybullet/walking/window"
    frame = pd.read_parquet(folder / "gait_runs.parquet")
    shuffled = frame.iloc[np.random.default_rng(7).permutation(len(frame))]
    report_gaits.write_table(frame, tmp_path / "a.tex", tmp_path / "a.parquet")
    report_gaits.write_table(shuffled, tmp_path / "b.tex", tmp_path / "b.parquet")
    assert (tmp_path / "a.parquet").read_bytes() == (tmp_path / "b.parquet").read_bytes()
    assert (tmp_path / "a.tex").read_bytes() == (tmp_path / "b.tex").read_bytes()
