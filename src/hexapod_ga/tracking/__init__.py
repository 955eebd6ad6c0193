"""Experiment tracking: every run found, its state and numbers, MLflow, and the live view.

=========================  =====================================================================
module                     what
=========================  =====================================================================
``catalog``                one run folder's state (finished, running, stopped at k of n,
                           unreadable, empty, unknown) and numbers, read only; finding folders
``lock_view``              whether a process holds a run folder's lock: the kernel's view
                           (``/proc/locks``, ``F_GETLK``), the lock never taken
``summary_runs``           a committed study's runs, from its summaries' ``meta.json``
``sweep_plan``             the run folders a Snakemake sweep's config plans
``listing``                the catalog of a folder, filtered, sorted, as a table, CSV or JSON
``runs_command``           ``hexapod-ga runs``
``mlflow_export``          one MLflow run per run folder, from its records; idempotent
``evolution_view``         a run's evolution drawn in rerun: curves, and the best gait so far,
                           simulated as the run did (a damaged leg failed from the damage on)
``live_view``              the run loop's watcher for ``viewer=live``: the same, streamed
``evolution_recording``    a finished run's ``evolution.rrd``, from its logs
=========================  =====================================================================

May import: every stage (it reads what the run loop, the replay and the report write). Nothing
here writes into a run folder but ``evolution.rrd``, on request; nothing takes a run's lock.
MLflow is the optional extra ``tracking`` (``pip install .[tracking]``), imported only by the
export.
"""
