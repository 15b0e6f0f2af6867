"""Generalised advantage estimation (Schulman et al. 2016) by one reverse `lax.scan`."""

from __future__ import annotations

import jax
import jax.numpy as jnp


def gae(rewards, values, next_values, terminated, truncated, gamma: float, lam: float):
    """Advantages and value targets, each shaped like `rewards` (T, ...), time first.

    `next_values[t]` is V of the state reached at step t, *before* any auto-reset (for a truncated
    step: V of its final observation). Termination cuts the bootstrap (no value after the end);
    truncation (time limit) bootstraps from next_values; both stop the advantage recursion.
        delta_t = r_t + gamma (1 - term_t) V'_t - V_t
        A_t     = delta_t + gamma lam (1 - done_t) A_{t+1}
    """
    not_term = 1.0 - terminated.astype(rewards.dtype)
    not_done = 1.0 - (terminated | truncated).astype(rewards.dtype)
    deltas = rewards + gamma * not_term * next_values - values

    def body(next_adv, inp):
        delta, nd = inp
        adv = delta + gamma * lam * nd * next_adv
        return adv, adv

    _, adv = jax.lax.scan(body, jnp.zeros_like(rewards[0]), (deltas, not_done), reverse=True)
    return adv, adv + values
