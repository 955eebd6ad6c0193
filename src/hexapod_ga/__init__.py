"""Evolving hexapod gaits: decentralized GA, cooperative coevolution and a centralized GA.

The folders are the stages of a gait's path, each importing only the stages below it (the
import-linter contract in ``pyproject.toml``; ``docs/architecture.md``)::

    config -> sim -> evaluate -> runfolder -> evolve -> replay -> report

The modules at the top are the command lines' old names, kept as entry points:
``python -m hexapod_ga`` (evolve), ``python -m hexapod_ga.robustness`` and
``python -m hexapod_ga.demo``; ``python -m hexapod_ga.replay`` is the ``replay`` folder's own.
"""

from hexapod_ga.blas import pin_openblas_kernel

# before anything imports numpy: one BLAS kernel on every x86-64 machine (hexapod_ga.blas)
pin_openblas_kernel()
