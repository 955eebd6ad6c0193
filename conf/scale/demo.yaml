# @package _global_
# A laptop's scale: 600 evaluations per run (two coevolution generations; 500 with a leg
# disabled), a 4.16 s window (130 control steps, 2.08 gait cycles at 0.5 Hz: enough for the gait
# measures, which need 2) at a 16 ms physics step, so that the whole sweep (42 runs and their
# replays) finishes in under half an hour on 2 cores from a fresh clone (README, "Scales").
# The 16 ms step halves the cost of the 8 ms default at a Spearman rho of 0.92 against 1 ms
# (docs/physics-study.md); the alternative, 8 ms with a ~2 s window, would leave less than one
# gait cycle per evaluation.
scale: demo
budget: 600
sim:
  window: 4.16
  physics_step: 0.016
