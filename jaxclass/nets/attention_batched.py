"""The attention policy (paper eqs. 3-4) over a whole batch, with one hand-written backward pass.

`attention_batch(params, features (B, M, d_in), mask (B, M), num_heads, log_std_min,
log_std_max) -> (mean (B, 3), log_std (B, 3), value (B,))` (with the residual layers after the
pooling when `params` has them, `AttentionConfig.mlp_layers`) computes exactly what
`jax.vmap` of the per-observation `apply` computes (tests compare values and gradients, fully
masked observations included), but as one function of the batch: the Q, K and V projections
are one matrix product, the three heads another, and the backward pass is written out layer by
layer (the formulas of `nets/layer_norm.py` and `nets/attention.py`, plus linear layers:
dW = x^T dy summed over batch and targets in one product, dx = dy W^T). Autodiff through
`vmap` leaves XLA:CPU many layout copies and small reductions; this form made a PPO minibatch
step 1.4-1.5x faster on one core of a 2-core CPU, 1.7x over plain autodiff (docs/nets.md). The
learner uses it through `Network.apply_batched` (`jaxclass.ppo.losses.batch_apply`).

`matmul_dtype="bfloat16"` (`AttentionConfig.matmul_dtype`, opt-in) rounds the inputs of the
64-wide products (the two residual blocks, PMA's key/value projection, the `mlp_layers` residual
layers after the pooling, their input-cotangent products and weight gradients) to bfloat16 and
accumulates in float32 (AMX/AVX-512-BF16 CPUs and GPUs run these at about twice the float32
rate); the 9-wide input projection, the per-head attention products, the heads, softmaxes and
layer norms stay float32.

The gradient of the clipped log-std is passed where the raw value lies inside
[log_std_min, log_std_max] (autodiff of `jnp.clip` gives 1/2 exactly at a bound, a set of
measure zero). The gradient with respect to the features is returned as zero: the learner
never differentiates its observations.
"""
from __future__ import annotations

import functools

import jax
import jax.numpy as jnp

from jaxclass.nets.attention import masked_softmax, masked_softmax_bwd
from jaxclass.nets.layer_norm import normalise, normalise_bwd


def _sum_lead(x):
    """Sum over every axis but the last."""
    return jnp.sum(x, axis=tuple(range(x.ndim - 1)))


def _mm(x, w, dtype):
    """x (..., i) @ w (i, o) with inputs rounded to `dtype`, accumulated in float32."""
    return jnp.matmul(x.astype(dtype), w.astype(dtype), preferred_element_type=jnp.float32)


def _weight_grad(x, dy, dtype="float32"):
    """x (..., i), dy (..., o) -> (i, o) = sum over all leading axes of x^T dy: one product, inputs
    rounded to `dtype`, accumulated in float32."""
    lead = tuple(range(x.ndim - 1))
    return jax.lax.dot_general(x.astype(dtype), dy.astype(dtype), ((lead, lead), ((), ())),
                               preferred_element_type=jnp.float32)


def _ln_res_ln(p, dtype, x):
    """LN(Res(LN(x))), Res(x) = x + ReLU(F(x)) (nets/blocks.py), with what its backward needs."""
    xh1, r1 = normalise(x, 1e-5)
    x1 = xh1 * p["ln_in"]["scale"] + p["ln_in"]["bias"]
    z = _mm(x1, p["res"]["w"], dtype) + p["res"]["b"]
    xh2, r2 = normalise(x1 + jax.nn.relu(z), 1e-5)
    return xh2 * p["ln_out"]["scale"] + p["ln_out"]["bias"], (xh1, r1, x1, z, xh2, r2)


def _ln_res_ln_bwd(p, saved, dy, dtype):
    """(grads of the block's parameters, cotangent of its input)."""
    xh1, r1, x1, z, xh2, r2 = saved
    dr = normalise_bwd(dy * p["ln_out"]["scale"], xh2, r2)
    dz = jnp.where(z > 0, dr, 0.0)
    dx1 = dr + _mm(dz, p["res"]["w"].T, dtype)
    dx = normalise_bwd(dx1 * p["ln_in"]["scale"], xh1, r1)
    grads = {"ln_in": {"scale": _sum_lead(dx1 * xh1), "bias": _sum_lead(dx1)},
             "res": {"w": _weight_grad(x1, dz, dtype), "b": _sum_lead(dz)},
             "ln_out": {"scale": _sum_lead(dy * xh2), "bias": _sum_lead(dy)}}
    return grads, dx


