"""Environment steps per second: `jit(vmap(step))` against the vectorised NumPy peer, one run.

    python benchmarks/env_throughput.py [--envs 1,64,1024,4096] [--targets 1,12,40] [--seconds 2]
    python benchmarks/env_throughput.py --drones 1,2,4 [--envs 64,1024] [--targets 12,40]

Random-action rollouts with auto-reset, full step (physics, occlusion, classifier, conflation,
reward, observation). JAX runs `lax.scan` over a chunk of steps (compilation excluded), once with
`jax.vmap(step)` (resets every episode's candidate fresh state each step) and once with
`step_batch` (resets only the finished ones, identical results); NumPy loops over
`benchmarks/numpy_env.step`, which also resets only the finished episodes. Each side is timed
for at least `--seconds` of wall time.
Prints a table, writes `benchmarks/results/env_throughput-<backend>.json`.

`--drones`: a team of K drones instead (`jaxclass.sim.team.team_step`, vmapped, random joint
actions), team steps/s at each K beside the one-drone `step` in the same run (written as
`env_throughput_team-<backend>.json`); the NumPy peer has one drone only.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import jax
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from benchmarks import machine, numpy_env  # noqa: E402
from jaxclass.sim import EnvParams, reset, step, step_batch  # noqa: E402
from jaxclass.sim.team import team_reset, team_step  # noqa: E402


def _jax_rollout(params: EnvParams, n_envs: int, chunk: int, batched: bool):
    if batched:
        def v_step(keys, state, actions, params):
            return step_batch(keys, state, actions, params)
    else:
        v_step = jax.vmap(step, in_axes=(0, 0, 0, None))

    @jax.jit
    def run(key, state):
        def body(state, k):
            ka, ks = jax.random.split(k)
            a = jax.random.uniform(ka, (n_envs, 3), minval=-1.0, maxval=1.0)
            obs, state, r, *_ = v_step(jax.random.split(ks, n_envs), state, a, params)
            return state, r[0]

        return jax.lax.scan(body, state, jax.random.split(key, chunk))

    return run


def time_jax(params: EnvParams, n_envs: int, seconds: float, batched: bool) -> float:
    _, state = jax.jit(jax.vmap(reset, in_axes=(0, None)), static_argnums=1)(
        jax.random.split(jax.random.PRNGKey(0), n_envs), params)
    chunk = int(np.clip(200_000 // n_envs, 10, 1000))
    return _steps_per_s(_jax_rollout(params, n_envs, chunk, batched), state, chunk * n_envs, seconds)


def _steps_per_s(run, state, steps_per_call: int, seconds: float) -> float:
    """Episode steps/s of `run(key, state) -> (state, _)` (one chunk per call), compilation and a
    warm-up call excluded, timed for at least `seconds`."""
    key = jax.random.PRNGKey(1)
    state, _ = jax.block_until_ready(run(key, state))  # compile + warm up
    steps, t0 = 0, time.perf_counter()
    while True:
        key, k = jax.random.split(key)
        state, _ = jax.block_until_ready(run(k, state))
        steps += steps_per_call
        if time.perf_counter() - t0 >= seconds:
            return steps / (time.perf_counter() - t0)


def time_team(params: EnvParams, n_envs: int, seconds: float) -> float:
    """Team steps/s of `jax.vmap(team_step)` with random joint actions (the same harness as `time_jax`)."""
    k_drones = params.num_drones
    _, state = jax.jit(jax.vmap(team_reset, in_axes=(0, None)), static_argnums=1)(
        jax.random.split(jax.random.PRNGKey(0), n_envs), params)
    chunk = int(np.clip(200_000 // n_envs, 10, 1000))
    v_step = jax.vmap(team_step, in_axes=(0, 0, 0, None))

    @jax.jit
    def run(key, state):
        def body(state, k):
            ka, ks = jax.random.split(k)
            a = jax.random.uniform(ka, (n_envs, k_drones, 3), minval=-1.0, maxval=1.0)
            obs, state, r, *_ = v_step(jax.random.split(ks, n_envs), state, a, params)
            return state, r[0]

        return jax.lax.scan(body, state, jax.random.split(key, chunk))

    return _steps_per_s(run, state, chunk * n_envs, seconds)


def main_team(args, info) -> int:
    print(f"{'targets':>7} {'envs':>6} {'step/s (1 drone)':>17}" + "".join(f" {f'team K={k}/s':>13} {'ratio':>6}"
                                                                         for k in args.drones))
    rows = []
    for m in args.targets:
        for n in args.envs:
            base = time_jax(EnvParams(max_targets=m, min_targets=m), n, args.seconds, batched=False)
            row = {"targets": m, "num_envs": n, "jax_vmap_step_steps_per_s": base, "team": {}}
            line = f"{m:>7} {n:>6} {base:>17,.0f}"
            for k in args.drones:
                t = time_team(EnvParams(max_targets=m, min_targets=m, num_drones=k), n, args.seconds)
                row["team"][str(k)] = {"team_steps_per_s": t, "drone_steps_per_s": t * k, "ratio_to_one_drone_step": t / base}
                line += f" {t:>13,.0f} {t / base:>5.2f}x"
            rows.append(row)
            print(line, flush=True)
    path = machine.write_result(args.out, "env_throughput_team", info, {"seconds_per_cell": args.seconds, "rows": rows})
    print(f"wrote {path}")
    return 0


def time_numpy(params: EnvParams, n_envs: int, seconds: float) -> float:
    rng = np.random.default_rng(0)
    state = numpy_env.reset(rng, n_envs, params)
    numpy_env.step(rng, state, rng.uniform(-1, 1, (n_envs, 3)), params)  # warm up
    steps, t0 = 0, time.perf_counter()
    while True:
        _, state, *_ = numpy_env.step(rng, state, rng.uniform(-1, 1, (n_envs, 3)).astype(np.float32), params)
        steps += n_envs
        if time.perf_counter() - t0 >= seconds:
            return steps / (time.perf_counter() - t0)


def _ints(text: str) -> list[int]:
    try:
        vals = [int(v) for v in text.split(",") if v]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated integers, got {text!r}")
    if not vals or min(vals) < 1:
        raise argparse.ArgumentTypeError(f"expected integers >= 1, got {text!r}")
    return vals


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--envs", type=_ints, default=[1, 64, 1024, 4096])
    ap.add_argument("--targets", type=_ints, default=[1, 12, 40])
    ap.add_argument("--seconds", type=float, default=2.0, help="minimum timed wall time per cell and side")
    ap.add_argument("--drones", type=_ints, help="time teams of these sizes instead (e.g. 1,2,4)")
    ap.add_argument("--out", type=Path, default=Path(__file__).resolve().parent / "results")
    args = ap.parse_args(argv)
    info = machine.describe()
    print(f"machine: {machine.headline(info)}")
    if args.drones:
        return main_team(args, info)
    print(f"{'targets':>7} {'envs':>6} {'vmap(step)/s':>14} {'step_batch/s':>14} {'numpy/s':>12}"
          f" {'vmap/numpy':>10} {'batch/numpy':>11}")
    rows = []
    for m in args.targets:
        params = EnvParams(max_targets=m, min_targets=m)  # exactly m targets: the cost is known
        for n in args.envs:
            j = time_jax(params, n, args.seconds, batched=False)
            b = time_jax(params, n, args.seconds, batched=True)
            p = time_numpy(params, n, args.seconds)
            rows.append({"targets": m, "num_envs": n, "jax_vmap_step_steps_per_s": j,
                         "jax_step_batch_steps_per_s": b, "numpy_steps_per_s": p,
                         "speedup_vmap_step": j / p, "speedup_step_batch": b / p})
            print(f"{m:>7} {n:>6} {j:>14,.0f} {b:>14,.0f} {p:>12,.0f} {j / p:>9.1f}x {b / p:>10.1f}x", flush=True)
    path = machine.write_result(args.out, "env_throughput", info, {"seconds_per_cell": args.seconds, "rows": rows})
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
