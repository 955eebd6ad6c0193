# The workflow's index: the sweep config, the rules, the default target. See docs/pipeline.md.
# The sweep's config is conf/sweep.yaml (Snakemake's, beside Hydra's run configs in conf/, which
# conf/README.md tells apart), checked against workflow/schemas/sweep.schema.yaml
# (hexapod_ga.config.sweep).
#
#   make run                                              # the demo sweep, as below, with the
#                                                         # local profile workflow/profiles/default
#   snakemake --cores 2 reports/figures                   # the demo sweep, figures and table
#   snakemake --cores 2 reports/figures --config scale=smoke
#   snakemake --profile workflow/profiles/slurm --config scale=paper   # on a SLURM cluster

import copy
import os

import yaml
from snakemake.utils import min_version, update_config

min_version("9.0")


# The sweep: which runs to make (Snakemake's config, not Hydra's): conf/sweep.yaml under the
# command line's --configfile and --config, merged as the `configfile:` directive merges them.
# Loaded here rather than by the directive, whose notice on stdout ("Config file ... is extended
# by additional config specified via the command line") would come before a refused sweep's
# one line; the report and the archive list the file, as they list the directive's.
SWEEP_FILE = os.path.join(workflow.basedir, "conf", "sweep.yaml")
command_line = copy.deepcopy(config)
with open(SWEEP_FILE) as sweep_file:
    update_config(config, yaml.safe_load(sweep_file))
update_config(config, command_line)
workflow.configfiles.append(SWEEP_FILE)


include: "workflow/rules/common.smk"
include: "workflow/rules/evolve.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/gaits.smk"
include: "workflow/rules/robustness.smk"


rule all:
    default_target: True
    input:
        TARGETS.report_targets(),
