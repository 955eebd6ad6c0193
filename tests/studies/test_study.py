"""The committed study (docs/results/study/): its tables come from its committed summaries, the
README's numbers are in its tables, and the command on its page plans exactly its runs."""

from __future__ import annotations

import json

import pytest
from support.studies import (
    DECIMAL,
    composed,
    numbers_in_no_table,
    page_commands,
    planned_runs,
    section,
)

from hexapod_ga.config import robot
from hexapod_ga.report import findings
from hexapod_ga.report.tables import gait_summary, robustness_summary, table

REPO = robot.REPO_ROOT
STUDY = REPO / "docs" / "results" / "study"
PAGE = STUDY / "README.md"
FITNESSES = ("paper", "walking")
SUMMARIES = {f: STUDY / "data" / "summary" / "pybullet" / f / "study" for f in FITNESSES}
REPORTS = STUDY / "reports"


def summary_files(*names: str) -> list[str]:
    """For each name, its flag and one file per fitness: ``--curves P W --finals P W ...``."""
    args = []
    for name in names:
        flag, file = name.split("=")
        args += [flag, *(str(SUMMARIES[f] / file) for f in FITNESSES)]
    return args


def summary_pairs(first: str, second: str) -> list[str]:
    """``--summary-in FIRST SECOND`` for each fitness's summary (the gaits and robustness
    report's command line)."""
    return [
        arg
        for f in FITNESSES
        for arg in ("--summary-in", str(SUMMARIES[f] / first), str(SUMMARIES[f] / second))
    ]


def metas() -> list[dict]:
    return [json.loads((SUMMARIES[f] / "meta.json").read_text()) for f in FITNESSES]


FITNESS_SUMMARY = ("--curves=curves.parquet", "--finals=finals.parquet", "--meta=meta.json")


@pytest.mark.parametrize(
    ("name", "write"),
    [
        ("results.tex", lambda out: table.main([*summary_files(*FITNESS_SUMMARY), "--out", out])),
        (
            "findings.md",
            lambda out: findings.main([*summary_files(*FITNESS_SUMMARY), "--out", out]),
        ),
        (
            "robustness.tex",
            lambda out: robustness_summary.main(
                [*summary_pairs("robustness.parquet", "robustness.json"), "--table", out]
            ),
        ),
        (
            "gaits.tex",
            lambda out: gait_summary.main(
                [*summary_pairs("gait_runs.parquet", "contacts.parquet"), "--table", out]
            ),
        ),
    ],
)
def test_each_committed_table_is_recomputed_from_the_committed_summaries(name, write, tmp_path):
    out = tmp_path / name
    write(str(out))
    assert out.read_bytes() == (REPORTS / name).read_bytes()


# The studies whose numbers the README quotes
STUDIES = [
    REPO / "docs" / "results" / name for name in ("study", "window", "legs", "budget", "damage")
]
TABLES = ("findings.md", "results.tex", "robustness.tex", "gaits.tex")


def test_every_number_of_the_pages_findings_is_in_the_studys_tables():
    text = section(PAGE, "What it found")
    assert len(DECIMAL.findall(text)) >= 12  # A12, p_Holm and a spread per condition and fitness
    missing = numbers_in_no_table(text, [REPORTS / name for name in TABLES])
    assert not missing, f"numbers in the page's findings but in no table of the study: {missing}"


def test_every_number_of_what_the_readme_found_is_in_the_tables_of_a_study_it_links():
    text = section(REPO / "README.md", "What we found")
    for study in STUDIES:
        assert f"{study.relative_to(REPO)}/" in text, study
    assert len(DECIMAL.findall(text)) >= 12
    tables = [study / "reports" / name for study in STUDIES for name in TABLES]
    missing = numbers_in_no_table(text, tables)
    assert not missing, f"numbers in the README's findings but in no study's tables: {missing}"


@pytest.mark.pipeline  # a Snakemake dry run
def test_the_pages_command_plans_exactly_the_studys_runs_with_its_settings(tmp_path):
    (command,) = page_commands(PAGE)
    planned = planned_runs(command, cwd=tmp_path)  # a fresh clone's state: no runs yet
    folders = sorted(folder for _, folder in planned)
    studied = sorted(run["run"] for meta in metas() for run in meta["runs"])
    assert len(studied) == 2 * 3 * 2 * 5 and folders == studied
    by_fitness = {meta["fitness"]: meta for meta in metas()}
    for overrides, folder in planned:
        cfg = composed(overrides)
        meta = by_fitness[cfg.fitness.name]
        assert cfg.out == folder
        assert (cfg.sim.engine, cfg.scale, cfg.budget) == (
            meta["engine"],
            meta["scale"],
            meta["budget"],
        )
        assert (cfg.sim.window, cfg.sim.physics_step, cfg.sim.control_step) == (
            meta["window"],
            meta["physics_step"],
            meta["control_step"],
        )


def test_the_page_names_the_commit_of_every_run_and_how_long_it_took():
    page = PAGE.read_text()
    commits = {run["git_commit"] for meta in metas() for run in meta["runs"]}
    assert len(commits) == 1, commits  # one commit made every run, and none from a dirty tree
    assert not any(run["git_dirty"] for meta in metas() for run in meta["runs"])
    (commit,) = commits
    assert commit[:7] in page
    assert all(run["status"] == "complete" for meta in metas() for run in meta["runs"])
    for needed in ("wall time", "CPU s per 20 s evaluation", "2 cores"):
        assert needed in page
