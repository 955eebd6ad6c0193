"""A sweep in pieces (hexapod_ga.report.pieces, the `pieces` sweep key): the shared smoke sweep
(conftest's SMOKE_PIPELINE) and the same sweep as two pieces, seed by seed, in two separate
folders, joined in a third, give byte-identical summaries, tables and findings (the figures are
drawn from those summaries by the same rule); a join of pieces that differ, overlap or leave the
sweep incomplete is refused in one line, exit 2.

Each piece holds the whole sweep's own run folders of its seed (copied), so that the pieces and
the whole sweep summarise the same runs: what is under test is the join, not the runs, whose
reproducibility tests/workflow/test_pipeline.py holds (an interrupted sweep ends with the same
runs).
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pandas as pd
import pytest
from support.workflow import SMOKE_PIPELINE
from support.workflow import snakemake as run_snakemake

from hexapod_ga.report import pieces

pytestmark = [pytest.mark.slow, pytest.mark.pipeline]

CONFIG = SMOKE_PIPELINE[SMOKE_PIPELINE.index("--config") + 1 : SMOKE_PIPELINE.index("--")]
SEEDS = (0, 1)
SETTING = "pybullet/paper/smoke"
REPORTS = (
    "reports/results.tex",
    "reports/gaits.tex",
    "reports/robustness.tex",
    "reports/findings.md",
)


def snakemake(*args: str, cwd: Path):
    return run_snakemake(*args, cwd=cwd, timeout=1800)


def make_piece(whole: Path, folder: Path, seed: int) -> Path:
    """A piece of the whole sweep: its run folders of one seed, and the piece's summaries."""
    for run in (whole / "data" / "runs").glob(f"*/*/*/*/*/seed-{seed}"):
        shutil.copytree(run, folder / run.relative_to(whole), copy_function=shutil.copy2)
    out = snakemake(
        "--cores", "2", "--config", *CONFIG, f"seeds=[{seed}]", "--", "summaries", cwd=folder
    )
    assert out.returncode == 0, out.stderr[-3000:]
    return folder


@pytest.fixture(scope="module")
def joined(smoke_pipeline, tmp_path_factory):
    """The two pieces, and the report joined from them in a third folder."""
    root = tmp_path_factory.mktemp("pieces")
    made = [make_piece(smoke_pipeline, root / f"seed-{seed}", seed) for seed in SEEDS]
    folder = root / "joined"
    folder.mkdir()
    listed = f"pieces=[{','.join(map(str, made))}]"
    # the tables and findings; the figures are drawn from the same summaries by the same rule
    out = snakemake("--cores", "2", "--config", *CONFIG, listed, "--", *REPORTS, cwd=folder)
    assert out.returncode == 0, out.stderr[-3000:]
    return made, folder


def test_joined_pieces_give_the_whole_sweeps_summaries_tables_and_findings(joined, smoke_pipeline):
    made, folder = joined
    for report in REPORTS:
        assert (folder / report).read_bytes() == (smoke_pipeline / report).read_bytes(), report
    for setting in ("pybullet/paper/smoke", "pybullet/walking/smoke"):
        for name in pieces.SUMMARY_FILES.values():
            joined_file = folder / "data/summary" / setting / name
            assert (
                joined_file.read_bytes()
                == (smoke_pipeline / "data/summary" / setting / name).read_bytes()
            ), (setting, name)
    # nothing ran in the joined folder: it holds summaries and the report, no run
    assert not (folder / "data" / "runs").exists()


def test_each_piece_keeps_only_its_own_runs_in_its_summaries(joined):
    made, _ = joined
    for seed, piece in zip(SEEDS, made, strict=True):
        meta = json.loads((piece / "data/summary" / SETTING / "meta.json").read_text())
        assert meta["seeds"] == [seed]
        assert {run["seed"] for run in meta["runs"]} == {seed}
        assert not (piece / "reports").exists()


def tampered(piece: Path, destination: Path, change) -> Path:
    """A copy of a piece whose summaries of the setting are changed by ``change(meta)``."""
    shutil.copytree(piece, destination)
    for name in ("meta.json", "robustness.json"):
        path = destination / "data/summary" / SETTING / name
        meta = json.loads(path.read_text())
        change(meta)
        path.write_text(json.dumps(meta))
    return destination


def join_error(folders: list[Path]) -> str:
    """Why the pieces do not join (hexapod_ga.report.pieces), as the sweep would say it."""
    read = [pieces.read_piece(f / "data/summary" / SETTING, with_robustness=True) for f in folders]
    with pytest.raises(pieces.JoinError) as refusal:
        pieces.check_pieces(read)
    return str(refusal.value)


