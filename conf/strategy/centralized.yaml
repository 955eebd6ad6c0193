# The centralized baseline the paper names: one population of 50 whole-gait genomes
# (6 leg chromosomes each), the same operators; 50 evaluations per generation.
defaults:
  - centralized_schema
  - _self_
