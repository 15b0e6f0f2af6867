"""Policy networks: contracts, invariances, gradients, and a NumPy re-computation of eqs. 3-4."""

import chex
import jax
import jax.numpy as jnp
import numpy as np
import pytest

from jaxclass import nets
from jaxclass.features import CLASSIFIED, NUM_FEATURES
from jaxclass.nets.lstm_policy import LSTMConfig, read_sequence, reading_order

D_IN = NUM_FEATURES
NAMES = sorted(set(nets.NETWORKS) - {"mlp", "attention_team"})  # one-drone set networks; mlp and the team one on their own


def _obs(seed, m=7, real=5, classified=(1,)):
    rng = np.random.default_rng(seed)
    f = rng.normal(size=(m, D_IN)).astype(np.float32)
    f[:, CLASSIFIED] = 0.0
    f[list(classified), CLASSIFIED] = 1.0
    mask = np.arange(m) < real
    f[~mask] = 0.0
    return jnp.asarray(f), jnp.asarray(mask)


@pytest.fixture(scope="module", params=NAMES)
def net(request):
    init, apply = nets.make(request.param)
    return request.param, init(jax.random.PRNGKey(0), D_IN), jax.jit(apply)


def test_unknown_name_lists_known_ones():
    with pytest.raises(ValueError, match="known: attention, attention_team, deepsets, lstm, mlp, single_target"):
        nets.make("transformer")
    with pytest.raises(TypeError):
        nets.make("lstm", nets.AttentionConfig())
    with pytest.raises(ValueError, match="num_heads"):
        nets.AttentionConfig(num_heads=0)


def test_shapes_and_params_are_arrays(net):
    name, params, apply = net
    mean, log_std, value = apply(params, *_obs(0))
    assert mean.shape == (3,) and log_std.shape == (3,) and value.shape == ()
    assert all(isinstance(x, jax.Array) for x in jax.tree_util.tree_leaves(params))
    batch = [_obs(s) for s in range(4)]
    f = jnp.stack([b[0] for b in batch])
    m = jnp.stack([b[1] for b in batch])
    bm, bl, bv = jax.vmap(apply, in_axes=(None, 0, 0))(params, f, m)
    np.testing.assert_allclose(bm[2], apply(params, *batch[2])[0], rtol=1e-5, atol=1e-6)
    assert bm.shape == (4, 3) and bv.shape == (4,)


def test_all_masked_is_finite(net):
    _, params, apply = net
    out = apply(params, jnp.full((6, D_IN), 1e3), jnp.zeros(6, bool))
    assert all(bool(jnp.all(jnp.isfinite(x))) for x in out)


def test_padding_invariance(net):
    _, params, apply = net
    f, m = _obs(1, m=5, real=5)
    f_pad = jnp.concatenate([f, jnp.asarray(np.random.default_rng(2).normal(size=(4, D_IN)), jnp.float32)])
    m_pad = jnp.concatenate([m, jnp.zeros(4, bool)])
    for a, b in zip(apply(params, f, m), apply(params, f_pad, m_pad)):
        np.testing.assert_allclose(a, b, rtol=1e-5, atol=1e-6)


@pytest.mark.parametrize("name", ["attention", "deepsets", "lstm", "single_target"])
def test_permutation_invariance(name):
    """Shuffling the targets changes nothing (for lstm and single_target too: they sort by distance)."""
    init, apply = nets.make(name)
    params = init(jax.random.PRNGKey(3), D_IN)
    f, m = _obs(4, m=8, real=8, classified=(2, 5))
    perm = np.random.default_rng(5).permutation(8)
    for a, b in zip(apply(params, f, m), apply(params, f[perm], m[perm])):
        np.testing.assert_allclose(a, b, rtol=1e-5, atol=1e-5)


