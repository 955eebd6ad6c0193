"""A pipeline interrupted like a user's Ctrl-C and started again with the same command: its
complete runs are kept, its half-done ones resume from their checkpoints, and it ends with the
runs and the table of the uninterrupted smoke pipeline (``smoke_pipeline``).

Slow: 6 runs of ``python -m hexapod_ga`` through Snakemake, some of them twice.
"""

from __future__ import annotations

import base64
import binascii
import json
import os
import shutil
import signal
import subprocess
import time
from pathlib import Path

import pandas as pd
import pytest
from support.pipeline import TIMEOUT, run_folders, summary_dir
from support.workflow import SNAKEFILE, SNAKEMAKE, SWEEP_STRATEGIES

from hexapod_ga.report.summaries import aggregate
from hexapod_ga.report.tables import table
from hexapod_ga.runfolder import atomic, layout

pytestmark = [pytest.mark.slow, pytest.mark.pipeline]
# The interrupted pipeline: one fitness (the default, the paper's) and one condition (leg 2
# disabled), 6 runs: enough to stop it with runs complete, runs half done and runs not started.
# Its target is the results table: what is under test is how the runs resume, and the table
# drawn from them (the replays, tests and figures of runs are the smoke pipeline's to check).
INTERRUPTED_RUNS = len(SWEEP_STRATEGIES) * 2
COMMAND = ("--cores", "2", "--config", "scale=smoke", "conditions=[2]", "--", "reports/results.tex")


def incomplete_outputs(workdir: Path) -> set[str]:
    """Outputs Snakemake has marked incomplete (their jobs started and did not finish)."""
    marks = workdir / ".snakemake" / "incomplete"
    try:
        names = [p.name for p in marks.iterdir()]
    except FileNotFoundError:  # not made yet, or removed while we looked
        return set()
    outputs = set()
    for name in names:
        try:
            # Snakemake names a marker by the URL-safe base64 of the output's path
            outputs.add(base64.urlsafe_b64decode(name.encode()).decode())
        except (binascii.Error, UnicodeDecodeError, ValueError):  # no marker of an output
            continue
    return outputs


def complete_and_half_done_runs(workdir: Path) -> tuple[list[Path], list[Path]]:
    """Runs complete (and known to Snakemake as such), and runs that hold a checkpoint."""
    unfinished = incomplete_outputs(workdir)
    complete, half_done = [], []
    for run in run_folders(workdir):
        best = run.relative_to(workdir) / layout.BEST
        try:
            status = atomic.read_json(run / layout.MANIFEST).get("status")
        except (OSError, json.JSONDecodeError):
            continue
        if status == "complete" and (run / layout.BEST).exists() and str(best) not in unfinished:
            complete.append(run)
        elif (run / layout.CHECKPOINT).exists():
            half_done.append(run)
    return complete, half_done


def writing_outputs(workdir: Path) -> bool:
    """Whether a run is between writing its first declared output and Snakemake recording its
    job done: a Ctrl-C then leaves outputs Snakemake calls incomplete, the rare case the
    profile's ``rerun-incomplete`` is for (docs/pipeline.md), not the case under test."""
    unfinished = incomplete_outputs(workdir)
    return any(
        (workdir / output).exists()
        for output in unfinished
        if Path(output).name in layout.RUN_FILES.values()
    )


def _default_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def interrupt(command: list[str], workdir: Path) -> bool:
    """Start the pipeline in ``workdir`` and send it a Ctrl-C once two runs are complete and one
    is half done while no run writes its outputs. Whether the Ctrl-C landed so: a loaded machine
    can hold this process between its look and its signal while a run writes its outputs."""
    with open(workdir / "first.log", "w") as log:
        first = subprocess.Popen(
            command,
            cwd=workdir,
            stdout=log,
            stderr=subprocess.STDOUT,
            start_new_session=True,
            # Ctrl-C must reach it as it reaches a user's Snakemake, even when these tests run
            # in a background job of a non-interactive shell, which starts with SIGINT ignored
            preexec_fn=_default_sigint,
        )
        try:
            deadline = time.monotonic() + TIMEOUT
            while time.monotonic() < deadline and first.poll() is None:
                complete, half_done = complete_and_half_done_runs(workdir)
                if len(complete) >= 2 and half_done and not writing_outputs(workdir):
                    break
                time.sleep(0.05)
            assert first.poll() is None, "the pipeline ended before it could be interrupted"
            os.killpg(first.pid, signal.SIGINT)  # Ctrl-C: Snakemake and the runs it started
            first.wait(timeout=300)
        finally:
            if first.poll() is None:  # the test failed: leave no pipeline running behind it
                os.killpg(first.pid, signal.SIGKILL)
                first.wait()
    return not writing_outputs(workdir)


