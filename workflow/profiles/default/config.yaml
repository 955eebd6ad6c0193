# Local runs: pass it as `--workflow-profile workflow/profiles/default` (Snakemake finds a
# default profile by itself only at profiles/default beside the Snakefile).

# Both cores of a laptop-sized machine; override with --cores.
cores: 2

# Rerun jobs left incomplete by an interrupted Snakemake (killed, or the machine went down):
# their runs resume from the checkpoint in the run folder instead of Snakemake stopping with an
# "incomplete files" error. Complete runs are never redone.
rerun-incomplete: true

# One failed run does not stop the others; the report waits until all are complete.
keep-going: true

# Print each job's shell command: the log then says exactly what ran.
printshellcmds: true
