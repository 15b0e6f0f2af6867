"""Affine layer F(x; W) = x W + b with a named initialisation (paper eqs. 3-4 write F)."""

from __future__ import annotations

import jax
import jax.numpy as jnp

INITS = ("lecun_normal", "he_normal", "orthogonal", "zeros")


def init_linear(key: jax.Array, d_in: int, d_out: int, init: str = "lecun_normal", scale: float = 1.0,
                bias: float = 0.0) -> dict:
    """Parameters {"w": (d_in, d_out), "b": (d_out,)}; `scale` multiplies the initial weights."""
    if init == "lecun_normal":
        w = jax.random.normal(key, (d_in, d_out)) / jnp.sqrt(d_in)
    elif init == "he_normal":
        w = jax.random.normal(key, (d_in, d_out)) * jnp.sqrt(2.0 / d_in)
    elif init == "orthogonal":
        w = jax.nn.initializers.orthogonal()(key, (d_in, d_out))
    elif init == "zeros":
        w = jnp.zeros((d_in, d_out))
    else:
        raise ValueError(f"init must be one of {INITS}, got {init!r}")
    return {"w": (scale * w).astype(jnp.float32), "b": jnp.full((d_out,), bias, jnp.float32)}


def linear(params: dict, x: jnp.ndarray) -> jnp.ndarray:
    """x (..., d_in) -> (..., d_out)."""
    return x @ params["w"] + params["b"]
