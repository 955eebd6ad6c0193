"""The Mantis hexapod: leg order, joint names and ranges, the genome's shape, the standing pose.

This module is the one place where the project fixes the order of the legs. Every other module,
every log column and every figure legend takes the order and the names from here.

Leg order (index: name), the order of the Webots Mantis controller, which the paper's
"leg 0 ... leg 5" most likely follows (``docs/model.md``; Webots' ``Mantis.proto``):

    =====  ====  ===============  ============================
    index  name  leg              coxa mount on the body (m)
    =====  ====  ===============  ============================
    0      RP    right rear       (-1.2, -0.5, 0)
    1      RM    right middle     ( 0.0, -0.7, 0)
    2      RA    right front      ( 1.2, -0.5, 0)
    3      LP    left rear        (-1.2,  0.5, 0)
    4      LM    left middle      ( 0.0,  0.7, 0)
    5      LA    left front       ( 1.2,  0.5, 0)
    =====  ====  ===============  ============================

Joint signs follow Webots: a positive coxa angle swings a right leg forward and a left leg
backward; a positive femur angle lifts the femur; a negative tibia angle folds the tibia down.

The genome of a whole gait is a float array of shape ``(6 legs, 3 joints, 3 parameters)``; the
parameters are amplitude A (rad, >= 0), phase phi (rad, in [0, 2*pi)) and offset O (rad).
One leg's chromosome is ``genome[leg]``, shape ``(3, 3)``: 9 numbers.
"""

from __future__ import annotations

import numpy as np

from hexapod_ga.config.project import PROJECT_ROOT

REPO_ROOT = PROJECT_ROOT  # conf/ and urdf/ are under it: the checkout, or the installed package's
URDF_PATH = REPO_ROOT / "urdf" / "mantis.urdf"

LEG_NAMES: tuple[str, ...] = ("RP", "RM", "RA", "LP", "LM", "LA")
JOINT_NAMES: tuple[str, ...] = ("coxa", "femur", "tibia")
PARAM_NAMES: tuple[str, ...] = ("A", "phi", "O")

N_LEGS = len(LEG_NAMES)
N_JOINTS_PER_LEG = len(JOINT_NAMES)
N_PARAMS = len(PARAM_NAMES)
N_JOINTS = N_LEGS * N_JOINTS_PER_LEG
GENOME_SHAPE: tuple[int, int, int] = (N_LEGS, N_JOINTS_PER_LEG, N_PARAMS)
CHROMOSOME_SHAPE: tuple[int, int] = (N_JOINTS_PER_LEG, N_PARAMS)
GENOME_SIZE = N_LEGS * N_JOINTS_PER_LEG * N_PARAMS  # 54

AMPLITUDE, PHASE, OFFSET = 0, 1, 2  # indices into the last genome axis

# The paper's joint ranges (radians), per joint of a leg: coxa +-90 deg, femur -75..+60 deg,
# tibia -120..-20 deg. They are the URDF's joint limits too.
JOINT_LOWER = np.deg2rad(np.array([-90.0, -75.0, -120.0]))
JOINT_UPPER = np.deg2rad(np.array([90.0, 60.0, -20.0]))
# Webots motor torques (N m), per joint of a leg (Mantis.proto); the URDF's effort limits.
# Rear-right coxa is 1850 in the proto, most likely a typo: all six coxae get 1950 here.
JOINT_MAX_TORQUE = np.array([1950.0, 3750.0, 2050.0])
JOINT_MAX_VELOCITY = 10.0  # rad/s, Webots' motor cap, the URDF's velocity limit

# Per-leg coxa mount points on the body frame (m), the body frame origin being the coxa plane.
COXA_MOUNTS = np.array(
    [
        [-1.2, -0.5, 0.0],
        [0.0, -0.7, 0.0],
        [1.2, -0.5, 0.0],
        [-1.2, 0.5, 0.0],
        [0.0, 0.7, 0.0],
        [1.2, 0.5, 0.0],
    ]
)
IS_RIGHT = np.array([True, True, True, False, False, False])

