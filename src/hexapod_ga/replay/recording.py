"""Log one replayed gait to rerun: the robot walking, its joints, its footfalls, the run's fitness.

Each call makes a ``RecordingStream`` of its own (never rerun's global one, so that worker
processes may record in parallel) that streams into memory; the bytes are then written atomically
(``atomic.atomic_write_bytes``).

What the recording holds (timeline ``sim_time``: seconds since the window started, one row per
32 ms control step, at the end of the step as ``Traces.time``; timeline ``generation``: effective
generations of 50 evaluations):

=====================================  ==========================================================
entity                                 what
=====================================  ==========================================================
``/mantis/...``                        the robot from ``urdf/mantis.urdf`` (static, rerun's URDF
                                       loader: ``visual_geometries/{link}/visual_i``,
                                       ``collision_geometries/...``, frames named after the
                                       links, joint origins on ``/tf_static``)
``/transforms/body``                   ``Transform3D`` world (``tf#/``) -> ``body`` per step: the
                                       body link frame (the coxa plane), from the simulated
                                       centre of mass and orientation and the URDF's inertial
                                       offset
``/transforms/{joint}``                ``Transform3D`` parent link -> child link per step, from
                                       the measured joint angle (``rr.urdf.UrdfJoint``)
``/world/path``, ``/world/start``      the body's centre of mass projected on the ground (static
                                       ``LineStrips3D``) and where it started (``Points3D``)
``/joints/{LEG}/{joint}/commanded``    ``Scalars``, rad, per step; ``.../measured`` likewise
``/contacts/{LEG}``                    ``Scalars`` 0/1 per step: foot on the ground
``/footfall/leg{i}_{LEG}``             ``StateChange`` at each change: ``stance``, ``swing``, or
                                       for a leg out ``disabled: stance`` / ``failed: stance``
                                       (:func:`footfall_states`; the viewer's state timeline
                                       shows it as a footfall diagram)
``/body/tilt``, ``/body/tilt_limit``    ``Scalars``, deg per step: the body's up axis from the
                                       vertical, and the walking fitness's fall limit
``/ending``                            ``TextLog`` at the last simulated step: why the
                                       evaluation ended (the window's end, or the fall: tilt,
                                       the link that touched the ground, flight, a blow-up)
``/world/end``                         ``Points3D``: where the body was when it ended early
``/fitness/{mean,max,best_so_far}``    ``Scalars`` on ``generation``: the run's fitness curve
                                       from ``generations.parquet``
``/fitness_bars/{max,mean}``           the same as static ``BarChart`` s (a time series shows
                                       only on its own timeline; bars show on any)
=====================================  ==========================================================

A blueprint is sent with the recording: the 3D view following the robot, the footfall diagram
under it; joint plots per leg and the fitness curve on the right; the time panel on ``sim_time``.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pandas as pd
import rerun as rr
from scipy.spatial.transform import Rotation

from hexapod_ga.config import robot
from hexapod_ga.replay.body_measures import tilt_deg
from hexapod_ga.replay.gait_measures import SET_COLOURS, set_of_leg
from hexapod_ga.replay.viewer_layout import (
    BAR_SHIFT,
    BODY_FRAME,
    DISABLED,
    FAILED,
    FITNESS_SERIES,
    SIM_TIME,
    RecordingInfo,
    blueprint,
)
from hexapod_ga.runfolder import atomic
from hexapod_ga.sim import Rollout, Traces
from hexapod_ga.sim.simulator import Ending

APPLICATION_ID = "hexapod_ga"
GENERATION = "generation"
WORLD_FRAME = "tf#/"  # the implicit frame of the entity tree's root, which the 3D view shows
TRANSFORMS = "transforms"
SWING_COLOUR = (210, 210, 210)
JOINT_COLOURS = ((204, 51, 17), (0, 119, 187), (0, 153, 136))  # coxa, femur, tibia


def _rgb(hex_colour: str) -> tuple[int, int, int]:
    return tuple(int(hex_colour[i : i + 2], 16) for i in (1, 3, 5))


# The footfall lanes' states: a leg that is out stands in a state of its own, so that one static
# configuration labels every gait of a recording, those with the leg working and those with it
# failed (an evolution's recording draws both on one lane)
STANCE, SWING = "stance", "swing"


def footfall_states(contact: np.ndarray, out: str = "") -> list[str]:
    """The footfall state of each of a leg's steps: ``swing`` off the ground; on it ``stance``,
    or ``{out}: stance`` for a leg that is out (``out``: ``disabled``, ``failed`` or ``""``)."""
    stance = f"{out}: {STANCE}" if out else STANCE
    return np.where(np.asarray(contact, dtype=bool), stance, SWING).tolist()


def footfall_entity(leg: int, mantis: robot.Mantis | None = None) -> str:
    """``footfall/leg2_RA``: the index first, so that lanes sort in leg order."""
    mantis = robot.mantis() if mantis is None else mantis
    return f"footfall/leg{leg}_{mantis.leg_names[leg]}"


def joint_entity(leg: int, joint: int, kind: str, mantis: robot.Mantis | None = None) -> str:
    """``joints/RA/femur/commanded`` (kind ``commanded`` or ``measured``)."""
    mantis = robot.mantis() if mantis is None else mantis
    return f"joints/{mantis.leg_names[leg]}/{robot.JOINT_NAMES[joint]}/{kind}"


def root_inertial_origin(urdf_path: Path | str) -> tuple[np.ndarray, np.ndarray]:
    """xyz (m) and rpy (rad) of the root link's inertial frame in its link frame (URDF)."""
    root = ET.parse(urdf_path).getroot()
    links = {link.get("name") for link in root.iter("link")}
    children = {joint.find("child").get("link") for joint in root.iter("joint")}
    (base,) = links - children
    origin = root.find(f"link[@name='{base}']/inertial/origin")
    xyz = np.zeros(3) if origin is None else np.fromstring(origin.get("xyz", "0 0 0"), sep=" ")
    rpy = np.zeros(3) if origin is None else np.fromstring(origin.get("rpy", "0 0 0"), sep=" ")
    return xyz, rpy


