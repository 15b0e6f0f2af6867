"""MPC speed and tracking quality.

    python benchmarks/mpc_benchmark.py [--repeats 50]

(a) per-step solve time of `mpc_step` (jit, warm-started) for 1, 64 and 1024 drones: median and
    p95 over `--repeats` calls after warm-up, on one device and split over one XLA CPU device per
    core (`jaxclass.mpc.batch_mpc_step`), side by side, for each prediction model
    (`MPCParams.integrator`: "midpoint", the default, and "rk4");
(b) closed-loop tracking from 32 random starts (up to 3 m and 3 rad away) to a hover goal over
    5 s: final error, settling time (position within 0.1 m and yaw within 5 deg for good) for the
    MPC with each prediction model (the simulated drone integrates with RK4 in every run), the
    LQR of the model linearised about hover (same stage weights, inputs unbounded, so it may
    violate the box), and that LQR saturated to the box; maximum input-box violation.
Writes `benchmarks/results/mpc_benchmark-<backend>.json` and `.txt`.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from benchmarks import machine  # noqa: E402
from jaxclass.train import launch  # noqa: E402
from jaxclass.mpc import (MPCParams, QuadrotorParams, batch_mpc_step, closed_loop, hover_state,  # noqa: E402
                          init_solver, mpc_step)
from jaxclass.mpc.lqr import closed_loop_lqr, gain  # noqa: E402

Q, M = QuadrotorParams(), MPCParams()
RK4, MIDPOINT = M.replace(integrator="rk4"), M.replace(integrator="midpoint")
MODELS = {"midpoint": MIDPOINT, "rk4": RK4}


def solve_times(n: int, repeats: int, split: bool = False, mpc: MPCParams = M) -> dict:
    rng = np.random.default_rng(0)
    x = jnp.asarray(np.stack([np.asarray(hover_state(np.r_[rng.uniform(-3, 3, 2), 4.0], rng.uniform(-3, 3)))
                              for _ in range(n)]), jnp.float32)
    goal = jnp.tile(jnp.array([[0.0, 0.0, 4.0, 0.0]]), (n, 1))
    s = jax.vmap(lambda _: init_solver(mpc))(jnp.arange(n))
    if split:  # jaxclass.mpc.batch_mpc_step: the drones split over every local device
        step = batch_mpc_step(Q, mpc)
        f = lambda s, x, goal, q, m: step(s, x, goal)
    else:  # one device
        f = jax.jit(jax.vmap(mpc_step, in_axes=(0, 0, 0, None, None)), static_argnums=(3, 4))
    for _ in range(3):
        u, s = f(s, x, goal, Q, mpc)
    jax.block_until_ready(u)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        u, s = f(s, x, goal, Q, mpc)
        np.asarray(u)
        times.append(time.perf_counter() - t0)
    return {"median_ms": 1e3 * float(np.median(times)), "p95_ms": 1e3 * float(np.percentile(times, 95))}


def tracking(n: int = 32, steps: int = 100) -> dict:
    rng = np.random.default_rng(1)
    x0 = jnp.asarray(np.stack([np.asarray(hover_state(np.r_[rng.uniform(-3, 3, 2), 4 + rng.uniform(-.5, .5)],
                                                      rng.uniform(-3, 3))) for _ in range(n)]), jnp.float32)
    goal = jnp.tile(jnp.array([[0.0, 0.0, 4.0, 0.0]]), (n, 1))
    u_max = np.asarray(Q.u_max, np.float32)
    k = gain(Q, M)
    runs = {
        "mpc_midpoint": jax.jit(jax.vmap(lambda x, g: closed_loop(x, g, steps, Q, MIDPOINT)[:2]))(x0, goal),
        "mpc_rk4": jax.jit(jax.vmap(lambda x, g: closed_loop(x, g, steps, Q, RK4)[:2]))(x0, goal),
        "lqr": jax.jit(jax.vmap(lambda x, g: closed_loop_lqr(x, g, steps, Q, k=k)))(x0, goal),
        "saturated_lqr": jax.jit(jax.vmap(lambda x, g: closed_loop_lqr(x, g, steps, Q, k=k, saturate=True)))(x0, goal),
    }
    out = {}
    for name, (xs, us) in runs.items():
        xs, us = np.asarray(xs), np.asarray(us)
        pos = np.linalg.norm(xs[..., :3] - np.asarray(goal[:, None, :3]), axis=-1)
        yaw = np.degrees(np.abs((xs[..., 8] + np.pi) % (2 * np.pi) - np.pi))
        ok = (pos < 0.1) & (yaw < 5.0)
        settle = [next((t for t in range(steps) if ok[i, t:].all()), None) for i in range(n)]
        settled = [t * Q.tau_l for t in settle if t is not None]
        out[name] = {"final_pos_err_m": float(pos[:, -1].mean()), "final_yaw_err_deg": float(yaw[:, -1].mean()),
                     "settled": f"{len(settled)}/{n}",
                     "settling_time_s_median": float(np.median(settled)) if settled else None,
                     "max_box_violation": float(np.max(np.maximum(np.abs(us) - u_max, 0.0) / u_max))}
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=50)
    ap.add_argument("--out", type=Path, default=Path(__file__).resolve().parent / "results")
    args = ap.parse_args(argv)
    launch.request_cpu_devices(len(os.sched_getaffinity(0)))  # one XLA device per core (before JAX starts)
    info = machine.describe()
    print(f"machine: {machine.headline(info)}")
    print(f"MPC: horizon {M.horizon} x {Q.tau_l} s, {M.iterations} Adam iterations per solve; "
          f"{jax.local_device_count()} local devices")
    head = (f"{'model':>9} {'drones':>7} {'1 device ms':>12} {'p95':>7}   "
            f"{str(jax.local_device_count()) + ' devices ms':>12} {'p95':>7}")
    print(head)
    lines = [head]
    times, split_times = {}, {}
    for model, mpc in MODELS.items():
        for n in (1, 64, 1024):
            key = f"{n}-{model}"
            times[key] = solve_times(n, args.repeats, mpc=mpc)
            split_times[key] = solve_times(n, args.repeats, split=True, mpc=mpc)
            lines.append(f"{model:>9} {n:>7} {times[key]['median_ms']:>12.2f} {times[key]['p95_ms']:>7.2f}   "
                         f"{split_times[key]['median_ms']:>12.2f} {split_times[key]['p95_ms']:>7.2f}")
            print(lines[-1], flush=True)
    track = tracking()
    lines.append(f"{'controller':<14} {'final m':>8} {'final deg':>9} {'settled':>8} {'settle s':>9} {'box viol.':>10}")
    print(lines[-1])
    for name, r in track.items():
        st = "n/a" if r["settling_time_s_median"] is None else f"{r['settling_time_s_median']:.2f}"
        lines.append(f"{name:<14} {r['final_pos_err_m']:>8.3f} {r['final_yaw_err_deg']:>9.2f} {r['settled']:>8} {st:>9}"
                     f" {r['max_box_violation']:>10.3f}")
        print(lines[-1])
    path = machine.write_result(args.out, "mpc_benchmark", info,
                                {"solve_times": times, "solve_times_all_devices": split_times,
                                 "local_devices": jax.local_device_count(), "tracking": track},
                                text="\n".join([f"machine: {machine.headline(info)}",
                                                 f"MPC: horizon {M.horizon} x {Q.tau_l} s, {M.iterations} Adam "
                                                 f"iterations per solve"] + lines))
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
