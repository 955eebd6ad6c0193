# The workflow's own settings of the smoke scale (conf/scale/smoke.yaml): what its jobs ask for.
# Read by the workflow only (hexapod_ga.config.sweep.scale_jobs), never by Hydra: nothing here
# enters a run's config. The keys and their defaults: docs/pipeline.md, "Adding a scale".

# Core-minutes one run needs, by engine, with room to spare: 1500 evaluations of a 0.32 s window,
# under a minute either way.
core_minutes:
  pybullet: 10
  mujoco: 10
