# @package _global_
# The paper's scale: 150,000 simulated gaits per run (3000 x 50 = 500 x 300), the 20 s window.
# About 0.5 core-seconds per evaluation: ~21 core-hours per run; meant for a cluster.
scale: paper
budget: ${whole_budget:150000,${robot.legs}}
sim:
  window: 20.0
