"""The Mantis with 4, 6 or 8 legs: the model, the names, the alternating gait, the budget, the
strategies, the config key; each variant stands and its reference gait walks in both engines."""

from __future__ import annotations

import json
import math
import shutil
import subprocess
import xml.etree.ElementTree as ET

import numpy as np
import pandas as pd
import pytest
from support.commands import evolve, kill_when_journal_holds, start

from hexapod_ga.config import robot
from hexapod_ga.config.settings import Engine, GAConfig, SimConfig, whole_budget
from hexapod_ga.config.usage import UsageError
from hexapod_ga.evaluate.controller import motor_plan
from hexapod_ga.evaluate.gait_evaluator import EvaluationSettings, GaitEvaluator
from hexapod_ga.evolve.compose import compose_config, to_run_config
from hexapod_ga.evolve.strategies import STRATEGIES, make_strategy
from hexapod_ga.replay import gait_measures
from hexapod_ga.runfolder import layout
from hexapod_ga.runfolder.journal import journal_dtype

OTHER_LEGS = [legs for legs in robot.LEG_COUNTS if legs != robot.SIX_LEGS]


def _urdf(legs: int) -> ET.Element:
    return ET.parse(robot.mantis(legs).urdf_path).getroot()


# -- the model ------------------------------------------------------------------------------
def test_leg_names_read_rear_to_front_on_each_side_and_six_keep_webots_names():
    assert robot.mantis(4).leg_names == ("RP", "RA", "LP", "LA")
    assert robot.mantis(6).leg_names == ("RP", "RM", "RA", "LP", "LM", "LA")
    assert robot.mantis(8).leg_names == ("RP", "RM1", "RM2", "RA", "LP", "LM1", "LM2", "LA")


