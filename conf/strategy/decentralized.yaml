# Six populations, one per leg, each evolving on its own; 50 gaits per generation, each formed
# by taking one individual from every leg's population; every leg in a gait gets its fitness.
defaults:
  - decentralized_schema
  - _self_

pairing: shuffle  # [paper] fresh random permutation per leg; `rank`: the authors' i-th-best pairing
