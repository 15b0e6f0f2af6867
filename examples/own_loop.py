"""The simulator in your own loop: reset, a policy, step, all jitted and vmapped over episodes.

    python examples/own_loop.py [--episodes 64] [--targets 10]

`jaxclass.sim` is a set of pure functions: `reset(key, params) -> (obs, state)` and
`step(key, state, action, params) -> (obs, state, reward, terminated, truncated, info)`, with
auto-reset (`step_no_reset` without). Here a policy of a few lines (fly to the viewpoint in front
of the nearest unclassified target) flies every episode for 75 s (300 steps of 0.25 s) in one
`lax.scan`; swap in any `(key, obs, state, params) -> action (3,)` function of your own.
"""

from __future__ import annotations

import argparse
import sys

import jax
import jax.numpy as jnp

from jaxclass.policies import fly_to_viewpoint, nearest_todo
from jaxclass.sim import EnvParams, reset, step_no_reset


def nearest_target(key, obs, state, params):
    """Fly to the viewpoint 2 m in front of the nearest unclassified target (true positions)."""
    j, any_left = nearest_todo(state)
    return jnp.where(any_left, fly_to_viewpoint(state, params, j, 2.0), 0.0)


def classified_share(params: EnvParams, episodes: int, steps: int, seed: int = 0, policy=nearest_target) -> float:
    """Share of targets classified after `steps` steps, over `episodes` episodes of `params`."""
    keys = jax.random.split(jax.random.PRNGKey(seed), episodes)

    def episode(key):
        obs, state = reset(key, params)

        def body(carry, k):
            obs, state = carry
            action = policy(k, obs, state, params)  # your policy here
            obs, state, reward, terminated, truncated, info = step_no_reset(k, state, action, params)
            return (obs, state), reward

        (obs, state), rewards = jax.lax.scan(body, (obs, state), jax.random.split(key, steps))
        return jnp.sum(state.classified & state.active) / jnp.sum(state.active)

    return float(jnp.mean(jax.jit(jax.vmap(episode))(keys)))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=64)
    ap.add_argument("--targets", type=int, default=10)
    args = ap.parse_args(argv)
    params = EnvParams(max_targets=args.targets, min_targets=args.targets)
    share = classified_share(params, args.episodes, 300)
    print(f"nearest-target rule, {args.targets} targets, {args.episodes} episodes: {100 * share:.1f}% classified at 75 s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
