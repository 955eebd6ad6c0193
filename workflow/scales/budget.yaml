# The workflow's own settings of the budget scale (conf/scale/budget.yaml): what its jobs ask for.
# Read by the workflow only (hexapod_ga.config.sweep.scale_jobs), never by Hydra: nothing here
# enters a run's config. The keys and their defaults: docs/pipeline.md, "Adding a scale".

# Core-minutes one run needs, by engine, with room to spare. PyBullet: 15,000 evaluations of
# 4.16 s at 8 ms, ~0.05 core-s each, ~12 min, doubled and more for room.
core_minutes:
  pybullet: 60
  mujoco: 30
# Evaluation counts the findings compare at besides a quarter, half and all of the scale's own
# (with a quarter and half of each): the first study's 1,500 and 5,000 (docs/results/budget/).
findings_anchors: [1500, 5000]