def refused(folders: list[Path], cwd: Path) -> str:
    listed = f"pieces=[{','.join(map(str, folders))}]"
    out = snakemake("-n", "--config", *CONFIG, listed, "--", "reports/figures", cwd=cwd)
    assert out.returncode == 2, out.stdout + out.stderr
    errors = [line for line in out.stderr.splitlines() if "error" in line]
    assert len(errors) == 1, out.stderr
    assert errors[0].startswith("snakemake: error: pieces=[")
    assert not (cwd / "data").exists() and not (cwd / "reports").exists()
    return errors[0]


def test_pieces_of_another_window_are_refused_naming_it(joined, tmp_path):
    made, _ = joined

    def other_window(meta):
        meta["window"] = 4.16
        if "settings" in meta:
            meta["settings"]["sim"]["window"] = 4.16

    other = tampered(made[1], tmp_path / "other", other_window)
    assert "differ in window" in join_error([made[0], other])


def test_pieces_that_differ_deep_in_the_config_are_refused_naming_the_key(joined, tmp_path):
    made, _ = joined

    def other_mutation(meta):
        if "settings" in meta:
            meta["settings"]["ga"]["mutation"]["size"] = 0.1

    other = tampered(made[1], tmp_path / "other", other_mutation)
    assert "settings.ga.mutation.size" in join_error([made[0], other])


def test_pieces_made_by_other_code_are_refused(joined, tmp_path):
    made, _ = joined

    def other_code(meta):
        for run in meta["runs"]:
            run["code_sha256"] = "0" * 64

    other = tampered(made[1], tmp_path / "other", other_code)
    assert "were made by different code" in join_error([made[0], other])


def test_overlapping_pieces_are_refused_by_the_sweep_in_one_line(joined, tmp_path):
    made, _ = joined
    again = shutil.copytree(made[0], tmp_path / "again")
    line = refused([made[0], made[1], again], tmp_path)
    assert "both hold the run decentralized, ablate 2, seed 0" in line


def without_strategy(piece: Path, destination: Path, strategy: str) -> Path:
    """A copy of a piece whose summaries of the setting hold no run of ``strategy``: as if its
    runs were never made (its tables and its listings agree)."""
    tampered(piece, destination, lambda meta: meta.update(runs=drop(meta["runs"], strategy)))
    summary = destination / "data/summary" / SETTING
    for name in ("curves.parquet", "finals.parquet", "gait_runs.parquet", "robustness.parquet"):
        frame = pd.read_parquet(summary / name)
        frame[frame["strategy"] != strategy].to_parquet(summary / name, index=False)
    contacts = pd.read_parquet(summary / "contacts.parquet")
    kept = ~contacts["run"].str.contains(f"_{strategy}_ablate-")
    contacts[kept].to_parquet(summary / "contacts.parquet", index=False)
    return destination


def drop(runs: list[dict], strategy: str) -> list[dict]:
    return [run for run in runs if run["strategy"] != strategy]


def test_a_missing_piece_is_refused_as_no_whole_sweep(joined, tmp_path):
    made, _ = joined
    partial = without_strategy(made[1], tmp_path / "partial", "coev")
    assert "do not make a whole sweep" in join_error([made[0], partial])


def test_a_piece_whose_listing_and_tables_differ_is_refused_naming_the_file(joined, tmp_path):
    made, _ = joined
    unlisted = lambda meta: meta.update(runs=drop(meta["runs"], "coev"))  # noqa: E731
    summary = tampered(made[1], tmp_path / "listed", unlisted) / "data/summary" / SETTING
    with pytest.raises(pieces.JoinError) as refusal:
        pieces.read_piece(summary, with_robustness=True)
    said = f"{summary}/curves.parquet is unreadable (it and meta.json do not hold the same runs"
    assert str(refusal.value).startswith(said)


def test_the_join_command_refuses_in_one_line_with_exit_2(joined, tmp_path, capsys):
    made, _ = joined
    other = tampered(made[1], tmp_path / "other", lambda meta: meta.update(budget=3000))
    folders = [str(f / "data/summary" / SETTING) for f in (made[0], other)]
    with pytest.raises(SystemExit) as stopped:
        pieces.main(["--out", str(tmp_path / "joined"), *folders])
    assert stopped.value.code == 2
    said = capsys.readouterr().err.strip().splitlines()
    assert len(said) == 1 and said[0].startswith("python -m hexapod_ga.report.pieces: error:")
    assert "differ in budget" in said[0]
    assert not (tmp_path / "joined").exists()