def _forward(params, features, mask, num_heads, log_std_min, log_std_max, dtype):
    b, m, _ = features.shape
    sab, pma, heads = params["sab"], params["pma"], params["heads"]
    d = sab["q"]["w"].shape[1]
    dh = d // num_heads
    s = 1.0 / jnp.sqrt(jnp.float32(dh))
    # SAB (eq. 3): e~_i = q_i + sum_j lambda_ij v_j per head, then LN(Res(LN)); padded rows zero
    w_qkv = jnp.concatenate([sab["q"]["w"], sab["k"]["w"], sab["v"]["w"]], axis=1)
    b_qkv = jnp.concatenate([sab["q"]["b"], sab["k"]["b"], sab["v"]["b"]])
    qkv = features @ w_qkv + b_qkv
    q, k, v = (qkv[..., i * d:(i + 1) * d].reshape(b, m, num_heads, dh) for i in range(3))
    w1 = masked_softmax(jnp.einsum("bqhd,bkhd->bhqk", q, k) * s, mask[:, None, None, :])
    x, block1 = _ln_res_ln(sab["out"], dtype, (q + jnp.einsum("bhqk,bkhd->bqhd", w1, v)).reshape(b, m, d))
    e1 = jnp.where(mask[..., None], x, 0.0)
    # PMA (eq. 4): query W_q^h v_s^h, keys and values affine maps of e1, then LN(Res(LN))
    seed = pma["seed"]
    qs = jnp.einsum("hd,hde->he", seed, pma["q"])
    w_kv = jnp.concatenate([pma["k"]["w"], pma["v"]["w"]], axis=1)
    kv = _mm(e1, w_kv, dtype) + jnp.concatenate([pma["k"]["b"], pma["v"]["b"]])
    k2, v2 = kv[..., :d].reshape(b, m, num_heads, dh), kv[..., d:].reshape(b, m, num_heads, dh)
    w2 = masked_softmax(jnp.einsum("he,bkhe->bhk", qs, k2) * s, mask[:, None, :])
    e2, block2 = _ln_res_ln(pma["out"], dtype, (seed[None] + jnp.einsum("bhk,bkhe->bhe", w2, v2)).reshape(b, d))
    # residual layers (AttentionConfig.mlp_layers): e <- e + F(relu(F(e; W_in)); W_out)
    e, layers = e2, []
    for i in range(len(params.get("mlp", {}))):
        layer = params["mlp"][f"layer{i}"]
        z = _mm(e, layer["in"]["w"], dtype) + layer["in"]["b"]
        h = jax.nn.relu(z)
        layers.append((e, z, h))
        e = e + _mm(h, layer["out"]["w"], dtype) + layer["out"]["b"]
    # heads: mean, log-std, value in one product
    w_h = jnp.concatenate([heads["mean"]["w"], heads["log_std"]["w"], heads["value"]["w"]], axis=1)
    out = e @ w_h + jnp.concatenate([heads["mean"]["b"], heads["log_std"]["b"], heads["value"]["b"]])
    ls_raw = out[:, 3:6]
    saved = (features, mask, q, k, v, w1, block1, e1, qs, k2, v2, w2, block2, tuple(layers), e, ls_raw, w_kv, w_h)
    return (out[:, :3], jnp.clip(ls_raw, log_std_min, log_std_max), out[:, 6]), saved


@functools.partial(jax.custom_vjp, nondiff_argnums=(3, 4, 5, 6))
def attention_batch(params, features, mask, num_heads: int, log_std_min: float, log_std_max: float,
                    matmul_dtype: str = "float32"):
    """The attention policy over a batch: (mean (B, 3), log_std (B, 3), value (B,)).

    `matmul_dtype` ("float32" or "bfloat16") is the input precision of the 64-wide products
    (the residual layers, PMA's key/value projection, their backward products and weight
    gradients); they accumulate in float32, and everything else stays float32."""
    return _forward(params, features, mask, num_heads, log_std_min, log_std_max, matmul_dtype)[0]


def _fwd(params, features, mask, num_heads, log_std_min, log_std_max, matmul_dtype):
    out, saved = _forward(params, features, mask, num_heads, log_std_min, log_std_max, matmul_dtype)
    return out, (params, saved)


