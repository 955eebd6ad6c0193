"""Simulators of the Mantis: one interface (``hexapod_ga.sim.simulator``), one module per engine."""

from __future__ import annotations

from pathlib import Path

from hexapod_ga.config import robot
from hexapod_ga.config.settings import Engine, SimConfig
from hexapod_ga.sim.simulator import Rollout, Simulator, Traces

__all__ = ["Rollout", "Simulator", "Traces", "open_simulator"]


def open_simulator(
    sim: SimConfig, mantis: robot.Mantis | None = None, urdf_path: Path | str | None = None
) -> Simulator:
    """The simulator of ``sim.engine``, loaded with the robot and settled in its standing state.

    Args:
        sim: physics settings.
        mantis: the robot (``robot.mantis(legs)``); the six-legged Mantis by default.
        urdf_path: its model; ``mantis.urdf_path`` by default.

    Each engine is imported only when asked for, so a run loads one physics library.
    """
    mantis = robot.mantis() if mantis is None else mantis
    urdf_path = mantis.urdf_path if urdf_path is None else urdf_path
    engine = Engine(sim.engine)
    if engine is Engine.pybullet:
        from hexapod_ga.sim.pybullet_sim import PyBulletSimulator

        return PyBulletSimulator(sim, mantis, urdf_path)
    from hexapod_ga.sim.mujoco_sim import MujocoSimulator

    return MujocoSimulator(sim, mantis, urdf_path)
