# @package _global_
# The study "budget" (docs/results/budget/): the first study's walking setting at ten times its
# evaluations, so that coevolution has 50 generations rather than 5.
#   snakemake --cores 2 --config scale=budget fitness=walking 'conditions=[none]' \
#       'seeds=[0]' -- summaries        # one piece; the page lists every piece's seeds
# - Walking fitness, PyBullet, all legs working, 3 strategies x 5 seeds (conf/sweep.yaml).
# - The first study's 4.16 s window at the 8 ms step (docs/physics-study.md, "The demo's window":
#   rho 0.970 against 1 ms).
# - 15,000 evaluations per run: 300 x 50 = 50 x 300, every strategy's generations whole with all
#   legs working.
scale: budget
budget: ${whole_budget:15000,${robot.legs}}
sim:
  window: 4.16
  physics_step: 0.008   # PyBullet's (its default)
  mujoco:
    timestep: 0.008
    contact_timeconst: 0.04
