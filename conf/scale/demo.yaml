# @package _global_
# A laptop's scale: 600 evaluations per run (two coevolution generations; 500 with a leg
# disabled), a 4.8 s window (2.4 gait cycles at 0.5 Hz, enough for the gait measures) at a 16 ms
# physics step, so that the whole sweep (42 runs) finishes in about 20 minutes on 2 cores.
# The 16 ms step halves the cost of the 8 ms default at a Spearman rho of 0.92 against 1 ms
# (docs/physics-study.md); the alternative, 8 ms with a 2.5 s window, leaves too little walking
# to tell gaits apart. See README, "Scales".
scale: demo
budget: 600
sim:
  window: 4.8
  physics_step: 0.016
