# Snakemake on a SLURM cluster (snakemake-executor-plugin-slurm):
#   snakemake --profile workflow/profiles/slurm --config scale=paper
# Run it from the repository (or with -d DIR) on a login node, inside tmux/screen: Snakemake
# itself stays there and submits one SLURM job per run. Every value can be overridden on the
# command line.

# Submit jobs with sbatch instead of running them here.
executor: slurm
# At most this many jobs queued or running at once: 210 runs at paper scale, so all can queue.
jobs: 250

# Resources every job asks for unless its rule says more. `evolve` computes runtime (minutes)
# and mem_mb from the scale and its threads (workflow/rules/common.smk).
default-resources:
  # The partition (and account) of your cluster; uncomment and fill in.
  # slurm_partition: "<partition>"
  # slurm_account: "<account>"
  runtime: 30   # minutes
  mem_mb: 2000

# Workers per run: `evolve` passes its threads to the engine as `workers=`; SLURM gives the job
# as many CPUs. 8 cuts a paper-scale run from ~21 core-hours to ~3 hours of wall time.
set-threads:
  evolve: 8

# Retry a failed job twice; each attempt asks for more time and memory (`attempt` in
# evolve_runtime and evolve_mem_mb). A retried run resumes from its checkpoint.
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
