"""Demo rollout: random and handcrafted policies on identical episodes, with episode statistics.

    python -m jaxclass.demo [--episodes 256] [--targets 12] [--seed 0]

The quickest look at the simulator (no training); the README's main job is `python -m jaxclass.train`.
"""

from __future__ import annotations

import sys
import time

import jax
import numpy as np

from jaxclass.cli.arguments import ArgumentParser
from jaxclass.policies import handcrafted, random_policy
from jaxclass.evaluation.rollout import run_episodes
from jaxclass.sim import EnvParams


def _summary(name: str, stats: dict, seconds: float, params: EnvParams) -> str:
    s = {k: np.asarray(v) for k, v in stats.items()}
    n_t = s["num_targets"].sum()
    steps = s["episode_length"].sum()
    return (f"{name:<12} {100 * s['num_classified'].sum() / n_t:>11.1f} {100 * s['num_misclassified'].sum() / n_t:>9.2f}"
            f" {100 * s['terminated'].mean():>8.1f} {s['episode_length'].mean() * params.dt:>9.1f}"
            f" {s['episode_return'].mean():>9.1f} {s['max_simultaneous'].mean():>7.2f} {steps / seconds:>11,.0f}")


def main(argv: list[str] | None = None) -> int:
    ap = ArgumentParser(prog="python -m jaxclass.demo", description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=256, help="episodes per policy (default 256)")
    ap.add_argument("--targets", type=int, default=12, help="max targets per episode, 1..100 (default 12)")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    if args.episodes < 1:
        ap.error(f"--episodes must be >= 1, got {args.episodes}")
    try:
        params = EnvParams(max_targets=args.targets)
    except ValueError as err:
        ap.error(f"--targets: {err}")
    print(f"jaxclass demo: {args.episodes} episodes per policy, 1..{args.targets} targets, "
          f"{params.max_steps * params.dt:.0f} s limit, JAX {jax.__version__} on {jax.default_backend()}")
    print(f"{'policy':<12} {'classified%':>11} {'wrong%':>9} {'all-done%':>8} {'length s':>9}"
          f" {'return':>9} {'simult.':>7} {'steps/s':>11}")
    key = jax.random.PRNGKey(args.seed)  # the same key: identical initial conditions per policy
    for name, policy in (("random", random_policy), ("handcrafted", handcrafted)):
        run_episodes(key, policy, params, args.episodes)  # compile
        t0 = time.perf_counter()
        stats = jax.block_until_ready(run_episodes(key, policy, params, args.episodes))
        print(_summary(name, stats, time.perf_counter() - t0, params), flush=True)
    print("steps/s: episode steps (up to each end) per second of wall time, compilation excluded.")
    return 0


if __name__ == "__main__":
    sys.exit(main())
