"""The code a run's manifest hashes (hexapod_ga.runfolder.manifest.code_hash): every module that
can decide a run's result, and not the report's or the sweep's planning (config/sweep/), so
that neither changes the identity of the runs already made."""

from __future__ import annotations

from pathlib import Path

import pytest

from hexapod_ga.runfolder import manifest


@pytest.mark.parametrize(
    ("module", "decides"),
    [
        ("config/settings.py", True),
        ("config/choices.py", True),
        ("evolve/loop.py", True),
        ("config/sweep/checks.py", False),
        ("config/sweep/__init__.py", False),
        ("report/summaries/aggregate.py", False),
        ("config/sweeping.py", True),  # a name that starts alike is not the folder
    ],
)
def test_the_code_hash_leaves_out_the_report_and_the_sweeps_planning(module, decides):
    assert manifest.is_result_code(Path(module)) is decides


def test_a_source_hash_names_and_reads_each_file_in_order(tmp_path):
    (tmp_path / "a.py").write_text("a = 1\n")
    (tmp_path / "b.py").write_text("b = 2\n")
    both = manifest.source_hash(tmp_path, ["a.py", "b.py"])
    assert both != manifest.source_hash(tmp_path, ["b.py", "a.py"])
    (tmp_path / "b.py").write_text("b = 3\n")
    assert both != manifest.source_hash(tmp_path, ["a.py", "b.py"])
