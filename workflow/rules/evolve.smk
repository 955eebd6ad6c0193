# One job per run: engine x fitness x leg count x damage x strategy x leg-ablation condition x
# seed at the configured scale.


rule evolve:
    """Evolve gaits: one run of `python -m hexapod_ga` into its fixed folder.

    The engine does nothing on a complete folder and resumes from the checkpoint it keeps
    beside these outputs, so an interrupted job's rerun carries on where it stopped.
    """
    output:
        evaluations=f"{RUN_DIR}/{RUN_FILES['evaluations']}",
        generations=f"{RUN_DIR}/{RUN_FILES['generations']}",
        best=f"{RUN_DIR}/{RUN_FILES['best']}",
    log:
        f"{LOGS}/evolve/{RUN_WILDCARDS}.log",
    benchmark:
        f"{BENCHMARKS}/evolve/{RUN_WILDCARDS}.tsv"
    params:
        out=TARGETS.folder_of_output,
        robot=TARGETS.robot_override,
        damage=TARGETS.damage_override,
    threads: 1  # evaluation workers; profiles raise it (workflow/profiles/slurm)
    resources:
        runtime=SCALE_JOBS.evolve_runtime,
        mem_mb=SCALE_JOBS.evolve_mem_mb,
    conda:
        "../envs/hexapod_ga.yaml"
    shell:
        "python -m hexapod_ga sim.engine={wildcards.engine} fitness={wildcards.fitness}"
        " strategy={wildcards.strategy}{params.robot}"
        " ablate={wildcards.ablate}{params.damage} seed={wildcards.seed} scale={wildcards.scale}"
        " workers={threads} out={params.out}"
        " > {log} 2>&1"
