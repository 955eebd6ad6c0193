"""Import PyBullet without its build-time banner on standard output.

PyBullet's C extension prints "pybullet build time: ..." to the process's stdout when it is
imported. A run's first line must say what the run will do, so file descriptor 1 is pointed at
/dev/null for the import and C's stdout is flushed before it is pointed back. On a terminal that
drops the banner. When stdout is a pipe and numpy was imported first, the banner stays in a buffer
this flush does not reach and comes out when the process exits, after the run's own lines.
"""

from __future__ import annotations

import ctypes
import importlib
import os
import sys
from types import ModuleType


def import_pybullet() -> ModuleType:
    if "pybullet" in sys.modules:
        return sys.modules["pybullet"]
    sys.stdout.flush()
    libc = ctypes.CDLL("libc.so.6")
    saved = os.dup(1)
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        module = importlib.import_module("pybullet")
        libc.fflush(ctypes.c_void_p.in_dll(libc, "stdout"))
    finally:
        os.dup2(saved, 1)
        os.close(saved)
        os.close(devnull)
    return module
