# The walking fitness: the paper's distance, measured only up to the first control step where the
# robot has fallen; the evaluation stops there (hexapod_ga.fitness, docs/walking.md).
defaults:
  - fitness_schema
  - _self_

name: walking
fall:
  tilt_limit_deg: 45.0     # the body's up axis this far from the vertical is a fall
  body_contact: true       # any link other than a foot touching the ground is a fall
  max_flight_time: null    # s with all feet in the air; null: no limit
