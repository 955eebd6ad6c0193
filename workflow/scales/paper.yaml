# The workflow's own settings of the paper scale (conf/scale/paper.yaml): what its jobs ask for.
# Read by the workflow only (hexapod_ga.config.sweep.scale_jobs), never by Hydra: nothing here
# enters a run's config. The keys and their defaults: docs/pipeline.md, "Adding a scale".

# Core-minutes one run needs, by engine, with room to spare. PyBullet: 150,000 evaluations of
# 20 s at ~0.5 core-s each, ~21 h, doubled (2 x 21 x 60). MuJoCo (benchmarks/engine_throughput.py):
# 0.32 core-s per 20 s evaluation at its defaults (2 ms), ~13.4 h, doubled (2 x 14 x 60).
core_minutes:
  pybullet: 2520
  mujoco: 1680
