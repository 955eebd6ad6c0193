# CMA-ES over whole gaits (the `cma` package): one search distribution over every working leg's
# numbers, each scaled into its joint range; ga.population_size (50) gaits per generation.
defaults:
  - cmaes_schema
  - _self_

sigma0: 0.3  # initial step size, in units of each number's range
