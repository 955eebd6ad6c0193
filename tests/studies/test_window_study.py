"""The study "window" (docs/results/window/), a sweep in pieces: its joined summaries come from
its committed pieces, its tables from its joined summaries, the numbers of its page from its
tables, and each piece's command on the page plans exactly that piece's runs."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from support.studies import (
    DECIMAL,
    assert_joined_from_pieces,
    assert_plans_exactly_its_runs,
    numbers_in_no_table,
    page_commands,
    section,
)

from hexapod_ga.config import robot
from hexapod_ga.report import findings
from hexapod_ga.report.tables import gait_summary, robustness_summary, table

REPO = robot.REPO_ROOT
STUDY = REPO / "docs" / "results" / "window"
PAGE = STUDY / "README.md"
SETTING = Path("data/summary/pybullet/walking/window")
SUMMARY = STUDY / SETTING
REPORTS = STUDY / "reports"
PIECES = sorted((STUDY / "pieces").iterdir())
PLANNED_PIECES = 11


def test_the_joined_summaries_are_the_pieces_joined(tmp_path):
    assert_joined_from_pieces(STUDY, SETTING, PIECES, tmp_path)


FITNESS_SUMMARY = [
    arg
    for name in ("curves.parquet", "finals.parquet")
    for arg in (f"--{name.split('.')[0]}", str(SUMMARY / name))
] + ["--meta", str(SUMMARY / "meta.json")]


@pytest.mark.parametrize(
    ("name", "write"),
    [
        ("results.tex", lambda out: table.main([*FITNESS_SUMMARY, "--out", out])),
        ("findings.md", lambda out: findings.main([*FITNESS_SUMMARY, "--out", out])),
        (
            "robustness.tex",
            lambda out: robustness_summary.main(
                [
                    "--summary-in",
                    str(SUMMARY / "robustness.parquet"),
                    str(SUMMARY / "robustness.json"),
                    "--table",
                    out,
                ]
            ),
        ),
        (
            "gaits.tex",
            lambda out: gait_summary.main(
                [
                    "--summary-in",
                    str(SUMMARY / "gait_runs.parquet"),
                    str(SUMMARY / "contacts.parquet"),
                    "--table",
                    out,
                ]
            ),
        ),
    ],
)
def test_each_committed_table_is_recomputed_from_the_joined_summaries(name, write, tmp_path):
    out = tmp_path / name
    write(str(out))
    assert out.read_bytes() == (REPORTS / name).read_bytes()


# The first study's tables, which the page sets its walking rows beside
FIRST_STUDY = REPO / "docs" / "results" / "study" / "reports"


def test_every_number_of_what_it_found_is_in_the_studys_or_the_first_studys_tables():
    text = section(PAGE, "What it found") + section(PAGE, "Do they walk?")
    assert len(DECIMAL.findall(text)) >= 40
    tables = ("findings.md", "results.tex", "robustness.tex", "gaits.tex")
    compared = [REPORTS / name for name in tables] + [FIRST_STUDY / name for name in tables]
    missing = numbers_in_no_table(text, compared)
    assert not missing, f"numbers on the page but in no table of the studies: {missing}"


def meta_of(piece: Path) -> dict:
    return json.loads((piece / SETTING / "meta.json").read_text())


@pytest.mark.pipeline  # Snakemake dry runs
def test_each_pieces_command_plans_exactly_its_runs_with_its_settings(tmp_path):
    commands = [c for c in page_commands(PAGE) if c[-1] == "summaries"]
    assert len(commands) == len(PIECES) == PLANNED_PIECES
    for piece in PIECES:
        meta = meta_of(piece)
        wanted = {f"seeds=[{','.join(map(str, meta['seeds']))}]"}
        wanted.add(f"conditions=[{','.join(meta['conditions'])}]")
        (command,) = [c for c in commands if wanted <= set(c)]
        assert_plans_exactly_its_runs(command, [meta], cwd=tmp_path)


def test_the_study_is_the_plans_ten_seeds_four_conditions_and_three_strategies():
    meta = json.loads((SUMMARY / "meta.json").read_text())
    assert meta["seeds"] == list(range(10))
    assert meta["conditions"] == ["none", "0", "1", "2"]
    assert meta["strategies"] == ["decentralized", "coev", "centralized"]
    cells = {(run["strategy"], run["ablate"], run["seed"]) for run in meta["runs"]}
    assert len(meta["runs"]) == len(cells) == 10 * 4 * 3


def test_the_page_names_the_commit_of_every_run_and_its_cost():
    page = PAGE.read_text()
    runs = [run for piece in PIECES for run in meta_of(piece)["runs"]]
    assert {run["git_commit"][:7] for run in runs} == {"ced5bc5"}
    assert not any(run["git_dirty"] for run in runs)
    assert all(run["status"] == "complete" for run in runs)
    assert len({run["code_sha256"] for run in runs}) == 1
    assert "ced5bc5" in page and runs[0]["code_sha256"][:10] in page
    for needed in ("wall time", "CPU s per 20 s evaluation", "2 cores"):
        assert needed in page
