"""jaxclass.cli.host_heap: freed heap kept instead of trimmed and faulted back in (glibc), the opt-outs, the CLIs' call."""

import subprocess
import sys
import textwrap

import pytest

from jaxclass.cli import evaluate
from jaxclass.cli import host_heap
from jaxclass.cli import train as cli

GLIBC = host_heap._libc_mallopt() is not None
needs_glibc = pytest.mark.skipif(not GLIBC or not sys.platform.startswith("linux"), reason="glibc's mallopt only")

# A worker thread allocates three 8 MB buffers, touches them and frees them, ten rounds after a first one (XLA's
# pattern: a compiled step's temporaries, tens of MB, freed and allocated again every step). By default glibc
# hands the freed memory back (unmapped, or the heap's top trimmed) and every round faults its ~6,000 pages in
# again; with the heap kept, the first round's pages are reused. Counted for the worker thread alone.
CHURN = textwrap.dedent("""
    import ctypes, resource, sys, threading
    from jaxclass.cli import host_heap
    print(host_heap.keep_heap() if sys.argv[1] == "keep" else "default")
    libc = ctypes.CDLL("libc.so.6")
    libc.malloc.restype, libc.malloc.argtypes = ctypes.c_void_p, (ctypes.c_size_t,)
    libc.free.argtypes = (ctypes.c_void_p,)
    SIZE = 8_000_000
    def churn(rounds):
        for _ in range(rounds):
            ptrs = [libc.malloc(SIZE) for _ in range(3)]
            for p in ptrs:
                ctypes.memset(p, 1, SIZE)
            for p in ptrs:
                libc.free(p)
    faults = []
    def work():
        churn(1)  # the first round faults in either case
        before = resource.getrusage(resource.RUSAGE_THREAD).ru_minflt
        churn(10)
        faults.append(resource.getrusage(resource.RUSAGE_THREAD).ru_minflt - before)
    t = threading.Thread(target=work)
    t.start(); t.join()
    print(faults[0])
""")


def _faults(mode: str) -> tuple[str, int]:
    env = {"PATH": "/usr/bin:/bin"}  # none of the caller's MALLOC_* settings
    out = subprocess.run([sys.executable, "-c", CHURN, mode], capture_output=True, text=True, env=env, check=True,
                         timeout=120).stdout.split()
    return out[0], int(out[1])


@needs_glibc
def test_keep_heap_stops_the_refaulting():
    """Ten rounds of 24 MB: the default faults about 5,900 pages a round (measured 58,312 in all); with the
    heap kept, none (measured 0)."""
    _, default = _faults("default")
    flag, kept = _faults("keep")
    assert flag == "True"
    assert default > 10 * 3_000, f"the default did not give memory back ({default} faults): the test shows nothing"
    assert kept < 0.05 * default, (kept, default)


@needs_glibc
def test_keep_heap_sets_and_is_idempotent():
    assert host_heap.keep_heap({}) is True
    assert host_heap.keep_heap({}) is True


def test_opt_outs_leave_malloc_alone(monkeypatch):
    """JAXCLASS_KEEP_HEAP=0, or malloc's own settings in the environment (the user's win), set nothing."""
    called = []
    monkeypatch.setattr(host_heap, "_libc_mallopt", lambda: lambda *a: called.append(a) or 1)
    assert host_heap.keep_heap({host_heap.ENV: "0"}) is False
    for name in host_heap.USER_SETTINGS:
        assert host_heap.keep_heap({name: "1000000"}) is False
    assert called == []
    assert host_heap.keep_heap({host_heap.ENV: "1"}) is True
    assert called == [(host_heap.M_MMAP_THRESHOLD, host_heap.MMAP_THRESHOLD),
                      (host_heap.M_TRIM_THRESHOLD, host_heap.TRIM_THRESHOLD)]


def test_not_glibc_is_false(monkeypatch):
    monkeypatch.setattr(host_heap, "_libc_mallopt", lambda: None)
    assert host_heap.keep_heap({}) is False


@pytest.mark.parametrize("main, argv", [(cli.main, ["--stop-after", "0"]), (evaluate.main, ["--episodes", "0"])])
def test_the_clis_keep_the_heap_first(monkeypatch, main, argv):
    """Both entry points call keep_heap before anything else (so before XLA allocates), even on bad flags."""
    calls = []
    monkeypatch.setattr(host_heap, "keep_heap", lambda: calls.append(1) or True)
    with pytest.raises(SystemExit):
        main(argv)
    assert calls == [1]


def test_benchmark_reaps_each_run_at_its_own_end():
    """benchmarks/host_heap.py divides a run's faults by its own lifetime: a run that ends first is not charged
    the time its partner ran on (the old sequential wait did that)."""
    from benchmarks.host_heap import reap

    long = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(1.5)"])
    short = subprocess.Popen([sys.executable, "-c", "pass"])
    (s_long, u_long, t_long), (s_short, u_short, t_short) = reap([long, short])
    assert s_long == 0 and s_short == 0
    assert t_long - t_short > 0.8  # the short one was reaped when it ended, ~1.5 s before the long one
    assert u_short.ru_utime + u_short.ru_stime > 0 and u_long.ru_maxrss > 0
