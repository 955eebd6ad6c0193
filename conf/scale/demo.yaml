# @package _global_
# A laptop's scale: two coevolution generations (600 evaluations) per run and a shorter window,
# so that the whole sweep (42 runs) finishes in about half an hour on 2 cores. See README.
scale: demo
budget: 600
sim:
  window: 5.0
