"""The report's jobs of the Snakemake workflow on made-up complete runs of two engines under two
fitnesses: each setting summarised, the four tabulated, and the table rebuilt when the
configured engines or fitnesses change, and only then."""

from __future__ import annotations

import json

import pandas as pd
import pytest
from support import fabricate
from support.report import CELL, compile_latex, table_blocks
from support.workflow import planned_jobs, snakemake

from hexapod_ga.report import labels

pytestmark = pytest.mark.pipeline

SMALL_SWEEP = ("scale=smoke", "strategies=[decentralized,coev]", "conditions=[none,2]")


@pytest.mark.slow  # Snakemake's report jobs on four settings, and pdflatex
def test_report_of_two_engines_and_two_fitnesses_and_its_rebuild_when_they_change(tmp_path):
    """Made-up complete runs of both engines under both fitnesses in their workflow folders
    (2 strategies x 2 conditions x 2 seeds each): Snakemake summarises each setting and
    tabulates all four; the table is rebuilt when the configured engines or fitnesses change,
    and not otherwise."""
    settings = [(e, f) for e in labels.ENGINES for f in labels.FITNESSES]
    for engine, fitness in settings:
        for strategy in ("decentralized", "coev"):
            for ablate in ("none", "2"):
                for seed in (0, 1):
                    folder = (
                        f"data/runs/{engine}/{fitness}/smoke/{strategy}/ablate-{ablate}/seed-{seed}"
                    )
                    fabricate.fabricate_run(
                        tmp_path / folder,
                        strategy,
                        ablate,
                        seed,
                        scale="smoke",
                        engine=engine,
                        fitness=fitness,
                    )
    every = (*SMALL_SWEEP, "engine=[pybullet,mujoco]", "fitness=[paper,walking]")
    built = snakemake("--cores", "1", "--config", *every, "--", "reports/results.tex", cwd=tmp_path)
    assert built.returncode == 0, built.stderr[-3000:]
    assert "rule evolve" not in built.stdout + built.stderr  # the runs are complete

    tex = tmp_path / "reports" / "results.tex"
    blocks = table_blocks(tex.read_text())
    # engine by engine, PyBullet first; within each the paper's fitness first
    assert list(blocks) == [
        "PyBullet, paper fitness",
        "PyBullet, walking fitness",
        "MuJoCo, paper fitness",
        "MuJoCo, walking fitness",
    ]
    for (engine, fitness), name in zip(settings, blocks, strict=True):
        finals = pd.read_parquet(tmp_path / f"data/summary/{engine}/{fitness}/smoke/finals.parquet")
        assert set(finals["engine"]) == {engine} and set(finals["fitness"]) == {fitness}
        assert len(finals) == 8
        meta = json.loads(
            (tmp_path / f"data/summary/{engine}/{fitness}/smoke/meta.json").read_text()
        )
        assert (meta["engine"], meta["fitness"]) == (engine, fitness)
        assert {run["fitness"] for run in meta["runs"]} == {fitness}
        values = finals.query("strategy == 'coev' and ablate == '2'")["best_fitness_common"]
        cell = CELL.fullmatch(blocks[name][labels.condition_label("2")][2])
        assert cell and cell["mean"] == f"{values.mean():.2f}", name
    (tmp_path / "latex").mkdir()
    compiled = compile_latex(tex, tmp_path / "latex")
    assert compiled.returncode == 0, compiled.stdout[-3000:]

    def planned(*config: str) -> dict[str, int]:
        out = snakemake("-n", "--config", *config, "--", "reports/results.tex", cwd=tmp_path)
        assert out.returncode == 0, out.stderr[-3000:]
        said = out.stdout + out.stderr
        return {} if "Nothing to be done" in said else planned_jobs(out.stdout)

    assert planned(*every) == {}
    # one engine or one fitness fewer: the same summaries, another table
    assert planned(*SMALL_SWEEP, "engine=mujoco", "fitness=[paper,walking]") == {"table": 1}
    assert planned(*SMALL_SWEEP, "engine=[pybullet,mujoco]", "fitness=walking") == {"table": 1}
    # the order does not count
    assert planned(*SMALL_SWEEP, "engine=[mujoco,pybullet]", "fitness=[walking,paper]") == {}

    # one engine, two fitnesses: blocks named by the fitness only, as two engines' by the engine
    only = (*SMALL_SWEEP, "fitness=[paper,walking]")
    rebuilt = snakemake(
        "--cores", "1", "--config", *only, "--", "reports/results.tex", cwd=tmp_path
    )
    assert rebuilt.returncode == 0, rebuilt.stderr[-3000:]
    text = tex.read_text()
    assert list(table_blocks(text)) == ["paper fitness", "walking fitness"]
    assert "under paper fitness and walking fitness" in text
    assert "conditions of each fitness" in text
