# @package _global_
# For tests and a quick look: 1500 evaluations (the smallest budget every strategy meets exactly:
# 30 x 50 = 5 x 300 = 6 x 250) of a 0.32 s window (10 control steps) after 2 settling steps, at a
# 16 ms physics step. Gaits barely move in 0.32 s: this scale checks the machinery, not the science.
scale: smoke
budget: ${whole_budget:1500,${robot.legs}}
sim:
  window: 0.32
  settle_steps: 2
  physics_step: 0.016
