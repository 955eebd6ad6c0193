"""The study "budget" (docs/results/budget/): the first study's walking setting at ten times its
evaluations, a sweep in pieces by seed. Its joined summaries come from its committed pieces, its
tables are drawn again from them through the pipeline, its findings compare the strategies at
the first study's 1,500 evaluations, at 5,000 and at 15,000, the numbers of its page are in its
tables, and each piece's command on the page plans exactly that piece's runs."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pandas as pd
import pytest
from support.studies import (
    DECIMAL,
    assert_joined_from_pieces,
    assert_plans_exactly_its_runs,
    assert_tables_drawn_again,
    numbers_in_no_table,
    page_commands,
    section,
)

from hexapod_ga.config import robot
from hexapod_ga.report.summaries.summary_layout import SUMMARY_FILES

REPO = robot.REPO_ROOT
STUDY = REPO / "docs" / "results" / "budget"
PAGE = STUDY / "README.md"
REPORTS = STUDY / "reports"
SETTING = Path("data/summary/pybullet/walking/budget")
PIECES = sorted((STUDY / "pieces").iterdir())
TABLES = ("results.tex", "findings.md", "gaits.tex", "robustness.tex")
STRATEGIES = ["decentralized", "coev", "centralized"]
COMMIT = "fa545b4"
PLANNED_PIECES = 4


def meta_of(folder: Path) -> dict:
    return json.loads((folder / SETTING / SUMMARY_FILES["meta"]).read_text())


def test_every_piece_holds_every_strategy_of_its_seeds_at_15000_from_one_clean_commit():
    runs = [run for piece in PIECES for run in meta_of(piece)["runs"]]
    assert {run["git_commit"][:7] for run in runs} == {COMMIT}
    assert len({run["code_sha256"] for run in runs}) == 1
    assert all(run["status"] == "complete" and not run["git_dirty"] for run in runs)
    for piece in PIECES:
        meta = meta_of(piece)
        assert (meta["strategies"], meta["conditions"], meta["budget"]) == (
            STRATEGIES,
            ["none"],
            15000,
        )
        assert len(meta["runs"]) == len(STRATEGIES) * len(meta["seeds"])


def test_the_study_is_whole_every_planned_piece_committed_and_five_seeds_joined():
    assert len(PIECES) == PLANNED_PIECES
    assert meta_of(STUDY)["seeds"] == [0, 1, 2, 3, 4]
    assert len(meta_of(STUDY)["runs"]) == len(STRATEGIES) * 5


def test_the_joined_summaries_are_the_pieces_joined(tmp_path):
    assert_joined_from_pieces(STUDY, SETTING, PIECES, tmp_path)


@pytest.mark.pipeline  # Snakemake joins the committed pieces and draws the tables from them
def test_the_committed_tables_are_drawn_again_from_the_committed_pieces(tmp_path):
    assert_tables_drawn_again(PAGE, PIECES, TABLES, cwd=tmp_path)


def test_the_findings_compare_at_1500_5000_and_15000_and_a_quarter_and_half_of_each():
    text = (REPORTS / "findings.md").read_text()
    rows = re.findall(r"^\| all legs working \| ([\d,]+) \|", text, re.M)
    counts = sorted({int(count.replace(",", "")) for count in rows})
    assert counts == [350, 750, 1250, 1500, 2500, 3750, 5000, 7500, 15000]


@pytest.mark.pipeline  # Snakemake dry runs
def test_each_done_pieces_command_plans_exactly_its_runs_with_its_settings(tmp_path):
    commands = [c for c in page_commands(PAGE) if c[-1] == "summaries"]
    assert len(commands) == PLANNED_PIECES
    for piece in PIECES:
        seeds = ",".join(map(str, meta_of(piece)["seeds"]))
        (command,) = [c for c in commands if f"seeds=[{seeds}]" in c]
        assert_plans_exactly_its_runs(command, [meta_of(piece)], cwd=tmp_path)


def test_every_number_of_what_it_found_is_in_the_studys_tables():
    text = section(PAGE, "What it found")
    assert len(DECIMAL.findall(text)) >= 10
    missing = numbers_in_no_table(text, [REPORTS / name for name in TABLES])
    assert not missing, f"numbers on the page but in no table of the study: {missing}"


def test_the_page_names_the_commit_the_machine_the_cost_and_the_a12_figure():
    page = PAGE.read_text()
    run = meta_of(PIECES[0])["runs"][0]
    assert COMMIT in page and run["code_sha256"][:10] in page
    for needed in ("wall time", "CPU s per", "2 cores", "throughput"):
        assert needed in page
    figure = "reports/figures/pybullet/walking/decentralized-vs-others.png"
    assert figure in page and (STUDY / figure).is_file()


def test_its_first_1500_evaluations_are_the_first_studys_walking_runs():
    """The budget decides nothing before it is spent: each run's best after 1,500 evaluations
    is, bit for bit, the first study's run of the same strategy and seed."""
    curves = pd.read_parquet(STUDY / SETTING / "curves.parquet")
    at = curves[curves["evaluations"] == 1500].set_index(["strategy", "seed"])["best_so_far"]
    first = REPO / "docs/results/study/data/summary/pybullet/walking/study/finals.parquet"
    finals = pd.read_parquet(first)
    finals = finals[finals["ablate"] == "none"].set_index(["strategy", "seed"])["best_fitness"]
    assert len(at) == len(STRATEGIES) * len(meta_of(STUDY)["seeds"])
    for key, value in at.items():
        assert value == finals[key], key
