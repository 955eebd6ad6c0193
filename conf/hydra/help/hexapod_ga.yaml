# The page of `python -m hexapod_ga --help` (and `hexapod-ga --help`), in Hydra's help group.
# Every value on it is read from the composed configuration (${...}, so overrides given with
# --help show as they would run) or from where the names are defined (${choices:...}): the page
# cannot drift from the schema. Hydra's own flags: --hydra-help.
app_name: hexapod_ga
header: ""
footer: ""
template: |
  hexapod_ga: evolve walking gaits for the Mantis hexapod, one run. Six legs, each driven by
  sinusoidal joint oscillators, evolved by a GA per leg (decentralized, the paper's method),
  cooperative coevolution, a GA over whole gaits, or CMA-ES, with a leg disabled or not; the
  gaits are simulated in PyBullet or MuJoCo. It reproduces "Decentralized Evolution of Hexapod
  Gaits with Independent Leg Controllers" (Parker, Asaro, O'Connor).

  Usage: python -m hexapod_ga [KEY=VALUE ...]      or: hexapod-ga [KEY=VALUE ...]

  The main keys, with the values this command line composes:
    strategy=${strategy.name}    how the legs evolve: ${choices:strategy}
    robot.legs=${robot.legs}    the number of legs: ${choices:leg_counts}
    ablate=${ablate}    the leg disabled during evolution: none, or ${choices:legs,${robot.legs}}
    ablate_mode=${ablate_mode}    what a disabled leg does: ${choices:ablate_mode}
    seed=${seed}    the random seed
    scale=${scale}    budget, window and physics step together: ${choices:scale}
    fitness=${fitness.name}    ${choices:fitness}: the farthest distance, or that up to a fall
    sim.engine=${sim.engine}    ${choices:engine}
    budget=${budget}    evaluations (simulated gaits) of the run
    sim.window=${sim.window}    seconds of each evaluation
    workers=${workers}    evaluation processes (the results do not depend on them)
    viewer=${viewer}    ${choices:viewer}: watch the run in the rerun viewer as it goes
    out=${out}
        the run folder. An interrupted run resumes when the same command runs again; a folder
        holding a run of another configuration is refused and left as it is.

  Every key: python -m hexapod_ga --cfg job (the composed configuration), and
  docs/configuration.md. A mistake gets one line naming the key, the value and what is allowed,
  and exit code 2, before anything is written. Several runs: -m, e.g. -m seed=0,1,2.

  The other commands:
    hexapod-ga runs [FOLDER]    every run under FOLDER (data/runs) and its state: finished,
        running, stopped at k of n, ...; --to-mlflow exports them to MLflow, --evolution RUN_DIR
        writes a finished run's evolution for rerun (hexapod-ga runs --help; docs/tracking.md)
    python -m hexapod_ga.replay RUN_DIR [--open]    the best gait again, checked bit for bit,
        its measures and its recording (best.rrd, for the rerun viewer)
    python -m hexapod_ga.robustness RUN_DIR    the best gait under changed conditions
        (robustness.parquet)
    python -m hexapod_ga.demo    the reference tripod and random gaits: a check of the model,
        the controller and the simulator (under a minute)
    python benchmarks/throughput.py    what an evaluation costs here (in a source checkout; the
        other benchmarks beside it)
    make run, or snakemake --cores 2 -- reports/figures    the whole experiment: every run, its
        replay and tests, the report (in a source checkout; docs/pipeline.md)

  Docs, in the source checkout: README.md; docs/configuration.md (every key), docs/pipeline.md
  (the sweep and its outputs), docs/model.md (the robot, the controller, the fitness).
