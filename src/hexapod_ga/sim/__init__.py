"""Simulators of the Mantis. One small interface: ``run(MotorPlan) -> Rollout``; PyBullet first."""

from hexapod_ga.sim.pybullet_sim import Rollout, Simulator, Traces

__all__ = ["Rollout", "Simulator", "Traces"]
