"""docs/pipeline.md's counts of a paper-scale dry run are those of a real dry run."""

from __future__ import annotations

import re

import pytest
from support.workflow import REPO, planned_jobs, snakemake

pytestmark = pytest.mark.pipeline

PAGE = REPO / "docs" / "pipeline.md"


def test_the_pages_paper_dry_run_counts_are_snakemakes(tmp_path):
    out = snakemake("-n", "--config", "scale=paper", cwd=tmp_path)
    assert out.returncode == 0, out.stderr[-3000:]
    jobs = planned_jobs(out.stdout)
    total = sum(jobs.values())
    runs = jobs["evolve"]
    others = total - runs - jobs["replay"] - jobs["robustness"]
    text = " ".join(PAGE.read_text().split())
    assert f"# dry run: {total} jobs ({runs} runs, replays, tests; {others} more)" in text
    said = re.search(
        r"The dry run at paper scale plans (\d+) `evolve` jobs, (\d+) `replay` jobs, (\d+) "
        r"`robustness` jobs, (\d+) summary and report jobs and the default target `all`: "
        r"(\d+) jobs",
        text,
    )
    assert said, "the page's count of a paper-scale dry run"
    counted = (runs, jobs["replay"], jobs["robustness"], others - jobs["all"], total)
    assert tuple(map(int, said.groups())) == counted
