$schema: "https://json-schema.org/draft/2020-12/schema"
title: sweep
description: >
  The sweep axes of the Snakemake workflow (conf/sweep.yaml). Only which runs to make; every
  algorithm and simulation parameter belongs to Hydra's conf/.
type: object
$defs:
  engine:
    description: >
      a physics engine, a Hydra `sim.engine=` choice (hexapod_ga.config.choices.ENGINES,
      checked by hexapod_ga.config.sweep)
    type: string
  fitness:
    description: >
      a fitness, a Hydra `fitness=` choice (hexapod_ga.config.choices.FITNESSES, checked by
      hexapod_ga.config.sweep)
    type: string
properties:
  engine:
    description: >
      the physics engine(s) of the runs: in conf/sweep.yaml or --config one name
      (engine=mujoco) or a list (engine=[pybullet,mujoco]); the checks make one name a list
      of one before validating. Each engine's runs and summaries have folders of their own.
    type: array
    items: {$ref: "#/$defs/engine"}
    minItems: 1
    uniqueItems: true
  fitness:
    description: >
      the fitness(es) that score the runs: in conf/sweep.yaml or --config one name
      (fitness=walking) or a list (fitness=[paper,walking]); the checks make one name a list
      of one before validating. Each fitness's runs and summaries have folders of their own.
    type: array
    items: {$ref: "#/$defs/fitness"}
    minItems: 1
    uniqueItems: true
  legs:
    description: >
      the leg count(s) of the Mantis, Hydra's `robot.legs`: in conf/sweep.yaml or --config one
      count (legs=8) or a list (legs=[4,6,8]); the checks make one count a list of one before
      validating. Each leg count but six has a folder legs-N of its own after the scale's.
    type: array
    items: {type: integer, enum: [4, 6, 8]}
    minItems: 1
    uniqueItems: true
  scale:
    description: >
      the Hydra scale of every run (conf/scale/<scale>.yaml; hexapod_ga.config.choices.SCALES,
      checked by hexapod_ga.config.sweep)
    type: string
    default: demo
  strategies:
    description: >
      strategies to run, each a Hydra `strategy=` choice (the strategies' registry,
      hexapod_ga.evolve.strategies, checked by hexapod_ga.config.sweep)
    type: array
    items:
      type: string
    minItems: 1
    uniqueItems: true
  conditions:
    description: >
      leg-ablation conditions, "none" or the disabled leg's index as a string
      (hexapod_ga.config.choices.CONDITIONS, checked by hexapod_ga.config.sweep); each
      applies to the leg counts that have that leg
    type: array
    items:
      type: string
    minItems: 1
    uniqueItems: true
  robustness:
    description: >
      whether each run's best gait is tested after its evolution (robustness jobs, their
      summary, robustness.tex and figures); false leaves the step out of the sweep
    type: boolean
    default: true
  seeds:
    description: >
      the seeds of every strategy and condition: in conf/sweep.yaml a number n (seeds
      0..n-1) for each scale (a sweep at a scale needs its count; checked by
      hexapod_ga.config.sweep); or, for one piece of a sweep, a list of seeds on the command
      line (seeds=[0,1]), whatever the scale
    oneOf:
      - type: object
        additionalProperties: {type: integer, minimum: 1}
      - type: array
        items: {type: integer, minimum: 0}
        minItems: 1
        uniqueItems: true
  pieces:
    description: >
      the folders of a sweep's pieces, each holding its summaries (data/summary/...): when
      given, every summary is joined from theirs and nothing is run (docs/pipeline.md, "A sweep
      in pieces")
    type: array
    items: {type: string}
    uniqueItems: true
    default: []
  damage:
    description: >
      the legs that fail mid-run (docs/damage.md): none, or LEG@EVALUATION with an optional
      :MODE (1@600, 1@600:limp), or a list (damage=[none,1@600]); the checks make one a list of
      one before validating. Each damage is a setting of its own, a folder
      damage-1-locked-at-600 after the condition's in data/runs/ and after the scale's (and
      the leg count's) in data/summary/; "none" is its undamaged twin.
    type: array
    items: {type: string}
    minItems: 1
    uniqueItems: true
    default: [none]
  recovery_baseline:
    description: >
      a summary folder (curves.parquet, finals.parquet, meta.json) of runs with the damaged leg
      disabled from the start: the recovery table's baselines where the sweep's runs have none;
      "" for none
    type: string
    default: ""
required: [engine, fitness, legs, scale, strategies, conditions, robustness, seeds]
additionalProperties: false
