"""The study "window" (docs/results/window/), a sweep in pieces: its joined summaries come from
its committed pieces, its tables from its joined summaries, the numbers of its page from its
tables, and each piece's command on the page plans exactly that piece's runs."""

from __future__ import annotations

import json
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from hexapod_ga.config import robot
from hexapod_ga.report import findings, gait_summary, pieces, robustness_summary, table

REPO = robot.REPO_ROOT
STUDY = REPO / "docs" / "results" / "window"
PAGE = STUDY / "README.md"
SETTING = Path("data/summary/pybullet/walking/window")
SUMMARY = STUDY / SETTING
REPORTS = STUDY / "reports"
PIECES = sorted((STUDY / "pieces").iterdir())
SNAKEMAKE = Path(sys.executable).with_name("snakemake")
DECIMAL = re.compile(r"(?<![\w.])\d+\.\d+(?![\w.])")


def test_the_joined_summaries_are_the_pieces_joined(tmp_path):
    read = [pieces.read_piece(piece / SETTING, with_robustness=True) for piece in PIECES]
    pieces.write(tmp_path, *pieces.join(read))
    for name in pieces.SUMMARY_FILES.values():
        assert (tmp_path / name).read_bytes() == (SUMMARY / name).read_bytes(), name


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


def test_every_number_of_what_it_found_is_in_the_studys_tables():
    text = PAGE.read_text().split("\n## What it found\n", 1)[1].split("\n## ", 1)[0]
    tables = "\n".join(
        (REPORTS / name).read_text()
        for name in ("findings.md", "results.tex", "robustness.tex", "gaits.tex")
    )
    numbers = DECIMAL.findall(text)
    assert len(numbers) >= 10
    missing = sorted(set(numbers) - set(DECIMAL.findall(tables)))
    assert not missing, f"numbers on the page but in no table of the study: {missing}"


def piece_commands() -> list[list[str]]:
    """The pieces' commands on the page (the `-- summaries` lines under "Make it again")."""
    block = PAGE.read_text().split("## Make it again", 1)[1].split("```sh\n", 1)[1]
    block = block.split("```", 1)[0]
    return [shlex.split(line) for line in block.splitlines() if line.endswith("-- summaries")]


def meta_of(piece: Path) -> dict:
    return json.loads((piece / SETTING / "meta.json").read_text())


@pytest.mark.pipeline  # Snakemake dry runs
def test_each_done_pieces_command_plans_exactly_its_runs_with_its_settings(tmp_path):
    commands = {tuple(c) for c in piece_commands()}
    assert len(commands) == 3
    for piece in PIECES:
        meta = meta_of(piece)
        seeds = ",".join(map(str, meta["seeds"]))
        (command,) = [c for c in commands if f"seeds=[{seeds}]" in c]
        out = subprocess.run(
            [str(SNAKEMAKE), "-s", str(REPO / "Snakefile"), "-n", "-p", *command[1:]],
            cwd=tmp_path,
            capture_output=True,
            text=True,
            timeout=300,
        )
        assert out.returncode == 0, out.stderr[-3000:]
        planned = re.findall(r"python -m hexapod_ga (\w[\w.]*=.*) out=(\S+) >", out.stdout)
        assert sorted(folder for _, folder in planned) == sorted(r["run"] for r in meta["runs"])
        for overrides, _ in planned:
            cfg = composed(overrides.split())
            settings = (cfg.scale, cfg.fitness.name, cfg.budget, cfg.sim.window)
            assert settings == (meta["scale"], meta["fitness"], meta["budget"], meta["window"])
            steps = (cfg.sim.physics_step, cfg.sim.control_step)
            assert steps == (meta["physics_step"], meta["control_step"])


def composed(overrides: list[str]):
    """The Hydra config of a planned run's overrides."""
    from hydra import compose, initialize_config_dir

    from hexapod_ga.evolve.compose import register_configs

    register_configs()
    with initialize_config_dir(str(REPO / "conf"), version_base=None):
        return compose("config", overrides)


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
