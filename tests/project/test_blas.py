"""The package loads one BLAS kernel per instruction set (hexapod_ga.blas), so that CMA-ES, the one
strategy that multiplies matrices, gives the same bits on every machine of that instruction set,
whatever kernel OpenBLAS would detect (``tests/project/test_reference_results.py`` holds its
recorded outputs)."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from hexapod_ga import blas

HASWELL_FLAGS = frozenset({"sse2", "avx", "avx2", "fma"})
SKYLAKEX_FLAGS = HASWELL_FLAGS | {"avx512f", "avx512bw", "avx512dq", "avx512vl", "avx512cd"}


@pytest.mark.parametrize(
    ("flags", "kernel"),
    [
        (SKYLAKEX_FLAGS, "SkylakeX"),
        (HASWELL_FLAGS, "Haswell"),
        (HASWELL_FLAGS | {"avx512f"}, "Haswell"),  # AVX-512 F alone: not SkylakeX's kernels
    ],
)
def test_pinned_on_x86_64_to_the_kernel_of_its_instruction_set(flags, kernel):
    environ: dict[str, str] = {}
    assert blas.pin_openblas_kernel(environ, "x86_64", flags) == kernel
    assert environ == {"OPENBLAS_CORETYPE": kernel}


def test_a_kernel_the_environment_names_is_replaced():
    """An environment may name a kernel other than the CPU's (Haswell on an AVX-512 CPU): the
    run's bits must not follow it."""
    environ = {"OPENBLAS_CORETYPE": "Haswell"}
    assert blas.pin_openblas_kernel(environ, "x86_64", SKYLAKEX_FLAGS) == "SkylakeX"
    assert environ == {"OPENBLAS_CORETYPE": "SkylakeX"}


@pytest.mark.parametrize(
    ("machine", "flags"),
    [("aarch64", HASWELL_FLAGS), ("arm64", HASWELL_FLAGS), ("x86_64", frozenset({"sse2", "avx"}))],
)
def test_nothing_is_set_where_the_cpu_cannot_run_the_kernel(machine, flags):
    environ = {"OPENBLAS_CORETYPE": "ARMV8"}
    assert blas.pin_openblas_kernel(environ, machine, flags) is None
    assert environ == {"OPENBLAS_CORETYPE": "ARMV8"}


def test_cpu_flags_are_read_from_cpuinfo(tmp_path):
    cpuinfo = tmp_path / "cpuinfo"
    cpuinfo.write_text("processor\t: 0\nvendor_id\t: AuthenticAMD\nflags\t\t: fpu sse2 avx2 fma\n")
    assert blas.cpu_flags(cpuinfo) == {"fpu", "sse2", "avx2", "fma"}
    assert blas.cpu_flags(tmp_path / "missing") == frozenset()


LOADED_KERNEL = """
import os
import hexapod_ga, numpy
from hexapod_ga import blas
print(os.environ.get("OPENBLAS_CORETYPE"), blas.loaded_kernel())
"""
WITHOUT_THE_PACKAGE = """
import sys
sys.path.insert(0, {src!r})
import blas
print(blas.loaded_kernel())
"""


def kernel_of(code: str) -> list[str]:
    out = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        check=True,
        env={**os.environ, "OPENBLAS_CORETYPE": "Prescott"},
    )
    return out.stdout.split()


@pytest.mark.skipif(not blas.cpu_flags() >= blas.AVX2, reason="the CPU has no AVX2 and FMA")
def test_a_process_importing_the_package_loads_the_pinned_kernel_whatever_its_environment():
    kernel = "SkylakeX" if blas.cpu_flags() >= blas.AVX512 else "Haswell"
    assert kernel_of(LOADED_KERNEL) == [kernel, kernel]
    # the module alone, not the package: nothing pins, and OpenBLAS loads what was asked for
    assert kernel_of(WITHOUT_THE_PACKAGE.format(src=os.path.dirname(blas.__file__))) != [kernel]


def test_the_record_names_the_kernel_asked_for_and_the_one_loaded():
    record = blas.kernel_record({"OPENBLAS_CORETYPE": "SkylakeX"})
    assert record["OPENBLAS_CORETYPE"] == "SkylakeX"
    assert record["loaded"] == blas.loaded_kernel() and isinstance(record["loaded"], str)
    assert blas.kernel_record({}) == {"OPENBLAS_CORETYPE": None, "loaded": record["loaded"]}


@pytest.mark.skipif(not blas.cpu_flags() >= blas.AVX2, reason="the CPU has no AVX2 and FMA")
def test_the_suite_itself_runs_on_the_pinned_kernel():
    """pytest loads the package as a plugin (``-p hexapod_ga`` in ``pyproject.toml``) before any
    conftest imports numpy, so the CMA-ES runs inside the suite's processes use the pinned
    kernel too, whatever the environment names."""
    kernel = "SkylakeX" if blas.cpu_flags() >= blas.AVX512 else "Haswell"
    assert blas.loaded_kernel() == kernel