# The standing pose (rad), chosen inside the paper's ranges: the Webots sample gait's offsets with
# the tibia moved from -2.4 rad (outside the range) to -2.0 rad. Corner legs are splayed by 0.6 rad
# away from the body's middle (front legs forward, rear legs backward; because of the coxa sign
# convention that is +0.6 for RA and LP, -0.6 for RP and LA); the middle legs point straight out.
# Feet then rest about 1.9 m out from the coxae and the body's centre rides about 0.63 m up.
STANDING_FEMUR = 0.8
STANDING_TIBIA = -2.0
CORNER_SPLAY = 0.6
_splay_sign = np.array([-1.0, 0.0, 1.0, 1.0, 0.0, -1.0])  # RP RM RA LP LM LA
STANDING_POSE = np.stack(
    [
        CORNER_SPLAY * _splay_sign,
        np.full(N_LEGS, STANDING_FEMUR),
        np.full(N_LEGS, STANDING_TIBIA),
    ],
    axis=1,
)  # (6, 3)

# The "lifted" pose of a disabled leg: femur raised to its upper limit (+60 deg), tibia folded to a
# right angle (-90 deg), coxa as when standing. The foot then hangs about 0.9 m above the ground of
# a standing robot; folding the tibia fully (-120 deg) left only 0.33 m, and the foot of a lifted
# corner leg still touched down when the body rolled towards it.
LIFTED_POSE = STANDING_POSE.copy()
LIFTED_POSE[:, 1] = JOINT_UPPER[1]
LIFTED_POSE[:, 2] = np.deg2rad(-90.0)

# A `locked` leg's joints are held by their brakes: modelled as position motors with this many
# times the rated motor torque. With the rated torque alone, a locked middle leg was pushed up to
# 2.1 deg off its pose at the peaks of its load (its femur motor saturated at 3750 N m).
LOCKED_TORQUE_FACTOR = 10.0


def check_leg(leg, key: str = "leg", *, optional: bool = False) -> int | None:
    """``leg`` as a leg index 0-5 (None when ``optional`` and it is None); else ValueError
    naming ``key``: ``ablate=7 is not a leg; allowed: none or 0-5``. A bool is not a leg."""
    if leg is None and optional:
        return None
    allowed = "none or 0-5" if optional else "0-5"
    if isinstance(leg, bool) or not isinstance(leg, int | np.integer):
        raise ValueError(f"{key}={leg!r} is not a leg; allowed: {allowed} (a leg index)")
    if not 0 <= leg < N_LEGS:
        raise ValueError(f"{key}={leg} is not a leg; allowed: {allowed}")
    return int(leg)


def leg_label(leg: int) -> str:
    """The name of a leg in every legend and table: ``"leg 2 (RA)"``."""
    return f"leg {leg} ({LEG_NAMES[leg]})"


def joint_name(leg: int, joint: int) -> str:
    """The URDF name of a joint: ``"RA_femur"``."""
    return f"{LEG_NAMES[leg]}_{JOINT_NAMES[joint]}"


def genome_column_names() -> list[str]:
    """Column names of the 54 genome numbers in logs, in ``genome.reshape(-1)`` order."""
    return [
        f"{LEG_NAMES[leg]}_{JOINT_NAMES[joint]}_{PARAM_NAMES[param]}"
        for leg in range(N_LEGS)
        for joint in range(N_JOINTS_PER_LEG)
        for param in range(N_PARAMS)
    ]


def standing_genome() -> np.ndarray:
    """A genome that stands still: zero amplitudes, offsets at the standing pose."""
    genome = np.zeros(GENOME_SHAPE)
    genome[:, :, OFFSET] = STANDING_POSE
    return genome


def reference_tripod_genome() -> np.ndarray:
    """The Webots sample gait (mantis.c), an alternating tripod, moved inside the paper's ranges.

    Webots drives joint j of a leg with ``s * a_j * sin(2 pi f t + p_j) + d_j`` where the sign s
    depends on the leg; here a negative sign becomes a phase shift of pi so that A stays >= 0.
    Tripod {RP, RA, LM} moves against {RM, LP, LA}. The only change from Webots is the tibia
    offset, -2.0 instead of -2.4 rad, and the corner coxa offsets, which are the standing splay.
    """
    amplitude = np.array([0.25, 0.2, 0.05])
    phase = np.array([0.0, 2.0, 2.5])
    # signs per leg (RP, RM, RA, LP, LM, LA) for coxa, femur, tibia (mantis.md)
    signs = np.array(
        [
            [+1, +1, -1],
            [-1, -1, +1],
            [+1, +1, -1],
            [+1, -1, +1],
            [-1, +1, -1],
            [+1, -1, +1],
        ]
    )
    genome = np.zeros(GENOME_SHAPE)
    genome[:, :, AMPLITUDE] = amplitude
    genome[:, :, PHASE] = np.mod(phase + np.where(signs > 0, 0.0, np.pi), 2 * np.pi)
    genome[:, :, OFFSET] = STANDING_POSE
    return genome
