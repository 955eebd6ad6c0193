"""The Mantis with 4, 6 or 8 legs: leg order, joint names and ranges, the genome's shape, poses.

This module is the one place where the project fixes the legs. Every other module, every log
column and every figure legend takes the order and the names from the robot of the run,
``mantis(legs)`` (``robot.legs`` in the config; six, the Webots Mantis, by default).

The six-legged order (index: name) is the Webots Mantis controller's, which the paper's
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

A Mantis with N legs has N/2 leg pairs 1.2 m apart, the six-legged spacing, centred on the body:
the right legs from rear to front, then the left legs in the same order. A side's rear leg is P,
its front leg A, the legs between them M (numbered M1, M2 from the rear when there are two):
four legs RP RA LP LA; eight RP RM1 RM2 RA LP LM1 LM2 LA. The end pairs mount 0.5 m out from the
body's axis and are splayed, the middle pairs 0.7 m out, pointing straight out, as on six legs.

Joint signs follow Webots: a positive coxa angle swings a right leg forward and a left leg
backward; a positive femur angle lifts the femur; a negative tibia angle folds the tibia down.

The genome of a whole gait is a float array of shape ``(N legs, 3 joints, 3 parameters)``; the
parameters are amplitude A (rad, >= 0), phase phi (rad, in [0, 2*pi)) and offset O (rad).
One leg's chromosome is ``genome[leg]``, shape ``(3, 3)``: 9 numbers.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hexapod_ga.config.project import PROJECT_ROOT

REPO_ROOT = PROJECT_ROOT  # conf/ and urdf/ are under it: the checkout, or the installed package's
URDF_DIR = REPO_ROOT / "urdf"

LEG_COUNTS: tuple[int, ...] = (4, 6, 8)  # the Mantis variants ``robot.legs`` may choose
SIX_LEGS = 6  # the Webots Mantis, the paper's robot: the default
JOINT_NAMES: tuple[str, ...] = ("coxa", "femur", "tibia")
PARAM_NAMES: tuple[str, ...] = ("A", "phi", "O")

N_JOINTS_PER_LEG = len(JOINT_NAMES)
N_PARAMS = len(PARAM_NAMES)
CHROMOSOME_SHAPE: tuple[int, int] = (N_JOINTS_PER_LEG, N_PARAMS)

AMPLITUDE, PHASE, OFFSET = 0, 1, 2  # indices into the last genome axis
TWO_PI = 2.0 * np.pi  # a phase lies in [0, TWO_PI)

# The paper's joint ranges (radians), per joint of a leg: coxa +-90 deg, femur -75..+60 deg,
# tibia -120..-20 deg. They are the URDF's joint limits too.
JOINT_LOWER = np.deg2rad(np.array([-90.0, -75.0, -120.0]))
JOINT_UPPER = np.deg2rad(np.array([90.0, 60.0, -20.0]))
# Webots motor torques (N m), per joint of a leg (Mantis.proto); the URDF's effort limits.
# Rear-right coxa is 1850 in the proto, most likely a typo: every coxa gets 1950 here.
JOINT_MAX_TORQUE = np.array([1950.0, 3750.0, 2050.0])
JOINT_MAX_VELOCITY = 10.0  # rad/s, Webots' motor cap, the URDF's velocity limit

# Where the legs mount (m, body frame, whose origin is the coxa plane): pairs PAIR_SPACING apart
# along x, the end pairs END_MOUNT_Y out from the axis, the middle pairs MIDDLE_MOUNT_Y out.
PAIR_SPACING = 1.2
END_MOUNT_Y = 0.5
MIDDLE_MOUNT_Y = 0.7

# The standing pose (rad), chosen inside the paper's ranges: the Webots sample gait's offsets with
# the tibia moved from -2.4 rad (outside the range) to -2.0 rad. End legs are splayed by 0.6 rad
# away from the body's middle (front legs forward, rear legs backward; because of the coxa sign
# convention that is +0.6 for RA and LP, -0.6 for RP and LA); the middle legs point straight out.
# Feet then rest about 1.9 m out from the coxae and the body's centre rides about 0.63 m up.
STANDING_FEMUR = 0.8
STANDING_TIBIA = -2.0
CORNER_SPLAY = 0.6

# A `locked` leg's joints are held by their brakes: modelled as position motors with this many
# times the rated motor torque. With the rated torque alone, a locked middle leg was pushed up to
# 2.1 deg off its pose at the peaks of its load (its femur motor saturated at 3750 N m).
LOCKED_TORQUE_FACTOR = 10.0

# The Webots sample gait (mantis.c) per joint (coxa, femur, tibia): amplitude (rad) and phase
# (rad) of every leg of the set that swings first; the other set moves half a cycle later.
REFERENCE_AMPLITUDE = np.array([0.25, 0.2, 0.05])
REFERENCE_PHASE = np.array([0.0, 2.0, 2.5])


def chromosome_bounds() -> tuple[np.ndarray, np.ndarray]:
    """(3, 3) lower and upper bounds of one leg chromosome's numbers (rad): the amplitude in
    [0, half the joint's range], the phase in [0, 2*pi], the offset in the joint's range."""
    low, high = np.zeros(CHROMOSOME_SHAPE), np.zeros(CHROMOSOME_SHAPE)
    high[:, AMPLITUDE] = (JOINT_UPPER - JOINT_LOWER) / 2
    high[:, PHASE] = TWO_PI
    low[:, OFFSET], high[:, OFFSET] = JOINT_LOWER, JOINT_UPPER
    return low, high


def wrap_phase(phase: np.ndarray) -> np.ndarray:
    """Phases (rad, any shape) wrapped into the genome's range [0, 2*pi)."""
    wrapped = np.mod(phase, TWO_PI)
    # np.mod rounds a tiny negative phase up to exactly 2*pi, which is outside [0, 2*pi).
    return np.where(wrapped >= TWO_PI, 0.0, wrapped)


def check_leg_count(legs) -> int:
    """``legs`` as a leg count of the Mantis, 4, 6 or 8; else ValueError in the config's words:
    ``robot.legs=5 is not allowed: one of 4, 6, 8``. A bool is not a leg count."""
    allowed = "one of " + ", ".join(map(str, LEG_COUNTS))
    if isinstance(legs, bool) or not isinstance(legs, int | np.integer) or legs not in LEG_COUNTS:
        raise ValueError(f"robot.legs={legs} is not allowed: {allowed}")
    return int(legs)


def _side_names(pairs: int) -> list[str]:
    """The letters of one side's legs, rear to front: P, M (M1, M2, ...), A."""
    middles = pairs - 2
    if middles == 1:
        return ["P", "M", "A"]
    return ["P", *(f"M{i}" for i in range(1, middles + 1)), "A"]


@dataclass(frozen=True, eq=False)
class Mantis:
    """The Mantis with ``legs`` legs (``mantis(legs)`` makes it; its arrays are read-only).

    Attributes:
        legs: the number of legs, N.
        leg_names: ``(N,)`` names in leg order (``RP``, ...).
        coxa_mounts: ``(N, 3)`` coxa joint positions on the body frame (m).
        is_right: ``(N,)`` whether a leg is on the right side.
        standing_pose: ``(N, 3)`` joint angles when standing (rad).
        lifted_pose: ``(N, 3)`` joint angles of a lifted disabled leg (rad).
        alternating_sets: the two sets of legs of the alternating gait, each leg's neighbours
            along its side and across the body in the other set (the tripods on six legs).
        urdf_path: the model, ``urdf/mantis.urdf`` (six legs) or ``urdf/mantis-N.urdf``.
    """

    legs: int
    leg_names: tuple[str, ...]
    coxa_mounts: np.ndarray
    is_right: np.ndarray
    standing_pose: np.ndarray
    lifted_pose: np.ndarray
    alternating_sets: tuple[tuple[int, ...], tuple[int, ...]]
    urdf_path: Path

    @property
    def pairs(self) -> int:
        return self.legs // 2

    @property
    def n_joints(self) -> int:
        return self.legs * N_JOINTS_PER_LEG

    @property
    def genome_shape(self) -> tuple[int, int, int]:
        return (self.legs, N_JOINTS_PER_LEG, N_PARAMS)

    @property
    def genome_size(self) -> int:
        """Numbers in one genome: N x 9 (54 on six legs)."""
        return self.legs * N_JOINTS_PER_LEG * N_PARAMS

    @property
    def body_length(self) -> float:
        """The body's length (m): from the rear pair's mounts to the front pair's."""
        return PAIR_SPACING * (self.pairs - 1)

    def check_leg(self, leg, key: str = "leg", *, optional: bool = False) -> int | None:
        """``leg`` as a leg index 0 to N-1 (None when ``optional`` and it is None); else
        ValueError naming ``key``: ``ablate=7 is not a leg; allowed: none or 0-5``. A bool is
        not a leg."""
        if leg is None and optional:
            return None
        allowed = f"none or 0-{self.legs - 1}" if optional else f"0-{self.legs - 1}"
        if isinstance(leg, bool) or not isinstance(leg, int | np.integer):
            raise ValueError(f"{key}={leg!r} is not a leg; allowed: {allowed} (a leg index)")
        if not 0 <= leg < self.legs:
            raise ValueError(f"{key}={leg} is not a leg; allowed: {allowed}")
        return int(leg)

    def leg_label(self, leg: int) -> str:
        """The name of a leg in every legend and table: ``"leg 2 (RA)"``."""
        return f"leg {leg} ({self.leg_names[leg]})"

    def joint_name(self, leg: int, joint: int) -> str:
        """The URDF name of a joint: ``"RA_femur"``."""
        return f"{self.leg_names[leg]}_{JOINT_NAMES[joint]}"

    def genome_column_names(self) -> list[str]:
        """Column names of the N x 9 genome numbers in logs, in ``genome.reshape(-1)`` order."""
        return [
            f"{self.leg_names[leg]}_{JOINT_NAMES[joint]}_{PARAM_NAMES[param]}"
            for leg in range(self.legs)
            for joint in range(N_JOINTS_PER_LEG)
            for param in range(N_PARAMS)
        ]

    def standing_genome(self) -> np.ndarray:
        """A genome that stands still: zero amplitudes, offsets at the standing pose."""
        genome = np.zeros(self.genome_shape)
        genome[:, :, OFFSET] = self.standing_pose
        return genome

    def reference_gait(self) -> np.ndarray:
        """The Webots sample gait (mantis.c), an alternating gait, moved inside the paper's ranges.

        Webots drives joint j of a leg with ``s * a_j * sin(2 pi f t + p_j) + d_j`` where the
        sign s depends on the leg; here a negative sign becomes a phase shift of pi so that A
        stays >= 0. The first alternating set swings forward (coxa), lifts (femur) and reaches
        (tibia) while the other set does the opposite: on six legs the tripod {RP, RA, LM}
        against {RM, LP, LA}, with Webots' signs per leg (RP, RM, RA, LP, LM, LA): coxa
        + - + + - +, femur + - + - + -, tibia - + - + - +. The only changes from Webots are the
        tibia offset, -2.0 instead of -2.4 rad, and the end coxa offsets, which are the
        standing splay.
        """
        first = np.isin(np.arange(self.legs), self.alternating_sets[0])
        in_set = np.where(first, 1, -1)
        side = np.where(self.is_right, 1, -1)
        signs = np.stack([in_set * side, in_set, -in_set], axis=1)  # (N, 3): coxa, femur, tibia
        genome = np.zeros(self.genome_shape)
        genome[:, :, AMPLITUDE] = REFERENCE_AMPLITUDE
        genome[:, :, PHASE] = np.mod(REFERENCE_PHASE + np.where(signs > 0, 0.0, np.pi), 2 * np.pi)
        genome[:, :, OFFSET] = self.standing_pose
        return genome


def _read_only(array: np.ndarray) -> np.ndarray:
    array.setflags(write=False)
    return array


@functools.cache
def mantis(legs: int = SIX_LEGS) -> Mantis:
    """The Mantis with ``legs`` legs (4, 6 or 8; ValueError otherwise), made once per count."""
    legs = check_leg_count(legs)
    pairs = legs // 2
    names = _side_names(pairs)
    leg_names = tuple(f"R{n}" for n in names) + tuple(f"L{n}" for n in names)
    pair = np.tile(np.arange(pairs), 2)  # each leg's pair, 0 the rearmost
    is_right = np.repeat([True, False], pairs)
    end = (pair == 0) | (pair == pairs - 1)
    # rounded to the mm's billionth, so that 8 legs mount at 1.8 m, not 1.7999999999999998
    x = np.round(PAIR_SPACING * (pair - (pairs - 1) / 2), 9) + 0.0
    y = np.where(end, END_MOUNT_Y, MIDDLE_MOUNT_Y) * np.where(is_right, -1.0, 1.0)
    mounts = np.stack([x, y, np.zeros(legs)], axis=1)
    # end legs splayed away from the middle: rear legs backward, front legs forward
    rear, front = pair == 0, pair == pairs - 1
    splay_sign = np.zeros(legs)
    splay_sign[rear & is_right] = splay_sign[front & ~is_right] = -1.0
    splay_sign[front & is_right] = splay_sign[rear & ~is_right] = 1.0
    standing = np.stack(
        [CORNER_SPLAY * splay_sign, np.full(legs, STANDING_FEMUR), np.full(legs, STANDING_TIBIA)],
        axis=1,
    )
    # The "lifted" pose of a disabled leg: femur raised to its upper limit (+60 deg), tibia
    # folded to a right angle (-90 deg), coxa as when standing. The foot then hangs about 0.9 m
    # above the ground of a standing robot; folding the tibia fully (-120 deg) left only 0.33 m,
    # and the foot of a lifted corner leg still touched down when the body rolled towards it.
    lifted = standing.copy()
    lifted[:, 1] = JOINT_UPPER[1]
    lifted[:, 2] = np.deg2rad(-90.0)
    # alternating sets: along a side every other leg, across the body the opposite leg
    first = tuple(int(leg) for leg in np.flatnonzero((pair % 2 == 0) == is_right))
    second = tuple(leg for leg in range(legs) if leg not in first)
    urdf = URDF_DIR / ("mantis.urdf" if legs == SIX_LEGS else f"mantis-{legs}.urdf")
    return Mantis(
        legs=legs,
        leg_names=leg_names,
        coxa_mounts=_read_only(mounts),
        is_right=_read_only(is_right),
        standing_pose=_read_only(standing),
        lifted_pose=_read_only(lifted),
        alternating_sets=(first, second),
        urdf_path=urdf,
    )
