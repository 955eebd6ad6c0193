# @package _global_
# For tests: one coevolution generation (300 evaluations) of a 1 s window.
scale: smoke
budget: 300
sim:
  window: 1.0
