"""Replaying a run's best gait (hexapod_ga.replay.best_gait) and its rerun recording
(.recording)."""

from __future__ import annotations

import shutil
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np
import pandas as pd
import pybullet as p
import pytest
import rerun as rr
from rerun.chunk import RrdReader
from scipy.spatial.transform import Rotation
from support import fabricate

from hexapod_ga.config import robot
from hexapod_ga.config.settings import Engine
from hexapod_ga.evaluate import gait_evaluator
from hexapod_ga.evaluate.gait_evaluator import GaitEvaluator
from hexapod_ga.replay import best_gait, recording, viewer_layout
from hexapod_ga.runfolder import atomic, layout
from hexapod_ga.sim.simulator import MotorPlan

pytestmark = [pytest.mark.slow, pytest.mark.sim]
RERUN = Path(sys.executable).with_name("rerun")


@pytest.fixture(scope="session")
def smoke_run(tmp_path_factory) -> Path:
    """A real smoke run: decentralized, 300 evaluations (6 generations) of the smoke window."""
    out = tmp_path_factory.mktemp("smoke") / "run"
    subprocess.run(
        [
            sys.executable,
            "-m",
            "hexapod_ga",
            "strategy=decentralized",
            "scale=smoke",
            "budget=300",
            "progress=false",
            f"out={out}",
        ],
        check=True,
        capture_output=True,
        text=True,
        timeout=300,
    )
    return out


