"""How the body moved: its tilt, the time in the air, whether the gait fell (docs/walking.md)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from hexapod_ga.replay.gait_measures import _check_contacts
from hexapod_ga.sim import simulator


def tilt_deg(base_orientation: np.ndarray) -> np.ndarray:
    """(W,) angle (deg) between the body's up axis and the vertical, per step.

    Args:
        base_orientation: (W, 4) body orientation quaternions (x, y, z, w).
    """
    return simulator.tilt_deg(simulator.up_axis_z(np.asarray(base_orientation, dtype=float)))


def airborne_fraction(contacts: np.ndarray) -> float:
    """Fraction of the steps with no foot on the ground (NaN for an empty window)."""
    contacts = _check_contacts(contacts)
    return float(np.mean(~contacts.any(axis=1))) if len(contacts) else float("nan")


@dataclass(frozen=True)
class BodyMeasures:
    """How the body moved and whether the gait fell (docs/walking.md).

    Attributes:
        airborne_fraction: fraction of the simulated steps with every foot in the air.
        max_tilt_deg: the largest tilt of the body's up axis from the vertical (deg).
        ended: why the gait's own evaluation ended (``hexapod_ga.sim.Ending``).
        fell: whether the gait falls under the walking fitness's rule (for a run of the paper's
            fitness, from an evaluation under that rule).
        fall_time: s into the window at the end of the step it fell at; NaN if it did not.
        fall_reason: what made it a fall ("" if it did not fall).
    """

    airborne_fraction: float
    max_tilt_deg: float
    ended: str
    fell: bool
    fall_time: float
    fall_reason: str

    def to_row(self) -> dict[str, Any]:
        return {
            "airborne_fraction": self.airborne_fraction,
            "max_tilt_deg": self.max_tilt_deg,
            "ended": self.ended,
            "fell": self.fell,
            "fall_time": self.fall_time,
            "fall_reason": self.fall_reason,
        }
