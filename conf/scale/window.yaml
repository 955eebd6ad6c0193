# @package _global_
# The study "window" (docs/results/window/): the first study's walking setting at the paper's
# 20 s window, so that a gait must walk, not lunge and fall, to score.
#   snakemake --cores 2 --config scale=window fitness=walking 'conditions=[none,1]' \
#       'seeds=[0]' -- summaries        # one piece; the page lists every piece's seeds
# - Walking fitness, PyBullet, the first study's two conditions (all legs, the right middle leg
#   disabled), 3 strategies x 5 seeds (conf/sweep.yaml): each row compares with the first
#   study's walking rows.
# - The paper's 20 s window (625 control steps, 10 gait cycles at 0.5 Hz).
# - The 8 ms physics step: over the tripod and 50 random gaits in the 20 s window it ranks gaits
#   at Spearman rho 0.968 against 1 ms (docs/physics-study.md).
# - 1500 evaluations per run, the first study's: 30 x 50 = 5 x 300 = 6 x 250, every strategy's
#   generations whole.
scale: window
budget: ${whole_budget:1500,${robot.legs}}
sim:
  window: 20.0
  physics_step: 0.008   # PyBullet's (its default)
  mujoco:
    timestep: 0.008
    contact_timeconst: 0.04
