# Local runs: pass it as `--workflow-profile workflow/profiles/default` (Snakemake finds a
# default profile by itself only at profiles/default beside the Snakefile). No `cores` here: a
# workflow profile also applies under --profile workflow/profiles/slurm, where it would cap
# every job's threads.

# Rerun jobs left incomplete by an interrupted Snakemake (killed, or the machine went down):
# their runs resume from the checkpoint in the run folder instead of Snakemake stopping with an
# "incomplete files" error. Complete runs are never redone.
rerun-incomplete: true

# One failed run does not stop the others; the report waits until all are complete.
keep-going: true

# Print each job's shell command: the log then says exactly what ran.
printshellcmds: true
