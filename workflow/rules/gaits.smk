# The gaits step: replay every run's best gait with traces, then summarise the gaits of a scale.
# run folder -> replay -> best.rrd, gait.parquet, contacts.parquet -> gaits_summary
#   -> data/summary/{scale}/gait_runs.parquet + contacts.parquet -> gaits_table, figures


rule replay:
    """Re-simulate a run's best gait with traces: its rerun recording and gait measures.

    Fails if the replayed fitness is not the logged best fitness, bit for bit.
    """
    input:
        best=f"{RUN_DIR}/{RUN_FILES['best']}",
        generations=f"{RUN_DIR}/{RUN_FILES['generations']}",
    output:
        recording=f"{RUN_DIR}/{REPLAY_FILES['recording']}",
        gait_json=f"{RUN_DIR}/{REPLAY_FILES['gait_json']}",
        gait=f"{RUN_DIR}/{REPLAY_FILES['gait']}",
        contacts=f"{RUN_DIR}/{REPLAY_FILES['contacts']}",
    log:
        f"{LOGS}/replay/{{scale}}/{{strategy}}/ablate-{{ablate}}/seed-{{seed}}.log",
    params:
        run=run_dir_of_output,
    resources:
        runtime=10,
        mem_mb=1024,
    conda:
        "../envs/hexapod_ga.yaml"
    shell:
        "python -m hexapod_ga.replay {params.run} > {log} 2>&1"


rule gaits_summary:
    """Every run's gait measures and foot contacts at a scale, read once."""
    input:
        unpack(replays_of_scale),
    output:
        gaits_runs=GAITS_SUMMARY["gaits_runs"],
        gaits_contacts=GAITS_SUMMARY["gaits_contacts"],
    log:
        f"{LOGS}/gaits_summary/{{scale}}.log",
    params:
        runs=replay_dirs_of_input,
    conda:
        "../envs/hexapod_ga.yaml"
    shell:
        "python -m hexapod_ga.report.gaits --runs {params.runs}"
        " --summary-out {output.gaits_runs} {output.gaits_contacts} > {log} 2>&1"


rule gaits_table:
    """reports/gaits.tex: duty factor, stride frequency and tripod index per strategy and
    condition (mean +- s.d. over seeds), and the same numbers in data/summary/{scale}/."""
    input:
        unpack(gaits_summary),
    output:
        table=report(GAITS_TABLE, caption="../report/gaits.rst", category="Gaits"),
        parquet=GAITS_PARQUET.format(scale=config["scale"]),
    log:
        f"{LOGS}/gaits_table.log",
    conda:
        "../envs/hexapod_ga.yaml"
    shell:
        "python -m hexapod_ga.report.gaits --summary-in {input.gaits_runs} {input.gaits_contacts}"
        " --table {output.table} --parquet {output.parquet} > {log} 2>&1"
