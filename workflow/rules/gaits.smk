# The gaits step: replay every run's best gait with traces (in the run's own engine), then
# summarise the gaits of a setting (engine, fitness) and scale.
# run folder -> replay -> best.rrd, gait.parquet, contacts.parquet -> gaits_summary
#   -> data/summary/{engine}/{fitness}/{scale}/gait_runs.parquet, contacts.parquet, gaits.parquet
#   -> gaits_table (every configured setting), figures


rule replay:
    """Re-simulate a run's best gait with traces: its rerun recording and gait measures.

    The replay rebuilds the run's settings, its engine included, from its manifest. Fails if the replayed fitness is not the logged best fitness, bit for bit.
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
        f"{LOGS}/replay/{RUN_WILDCARDS}.log",
    benchmark:
        f"{BENCHMARKS}/replay/{RUN_WILDCARDS}.tsv"
    params:
        run=TARGETS.folder_of_output,
    resources:
        runtime=10,
        mem_mb=1024,
    conda:
        "../envs/hexapod_ga.yaml"
    shell:
        "python -m hexapod_ga.replay {params.run} > {log} 2>&1"


rule gaits_summary:
    """Every run's gait measures and foot contacts of a setting and scale, read once; and the
    gaits table's numbers per condition and strategy (mean +- s.d. over seeds)."""
    input:
        unpack(TARGETS.replays_of_setting),
    output:
        gaits_runs=GAITS_SUMMARY["gaits_runs"],
        gaits_contacts=GAITS_SUMMARY["gaits_contacts"],
        parquet=GAITS_PARQUET,
    log:
        f"{LOGS}/gaits_summary/{SETTING}.log",
    params:
        runs=TARGETS.folders_of_input,
    conda:
        "../envs/hexapod_ga.yaml"
    shell:
        "python -m hexapod_ga.report.tables.gait_summary --runs {params.runs}"
        " --summary-out {output.gaits_runs} {output.gaits_contacts}"
        " --parquet {output.parquet} > {log} 2>&1"


rule gaits_table:
    """reports/gaits.tex: duty factor, stride frequency and tripod index per strategy and
    condition (mean +- s.d. over seeds), and how the best gaits fell, for every configured
    setting."""
    input:
        unpack(TARGETS.gaits_summaries),
    output:
        report(GAITS_TABLE, caption="../report/gaits.rst", category="Gaits"),
    log:
        f"{LOGS}/gaits_table.log",
    params:
        summaries=TARGETS.gaits_summary_args,
    conda:
        "../envs/hexapod_ga.yaml"
    shell:
        "python -m hexapod_ga.report.tables.gait_summary {params.summaries} --table {output} > {log} 2>&1"
