"""Keep the C heap this process has grown instead of handing it back to the OS after every free (glibc only).

Why: XLA's CPU runtime frees and reallocates buffers of tens of MB on its worker threads every step of a
compiled loop. glibc trims the top of a thread's heap on each such free (`madvise(MADV_DONTNEED)` of the
same 26 MB, thirteen times a second) and the next allocation faults every page back in. Measured on
`python -m jaxclass.train` (a held-label DAgger round, 20-40 targets, one core): 60-90 thousand minor page
faults per second and a quarter of the process's CPU time in the kernel; with the trim threshold raised,
none (docs/performance.md, "The C heap"; `benchmarks/host_heap.py` times it). The cost: a process keeps its
peak heap until it exits, which a training or evaluation process does anyway within a few updates.

`keep_heap()` sets glibc's trim threshold to its maximum and its mmap threshold to the largest it allows
(32 MiB on 64-bit: buffers up to that come from the heap, larger ones are mapped and unmapped as before).
The CLIs (`python -m jaxclass.train`, `python -m jaxclass.evaluate`) call it first; a script that calls
`jaxclass.train.run` itself may call it too. `JAXCLASS_KEEP_HEAP=0` leaves malloc as it is, and so does
a `MALLOC_TRIM_THRESHOLD_` or `MALLOC_MMAP_THRESHOLD_` the user set (theirs wins).
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os

ENV = "JAXCLASS_KEEP_HEAP"  # "0": leave malloc's settings as they are
M_TRIM_THRESHOLD, M_MMAP_THRESHOLD = -1, -3  # glibc's mallopt parameters (malloc.h)
TRIM_THRESHOLD = 2**31 - 1  # bytes of free heap top kept before trimming: in effect never
MMAP_THRESHOLD = 32 * 2**20  # bytes; glibc's largest (HEAP_MAX_SIZE / 2 on 64-bit)
USER_SETTINGS = ("MALLOC_TRIM_THRESHOLD_", "MALLOC_MMAP_THRESHOLD_", "MALLOC_TOP_PAD_")


def _libc_mallopt():
    """glibc's `mallopt`, or None where this process's C library is not glibc (macOS, musl, Windows)."""
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        libc.gnu_get_libc_version  # glibc only: elsewhere the lookup fails
        mallopt = libc.mallopt
    except (OSError, AttributeError):
        return None
    mallopt.argtypes, mallopt.restype = (ctypes.c_int, ctypes.c_int), ctypes.c_int
    return mallopt


def keep_heap(environ=None) -> bool:
    """Raise glibc's trim and mmap thresholds (module docstring). True if both were set; False where
    `JAXCLASS_KEEP_HEAP=0`, where the user set malloc's thresholds through the environment, or where the C
    library is not glibc. Calling it again is harmless."""
    environ = os.environ if environ is None else environ
    if environ.get(ENV, "1").strip() == "0" or any(name in environ for name in USER_SETTINGS):
        return False
    mallopt = _libc_mallopt()
    if mallopt is None:
        return False
    return bool(mallopt(M_MMAP_THRESHOLD, MMAP_THRESHOLD)) and bool(mallopt(M_TRIM_THRESHOLD, TRIM_THRESHOLD))
