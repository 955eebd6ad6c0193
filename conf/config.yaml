# The configuration of one run of `python -m hexapod_ga`. Its schema, with the source of every
# default ([paper], [authors], [mantis], [study], [choice]), is src/hexapod_ga/config/settings.py.
# Override any key on the command line: `python -m hexapod_ga strategy=coev ablate=2 seed=3`.
defaults:
  - run_schema
  - strategy: decentralized
  - fitness: paper
  - scale: demo
  - override hydra/help: hexapod_ga   # conf/hydra/help/hexapod_ga.yaml: the --help page
  - _self_

hydra:
  run:
    dir: ${out}          # the run folder, fixed by strategy, ablated leg and seed
  sweep:                 # under -m: each run's .hydra/ and log in its own run folder too; the
    dir: multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}   # sweep's multirun.yaml goes here
    subdir: ${absolute:${out}}
  output_subdir: .hydra  # Hydra's record of how the run was composed, inside the run folder
  job:
    name: evolve         # the run's log file is <run folder>/evolve.log
    chdir: false
  job_logging:           # plain lines on the console, timestamped lines in evolve.log
    formatters:
      plain:
        format: "%(message)s"
    handlers:
      console:
        formatter: plain
