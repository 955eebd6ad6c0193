"""The size limits (tests/support/sizes.py, `make sizes`) measure the workflow too: a Snakefile
or rule file by its lines (400 at most), beside the Python modules (400) and functions (60); the
workflow's files are within theirs."""

from __future__ import annotations

from pathlib import Path

from support import sizes

REPO = Path(__file__).resolve().parents[2]


def test_the_workflows_files_are_within_the_limit(capsys):
    assert sizes.main([str(REPO / "workflow"), str(REPO / "Snakefile")]) == 0
    printed = capsys.readouterr().out
    assert "longest workflow files (limit 400 lines):" in printed
    assert "workflow/rules/common.smk" in printed and "Snakefile" in printed


def test_a_rule_file_over_the_limit_fails_and_is_marked(tmp_path, capsys):
    (tmp_path / "rules").mkdir()
    (tmp_path / "rules" / "long.smk").write_text("# a line\n" * (sizes.WORKFLOW_LIMIT + 1))
    (tmp_path / "rules" / "short.smk").write_text("# a line\n")
    (tmp_path / "helper.py").write_text("def f():\n    return 1\n")
    assert sizes.main([str(tmp_path)]) == 1
    printed = capsys.readouterr().out
    assert f"{sizes.WORKFLOW_LIMIT + 1:5d}  {tmp_path / 'rules' / 'long.smk'}  OVER" in printed
    assert "1 over the limits" in printed and "helper.py:f" in printed
