"""Reward of paper eq. (5): R = R_H + R_l + R_J - R_t - R_a.

Entropies are normalised (H / log C; bits for C = 2), so the weights keep their meaning for any
number of classes. Sums run over active targets only.
"""

from __future__ import annotations

import jax.numpy as jnp

from jaxclass.sim.conflation import normalized_entropy
from jaxclass.sim.params import EnvParams


def reward(
    belief_before: jnp.ndarray,
    belief_after: jnp.ndarray,
    classified_before: jnp.ndarray,
    classified_after: jnp.ndarray,
    active: jnp.ndarray,
    d_body: jnp.ndarray,
    dyaw: jnp.ndarray,
    params: EnvParams,
) -> jnp.ndarray:
    """Scalar reward of one transition; `d_body` (2,) m and `dyaw` rad are the commanded motion."""
    act = active.astype(jnp.float32)
    r_h = params.w_H * jnp.sum(act * (normalized_entropy(belief_before) - normalized_entropy(belief_after)))
    r_l = params.w_l * jnp.sum(act * (classified_after.astype(jnp.float32) - classified_before.astype(jnp.float32)))
    all_done = jnp.all(classified_after | ~active)
    r_j = jnp.where(all_done, params.w_J, 0.0)
    r_a = params.w_a * (jnp.linalg.norm(d_body) + jnp.abs(dyaw))
    return r_h + r_l + r_j - params.w_t - r_a
