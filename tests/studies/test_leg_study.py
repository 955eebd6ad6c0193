"""The study "legs" (docs/results/legs/): the Mantis with 4, 6 and 8 legs, a sweep in pieces by
seed. Its joined summaries come from its committed pieces, its tables are drawn again from them
through the pipeline, the numbers of its page are in its tables, and each piece's command on the
page plans exactly that piece's runs."""

from __future__ import annotations

import json
from pathlib import Path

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
STUDY = REPO / "docs" / "results" / "legs"
PAGE = STUDY / "README.md"
REPORTS = STUDY / "reports"
SETTING = Path("data/summary/pybullet/walking/study")
SETTINGS = {4: SETTING / "legs-4", 6: SETTING, 8: SETTING / "legs-8"}
PIECES = sorted((STUDY / "pieces").iterdir())
TABLES = ("results.tex", "findings.md", "gaits.tex", "robustness.tex")
STRATEGIES = ["decentralized", "coev", "centralized", "cmaes"]


def meta_of(folder: Path) -> dict:
    return json.loads((folder / SUMMARY_FILES["meta"]).read_text())


def piece_runs(piece: Path) -> list[dict]:
    return [run for setting in SETTINGS.values() for run in meta_of(piece / setting)["runs"]]


def test_every_piece_holds_every_leg_count_and_strategy_of_its_seeds_from_one_clean_commit():
    runs = [run for piece in PIECES for run in piece_runs(piece)]
    assert {run["git_commit"][:7] for run in runs} == {"55ec7de"}
    assert len({run["code_sha256"] for run in runs}) == 1
    assert all(run["status"] == "complete" and not run["git_dirty"] for run in runs)
    for piece in PIECES:
        for legs, setting in SETTINGS.items():
            meta = meta_of(piece / setting)
            assert (meta.get("legs", robot.SIX_LEGS), meta["strategies"], meta["conditions"]) == (
                legs,
                STRATEGIES,
                ["none"],
            )
            assert len(meta["runs"]) == len(STRATEGIES) * len(meta["seeds"])


def test_the_joined_summaries_are_the_pieces_joined(tmp_path):
    for setting in SETTINGS.values():
        assert_joined_from_pieces(STUDY, setting, PIECES, tmp_path)


@pytest.mark.pipeline  # Snakemake joins the committed pieces and draws the tables from them
def test_the_committed_tables_are_drawn_again_from_the_committed_pieces(tmp_path):
    assert_tables_drawn_again(PAGE, PIECES, TABLES, cwd=tmp_path)


@pytest.mark.pipeline  # Snakemake dry runs
def test_each_done_pieces_command_plans_exactly_its_runs_with_its_settings(tmp_path):
    commands = [c for c in page_commands(PAGE) if c[-1] == "summaries"]
    assert len(commands) == 2
    for piece in PIECES:
        seeds = ",".join(map(str, meta_of(piece / SETTING)["seeds"]))
        (command,) = [c for c in commands if f"seeds=[{seeds}]" in c]
        metas = [meta_of(piece / setting) for setting in SETTINGS.values()]
        assert_plans_exactly_its_runs(command, metas, cwd=tmp_path)


def test_every_number_of_what_it_found_is_in_the_studys_tables():
    text = section(PAGE, "What it found") + section(PAGE, "Do they walk?")
    assert len(DECIMAL.findall(text)) >= 12
    missing = numbers_in_no_table(text, [REPORTS / name for name in TABLES])
    assert not missing, f"numbers on the page but in no table of the study: {missing}"


def test_the_page_names_the_commit_the_machine_and_the_cost():
    page = PAGE.read_text()
    run = piece_runs(PIECES[0])[0]
    assert "55ec7de" in page and run["code_sha256"][:10] in page
    for needed in ("wall time", "CPU s per", "2 cores", "throughput", "final-best-by-legs.png"):
        assert needed in page
