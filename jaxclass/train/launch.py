"""Several training processes: joining a `jax.distributed` job, and starting one on this machine.

`initialize(coordinator, num_processes, process_id)` joins a multi-process JAX job (one process per
host, per GPU, or per CPU core) with CPU collectives over Gloo; afterwards `jax.devices()` lists
every process's devices and `jaxclass.train.run` splits the environments over all of them.
On one machine the fastest layout measured is one process with one XLA CPU device per core
(`request_cpu_devices`, the CLI's default `--cpu-devices auto`): the per-minibatch gradient mean
is then an in-process all-reduce. `spawn_local(argv, n)` starts `n` copies of
`python -m jaxclass.train argv` on this machine, each pinned to its own share of the CPU cores
and joined over Gloo (the path of several hosts, so it can be tried on one machine;
docs/training.md gives its measured cost) and waits for them; when one fails it ends the others,
says in one line which process failed and how, and returns that exit status (128 + N for a
signal N, as a shell reports it). Process 0 prints and writes the run folder; the others stay
quiet unless they fail.
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import tempfile
import time

ENV_COORDINATOR, ENV_NUM_PROCESSES, ENV_PROCESS_ID = "JAX_COORDINATOR_ADDRESS", "JAX_NUM_PROCESSES", "JAX_PROCESS_ID"


def settings_from(coordinator: str | None, num_processes: int | None, process_id: int | None):
    """(coordinator, num_processes, process_id) from flags, else the usual JAX environment
    variables; None when this is a single-process run. Raises ValueError naming what is wrong."""
    coordinator = coordinator or os.environ.get(ENV_COORDINATOR) or None
    if num_processes is None and os.environ.get(ENV_NUM_PROCESSES):
        num_processes = int(os.environ[ENV_NUM_PROCESSES])
    if process_id is None and os.environ.get(ENV_PROCESS_ID):
        process_id = int(os.environ[ENV_PROCESS_ID])
    if coordinator is None and num_processes in (None, 1):
        return None
    if coordinator is None or num_processes is None or process_id is None:
        raise ValueError("a multi-process run needs --coordinator HOST:PORT, --num-processes N and --process-id I "
                         f"(or {ENV_COORDINATOR}, {ENV_NUM_PROCESSES}, {ENV_PROCESS_ID})")
    if ":" not in coordinator:
        raise ValueError(f"--coordinator must be HOST:PORT, got {coordinator!r}")
    if not 1 <= num_processes <= 4096:
        raise ValueError(f"--num-processes must be in [1, 4096], got {num_processes}")
    if not 0 <= process_id < num_processes:
        raise ValueError(f"--process-id must be in [0, num_processes - 1 = {num_processes - 1}], got {process_id}")
    return coordinator, num_processes, process_id


def initialize(coordinator: str, num_processes: int, process_id: int) -> None:
    """Join the job (call before any other JAX work in this process)."""
    import jax

    jax.config.update("jax_cpu_collectives_implementation", "gloo")
    jax.distributed.initialize(coordinator_address=coordinator, num_processes=num_processes, process_id=process_id)


def parse_cores(text: str) -> set[int]:
    """"0,2-3" -> {0, 2, 3}; ValueError naming the flag otherwise."""
    cores = set()
    try:
        for part in text.split(","):
            lo, _, hi = part.partition("-")
            cores.update(range(int(lo), int(hi or lo) + 1))
    except ValueError:
        raise ValueError(f"--cpu-cores must be a list like 0,2-3, got {text!r}") from None
    available = os.sched_getaffinity(0)
    if not cores or not cores <= available:
        raise ValueError(f"--cpu-cores must be a non-empty subset of this process's cores {sorted(available)}, "
                         f"got {sorted(cores)}")
    return cores


DEVICE_COUNT_FLAG = "--xla_force_host_platform_device_count"


def auto_cpu_devices(num_envs: int, minibatch_size: int, cores: int | None = None) -> int:
    """The most CPU devices, at most one per core, that split `num_envs` and `minibatch_size` evenly."""
    cores = len(os.sched_getaffinity(0)) if cores is None else cores
    return max(d for d in range(1, max(1, cores) + 1) if num_envs % d == 0 and minibatch_size % d == 0)


def request_cpu_devices(n: int) -> bool:
    """Ask XLA for `n` CPU devices in this process (effective only before JAX starts its backend;
    a device count already in $XLA_FLAGS wins). True if the request was made."""
    from jax._src import xla_bridge  # no public way to ask whether the backend has started

    flags = os.environ.get("XLA_FLAGS", "")
    if DEVICE_COUNT_FLAG in flags or xla_bridge.backends_are_initialized():
        return False
    os.environ["XLA_FLAGS"] = f"{flags} {DEVICE_COUNT_FLAG}={n}".strip()
    return True


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def core_shares(n: int, cores: list[int] | None = None) -> list[set[int]]:
    """`n` disjoint, near-equal sets of this process's CPU cores (shared round-robin when n > cores)."""
    cores = sorted(os.sched_getaffinity(0)) if cores is None else list(cores)
    if n <= len(cores):
        return [set(cores[i * len(cores) // n:(i + 1) * len(cores) // n]) for i in range(n)]
    return [{cores[i % len(cores)]} for i in range(n)]


def describe_exit(code: int) -> str:
    """A child's exit in words: "was killed by SIGKILL" (Popen's negative codes) or "exited with status 3"."""
    if code < 0:
        try:
            return f"was killed by {signal.Signals(-code).name}"
        except ValueError:
            return f"was killed by signal {-code}"
    return f"exited with status {code}"


def shell_status(code: int) -> int:
    """The exit status a shell reports for a child's code: 128 + N when killed by signal N."""
    return 128 - code if code < 0 else code


def _first_failure(procs, logs, folder: str = "RUN_FOLDER") -> int | None:
    """The exit status of the job once a child failed (the others terminated: they would wait for it in a
    collective forever), 0 once all succeeded, None while any runs. The child named is the cause: of those found
    failed in one poll, one killed by a signal before one that exited with an error (a survivor's own error, e.g.
    Gloo's "connection closed", is a consequence); its log's tail and one line saying what happened are printed."""
    codes = [p.poll() for p in procs]
    failed = [(i, c) for i, c in enumerate(codes) if c not in (None, 0)]
    if not failed:
        return 0 if all(c == 0 for c in codes) else None
    i, code = min(failed, key=lambda f: (f[1] >= 0, f[0]))
    for p in procs:
        if p.poll() is None:
            p.terminate()
    if logs[i] is not None:
        logs[i].seek(0)
        tail = logs[i].read().decode(errors="replace")[-3000:]
        if tail.strip():
            print(f"process {i}'s last output:\n{tail}", file=sys.stderr)
    print(f"jaxclass: process {i} of {len(procs)} {describe_exit(code)}, so the job stopped (the other processes "
          f"were ended); {folder} keeps its last checkpoint, if one was written: continue with --resume {folder} "
          "and the same --local-processes.", file=sys.stderr)
    return shell_status(code)


def _wait_after_interrupt(procs, grace_s: float = 30.0) -> None:
    """The children got the same SIGINT and checkpoint: give them `grace_s` to stop, then kill."""
    deadline = time.time() + grace_s
    for p in procs:
        try:
            p.wait(max(0.1, deadline - time.time()))
        except subprocess.TimeoutExpired:
            p.kill()


def spawn_local(argv: list[str], n: int, module: str = "jaxclass.train", folder: str = "RUN_FOLDER",
                env: dict | None = None) -> int:
    """Run `python -m module argv --coordinator ... --process-id i` for i < n on this machine (in environment
    `env`, default this process's); `folder` (the run folder) is named in the resume command printed when one fails."""
    address = f"127.0.0.1:{free_port()}"
    shares = core_shares(n)
    procs, logs = [], []
    try:
        for i in range(n):
            cmd = [sys.executable, "-m", module, *argv, "--coordinator", address, "--num-processes", str(n),
                   "--process-id", str(i), "--cpu-cores", ",".join(map(str, sorted(shares[i])))]
            log = None if i == 0 else tempfile.TemporaryFile()
            logs.append(log)
            # no preexec_fn: forking a process whose JAX runtime has started threads is unsafe; the
            # child pins itself (--cpu-cores) before starting its own
            procs.append(subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT if log else None, env=env))
        while (code := _first_failure(procs, logs, folder)) is None:
            time.sleep(0.2)
        return code
    except KeyboardInterrupt:
        _wait_after_interrupt(procs)
        return 130
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
        for log in logs:
            if log is not None:
                log.close()
