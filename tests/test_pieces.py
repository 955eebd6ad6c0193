"""A sweep in pieces (hexapod_ga.report.pieces, the `pieces` sweep key): the shared smoke sweep
(conftest's SMOKE_PIPELINE) and the same sweep as two pieces, seed by seed, in two separate
folders, joined in a third, give byte-identical tables, findings and figures; a join of pieces
that differ, overlap or leave the sweep incomplete is refused in one line, exit 2.

Each piece holds the whole sweep's own run folders of its seed (copied), so that the pieces and
the whole sweep summarise the same runs: what is under test is the join, not the runs, whose
reproducibility tests/test_pipeline.py holds (an interrupted sweep ends with the same runs).
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from conftest import SMOKE_PIPELINE

from hexapod_ga.report import pieces

pytestmark = pytest.mark.slow

CONFIG = SMOKE_PIPELINE[SMOKE_PIPELINE.index("--config") + 1 : SMOKE_PIPELINE.index("--")]
SEEDS = (0, 1)
SETTING = "pybullet/paper/smoke"


def snakemake(*args: str, cwd: Path):
    from test_workflow import snakemake as run  # the tests' Snakemake helper

    return run(*args, cwd=cwd, timeout=1800)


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
    out = snakemake(
        "--cores", "2", "--config", *CONFIG, listed, "--", "reports/figures", cwd=folder
    )
    assert out.returncode == 0, out.stderr[-3000:]
    return made, folder


def report_files(folder: Path) -> dict[str, bytes]:
    reports = folder / "reports"
    return {
        str(path.relative_to(reports)): path.read_bytes()
        for path in sorted(reports.rglob("*"))
        if path.is_file() and path.suffix in (".tex", ".md", ".png", ".pdf")
    }


def test_joined_pieces_give_the_whole_sweeps_tables_findings_and_figures(joined, smoke_pipeline):
    made, folder = joined
    whole, union = report_files(smoke_pipeline), report_files(folder)
    assert {"results.tex", "gaits.tex", "robustness.tex", "findings.md"} <= set(whole)
    assert sorted(union) == sorted(whole)
    different = [name for name in whole if whole[name] != union[name]]
    assert different == []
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
    line = refused([made[0], other], tmp_path)
    assert "differ in window" in line


def test_pieces_that_differ_deep_in_the_config_are_refused_naming_the_key(joined, tmp_path):
    made, _ = joined

    def other_mutation(meta):
        if "settings" in meta:
            meta["settings"]["ga"]["mutation"]["size"] = 0.1

    other = tampered(made[1], tmp_path / "other", other_mutation)
    assert "settings.ga.mutation.size" in refused([made[0], other], tmp_path)


def test_pieces_made_by_other_code_are_refused(joined, tmp_path):
    made, _ = joined

    def other_code(meta):
        for run in meta["runs"]:
            run["code_sha256"] = "0" * 64

    other = tampered(made[1], tmp_path / "other", other_code)
    assert "were made by different code" in refused([made[0], other], tmp_path)


def test_overlapping_pieces_are_refused(joined, tmp_path):
    made, _ = joined
    again = shutil.copytree(made[0], tmp_path / "again")
    assert "both hold the run" in refused([made[0], made[1], again], tmp_path)


def test_a_missing_piece_is_refused_as_no_whole_sweep(joined, tmp_path):
    made, _ = joined

    def drop_a_run(meta):
        meta["runs"] = [r for r in meta["runs"] if r["strategy"] != "coev"]

    partial = tampered(made[1], tmp_path / "partial", drop_a_run)
    assert "do not make a whole sweep" in refused([made[0], partial], tmp_path)


def test_join_of_a_piece_with_itself_is_refused_in_python(joined):
    made, _ = joined
    piece = pieces.read_piece(made[0] / "data/summary" / SETTING, with_robustness=True)
    with pytest.raises(pieces.JoinError, match="both hold the run"):
        pieces.join([piece, piece])
