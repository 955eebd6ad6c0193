# The workflow's index: the sweep config, the rules, the default target. See docs/pipeline.md.
# The sweep's config is conf/sweep.yaml (Snakemake's, beside Hydra's run configs in conf/, which
# conf/README.md tells apart), checked against workflow/schemas/sweep.schema.yaml.
#
#   make run                                              # the demo sweep, as below, with the
#                                                         # local profile workflow/profiles/default
#   snakemake --cores 2 reports/figures                   # the demo sweep, figures and table
#   snakemake --cores 2 reports/figures --config scale=smoke
#   snakemake --profile workflow/profiles/slurm --config scale=paper   # on a SLURM cluster

import os

from snakemake.utils import min_version

min_version("9.0")


# the sweep: which runs to make (Snakemake's config, not Hydra's)
configfile: os.path.join(workflow.basedir, "conf", "sweep.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/evolve.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/gaits.smk"
include: "workflow/rules/robustness.smk"


rule all:
    default_target: True
    input:
        report_targets(),
