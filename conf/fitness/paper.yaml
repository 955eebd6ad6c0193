# The paper's fitness: the largest horizontal distance of the body's centre of mass from its
# start, over the whole evaluation window, whatever the body does on the way (hexapod_ga.fitness).
defaults:
  - fitness_schema
  - _self_

name: paper
