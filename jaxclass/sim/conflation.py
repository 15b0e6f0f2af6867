"""Belief fusion by conflation (paper eq. 2, Hill & Miller 2011) and normalised entropy.

Conflation of distributions p_1..p_n is their normalised product; with confidence weights it is
the normalised product of p_i ** w_i (paper §IV-A, last paragraph). It is computed in log space,
so beliefs stay finite and normalised after any number of fusions.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp

# Probabilities are floored here before the log: a zero would make later fusions 0/0.
_TINY = 1e-30


def conflate(belief: jax.Array, probs: jax.Array, weight: jax.Array | float = 1.0) -> jax.Array:
    """Fuse a measurement into a belief: b' = b * p**w / sum(b * p**w)  (paper eq. 2).

    `belief` and `probs` have the class axis last and broadcast against each other; `weight`
    broadcasts against their leading axes (w = 0 leaves the belief unchanged, w = 1 is eq. 2).
    """
    belief = jnp.asarray(belief)
    probs = jnp.asarray(probs)
    weight = jnp.asarray(weight, dtype=jnp.result_type(belief, probs, float))[..., None]
    logits = jnp.log(jnp.maximum(belief, _TINY)) + weight * jnp.log(jnp.maximum(probs, _TINY))
    return jax.nn.softmax(logits, axis=-1)


def entropy(p: jax.Array) -> jax.Array:
    """Shannon entropy in nats over the last axis (0 log 0 = 0)."""
    p = jnp.asarray(p)
    return -jnp.sum(jax.scipy.special.xlogy(p, p), axis=-1)


def normalized_entropy(p: jax.Array) -> jax.Array:
    """Entropy divided by log C, in [0, 1]: 1 for uniform, 0 for one-hot (bits when C = 2)."""
    p = jnp.asarray(p)
    num_classes = p.shape[-1]
    return jnp.clip(entropy(p) / jnp.log(num_classes), 0.0, 1.0)
