"""The Snakemake sweep: its config checked, the files of its jobs, what a scale's jobs ask for.

The workflow (``Snakefile``, ``workflow/rules/*.smk``) declares the rules and calls these; it
holds no logic of its own.

================  ===========================================================================
module            what
================  ===========================================================================
``checks``        ``conf/sweep.yaml`` under ``--config``, checked into a ``Sweep`` (its axes,
                  seeds and pieces), every mistake one line; the run folders it plans
``targets``       the files each rule reads and writes: Snakemake's input and params
                  functions, the report's targets, the code whose change reruns the
                  robustness tests
``scale_jobs``    what a scale's jobs ask a cluster for and its findings' anchors
                  (``workflow/scales/<scale>.yaml``, read by the workflow only)
================  ===========================================================================

May import: the config stage. Nothing here decides a run's result: the code hash of a run
(``hexapod_ga.runfolder.manifest.code_hash``) leaves this folder out.
"""
