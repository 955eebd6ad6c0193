"""The summaries: every run folder (or a sweep's pieces) read once into a setting's summary files,
in the runs' canonical order; what the report's other rooms read.
"""
