"""Simulators of the Mantis: one interface (``hexapod_ga.sim.simulator``), one module per engine."""

from __future__ import annotations

from pathlib import Path

from hexapod_ga.config import robot
from hexapod_ga.config.settings import Engine, SimConfig
from hexapod_ga.sim.simulator import Rollout, Simulator, Traces

__all__ = ["Rollout", "Simulator", "Traces", "open_simulator"]


def open_simulator(sim: SimConfig, urdf_path: Path | str = robot.URDF_PATH) -> Simulator:
    """The simulator of ``sim.engine``, loaded with the robot and settled in its standing state.

    Each engine is imported only when asked for, so a run loads one physics library.
    """
    engine = Engine(sim.engine)
    if engine is Engine.pybullet:
        from hexapod_ga.sim.pybullet_sim import PyBulletSimulator

        return PyBulletSimulator(sim, urdf_path)
    from hexapod_ga.sim.mujoco_sim import MujocoSimulator

    return MujocoSimulator(sim, urdf_path)
