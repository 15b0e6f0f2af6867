"""What keeping the C heap (`jaxclass.cli.host_heap`) buys `python -m jaxclass.train`, side by side in one run.

    python benchmarks/host_heap.py [--workloads dagger,ppo] [--dagger-updates 4] [--ppo-updates 8]

Runs the CLI users run twice per round, `JAXCLASS_KEEP_HEAP=0` (glibc's malloc as it comes) and the
default (the heap kept), each pinned to its own core and at the same time, so both see the same machine;
the second round swaps their cores. Workloads:
  dagger  a held-label DAgger round around the shipped `attention_exit` (issue 28's rounds: search
          teacher 8 x 12 around the student, 20-40 targets, 4,096 steps per update, one update per chunk);
  ppo     train_throughput's: `--preset paper`, exactly 12 targets, 16,000 steps per update.
The two cores of a small VM need not be equally fast, so each variant is compared with the other on the
same core (the geometric mean over cores is the figure). Per run: the rate of the stage's last progress
line (the first chunk, which compiles, excluded), and from
the process's own resource usage (`os.wait4`) its minor page faults per second and the share of its CPU
time spent in the kernel. Writes `benchmarks/results/host_heap-<backend>.json` and `.txt`.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
import numpy as np  # noqa: E402

from benchmarks import machine  # noqa: E402
from benchmarks.train_throughput import RATE  # noqa: E402

VARIANTS = (("default-malloc", "0"), ("keep-heap", "1"))  # (name, JAXCLASS_KEEP_HEAP)


def workload_args(name: str, updates: int) -> tuple[list[str], str]:
    """(CLI flags, the progress-line prefix of the timed stage) of a workload."""
    if name == "dagger":
        return (["--preset", "distill", "--network", "attention", "--net", "init_from=attention_exit",
                 "--net", "init_seed=0", "--teacher", "search", "--teacher-prior", "student",
                 "--teacher-setting", "samples=8", "--teacher-setting", "horizon=12",
                 "--teacher-setting", "perturb_space=raw", "--teacher-setting", "perturb_shape=hold",
                 "--label-weight", "search_gain", "--distill-steps", str(4096 * updates),
                 "--distill-learning-rate", "2.5e-5", "--phases", "4096:20:40", "--learning-rate", "1e-5",
                 "--updates-per-chunk", "1", "--stop-after", str(updates), "--closing-episodes", "0"], "[distill")
    if name == "ppo":
        return (["--preset", "paper", "--teacher", "", "--distill-steps", "0", "--phases", f"{16000 * updates}:12:12",
                 "--updates-per-chunk", "2", "--closing-episodes", "0"], "[")
    raise ValueError(f"--workloads: unknown workload {name!r} (dagger, ppo)")


def start(args: list[str], core: int, keep: str, out: Path) -> tuple[subprocess.Popen, Path, float]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("MALLOC_")}
    env["JAXCLASS_KEEP_HEAP"] = keep
    log = out.with_suffix(".log")
    with open(log, "w") as f:
        p = subprocess.Popen([sys.executable, "-m", "jaxclass.train", *args, "--cpu-cores", str(core), "--out", str(out)],
                             stdout=f, stderr=subprocess.STDOUT, env=env)
    return p, log, time.perf_counter()


def reap(procs: list[subprocess.Popen]) -> list[tuple[int, object, float]]:
    """Wait for all runs; per run (exit status, its rusage, the moment it ended), in the order given.

    Polls each with WNOHANG so a run that ends first gets its own end time, not the time its partner ended (its
    faults per second are over its own lifetime).
    """
    done: dict[int, tuple[int, object, float]] = {}
    while len(done) < len(procs):
        for p in procs:
            if p.pid not in done:
                pid, status, usage = os.wait4(p.pid, os.WNOHANG)
                if pid:
                    done[p.pid] = (status, usage, time.perf_counter())
        if len(done) < len(procs):
            time.sleep(0.2)
    return [done[p.pid] for p in procs]


def finish(p: subprocess.Popen, log: Path, t0: float, prefix: str, status: int, usage, t1: float) -> dict:
    """A reaped run's rate, faults per second of its own lifetime and kernel share (from its own rusage)."""
    wall = t1 - t0
    p.returncode = os.waitstatus_to_exitcode(status)
    text = log.read_text()
    if p.returncode != 0:
        raise RuntimeError(f"jaxclass.train failed ({p.returncode}):\n{text[-3000:]}")
    rates = [m for line in text.splitlines() if line.startswith(prefix) for m in RATE.findall(line)]
    if len(rates) < 2:
        raise RuntimeError(f"need at least 2 progress lines (the first includes compilation), got:\n{text[-2000:]}")
    cpu = usage.ru_utime + usage.ru_stime
    return {"env_steps_per_s": float(rates[-1].replace(",", "")), "minor_faults_per_s": usage.ru_minflt / wall,
            "kernel_share": usage.ru_stime / cpu, "wall_s": wall}


