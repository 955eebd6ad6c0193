# Snakemake on a SLURM cluster (snakemake-executor-plugin-slurm 2.8):
#   snakemake --profile workflow/profiles/slurm --config scale=paper
# Run it from the repository (or with -d DIR) on a login node, inside tmux/screen, with the
# repository and .venv on a file system the compute nodes share: Snakemake stays there and
# submits one SLURM job per run and per replay; each job runs its rule with the same
# .venv/bin/python. Every value can be overridden on the command line, e.g.
# `--default-resources slurm_partition=long` or `--slurm-qos normal`.
# tests/workflow/test_slurm.py runs this profile on a one-node cluster (.ci/slurm-cluster.sh).

# Submit jobs with sbatch instead of running them here.
executor: slurm
# At most this many jobs queued or running at once: 210 runs at paper scale, so all can queue.
jobs: 250

# Resources every job asks for unless its rule says more: `evolve` computes runtime (minutes)
# and mem_mb from the scale's workflow/scales/<scale>.yaml, its threads and the attempt
# (hexapod_ga.config.sweep.scale_jobs); `replay` asks for 10 min and 1 GB (gaits.smk).
default-resources:
  # Your site's partition and account; uncomment and fill in. With none, the plugin takes the
  # cluster's default partition (sinfo) and tries to guess an account (sacct).
  # slurm_partition: "<partition>"
  # slurm_account: "<account>"
  runtime: 30   # minutes
  mem_mb: 2000

# Workers per run: `evolve` passes its threads to the engine as `workers=`, and the job asks
# SLURM for as many CPUs (--cpus-per-task). 8 bring a paper-scale run from ~31 core-hours to
# ~4 hours of wall time; results do not depend on it. Every other rule uses 1.
set-threads:
  evolve: 8

# Site settings of the executor plugin; uncomment what your cluster needs.
# QOS of every job (sbatch --qos):
# slurm-qos: "<qos>"
# A cluster without an accounting database (slurmdbd), where `sacct` answers nothing: poll job
# states with squeue (this needs slurm.conf's MinJobAge >= 3 x the first poll delay, 40 s), and
# submit without an account. tests/workflow/test_slurm.py passes both.
# slurm-status-command: squeue
# slurm-no-account: true

# SLURM's own log of each job (the Snakemake that runs the rule inside it, named by the SLURM
# job id): data/logs/slurm/rule_evolve/{wildcards}/{job id}.log, beside the rules' own logs
# (data/logs/evolve/..., the engine's output; evolve.log in the run folder).
slurm-logdir: data/logs/slurm
# Keep those logs also for jobs that succeed (the plugin deletes them otherwise, and removes
# any older than 10 days).
slurm-keep-successful-logs: true

# Retry a failed job (a node failure, the time limit, scancel) twice; each attempt asks for
# more time and memory (`attempt` in evolve_runtime and evolve_mem_mb) and resumes the run from
# its checkpoint.
retries: 2

# Shared file systems can show a finished job's files late: wait this long (s) for them.
latency-wait: 60

# Rerun jobs left incomplete by an interrupted Snakemake (their runs resume from the checkpoint
# in the run folder) instead of stopping with an "incomplete files" error.
rerun-incomplete: true

# One failed run does not stop the others; the report waits until all are complete.
keep-going: true

# Print each job's shell command: the log then says exactly what ran.
printshellcmds: true
