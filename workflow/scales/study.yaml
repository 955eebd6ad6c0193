# The workflow's own settings of the study scale (conf/scale/study.yaml): what its jobs ask for.
# Read by the workflow only (hexapod_ga.config.sweep.scale_jobs), never by Hydra: nothing here
# enters a run's config. The keys and their defaults: docs/pipeline.md, "Adding a scale".

# Core-minutes one run needs, by engine, with room to spare: 1500 evaluations of 4.16 s at 8 ms.
core_minutes:
  pybullet: 30
  mujoco: 10
