"""DeepSets decoder baseline (paper §VI-A): the attention pooling replaced by a masked mean.

The self-attention block, the LN(Res(LN)) after pooling and the heads are those of the
attention policy, so the comparison isolates the pooling.
"""

from __future__ import annotations

import dataclasses

import jax
import jax.numpy as jnp

from jaxclass.nets.attention_policy import AttentionConfig
from jaxclass.nets.blocks import init_ln_res_ln, ln_res_ln
from jaxclass.nets.heads import apply_heads, init_heads
from jaxclass.nets.set_encoder import init_sab, sab
from jaxclass.nets.network import Network


@dataclasses.dataclass(frozen=True)
class DeepSetsConfig(AttentionConfig):
    pass


def masked_mean(x: jnp.ndarray, mask: jnp.ndarray) -> jnp.ndarray:
    """Mean of the rows of x (M, d) where mask; zeros when no row is real."""
    w = mask.astype(x.dtype)[:, None]
    return jnp.sum(x * w, axis=0) / jnp.maximum(jnp.sum(w), 1.0)


def make_deepsets(config: DeepSetsConfig):
    d = config.num_heads * config.head_dim

    def init(key: jax.Array, obs_dim: int) -> dict:
        k1, k2, k3 = jax.random.split(key, 3)
        return {"sab": init_sab(k1, obs_dim, config.num_heads, config.head_dim),
                "pool": init_ln_res_ln(k2, d), "heads": init_heads(k3, d, config.log_std_init)}

    def apply(params: dict, features: jnp.ndarray, mask: jnp.ndarray):
        e1 = sab(params["sab"], features, mask, config.num_heads)
        e2 = ln_res_ln(params["pool"], masked_mean(e1, mask))
        return apply_heads(params["heads"], e2, config.log_std_min, config.log_std_max)

    return Network(init, apply)
