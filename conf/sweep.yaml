# Snakemake's config, not Hydra's: the Snakefile loads it (under --config); Hydra's run configs
# are config.yaml and the groups beside it (conf/README.md).
# The sweep of the Snakemake workflow: which runs it makes, nothing else. Every algorithm and
# simulation parameter (budget, window, population, ...) lives in Hydra's conf/ and is chosen
# there by `scale`. Validated against workflow/schemas/sweep.schema.yaml.
# Override on the command line, e.g. `snakemake --cores 2 --config scale=smoke engine=mujoco`.

# Which physics engine simulates the runs (Hydra's sim.engine): pybullet (the reference) or
# mujoco; or a list of both, e.g. `--config 'engine=[pybullet,mujoco]'`, to run the sweep under
# each, side by side (data/runs/{engine}/...), and compare them in the report.
engine: pybullet

# Which fitness scores the runs (Hydra's fitness group, conf/fitness/): paper (the paper's
# distance over the whole window) or walking (the distance up to the first fall); or a list of
# both, e.g. `--config 'fitness=[paper,walking]'`, to run the sweep under each, side by side
# (data/runs/{engine}/{fitness}/...), and compare them in the report.
fitness: paper

# How many legs the Mantis has (Hydra's robot.legs): 6 (the Webots Mantis), 4 or 8; or a list,
# e.g. `--config 'legs=[4,6,8]'`, to run the sweep with each robot, side by side (a folder
# legs-4 or legs-8 after the scale's in data/runs/ and data/summary/; six-legged runs keep the
# paths they have without the axis), and compare them in the report. A condition names a leg of
# the robots that have it: leg 5 disabled is a condition of six and eight legs, not of four.
legs: 6

# Which Hydra scale (conf/scale/*.yaml) the runs use: smoke (tests), demo (a laptop),
# study (docs/results/study/: about an hour on 2 cores), window (the study at the paper's 20 s
# window, docs/results/window/), budget (the study at ten times the evaluations,
# docs/results/budget/), paper.
scale: demo

# The strategies compared (src/hexapod_ga/evolve/strategies/).
strategies:
  - decentralized
  - coev
  - centralized

# Leg-ablation conditions: "none" (all legs working) or the index of the disabled leg
# (hexapod_ga.config.robot: six legs 0 RP, 1 RM, 2 RA, 3 LP, 4 LM, 5 LA). Quoted: they are
# strings.
conditions: ["none", "0", "1", "2", "3", "4", "5"]

# Which leg fails in the middle of the runs (docs/damage.md): none, or LEG@EVALUATION with an
# optional :MODE (locked, the default, limp or lifted), e.g. `--config 'damage=[none,1@600]'` to
# run every strategy, condition and seed without damage and with leg 1 (RM) failing at evaluation
# 600, side by side (a folder damage-1-locked-at-600 after the condition's in data/runs/ and
# after the scale's in data/summary/), and report how each recovers (reports/recovery.tex, the
# recovery figures). A condition that disables the failing leg is left out of that damage's runs.
damage: none

# Where the recovery table (reports/recovery.tex, with a damage) finds its baselines when the
# sweep's own runs have none: a summary folder of runs with the damaged leg disabled from the
# start, e.g. `--config recovery_baseline=docs/results/window/data/summary/pybullet/walking/window`
# (the window study's runs with leg 1 disabled). "" (none): a sweep's own undamaged runs of that
# condition, where it has them.
recovery_baseline: ""

# Whether every run's best gait is tested after its evolution (hexapod_ga.robustness: a 1 ms
# physics step, the other engine, each leg failed, other ground friction) and reported
# (reports/robustness.tex, the robustness figures). It adds about a tenth to the demo's wall time
# (docs/measurements.md); `--config robustness=false` leaves it out.
robustness: true

# The pieces of a sweep run apart, to join instead of running: each a folder holding a piece's
# summaries (data/summary/...), e.g. `--config 'pieces=[pieces/a,pieces/b]'`. When given, every
# summary is joined from the pieces' and nothing is run (docs/pipeline.md, "A sweep in pieces").
pieces: []

# Independent runs (seeds 0..n-1) per strategy and condition, for each scale.
# The paper averages 10 runs per condition. One piece of a sweep too large for one sitting names
# its own seeds instead, e.g. `--config 'seeds=[0,1]'`; docs/pipeline.md, "A sweep in pieces".
seeds:
  smoke: 2
  demo: 2
  study: 5
  window: 5
  budget: 5
  paper: 10
