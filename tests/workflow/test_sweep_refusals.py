"""Through Snakemake, a sweep's mistake is one line and exit code 2, before any job is planned:
`snakemake: error: KEY=VALUE is not allowed: ...` on stderr and nothing on stdout (no notice
of Snakemake's that the config file was extended by the command line's).

Every check's line: tests/config/test_sweep_checks.py; those of the engine, the fitness, the
legs, the strategies, the robustness switch and the scale through Snakemake:
tests/workflow/test_workflow.py."""

from __future__ import annotations

import pytest
from support.workflow import snakemake

pytestmark = pytest.mark.pipeline


@pytest.mark.parametrize(
    ("config", "line"),
    [
        (
            ["engine=bullet"],
            "engine=bullet is not allowed: pybullet or mujoco, or a list of distinct ones such "
            "as engine=[pybullet,mujoco]",
        ),
        (
            ["seeds=[1,1]"],
            "seeds=[1,1] is not allowed: a list of distinct seeds >= 0, such as seeds=[0,1] (or, "
            "in conf/sweep.yaml, a count for each scale)",
        ),
        (
            ["pieces=[nowhere]"],
            "pieces=nowhere is not allowed: each piece is a folder holding a piece's summaries "
            "(data/summary/...), such as pieces=[docs/results/window/pieces/seeds-0]",
        ),
        (
            ["recovery_baseline=nowhere"],
            "recovery_baseline=nowhere is not allowed: a summary folder holding curves.parquet, "
            "finals.parquet, meta.json, such as "
            "recovery_baseline=docs/results/window/data/summary/pybullet/walking/window",
        ),
        (
            ["seed=3"],
            "seed=3 is not allowed: the sweep's keys are engine, fitness, legs, scale, strategies, "
            "conditions, robustness, seeds, pieces, damage, recovery_baseline",
        ),
        (
            ["conditions=[none,left]"],
            "conditions=[none,left] is not allowed: one of none, 0, 1, 2, 3, 4, 5, 6, 7",
        ),
        (
            ["scale=window", "conditions=[none]", "damage=[none,1@500]"],
            "damage=[none,1@500] is not allowed with strategy coev, ablate none: a generation "
            "boundary of coev inside the budget: a multiple of 300 from 300 to 1200",
        ),
    ],
    ids=[
        "engine",
        "seeds",
        "pieces",
        "recovery baseline",
        "unknown key",
        "conditions",
        "damage off a boundary",
    ],
)
def test_a_sweeps_mistake_is_one_line_and_exit_2(tmp_path, config, line):
    out = snakemake("-n", "--config", *config, cwd=tmp_path)
    assert out.returncode == 2
    assert out.stdout == ""
    assert out.stderr.splitlines() == [f"snakemake: error: {line}"]
