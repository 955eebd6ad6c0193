"""Gait analysis from foot contacts: duty factor, stride frequency, touchdown phases, alternation.

Pure functions of a ``(W, N)`` boolean contact table (one row per control step, one column per
leg of the Mantis with N legs, in ``hexapod_ga.config.robot`` order) and the control step
``dt``; no I/O. Definitions (also in ``docs/gaits.md``):

=====================  ========================================================================
measure                definition
=====================  ========================================================================
duty factor            fraction of the window's steps with the foot on the ground (raw contacts)
cleaned contacts       the contacts with bounces and scuffs removed: an off-ground run shorter
                       than ``m`` steps between two on-ground steps counts as on the ground; then
                       an on-ground run shorter than ``m`` steps that touches neither end of the
                       window counts as off it. ``m`` = 5 % of a CPG cycle in steps, at least 1
                       (3 steps of 32 ms at 0.5 Hz)
touchdown              a step whose cleaned contact is on the ground after a step off it (a foot
                       already down when the window starts has not touched down)
stride frequency       per leg, 1 / the median interval between its touchdowns (Hz), measured
                       from touchdown intervals (not from a spectrum); NaN for a leg with fewer
                       than 2 touchdowns (a leg that never lifts, or lifts once)
touchdown phase        per leg, the circular mean of its touchdowns' phases on the CPG's clock,
                       ``psi_k = f * t_k mod 1`` (cycles), ``t_k = (k + 1) * dt`` the end of
                       touchdown step k (as ``Traces.time``); NaN with fewer than 2 touchdowns
rhythmicity R          per leg, the length of that circular mean, in [0, 1]: 1 when every
                       touchdown falls at the same point of the CPG cycle; 0 for fewer than 2
                       touchdowns
relative phase         ``(phase_i - phase_ref) mod 1``, ``ref`` = leg 0, or if leg 0 is disabled
                       or has no phase the lowest-indexed working leg that has one
alternation index      see :func:`alternation_index`: on six legs the tripod index, and the
                       column keeps that name, ``tripod_index``, at every leg count
=====================  ========================================================================

A disabled leg is left out of the alternation index and of the gait-level means; its own duty
factor, touchdowns and phase are still reported (a locked leg holds the standing pose, but in an
evolved gait its foot is mostly off the ground: ``docs/gaits.md``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from itertools import combinations
from typing import Any

import numpy as np

from hexapod_ga.config import robot

# The alternating gait's two sets of legs: ``robot.mantis(N).alternating_sets`` (on six legs the
# tripods {RP, RA, LM} and {RM, LP, LA} of the Webots sample gait, mantis.md).
# Set A and B in footfall diagrams and recordings (colour-blind palette; the strategies' blue,
# orange and green are left to the strategies).
SET_COLOURS: tuple[str, str] = ("#d55e00", "#56b4e9")
ALTERNATION_COLUMN = "tripod_index"  # the alternation index's column, its six-legged name
MIN_SWING_FRACTION = 0.05  # of a CPG cycle: shorter lifts are bounces, shorter touches scuffs
MIN_CYCLES = 2.0  # CPG cycles a window needs for an alternation index (else NaN)


def set_of_leg(legs: int) -> np.ndarray:
    """``(N,)`` which of the alternating sets (0 or 1) each leg of an N-legged Mantis is in."""
    first = robot.mantis(legs).alternating_sets[0]
    return np.where(np.isin(np.arange(legs), first), 0, 1)


def _check_contacts(contacts: np.ndarray) -> np.ndarray:
    contacts = np.asarray(contacts)
    if contacts.ndim != 2 or contacts.shape[1] not in robot.LEG_COUNTS:
        counts = " or ".join(map(str, robot.LEG_COUNTS))
        raise ValueError(f"contacts have shape {contacts.shape}; expected (steps, {counts})")
    return contacts.astype(bool)


def duty_factor(contacts: np.ndarray) -> np.ndarray:
    """(N,) fraction of the steps each foot is on the ground (NaN for an empty window)."""
    contacts = _check_contacts(contacts)
    if contacts.shape[0] == 0:
        return np.full(contacts.shape[1], np.nan)
    return contacts.mean(axis=0)


def min_swing_steps(frequency: float, dt: float) -> int:
    """``m``: the shortest lift (and touch) that counts, in steps: 5 % of a CPG cycle, >= 1."""
    return max(1, int(round(MIN_SWING_FRACTION / (frequency * dt))))


def _runs(x: np.ndarray) -> list[tuple[int, int, bool]]:
    """(start, length, value) of the runs of equal values of a 1-D boolean array."""
    if x.size == 0:
        return []
    edges = np.flatnonzero(x[1:] != x[:-1]) + 1
    starts = np.concatenate([[0], edges])
    lengths = np.diff(np.concatenate([starts, [x.size]]))
    return [(int(s), int(n), bool(x[s])) for s, n in zip(starts, lengths, strict=True)]


def clean_contacts(contacts: np.ndarray, min_steps: int) -> np.ndarray:
    """The contacts with bounces and scuffs removed (see the module's table).

    Args:
        contacts: (W, N) foot on the ground.
        min_steps: ``m``, the shortest lift and touch that count, in steps.

    Returns:
        (W, N) cleaned contacts.
    """
    contacts = _check_contacts(contacts)
    out = contacts.copy()
    n = contacts.shape[0]
    for leg in range(contacts.shape[1]):
        x = out[:, leg]
        for start, length, value in _runs(x):  # bounces: short interior lifts
            if not value and length < min_steps and start > 0 and start + length < n:
                x[start : start + length] = True
        for start, length, value in _runs(x):  # scuffs: short interior touches
            if value and length < min_steps and start > 0 and start + length < n:
                x[start : start + length] = False
    return out


def touchdown_steps(contacts: np.ndarray, min_steps: int) -> list[np.ndarray]:
    """Per leg, the steps at which the foot touches down (rising edges of the cleaned contacts)."""
    cleaned = clean_contacts(contacts, min_steps)
    rising = cleaned[1:] & ~cleaned[:-1]
    return [np.flatnonzero(rising[:, leg]) + 1 for leg in range(cleaned.shape[1])]


def stride_frequency(touchdowns: Sequence[np.ndarray], dt: float) -> np.ndarray:
    """(N,) 1 / median touchdown interval (Hz); NaN for a leg with fewer than 2 touchdowns."""
    out = np.full(len(touchdowns), np.nan)
    for leg, steps in enumerate(touchdowns):
        if len(steps) >= 2:
            out[leg] = 1.0 / (float(np.median(np.diff(steps))) * dt)
    return out


def touchdown_phases(
    touchdowns: Sequence[np.ndarray], dt: float, frequency: float
) -> tuple[np.ndarray, np.ndarray]:
    """Circular mean touchdown phase on the CPG clock (cycles, [0, 1)) and rhythmicity R.

    Args:
        touchdowns: per leg, touchdown steps k (the touchdown time is ``(k + 1) * dt``).
        dt: control step (s).
        frequency: CPG frequency f (Hz).

    Returns:
        phase (N,), NaN for legs with fewer than 2 touchdowns; R (N,) in [0, 1], 0 for those.
    """
    phase = np.full(len(touchdowns), np.nan)
    rhythm = np.zeros(len(touchdowns))
    for leg, steps in enumerate(touchdowns):
        if len(steps) < 2:
            continue
        psi = frequency * (np.asarray(steps) + 1) * dt
        mean = np.exp(2j * np.pi * psi).mean()
        rhythm[leg] = min(1.0, abs(mean))
        phase[leg] = np.mod(np.angle(mean) / (2 * np.pi), 1.0)
    return phase, rhythm


def working_legs(legs: int, disabled: int | None) -> tuple[int, ...]:
    """The legs that take part in the gait: all ``legs``, or all but the disabled one."""
    return tuple(leg for leg in range(legs) if leg != disabled)


def phase_reference(phase: np.ndarray, disabled: int | None = None) -> int | None:
    """Leg 0, or the lowest-indexed working leg that has a phase; None if no leg has one."""
    for leg in working_legs(len(phase), disabled):
        if np.isfinite(phase[leg]):
            return leg
    return None


def relative_phases(phase: np.ndarray, reference: int | None) -> np.ndarray:
    """(N,) ``(phase - phase[reference]) mod 1``; all NaN without a reference."""
    if reference is None:
        return np.full(len(phase), np.nan)
    return np.mod(phase - phase[reference], 1.0)


def alternation_index(phase: np.ndarray, rhythm: np.ndarray, disabled: int | None = None) -> float:
    """How close a gait is to the alternating gait of its N legs, in [0, 1] (the tripod index on
    six legs).

    The alternating gait moves the legs in two sets half a cycle apart
    (``robot.mantis(N).alternating_sets``): along each side every other leg, and across the body
    the opposite leg, in the other set. On six legs these are the tripods {RP, RA, LM} and
    {RM, LP, LA}; on four {RP, LA} and {RA, LP} (the trot); on eight {RP, RM2, LM1, LA} and
    {RM1, RA, LP, LM2}.

    For every pair (i, j) of working legs, with touchdown phases phi (cycles) and rhythmicities R,
    the pair's agreement with the alternating gait is ``cos(2 pi (phi_i - phi_j - ideal_ij))``,
    ``ideal_ij`` = 0 for two legs of the same set and 1/2 for legs of different sets: +1 when the
    pair is exactly as in the alternating gait, -1 when exactly opposite.
    Each pair is weighted by ``R_i R_j`` (a leg that never lifts, or steps at random points of the
    cycle, weighs 0 and so pulls the index towards 0). The index is the mean over all pairs of the
    weighted agreement, floored at 0::

        index = max(0, mean_{i<j} R_i R_j cos(2 pi (phi_i - phi_j - ideal_ij)))

    With N legs in two sets of N/2 there are N/2 (N/2 - 1) pairs within the sets and (N/2)^2
    across them, N (N - 1) / 2 in all. The exact alternating gait with rhythmic legs: 1. All legs
    in phase: within-set pairs +1, across pairs -1: six legs (6 - 9) / 15 = -0.2, four
    (2 - 4) / 6 = -1/3, eight (12 - 16) / 28 = -1/7, so 0 (six legs with one leg disabled
    (4 - 6) / 10, also 0). Random phases: about 0. The half-cycle shift off by 0.1 cycle:
    six legs (6 + 9 cos 36 deg) / 15 = 0.885, four (2 + 4 cos 36 deg) / 6 = 0.873, eight
    (12 + 16 cos 36 deg) / 28 = 0.891.

    Args:
        phase: (N,) touchdown phases (cycles); NaN where a leg has none.
        rhythm: (N,) rhythmicity R in [0, 1].
        disabled: the disabled leg, left out of the pairs.

    Returns:
        The index; NaN with fewer than two working legs.
    """
    in_set = set_of_leg(len(phase))
    pairs = list(combinations(working_legs(len(phase), disabled), 2))
    if not pairs:
        return float("nan")
    total = 0.0
    for i, j in pairs:
        if not (np.isfinite(phase[i]) and np.isfinite(phase[j])):
            continue  # weight R_i R_j = 0
        ideal = 0.0 if in_set[i] == in_set[j] else 0.5
        total += rhythm[i] * rhythm[j] * np.cos(2 * np.pi * (phase[i] - phase[j] - ideal))
    return float(max(0.0, total / len(pairs)))


@dataclass(frozen=True)
class GaitMeasures:
    """All measures of one gait (see the module's table). Per-leg arrays are (N,), robot order.

    Attributes:
        frequency: CPG frequency f (Hz).
        control_step: dt (s).
        steps: W, control steps in the window.
        disabled: the disabled leg, or None.
        min_steps: ``m``, the shortest lift or touch that counts (steps).
        duty_factor: fraction of steps on the ground.
        touchdowns: number of touchdowns.
        stride_frequency: Hz, NaN with fewer than 2 touchdowns.
        phase: touchdown phase on the CPG clock (cycles), NaN with fewer than 2 touchdowns.
        rhythmicity: R in [0, 1].
        relative_phase: ``(phase - phase[phase_reference]) mod 1`` (cycles).
        phase_reference: the leg phases are relative to (0 unless disabled or without phase).
        alternation_index: in [0, 1]; NaN if the window holds fewer than ``MIN_CYCLES`` CPG
            cycles (the row's ``tripod_index``).
        mean_duty_factor: mean over working legs.
        gait_stride_frequency: median over working legs with a stride frequency (Hz), NaN if none.
    """

    frequency: float
    control_step: float
    steps: int
    disabled: int | None
    min_steps: int
    duty_factor: np.ndarray
    touchdowns: np.ndarray
    stride_frequency: np.ndarray
    phase: np.ndarray
    rhythmicity: np.ndarray
    relative_phase: np.ndarray
    phase_reference: int | None
    alternation_index: float
    mean_duty_factor: float
    gait_stride_frequency: float

    @property
    def duration(self) -> float:
        """Window length (s)."""
        return self.steps * self.control_step

    def to_row(self) -> dict[str, Any]:
        """A flat record: gait-level numbers, then ``{measure}_{LEG}`` per leg (NaN kept)."""
        row: dict[str, Any] = {
            ALTERNATION_COLUMN: self.alternation_index,
            "mean_duty_factor": self.mean_duty_factor,
            "stride_frequency": self.gait_stride_frequency,
            "frequency": self.frequency,
            "control_step": self.control_step,
            "steps": self.steps,
            "duration": self.duration,
            "disabled": "none" if self.disabled is None else str(self.disabled),
            "min_steps": self.min_steps,
            "phase_reference": -1 if self.phase_reference is None else self.phase_reference,
        }
        per_leg = {
            "duty_factor": self.duty_factor,
            "touchdowns": self.touchdowns,
            "stride_frequency": self.stride_frequency,
            "phase": self.phase,
            "rhythmicity": self.rhythmicity,
            "relative_phase": self.relative_phase,
        }
        for name, values in per_leg.items():
            for leg, leg_name in enumerate(robot.mantis(len(values)).leg_names):
                value = values[leg]
                row[f"{name}_{leg_name}"] = int(value) if name == "touchdowns" else float(value)
        return row


def analyse_gait(
    contacts: np.ndarray,
    dt: float,
    frequency: float,
    disabled: int | None = None,
    min_steps: int | None = None,
) -> GaitMeasures:
    """Every measure of one gait from its foot contacts.

    Args:
        contacts: (W, N) foot on the ground, per control step and leg.
        dt: control step (s), 0.032.
        frequency: CPG frequency f (Hz).
        disabled: the disabled leg (0 to N-1) or None.
        min_steps: ``m``; default :func:`min_swing_steps`.

    Returns:
        The measures.
    """
    contacts = _check_contacts(contacts)
    if dt <= 0 or frequency <= 0:
        raise ValueError(f"dt={dt} and frequency={frequency} must be > 0")
    disabled = robot.mantis(contacts.shape[1]).check_leg(disabled, "disabled", optional=True)
    m = min_swing_steps(frequency, dt) if min_steps is None else int(min_steps)
    steps = touchdown_steps(contacts, m)
    duty = duty_factor(contacts)
    stride = stride_frequency(steps, dt)
    phase, rhythm = touchdown_phases(steps, dt, frequency)
    reference = phase_reference(phase, disabled)
    legs = list(working_legs(contacts.shape[1], disabled))
    n_cycles = contacts.shape[0] * dt * frequency
    index = alternation_index(phase, rhythm, disabled) if n_cycles >= MIN_CYCLES else float("nan")
    finite_stride = stride[legs][np.isfinite(stride[legs])]
    return GaitMeasures(
        frequency=float(frequency),
        control_step=float(dt),
        steps=int(contacts.shape[0]),
        disabled=disabled,
        min_steps=m,
        duty_factor=duty,
        touchdowns=np.array([len(s) for s in steps]),
        stride_frequency=stride,
        phase=phase,
        rhythmicity=rhythm,
        relative_phase=relative_phases(phase, reference),
        phase_reference=reference,
        alternation_index=index,
        mean_duty_factor=float(np.mean(duty[legs])) if contacts.shape[0] else float("nan"),
        gait_stride_frequency=float(np.median(finite_stride)) if finite_stride.size else np.nan,
    )


def stance_intervals(contacts: np.ndarray, dt: float) -> list[list[tuple[float, float]]]:
    """Per leg, (start, duration) in seconds of every run on the ground, for footfall diagrams.

    Step k covers ``[k dt, (k + 1) dt)`` of the window (its contact is sampled at the end).
    Raw contacts, not cleaned: the diagram shows what the simulator reported.
    """
    contacts = _check_contacts(contacts)
    return [
        [(start * dt, length * dt) for start, length, on in _runs(contacts[:, leg]) if on]
        for leg in range(contacts.shape[1])
    ]


def synthetic_contacts(
    phases: Sequence[float],
    duty: float | Sequence[float],
    frequency: float,
    dt: float,
    steps: int,
) -> np.ndarray:
    """Periodic contacts for tests and examples: leg i touches down at CPG phase ``phases[i]``.

    Foot i is on the ground at step k when ``(f (k + 1) dt - phases[i]) mod 1 < duty[i]``; a NaN
    phase gives a foot that never lifts.
    """
    t = (np.arange(steps) + 1) * dt
    duty = np.broadcast_to(np.asarray(duty, dtype=float), (len(phases),))
    out = np.ones((steps, len(phases)), dtype=bool)
    for leg, (phi, d) in enumerate(zip(phases, duty, strict=True)):
        if np.isfinite(phi):
            out[:, leg] = np.mod(frequency * t - phi, 1.0) < d
    return out