@pytest.mark.parametrize("legs", robot.LEG_COUNTS)
def test_legs_mount_in_pairs_at_the_six_legged_spacing(legs):
    mantis = robot.mantis(legs)
    x = mantis.coxa_mounts[:, 0]
    right = mantis.is_right
    np.testing.assert_allclose(np.diff(x[right]), robot.PAIR_SPACING)  # rear to front
    np.testing.assert_array_equal(x[right], x[~right])  # a pair: the same x on both sides
    np.testing.assert_allclose(x.mean(), 0.0, atol=1e-12)  # centred on the body
    y = np.abs(mantis.coxa_mounts[:, 1])
    ends = np.isin(np.arange(legs) % (legs // 2), [0, legs // 2 - 1])
    assert np.all(y[ends] == robot.END_MOUNT_Y) and np.all(y[~ends] == robot.MIDDLE_MOUNT_Y)
    assert np.all(mantis.coxa_mounts[right, 1] < 0) and np.all(mantis.coxa_mounts[~right, 1] > 0)


@pytest.mark.parametrize("legs", robot.LEG_COUNTS)
def test_each_variant_has_the_six_legged_legs_and_a_body_in_proportion(legs):
    mantis = robot.mantis(legs)
    root = _urdf(legs)
    joints = {j.get("name"): j for j in root.iter("joint")}
    six = {j.get("name"): j for j in _urdf(6).iter("joint")}
    for leg in range(legs):
        for joint in range(robot.N_JOINTS_PER_LEG):
            mine = joints[mantis.joint_name(leg, joint)]
            like = six[f"RP_{robot.JOINT_NAMES[joint]}"]  # every leg's joint is alike
            for tag in ("axis", "limit", "dynamics"):
                assert mine.find(tag).attrib == like.find(tag).attrib
    body = next(link for link in root.iter("link") if link.get("name") == "body")
    length = float(body.find("collision/geometry/box").get("size").split()[0])
    mass = float(body.find("inertial/mass").get("value"))
    assert length == pytest.approx(robot.PAIR_SPACING * (legs // 2 - 1))
    assert mass == pytest.approx(200.0 * length / 2.4)  # the six-legged 200 kg over 2.4 m
    assert len([link for link in root.iter("link")]) == 1 + 4 * legs


@pytest.mark.parametrize("legs", OTHER_LEGS)
def test_check_urdf_accepts_each_variant(legs):
    check_urdf = shutil.which("check_urdf")
    assert check_urdf, "check_urdf missing: install Debian's liburdfdom-tools (.ci/run does)"
    path = robot.mantis(legs).urdf_path
    out = subprocess.run([check_urdf, str(path)], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert f"root Link: body has {legs} child(ren)" in out.stdout


def test_each_variant_is_its_own_file_and_six_legs_keep_theirs():
    paths = [robot.mantis(legs).urdf_path for legs in robot.LEG_COUNTS]
    assert [p.name for p in paths] == ["mantis-4.urdf", "mantis.urdf", "mantis-8.urdf"]
    assert len({p.read_bytes() for p in paths}) == 3


@pytest.mark.parametrize("legs", [5, 3, 10, 0, True, "6"])
def test_a_leg_count_other_than_4_6_8_is_refused(legs):
    with pytest.raises(ValueError, match=r"robot.legs=.* is not allowed: one of 4, 6, 8"):
        robot.mantis(legs)


# -- the alternating gait --------------------------------------------------------------------
def test_alternating_sets_are_the_tripods_on_six_legs_and_the_trot_on_four():
    assert robot.mantis(6).alternating_sets == ((0, 2, 4), (1, 3, 5))  # {RP,RA,LM} {RM,LP,LA}
    assert robot.mantis(4).alternating_sets == ((0, 3), (1, 2))  # {RP, LA} {RA, LP}
    assert robot.mantis(8).alternating_sets == ((0, 2, 5, 7), (1, 3, 4, 6))


@pytest.mark.parametrize("legs", robot.LEG_COUNTS)
def test_in_the_alternating_sets_neighbours_along_a_side_and_across_are_apart(legs):
    in_set = gait_measures.set_of_leg(legs)
    pairs = legs // 2
    for leg in range(legs):
        if leg % pairs:  # the leg behind it on the same side
            assert in_set[leg] != in_set[leg - 1]
        assert in_set[leg] != in_set[(leg + pairs) % legs]  # the leg opposite it


@pytest.mark.parametrize(
    ("legs", "shifted"),
    # the half-cycle off by 0.1 cycle: (within + across cos 36 deg) / pairs (docs/gaits.md)
    [(4, (2 + 4 * math.cos(math.radians(36))) / 6), (6, 0.885), (8, 0.891)],
)
def test_alternation_index_worked_values_at_each_leg_count(legs, shifted):
    in_set = gait_measures.set_of_leg(legs)
    rhythm = np.ones(legs)
    exact = np.where(in_set == 0, 0.1, 0.6)
    assert gait_measures.alternation_index(exact, rhythm) == pytest.approx(1.0)
    assert gait_measures.alternation_index(np.full(legs, 0.3), rhythm) == 0.0  # all in phase
    off = np.where(in_set == 0, 0.0, 0.4)
    assert gait_measures.alternation_index(off, rhythm) == pytest.approx(shifted, abs=5e-4)
    # a disabled leg leaves the pairs; the rest still alternate exactly
    assert gait_measures.alternation_index(exact, rhythm, disabled=1) == pytest.approx(1.0)


@pytest.mark.parametrize("legs", OTHER_LEGS)
def test_gait_measures_of_synthetic_alternating_contacts_have_a_column_per_leg(legs):
    in_set = gait_measures.set_of_leg(legs)
    contacts = gait_measures.synthetic_contacts(
        np.where(in_set == 0, 0.0, 0.5), 0.6, frequency=0.5, dt=0.032, steps=625
    )
    m = gait_measures.analyse_gait(contacts, 0.032, 0.5, disabled=legs - 1)
    assert m.alternation_index > 0.99
    np.testing.assert_allclose(m.duty_factor, 0.6, atol=0.01)
    row = m.to_row()
    assert row[gait_measures.ALTERNATION_COLUMN] == m.alternation_index
    names = robot.mantis(legs).leg_names
    assert [f"duty_factor_{name}" in row for name in names] == [True] * legs
    assert row["disabled"] == str(legs - 1)


def test_contacts_of_a_leg_count_the_mantis_does_not_have_are_refused():
    with pytest.raises(ValueError, match=r"expected \(steps, 4 or 6 or 8\)"):
        gait_measures.duty_factor(np.ones((10, 5), dtype=bool))


@pytest.mark.parametrize("legs", robot.LEG_COUNTS)
def test_reference_gait_moves_the_two_sets_half_a_cycle_apart(legs):
    mantis = robot.mantis(legs)
    genome = mantis.reference_gait()
    first, second = mantis.alternating_sets
    femur_phase = genome[:, 1, robot.PHASE]
    assert len(set(femur_phase[list(first)])) == 1 and len(set(femur_phase[list(second)])) == 1
    assert np.mod(femur_phase[second[0]] - femur_phase[first[0]], 2 * np.pi) == pytest.approx(np.pi)
    np.testing.assert_array_equal(genome[:, :, robot.OFFSET], mantis.standing_pose)


# -- the budget, the strategies, the config --------------------------------------------------
@pytest.mark.parametrize(
    ("budget", "legs", "expected"),
    [(1500, 6, 1500), (1500, 4, 1600), (1500, 8, 1600), (600, 8, 800), (150000, 8, 150000)],
)
def test_a_scale_budget_becomes_whole_coev_generations(budget, legs, expected):
    assert whole_budget(budget, legs) == expected
    assert expected % (legs * 50) == 0 and expected % 50 == 0


@pytest.mark.parametrize("legs", OTHER_LEGS)
@pytest.mark.parametrize("strategy", list(STRATEGIES))
def test_every_strategy_asks_for_gaits_of_n_legs_and_keeps_a_disabled_leg_standing(strategy, legs):
    config = STRATEGIES[strategy].config_type()
    ablate = legs - 1  # the last leg: no index a six-legged check would allow
    s = make_strategy(config, GAConfig(), ablate, np.random.default_rng(3), legs)
    batch = s.ask()
    assert batch.genomes.shape[1:] == (legs, 3, 3)
    assert s.active_legs == tuple(range(legs - 1))
    standing = robot.mantis(legs).standing_genome()[ablate]
    assert np.all(batch.genomes[:, ablate] == standing)
    per_generation = 50 * (legs - 1) if strategy == "coev" else 50
    assert s.evaluations_per_generation == per_generation
    s.tell(np.random.default_rng(0).random(len(batch)))
    assert s.generation == (1 if strategy != "coev" or len(batch) == per_generation else 0)


def test_a_checkpoint_of_one_leg_count_is_not_restored_at_another():
    config = STRATEGIES["decentralized"].config_type()
    eight = make_strategy(config, GAConfig(), None, np.random.default_rng(1), 8)
    four = make_strategy(config, GAConfig(), None, np.random.default_rng(1), 4)
    with pytest.raises(ValueError, match="the state has legs=8, this strategy has legs=4"):
        four.restore(eight.state())


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        (["robot.legs=5"], "robot.legs=5 is not allowed: one of 4, 6, 8"),
        (["robot.legs=4", "ablate=4"], "ablate=4 is not allowed: none or a leg index 0-3"),
        (["robot.legs=8", "ablate=8"], "ablate=8 is not allowed: none or a leg index 0-7"),
    ],
)
def test_a_leg_count_or_a_leg_it_does_not_have_is_refused_in_one_line(overrides, message):
    with pytest.raises(UsageError) as error:
        to_run_config(compose_config(["scale=smoke", *overrides]))
    assert str(error.value) == message


def test_eight_legs_compose_their_folder_budget_and_manifest_and_six_legs_name_no_robot():
    cfg, resolved = to_run_config(compose_config(["scale=smoke", "robot.legs=8", "ablate=7"]))
    assert cfg.out == "data/runs/pybullet/paper/smoke/legs-8/decentralized/ablate-7/seed-0"
    assert cfg.budget == 1600 and resolved["robot"] == {"legs": 8}
    assert layout.run_identity(cfg)["legs"] == 8
    six, resolved_six = to_run_config(compose_config(["scale=smoke"]))
    assert six.out == "data/runs/pybullet/paper/smoke/decentralized/ablate-none/seed-0"
    assert six.budget == 1500 and "robot" not in resolved_six
    assert "legs" not in layout.run_identity(six)


@pytest.mark.parametrize("legs", OTHER_LEGS)
def test_a_motor_plan_of_n_legs_holds_a_disabled_last_leg_at_its_pose(legs):
    mantis = robot.mantis(legs)
    plan = motor_plan(
        mantis.reference_gait(),
        controller=EvaluationSettings().controller,
        control_step=0.032,
        settle_steps=2,
        window_steps=20,
        ablate=legs - 1,
    )
    targets = plan.targets.reshape(-1, legs, 3)
    np.testing.assert_array_equal(
        targets[:, legs - 1],
        np.broadcast_to(mantis.standing_pose[legs - 1], targets[:, legs - 1].shape),
    )
    assert plan.max_torque.shape == (3 * legs,)


# -- both engines -----------------------------------------------------------------------------
@pytest.mark.slow
@pytest.mark.sim
@pytest.mark.parametrize("engine", list(Engine))
@pytest.mark.parametrize("legs", OTHER_LEGS)
def test_each_variant_stands_and_its_reference_gait_walks_forward(engine, legs):
    settings = EvaluationSettings(sim=SimConfig(engine=engine, window=8.0), legs=legs)
    with GaitEvaluator(settings) as evaluator:
        mantis = settings.mantis
        assert evaluator.simulator.total_mass() == pytest.approx(
            200.0 * (legs // 2 - 1) / 2 + 6.0 * legs, abs=0.5
        )
        _, standing = evaluator.rollout(mantis.standing_genome(), record=True)
        body = standing.traces.base_position
        assert body[:, 2].min() >= 0.55  # the body stays up at its pose
        assert np.linalg.norm(body - standing.gps[0], axis=1).max() < 0.05
        assert standing.traces.foot_contact.all()  # every foot down the whole window
        fitness, walk = evaluator.rollout(mantis.reference_gait(), record=True)
    forward = walk.gps[-1, 0] - walk.gps[0, 0]
    print(f"{engine} {legs} legs: the reference gait walks {forward:.3f} m in 8 s")
    assert forward > 1.0 and forward > 0.9 * fitness  # forward, mostly along +x
    contact = walk.traces.foot_contact[62:]  # after the first 2 s
    first, second = mantis.alternating_sets
    within = np.mean([np.mean(contact[:, i] == contact[:, j]) for i in first for j in first])
    across = np.mean([np.mean(contact[:, i] == contact[:, j]) for i in first for j in second])
    assert within > across + 0.2  # the sets step together, apart from each other


@pytest.mark.slow
@pytest.mark.sim
@pytest.mark.parametrize("engine", list(Engine))
@pytest.mark.parametrize("legs", OTHER_LEGS)
@pytest.mark.parametrize("strategy", list(STRATEGIES))
def test_every_strategy_runs_at_four_and_eight_legs_in_both_engines(
    tmp_path, strategy, legs, engine
):
    from hexapod_ga.evolve.loop import run

    budget = legs * 50 if strategy == "coev" else 100  # one coev generation, or two of 50
    overrides = [
        "scale=smoke",
        f"strategy={strategy}",
        f"robot.legs={legs}",
        f"sim.engine={engine}",
        f"budget={budget}",
        f"out={tmp_path}",
        "progress=false",
    ]
    cfg, resolved = to_run_config(compose_config(overrides))
    run(cfg, tmp_path, resolved)
    evaluations = pd.read_parquet(tmp_path / layout.EVALUATIONS)
    genome_columns = robot.mantis(legs).genome_column_names()
    assert len(genome_columns) == legs * 9
    assert [c for c in evaluations.columns if c.count("_") == 2] == genome_columns
    assert len(evaluations) == budget
    best = json.loads((tmp_path / layout.BEST).read_text())
    assert np.asarray(best["genome"]).shape == (legs, 3, 3)
    assert json.loads((tmp_path / layout.MANIFEST).read_text())["config"]["robot"] == {"legs": legs}


@pytest.mark.slow
@pytest.mark.sim
def test_a_killed_eight_legged_run_resumes_to_the_same_outputs_as_one_on_one_worker(tmp_path):
    args = ["strategy=decentralized", "scale=smoke", "robot.legs=8", "budget=450", "seed=5"]
    evolve(*args, "out=whole", cwd=tmp_path)
    # two workers, killed and resumed: the outputs of one worker never interrupted
    args_killed = [*args, "workers=2", "out=killed"]
    proc = start(*args_killed, cwd=tmp_path)
    # about a third of the budget on record, then a kill without warning
    journal = tmp_path / "killed" / layout.JOURNAL
    kill_when_journal_holds(proc, journal, 150 * journal_dtype(8).itemsize)
    assert (tmp_path / "killed" / layout.CHECKPOINT).exists()
    assert not (tmp_path / "killed" / layout.EVALUATIONS).exists()
    resumed = evolve(*args_killed, cwd=tmp_path)
    assert "resuming from checkpoint" in resumed.stdout + resumed.stderr
    for name in (layout.EVALUATIONS, layout.BEST):
        assert (tmp_path / "killed" / name).read_bytes() == (tmp_path / "whole" / name).read_bytes()
    whole, killed = (
        pd.read_parquet(tmp_path / f / layout.GENERATIONS).drop(columns=list(layout.CLOCK_COLUMNS))
        for f in ("whole", "killed")
    )
    pd.testing.assert_frame_equal(whole, killed)


def test_the_robustness_tests_fail_each_leg_of_the_robot_but_the_disabled_one():
    from hexapod_ga.replay import robustness_tests

    settings = EvaluationSettings(legs=8, ablate=7)
    names = [test.name for test in robustness_tests.failed_leg_tests(settings)]
    legs = robot.mantis(8).leg_names[:7]
    modes = [mode.value for mode in robustness_tests.FAILED_MODES]
    assert names == [f"fail-{leg}-{mode}" for leg in legs for mode in modes]


@pytest.mark.slow
@pytest.mark.sim
def test_a_recording_of_the_eight_legged_mantis_draws_and_animates_its_eight_legs(tmp_path):
    import rerun as rr
    from rerun.chunk import RrdReader

    from hexapod_ga.replay import recording
    from hexapod_ga.replay.viewer_layout import RecordingInfo

    settings = EvaluationSettings(sim=SimConfig(window=0.32, physics_step=0.016), legs=8)
    mantis = settings.mantis
    with GaitEvaluator(settings) as evaluator:
        fitness, rollout = evaluator.rollout(mantis.reference_gait(), record=True)
    info = RecordingInfo(title="eight legs", fitness=fitness, disabled=3, legs=8)
    path = recording.write_recording(tmp_path / "best.rrd", rollout, info)
    entities: dict[str, int] = {}
    for chunk in RrdReader(path).stream().to_chunks():
        key = ("static:" if chunk.is_static else "") + chunk.entity_path
        entities[key] = entities.get(key, 0) + chunk.num_rows
    tree = rr.urdf.UrdfTree.from_file_path(mantis.urdf_path)
    for link in [tree.root_link().name] + [j.child_link for j in tree.joints()]:
        assert any(k.startswith(f"static:/mantis/visual_geometries/{link}/") for k in entities)
    steps = len(rollout.traces.time)
    for leg, name in enumerate(mantis.leg_names):
        assert entities[f"/contacts/{name}"] == steps
        assert entities[f"/{recording.joint_entity(leg, 1, 'measured', mantis)}"] == steps
        assert f"/{recording.footfall_entity(leg, mantis)}" in entities
    assert entities["/transforms/RM2_femur"] == steps  # a joint only eight legs have


def test_the_footfall_view_names_the_tripods_on_six_legs_and_the_alternating_sets_otherwise():
    from hexapod_ga.replay.viewer_layout import footfall_view_name

    assert footfall_view_name(6) == "footfall (stance in tripod colours)"
    assert footfall_view_name(4) == footfall_view_name(8)
    assert footfall_view_name(8) == "footfall (stance in alternating sets' colours)"
