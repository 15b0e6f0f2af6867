"""Adaptive KL-penalty coefficient, RLlib's rule (once per update)."""

from __future__ import annotations

import jax.numpy as jnp


def update_kl_coef(coef, kl, target: float):
    """x1.5 when kl > 2 target, x0.5 when kl < target / 2, unchanged otherwise."""
    return jnp.where(kl > 2.0 * target, coef * 1.5, jnp.where(kl < 0.5 * target, coef * 0.5, coef))
