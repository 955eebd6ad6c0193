# @package _global_
# A study on one 2-core machine (docs/results/study/): its sweep of 60 runs took 1 h 05 min,
#   snakemake --cores 2 --config scale=study 'conditions=[none,1]' 'fitness=[paper,walking]'
# (all legs working and the right middle leg disabled; 3 strategies x 5 seeds, conf/sweep.yaml;
# both fitnesses). Five seeds per cell are the fewest with which a two-sided Mann-Whitney U test
# of 5 against 5 runs can reach p < 0.05 after Holm's correction over two conditions (its
# smallest p is 2/252 = 0.0079, x 2 = 0.016).
# - PyBullet, the project's reference engine. MuJoCo is ~8x cheaper but ranks random gaits
#   only roughly as PyBullet does (rho 0.65, docs/mujoco.md), so a MuJoCo study would answer
#   for another simulator.
# - The demo's 4.16 s window (130 control steps, 2.08 gait cycles at 0.5 Hz, enough for the gait
#   measures), a fifth of the paper's 20 s.
# - The 8 ms physics step (PyBullet's default): over the tripod and 50 random gaits in the 4.16 s
#   window, Spearman rho 0.970 against 1 ms, where the demo's 16 ms has only 0.740 at half the
#   cost (docs/physics-study.md, "The demo's window"): the project's rule (rho >= 0.95, tripod
#   within 5 %) picks 8 ms for this window too.
# - 1500 evaluations per run, sized for 2 hours at 8 ms from a cost measured on a loaded machine
#   (it took half that; 3000 would fit 2 hours): the smallest budget every strategy meets exactly
#   (30 x 50 = 5 x 300 = 6 x 250); 5 coevolution generations with all legs, 6 with a leg
#   disabled; 2.5 times the demo's.
scale: study
budget: ${whole_budget:1500,${robot.legs}}
sim:
  window: 4.16
  physics_step: 0.008   # PyBullet's (its default)
  mujoco:
    timestep: 0.008
    contact_timeconst: 0.04
