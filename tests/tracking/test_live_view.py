"""The live view (``viewer=live``): a run watched in rerun gives the same bytes as a run not
watched, and streams each generation's curves (those of its logs) and its best gaits; a finished
run's ``evolution.rrd`` holds the same from its logs."""

from __future__ import annotations

import itertools
import json
import os
import subprocess
import sys
from collections import defaultdict

import numpy as np
import pandas as pd
import pytest
from rerun.chunk import RrdReader
from support.commands import evolve
from support.recordings import gait_steps, lane_changes

from hexapod_ga.config import robot
from hexapod_ga.runfolder import layout
from hexapod_ga.tracking import evolution_recording, evolution_view
from hexapod_ga.tracking.evolution_recording import improvements

pytestmark = [pytest.mark.slow, pytest.mark.sim]
# decentralized: a generation is an effective generation, so the live curves are the logs' rows
RUN = ("strategy=decentralized", "scale=smoke", "sim.window=0.064", "seed=1")
FOLDER = "data/runs/pybullet/paper/smoke/decentralized/ablate-none/seed-1"
CURVES = {
    "fitness/best": "best_so_far",
    "fitness/mean": "fitness_mean",
    "fitness/max": "fitness_max",
    "fitness/min": "fitness_min",
    "spread/std": "fitness_std",
}


def scalars_by_entity(path) -> dict[str, list[tuple[int, float]]]:
    """``/evolution/...`` scalars of a recording: (evaluations, value) in order."""
    found = defaultdict(list)
    for chunk in RrdReader(path).stream().to_chunks():
        if chunk.is_static or not chunk.entity_path.startswith("/evolution/"):
            continue
        columns = chunk.to_record_batch().to_pydict()
        if "Scalars:scalars" not in columns:
            continue
        for step, value in zip(columns["evaluations"], columns["Scalars:scalars"], strict=True):
            found[chunk.entity_path].append((int(step), float(value[0])))
    return {entity: sorted(rows) for entity, rows in found.items()}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """The same run, plain and live (rerun's stream saved to a file, rerun's own test hook,
    in place of a viewer)."""
    plain, live = tmp_path_factory.mktemp("plain"), tmp_path_factory.mktemp("live")
    evolve(*RUN, cwd=plain)
    stream = live / "stream.rrd"
    env = os.environ | {"_RERUN_TEST_FORCE_SAVE": str(stream)}
    evolve(*RUN, "viewer=live", cwd=live, env=env)
    return plain / FOLDER, live / FOLDER, stream


def test_a_live_runs_results_are_the_bytes_of_a_plain_run(runs):
    plain, live, _ = runs
    for name in (layout.EVALUATIONS, layout.BEST):
        assert (live / name).read_bytes() == (plain / name).read_bytes(), name
    clocks = list(layout.CLOCK_COLUMNS)
    pd.testing.assert_frame_equal(
        pd.read_parquet(live / layout.GENERATIONS).drop(columns=clocks),
        pd.read_parquet(plain / layout.GENERATIONS).drop(columns=clocks),
    )
    manifests = [json.loads((f / layout.MANIFEST).read_text()) for f in (plain, live)]
    assert "viewer" not in manifests[0]["config"] and manifests[1]["config"]["viewer"] == "live"
    assert {k: v for k, v in manifests[1]["config"].items() if k not in ("viewer", "out")} == {
        k: v for k, v in manifests[0]["config"].items() if k != "out"
    }


def test_the_live_stream_holds_each_generations_curves_and_the_best_gaits(runs):
    plain, _, stream = runs
    generations = pd.read_parquet(plain / layout.GENERATIONS)
    found = scalars_by_entity(stream)
    steps = generations["evaluations"].tolist()
    for entity, column in CURVES.items():
        assert found[f"/evolution/{entity}"] == list(
            zip(steps, generations[column], strict=True)
        ), entity
    cpu = [value for _, value in found["/evolution/cost/cpu_time"]]
    assert len(cpu) == len(steps) and cpu == sorted(cpu) and cpu[-1] > 0
    # a best gait drawn at the end of each generation that raised the best
    best = generations["best_so_far"].to_numpy()
    raised = np.flatnonzero(np.diff(np.concatenate([[-np.inf], best])) > 0)
    assert gait_steps(stream) == set(generations["evaluations"].to_numpy()[raised])


def test_a_finished_runs_evolution_recording_holds_the_same(runs):
    plain, _, _ = runs
    out = subprocess.run(
        [sys.executable, "-m", "hexapod_ga", "runs", "--evolution", str(plain)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert out.returncode == 0, out.stderr
    recording = plain / layout.EVOLUTION
    assert f"wrote {recording}" in out.stdout
    generations = pd.read_parquet(plain / layout.GENERATIONS)
    found = scalars_by_entity(recording)
    steps = generations["evaluations"].tolist()
    for entity, column in {**CURVES, "cost/cpu_time": "cpu_time"}.items():
        assert found[f"/evolution/{entity}"] == list(
            zip(steps, generations[column], strict=True)
        ), entity
    evaluations = pd.read_parquet(plain / layout.EVALUATIONS)
    assert gait_steps(recording) == set(improvements(evaluations)["shown_at"])


def test_the_evolution_of_a_run_not_finished_is_refused_in_one_line(tmp_path):
    out = subprocess.run(
        [sys.executable, "-m", "hexapod_ga", "runs", "--evolution", str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 2
    assert out.stderr == (
        f"hexapod-ga runs: error: --evolution={tmp_path} is not allowed: a finished run's "
        "folder; it is empty\n"
    )


def test_the_footfall_lanes_are_a_diagram_on_sim_time_and_say_so(runs):
    """Each best gait's footfall states fall on the one evaluation that found it, and along
    ``sim_time`` one gait after another: the view's name sends the reader to ``sim_time``."""
    plain, _, _ = runs
    recording = evolution_recording.write_evolution(plain)
    spans = [
        (min(times), max(times))
        for _, changes in sorted(lane_changes(recording, "/footfall/leg0_RP").items())
        for times in [[time for time, _ in changes]]
    ]
    assert len(spans) == len(gait_steps(recording)) > 1
    assert all(end < start for (_, end), (start, _) in itertools.pairwise(spans))  # in turn
    layout = evolution_view.evolution_blueprint("t", robot.SIX_LEGS)
    (lanes,) = [
        view for view in layout.root_container.contents[0].contents if view.origin == "/footfall"
    ]
    assert "on timeline 'sim_time'" in str(lanes.name)
