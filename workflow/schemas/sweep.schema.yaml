$schema: "https://json-schema.org/draft/2020-12/schema"
title: sweep
description: >
  The sweep axes of the Snakemake workflow (conf/sweep.yaml). Only which runs to make; every
  algorithm and simulation parameter belongs to Hydra's conf/.
type: object
$defs:
  engine:
    description: a physics engine, a Hydra `sim.engine=` choice (hexapod_ga.config.Engine)
    type: string
    enum: [pybullet, mujoco]
  fitness:
    description: a fitness, a Hydra `fitness=` choice (hexapod_ga.config.FitnessName)
    type: string
    enum: [paper, walking]
properties:
  engine:
    description: >
      the physics engine(s) of the runs: in conf/sweep.yaml or --config one name
      (engine=mujoco) or a list (engine=[pybullet,mujoco]); common.smk makes one name a list
      of one before validating. Each engine's runs and summaries have folders of their own.
    type: array
    items: {$ref: "#/$defs/engine"}
    minItems: 1
    uniqueItems: true
  fitness:
    description: >
      the fitness(es) that score the runs: in conf/sweep.yaml or --config one name
      (fitness=walking) or a list (fitness=[paper,walking]); common.smk makes one name a list
      of one before validating. Each fitness's runs and summaries have folders of their own.
    type: array
    items: {$ref: "#/$defs/fitness"}
    minItems: 1
    uniqueItems: true
  scale:
    description: the Hydra scale of every run (conf/scale/<scale>.yaml)
    type: string
    enum: [smoke, demo, study, window, budget, paper]
    default: demo
  strategies:
    description: strategies to run, each a Hydra `strategy=` choice
    type: array
    items:
      type: string
      enum: [decentralized, coev, centralized]
    minItems: 1
    uniqueItems: true
  conditions:
    description: leg-ablation conditions, "none" or the disabled leg's index as a string
    type: array
    items:
      type: string
      enum: ["none", "0", "1", "2", "3", "4", "5"]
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
      0..n-1) for each scale; or, for one piece of a sweep, a list of seeds on the command line
      (seeds=[0,1]), whatever the scale
    oneOf:
      - type: object
        properties:
          smoke: {type: integer, minimum: 1}
          demo: {type: integer, minimum: 1}
          study: {type: integer, minimum: 1}
          window: {type: integer, minimum: 1}
          budget: {type: integer, minimum: 1}
          paper: {type: integer, minimum: 1}
        required: [smoke, demo, study, window, budget, paper]
        additionalProperties: false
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
required: [engine, fitness, scale, strategies, conditions, robustness, seeds]
additionalProperties: false