def test_interrupted_pipeline_keeps_complete_runs_resumes_the_rest_and_ends_the_same(
    smoke_pipeline, tmp_path
):
    command = [str(SNAKEMAKE), "-s", str(SNAKEFILE), *COMMAND]
    for _ in range(3):  # a Ctrl-C that landed while a run wrote its outputs is not the case here
        if interrupt(command, tmp_path):
            break
        for leftover in tmp_path.iterdir():
            shutil.rmtree(leftover) if leftover.is_dir() else leftover.unlink()
    else:
        pytest.fail("each of 3 Ctrl-Cs landed while a run wrote its outputs")
    complete, half_done = complete_and_half_done_runs(tmp_path)
    assert len(complete) >= 2 and half_done
    before = {
        run: (
            atomic.read_json(run / layout.MANIFEST)["started"],
            (run / layout.EVALUATIONS).stat().st_mtime_ns,
        )
        for run in complete
    }
    # the same command again: no unlocking, no extra flags
    again = subprocess.run(command, cwd=tmp_path, capture_output=True, text=True, timeout=TIMEOUT)
    assert again.returncode == 0, again.stderr[-5000:]
    for run, (started, mtime) in before.items():
        assert atomic.read_json(run / layout.MANIFEST)["started"] == started, f"{run} redone"
        assert (run / layout.EVALUATIONS).stat().st_mtime_ns == mtime, f"{run} rewritten"
    resumed = 0
    for run in half_done:
        manifest = atomic.read_json(run / layout.MANIFEST)
        assert manifest["status"] == "complete" and not (run / layout.CHECKPOINT).exists()
        resumed += bool(manifest["resumed"])
    assert resumed >= 1  # at least one run carried on from its checkpoint
    for run in run_folders(tmp_path):
        reference = smoke_pipeline / run.relative_to(tmp_path)
        assert (run / layout.EVALUATIONS).read_bytes() == (
            reference / layout.EVALUATIONS
        ).read_bytes(), run
    assert len(run_folders(tmp_path)) == INTERRUPTED_RUNS
    # the table equals the one a summary of the uninterrupted pipeline's same runs gives (that
    # pipeline ran more: both fitnesses)
    reference = tmp_path / "expected"
    aggregate.main(
        [
            *("--engine", "pybullet", "--fitness", "paper", "--scale", "smoke"),
            *("--curves", str(reference / "curves.parquet")),
            *("--finals", str(reference / "finals.parquet")),
            *("--meta", str(reference / "meta.json")),
            *(str(smoke_pipeline / run.relative_to(tmp_path)) for run in run_folders(tmp_path)),
        ]
    )
    expected_tex = reference / "results.tex"
    table.main(
        [
            *("--curves", str(reference / "curves.parquet")),
            *("--finals", str(reference / "finals.parquet")),
            *("--meta", str(reference / "meta.json")),
            *("--out", str(expected_tex)),
        ]
    )
    tex = (tmp_path / "reports" / "results.tex").read_bytes()
    assert tex == expected_tex.read_bytes()
    finals = pd.read_parquet(summary_dir(tmp_path, "pybullet", "paper") / "finals.parquet")
    expected = pd.read_parquet(reference / "finals.parquet")
    pd.testing.assert_frame_equal(
        finals.drop(columns="run"),
        expected.drop(columns="run"),
    )
    shutil.rmtree(tmp_path / "data" / "runs")  # the runs' parquets: free the disk early
