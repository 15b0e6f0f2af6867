"""Policy network speed: action latency, forward / forward+backward throughput, GFLOP/s vs a matmul.

    python benchmarks/nets_throughput.py [--nets attention,deepsets,lstm,single_target] [--seconds 1]

(a) latency of one jitted action (forward + Gaussian sample) for one observation of 30 targets,
    median over repeated calls, dispatch included (what a control loop pays per step);
(b) samples/s of the batched forward pass and of forward+backward (gradient of a scalar of all
    outputs) for 12 targets at batch 256 and 4096, with the GFLOP/s achieved (FLOPs from XLA's
    cost analysis of the compiled program) beside a 2048 x 2048 float32 matrix product measured in
    the same run. Batches go through `jaxclass.ppo.batch_apply`, the form the learner
    differentiates: for `attention` its batched form with one hand-written backward pass
    (`nets/attention_batched.py`). Timed beside it, the same policy in its two earlier forms:
    `attention-vmap` (`jax.vmap` of the per-observation policy, hand-written backward passes for
    layer norm and attention only) and `attention-autodiff` (`jax.vmap`, autodiff throughout), and
    `attention-bf16`, the batched form with `AttentionConfig(matmul_dtype="bfloat16")` (bfloat16
    inputs to its 64-wide products, float32 accumulation; an opt-in training setting);
    `attention-mlp2`, the batched form with two residual layers of width 256 after the pooling
    (`AttentionConfig(mlp_layers=2)`), beside `attention-mlp2-vmap`, the same network batched by
    `jax.vmap` (how the learner ran it before the batched form had the layers).
    Writes `benchmarks/results/nets_throughput-<backend>.json`.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from benchmarks import machine  # noqa: E402
from jaxclass import nets  # noqa: E402
from jaxclass.features import CLASSIFIED, NUM_FEATURES  # noqa: E402
from jaxclass.ppo.losses import batch_apply  # noqa: E402

D_IN = NUM_FEATURES
LAYERED = nets.AttentionConfig(mlp_layers=2, mlp_width=256)  # the residual layers after the pooling (issue 28)


def _flops(compiled) -> float:
    cost = compiled.cost_analysis()
    if isinstance(cost, (list, tuple)):
        cost = cost[0]
    return float(cost.get("flops", float("nan")))


def _rate(fn, *args, seconds: float) -> float:
    """Calls per second of an already compiled fn, timed for at least `seconds`."""
    jax.block_until_ready(fn(*args))
    n, t0 = 0, time.perf_counter()
    while True:
        jax.block_until_ready(fn(*args))
        n += 1
        if time.perf_counter() - t0 >= seconds:
            return n / (time.perf_counter() - t0)


def observations(key, batch, m):
    f = jax.random.normal(key, (batch, m, D_IN))
    mask = jnp.arange(m)[None, :] < jnp.maximum(1, (m * 3) // 4)
    return f.at[..., CLASSIFIED].set(0.0), jnp.broadcast_to(mask, (batch, m))


def latency_ms(apply, params, m: int, repeats: int = 300) -> float:
    @jax.jit
    def act(params, f, mask, key):
        mean, log_std, _ = apply(params, f, mask)
        return jnp.clip(mean + jnp.exp(log_std) * jax.random.normal(key, (3,)), -1.0, 1.0)

    f, mask = observations(jax.random.PRNGKey(1), 1, m)
    f, mask = f[0], mask[0]
    key = jax.random.PRNGKey(2)
    jax.block_until_ready(act(params, f, mask, key))
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        np.asarray(act(params, f, mask, key))  # the action back on the host, as a controller needs it
        times.append(time.perf_counter() - t0)
    return 1e3 * float(np.median(times))


def throughput(apply, params, batch: int, m: int, seconds: float) -> dict:
    f, mask = observations(jax.random.PRNGKey(3), batch, m)
    fwd = batch_apply(apply)

    def loss(p, f, mask):  # inputs as arguments, not constants XLA would fold
        mean, log_std, value = fwd(p, f, mask)
        return jnp.sum(mean) + jnp.sum(log_std) + jnp.sum(value)

    out = {}
    for name, fn, args in (("forward", jax.jit(fwd), (params, f, mask)),
                           ("forward_backward", jax.jit(jax.grad(loss)), (params, f, mask))):
        compiled = fn.lower(*args).compile()
        rate = _rate(compiled, *args, seconds=seconds)
        out[name] = {"samples_per_s": rate * batch, "gflops": _flops(compiled) * rate / 1e9}
    return out


def matmul_gflops(seconds: float, n: int = 2048) -> float:
    a = jax.random.normal(jax.random.PRNGKey(0), (n, n))
    mm = jax.jit(lambda a: a @ a)
    return _rate(mm, a, seconds=seconds) * 2 * n**3 / 1e9


def make(name: str):
    """(init, apply) of a network, or of the attention policy in an earlier form (module docstring)."""
    if name == "attention-bf16":
        return nets.make("attention", nets.AttentionConfig(matmul_dtype="bfloat16"))
    if name == "attention-mlp2":
        return nets.make("attention", LAYERED)
    if name not in ("attention-vmap", "attention-autodiff", "attention-mlp2-vmap"):
        return nets.make(name)
    init, apply = nets.make("attention", LAYERED if name == "attention-mlp2-vmap" else nets.AttentionConfig())
    if name == "attention-autodiff":
        return init, with_autodiff_formulas(apply)
    return init, lambda *args: apply(*args)  # a plain function, no apply_batched: batched by jax.vmap


def with_autodiff_formulas(apply):
    """A per-observation attention `apply` run with autodiff of the plain layer-norm and attention
    formulas in place of their hand-written VJPs, while it is traced (jit traces lazily); a plain
    function (no `Network.apply_batched`), so it is batched by jax.vmap. The benchmark's and the tests' reference."""
    from unittest import mock

    from jaxclass.nets import attention, attention_policy, blocks, layer_norm, set_encoder

    def run(*args):
        with mock.patch.object(set_encoder, "multi_head_attention", attention.multi_head_attention_autodiff), \
                mock.patch.object(attention_policy, "multi_head_attention", attention.multi_head_attention_autodiff), \
                mock.patch.object(blocks, "layer_norm", layer_norm.layer_norm_autodiff):
            return apply(*args)

    return run


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    # mlp reads a flat observation of a fixed target count: no 30-target latency, left out by default
    ap.add_argument("--nets", default=",".join(sorted(n for n in nets.NETWORKS if n != "mlp")))
    ap.add_argument("--seconds", type=float, default=1.0)
    ap.add_argument("--out", type=Path, default=Path(__file__).resolve().parent / "results")
    args = ap.parse_args(argv)
    names = [n for n in args.nets.split(",") if n]
    for n in names:
        if n not in nets.NETWORKS:
            ap.error(f"--nets: unknown network {n!r}; known: {', '.join(sorted(nets.NETWORKS))}")
    info = machine.describe()
    lines = [f"machine: {machine.headline(info)}"]
    print(lines[-1])
    peak = matmul_gflops(args.seconds)
    lines.append(f"reference: 2048x2048 float32 matmul {peak:,.1f} GFLOP/s")
    print(lines[-1])
    lines.append(f"{'network':<18} {'act ms (30 tg)':>14} {'batch':>6} {'fwd samples/s':>14} {'fwd GFLOP/s':>11}"
                 f" {'f+b samples/s':>14} {'f+b GFLOP/s':>11}")
    print(lines[-1])
    rows = []
    if "attention" in names:
        i = names.index("attention") + 1
        names[i:i] = ["attention-bf16", "attention-vmap", "attention-autodiff", "attention-mlp2", "attention-mlp2-vmap"]
    for name in names:
        init, apply = make(name)
        params = init(jax.random.PRNGKey(0), D_IN)
        lat = latency_ms(apply, params, 30)
        for batch in (256, 4096):
            t = throughput(apply, params, batch, 12, args.seconds)
            rows.append({"network": name, "latency_ms_30_targets": lat, "batch": batch, "targets": 12, **t})
            lines.append(f"{name:<18} {lat:>14.3f} {batch:>6} {t['forward']['samples_per_s']:>14,.0f}"
                         f" {t['forward']['gflops']:>11.2f} {t['forward_backward']['samples_per_s']:>14,.0f}"
                         f" {t['forward_backward']['gflops']:>11.2f}")
            print(lines[-1], flush=True)
    path = machine.write_result(args.out, "nets_throughput", info, {"matmul_gflops": peak, "rows": rows},
                                text="\n".join(lines))
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