def _checked(args, ap) -> tuple[list, list, dict]:
    """(cores, workload names, their train flags) of the arguments; ap.error on bad ones."""
    cores = sorted(os.sched_getaffinity(0))
    if len(cores) < 2:
        ap.error("needs two cores (the two variants run side by side, one per core)")
    names = [w.strip() for w in args.workloads.split(",") if w.strip()]
    try:
        flags = {w: workload_args(w, args.dagger_updates if w == "dagger" else args.ppo_updates) for w in names}
    except ValueError as err:
        ap.error(str(err))
    if args.dagger_updates < 2 or args.ppo_updates < 4:
        ap.error("--dagger-updates must be >= 2 and --ppo-updates >= 4 (the first chunk is not timed)")
    return cores, names, flags


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workloads", default="dagger,ppo")
    ap.add_argument("--dagger-updates", type=int, default=4, help="DAgger updates per run (the first not timed)")
    ap.add_argument("--ppo-updates", type=int, default=8, help="PPO updates per run (the first chunk of 2 not timed)")
    ap.add_argument("--rounds", type=int, default=2, help="side-by-side rounds, the cores swapped each round")
    ap.add_argument("--out", type=Path, default=Path(__file__).resolve().parent / "results")
    args = ap.parse_args(argv)
    cores, names, flags = _checked(args, ap)
    info = machine.describe()
    print(f"machine: {machine.headline(info)}", flush=True)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for w in names:
            cli, prefix = flags[w]
            for r in range(args.rounds):
                pair = [(name, keep, cores[(i + r) % 2]) for i, (name, keep) in enumerate(VARIANTS)]
                running = [(name, core, *start(cli, core, keep, Path(tmp) / f"{w}-{name}-{r}")) for name, keep, core in pair]
                ends = reap([p for _, _, p, _, _ in running])
                for (name, core, p, log, t0), end in zip(running, ends):
                    row = {"workload": w, "variant": name, "round": r, "core": core,
                           **finish(p, log, t0, prefix, *end)}
                    rows.append(row)
                    print(f"  {w:<7} round {r} {name:<15} core {core}: {row['env_steps_per_s']:>8,.0f} steps/s, "
                          f"{row['minor_faults_per_s']:>8,.0f} minor faults/s, kernel {row['kernel_share']:.0%}",
                          flush=True)
    lines = [f"machine: {machine.headline(info)}",
             "python -m jaxclass.train, JAXCLASS_KEEP_HEAP=0 (default-malloc) and =1 (keep-heap) side by side, one "
             "core each, cores swapped between rounds",
             f"{'workload':<8} {'variant':<15} {'steps/s (rounds)':>40} {'faults/s':>9} {'kernel':>7} {'vs default':>10}"]
    summary = {}
    for w in names:
        mine = [x for x in rows if x["workload"] == w]
        by = {name: [x for x in mine if x["variant"] == name] for name, _ in VARIANTS}
        # the two cores differ in speed (measured up to 30%): each variant against the other on the same core
        per_core = {}
        for c in cores[:2]:
            rate = {name: [x["env_steps_per_s"] for x in by[name] if x["core"] == c] for name, _ in VARIANTS}
            if rate["default-malloc"] and rate["keep-heap"]:
                per_core[c] = (sum(rate["keep-heap"]) / len(rate["keep-heap"])) / (
                    sum(rate["default-malloc"]) / len(rate["default-malloc"]))
        ratios = list(per_core.values())
        summary[w] = {"keep_over_default_per_core": per_core,
                      "keep_over_default_geomean": float(np.prod(ratios) ** (1 / len(ratios))) if ratios else None}
        for name, _ in VARIANTS:
            xs = by[name]
            rates = " / ".join(f"{x['env_steps_per_s']:,.0f} (core {x['core']})" for x in xs)
            g = summary[w]["keep_over_default_geomean"]
            vs = (f"{g:.2f}x" if g else "n/a") if name == "keep-heap" else "1.00x"
            lines.append(f"{w:<8} {name:<15} {rates:>40} {sum(x['minor_faults_per_s'] for x in xs) / len(xs):>9,.0f} "
                         f"{sum(x['kernel_share'] for x in xs) / len(xs):>6.0%} {vs:>10}")
        lines.append(f"{w:<8} keep-heap over default on the same core: "
                     + ", ".join(f"core {c} {r:.2f}x" for c, r in per_core.items()))
    text = "\n".join(lines)
    print(text)
    path = machine.write_result(args.out, "host_heap", info, {"rows": rows, "summary": summary}, text)
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
