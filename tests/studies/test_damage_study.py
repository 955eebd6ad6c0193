"""The study "damage" (docs/results/damage/): the window study's setting with leg 1 failing at
evaluation 600 beside its undamaged twins, a sweep in pieces by seed, each piece holding both
settings. Its joined summaries come from its committed pieces, its tables from its joined
summaries (the recovery table with the window study's runs as its baselines, as the page's
join names them), the numbers of its page from its tables, each piece's command on the page plans
exactly that piece's runs of both settings, and the damaged runs are their twins' up to the
damage."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest
from support.studies import (
    DECIMAL,
    assert_joined_from_pieces,
    assert_plans_exactly_its_runs,
    draw_table,
    numbers_in_no_table,
    page_commands,
    section,
)

from hexapod_ga.config import robot
from hexapod_ga.report.summaries.summary_layout import SUMMARY_FILES
from hexapod_ga.report.tables import recovery_table

REPO = robot.REPO_ROOT
STUDY = REPO / "docs" / "results" / "damage"
PAGE = STUDY / "README.md"
REPORTS = STUDY / "reports"
TWIN = Path("data/summary/pybullet/walking/window")
DAMAGED = TWIN / "damage-1-locked-at-600"
SETTINGS = (TWIN, DAMAGED)  # the sweep's order: no damage, then the damage
PIECES = sorted((STUDY / "pieces").iterdir())
TABLES = ("results.tex", "findings.md", "robustness.tex", "gaits.tex")
STRATEGIES = ["decentralized", "coev", "centralized", "cmaes"]
DAMAGE = {"leg": "1", "mode": "locked", "at": 600}
COMMIT = "99caef1"
PLANNED_PIECES = 6
SEEDS = list(range(10))
CURVE = ["fitness_mean", "fitness_max", "best_so_far"]  # a run's curve, generation by generation
# Where the page's commands are run (the project's root) and where the study keeps their output
PAGE_PIECES = "docs/results/damage/pieces"
# The recovery table's baselines: the window study's runs with leg 1 disabled from the start
BASELINE = "docs/results/window/data/summary/pybullet/walking/window"
RECOVERY_FIGURE = "reports/figures/pybullet/walking/damage-1-locked-at-600/recovery.png"


def meta_of(folder: Path) -> dict:
    return json.loads((folder / SUMMARY_FILES["meta"]).read_text())


def piece_runs(piece: Path) -> list[dict]:
    return [run for setting in SETTINGS for run in meta_of(piece / setting)["runs"]]


def test_every_piece_holds_both_settings_of_its_seeds_from_one_clean_commit():
    runs = [run for piece in PIECES for run in piece_runs(piece)]
    assert {run["git_commit"][:7] for run in runs} == {COMMIT}
    assert len({run["code_sha256"] for run in runs}) == 1
    assert all(run["status"] == "complete" and not run["git_dirty"] for run in runs)
    for piece in PIECES:
        twin, damaged = (meta_of(piece / setting) for setting in SETTINGS)
        assert "damage" not in twin and damaged["damage"] == DAMAGE
        assert twin["seeds"] == damaged["seeds"]
        for meta in (twin, damaged):
            assert (meta["strategies"], meta["conditions"]) == (STRATEGIES, ["none"])
            assert len(meta["runs"]) == len(STRATEGIES) * len(meta["seeds"])


def test_the_study_is_whole_every_planned_piece_committed_and_ten_seeds_joined():
    assert len(PIECES) == PLANNED_PIECES
    for setting in SETTINGS:
        assert meta_of(STUDY / setting)["seeds"] == SEEDS
        assert len(meta_of(STUDY / setting)["runs"]) == len(STRATEGIES) * len(SEEDS)


def test_the_joined_summaries_are_the_pieces_joined(tmp_path):
    for setting in SETTINGS:
        assert_joined_from_pieces(STUDY, setting, PIECES, tmp_path)


@pytest.mark.parametrize("name", TABLES)
def test_each_committed_table_is_recomputed_from_the_joined_summaries(name, tmp_path):
    out = tmp_path / name
    draw_table(name, [STUDY / setting for setting in SETTINGS], out)
    assert out.read_bytes() == (REPORTS / name).read_bytes()


def test_the_recovery_table_is_the_joins_with_the_window_studys_baselines(tmp_path):
    """The page's join names the window study's committed summary as ``recovery_baseline``;
    the recovery table drawn from the committed summaries with it is recovery.tex, byte for
    byte (what the workflow's rule recovery_table runs)."""
    (join,) = [c for c in page_commands(PAGE) if c[-1] == "reports/figures"]
    (baseline,) = [a for a in join if a.startswith("recovery_baseline=")]
    assert baseline == f"recovery_baseline={BASELINE}"
    files = []
    for kind in ("curves", "finals", "meta"):
        files += [f"--{kind}", *(str(STUDY / s / SUMMARY_FILES[kind]) for s in SETTINGS)]
    out = tmp_path / "recovery.tex"
    recovery_table.main([*files, "--baseline", str(REPO / BASELINE), "--out", str(out)])
    assert out.read_bytes() == (REPORTS / "recovery.tex").read_bytes()


def sweep_settings(command: list[str]) -> list[str]:
    """A page command's ``--config`` but its seeds, its pieces and the recovery table's
    baselines (a setting of the report, not of the runs)."""
    config = command[: command.index("--")]
    return [
        arg for arg in config if not arg.startswith(("seeds=", "pieces=", "recovery_baseline="))
    ]


def test_the_join_command_joins_the_committed_pieces_of_the_pieces_sweep():
    (join,) = [c for c in page_commands(PAGE) if any(a.startswith("pieces=") for a in c)]
    (pieces,) = [a for a in join if a.startswith("pieces=")]
    assert pieces == "pieces=[" + ",".join(f"{PAGE_PIECES}/{p.name}" for p in PIECES) + "]"
    commands = [c for c in page_commands(PAGE) if c[-1] == "summaries"]
    assert all(sweep_settings(c) == sweep_settings(join) for c in commands)


@pytest.mark.pipeline  # Snakemake dry runs
def test_each_done_pieces_command_plans_exactly_its_runs_of_both_settings(tmp_path):
    commands = [c for c in page_commands(PAGE) if c[-1] == "summaries"]
    assert len(commands) == PLANNED_PIECES
    for piece in PIECES:
        seeds = ",".join(map(str, meta_of(piece / TWIN)["seeds"]))
        (command,) = [c for c in commands if f"seeds=[{seeds}]" in c]
        metas = [meta_of(piece / setting) for setting in SETTINGS]
        assert_plans_exactly_its_runs(command, metas, cwd=tmp_path)


def test_every_damaged_run_is_its_twin_up_to_the_damage():
    """The damage decides nothing before it: each damaged run's curve to evaluation 600 is its
    twin's, and the best gait it had when the leg failed is the twin's best so far then."""
    curves = {s: pd.read_parquet(STUDY / s / SUMMARY_FILES["curves"]) for s in SETTINGS}
    before = {s: c[c["evaluations"] <= DAMAGE["at"]] for s, c in curves.items()}
    keys = ["strategy", "seed", "evaluations"]
    twin, damaged = (before[s].set_index(keys)[CURVE].sort_index() for s in SETTINGS)
    assert len(damaged) > 0 and damaged.equals(twin)
    finals = pd.read_parquet(STUDY / DAMAGED / SUMMARY_FILES["finals"]).set_index(
        ["strategy", "seed"]
    )
    at = twin.xs(DAMAGE["at"], level="evaluations")["best_so_far"]
    assert (finals["damage_at"] == DAMAGE["at"]).all()
    assert finals["before_damage"].sort_index().equals(at.sort_index().rename("before_damage"))


def test_every_number_of_what_it_found_is_in_the_studys_tables():
    text = section(PAGE, "What it found")
    assert len(DECIMAL.findall(text)) >= 10
    tables = [REPORTS / name for name in (*TABLES, "recovery.tex")]
    missing = numbers_in_no_table(text, tables)
    assert not missing, f"numbers on the page but in no table of the study: {missing}"


def test_the_page_names_the_commit_and_code_hash_of_every_run_and_the_recovery_figure():
    page = PAGE.read_text()
    runs = [run for piece in PIECES for run in piece_runs(piece)]
    assert COMMIT in page
    assert all(run["code_sha256"][:10] in page for run in runs)
    for needed in ("wall time", "CPU s per", "2 cores", "throughput", RECOVERY_FIGURE):
        assert needed in page
    assert (STUDY / RECOVERY_FIGURE).is_file()


def table_rows(text: str) -> list[list[str]]:
    """The cells of the Markdown table rows of ``text``."""
    lines = [line.strip() for line in text.splitlines() if line.startswith("|")]
    return [[cell.strip() for cell in line.strip("|").split("|")] for line in lines]


def test_the_pages_recovery_table_is_the_findings_cell_for_cell():
    """Each measure's row of the page's table is that of findings.md's recovery table (which
    names the condition first): the strategies' measures, then A12 (p_Holm): verdict against
    each opponent."""
    page = table_rows(section(PAGE, "What it found"))
    findings = table_rows((REPORTS / "findings.md").read_text().split("\n# Recovery", 1)[1])
    for measure in ("evaluations to 90 %", "fraction kept 900 evaluations after"):
        found = [row[1:] for row in findings if row[1:2] == [measure]]
        assert len(found) == 1 and [row for row in page if row[0] == measure] == found
