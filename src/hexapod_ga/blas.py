"""One BLAS kernel per instruction set, so that a seed gives the same bits on every x86-64 machine
of that instruction set, whatever kernel OpenBLAS would pick or its environment names.

numpy's OpenBLAS is built with ``DYNAMIC_ARCH``: at load time it picks kernels for the CPU it
detects, or those the environment variable ``OPENBLAS_CORETYPE`` names (OpenBLAS's source,
``driver/others/dynamic.c``, and its FAQ on choosing the target of a ``DYNAMIC_ARCH`` build).
The kernels add in different orders, so a matrix product can differ in its last bits with the
kernel. Of the project's strategies only CMA-ES multiplies matrices (its sampling and its
covariance update, in the ``cma`` package): on an AVX-512 CPU its smoke run ends
0.912596240470399 with the ``SkylakeX`` kernels and 0.9125962404713259 with the ``Haswell`` ones.
So before numpy is imported the package sets ``OPENBLAS_CORETYPE`` itself, replacing any value:
``SkylakeX`` where the CPU has AVX-512 (F, BW, DQ, VL), else ``Haswell`` where it has AVX2 and
FMA; elsewhere (older CPUs, or not x86-64) it leaves the variable as it is.
``tests/reference/values.json`` records the ``SkylakeX`` values.

So CMA-ES's bits are the same on every AVX-512 machine, and the same on every AVX2 one, but not
between the two. The variable counts only when OpenBLAS loads: a process that imported numpy
before this package keeps the kernels it had. A run's manifest records the kernel that was
loaded (``kernel_record``), read from OpenBLAS itself.
"""

from __future__ import annotations

import ctypes
import os
import platform
from collections.abc import MutableMapping
from pathlib import Path

VARIABLE = "OPENBLAS_CORETYPE"
AVX2 = frozenset({"avx2", "fma"})
AVX512 = AVX2 | {"avx512f", "avx512bw", "avx512dq", "avx512vl"}
# the kernels to pin, the first whose instructions the CPU has
KERNELS = (("SkylakeX", AVX512), ("Haswell", AVX2))
X86_64 = frozenset({"x86_64", "amd64"})
CPUINFO = Path("/proc/cpuinfo")


def cpu_flags(cpuinfo: Path = CPUINFO) -> frozenset[str]:
    """The instruction-set flags of the first CPU in ``/proc/cpuinfo`` (none if unreadable)."""
    try:
        text = cpuinfo.read_text()
    except OSError:
        return frozenset()
    for line in text.splitlines():
        key, _, value = line.partition(":")
        if key.strip() == "flags":
            return frozenset(value.split())
    return frozenset()


def pin_openblas_kernel(
    environ: MutableMapping[str, str] = os.environ,
    machine: str | None = None,
    flags: frozenset[str] | None = None,
) -> str | None:
    """Set ``OPENBLAS_CORETYPE`` to the kernel of the CPU's instruction set, replacing any value;
    return the kernel (None where there is none to pin, the variable left as it was)."""
    if (machine or platform.machine()).lower() not in X86_64:
        return None
    flags = cpu_flags() if flags is None else flags
    for kernel, needs in KERNELS:
        if flags >= needs:
            environ[VARIABLE] = kernel
            return kernel
    return None


def loaded_kernel() -> str | None:
    """The kernel numpy's OpenBLAS loaded, as OpenBLAS names it (None where numpy's wheel carries
    no ``scipy_openblas`` library to ask). Imports numpy: call it after the pin."""
    import numpy

    libs = Path(numpy.__file__).resolve().parent.parent / "numpy.libs"
    for library in sorted(libs.glob("libscipy_openblas*.so*")):
        try:
            openblas = ctypes.CDLL(str(library))
        except OSError:
            continue
        for symbol in ("scipy_openblas_get_corename64_", "scipy_openblas_get_corename"):
            corename = getattr(openblas, symbol, None)
            if corename is not None:
                corename.restype = ctypes.c_char_p
                return corename().decode()
    return None


def kernel_record(environ: MutableMapping[str, str] = os.environ) -> dict[str, str | None]:
    """What a run's manifest records of the BLAS: the kernel asked for and the one loaded."""
    return {VARIABLE: environ.get(VARIABLE), "loaded": loaded_kernel()}
