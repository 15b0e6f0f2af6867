"""`step_batch`: the batched `step` that resets only the episodes that ended.

`jax.vmap(step)` must compute a fresh episode for every environment at every step (under vmap,
a per-episode `where(done, fresh, next)` cannot skip the reset), which is about a third of the
cost of a step. Episodes end rarely (once per 100-400 steps), so `step_batch` resets just the
finished ones: up to `reset_capacity` of them are gathered, reset and scattered back; on a step
where more end at once, a `lax.cond` falls back to resetting all. The result is identical to
`jax.vmap(step, in_axes=(0, 0, 0, None))` (tests/test_batch.py).
"""

from __future__ import annotations

import jax
import jax.numpy as jnp

from jaxclass.sim.env import draw_noise, transition
from jaxclass.sim.observation import observe
from jaxclass.sim.params import EnvParams
from jaxclass.sim.randomize import reset_state
from jaxclass.sim.state import EnvState, Observation


def default_reset_capacity(num_envs: int) -> int:
    """Resets per step handled by the cheap path: 1/16 of the batch, at least 8."""
    return min(num_envs, max(8, -(-num_envs // 16)))


def step_batch(
    keys: jax.Array,
    state: EnvState,
    action: jax.Array,
    params: EnvParams = EnvParams(),
    reset_capacity: int | None = None,
) -> tuple[Observation, EnvState, jax.Array, jax.Array, jax.Array, dict]:
    """One step of a batch of N episodes: keys (N, ...), batched state, actions (N, 3).

    Same returns and auto-reset semantics as `jaxclass.sim.step`, each with a leading axis N.
    `reset_capacity` (static int, default `default_reset_capacity(N)`) only trades speed.
    """
    n = action.shape[0]
    cap = default_reset_capacity(n) if reset_capacity is None else int(reset_capacity)
    if not 1 <= cap <= n:
        raise ValueError(f"step_batch: reset_capacity must be in [1, {n}] (the batch size), got {cap}")
    split = jax.vmap(jax.random.split)(keys)
    k_noise, k_reset = split[:, 0], split[:, 1]
    noise = jax.vmap(draw_noise, in_axes=(0, None))(k_noise, params)
    nxt, r, terminated, truncated, info = jax.vmap(transition, in_axes=(0, 0, 0, None))(state, action, noise, params)
    done = terminated | truncated
    reset_all = jax.vmap(reset_state, in_axes=(0, None))

    final_obs = jax.vmap(observe, in_axes=(0, None))(nxt, params)
    observe_all = jax.vmap(observe, in_axes=(0, None))

    def some(_):
        idx = jnp.nonzero(done, size=cap, fill_value=n)[0]  # slots past the count point beyond the batch
        fresh = reset_all(k_reset[jnp.minimum(idx, n - 1)], params)
        put = lambda a, f: a.at[idx].set(f, mode="drop")
        return (jax.tree_util.tree_map(put, nxt, fresh),
                jax.tree_util.tree_map(put, final_obs, observe_all(fresh, params)))

    def every(_):
        fresh = reset_all(k_reset, params)
        pick = lambda f, a: jnp.where(done.reshape((n,) + (1,) * (a.ndim - 1)), f, a)
        return (jax.tree_util.tree_map(pick, fresh, nxt),
                jax.tree_util.tree_map(pick, observe_all(fresh, params), final_obs))

    out, obs = jax.lax.cond(jnp.sum(done) <= cap, some, every, None)
    return obs, out, r, terminated, truncated, dict(info, done=done, final_obs=final_obs)
