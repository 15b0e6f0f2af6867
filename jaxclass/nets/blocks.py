"""The `LN(Res(LN(x)))` block of paper eqs. 3-4, with Res(x) = x + ReLU(F(x))."""

from __future__ import annotations

import jax
import jax.numpy as jnp

from jaxclass.nets.layer_norm import init_layer_norm, layer_norm
from jaxclass.nets.linear import init_linear, linear


def init_ln_res_ln(key: jax.Array, d: int) -> dict:
    return {"ln_in": init_layer_norm(d), "res": init_linear(key, d, d, "he_normal"), "ln_out": init_layer_norm(d)}


def ln_res_ln(params: dict, x: jnp.ndarray) -> jnp.ndarray:
    x = layer_norm(params["ln_in"], x)
    x = x + jax.nn.relu(linear(params["res"], x))
    return layer_norm(params["ln_out"], x)
