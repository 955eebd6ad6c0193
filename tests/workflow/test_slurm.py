"""Two runs of the smoke pipeline through SLURM: a one-node cluster on this machine
(.ci/slurm-cluster.sh), the project's profile (workflow/profiles/slurm), every run, replay and
robustness test an sbatch job. The sweep is coev alone with leg 2 disabled, 2 seeds: 2 runs at
once on the node's 2 CPUs, a cancel mid-run, the summaries and the tables (not the figures).

One evolve job is cancelled (scancel) while its run is under way; the pipeline, started again with
the same command, resumes that run from its checkpoint. Every run then equals the same run made
by Snakemake locally, with the same --config and no profile, byte for byte (generations.parquet
in every number but its wall times), and so do the summaries and the tables.

Slow: 2 runs, 2 replays and 2 robustness tests as SLURM jobs, and the same locally. Skipped
where SLURM cannot run (not installed, not root): .ci/run installs it and sets
HEXAPOD_REQUIRE_SLURM=1, which turns that skip into a failure.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import socket
import subprocess
import tempfile
import time
from pathlib import Path

import pandas as pd
import pytest
from support.workflow import REPO, SLURM_PROFILE, SNAKEFILE, SNAKEMAKE, snakemake

from hexapod_ga.runfolder import atomic, layout

pytestmark = [pytest.mark.slow, pytest.mark.pipeline]
CLUSTER = REPO / ".ci" / "slurm-cluster.sh"
CANNOT_RUN = 3  # the script's exit status where this machine cannot run a cluster
# What a cluster without an accounting database needs (the profile leaves both to the site);
# the first status poll 5 s after a submission, not 40, for jobs of seconds.
SITE = (
    "--slurm-status-command",
    "squeue",
    "--slurm-no-account",
    "--slurm-init-seconds-before-status-checks",
    "5",
)
# The profile's 8 workers per run do not fit a 2-CPU node; results do not depend on workers.
# No retries: with the profile's 2, Snakemake would resubmit the cancelled job itself (and the run
# would resume all the same); with none the cancel is final, as after a job's last retry, and the
# pipeline has to be started again.
NODE = ("--set-threads", "evolve=1", "--retries", "0")
# Two runs: coev alone, leg 2 disabled, the smoke scale's 2 seeds.
SWEEP = ("scale=smoke", "conditions=[2]", "strategies=[coev]")
RUNS = 2
# The three tables: every job kind that goes to the queue (evolve, replay, robustness) and the
# summaries; not the figures, local jobs drawn from the same summaries by the same rule whatever
# the profile (the local pipelines of tests/workflow/test_pipeline.py draw them).
TARGETS = ("reports/results.tex", "reports/gaits.tex", "reports/robustness.tex")
COMMAND = (
    str(SNAKEMAKE),
    "-s",
    str(SNAKEFILE),
    "--profile",
    str(SLURM_PROFILE),
    *SITE,
    *NODE,
    "--config",
    *SWEEP,
    "--",
    *TARGETS,
)
TIMEOUT = 3600  # s, for one pipeline
SUBMITTED = re.compile(r"has been submitted with SLURM jobid (\d+) \(log: (\S+)\)\.")
RESUMED = re.compile(r"resuming from checkpoint at (\d+)/(\d+) evaluations")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def slurm_env():
    """A one-node SLURM cluster for this module; the environment its clients need.

    Its daemons are stopped afterwards, whatever the tests did.
    """
    # short: munged's socket lives inside, and a socket's path has at most 107 characters
    cluster = Path(tempfile.mkdtemp(prefix="hexapod-slurm-", dir="/tmp"))
    env = {
        **os.environ,
        "SLURM_CONF": str(cluster / "slurm.conf"),
        "SLURMCTLD_PORT": str(free_port()),
        "SLURMD_PORT": str(free_port()),
    }
    started = subprocess.run(
        ["bash", str(CLUSTER), "start", str(cluster)],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    try:
        if started.returncode == CANNOT_RUN and not os.environ.get("HEXAPOD_REQUIRE_SLURM"):
            pytest.skip(started.stderr.strip().splitlines()[-1])
        assert started.returncode == 0, started.stdout + started.stderr
        yield env
    finally:
        daemons = [int(p.read_text()) for p in cluster.glob("*.pid")]
        stopped = subprocess.run(
            ["bash", str(CLUSTER), "stop", str(cluster)],
            env=env,
            capture_output=True,
            text=True,
            timeout=120,
        )
        assert stopped.returncode == 0, stopped.stdout + stopped.stderr
        shutil.rmtree(cluster, ignore_errors=True)
        left = [pid for pid in daemons if daemon_alive(pid)]
        assert not left, f"SLURM or munge daemons still running: {left}"


def slurm(*args: str, env: dict, check: bool = True) -> str:
    """The output of a SLURM command (squeue, scancel, scontrol) on the test's cluster."""
    out = subprocess.run(args, env=env, capture_output=True, text=True, timeout=60, check=check)
    return out.stdout


