"""Soak: many environment steps under `step_batch` with hostile actions, checking that no state ever
turns non-finite and that the process's memory stays flat.

    python benchmarks/soak.py [--steps 100_000_000] [--envs 4096] [--targets 12] [--chunk 100]

Every step's actions are uniform in [-1, 1] with, per entry, 5% NaN, 2% +inf, 2% -inf and 5% scaled by
1e6 (far out of range). Each chunk of `--chunk` steps is one compiled `lax.scan`; after each, one
flag says whether every floating leaf of the state, the observation and the reward is finite.
Resident memory (VmRSS) is read after the first chunk (compiled and warm) and at the end; the
goal is that they agree within 5%. Prints a table, writes `benchmarks/results/soak-<backend>.json`.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import jax
import jax.numpy as jnp

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from benchmarks import machine  # noqa: E402
from jaxclass.sim import EnvParams, reset, step_batch  # noqa: E402


def rss_mb() -> float:
    """This process's resident memory (MB), from /proc/self/status."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return float("nan")


def hostile_actions(key, n_envs: int):
    """Actions (n_envs, 3): uniform in [-1, 1], with NaN, +-inf and 1e6-scaled entries mixed in."""
    ka, kc = jax.random.split(key)
    a = jax.random.uniform(ka, (n_envs, 3), minval=-1.0, maxval=1.0)
    u = jax.random.uniform(kc, (n_envs, 3))
    a = jnp.where(u < 0.05, jnp.nan, a)
    a = jnp.where((u >= 0.05) & (u < 0.07), jnp.inf, a)
    a = jnp.where((u >= 0.07) & (u < 0.09), -jnp.inf, a)
    return jnp.where((u >= 0.09) & (u < 0.14), a * 1e6, a)


def _all_finite(tree) -> jnp.ndarray:
    leaves = [x for x in jax.tree_util.tree_leaves(tree) if jnp.issubdtype(x.dtype, jnp.floating)]
    return jnp.all(jnp.stack([jnp.all(jnp.isfinite(x)) for x in leaves]))


def make_chunk(params: EnvParams, n_envs: int, chunk: int):
    @jax.jit
    def run(key, state):
        def body(carry, k):
            state, ok = carry
            ka, ks = jax.random.split(k)
            obs, state, r, *_ = step_batch(jax.random.split(ks, n_envs), state, hostile_actions(ka, n_envs), params)
            return (state, ok & _all_finite((state, obs, r))), None

        (state, ok), _ = jax.lax.scan(body, (state, jnp.bool_(True)), jax.random.split(key, chunk))
        return state, ok

    return run


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--steps", type=float, default=100_000_000, help="environment steps in all")
    ap.add_argument("--envs", type=int, default=4096)
    ap.add_argument("--targets", type=int, default=12)
    ap.add_argument("--chunk", type=int, default=100, help="steps per compiled scan")
    ap.add_argument("--out", type=Path, default=Path(__file__).resolve().parent / "results")
    args = ap.parse_args(argv)
    params = EnvParams(min_targets=args.targets, max_targets=args.targets)
    _, state = jax.jit(jax.vmap(reset, in_axes=(0, None)), static_argnums=1)(
        jax.random.split(jax.random.PRNGKey(0), args.envs), params)
    run = make_chunk(params, args.envs, args.chunk)
    per_chunk = args.envs * args.chunk
    n_chunks = max(2, int(round(args.steps / per_chunk)))
    key = jax.random.PRNGKey(1)
    state, ok = run(jax.random.fold_in(key, 0), state)
    bad_chunks = 0 if bool(ok) else 1
    rss_start, t0 = rss_mb(), time.perf_counter()
    for i in range(1, n_chunks):
        state, ok = run(jax.random.fold_in(key, i), state)
        bad_chunks += 0 if bool(ok) else 1
        if i % max(1, n_chunks // 10) == 0:
            print(f"  {i * per_chunk:>13,} steps  rss {rss_mb():7.1f} MB  non-finite chunks {bad_chunks}", flush=True)
    wall = time.perf_counter() - t0
    rss_end = rss_mb()
    info = machine.describe()
    result = {"env_steps": n_chunks * per_chunk, "envs": args.envs, "targets": args.targets, "chunk": args.chunk,
              "non_finite_chunks": bad_chunks, "rss_start_mb": round(rss_start, 1), "rss_end_mb": round(rss_end, 1),
              "rss_change": round(rss_end / rss_start - 1, 4), "wall_s": round(wall, 1),
              "steps_per_s": round((n_chunks - 1) * per_chunk / wall)}
    print("\n| env steps | envs | targets | non-finite chunks | RSS start MB | RSS end MB | change | steps/s |")
    print("|---|---|---|---|---|---|---|---|")
    print(f"| {result['env_steps']:,} | {args.envs} | {args.targets} | {bad_chunks} | {result['rss_start_mb']} | "
          f"{result['rss_end_mb']} | {100 * result['rss_change']:+.2f}% | {result['steps_per_s']:,} |")
    print(f"machine: {machine.headline(info)}")
    path = machine.write_result(args.out, "soak", info, result)
    print(f"wrote {path}")
    return 0 if bad_chunks == 0 and abs(result["rss_change"]) <= 0.05 else 1


if __name__ == "__main__":
    sys.exit(main())
