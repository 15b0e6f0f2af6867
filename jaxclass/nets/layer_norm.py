"""Layer normalisation over the last axis, with a learned scale and offset.

The backward pass is written by hand (`jax.custom_vjp`): dx = rstd (g - mean(g) - x^ mean(g x^))
with g = dy * scale and x^ the normalised input. Autodiff of the forward formula gives the same
numbers (tests) with more passes over the activations; on a CPU the hand-written one made the
attention policy's forward+backward about 1.2x faster (benchmarks/nets_throughput.py).
"""

from __future__ import annotations

import functools

import jax
import jax.numpy as jnp


def init_layer_norm(d: int) -> dict:
    return {"scale": jnp.ones((d,), jnp.float32), "bias": jnp.zeros((d,), jnp.float32)}


def normalise(x, eps):
    """(x^, rstd): x centred and scaled to unit variance over the last axis, and 1/sqrt(var + eps)."""
    c = x - jnp.mean(x, axis=-1, keepdims=True)
    rstd = jax.lax.rsqrt(jnp.mean(jnp.square(c), axis=-1, keepdims=True) + eps)
    return c * rstd, rstd


@functools.partial(jax.custom_vjp, nondiff_argnums=(3,))
def _layer_norm(x, scale, bias, eps):
    return normalise(x, eps)[0] * scale + bias


def _fwd(x, scale, bias, eps):
    xhat, rstd = normalise(x, eps)
    return xhat * scale + bias, (xhat, rstd, scale)


def normalise_bwd(g, xhat, rstd):
    """Cotangent of layer norm's input from g = dy * scale: rstd (g - mean(g) - x^ mean(g x^))."""
    return rstd * (g - jnp.mean(g, axis=-1, keepdims=True) - xhat * jnp.mean(g * xhat, axis=-1, keepdims=True))


def _bwd(eps, res, dy):
    xhat, rstd, scale = res
    dx = normalise_bwd(dy * scale, xhat, rstd)
    lead = tuple(range(dy.ndim - 1))
    return dx, jnp.sum(dy * xhat, axis=lead), jnp.sum(dy, axis=lead)


_layer_norm.defvjp(_fwd, _bwd)


def layer_norm(params: dict, x: jnp.ndarray, eps: float = 1e-5) -> jnp.ndarray:
    """(x - mean) / sqrt(var + eps) * scale + bias over the last axis of x (..., d)."""
    return _layer_norm(x, params["scale"], params["bias"], eps)


def layer_norm_autodiff(params: dict, x: jnp.ndarray, eps: float = 1e-5) -> jnp.ndarray:
    """The same function differentiated by autodiff (the reference the benchmark times beside)."""
    return normalise(x, eps)[0] * params["scale"] + params["bias"]
