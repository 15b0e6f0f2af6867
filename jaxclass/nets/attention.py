"""Multi-head scaled dot-product attention with a key-padding mask.

The backward pass is written by hand (`jax.custom_vjp`, the standard softmax-attention
gradients): with w the attention weights and dO the output's cotangent,
    dV = w^T dO,  dw = dO V^T,  dL = w * (dw - sum_k dw w) / sqrt(d_h),  dQ = dL K,  dK = dL^T Q.
Masked keys have w = 0, so they get no gradient, as in autodiff of the forward formula (tests
compare both). On a CPU it made the attention policy's forward+backward about 1.3x faster than
autodiff through the mask, max and exp (benchmarks/nets_throughput.py).
"""

from __future__ import annotations

import jax
import jax.numpy as jnp


def masked_softmax(logits: jnp.ndarray, m: jnp.ndarray) -> jnp.ndarray:
    """Softmax over the last axis where m (broadcast against logits); all zero where nothing is."""
    logits = jnp.where(m, logits, -1e9)
    w = jnp.exp(logits - jnp.max(logits, axis=-1, keepdims=True)) * m
    return w / jnp.maximum(jnp.sum(w, axis=-1, keepdims=True), 1e-30)


def masked_softmax_bwd(dw: jnp.ndarray, w: jnp.ndarray, scale) -> jnp.ndarray:
    """Cotangent of the logits from the weights' cotangent dw, times `scale` (1/sqrt(d_h) when the
    logits were scaled): w (dw - sum_k dw w) scale. Masked entries have w = 0 and get none."""
    return w * (dw - jnp.sum(dw * w, axis=-1, keepdims=True)) * scale


def attention_weights(q: jnp.ndarray, k: jnp.ndarray, key_mask: jnp.ndarray) -> jnp.ndarray:
    """softmax_j(q_i . k_j / sqrt(d_h)) over unmasked keys, per head: (H, Lq, Lk); all zero
    where no key is unmasked."""
    logits = jnp.einsum("qhd,khd->hqk", q, k) / jnp.sqrt(jnp.float32(q.shape[-1]))
    return masked_softmax(logits, key_mask[None, None, :])


@jax.custom_vjp
def multi_head_attention(q: jnp.ndarray, k: jnp.ndarray, v: jnp.ndarray, key_mask: jnp.ndarray) -> jnp.ndarray:
    """softmax_j(q_i . k_j / sqrt(d_h)) weighted sum of v_j, per head, over unmasked keys only.

    q (Lq, H, d_h), k and v (Lk, H, d_h), key_mask (Lk,) bool -> (Lq, H, d_h). With no unmasked
    key the weights are all zero (the output is 0, finite), not a softmax over padding.
    """
    return jnp.einsum("hqk,khd->qhd", attention_weights(q, k, key_mask), v)


def _fwd(q, k, v, key_mask):
    w = attention_weights(q, k, key_mask)
    return jnp.einsum("hqk,khd->qhd", w, v), (q, k, v, w)


def _bwd(res, d_out):
    q, k, v, w = res
    dw = jnp.einsum("qhd,khd->hqk", d_out, v)
    dv = jnp.einsum("hqk,qhd->khd", w, d_out)
    dl = masked_softmax_bwd(dw, w, 1.0 / jnp.sqrt(jnp.float32(q.shape[-1])))
    return jnp.einsum("hqk,khd->qhd", dl, k), jnp.einsum("hqk,qhd->khd", dl, q), dv, None


multi_head_attention.defvjp(_fwd, _bwd)


def multi_head_attention_autodiff(q, k, v, key_mask):
    """The same function differentiated by autodiff (the reference the benchmark times beside)."""
    return jnp.einsum("hqk,khd->qhd", attention_weights(q, k, key_mask), v)
