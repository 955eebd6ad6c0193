# The software of every rule, for `snakemake --sdm conda`: Python and this package with its
# dependencies from pyproject.toml (the path is relative to this file). Without --sdm conda,
# rules use the Python that runs Snakemake (see workflow/rules/common.smk).
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python=3.11
  - pip
  - pip:
      - -e ../..
