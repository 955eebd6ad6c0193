$schema: "https://json-schema.org/draft/2020-12/schema"
title: sweep
description: >
  The sweep axes of the Snakemake workflow (conf/sweep.yaml). Only which runs to make; every
  algorithm and simulation parameter belongs to Hydra's conf/.
type: object
properties:
  scale:
    description: the Hydra scale of every run (conf/scale/<scale>.yaml)
    type: string
    enum: [smoke, demo, paper]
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
  seeds:
    description: number of seeds (0..n-1) per strategy and condition, for each scale
    type: object
    properties:
      smoke: {type: integer, minimum: 1}
      demo: {type: integer, minimum: 1}
      paper: {type: integer, minimum: 1}
    required: [smoke, demo, paper]
    additionalProperties: false
required: [scale, strategies, conditions, seeds]
additionalProperties: false
