"""Configuration: the robot and the settings of a run, the first stage of a gait's path.

=============  ==========================================================================
module         what
=============  ==========================================================================
``robot``      the Mantis: leg order, joint names and ranges, the genome's shape, the poses
``mirror``     the Mantis's mirror image: each leg's mirror, a gait's mirror
``settings``   the typed settings (Hydra structured configs) and their enums
``choices``    the names a sweep may take: engines, fitnesses, scales (``conf/scale/``)
``project``    where ``conf/`` and ``urdf/`` are: the source checkout, or the installed package
``usage``      a user's mistake in one line and exit code 2, for every command
``sweep/``     the Snakemake sweep: its config checked, the files of its jobs, what a
               scale's jobs ask for (the workflow calls it; it decides no run's result)
=============  ==========================================================================

May import: nothing of hexapod_ga (numpy and omegaconf only; ``sweep/`` also jsonschema and
yaml).
"""