def body_link_poses(
    centre_of_mass: np.ndarray, orientation: np.ndarray, inertial_xyz, inertial_rpy
) -> tuple[np.ndarray, np.ndarray]:
    """World pose of the body's link frame from PyBullet's base pose (its inertial frame).

    Args:
        centre_of_mass: (W, 3) m.
        orientation: (W, 4) quaternion (x, y, z, w) of the inertial frame.
        inertial_xyz, inertial_rpy: the inertial frame in the link frame (URDF).

    Returns:
        (W, 3) positions and (W, 4) quaternions (x, y, z, w) of the link frame.
    """
    inertial = Rotation.from_euler("xyz", inertial_rpy)
    link_rotation = Rotation.from_quat(orientation) * inertial.inv()
    position = np.asarray(centre_of_mass) - link_rotation.apply(inertial_xyz)
    return position, link_rotation.as_quat()


def log_gait(
    rec: rr.RecordingStream,
    rollout: Rollout,
    info: RecordingInfo,
    generations: pd.DataFrame | None = None,
    urdf_path: Path | str | None = None,
) -> None:
    """Log one gait's rollout (with traces) into ``rec``; see the module's table.

    Args:
        rec: the stream to log to.
        rollout: a rollout made with ``record=True``.
        info: title, fitness, the leg disabled or failed.
        generations: the run's ``generations.parquet`` (``effective_generation``,
            ``fitness_mean``, ``fitness_max``, ``best_so_far``), or None.
        urdf_path: the robot model the rollout was simulated with (by default the model of the
            Mantis with ``info.legs`` legs).
    """
    traces = rollout.traces
    if traces is None:
        raise ValueError("the rollout has no traces: simulate it with record=True")
    mantis = robot.mantis(info.legs)
    urdf_path = Path(mantis.urdf_path if urdf_path is None else urdf_path)
    times = rr.TimeColumn(SIM_TIME, duration=traces.time)

    rec.log("/", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    rec.log_file_from_path(urdf_path, static=True)
    _log_pose(rec, traces, times, urdf_path, mantis)
    path = _log_path(rec, rollout)
    _log_joints(rec, traces, times, mantis)
    _log_contacts(rec, traces, times, info)
    _log_tilt(rec, traces, times, info)
    _log_ending(rec, rollout, path)
    if generations is not None and len(generations):
        _log_fitness_curve(rec, generations)


def _log_pose(
    rec: rr.RecordingStream, traces: Traces, times, urdf_path: Path, mantis: robot.Mantis
) -> None:
    """The robot's pose: body link frame in the world, each joint from its measured angle."""
    n = len(traces.time)
    xyz, rpy = root_inertial_origin(urdf_path)
    position, quaternion = body_link_poses(traces.base_position, traces.base_orientation, xyz, rpy)
    rec.send_columns(
        f"{TRANSFORMS}/{BODY_FRAME}",
        indexes=[times],
        columns=rr.Transform3D.columns(
            translation=position,
            quaternion=quaternion,
            parent_frame=[WORLD_FRAME] * n,
            child_frame=[BODY_FRAME] * n,
        ),
    )
    tree = rr.urdf.UrdfTree.from_file_path(urdf_path)
    for joint in tree.joints():
        if joint.joint_type == "fixed":
            continue  # the URDF loader's static transform holds
        leg_name, joint_name = joint.name.split("_")
        angles = traces.measured[:, mantis.leg_names.index(leg_name)]
        angles = angles[:, robot.JOINT_NAMES.index(joint_name)]
        # The measured angle may pass a limit by a little (a limp leg by a lot): show it as is.
        rec.send_columns(
            f"{TRANSFORMS}/{joint.name}",
            indexes=[times],
            columns=joint.compute_transform_columns(angles.tolist(), clamp=False),
        )


def _log_path(rec: rr.RecordingStream, rollout: Rollout) -> np.ndarray:
    """The body's path on the ground and its start; returns the path."""
    path = np.asarray(rollout.gps, dtype=float).copy()
    path[:, 2] = 0.0
    rec.log("world/path", rr.LineStrips3D([path], radii=0.03, colors=[(40, 40, 40)]), static=True)
    rec.log(
        "world/start",
        rr.Points3D([path[0]], radii=0.12, colors=[(200, 30, 30)], labels=["start"]),
        static=True,
    )

    return path


def _log_joints(rec: rr.RecordingStream, traces: Traces, times, mantis: robot.Mantis) -> None:
    """Commanded and measured joint angles."""
    for leg in range(mantis.legs):
        for joint in range(robot.N_JOINTS_PER_LEG):
            colour = JOINT_COLOURS[joint]
            for kind, series, width in (
                ("commanded", traces.commanded, 1.0),
                ("measured", traces.measured, 2.5),
            ):
                entity = joint_entity(leg, joint, kind, mantis)
                rec.log(
                    entity,
                    rr.SeriesLines(
                        colors=[colour],
                        widths=[width],
                        names=[f"{robot.JOINT_NAMES[joint]} {kind}"],
                    ),
                    static=True,
                )
                rec.send_columns(
                    entity,
                    indexes=[times],
                    columns=rr.Scalars.columns(scalars=series[:, leg, joint]),
                )


def _log_contacts(rec: rr.RecordingStream, traces: Traces, times, info: RecordingInfo) -> None:
    """Foot contacts: 0/1 plots and a state timeline (footfall diagram)."""
    n = len(traces.time)
    contacts = np.asarray(traces.foot_contact, dtype=bool)
    mantis = robot.mantis(info.legs)
    in_set = set_of_leg(mantis.legs)
    for leg in range(mantis.legs):
        out = info.leg_state(leg)  # "disabled", "failed" or ""
        label = mantis.leg_label(leg) + (f" {out}" if out else "")
        stance = _rgb(SET_COLOURS[in_set[leg]])
        rec.log(
            f"contacts/{mantis.leg_names[leg]}",
            rr.SeriesLines(
                colors=[stance],
                names=[label],
                interpolation_mode=rr.components.InterpolationMode.StepBefore,
            ),
            static=True,
        )
        rec.send_columns(
            f"contacts/{mantis.leg_names[leg]}",
            indexes=[times],
            columns=rr.Scalars.columns(scalars=contacts[:, leg].astype(float)),
        )
        stances = [STANCE, *(f"{state}: {STANCE}" for state in (DISABLED, FAILED))]
        rec.log(  # the same for every gait of the leg, whether it is out or not
            footfall_entity(leg, mantis),
            rr.StateConfiguration(
                values=[*stances, SWING], colors=[stance] * len(stances) + [SWING_COLOUR]
            ),
            static=True,
        )
        x = contacts[:, leg]
        changes = np.flatnonzero(np.concatenate([[True], x[1:] != x[:-1]])) if n else []
        rec.send_columns(  # each state from the step it was first seen at, like the plots
            footfall_entity(leg, mantis),
            indexes=[rr.TimeColumn(SIM_TIME, duration=traces.time[changes])],
            columns=rr.StateChange.columns(state=footfall_states(x[changes], out)),
        )


def _log_tilt(rec: rr.RecordingStream, traces: Traces, times, info: RecordingInfo) -> None:
    """The body's tilt, and the fall limit beside it."""
    n = len(traces.time)
    tilt = tilt_deg(traces.base_orientation)
    rec.log("body/tilt", rr.SeriesLines(colors=[(80, 80, 80)], names=["tilt"]), static=True)
    rec.send_columns("body/tilt", indexes=[times], columns=rr.Scalars.columns(scalars=tilt))
    if info.tilt_limit_deg is not None and n:
        rec.log(
            "body/tilt_limit",
            rr.SeriesLines(colors=[(200, 30, 30)], names=["fall limit"]),
            static=True,
        )
        rec.send_columns(
            "body/tilt_limit",
            indexes=[times],
            columns=rr.Scalars.columns(scalars=np.full(n, info.tilt_limit_deg)),
        )


def _log_ending(rec: rr.RecordingStream, rollout: Rollout, path: np.ndarray) -> None:
    """Why and where the evaluation ended, at its last simulated step."""
    traces = rollout.traces
    n = len(traces.time)
    end_time = float(traces.time[-1]) if n else 0.0
    if rollout.ending is Ending.window:
        text, level = f"the window ran to its end ({end_time:.2f} s)", rr.TextLogLevel.INFO
    else:
        what = "blew up" if rollout.ending is Ending.unstable else f"fell ({rollout.ending})"
        text = f"ended at {end_time:.2f} s: {what}: {rollout.detail}"
        level = rr.TextLogLevel.WARN
        rec.log(
            "world/end",
            rr.Points3D(
                [path[-1]], radii=0.12, colors=[(230, 120, 0)], labels=[f"{rollout.ending}"]
            ),
            static=True,
        )
    rec.set_time(SIM_TIME, duration=end_time)
    rec.log("ending", rr.TextLog(text, level=level))
    rec.reset_time()


def _log_fitness_curve(rec: rr.RecordingStream, generations: pd.DataFrame) -> None:
    """The run's fitness curve, on the timeline ``generation`` and as static bars."""
    gen_values = generations["effective_generation"].to_numpy()
    gen = rr.TimeColumn(GENERATION, sequence=gen_values)
    for column, name, colour, _ in FITNESS_SERIES:
        if column not in generations:
            continue
        entity = f"fitness/{column.removeprefix('fitness_')}"
        values = generations[column].to_numpy(dtype=float)
        rec.log(entity, rr.SeriesLines(colors=[colour], names=[name]), static=True)
        rec.send_columns(entity, indexes=[gen], columns=rr.Scalars.columns(scalars=values))
        if column in BAR_SHIFT:  # max and mean as bars side by side, not overlapping
            rec.log(
                f"fitness_bars/{name}",
                rr.BarChart(
                    values,
                    color=colour,
                    abscissa=gen_values + BAR_SHIFT[column],
                    widths=np.full(len(values), 0.4),
                ),
                static=True,
            )


def recording_bytes(
    rollout: Rollout,
    info: RecordingInfo,
    generations: pd.DataFrame | None = None,
    urdf_path: Path | str | None = None,
    recording_id: str | None = None,
) -> bytes:
    """The ``.rrd`` bytes of one gait, blueprint included (a stream of its own, in memory)."""
    rec = rr.RecordingStream(APPLICATION_ID, recording_id=recording_id, make_default=False)
    memory = rec.memory_recording()
    rec.send_blueprint(blueprint(info))
    log_gait(rec, rollout, info, generations, urdf_path)
    rec.flush()
    data = memory.drain_as_bytes()
    rec.disconnect()
    return data


def write_recording(
    path: Path | str,
    rollout: Rollout,
    info: RecordingInfo,
    generations: pd.DataFrame | None = None,
    urdf_path: Path | str | None = None,
    recording_id: str | None = None,
) -> Path:
    """Write the recording of one gait to ``path`` atomically; return the path."""
    path = Path(path)
    atomic.atomic_write_bytes(
        path, recording_bytes(rollout, info, generations, urdf_path, recording_id)
    )
    return path
