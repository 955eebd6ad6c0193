"""The URDF is the Webots Mantis: it parses, weighs what Webots says, has its legs in place."""

from __future__ import annotations

import shutil
import subprocess
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from hexapod_ga.config import robot


@pytest.mark.system  # check_urdf
def test_check_urdf_accepts_the_model():
    check_urdf = shutil.which("check_urdf")
    assert check_urdf, "check_urdf missing: install Debian's liburdfdom-tools (.ci/run does)"
    out = subprocess.run(
        [check_urdf, str(robot.mantis().urdf_path)], capture_output=True, text=True
    )
    assert out.returncode == 0, out.stderr
    assert "Successfully Parsed XML" in out.stdout
    assert "root Link: body has 6 child(ren)" in out.stdout


@pytest.mark.parametrize("legs", robot.LEG_COUNTS)
def test_committed_urdf_is_what_the_builder_writes(legs):
    import importlib.util

    spec = importlib.util.spec_from_file_location(
        "build_mantis_urdf", robot.REPO_ROOT / "urdf" / "build_mantis_urdf.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.build(legs).encode() == robot.mantis(legs).urdf_path.read_bytes()


def test_total_mass_is_webots_mass(evaluator):
    assert evaluator.simulator.total_mass() == pytest.approx(236.1, abs=0.5)


def test_coxa_joints_sit_at_the_mount_points(evaluator):
    sim = evaluator.simulator
    sim.reset()
    origin, orientation = sim.base_frame()
    rot = Rotation.from_quat(orientation).as_matrix()
    in_body = (sim.joint_world_positions(0) - origin) @ rot  # world -> body frame
    np.testing.assert_allclose(in_body, robot.mantis().coxa_mounts, atol=1e-6)


def test_joint_limits_are_the_papers_ranges_and_efforts_webots_torques():
    tree = ET.parse(robot.mantis().urdf_path)
    joints = {j.get("name"): j for j in tree.getroot().iter("joint")}
    for leg in range(robot.mantis().legs):
        for joint in range(robot.N_JOINTS_PER_LEG):
            limit = joints[robot.mantis().joint_name(leg, joint)].find("limit")
            assert float(limit.get("lower")) == pytest.approx(robot.JOINT_LOWER[joint])
            assert float(limit.get("upper")) == pytest.approx(robot.JOINT_UPPER[joint])
            assert float(limit.get("effort")) == robot.JOINT_MAX_TORQUE[joint]
            assert float(limit.get("velocity")) == 10.0
    np.testing.assert_allclose(np.rad2deg(robot.JOINT_LOWER), [-90, -75, -120])
    np.testing.assert_allclose(np.rad2deg(robot.JOINT_UPPER), [90, 60, -20])


def test_standing_pose_is_inside_the_papers_ranges():
    assert np.all(robot.mantis().standing_pose >= robot.JOINT_LOWER)
    assert np.all(robot.mantis().standing_pose <= robot.JOINT_UPPER)
    assert np.all(robot.mantis().lifted_pose >= robot.JOINT_LOWER)
    assert np.all(robot.mantis().lifted_pose <= robot.JOINT_UPPER)


def test_positive_coxa_swings_right_legs_forward_and_left_legs_backward(evaluator):
    sim = evaluator.simulator
    sim.reset()
    before = sim.joint_world_positions(1)  # femur joints, out along each leg
    pose = robot.mantis().standing_pose.copy()
    pose[[0, 3], 0] += 0.3  # RP and LP coxa
    sim.set_joint_angles(pose)
    after = sim.joint_world_positions(1)
    sim.reset()
    assert after[0, 0] > before[0, 0] + 0.05  # RP moved forward (+x)
    assert after[3, 0] < before[3, 0] - 0.05  # LP moved backward
