"""Multi-head scaled dot-product attention with a key-padding mask."""

from __future__ import annotations

import jax.numpy as jnp


def multi_head_attention(q: jnp.ndarray, k: jnp.ndarray, v: jnp.ndarray, key_mask: jnp.ndarray) -> jnp.ndarray:
    """softmax_j(q_i . k_j / sqrt(d_h)) weighted sum of v_j, per head, over unmasked keys only.

    q (Lq, H, d_h), k and v (Lk, H, d_h), key_mask (Lk,) bool -> (Lq, H, d_h). With no unmasked
    key the weights are all zero (the output is 0, finite), not a softmax over padding.
    """
    logits = jnp.einsum("qhd,khd->hqk", q, k) / jnp.sqrt(jnp.float32(q.shape[-1]))
    m = key_mask[None, None, :]
    logits = jnp.where(m, logits, -1e9)
    w = jnp.exp(logits - jnp.max(logits, axis=-1, keepdims=True)) * m
    w = w / jnp.maximum(jnp.sum(w, axis=-1, keepdims=True), 1e-30)
    return jnp.einsum("hqk,khd->qhd", w, v)
