"""The paper's policy (§IV-B.2, Fig. 4): self-attention block, pooling by multi-head attention, heads.

Sizes (defaults): H = 4 heads of d_h = 16, so d_enc = H d_h = 64 (the residual in eq. 3 needs
d_enc = H d_h). The paper does not give its sizes; 4 x 16 keeps one forward pass of 30 targets
well under a millisecond on a CPU while giving each head room for one relation (occlusion,
co-visibility, distance, facing).
"""

from __future__ import annotations

import dataclasses

import jax
import jax.numpy as jnp

from jaxclass.nets.attention import multi_head_attention
from jaxclass.nets.attention_batched import attention_batch
from jaxclass.nets.blocks import init_ln_res_ln, ln_res_ln
from jaxclass.nets.config_checks import check_dims, check_warm_start
from jaxclass.nets.heads import apply_heads, init_heads
from jaxclass.nets.linear import init_linear, linear
from jaxclass.nets.set_encoder import init_sab, sab
from jaxclass.validate import check_choice, check_int
from jaxclass.nets.network import Network


MATMUL_DTYPES = ("float32", "bfloat16")


@dataclasses.dataclass(frozen=True)
class AttentionConfig:
    num_heads: int = 4
    head_dim: int = 16
    log_std_init: float = -0.5  # initial std 0.61 on the [-1, 1] action box
    log_std_min: float = -5.0
    log_std_max: float = 1.0
    # input precision of the batched form's 64-wide products (rollouts and the learner;
    # float32 accumulation); the per-observation `apply` always computes in float32.
    # "bfloat16" trains 1.14-1.17x faster here but ended the distill recipe 5-6 points behind
    # float32 at 10-20 targets (docs/training.md): a speed/quality trade, off by default
    matmul_dtype: str = "float32"
    # a shipped attention policy whose parameters start training ("" = a random start; the trainer
    # copies them in, `jaxclass.train.warm_started`), and which of its training seeds: fine-tuning
    # for another observation model or fusion rule (issue 24)
    init_from: str = ""
    init_seed: int = 0
    # residual layers between the pooling and the heads, e <- e + F(relu(F(e; W_in)); W_out), each
    # `mlp_width` wide; W_out starts at zero, so a warm start acts exactly as the policy it copies
    # and the layers add capacity from there (issue 28). 0 = the paper's network. The learner's
    # batched form (hand-written backward pass, nets/attention_batched.py) has them too.
    mlp_layers: int = 0
    mlp_width: int = 256

    def __post_init__(self):
        check_dims(self, "num_heads", "head_dim", "mlp_width")
        check_int(self, "mlp_layers", 0, 16)
        check_warm_start(self)
        check_choice(self, "matmul_dtype", MATMUL_DTYPES)
        if not self.log_std_min <= self.log_std_init <= self.log_std_max:
            raise ValueError(f"{type(self).__name__}.log_std_init must be in [log_std_min, log_std_max] = "
                             f"[{self.log_std_min}, {self.log_std_max}], got {self.log_std_init}")


def init_pma(key: jax.Array, d: int, num_heads: int, head_dim: int) -> dict:
    k_s, k_q, k_k, k_v, k_r = jax.random.split(key, 5)
    keys_q = jax.random.split(k_q, num_heads)
    return {
        "seed": jax.random.normal(k_s, (num_heads, head_dim), jnp.float32),
        "q": jnp.stack([init_linear(k, head_dim, head_dim)["w"] for k in keys_q]),  # W_q^{2,h}, no bias
        "k": init_linear(k_k, d, d),
        "v": init_linear(k_v, d, d),
        "out": init_ln_res_ln(k_r, d),
    }


def pma(params: dict, e1: jnp.ndarray, mask: jnp.ndarray, num_heads: int) -> jnp.ndarray:
    """Pooling by multi-head attention (eq. 4): e1 (M, d) -> e^2 (d,).

    e~^{2,h} = v_s^h + sum_j lambda_j^h F(e1_j; W_v^h), lambda^h = softmax over real j of
    (W_q^h v_s^h) . F(e1_j; W_k^h) / sqrt(d_h); heads concatenated, then LN(Res(LN(.))).
    """
    m = e1.shape[0]
    seed = params["seed"]  # (H, d_h)
    q = jnp.einsum("hd,hde->he", seed, params["q"])[None]  # (1, H, d_h)
    k = linear(params["k"], e1).reshape(m, num_heads, -1)
    v = linear(params["v"], e1).reshape(m, num_heads, -1)
    e = (seed + multi_head_attention(q, k, v, mask)[0]).reshape(-1)
    return ln_res_ln(params["out"], e)


def make_attention(config: AttentionConfig):
    d = config.num_heads * config.head_dim

    def init(key: jax.Array, obs_dim: int) -> dict:
        k1, k2, k3, k4 = jax.random.split(key, 4)
        params = {"sab": init_sab(k1, obs_dim, config.num_heads, config.head_dim),
                  "pma": init_pma(k2, d, config.num_heads, config.head_dim),
                  "heads": init_heads(k3, d, config.log_std_init)}
        if config.mlp_layers:
            params["mlp"] = {f"layer{i}": {"in": init_linear(k, d, config.mlp_width, "he_normal"),
                                           "out": init_linear(k, config.mlp_width, d, "zeros")}
                             for i, k in enumerate(jax.random.split(k4, config.mlp_layers))}
        return params

    def apply(params: dict, features: jnp.ndarray, mask: jnp.ndarray):
        e1 = sab(params["sab"], features, mask, config.num_heads)
        e2 = pma(params["pma"], e1, mask, config.num_heads)
        for i in range(config.mlp_layers):
            layer = params["mlp"][f"layer{i}"]
            e2 = e2 + linear(layer["out"], jax.nn.relu(linear(layer["in"], e2)))
        return apply_heads(params["heads"], e2, config.log_std_min, config.log_std_max)

    def batched(params: dict, features: jnp.ndarray, mask: jnp.ndarray):
        """`apply` over a batch (features (B, M, d_in), mask (B, M)), one hand-written backward pass."""
        return attention_batch(params, features, mask, config.num_heads, config.log_std_min, config.log_std_max,
                               config.matmul_dtype)

    return Network(init, apply, apply_batched=batched)
