# The workflow's own settings of the window scale (conf/scale/window.yaml): what its jobs ask for.
# Read by the workflow only (hexapod_ga.config.sweep.scale_jobs), never by Hydra: nothing here
# enters a run's config. The keys and their defaults: docs/pipeline.md, "Adding a scale".

# Core-minutes one run needs, by engine, with room to spare. PyBullet: 1,500 evaluations of 20 s
# at 8 ms, ~0.5 core-s each, ~12 min, doubled and more for room.
core_minutes:
  pybullet: 60
  mujoco: 30
