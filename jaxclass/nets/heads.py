"""Output heads shared by all policies: diagonal Gaussian over the 3-D action, and the value."""

from __future__ import annotations

import jax
import jax.numpy as jnp

from jaxclass.nets.linear import init_linear, linear

ACTION_DIM = 3


def init_heads(key: jax.Array, d: int, log_std_init: float) -> dict:
    """Mean head with small weights (initial actions near 0, as PPO implementations recommend),
    log-std head starting at `log_std_init` everywhere, value head."""
    k_mu, k_v = jax.random.split(key)
    return {
        "mean": init_linear(k_mu, d, ACTION_DIM, "orthogonal", scale=0.01),
        "log_std": init_linear(k_mu, d, ACTION_DIM, "zeros", bias=log_std_init),
        "value": init_linear(k_v, d, 1, "orthogonal", scale=1.0),
    }


def apply_heads(params: dict, x: jnp.ndarray, log_std_min: float, log_std_max: float):
    """x (d,) -> mean (3,), log_std (3,) clipped to [log_std_min, log_std_max], value ()."""
    mean = linear(params["mean"], x)
    log_std = jnp.clip(linear(params["log_std"], x), log_std_min, log_std_max)
    return mean, log_std, linear(params["value"], x)[0]