def test_lstm_depends_on_reading_order():
    init, _ = nets.make("lstm")
    cfg = LSTMConfig()
    params = init(jax.random.PRNGKey(6), D_IN)
    f, m = _obs(7, m=6, real=6, classified=())
    order, read = reading_order(f, m)
    d = np.asarray(jnp.sum(f[order, :2] ** 2, -1))
    assert np.all(np.diff(d) <= 0)  # farthest first, closest last
    x = jax.nn.relu(f[order] @ params["enc"]["w"] + params["enc"]["b"])
    h_fwd = read_sequence(params, cfg, x, read)
    h_rev = read_sequence(params, cfg, x[::-1], read[::-1])
    assert float(jnp.max(jnp.abs(h_fwd - h_rev))) > 1e-3


def test_gradients_finite_and_nonzero(net):
    name, params, apply = net

    def loss(p):
        f, m = _obs(8, m=6, real=5, classified=(0,))
        mean, log_std, value = apply(p, f, m)
        return jnp.sum(mean * jnp.arange(1.0, 4.0)) + jnp.sum(log_std) + value

    grads = jax.grad(loss)(params)
    for path, g in jax.tree_util.tree_leaves_with_path(grads):
        assert bool(jnp.all(jnp.isfinite(g))), path
        assert float(jnp.max(jnp.abs(g))) > 0, (name, jax.tree_util.keystr(path))


def test_one_trace_per_shape():
    init, apply = nets.make("attention")
    params = init(jax.random.PRNGKey(0), D_IN)
    jitted = jax.jit(chex.assert_max_traces(apply, n=2))
    for s in range(3):
        jitted(params, *_obs(s, m=7))
    for s in range(3):
        jitted(params, *_obs(s, m=9))
    with pytest.raises(AssertionError):
        jitted(params, *_obs(0, m=11))


def _np_forward(p, f, mask, heads, d_h):
    """Paper eqs. 3-4 written out in NumPy (float64), from the parameter pytree."""
    p = jax.tree_util.tree_map(lambda a: np.asarray(a, np.float64), p)
    f = np.asarray(f, np.float64)
    mask = np.asarray(mask)

    def ln(q, x):
        mu, var = x.mean(-1, keepdims=True), x.var(-1, keepdims=True)
        return (x - mu) / np.sqrt(var + 1e-5) * q["scale"] + q["bias"]

    def lrl(q, x):
        x = ln(q["ln_in"], x)
        return ln(q["ln_out"], x + np.maximum(x @ q["res"]["w"] + q["res"]["b"], 0))

    def aff(q, x):
        return x @ q["w"] + q["b"]

    s = p["sab"]
    e1 = np.zeros((len(f), heads * d_h))
    idx = np.flatnonzero(mask)
    for i in idx:
        parts = []
        for h in range(heads):
            sl = slice(h * d_h, (h + 1) * d_h)
            q_i = aff(s["q"], f[i])[sl]
            logits = np.array([q_i @ aff(s["k"], f[j])[sl] / np.sqrt(d_h) for j in idx])
            lam = np.exp(logits - logits.max())
            lam /= lam.sum()
            parts.append(q_i + sum(lam[n] * aff(s["v"], f[j])[sl] for n, j in enumerate(idx)))
        e1[i] = lrl(s["out"], np.concatenate(parts))
    pm = p["pma"]
    parts = []
    for h in range(heads):
        sl = slice(h * d_h, (h + 1) * d_h)
        vs = pm["seed"][h]
        logits = np.array([(pm["q"][h].T @ vs) @ aff(pm["k"], e1[j])[sl] / np.sqrt(d_h) for j in idx])
        lam = np.exp(logits - logits.max())
        lam /= lam.sum()
        parts.append(vs + sum(lam[n] * aff(pm["v"], e1[j])[sl] for n, j in enumerate(idx)))
    e2 = lrl(pm["out"], np.concatenate(parts))
    hd = p["heads"]
    return aff(hd["mean"], e2), np.clip(aff(hd["log_std"], e2), -5.0, 1.0), aff(hd["value"], e2)[0]


