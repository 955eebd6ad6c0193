# @package _global_
# A laptop's scale: the whole sweep (42 runs and their replays) in under half an hour on 2 cores
# from a fresh clone (README, "The knobs"). What fits depends on the engine's speed, so the budget and
# the window are chosen per engine with ${by_engine:${sim.engine},<pybullet>,<mujoco>}:
# - PyBullet: 600 evaluations (two coevolution generations; 500 with a leg disabled) of a 4.16 s
#   window (130 control steps, 2.08 gait cycles at 0.5 Hz: enough for the gait measures, which
#   need 2) at a 16 ms physics step, which halves the cost of the 8 ms default; 8 ms with a ~2 s
#   window would leave less than one gait cycle per evaluation. Its price: in this window 16 ms
#   ranks gaits at a Spearman rho of only 0.74 against 1 ms (8 ms: 0.97; docs/physics-study.md,
#   "The demo's window"). The demo shows the machinery; the study scale (study.yaml) is 8 ms.
# - MuJoCo: the same 600 evaluations of the paper's 20 s window, at an 8 ms timestep with 40 ms
#   contacts, about 8x cheaper than PyBullet's default at rho 0.84 against MuJoCo's 1 ms
#   (docs/mujoco.md). Measured, this sweep takes about 32-34 min on 2 cores, just over the half hour
#   (docs/measurements.md); a window of about 17 s would fit.
scale: demo
budget: ${whole_budget:600,${robot.legs}}
sim:
  window: ${by_engine:${sim.engine},4.16,20.0}
  physics_step: 0.016   # PyBullet's
  mujoco:
    timestep: 0.008
    contact_timeconst: 0.04
