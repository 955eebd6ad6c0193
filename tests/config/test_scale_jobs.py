"""What a scale's jobs ask for (hexapod_ga.config.sweep.scale_jobs): workflow/scales/<scale>.yaml,
read by the workflow only, with defaults for a scale that has no file; a mistake in a file is one
line naming the key, the value and the file."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from hexapod_ga.config import choices, robot
from hexapod_ga.config.sweep import scale_jobs
from hexapod_ga.config.usage import UsageError


def write(root, scale, text):
    folder = root / scale_jobs.FOLDER
    folder.mkdir(parents=True, exist_ok=True)
    (folder / f"{scale}.yaml").write_text(text)


def test_a_scale_without_a_file_asks_for_the_defaults(tmp_path):
    jobs = scale_jobs.read_scale_jobs(tmp_path, "tiny")
    assert jobs == scale_jobs.ScaleJobs()
    assert jobs.runtime("pybullet", threads=1, attempt=1) == 60
    assert jobs.runtime("mujoco", threads=8, attempt=2) == 2 * 10  # at least 10 minutes a job
    assert jobs.memory(threads=1, attempt=1) == 1024 + 512
    assert jobs.anchors_option() == ""


def test_a_file_gives_what_it_names_and_the_defaults_the_rest(tmp_path):
    write(tmp_path, "big", "core_minutes:\n  pybullet: 600\nmem_mb:\n  per_worker: 1000\n")
    jobs = scale_jobs.read_scale_jobs(tmp_path, "big")
    assert dict(jobs.core_minutes) == {"pybullet": 600, "mujoco": 60}
    assert dict(jobs.mem_mb) == {"run": 1024, "per_worker": 1000}
    assert jobs.runtime("pybullet", threads=8, attempt=1) == 75
    assert jobs.memory(threads=8, attempt=3) == 3 * (1024 + 8000)


def test_every_scale_of_conf_has_a_file_that_reads():
    for scale in choices.SCALES:
        assert (robot.REPO_ROOT / scale_jobs.FOLDER / f"{scale}.yaml").is_file(), scale
        scale_jobs.read_scale_jobs(robot.REPO_ROOT, scale)


def test_the_paper_scales_jobs_ask_what_a_cluster_needs():
    files = scale_jobs.ScaleJobFiles(robot.REPO_ROOT)
    run = SimpleNamespace(engine="pybullet", scale="paper")
    # 2 x 21 core-hours over 8 threads; memory grows with the workers; a retry asks for more
    assert files.evolve_runtime(run, threads=8, attempt=1) == 315
    assert files.evolve_mem_mb(run, threads=8, attempt=1) == 5120
    assert files.evolve_runtime(run, threads=8, attempt=2) == 630
    assert files.evolve_runtime(SimpleNamespace(engine="mujoco", scale="smoke"), 1, 1) == 10
    assert files.of("budget").anchors_option() == "--anchors 1500 5000"
    assert files.of("demo").anchors_option() == ""


@pytest.mark.parametrize(
    ("text", "line"),
    [
        (
            "runtime: 30\n",
            "runtime=30 is not allowed: one of the keys core_minutes, mem_mb, findings_anchors "
            "(workflow/scales/bad.yaml)",
        ),
        (
            "core_minutes:\n  bullet: 30\n",
            "core_minutes.bullet=30 is not allowed: one of pybullet, mujoco "
            "(workflow/scales/bad.yaml)",
        ),
        (
            "core_minutes:\n  pybullet: half an hour\n",
            "core_minutes.pybullet=half an hour is not allowed: an integer >= 1 "
            "(workflow/scales/bad.yaml)",
        ),
        (
            "core_minutes: 30\n",
            "core_minutes=30 is not allowed: a mapping of pybullet or mujoco to an integer "
            "(workflow/scales/bad.yaml)",
        ),
        (
            "mem_mb:\n  run: 0\n",
            "mem_mb.run=0 is not allowed: an integer >= 1 (workflow/scales/bad.yaml)",
        ),
        (
            "findings_anchors: [1500, many]\n",
            "findings_anchors=[1500,many] is not allowed: a list of evaluation counts >= 1 "
            "(workflow/scales/bad.yaml)",
        ),
        (
            "- 30\n",
            "workflow/scales/bad.yaml=[30] is not allowed: a mapping of some of core_minutes, "
            "mem_mb, findings_anchors",
        ),
    ],
)
def test_a_mistake_in_a_scales_file_is_one_line_naming_the_key_and_the_file(tmp_path, text, line):
    write(tmp_path, "bad", text)
    with pytest.raises(UsageError) as refused:
        scale_jobs.read_scale_jobs(tmp_path, "bad")
    assert str(refused.value) == line
