"""Self-attention block (SAB) of paper eq. 3: each target's latent code, aware of all others."""

from __future__ import annotations

import jax
import jax.numpy as jnp

from jaxclass.nets.attention import multi_head_attention
from jaxclass.nets.blocks import init_ln_res_ln, ln_res_ln
from jaxclass.nets.linear import init_linear, linear


def init_sab(key: jax.Array, d_in: int, num_heads: int, head_dim: int) -> dict:
    k_q, k_k, k_v, k_r = jax.random.split(key, 4)
    d = num_heads * head_dim
    return {"q": init_linear(k_q, d_in, d), "k": init_linear(k_k, d_in, d), "v": init_linear(k_v, d_in, d),
            "out": init_ln_res_ln(k_r, d)}


def sab(params: dict, features: jnp.ndarray, mask: jnp.ndarray, num_heads: int) -> jnp.ndarray:
    """features (M, d_in), mask (M,) -> e^1 (M, H d_h); padded rows are zero.

    e~_i^h = F(o_i; W_q^h) + sum_j lambda_ij^h F(o_j; W_v^h), lambda^h = softmax over real j of
    q_i^h . k_j^h / sqrt(d_h); heads concatenated, then LN(Res(LN(.))).
    """
    m = features.shape[0]
    q = linear(params["q"], features).reshape(m, num_heads, -1)
    k = linear(params["k"], features).reshape(m, num_heads, -1)
    v = linear(params["v"], features).reshape(m, num_heads, -1)
    e = (q + multi_head_attention(q, k, v, mask)).reshape(m, -1)
    return jnp.where(mask[:, None], ln_res_ln(params["out"], e), 0.0)
