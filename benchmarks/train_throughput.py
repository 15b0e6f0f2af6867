"""PPO training speed of `python -m jaxclass.train` itself, one process per core against one core.

    python benchmarks/train_throughput.py [--preset paper] [--targets 12] [--updates 8]
                                          [--updates-per-chunk 2] [--split]

Runs the CLI users run (`python -m jaxclass.train --preset paper --phases STEPS:T:T`, exactly
`--targets` targets, the paper's 16000 steps per update), side by side in one benchmark run:
  cli-1core     one process pinned to one core (`--cpu-cores`), the reference of every ratio;
  cli-1device   one process, one XLA device on all cores (`--cpu-devices 1`: XLA's own threads);
  cli-default   the CLI's default: one process, one XLA CPU device per core (`--cpu-devices auto`);
  cli-Nproc     `--local-processes N`, N = the number of cores (jax.distributed over Gloo);
  cli-bf16      the default with `--net matmul_dtype=bfloat16` (attention only: bfloat16 inputs to
                the network's 64-wide products, an opt-in setting, docs/training.md);
and, right after cli-default, times the compiled chunk that the default CLI runs
(`jaxclass.train.build`, imported, not rebuilt, on the same devices, as many chunks as the CLI
run times, total steps over total time) in this process, to check that the CLI's progress line
reports what its program does (they should agree within 10%). A CLI figure is the rate its last
progress line prints (steps since the end of the first chunk, so compilation is excluded;
checkpoints and metrics included). `--split`
adds the share of environment, inference and update time in one update (`jaxclass.ppo.make_trainer`
parts, same config). Writes `benchmarks/results/train_throughput-<backend>.json` and `.txt`.
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from benchmarks import machine  # noqa: E402

RATE = re.compile(r"update\s+\d+\s+steps\s+[\d,]+\s+([\d,]+) steps/s")


def cli_rate(args: list[str], out: Path, env=None) -> tuple[float, str]:
    """Steps/s of the last progress line of `python -m jaxclass.train args --out out`."""
    p = subprocess.run([sys.executable, "-m", "jaxclass.train", *args, "--out", str(out)], capture_output=True,
                       text=True, env=env)
    if p.returncode != 0:
        raise RuntimeError(f"jaxclass.train {' '.join(args)} failed:\n{p.stdout[-2000:]}{p.stderr[-2000:]}")
    rates = RATE.findall(p.stdout)
    if len(rates) < 2:
        raise RuntimeError(f"need at least 2 progress lines (the first includes compilation), got:\n{p.stdout[-2000:]}")
    return float(rates[-1].replace(",", "")), p.stdout


def chunk_rate(config, chunks: int) -> float:
    """Steps/s of `jaxclass.train.build`'s chunk, the program the CLI runs: `chunks` chunks back to
    back after the compiling one, total steps over total time (how the CLI's progress line counts;
    a best-of figure would read faster than any CLI run on a machine whose speed drifts)."""
    import jax

    from jaxclass import train

    phase = config.ppo.phases[0]
    fresh, _, chunk = train.build(config, phase)
    ts = fresh(train.seed_keys(config, 0))
    ts, _ = jax.block_until_ready(chunk(ts))  # compile
    t0 = time.perf_counter()
    for _ in range(chunks):
        ts, _ = jax.block_until_ready(chunk(ts))
    return chunks * config.ppo.updates_per_chunk * config.ppo.steps_per_update * config.run.num_seeds / (time.perf_counter() - t0)


def split(config, targets: int, repeats: int = 2) -> dict:
    """Seconds of env / inference / update in one update of the same config (diagnosis only)."""
    import jax

    from jaxclass import nets
    from jaxclass.ppo import make_trainer
    from jaxclass.sim import reset, step_batch

    env_params = config.env_for(config.ppo.phases[0])
    net = nets.make(config.network.name, config.network.config)  # the Network, as jaxclass.train passes it (its batched form)
    tr = make_trainer(config.ppo, env_params, reset, net, net.init, env_params.obs_dim, step_batch=step_batch)
    ts = jax.jit(tr.init)(jax.random.PRNGKey(0))
    n, t_len = config.ppo.num_envs, config.ppo.rollout_steps

    @jax.jit
    def env_only(ts):
        def body(s, k):
            ka, ks = jax.random.split(k)
            a = jax.random.uniform(ka, (n, 3), minval=-1, maxval=1)
            _, s, r, *_ = step_batch(jax.random.split(ks, n), s, a, env_params)
            return s, r
        return jax.lax.scan(body, ts.env_state, jax.random.split(ts.key, t_len))

    def best(fn):
        jax.block_until_ready(fn(ts))
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            jax.block_until_ready(fn(ts))
            times.append(time.perf_counter() - t0)
        return min(times)

    t_env, t_roll, t_full = best(env_only), best(jax.jit(lambda s: tr.rollout(s)[1:])), best(jax.jit(tr.update))
    return {"env_s": t_env, "inference_s": max(t_roll - t_env, 0.0), "update_s": max(t_full - t_roll, 0.0),
            "total_s": t_full}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--preset", default="paper")
    ap.add_argument("--targets", type=int, default=12)
    ap.add_argument("--updates", type=int, default=8, help="updates per CLI run (the first chunk is not timed)")
    ap.add_argument("--updates-per-chunk", type=int, default=2)
    ap.add_argument("--processes", type=int, default=len(os.sched_getaffinity(0)))
    ap.add_argument("--split", action="store_true")
    ap.add_argument("--out", type=Path, default=Path(__file__).resolve().parent / "results")
    args = ap.parse_args(argv)
    from jaxclass.ppo import DistillConfig, Phase
    from jaxclass.train.config import PRESETS

    if args.preset not in PRESETS:
        ap.error(f"--preset must be one of {sorted(PRESETS)}, got {args.preset!r}")
    if args.updates < 2 * args.updates_per_chunk:
        ap.error(f"--updates ({args.updates}) must be at least 2 chunks of --updates-per-chunk ({args.updates_per_chunk})")
    try:
        base = PRESETS[args.preset]
        phases = (Phase(args.updates * base.ppo.steps_per_update, args.targets, args.targets),)
        config = base.replace(distill=DistillConfig(),
                              ppo=base.ppo.replace(updates_per_chunk=args.updates_per_chunk, phases=phases))
    except ValueError as err:
        ap.error(str(err))
    from jaxclass.train import launch

    devices = launch.auto_cpu_devices(config.ppo.num_envs, config.ppo.minibatch_size)
    cli_env = dict(os.environ)  # the CLIs choose their own devices
    launch.request_cpu_devices(devices)  # what the CLI's default asks for, before JAX starts here
    info = machine.describe()
    print(f"machine: {machine.headline(info)}")
    print(f"config: --preset {args.preset}, {args.targets} targets, {config.ppo.num_envs} envs x {config.ppo.rollout_steps} "
          f"steps = {config.ppo.steps_per_update:,} steps/update, minibatch {config.ppo.minibatch_size}, "
          f"{config.ppo.num_epochs} epochs, {args.updates} updates per run", flush=True)
    common = ["--preset", args.preset, "--teacher", "", "--distill-steps", "0",
              "--phases", f"{config.ppo.phases[0].steps}:{args.targets}:{args.targets}",
              "--updates-per-chunk", str(args.updates_per_chunk)]
    cores = sorted(os.sched_getaffinity(0))
    runs = [("cli-1core", f"python -m jaxclass.train ... --cpu-cores {cores[0]}", ["--cpu-cores", str(cores[0])]),
            ("cli-1device", f"python -m jaxclass.train ... --cpu-devices 1 ({len(cores)} cores)",
             ["--cpu-devices", "1"]),
            ("cli-default", f"python -m jaxclass.train ... (default: {devices} CPU devices)", []),
            (f"cli-{args.processes}proc", f"python -m jaxclass.train ... --local-processes {args.processes}",
             ["--local-processes", str(args.processes)])]
    if config.network.name == "attention":
        runs.append(("cli-bf16", "python -m jaxclass.train ... --net matmul_dtype=bfloat16 (default devices)",
                     ["--net", "matmul_dtype=bfloat16"]))
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, what, extra in runs:
            rate, _ = cli_rate(common + extra, Path(tmp) / name, env=cli_env)
            rows.append({"name": name, "what": what, "env_steps_per_s": rate})
            print(f"  {name:<12} {rate:>9,.0f} steps/s   {what}", flush=True)
            if name == "cli-default":  # right after it, so that machine drift between the two is small
                chunk = chunk_rate(config, args.updates // args.updates_per_chunk - 1)  # the chunks a CLI run times
                print(f"  {'chunk':<12} {chunk:>9,.0f} steps/s", flush=True)
    rows.append({"name": "chunk", "what": f"jaxclass.train.build chunk timed in this process ({devices} CPU devices)",
                 "env_steps_per_s": chunk})
    ref = rows[0]["env_steps_per_s"]
    lines = [f"machine: {machine.headline(info)}",
             f"python -m jaxclass.train --preset {args.preset}, exactly {args.targets} targets, "
             f"{config.ppo.steps_per_update:,} steps/update, minibatch {config.ppo.minibatch_size}, "
             f"{config.ppo.num_epochs} epochs",
             f"{'run':<12} {'env steps/s':>12} {'vs 1 core':>9}  what"]
    for r in rows:
        r["vs_one_core"] = r["env_steps_per_s"] / ref
        lines.append(f"{r['name']:<12} {r['env_steps_per_s']:>12,.0f} {r['vs_one_core']:>8.2f}x  {r['what']}")
    agree = rows[2]["env_steps_per_s"] / chunk
    lines.append(f"CLI progress line / its compiled chunk timed alone (default devices): {agree:.2f} (bar: within 10%)")
    extra = {}
    if args.split:
        parts = split(config, args.targets)
        extra["split"] = parts
        lines.append("one update, one process: " + ", ".join(
            f"{k[:-2]} {v:.3f} s ({100 * v / parts['total_s']:.0f}%)" for k, v in parts.items() if k != "total_s"))
    text = "\n".join(lines)
    print(text)
    path = machine.write_result(args.out, "train_throughput", info, {
        "config": config.to_dict(), "targets": args.targets, "updates_per_run": args.updates, "rows": rows,
        "cli_over_chunk": agree, **extra}, text=text)
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
