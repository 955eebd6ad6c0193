"""The files of one setting's summary folder (``data/summary/{engine}/{fitness}/{scale}/``).

Apart from the modules that write them, so that the Snakefile can name them without importing
the report's plotting and statistics libraries each time it is parsed.
"""

SUMMARY_FILES = {
    "curves": "curves.parquet",
    "finals": "finals.parquet",
    "meta": "meta.json",
    "gaits_runs": "gait_runs.parquet",
    "gaits_contacts": "contacts.parquet",
    "gaits_parquet": "gaits.parquet",
    "robustness_runs": "robustness.parquet",
    "robustness_meta": "robustness.json",
}