def daemon_alive(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except FileNotFoundError:
        return False


def submissions(log: str) -> dict[int, Path]:
    """SLURM job id -> its SLURM log, of every job a Snakemake log says it submitted."""
    return {int(m[1]): Path(m[2]) for m in SUBMITTED.finditer(log)}


def run_of_job(slurm_log: Path) -> str | None:
    """The run folder (`out=`) an evolve job's SLURM log names, once the job has started."""
    try:
        found = re.search(r"python -m hexapod_ga \S.* out=(\S+)", slurm_log.read_text())
    except FileNotFoundError:
        return None
    return found[1] if found else None


def run_folders(workdir: Path) -> list[Path]:
    """Every run folder under data/runs, relative to the working directory."""
    return sorted(p.parent.relative_to(workdir) for p in workdir.glob("data/runs/**/manifest.json"))


def cancel_a_run_mid_way(first: subprocess.Popen, log_path: Path, workdir: Path, env: dict):
    """scancel the SLURM job of the first run seen with a checkpoint and no outputs yet.

    Returns the job id, the run folder and what SLURM says of the job. Tries another run if the
    chosen one finished before SLURM stopped it.
    """
    deadline = time.monotonic() + TIMEOUT
    tried = set()
    while time.monotonic() < deadline and first.poll() is None:
        running = {int(i) for i in slurm("squeue", "-h", "-t", "R", "-o", "%i", env=env).split()}
        for job, slurm_log in submissions(log_path.read_text()).items():
            run = run_of_job(slurm_log) if job in running and job not in tried else None
            if run is None or not (workdir / run / layout.CHECKPOINT).exists():
                continue
            tried.add(job)
            slurm("scancel", str(job), env=env, check=False)  # fails if it just ended
            for _ in range(600):  # until SLURM has ended it (SIGTERM, SIGKILL after KillWait)
                state = slurm(
                    "squeue", "-h", "-t", "all", "-j", str(job), "-o", "%T", env=env, check=False
                )
                if state.strip() in ("CANCELLED", ""):
                    break
                time.sleep(0.1)
            job_info = slurm("scontrol", "-o", "show", "job", str(job), env=env)
            if not (workdir / run / layout.BEST).exists():
                return job, Path(run), job_info
        time.sleep(0.2)
    raise AssertionError("no run could be cancelled mid-way: the pipeline ended first")


@pytest.fixture(scope="module")
def slurm_pipeline(slurm_env, tmp_path_factory):
    """The smoke pipeline through SLURM, one run's job cancelled mid-way, started again.

    Returns the working directory, both Snakemake logs, and the cancelled job's id, run folder,
    `scontrol show job` line and the run's manifest after the first pipeline.
    """
    workdir = tmp_path_factory.mktemp("slurm")
    first_log = workdir / "first.log"
    with open(first_log, "w") as log:
        first = subprocess.Popen(
            COMMAND,
            cwd=workdir,
            env={**slurm_env, "PYTHONUNBUFFERED": "1"},
            stdout=log,
            stderr=subprocess.STDOUT,
        )
        try:
            job, run, job_info = cancel_a_run_mid_way(first, first_log, workdir, slurm_env)
            first.wait(timeout=TIMEOUT)
        finally:
            if first.poll() is None:
                first.terminate()
                first.wait(timeout=120)
    cancelled_manifest = atomic.read_json(workdir / run / layout.MANIFEST)
    reported_before = (workdir / "reports" / "results.tex").exists()
    # the same command again
    again = subprocess.run(
        COMMAND, cwd=workdir, env=slurm_env, capture_output=True, text=True, timeout=TIMEOUT
    )
    (workdir / "again.log").write_text(again.stdout + again.stderr)
    assert again.returncode == 0, (again.stdout + again.stderr)[-5000:]
    return {
        "workdir": workdir,
        "first": first_log.read_text(),
        "first_returncode": first.returncode,
        "again": again.stdout + again.stderr,
        "job": job,
        "run": run,
        "job_info": job_info,
        "cancelled_manifest": cancelled_manifest,
        "reported_before": reported_before,
    }


def test_every_run_and_replay_is_an_sbatch_job_with_its_slurm_log(slurm_pipeline):
    workdir = slurm_pipeline["workdir"]
    first, again = submissions(slurm_pipeline["first"]), submissions(slurm_pipeline["again"])
    runs = run_folders(workdir)
    assert len(runs) == RUNS
    # first pipeline: every run's evolve job, and a replay and a robustness test of all but the
    # cancelled run; then the cancelled run's evolve, replay and robustness test, as new jobs
    assert len(first) == RUNS + 2 * (RUNS - 1) and len(again) == 3
    kinds = sorted(path.parent.parent.name for path in {**first, **again}.values())
    assert kinds == sorted(
        ["rule_evolve", "rule_replay", "rule_robustness"] * RUNS + ["rule_evolve"]
    )
    assert not first.keys() & again.keys()
    logs = {**first, **again}
    for job, slurm_log in logs.items():
        # written by SLURM (sbatch --output .../%j.log) under the profile's slurm-logdir
        assert slurm_log.name == f"{job}.log" and slurm_log.exists(), slurm_log
        assert slurm_log.is_relative_to(workdir / "data" / "logs" / "slurm")
    evolve_jobs = {
        job: run_of_job(path) for job, path in logs.items() if "rule_evolve" in str(path)
    }
    assert sorted(set(evolve_jobs.values())) == [str(run) for run in runs]
    assert list(evolve_jobs.values()).count(str(slurm_pipeline["run"])) == 2
    for job in [*first, *again]:
        if job != slurm_pipeline["job"]:
            assert "Finished jobid" in logs[job].read_text(), logs[job]
    print(f"SLURM job ids: first pipeline {sorted(first)}, started again {sorted(again)}")
    # the profile's resources reached SLURM: one CPU (the test's threads), evolve_mem_mb, runtime
    info = slurm_pipeline["job_info"]
    assert "JobState=CANCELLED" in info and "NumCPUs=1 " in info, info
    assert "MinMemoryNode=1.50G" in info and "TimeLimit=00:10:00" in info, info  # 1536 MB


def test_a_cancelled_run_resumes_from_its_checkpoint_when_the_pipeline_is_started_again(
    slurm_pipeline,
):
    workdir, run, job = slurm_pipeline["workdir"], slurm_pipeline["run"], slurm_pipeline["job"]
    # the first pipeline went on with the other runs, then failed on the cancelled one
    assert slurm_pipeline["first_returncode"] != 0
    assert f"SLURM-job '{job}' failed, SLURM status is: 'CANCELLED'" in slurm_pipeline["first"]
    assert not slurm_pipeline["reported_before"]  # the summary waits for every run
    assert slurm_pipeline["cancelled_manifest"]["status"] == "running"
    assert slurm_pipeline["cancelled_manifest"]["resumed"] == []
    # started again: only the cancelled run, which carried on where its checkpoint was
    manifest = atomic.read_json(workdir / run / layout.MANIFEST)
    assert manifest["status"] == "complete" and len(manifest["resumed"]) == 1
    assert not (workdir / run / layout.CHECKPOINT).exists()
    resumed = RESUMED.findall((workdir / run / "evolve.log").read_text())
    assert len(resumed) == 1, resumed
    done, total = map(int, resumed[0])
    assert 0 < done < total == manifest["evaluations"] == 1500
    assert manifest["resumed"][0]["evaluations"] == done
    print(f"run {run}: SLURM job {job} cancelled, resumed at {done}/{total} evaluations")


@pytest.fixture(scope="module")
def local_pipeline(tmp_path_factory):
    """The same sweep made by Snakemake locally: the same --config, no profile."""
    workdir = tmp_path_factory.mktemp("slurm-local")
    out = snakemake("--cores", "2", "--config", *SWEEP, "--", *TARGETS, cwd=workdir)
    assert out.returncode == 0, out.stderr[-5000:]
    return workdir


def test_results_through_slurm_equal_the_local_pipelines(slurm_pipeline, local_pipeline):
    workdir = slurm_pipeline["workdir"]
    runs = run_folders(workdir)
    assert len(runs) == RUNS and runs == run_folders(local_pipeline)
    for run in runs:
        for name in (layout.EVALUATIONS, layout.BEST, layout.ROBUSTNESS):
            assert (workdir / run / name).read_bytes() == (
                local_pipeline / run / name
            ).read_bytes(), run / name
        # every number but the run's own clocks, the seconds it says it took
        here, there = (
            pd.read_parquet(w / run / layout.GENERATIONS) for w in (workdir, local_pipeline)
        )
        assert not here["wall_time"].equals(there["wall_time"])  # two runs, really
        pd.testing.assert_frame_equal(
            here.drop(columns=list(layout.CLOCK_COLUMNS)),
            there.drop(columns=list(layout.CLOCK_COLUMNS)),
            obj=str(run),
        )
        here = json.loads((workdir / run / layout.GAIT_JSON).read_text())
        there = json.loads((local_pipeline / run / layout.GAIT_JSON).read_text())
        assert here == there, run
    for tex in TARGETS:
        assert (workdir / tex).read_bytes() == (local_pipeline / tex).read_bytes(), tex
    summaries = sorted(p.relative_to(workdir) for p in workdir.glob("data/summary/**/*.parquet"))
    assert summaries == sorted(
        p.relative_to(local_pipeline) for p in local_pipeline.glob("data/summary/**/*.parquet")
    )
    assert any(p.name == "finals.parquet" for p in summaries)
    for summary in summaries:
        assert (workdir / summary).read_bytes() == (local_pipeline / summary).read_bytes(), summary
    finals = pd.read_parquet(workdir / "data/summary/pybullet/paper/smoke/finals.parquet")
    assert len(finals) == RUNS and set(finals["strategy"]) == {"coev"}
