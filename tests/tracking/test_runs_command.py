"""``hexapod-ga`` as one command family: ``runs`` is the catalog, anything else the run's command
as it was; its output cut short by a closed pipe ends quietly; a mistake is one line."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest
from support.catalog_folders import make_folders

from hexapod_ga.config import robot

DOCS_RESULTS = robot.REPO_ROOT / "docs" / "results"


def hexapod_ga(*args: str, cwd=robot.REPO_ROOT) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "hexapod_ga", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=300,
    )


@pytest.mark.parametrize("args", [["--help"], ["runs", "docs/results"]], ids=["help", "runs"])
def test_output_cut_short_by_a_closed_pipe_ends_quietly(args):
    # `hexapod-ga runs | head -3`, its reader gone before the first write: a pipe whose reading
    # end is closed before the command starts, so that every write fails (a pipe still read
    # takes 64 KiB, the whole catalog of docs/results, and never fails)
    read_end, write_end = os.pipe()
    os.close(read_end)
    try:
        proc = subprocess.run(
            [sys.executable, "-m", "hexapod_ga", *args],
            cwd=robot.REPO_ROOT,
            stdout=write_end,
            stderr=subprocess.PIPE,
            timeout=120,
        )
    finally:
        os.close(write_end)
    assert proc.returncode == 1
    assert proc.stderr.decode() == ""


def test_the_help_page_lists_the_command_family():
    page = hexapod_ga("--help")
    assert page.returncode == 0, page.stderr
    assert "hexapod-ga runs [FOLDER]" in page.stdout
    assert "viewer=none    none, live" in page.stdout
    runs = hexapod_ga("runs", "--help")
    assert runs.returncode == 0 and runs.stdout.startswith("usage: hexapod-ga runs [-h]")
    for option in ("--where", "--state", "--sort", "--format", "--sweep", "--to-mlflow"):
        assert option in runs.stdout
    assert "``" not in runs.stdout and ":mod:" not in runs.stdout  # the docstring, as text


@pytest.mark.parametrize(
    ("args", "line"),
    [
        (["runs", "no/such/folder"], "FOLDER=no/such/folder is not allowed: a folder of run"),
        (["runs", "--format", "xml"], "--format=xml is not allowed: one of table, csv, json"),
        (["runs", "--where", "colour"], "--where=colour is not allowed: KEY=VALUE with KEY"),
        (["runs", "--config", "scale=smoke"], "--config=scale=smoke is not allowed: a sweep's"),
    ],
)
def test_a_mistake_is_one_line_naming_it(args, line, tmp_path):
    out = hexapod_ga(*args, cwd=tmp_path)
    assert out.returncode == 2 and out.stdout == ""
    assert out.stderr.startswith(f"hexapod-ga runs: error: {line}"), out.stderr
    assert len(out.stderr.splitlines()) == 1


def test_the_committed_studies_are_listed_from_their_pieces_summaries():
    out = hexapod_ga("runs", "docs/results", "--format", "json")
    assert out.returncode == 0, out.stderr
    rows = json.loads(out.stdout)
    listed = 0
    for meta in DOCS_RESULTS.rglob("meta.json"):
        study = meta.parents[next(i for i, p in enumerate(meta.parents) if p.name == "data")]
        joined = "pieces" not in meta.parts and (study.parent / "pieces").is_dir()
        if not joined:
            listed += len(json.loads(meta.read_text())["runs"])
    assert len(rows) == listed > 100
    assert {row["state"] for row in rows} == {"finished"}
    assert all(row["commit"] and row["best_fitness"] is not None for row in rows)
    assert len({row["path"] for row in rows}) == len(rows)  # no run twice
    pieces = [row for row in rows if "/budget/pieces/seeds-0/" in row["path"]]
    assert sorted(row["strategy"] for row in pieces) == ["centralized", "coev", "decentralized"]
    assert {row["evaluations"] for row in pieces} == {15000}


def test_a_sweeps_planned_runs_are_counted_by_state(tmp_path):
    make_folders(tmp_path, {"finished": 1, "stopped": 1})  # seeds 0 and 1 of two strategies
    out = hexapod_ga(
        "runs",
        str(tmp_path),
        "--sweep",
        "--config",
        "scale=smoke",
        "seeds=[0,1]",
        "conditions=[none]",
        "strategies=[decentralized,coev]",
        cwd=tmp_path,
    )
    assert out.returncode == 0, out.stderr
    summary = out.stdout[out.stdout.index("\n\n") + 2 :].splitlines()
    assert [line.split()[:2] for line in summary] == [
        ["finished", "1"],
        ["stopped", "1"],
        ["empty", "2"],
        ["all", "4"],
    ]
    assert summary[-1].endswith("4 planned runs")
