# @package _global_
# A study on one 2-core machine (docs/results/study/): about 2 hours for its sweep of 60 runs,
#   snakemake --cores 2 --config scale=study 'conditions=[none,1]' 'fitness=[paper,walking]'
# (all legs working and the right middle leg disabled; 3 strategies x 5 seeds, conf/sweep.yaml;
# both fitnesses). Five seeds per cell are the fewest with which a two-sided Mann-Whitney U test
# of 5 against 5 runs can reach p < 0.05 after Holm's correction over two conditions (its
# smallest p is 2/252 = 0.0079, x 2 = 0.016).
# - 3000 evaluations per run: five times the demo's, twice the smallest budget every strategy
#   meets exactly (60 x 50 = 10 x 300 = 12 x 250); 10 coevolution generations with all legs, 12
#   with a leg disabled.
# - PyBullet, the project's reference engine. MuJoCo is ~8x cheaper but ranks random gaits
#   only roughly as PyBullet does (rho 0.65, docs/mujoco.md), so a MuJoCo study would answer
#   for another simulator.
# - The demo's 4.16 s window (130 control steps, 2.08 gait cycles at 0.5 Hz, enough for the gait
#   measures) at a 16 ms physics step: rho 0.918 against 1 ms over the physics study's 21 gaits
#   (docs/physics-study.md), where the default 8 ms has 0.968 at twice the cost. Half the
#   evaluations at 8 ms would fit the same time; this study spends the time on generations.
scale: study
budget: 3000
sim:
  window: 4.16
  physics_step: 0.016   # PyBullet's
  mujoco:
    timestep: 0.008
    contact_timeconst: 0.04
