"""The committed study (docs/results/study/): its tables come from its committed summaries, the
README's numbers are in its tables, and the command on its page plans exactly its runs."""

from __future__ import annotations

import json
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from hexapod_ga.config import robot
from hexapod_ga.report import findings, gait_summary, robustness_summary, table

REPO = robot.REPO_ROOT
STUDY = REPO / "docs" / "results" / "study"
PAGE = STUDY / "README.md"
FITNESSES = ("paper", "walking")
SUMMARIES = {f: STUDY / "data" / "summary" / "pybullet" / f / "study" for f in FITNESSES}
REPORTS = STUDY / "reports"
SNAKEMAKE = Path(sys.executable).with_name("snakemake")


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


def section(path: Path, heading: str) -> str:
    """The text of a Markdown file's ``## heading`` section."""
    text = path.read_text()
    return text.split(f"\n## {heading}\n", 1)[1].split("\n## ", 1)[0]


DECIMAL = re.compile(r"(?<![\w.])\d+\.\d+(?![\w.])")


STUDIES = [REPO / "docs" / "results" / name for name in ("study", "window")]
TABLES = ("findings.md", "results.tex", "robustness.tex", "gaits.tex")


def test_every_number_of_the_pages_findings_is_in_the_studys_tables():
    text = section(PAGE, "What it found")
    tables = "\n".join((REPORTS / name).read_text() for name in TABLES)
    numbers = DECIMAL.findall(text)
    assert len(numbers) >= 12  # A12, p_Holm and a spread for each condition and fitness
    missing = sorted(set(numbers) - set(DECIMAL.findall(tables)))
    assert not missing, f"numbers in the page's findings but in no table of the study: {missing}"


def test_every_number_of_what_the_readme_found_is_in_the_tables_of_a_study_it_links():
    text = section(REPO / "README.md", "What we found")
    for study in STUDIES:
        assert f"{study.relative_to(REPO)}/" in text, study
    tables = "\n".join(
        (study / "reports" / name).read_text() for study in STUDIES for name in TABLES
    )
    numbers = DECIMAL.findall(text)
    assert len(numbers) >= 12
    missing = sorted(set(numbers) - set(DECIMAL.findall(tables)))
    assert not missing, f"numbers in the README's findings but in no study's tables: {missing}"


def page_command() -> list[str]:
    """The command on the study's page (its first ``sh`` block under "Make it again")."""
    text = PAGE.read_text()
    block = text.split("## Make it again", 1)[1].split("```sh\n", 1)[1].split("```", 1)[0]
    (line,) = [line for line in block.splitlines() if line.startswith("snakemake ")]
    return shlex.split(line)


@pytest.mark.pipeline  # a Snakemake dry run
def test_the_pages_command_plans_exactly_the_studys_runs_with_its_settings(tmp_path):
    command = page_command()
    out = subprocess.run(
        [str(SNAKEMAKE), "-s", str(REPO / "Snakefile"), "-n", "-p", *command[1:]],
        cwd=tmp_path,  # a fresh clone's state: no runs yet
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.returncode == 0, out.stderr[-3000:]
    planned = re.findall(r"python -m hexapod_ga (\w[\w.]*=.*) out=(\S+) >", out.stdout)
    folders = sorted(folder for _, folder in planned)
    studied = sorted(run["run"] for meta in metas() for run in meta["runs"])
    assert len(studied) == 2 * 3 * 2 * 5 and folders == studied

    from hydra import compose, initialize_config_dir

    from hexapod_ga.evolve.compose import register_configs

    register_configs()
    by_fitness = {meta["fitness"]: meta for meta in metas()}
    with initialize_config_dir(str(REPO / "conf"), version_base=None):
        for overrides, folder in planned:
            cfg = compose("config", overrides.split())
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
