# The workflow's own settings of the demo scale (conf/scale/demo.yaml): what its jobs ask for.
# Read by the workflow only (hexapod_ga.config.sweep.scale_jobs), never by Hydra: nothing here
# enters a run's config. The keys and their defaults: docs/pipeline.md, "Adding a scale".

# Core-minutes one run needs, by engine, with room to spare. PyBullet: 600 evaluations of 4.16 s
# at 16 ms, about a minute. MuJoCo (benchmarks/engine_throughput.py): 600 of the 20 s window at
# 8 ms, ~0.10 core-s each, well under 10 minutes.
core_minutes:
  pybullet: 30
  mujoco: 10