def test_attention_matches_numpy_reference():
    cfg = nets.AttentionConfig(num_heads=3, head_dim=5)
    init, apply = nets.make("attention", cfg)
    params = init(jax.random.PRNGKey(11), D_IN)
    # perturb every parameter so that no initial symmetry (zeros, ones) hides a mistake
    leaves, tree = jax.tree_util.tree_flatten(params)
    keys = jax.random.split(jax.random.PRNGKey(12), len(leaves))
    params = jax.tree_util.tree_unflatten(
        tree, [x + 0.3 * jax.random.normal(k, x.shape) for x, k in zip(leaves, keys)])
    f, m = _obs(13, m=7, real=5)
    got = apply(params, f, m)
    want = _np_forward(params, f, m, cfg.num_heads, cfg.head_dim)
    for a, b in zip(got, want):
        np.testing.assert_allclose(np.asarray(a), b, rtol=2e-4, atol=2e-4)


def test_mlp_reads_the_flat_observation():
    init, apply = nets.make("mlp", nets.MLPConfig(max_targets=7))
    params = init(jax.random.PRNGKey(0), D_IN)
    f, m = _obs(20, m=7)
    mean, log_std, value = jax.jit(apply)(params, f, m)
    assert mean.shape == (3,) and np.isfinite(float(value))
    # it is not permutation invariant (a flat MLP), and says so when given another size
    perm = np.arange(7)[::-1]
    assert not np.allclose(apply(params, f[perm], m[perm])[2], value)
    with pytest.raises(ValueError, match="max_targets=7"):
        apply(params, *_obs(0, m=9))
    grads = jax.grad(lambda p: jnp.sum(apply(p, f, m)[0]) + apply(p, f, m)[2])(params)
    assert all(bool(jnp.all(jnp.isfinite(g))) for g in jax.tree_util.tree_leaves(grads))


def _plain_layer_norm(params, x, eps=1e-5):
    mean = jnp.mean(x, axis=-1, keepdims=True)
    var = jnp.mean(jnp.square(x - mean), axis=-1, keepdims=True)
    return (x - mean) * jax.lax.rsqrt(var + eps) * params["scale"] + params["bias"]


def _plain_attention(q, k, v, key_mask):
    from jaxclass.nets.attention import attention_weights

    return jnp.einsum("hqk,khd->qhd", attention_weights(q, k, key_mask), v)


def test_hand_written_gradients_equal_autodiff():
    """The custom VJPs of layer norm and attention against autodiff of the plain formulas,
    including fully masked rows (zero, finite gradients)."""
    from jaxclass.nets.attention import multi_head_attention
    from jaxclass.nets.layer_norm import layer_norm

    ks = jax.random.split(jax.random.PRNGKey(7), 6)
    x = 3.0 * jax.random.normal(ks[0], (5, 7, 16)) + 1.0
    p = {"scale": jax.random.normal(ks[1], (16,)), "bias": jax.random.normal(ks[2], (16,))}
    w = jax.random.normal(ks[3], (5, 7, 16))
    f = lambda fn: jax.grad(lambda p, x: jnp.sum(w * fn(p, x)), argnums=(0, 1))(p, x)
    for a, b in zip(jax.tree_util.tree_leaves(f(layer_norm)), jax.tree_util.tree_leaves(f(_plain_layer_norm))):
        np.testing.assert_allclose(np.asarray(a), np.asarray(b), rtol=1e-4, atol=1e-5)

    q, k, v = (jax.random.normal(kk, (6, 4, 8)) for kk in jax.random.split(ks[4], 3))
    wo = jax.random.normal(ks[5], (6, 4, 8))
    for mask in (jnp.array([1, 1, 0, 1, 0, 1], bool), jnp.zeros(6, bool), jnp.ones(6, bool)):
        g = lambda fn: jax.grad(lambda q, k, v: jnp.sum(wo * fn(q, k, v, mask)), argnums=(0, 1, 2))(q, k, v)
        got, want = g(multi_head_attention), g(_plain_attention)
        for a, b in zip(got, want):
            assert np.all(np.isfinite(np.asarray(a)))
            np.testing.assert_allclose(np.asarray(a), np.asarray(b), rtol=1e-4, atol=1e-5)
        np.testing.assert_allclose(np.asarray(got[1])[~np.asarray(mask)], 0.0)  # masked keys: no gradient
