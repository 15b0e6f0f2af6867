"""End-to-end PPO training speed, and its split into environment, inference and update time.

    python benchmarks/train_throughput.py [--targets 12] [--num-envs 250] [--rollout-steps 64]
                                          [--network attention] [--repeats 3]

Default batch: the paper's 16000 steps per update (250 envs x 64 steps), minibatch 256,
4 epochs (`PPOConfig()`), exactly `--targets` targets per episode. Times (best of `--repeats`,
compilation excluded):
  env       = `lax.scan` of `step_batch` with random actions, same batch;
  rollout   = the trainer's rollout (network inference + sampling + env + GAE);
  inference = rollout - env;   update = full update - rollout.
Writes `benchmarks/results/train_throughput-<backend>.json`.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import jax

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from benchmarks import machine  # noqa: E402
from jaxclass import nets  # noqa: E402
from jaxclass.ppo import PPOConfig, make_trainer  # noqa: E402
from jaxclass.sim import EnvParams, reset, step_batch  # noqa: E402


def best_time(fn, arg, repeats: int) -> float:
    jax.block_until_ready(fn(arg))
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        jax.block_until_ready(fn(arg))
        best = min(best, time.perf_counter() - t0)
    return best


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--targets", type=int, default=12)
    ap.add_argument("--num-envs", type=int, default=250)
    ap.add_argument("--rollout-steps", type=int, default=64)
    ap.add_argument("--network", default="attention", choices=sorted(nets.NETWORKS))
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--out", type=Path, default=Path(__file__).resolve().parent / "results")
    args = ap.parse_args(argv)
    try:
        config = PPOConfig(network=args.network, num_envs=args.num_envs, rollout_steps=args.rollout_steps)
        env_params = EnvParams(min_targets=args.targets, max_targets=args.targets, randomize_beliefs=True)
    except ValueError as err:
        ap.error(str(err))
    info = machine.describe()
    print(f"machine: {machine.headline(info)}")
    init, apply = nets.make(config.network)
    tr = make_trainer(config, env_params, reset, apply, init, env_params.obs_dim, step_batch=step_batch)
    ts = jax.jit(tr.init)(jax.random.PRNGKey(0))
    n, t_len = config.num_envs, config.rollout_steps

    @jax.jit
    def env_only(ts):
        def body(carry, k):
            s, = carry
            ka, ks = jax.random.split(k)
            a = jax.random.uniform(ka, (n, 3), minval=-1, maxval=1)
            _, s, r, *_ = step_batch(jax.random.split(ks, n), s, a, env_params)
            return (s,), r
        return jax.lax.scan(body, (ts.env_state,), jax.random.split(ts.key, t_len))

    steps = n * t_len
    t_env = best_time(env_only, ts, args.repeats)
    t_roll = best_time(jax.jit(lambda s: tr.rollout(s)[1:]), ts, args.repeats)
    t_full = best_time(jax.jit(tr.update), ts, args.repeats)
    parts = {"env_s": t_env, "inference_s": max(t_roll - t_env, 0.0), "update_s": max(t_full - t_roll, 0.0)}
    sps = steps / t_full
    print(f"PPO, {config.network} policy, {args.targets} targets, {n} envs x {t_len} steps = {steps:,} steps/update, "
          f"minibatch {config.minibatch_size}, {config.num_epochs} epochs")
    print(f"{'part':<12} {'s/update':>9} {'share':>6}")
    for k, v in parts.items():
        print(f"{k[:-2]:<12} {v:>9.3f} {100 * v / t_full:>5.0f}%")
    print(f"{'total':<12} {t_full:>9.3f}   100%   -> {sps:,.0f} environment steps/s "
          f"({1.28e8 / sps / 3600:.1f} h for the paper's 1.28e8 steps)")
    path = machine.write_result(args.out, "train_throughput", info, {
        "config": config.to_dict(), "targets": args.targets, "steps_per_update": steps, "update_s": t_full,
        "env_steps_per_s": sps, "split": parts})
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