def _bwd(num_heads, log_std_min, log_std_max, dtype, res, cotangents):
    params, (features, mask, q, k, v, w1, block1, e1, qs, k2, v2, w2, block2, layers, e_top, ls_raw, w_kv, w_h) = res
    d_mean, d_log_std, d_value = cotangents
    b, m, _ = features.shape
    sab, pma = params["sab"], params["pma"]
    d = sab["q"]["w"].shape[1]
    dh = d // num_heads
    s = 1.0 / jnp.sqrt(jnp.float32(dh))
    # heads
    d_ls = jnp.where((ls_raw >= log_std_min) & (ls_raw <= log_std_max), d_log_std, 0.0)
    d_out = jnp.concatenate([d_mean, d_ls, d_value[:, None]], axis=1)  # (B, 7)
    dw_h, db_h = e_top.T @ d_out, jnp.sum(d_out, axis=0)
    g_heads = {name: {"w": dw_h[:, sl], "b": db_h[sl]}
               for name, sl in (("mean", slice(0, 3)), ("log_std", slice(3, 6)), ("value", slice(6, 7)))}
    # residual layers, last first: de is the cotangent of the layer's output (and, by the skip, of its input)
    de, g_mlp = d_out @ w_h.T, {}
    for i in reversed(range(len(layers))):
        layer, (e_in, z, h) = params["mlp"][f"layer{i}"], layers[i]
        dz = jnp.where(z > 0, _mm(de, layer["out"]["w"].T, dtype), 0.0)
        g_mlp[f"layer{i}"] = {"in": {"w": _weight_grad(e_in, dz, dtype), "b": _sum_lead(dz)},
                              "out": {"w": _weight_grad(h, de, dtype), "b": _sum_lead(de)}}
        de = de + _mm(dz, layer["in"]["w"].T, dtype)
    # PMA
    g_pma_out, dp = _ln_res_ln_bwd(pma["out"], block2, de, dtype)
    dp = dp.reshape(b, num_heads, dh)
    dl2 = masked_softmax_bwd(jnp.einsum("bhe,bkhe->bhk", dp, v2), w2, s)
    dv2 = jnp.einsum("bhk,bhe->bkhe", w2, dp)
    dk2 = jnp.einsum("bhk,he->bkhe", dl2, qs)
    dqs = jnp.einsum("bhk,bkhe->he", dl2, k2)
    d_kv = jnp.concatenate([dk2.reshape(b, m, d), dv2.reshape(b, m, d)], axis=-1)
    dw_kv, db_kv = _weight_grad(e1, d_kv, dtype), _sum_lead(d_kv)
    g_pma = {"seed": jnp.sum(dp, axis=0) + jnp.einsum("he,hde->hd", dqs, pma["q"]),
             "q": jnp.einsum("hd,he->hde", pma["seed"], dqs),
             "k": {"w": dw_kv[:, :d], "b": db_kv[:d]}, "v": {"w": dw_kv[:, d:], "b": db_kv[d:]},
             "out": g_pma_out}
    # SAB
    g_sab_out, de = _ln_res_ln_bwd(sab["out"], block1, jnp.where(mask[..., None], _mm(d_kv, w_kv.T, dtype), 0.0), dtype)
    de = de.reshape(b, m, num_heads, dh)
    dl1 = masked_softmax_bwd(jnp.einsum("bqhd,bkhd->bhqk", de, v), w1, s)
    dq = de + jnp.einsum("bhqk,bkhd->bqhd", dl1, k)
    dk = jnp.einsum("bhqk,bqhd->bkhd", dl1, q)
    dv = jnp.einsum("bhqk,bqhd->bkhd", w1, de)
    d_qkv = jnp.concatenate([dq.reshape(b, m, d), dk.reshape(b, m, d), dv.reshape(b, m, d)], axis=-1)
    dw_qkv, db_qkv = _weight_grad(features, d_qkv), _sum_lead(d_qkv)
    g_sab = {name: {"w": dw_qkv[:, i * d:(i + 1) * d], "b": db_qkv[i * d:(i + 1) * d]}
             for i, name in enumerate("qkv")}
    g_sab["out"] = g_sab_out
    grads = {"sab": g_sab, "pma": g_pma, "heads": g_heads}
    if layers:
        grads["mlp"] = g_mlp
    return grads, jnp.zeros_like(features), None


attention_batch.defvjp(_fwd, _bwd)