@pytest.fixture(scope="session")
def replayed(smoke_run) -> tuple[Path, subprocess.CompletedProcess]:
    result = subprocess.run(
        [sys.executable, "-m", "hexapod_ga.replay", str(smoke_run)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    return smoke_run, result


def load_entities(path: Path) -> dict[str, pd.DataFrame]:
    """Every entity of a recording: its temporal rows (sorted by time) and, as ``static:...``,
    its static rows."""
    parts: dict[str, list[pd.DataFrame]] = defaultdict(list)
    for chunk in RrdReader(path).stream().to_chunks():
        key = ("static:" if chunk.is_static else "") + chunk.entity_path
        parts[key].append(pd.DataFrame(chunk.to_record_batch().to_pydict()))  # any arrow type
    out = {}
    for key, frames in parts.items():
        frame = pd.concat(frames, ignore_index=True)
        index = [c for c in ("sim_time", "generation") if c in frame]
        out[key] = frame.sort_values(index).reset_index(drop=True) if index else frame
    return out


@pytest.fixture(scope="session")
def entities(replayed) -> dict[str, pd.DataFrame]:
    run, _ = replayed
    return load_entities(run / best_gait.RECORDING)


def scalars(frame: pd.DataFrame) -> np.ndarray:
    return np.array([v[0] for v in frame["Scalars:scalars"]])


# -- the replay -------------------------------------------------------------------------------
def test_replay_reproduces_the_logged_best_fitness_bit_for_bit(replayed):
    run, result = replayed
    assert result.returncode == 0, result.stderr
    assert "replayed fitness matches the logged best bit for bit" in result.stdout
    best = atomic.read_json(run / layout.BEST)
    gait = atomic.read_json(run / best_gait.GAIT_JSON)
    assert gait["fitness"] == best["fitness"]  # JSON round-trips floats exactly
    assert np.float64(gait["fitness"]).tobytes() == np.float64(best["fitness"]).tobytes()
    assert gait["fitness_matches"] is True
    assert gait["run"] == {
        "engine": "pybullet",
        "fitness_name": "paper",
        "scale": "smoke",
        "strategy": "decentralized",
        "ablate": "none",
        "seed": 0,
    }
    for name in (
        best_gait.RECORDING,
        best_gait.GAIT_JSON,
        best_gait.GAIT_PARQUET,
        best_gait.CONTACTS,
    ):
        assert (run / name).is_file() and str(run / name) in result.stdout


def test_replay_writes_the_contacts_and_the_gait_measures(replayed):
    run, _ = replayed
    manifest = atomic.read_json(run / layout.MANIFEST)
    sim = manifest["config"]["sim"]
    steps = int(round(sim["window"] / sim["control_step"]))
    contacts = pd.read_parquet(run / best_gait.CONTACTS)
    assert list(contacts.columns) == ["step", "time", *robot.mantis().leg_names]
    assert len(contacts) == steps
    np.testing.assert_allclose(contacts["time"], (np.arange(steps) + 1) * sim["control_step"])
    assert all(contacts[leg].dtype == bool for leg in robot.mantis().leg_names)
    gait = pd.read_parquet(run / best_gait.GAIT_PARQUET)
    assert len(gait) == 1 and gait.loc[0, "steps"] == steps
    np.testing.assert_allclose(
        [gait.loc[0, f"duty_factor_{leg}"] for leg in robot.mantis().leg_names],
        contacts[list(robot.mantis().leg_names)].mean().to_numpy(),
    )


class SimulatorOpened(Exception):
    """Raised by a stand-in for hexapod_ga.sim.open_simulator, with the settings it got."""


@pytest.mark.parametrize("engine", ["mujoco", "pybullet", None])
def test_replay_simulates_with_the_runs_own_engine(tmp_path, monkeypatch, engine):
    """The replay rebuilds the settings from the run's manifest, the engine among them; a
    manifest from before runs named their engine (None) is PyBullet's."""
    run = fabricate.fabricate_run(
        tmp_path / "run", "coev", "2", 0, budget=600, engine=engine or "pybullet"
    )
    if engine is None:
        manifest = atomic.read_json(run / layout.MANIFEST)
        del manifest["config"]["sim"]["engine"]
        atomic.atomic_write_json(run / layout.MANIFEST, manifest)

    def open_simulator(sim, mantis=None, urdf_path=None):
        raise SimulatorOpened(sim)

    monkeypatch.setattr(gait_evaluator, "open_simulator", open_simulator)
    with pytest.raises(SimulatorOpened) as opened:
        best_gait.replay(run)
    sim = opened.value.args[0]
    assert sim.engine == Engine(engine or "pybullet")
    assert sim.window == atomic.read_json(run / layout.MANIFEST)["config"]["sim"]["window"]


def test_a_replay_that_does_not_match_fails_and_writes_nothing(smoke_run, tmp_path, capsys):
    run = tmp_path / "run"
    shutil.copytree(
        smoke_run, run, ignore=shutil.ignore_patterns("best.rrd", "gait.*", "contacts.*")
    )
    best = atomic.read_json(run / layout.BEST)
    best["fitness"] = float(np.nextafter(best["fitness"], np.inf))  # one ulp off
    atomic.atomic_write_json(run / layout.BEST, best)
    assert best_gait.main([str(run)]) == 1
    assert "differs from best.json" in capsys.readouterr().err
    assert not (run / best_gait.RECORDING).exists() and not (run / best_gait.CONTACTS).exists()
    assert best_gait.main([str(run), "--no-check"]) == 0
    assert (run / best_gait.RECORDING).is_file()
    assert atomic.read_json(run / best_gait.GAIT_JSON)["fitness_matches"] is False


def test_replay_of_a_folder_without_a_run_says_what_is_missing(tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_:
        best_gait.main([str(tmp_path)])
    assert exit_.value.code == 2
    assert capsys.readouterr().err == (
        f"hexapod_ga.replay: error: RUN_DIR={tmp_path} is not allowed: a complete run folder "
        "(it has no manifest.json)\n"
    )


# -- the recording ----------------------------------------------------------------------------
def test_rerun_verifies_the_recording(replayed):
    run, _ = replayed
    out = subprocess.run(
        [str(RERUN), "rrd", "verify", str(run / best_gait.RECORDING)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 0, out.stdout + out.stderr
    assert "verified without error" in out.stdout + out.stderr


def test_recording_holds_the_robot_joints_contacts_fitness_and_a_blueprint(replayed, entities):
    run, _ = replayed
    reader = RrdReader(run / best_gait.RECORDING)
    assert len(reader.recordings()) == 1 and len(reader.blueprints()) == 1
    contacts = pd.read_parquet(run / best_gait.CONTACTS)
    steps = len(contacts)
    # the robot: every URDF link drawn, every moving joint animated per step
    tree = rr.urdf.UrdfTree.from_file_path(robot.mantis().urdf_path)
    links = [tree.root_link().name] + [j.child_link for j in tree.joints()]
    for link in links:
        assert any(k.startswith(f"static:/mantis/visual_geometries/{link}/") for k in entities), (
            link
        )
    for joint in tree.joints():
        if joint.joint_type != "fixed":
            assert len(entities[f"/transforms/{joint.name}"]) == steps
    assert len(entities["/transforms/body"]) == steps
    # joint angles: commanded and measured, one row per control step
    for leg in range(robot.mantis().legs):
        for joint in range(robot.N_JOINTS_PER_LEG):
            for kind in ("commanded", "measured"):
                frame = entities["/" + recording.joint_entity(leg, joint, kind)]
                assert len(frame) == steps
                np.testing.assert_allclose(
                    frame["sim_time"].dt.total_seconds(), contacts["time"], atol=1e-9
                )
    # foot contacts, as 0/1 and as footfall states, equal contacts.parquet
    for leg, name in enumerate(robot.mantis().leg_names):
        np.testing.assert_array_equal(scalars(entities[f"/contacts/{name}"]), contacts[name])
        states = entities["/" + recording.footfall_entity(leg)]
        changes = np.flatnonzero(np.diff(contacts[name].to_numpy().astype(int))) + 1
        assert len(states) == 1 + len(changes)
        assert states["StateChange:state"].iloc[0][0] == (
            "stance" if contacts[name][0] else "swing"
        )
    # the fitness curve, on the generation timeline
    generations = pd.read_parquet(run / layout.GENERATIONS)
    for entity, column in (("mean", "fitness_mean"), ("max", "fitness_max")):
        frame = entities[f"/fitness/{entity}"]
        assert frame["generation"].tolist() == generations["effective_generation"].tolist()
        np.testing.assert_allclose(scalars(frame), generations[column])
    # the path on the ground starts where the fitness is measured from
    path = np.asarray(entities["static:/world/path"]["LineStrips3D:strips"][0][0])
    assert len(path) == steps + 1 and np.all(path[:, 2] == 0)


def test_logged_link_transforms_equal_pybullet_link_poses(smoke_run, entities):
    """Chain the recording's transforms (world -> body -> ... -> link) at every step and compare
    with the link frames PyBullet computes after that step (forward kinematics of its state)."""
    from hexapod_ga.evaluate.gait_evaluator import evaluation_settings
    from hexapod_ga.evolve.compose import run_config_from_dict

    manifest = atomic.read_json(smoke_run / layout.MANIFEST)
    settings = evaluation_settings(run_config_from_dict(manifest["config"]))
    genome = np.asarray(atomic.read_json(smoke_run / layout.BEST)["genome"])

    edges = {}  # child frame -> (parent frame, translations (W or 1, 3), rotations)
    for key, frame in entities.items():
        if "Transform3D:child_frame" not in frame:
            continue
        for child in {c[0] for c in frame["Transform3D:child_frame"]}:
            rows = frame[[c[0] == child for c in frame["Transform3D:child_frame"]]]
            if key.startswith("static:") and child in edges:
                continue  # a temporal transform overrides the URDF's static one
            edges[child] = (
                rows["Transform3D:parent_frame"].iloc[0][0],
                np.array([t[0] for t in rows["Transform3D:translation"]], dtype=float),
                Rotation.from_quat(np.array([q[0] for q in rows["Transform3D:quaternion"]])),
            )

    def world_pose(link: str, step: int) -> tuple[np.ndarray, Rotation]:
        position, rotation = np.zeros(3), Rotation.identity()
        while link != recording.WORLD_FRAME:
            parent, t, r = edges[link]
            k = step if len(t) > 1 else 0
            position = t[k] + r[k].apply(position)
            rotation = r[k] * rotation
            link = parent
        return position, rotation

    with GaitEvaluator(settings) as evaluator:
        sim = evaluator.simulator
        plan = evaluator.plan(genome)
        steps = settings.window_steps
        links = list(sim.link_names)
        for step in range(steps):  # the state after window step `step`: a plan cut there
            cut = plan.settle_steps + step + 1
            sim.run(MotorPlan(plan.targets[:cut], plan.max_torque, plan.settle_steps))
            states = p.getLinkStates(
                sim.robot,
                list(range(len(links))),
                computeForwardKinematics=1,
                physicsClientId=sim.client,
            )
            body_position, body_orientation = sim.base_frame()
            frames = [("body", body_position, body_orientation)] + [
                (name, np.array(s[4]), np.array(s[5]))
                for name, s in zip(links, states, strict=True)
            ]
            for name, position, orientation in frames:
                logged_position, logged_rotation = world_pose(name, step)
                # float32 in the recording: ~1e-6 relative, composed over four joints
                np.testing.assert_allclose(logged_position, position, atol=2e-5, err_msg=name)
                angle = (logged_rotation.inv() * Rotation.from_quat(orientation)).magnitude()
                assert angle < 1e-5, (name, step, angle)


def test_traces_link_poses_are_the_poses_after_each_step(smoke_run):
    from hexapod_ga.evaluate.gait_evaluator import evaluation_settings
    from hexapod_ga.evolve.compose import run_config_from_dict

    manifest = atomic.read_json(smoke_run / layout.MANIFEST)
    settings = evaluation_settings(run_config_from_dict(manifest["config"]))
    genome = np.asarray(atomic.read_json(smoke_run / layout.BEST)["genome"])
    with GaitEvaluator(settings) as evaluator:
        _, rollout = evaluator.rollout(genome, record=True)
        sim = evaluator.simulator
        states = p.getLinkStates(
            sim.robot,
            list(range(len(sim.link_names))),
            computeForwardKinematics=1,
            physicsClientId=sim.client,
        )
    last = np.array([s[4] for s in states])
    np.testing.assert_allclose(rollout.traces.link_position[-1], last, atol=1e-9)


def test_recordings_made_in_parallel_use_streams_of_their_own(smoke_run, tmp_path):
    """Two threads record at once: each file holds its own recording, complete; rerun's global
    and thread-local recordings stay unset."""
    from concurrent.futures import ThreadPoolExecutor

    result = best_gait.replay(smoke_run)

    def write(i: int) -> Path:
        info = viewer_layout.RecordingInfo(title=f"gait {i}", fitness=result.fitness, disabled=i)
        return recording.write_recording(
            tmp_path / f"{i}.rrd", result.rollout, info, recording_id=f"gait-{i}"
        )

    with ThreadPoolExecutor(2) as pool:
        paths = list(pool.map(write, range(2)))
    for i, path in enumerate(paths):
        (store,) = RrdReader(path).recordings()
        assert store.recording_id == f"gait-{i}"
        entities = load_entities(path)
        assert len(entities["/transforms/body"]) == settings_steps(smoke_run)
    assert rr.get_global_data_recording() is None
    assert rr.get_thread_local_data_recording() is None


def settings_steps(run: Path) -> int:
    sim = atomic.read_json(run / layout.MANIFEST)["config"]["sim"]
    return int(round(sim["window"] / sim["control_step"]))


def test_a_leg_that_is_out_stands_in_a_footfall_state_of_its_own(smoke_run, tmp_path):
    """A disabled or failed leg's stance is ``disabled: stance`` / ``failed: stance``, the other
    legs' ``stance``; each lane's configuration is the same whichever leg is out, so that a
    recording of gaits with the leg working and failed (an evolution's) labels them all."""
    result = best_gait.replay(smoke_run)
    contacts = np.asarray(result.rollout.traces.foot_contact, dtype=bool)
    intact = viewer_layout.RecordingInfo(title="intact", fitness=result.fitness)
    out = viewer_layout.RecordingInfo(title="out", fitness=result.fitness, disabled=2, failed=4)
    paths = [
        recording.write_recording(tmp_path / f"{info.title}.rrd", result.rollout, info)
        for info in (intact, out)
    ]
    entities = [load_entities(path) for path in paths]
    for leg, word in ((0, ""), (2, "disabled"), (4, "failed")):
        entity = "/" + recording.footfall_entity(leg)
        states = [state[0] for state in entities[1][entity]["StateChange:state"]]
        x = contacts[:, leg]
        changes = np.flatnonzero(np.concatenate([[True], x[1:] != x[:-1]]))
        stance = f"{word}: stance" if word else "stance"
        assert states == [stance if on else "swing" for on in x[changes]], leg
        assert states == recording.footfall_states(x[changes], word)
        configs = [e["static:" + entity]["StateConfiguration:values"].iloc[-1] for e in entities]
        assert configs[0] == configs[1]
        assert set(states) <= set(configs[0])
    assert contacts[:, 2].any() and contacts[:, 4].any()  # this gait's: each out leg touches down
