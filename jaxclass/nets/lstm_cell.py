"""LSTM cell (Hochreiter & Schmidhuber 1997, with a forget-gate bias of 1)."""

from __future__ import annotations

import jax
import jax.numpy as jnp

from jaxclass.nets.linear import init_linear


def init_lstm_cell(key: jax.Array, d_in: int, d_hidden: int) -> dict:
    """Input and recurrent weights of the four gates (input, forget, cell, output), stacked."""
    k_x, k_h = jax.random.split(key)
    p = {"x": init_linear(k_x, d_in, 4 * d_hidden), "h": init_linear(k_h, d_hidden, 4 * d_hidden, "orthogonal")}
    p["x"]["b"] = p["x"]["b"].at[d_hidden:2 * d_hidden].set(1.0)
    return p


def lstm_cell(params: dict, carry: tuple[jnp.ndarray, jnp.ndarray], x: jnp.ndarray):
    """One step: carry (h, c) each (d_hidden,), input x (d_in,) -> new (h, c)."""
    h, c = carry
    z = x @ params["x"]["w"] + params["x"]["b"] + h @ params["h"]["w"] + params["h"]["b"]
    i, f, g, o = jnp.split(z, 4)
    c = jax.nn.sigmoid(f) * c + jax.nn.sigmoid(i) * jnp.tanh(g)
    h = jax.nn.sigmoid(o) * jnp.tanh(c)
    return h, c
