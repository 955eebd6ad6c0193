# Cooperative coevolution: each individual of each leg is flown with the other legs'
# collaborators; 300 evaluations per generation (250 with a leg disabled).
defaults:
  - coev_schema
  - _self_

collaborators: previous  # [paper] best of the previous generation; `current`: the authors' code
